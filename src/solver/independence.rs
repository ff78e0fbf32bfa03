//! KLEE's constraint independence: a query needs only the path constraints that share a
//! variable with it, transitively. The rest are satisfied by the caller's model (the hint),
//! whose values for their variables are kept in the answer.

use super::vars::VarCache;
use super::{PathCond, SatResult, Solver, SolverStats};
use crate::term::{Const, Kind, Model, Term};
use rustc_hash::FxHashSet;
use std::sync::Arc;

pub struct Independence<S> {
    inner: S,
    vars: VarCache,
    sliced: u64,
    dropped: u64,
}

impl<S: Solver> Independence<S> {
    pub fn new(inner: S) -> Self {
        Independence { inner, vars: VarCache::default(), sliced: 0, dropped: 0 }
    }
}

impl<S: Solver> Solver for Independence<S> {
    fn check(&mut self, pc: &PathCond, q: &Term, hint: Option<&Arc<Model>>) -> SatResult {
        // Without a model of the whole path condition the dropped constraints have no values.
        let Some(h) = hint else { return self.inner.check(pc, q, hint) };
        let cs: Vec<&Term> = pc.iter().collect();
        let vs: Vec<_> = cs.iter().map(|c| self.vars.vars(c)).collect();
        let mut rel_vars: Vec<Term> = self.vars.vars(q).to_vec();
        let mut rel: FxHashSet<u64> = rel_vars.iter().map(Term::id).collect();
        let mut inc = vec![false; cs.len()];
        let mut n_inc = 0;
        // A fixpoint: each round adds the constraints touching a relevant variable. Bounded by
        // the number of constraints (each round adds at least one or ends).
        loop {
            let mut changed = false;
            for i in 0..cs.len() {
                if !inc[i] && vs[i].iter().any(|v| rel.contains(&v.id())) {
                    inc[i] = true;
                    n_inc += 1;
                    changed = true;
                    for v in vs[i].iter() {
                        if rel.insert(v.id()) {
                            rel_vars.push(v.clone());
                        }
                    }
                }
            }
            if !changed {
                break;
            }
        }
        if n_inc == cs.len() {
            return self.inner.check(pc, q, hint);
        }
        self.sliced += 1;
        self.dropped += (cs.len() - n_inc) as u64;
        let mut sub = PathCond::new();
        for i in (0..cs.len()).rev() {
            if inc[i] {
                sub = sub.and(cs[i].clone());
            }
        }
        match self.inner.check(&sub, q, hint) {
            SatResult::Sat(m) => {
                // The answer's values for the relevant variables, the hint's for the others:
                // the two sets of constraints share no variable, so both hold.
                let mut out: Model = (**h).clone();
                for v in &rel_vars {
                    if let Kind::Var(name) = v.kind() {
                        let c = m.get(name).cloned().unwrap_or_else(|| Const::default_of(v.sort()));
                        out.values.insert(name.clone(), c);
                    }
                }
                SatResult::Sat(Arc::new(out))
            }
            r => r,
        }
    }

    fn stats(&self) -> SolverStats {
        let mut s = self.inner.stats();
        s.sliced = self.sliced;
        s.dropped = self.dropped;
        s
    }

    fn take_core(&mut self) -> Option<Vec<u64>> {
        self.inner.take_core()
    }
}
