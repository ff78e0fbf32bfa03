//! The domain layer's decision, first in the stack and memoised: most branch queries are over a
//! few bounded variables whose summary entries already decide them (one side implied by the
//! path condition), and asking the layers below for them cost more than the answer — slicing
//! the condition (independence), keying on every constraint id and evaluating every stored
//! model on every constraint (the caches).
//!
//! A query is split into disjuncts as the domain layer does, and each disjunct `d` over its
//! variables `vq` is scanned ([`scan`]) over the tuples of their intervals, filtered by the
//! relations and opaque conjuncts over only `vq`. What that scan finds depends only on `d` and
//! the summary's entries for `vq`, which [`VarInfo::version`](super::summary::VarInfo) names:
//! so it is memoised by `(d, versions)` and reused on every other path whose summary has the
//! same entries for `vq` (the siblings of a fork on other variables). The memo keeps the first
//! [`MAX_REPAIRS`] satisfying tuples, whether any tuple is possible, and the conjuncts and
//! relations shared with other variables; the answer is then the domain layer's exactly:
//! - no tuple possible: `Unsat`;
//! - a kept tuple, put into the hint, satisfies the shared conjuncts and relations: `Sat`;
//! - otherwise the query goes on down the stack.
//!
//! With this layer on the domain layer below is not built: it would scan the same summary for
//! the same query and hint and find the same nothing.

use super::domain::{repair, scan, Shared, MAX_REPAIRS};
use super::summary::{split, Relation, Summary, TupleEval, MAX_VARS};
use super::vars::{VarCache, VarSet};
use super::{PathCond, SatResult, Solver, SolverStats};
use crate::term::{Model, Op, Term};
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// Memo entries (and cached disjunct lists) above which a table starts over.
const MAX_MEMO: usize = 100_000;

/// What a scan of one disjunct found, for every summary with the same entries for its variables.
struct Verdict {
    vq: VarSet,
    /// The first tuples (odometer order) on which the disjunct and every local conjunct and
    /// relation are true.
    tuples: Vec<[i64; MAX_VARS]>,
    possible: bool,
    shared: Vec<Term>,
    shared_rels: Vec<Arc<Relation>>,
}

type Key = (u64, [u64; MAX_VARS]);

pub struct Decide<S> {
    inner: S,
    vars: VarCache,
    /// Query term id → its disjuncts (the term kept, so that its id stays its own).
    splits: FxHashMap<u64, (Term, Arc<[Term]>)>,
    memo: FxHashMap<Key, Arc<Verdict>>,
    own_answer: bool,
    unsat: u64,
    sat: u64,
    memo_hits: u64,
}

impl<S: Solver> Decide<S> {
    pub fn new(inner: S) -> Self {
        Decide {
            inner,
            vars: VarCache::default(),
            splits: FxHashMap::default(),
            memo: FxHashMap::default(),
            own_answer: false,
            unsat: 0,
            sat: 0,
            memo_hits: 0,
        }
    }

    fn disjuncts(&mut self, q: &Term) -> Arc<[Term]> {
        if let Some((_, ds)) = self.splits.get(&q.id()) {
            return ds.clone();
        }
        let ds: Arc<[Term]> = split(q, Op::Or).into();
        if self.splits.len() >= MAX_MEMO {
            self.splits.clear();
        }
        self.splits.insert(q.id(), (q.clone(), ds.clone()));
        ds
    }

    /// The memoised scan of disjunct `d`; `None` when the domains cannot decide it.
    fn verdict(&mut self, s: &Summary, d: &Term) -> Option<Arc<Verdict>> {
        let vq = self.vars.vars(d);
        if vq.len() > MAX_VARS {
            return None;
        }
        // A Boolean never bounded has no entry: version 0 stands for "none".
        let mut key: Key = (d.id(), [0; MAX_VARS]);
        for (i, v) in vq.iter().enumerate() {
            key.1[i] = s.var(v.id()).map_or(0, |info| info.version);
        }
        if let Some(v) = self.memo.get(&key) {
            self.memo_hits += 1;
            return Some(v.clone());
        }
        let qe = TupleEval::new(d, &vq);
        let mut tuples: Vec<[i64; MAX_VARS]> = Vec::new();
        let sc = scan(s, &vq, &qe, |t, _: &Shared| {
            let mut x = [0i64; MAX_VARS];
            x[..t.len()].copy_from_slice(t);
            tuples.push(x);
            tuples.len() >= MAX_REPAIRS
        })?;
        let v = Arc::new(Verdict {
            vq,
            tuples,
            possible: sc.possible,
            shared: sc.shared.shared,
            shared_rels: sc.shared.shared_rels,
        });
        if self.memo.len() >= MAX_MEMO {
            self.memo.clear();
        }
        self.memo.insert(key, v.clone());
        Some(v)
    }

    /// The domain layer's answer for one disjunct, from its verdict.
    fn decide_one(&mut self, s: &Summary, d: &Term, hint: &Model) -> Option<SatResult> {
        let v = self.verdict(s, d)?;
        for t in &v.tuples {
            if let Some(m) = repair(hint, &v.vq, &t[..v.vq.len()], &v.shared, &v.shared_rels) {
                self.sat += 1;
                return Some(SatResult::Sat(Arc::new(m)));
            }
        }
        (!v.possible).then_some(SatResult::Unsat)
    }

    /// As [`Domain`](super::Domain)'s: a disjunction is unsatisfiable when each disjunct is,
    /// satisfiable when one is.
    fn decide(&mut self, pc: &PathCond, q: &Term, hint: &Model) -> Option<SatResult> {
        let s = pc.summary();
        let ds = self.disjuncts(q);
        let r = super::domain::by_disjuncts(q, &ds[..], |d| self.decide_one(&s, d, hint));
        if matches!(r, Some(SatResult::Unsat)) {
            self.unsat += 1;
        }
        r
    }
}

impl<S: Solver> Solver for Decide<S> {
    fn check(&mut self, pc: &PathCond, q: &Term, hint: Option<&Arc<Model>>) -> SatResult {
        self.own_answer = true;
        if let Some(h) = hint {
            if let Some(r) = self.decide(pc, q, h) {
                return r;
            }
        }
        self.own_answer = false;
        self.inner.check(pc, q, hint)
    }

    fn stats(&self) -> SolverStats {
        let mut s = self.inner.stats();
        s.decide_unsat = self.unsat;
        s.decide_sat = self.sat;
        s.decide_memo_hits = self.memo_hits;
        s
    }

    fn take_core(&mut self) -> Option<Vec<u64>> {
        if self.own_answer {
            return None;
        }
        self.inner.take_core()
    }
}
