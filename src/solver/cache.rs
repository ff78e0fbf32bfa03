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

pub struct Caches<S> {
    inner: S,
    query_cache: bool,
    cex_cache: bool,
    /// `[q, sorted constraint ids…]` → answer.
    exact: FxHashMap<Box<[u64]>, SatResult>,
    /// Query term id → sorted constraint-id sets known unsatisfiable together with it.
    unsat: FxHashMap<u64, VecDeque<Box<[u64]>>>,
    /// Query term id → models that satisfied a query with it.
    models: FxHashMap<u64, VecDeque<Arc<Model>>>,
    recent: VecDeque<Arc<Model>>,
    query_hits: u64,
    cex_unsat_hits: u64,
    cex_sat_hits: u64,
}

impl<S: Solver> Caches<S> {
    pub fn new(inner: S, query_cache: bool, cex_cache: bool) -> Self {
        Caches {
            inner,
            query_cache,
            cex_cache,
            exact: FxHashMap::default(),
            unsat: FxHashMap::default(),
            models: FxHashMap::default(),
            recent: VecDeque::new(),
            query_hits: 0,
            cex_unsat_hits: 0,
            cex_sat_hits: 0,
        }
    }

    fn cex_lookup(&self, cs: &[&Term], ids: &[u64], q: &Term) -> Option<SatResult> {
        if let Some(sets) = self.unsat.get(&q.id()) {
            if sets.iter().any(|s| is_subset(s, ids)) {
                return Some(SatResult::Unsat);
            }
        }
        let by_q = self.models.get(&q.id()).into_iter().flatten();
        for m in by_q.chain(self.recent.iter()) {
            if eval_bool(q, m) == Some(true) && cs.iter().all(|c| eval_bool(c, m) == Some(true)) {
                return Some(SatResult::Sat(m.clone()));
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
                e.push_front(m.clone());
                e.truncate(PER_QUERY);
                self.recent.push_front(m.clone());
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
