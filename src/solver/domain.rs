//! Cheap finite-domain reasoning before Z3, for queries over a few bounded integer (or
//! Boolean) variables, as plans' `sym-int`s with bounds are. Everything it needs about the
//! path comes from the path condition's [`Summary`] entries for the query's variables: each
//! variable's interval (its bounds), the relations over some of them (the tuples their
//! conjuncts allow, filtered once when the conjuncts joined the path) and the opaque
//! conjuncts on them; the query is evaluated (compiled) on every tuple of the intervals, if
//! there are few.
//!
//! A disjunctive query is decided disjunct by disjunct (a pit in this room: one disjunct per
//! pit, two variables each).
//! - No tuple satisfies them: `Unsat` (the other constraints could only remove more tuples).
//! - A tuple satisfies them, and the hint with the tuple's values satisfies every relation and
//!   conjunct that mentions the query's variables: `Sat` with that model (the other conjuncts
//!   keep the hint's values, which satisfy them).
//! - Otherwise the query goes on. A tuple on which evaluation is undefined counts as possible.

use super::summary::{split, to_const, value_in, RelKey, Relation, Summary, TupleEval, MAX_VARS};
use super::vars::{VarCache, VarSet};
use super::{PathCond, SatResult, Solver, SolverStats};
use crate::term::{eval_bool, Kind, Model, Op, Sort, Term};
use rustc_hash::FxHashSet;
use std::sync::Arc;

/// At most this many tuples enumerated.
const MAX_TUPLES: u64 = 1024;
/// At most this many candidate models (hint plus a tuple) checked against the other conjuncts.
pub(super) const MAX_REPAIRS: usize = 16;

pub struct Domain<S> {
    inner: S,
    vars: VarCache,
    /// The last query was answered here (so there is no core to pass on).
    own_answer: bool,
    unsat: u64,
    sat: u64,
}

impl<S: Solver> Domain<S> {
    pub fn new(inner: S) -> Self {
        Domain { inner, vars: VarCache::default(), own_answer: false, unsat: 0, sat: 0 }
    }

    /// `Some(answer)` when the domains decide the query (by its disjuncts, which usually have
    /// fewer variables each).
    fn decide(&mut self, pc: &PathCond, q: &Term, hint: &Model) -> Option<SatResult> {
        let s = pc.summary();
        let ds = split(q, Op::Or);
        let r = by_disjuncts(q, &ds, |d| self.decide_one(&s, d, hint));
        if matches!(r, Some(SatResult::Unsat)) {
            self.unsat += 1;
        }
        r
    }

    /// Decides `pc ∧ q` over `q`'s variables, from the summary's entries for them. `Sat` when
    /// a tuple, put into the hint, makes every conjunct on them true (the conjuncts without
    /// `q`'s variables keep the hint's values).
    fn decide_one(&mut self, s: &Summary, q: &Term, hint: &Model) -> Option<SatResult> {
        let vq = self.vars.vars(q);
        let qe = TupleEval::new(q, &vq);
        let mut found: Option<Model> = None;
        let mut repairs = 0;
        let scan = scan(s, &vq, &qe, |t, sc| {
            repairs += 1;
            found = repair(hint, &vq, t, &sc.shared, &sc.shared_rels);
            found.is_some() || repairs >= MAX_REPAIRS
        })?;
        if let Some(m) = found {
            self.sat += 1;
            return Some(SatResult::Sat(Arc::new(m)));
        }
        (!scan.possible).then_some(SatResult::Unsat)
    }
}

/// The conjuncts and relations on a query's variables that also mention other variables: a
/// tuple of the query's variables put into the hint must satisfy them too.
pub(super) struct Shared {
    pub shared: Vec<Term>,
    pub shared_rels: Vec<Arc<Relation>>,
}

/// What [`scan`] found.
pub(super) struct Scan {
    /// Some tuple is not ruled out (no conjunct false on it; some maybe undefined).
    pub possible: bool,
    pub shared: Shared,
}

/// Enumerates the tuples of `vq` (the variables of the query `qe` evaluates, at most
/// [`MAX_VARS`] bounded Int/Bool ones, else `None`) in odometer order, filtered by the
/// summary's relations and opaque conjuncts over only those variables, and calls `on_true`
/// with each tuple on which the query and all of them are true, until it returns true (stop).
pub(super) fn scan(
    s: &Summary,
    vq: &VarSet,
    qe: &TupleEval,
    mut on_true: impl FnMut(&[i64], &Shared) -> bool,
) -> Option<Scan> {
    let n = vq.len();
    if n == 0 || n > MAX_VARS || vq.iter().any(|v| !matches!(v.sort(), Sort::Int | Sort::Bool)) {
        return None;
    }
    let empty = || Scan { possible: false, shared: Shared { shared: Vec::new(), shared_rels: Vec::new() } };
    // Each variable's values: its interval from the bounds on the path.
    let (mut lo, mut hi) = ([0i64; MAX_VARS], [0i64; MAX_VARS]);
    let mut tuples: u64 = 1;
    for (i, v) in vq.iter().enumerate() {
        let (l, h) = s.interval(v)?;
        if h < l {
            return Some(empty());
        }
        let w = (h as i128 - l as i128 + 1).min(MAX_TUPLES as i128 + 1) as u64;
        tuples = tuples.saturating_mul(w);
        if tuples > MAX_TUPLES {
            return None;
        }
        (lo[i], hi[i]) = (l, h);
    }
    let ids: Vec<u64> = vq.iter().map(Term::id).collect();
    // The relations over some of `q`'s variables only, with those variables' positions in
    // the tuple (the subsets of at most four variables: at most fifteen look-ups).
    let mut local_rels: Vec<(&Relation, Vec<usize>)> = Vec::new();
    for mask in 1u32..(1 << n) {
        let pos: Vec<usize> = (0..n).filter(|i| mask >> i & 1 == 1).collect();
        if let Some(r) = RelKey::of(pos.iter().map(|&i| &vq[i])).and_then(|k| s.rel(&k)) {
            local_rels.push((r, pos));
        }
    }
    // The opaque conjuncts and relations that mention `q`'s variables: local (only
    // them) or shared (with others, checked on the candidate model).
    let mut local: Vec<TupleEval> = Vec::new();
    let mut sh = Shared { shared: Vec::new(), shared_rels: Vec::new() };
    let mut seen: FxHashSet<u64> = FxHashSet::default();
    let mut seen_rels: FxHashSet<RelKey> = FxHashSet::default();
    for v in vq.iter() {
        let Some(info) = s.var(v.id()) else { continue };
        for (k, vk) in info.opaque.iter() {
            if seen.insert(k.id()) {
                if vk.iter().all(|w| ids.binary_search(&w.id()).is_ok()) {
                    local.push(TupleEval::new(k, vq));
                } else {
                    sh.shared.push(k.clone());
                }
            }
        }
        for key in info.rels.iter() {
            if !key.within(&ids) && seen_rels.insert(*key) {
                sh.shared_rels.extend(s.rel_arc(key).cloned());
            }
        }
    }
    let mut regs = Vec::new();
    let mut sub = [0i64; MAX_VARS];
    let mut t = lo;
    let mut possible = false;
    'tuples: loop {
        let rels = all3(local_rels.iter().map(|(r, pos)| {
            for (j, &i) in pos.iter().enumerate() {
                sub[j] = t[i];
            }
            r.allows(&sub[..pos.len()])
        }));
        let v = match rels {
            Some(false) => Some(false),
            _ => match all3(std::iter::once(qe).chain(local.iter()).map(|e| e.eval(&t[..n], &mut regs))) {
                Some(true) => rels,
                other => other,
            },
        };
        if v != Some(false) {
            possible = true;
            if v == Some(true) && on_true(&t[..n], &sh) {
                break 'tuples;
            }
        }
        // The next tuple (odometer order).
        let mut k = 0;
        loop {
            if k == n {
                break 'tuples;
            }
            if t[k] < hi[k] {
                t[k] += 1;
                break;
            }
            t[k] = lo[k];
            k += 1;
        }
    }
    Some(Scan { possible, shared: sh })
}

/// The hint with `vq` set to the tuple, if it satisfies every shared conjunct and relation
/// (then it satisfies the whole path condition and the query).
pub(super) fn repair(hint: &Model, vq: &VarSet, t: &[i64], shared: &[Term], rels: &[Arc<Relation>]) -> Option<Model> {
    let value = |w: &Term| match vq.iter().position(|v| v == w) {
        Some(i) => Some(t[i]),
        None => value_in(hint, w),
    };
    let mut vals = [0i64; MAX_VARS];
    for r in rels {
        for (j, w) in r.vars.iter().enumerate() {
            vals[j] = value(w)?;
        }
        if r.allows(&vals[..r.vars.len()]) != Some(true) {
            return None;
        }
    }
    let mut out = hint.clone();
    for (v, &x) in vq.iter().zip(t) {
        if let Kind::Var(name) = v.kind() {
            out.values.insert(name.clone(), to_const(v.sort(), x));
        }
    }
    shared.iter().all(|c| eval_bool(c, &out) == Some(true)).then_some(out)
}

/// Three-valued conjunction: `Some(false)` at the first false (the rest is not evaluated),
/// `Some(true)` if every value is true, `None` (undefined somewhere) otherwise.
fn all3(vals: impl Iterator<Item = Option<bool>>) -> Option<bool> {
    let mut all = true;
    for v in vals {
        match v {
            Some(false) => return Some(false),
            None => all = false,
            Some(true) => {}
        }
    }
    all.then_some(true)
}

/// A query's answer from its disjuncts `ds` (when there are several) or from itself, each
/// answered by `one`: a disjunction is unsatisfiable when each disjunct is, satisfiable when
/// one is. Shared by [`Domain`] and `Decide`, which must answer alike.
pub(super) fn by_disjuncts(
    q: &Term,
    ds: &[Term],
    mut one: impl FnMut(&Term) -> Option<SatResult>,
) -> Option<SatResult> {
    if ds.len() <= 1 {
        return one(q);
    }
    let mut all_unsat = true;
    for d in ds {
        match one(d) {
            Some(SatResult::Unsat) => {}
            Some(sat @ SatResult::Sat(_)) => return Some(sat),
            _ => all_unsat = false,
        }
    }
    all_unsat.then_some(SatResult::Unsat)
}

impl<S: Solver> Solver for Domain<S> {
    fn check(&mut self, pc: &PathCond, q: &Term, hint: Option<&Arc<Model>>) -> SatResult {
        // A core is only ever the inner solver's, for a query it answered.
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
        s.domain_unsat = self.unsat;
        s.domain_sat = self.sat;
        s
    }

    fn take_core(&mut self) -> Option<Vec<u64>> {
        if self.own_answer {
            return None;
        }
        self.inner.take_core()
    }
}
