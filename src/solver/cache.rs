//! KLEE's query cache and counterexample cache, below constraint independence (so the sets
//! they see are small and recur across paths).
//!
//! - The query cache answers a query asked before: same constraint set, same query term.
//! - The counterexample cache answers `Unsat` when a stored unsatisfiable set (the whole
//!   query, or Z3's unsat core when the backend gives one) is a subset of the query's, and
//!   `Sat` when a stored model satisfies every constraint and the query (checked by
//!   evaluation, so a hit is always a real witness).
//!
//! Keys are term ids, which are never reused, so a dead term's entries simply never match.
//!
//! With `fast` (layer `cex-fast`), each stored model remembers the last constraint (or query)
//! it was false or undefined on, and is skipped without evaluation while a query contains that
//! term: evaluation is deterministic, so the model would fail there again. Across sibling paths
//! the refuting constraint is usually the branch where the paths parted, which every later
//! query of the subtree contains. The other models are checked by compiled evaluation
//! ([`ModelEval`], the general evaluator's answers). Without it each lookup evaluated up to
//! twenty models on every constraint of the path with the general evaluator (a quarter of
//! Column-wise 6×6/5's instructions). Answers are the same with and without it: the same
//! models are tried in the same order and each gets the same truth values.

use super::model_eval::ModelEval;
use super::{PathCond, SatResult, Solver, SolverStats};
use crate::term::{eval_bool, Model, Term};
use rustc_hash::FxHashMap;
use std::collections::VecDeque;
use std::sync::Arc;

/// Entries above which a table starts over (memory stays bounded on long runs).
const MAX_ENTRIES: usize = 100_000;
/// Unsatisfiable sets and models kept per query term, newest first.
const PER_QUERY: usize = 16;
/// Models of recent queries tried on any query.
const RECENT_MODELS: usize = 4;

/// A stored model and the term it was last found false (or undefined) on.
struct Stored {
    m: Arc<Model>,
    refuted: Option<u64>,
}

impl Stored {
    fn new(m: &Arc<Model>) -> Stored {
        Stored { m: m.clone(), refuted: None }
    }

    /// Whether the model satisfies `q` and every constraint in `cs` (`ids`: their sorted ids).
    /// With `fast` (an evaluator), a model whose refuting term is among them is not evaluated
    /// again, and the others are evaluated by compiled code.
    fn satisfies(&mut self, cs: &[&Term], ids: &[u64], q: &Term, fast: Option<&mut ModelEval>) -> bool {
        let m = &*self.m;
        let failed = match fast {
            Some(me) => {
                if let Some(r) = self.refuted {
                    if r == q.id() || ids.binary_search(&r).is_ok() {
                        return false;
                    }
                }
                std::iter::once(q).chain(cs.iter().copied()).find(|c| me.eval(c, m) != Some(true))
            }
            None => std::iter::once(q).chain(cs.iter().copied()).find(|c| eval_bool(c, m) != Some(true)),
        };
        if let Some(c) = failed {
            self.refuted = Some(c.id());
        }
        failed.is_none()
    }
}

pub struct Caches<S> {
    inner: S,
    query_cache: bool,
    cex_cache: bool,
    /// Stored models remember what refuted them and are checked by compiled evaluation
    /// ([`Stored::satisfies`]); `None` when that is off.
    fast: Option<ModelEval>,
    /// `[q, sorted constraint ids…]` → answer.
    exact: FxHashMap<Box<[u64]>, SatResult>,
    /// Query term id → sorted constraint-id sets known unsatisfiable together with it.
    unsat: FxHashMap<u64, VecDeque<Box<[u64]>>>,
    /// Query term id → models that satisfied a query with it.
    models: FxHashMap<u64, VecDeque<Stored>>,
    recent: VecDeque<Stored>,
    query_hits: u64,
    cex_unsat_hits: u64,
    cex_sat_hits: u64,
}

impl<S: Solver> Caches<S> {
    pub fn new(inner: S, query_cache: bool, cex_cache: bool, fast: bool) -> Self {
        Caches {
            inner,
            query_cache,
            cex_cache,
            fast: fast.then(ModelEval::default),
            exact: FxHashMap::default(),
            unsat: FxHashMap::default(),
            models: FxHashMap::default(),
            recent: VecDeque::new(),
            query_hits: 0,
            cex_unsat_hits: 0,
            cex_sat_hits: 0,
        }
    }

    fn cex_lookup(&mut self, cs: &[&Term], ids: &[u64], q: &Term) -> Option<SatResult> {
        if let Some(sets) = self.unsat.get(&q.id()) {
            if sets.iter().any(|s| is_subset(s, ids)) {
                return Some(SatResult::Unsat);
            }
        }
        let by_q = self.models.get_mut(&q.id()).into_iter().flatten();
        for e in by_q.chain(self.recent.iter_mut()) {
            if e.satisfies(cs, ids, q, self.fast.as_mut()) {
                return Some(SatResult::Sat(e.m.clone()));
            }
        }
        None
    }

    fn remember(&mut self, key: Box<[u64]>, ids: &[u64], q: &Term, r: &SatResult, core: Option<Vec<u64>>) {
        if self.query_cache && !matches!(r, SatResult::Unknown(_)) {
            if self.exact.len() >= MAX_ENTRIES {
                self.exact.clear();
            }
            self.exact.insert(key, r.clone());
        }
        if !self.cex_cache {
            return;
        }
        if self.unsat.len() >= MAX_ENTRIES || self.models.len() >= MAX_ENTRIES {
            self.unsat.clear();
            self.models.clear();
        }
        match r {
            SatResult::Unsat => {
                let set: Box<[u64]> = match core {
                    Some(mut c) => {
                        c.retain(|id| *id != q.id());
                        c.sort_unstable();
                        c.dedup();
                        c.into()
                    }
                    None => ids.into(),
                };
                let e = self.unsat.entry(q.id()).or_default();
                e.push_front(set);
                e.truncate(PER_QUERY);
            }
            SatResult::Sat(m) => {
                let e = self.models.entry(q.id()).or_default();
                e.push_front(Stored::new(m));
                e.truncate(PER_QUERY);
                self.recent.push_front(Stored::new(m));
                self.recent.truncate(RECENT_MODELS);
            }
            SatResult::Unknown(_) => {}
        }
    }
}

/// Is sorted `a` a subset of sorted `b`?
fn is_subset(a: &[u64], b: &[u64]) -> bool {
    let mut j = 0;
    for x in a {
        while j < b.len() && b[j] < *x {
            j += 1;
        }
        if j == b.len() || b[j] != *x {
            return false;
        }
        j += 1;
    }
    true
}

impl<S: Solver> Solver for Caches<S> {
    fn check(&mut self, pc: &PathCond, q: &Term, hint: Option<&Arc<Model>>) -> SatResult {
        let cs: Vec<&Term> = pc.iter().collect();
        let mut ids: Vec<u64> = cs.iter().map(|c| c.id()).collect();
        ids.sort_unstable();
        ids.dedup();
        let mut key = Vec::with_capacity(ids.len() + 1);
        key.push(q.id());
        key.extend_from_slice(&ids);
        let key: Box<[u64]> = key.into();
        if self.query_cache {
            if let Some(r) = self.exact.get(&key) {
                self.query_hits += 1;
                return r.clone();
            }
        }
        if self.cex_cache {
            if let Some(r) = self.cex_lookup(&cs, &ids, q) {
                match r {
                    SatResult::Unsat => self.cex_unsat_hits += 1,
                    _ => self.cex_sat_hits += 1,
                }
                return r;
            }
        }
        let r = self.inner.check(pc, q, hint);
        let core = if matches!(r, SatResult::Unsat) { self.inner.take_core() } else { None };
        self.remember(key, &ids, q, &r, core);
        r
    }

    fn stats(&self) -> SolverStats {
        let mut s = self.inner.stats();
        s.query_cache_hits = self.query_hits;
        s.cex_unsat_hits = self.cex_unsat_hits;
        s.cex_sat_hits = self.cex_sat_hits;
        s
    }
}

#[cfg(test)]
mod tests {
    use super::is_subset;

    #[test]
    fn subsets_of_sorted_lists() {
        assert!(is_subset(&[], &[1, 2]));
        assert!(is_subset(&[2, 5], &[1, 2, 3, 5]));
        assert!(!is_subset(&[2, 4], &[1, 2, 3, 5]));
        assert!(!is_subset(&[6], &[1, 2, 3, 5]));
        assert!(!is_subset(&[1], &[]));
    }
}
