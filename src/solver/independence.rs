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
        // A slice's summary describes the condition it was cut from, so it is not cut again.
        let Some(h) = hint.filter(|_| !pc.is_slice()) else { return self.inner.check(pc, q, hint) };
        // The constraints connected to the query's variables, found through the summary's
        // per-variable index: the cost is the component's, not the whole condition's.
        let summary = pc.summary();
        let vq = self.vars.vars(q);
        if summary.component_size(vq.iter()) >= pc.len() {
            return self.inner.check(pc, q, hint);
        }
        let mut rel_vars: Vec<Term> = vq.to_vec();
        let mut rel: FxHashSet<u64> = rel_vars.iter().map(Term::id).collect();
        let mut seen: FxHashSet<usize> = FxHashSet::default();
        let mut picked: Vec<(usize, Term)> = Vec::new();
        let mut next = 0;
        // Each variable is visited once, each constraint taken once: bounded by the summary.
        while next < rel_vars.len() && picked.len() < pc.len() {
            let v = rel_vars[next].clone();
            next += 1;
            let Some(info) = summary.var(v.id()) else { continue };
            for e in info.cons.iter() {
                if !seen.insert(e.pos) {
                    continue;
                }
                picked.push((e.pos, e.c.clone()));
                for w in e.vars.iter() {
                    if rel.insert(w.id()) {
                        rel_vars.push(w.clone());
                    }
                }
            }
        }
        if picked.len() >= pc.len() {
            return self.inner.check(pc, q, hint);
        }
        self.sliced += 1;
        self.dropped += (pc.len() - picked.len()) as u64;
        // Oldest first, as on the path (the incremental Z3 backend shares the common prefix).
        picked.sort_unstable_by_key(|(pos, _)| *pos);
        let cs: Vec<Term> = picked.into_iter().map(|(_, c)| c).collect();
        let sub = pc.slice(&cs);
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
