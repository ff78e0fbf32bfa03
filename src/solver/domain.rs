//! Cheap finite-domain reasoning before Z3, for queries over a few bounded integer (or
//! Boolean) variables, as plans' `sym-int`s with bounds are: the path constraints that
//! mention only the query's variables give each one an interval (from its bounds) and a
//! domain (filtered by evaluation); the query and those constraints are then evaluated on
//! every tuple of the domains, if there are few.
//!
//! Path constraints are split into conjuncts first (`¬(a ∨ b)` is two), and a disjunctive
//! query is decided disjunct by disjunct (a pit in this room: one disjunct per pit, two
//! variables each).
//! - No tuple satisfies them: `Unsat` (the other constraints could only remove more tuples).
//! - A tuple satisfies them, and the hint with the tuple's values satisfies every conjunct
//!   that mentions the query's variables: `Sat` with that model (the other conjuncts keep
//!   the hint's values, which satisfy them).
//! - Otherwise the query goes on. A tuple on which evaluation is undefined counts as possible.

use super::vars::{intersects, subset_of, VarCache};
use super::{PathCond, SatResult, Solver, SolverStats};
use crate::term::{eval_bool, Const, Kind, Model, Op, Sort, Term};
use num::{BigInt, ToPrimitive};
use rustc_hash::{FxHashMap, FxHashSet};
use std::sync::Arc;

/// At most this many variables in a query.
const MAX_VARS: usize = 4;
/// At most this many tuples enumerated.
const MAX_TUPLES: u64 = 1024;
/// At most this many candidate models (hint plus a tuple) checked against the other conjuncts.
const MAX_REPAIRS: usize = 16;
/// Above this many cached conjunct lists the cache starts over.
const MAX_CACHED: usize = 200_000;

pub struct Domain<S> {
    inner: S,
    vars: VarCache,
    conj: FxHashMap<u64, (Term, Arc<[Term]>)>,
    /// The last query was answered here (so there is no core to pass on).
    own_answer: bool,
    unsat: u64,
    sat: u64,
}

impl<S: Solver> Domain<S> {
    pub fn new(inner: S) -> Self {
        Domain { inner, vars: VarCache::default(), conj: FxHashMap::default(), own_answer: false, unsat: 0, sat: 0 }
    }

    /// The conjuncts of a path constraint (`a ∧ b`, `¬(a ∨ b)` split), cached by term id.
    fn conjuncts(&mut self, c: &Term) -> Arc<[Term]> {
        if let Some((_, v)) = self.conj.get(&c.id()) {
            return v.clone();
        }
        let v: Arc<[Term]> = split(c, Op::And).into();
        if self.conj.len() >= MAX_CACHED {
            self.conj.clear();
        }
        self.conj.insert(c.id(), (c.clone(), v.clone()));
        v
    }

    /// `Some(answer)` when the domains decide the query. A disjunction is unsatisfiable when
    /// each of its disjuncts is, and each disjunct usually has fewer variables.
    fn decide(&mut self, pc: &PathCond, q: &Term, hint: &Model) -> Option<SatResult> {
        let mut conj: Vec<Term> = Vec::new();
        for c in pc.iter() {
            conj.extend(self.conjuncts(c).iter().cloned());
        }
        let ds = split(q, Op::Or);
        if ds.len() > 1 {
            let mut all_unsat = true;
            for d in &ds {
                match self.decide_one(&conj, d, hint) {
                    Some(SatResult::Unsat) => {}
                    Some(sat @ SatResult::Sat(_)) => return Some(sat),
                    _ => all_unsat = false,
                }
            }
            if !all_unsat {
                return None;
            }
            self.unsat += 1;
            return Some(SatResult::Unsat);
        }
        let r = self.decide_one(&conj, q, hint);
        if matches!(r, Some(SatResult::Unsat)) {
            self.unsat += 1;
        }
        r
    }

    /// Decides `conj ∧ q` over `q`'s variables. `Sat` when a tuple, put into the hint, makes
    /// every conjunct true (the conjuncts without `q`'s variables keep the hint's values).
    fn decide_one(&mut self, conj: &[Term], q: &Term, hint: &Model) -> Option<SatResult> {
        let vq = self.vars.vars(q);
        if vq.is_empty() || vq.len() > MAX_VARS || vq.iter().any(|v| !matches!(v.sort(), Sort::Int | Sort::Bool)) {
            return None;
        }
        let ids: FxHashSet<u64> = vq.iter().map(Term::id).collect();
        let mut local: Vec<&Term> = Vec::new();
        let mut shared: Vec<&Term> = Vec::new();
        for c in conj {
            let vc = self.vars.vars(c);
            if subset_of(&vc, &ids) {
                local.push(c);
            } else if intersects(&vc, &vq) {
                shared.push(c);
            }
        }
        // Each variable's domain: its interval, filtered by the constraints on it alone.
        let mut doms: Vec<Vec<Const>> = Vec::with_capacity(vq.len());
        let mut tuples: u64 = 1;
        for v in vq.iter() {
            let unary: Vec<&Term> =
                local.iter().copied().filter(|c| self.vars.vars(c).len() == 1 && self.vars.vars(c)[0] == *v).collect();
            let cands: Vec<Const> = match v.sort() {
                Sort::Bool => vec![Const::Bool(false), Const::Bool(true)],
                _ => {
                    let (lo, hi) = interval(v, &unary)?;
                    if hi < lo {
                        Vec::new()
                    } else if (hi as i128 - lo as i128) >= MAX_TUPLES as i128 {
                        return None;
                    } else {
                        (lo..=hi).map(|i| Const::Int(BigInt::from(i))).collect()
                    }
                }
            };
            let Kind::Var(name) = v.kind() else { return None };
            let mut m = Model::default();
            let dom: Vec<Const> = cands
                .into_iter()
                .filter(|c| {
                    m.values.insert(name.clone(), c.clone());
                    unary.iter().all(|u| eval_bool(u, &m) != Some(false))
                })
                .collect();
            tuples = tuples.saturating_mul(dom.len() as u64);
            if tuples > MAX_TUPLES {
                return None;
            }
            doms.push(dom);
        }
        let names: Vec<Arc<str>> =
            vq.iter().filter_map(|v| if let Kind::Var(n) = v.kind() { Some(n.clone()) } else { None }).collect();
        let rest: Vec<&Term> = local.iter().copied().filter(|c| self.vars.vars(c).len() > 1).collect();
        let mut idx = vec![0usize; doms.len()];
        let mut m = Model::default();
        let mut possible = false;
        let mut repairs = 0;
        if tuples > 0 {
            'tuples: loop {
                for (k, n) in names.iter().enumerate() {
                    m.values.insert(n.clone(), doms[k][idx[k]].clone());
                }
                let vals = std::iter::once(q).chain(rest.iter().copied()).map(|t| eval_bool(t, &m));
                let mut all_true = true;
                let mut any_false = false;
                for v in vals {
                    match v {
                        Some(false) => {
                            any_false = true;
                            break;
                        }
                        Some(true) => {}
                        None => all_true = false,
                    }
                }
                if !any_false {
                    possible = true;
                    if all_true && repairs < MAX_REPAIRS {
                        repairs += 1;
                        let mut out = hint.clone();
                        out.values.extend(m.values.iter().map(|(k, v)| (k.clone(), v.clone())));
                        if shared.iter().all(|c| eval_bool(c, &out) == Some(true)) {
                            self.sat += 1;
                            return Some(SatResult::Sat(Arc::new(out)));
                        }
                    }
                    if repairs >= MAX_REPAIRS {
                        break 'tuples;
                    }
                }
                // The next tuple (odometer order).
                let mut k = 0;
                loop {
                    if k == idx.len() {
                        break 'tuples;
                    }
                    idx[k] += 1;
                    if idx[k] < doms[k].len() {
                        break;
                    }
                    idx[k] = 0;
                    k += 1;
                }
            }
        }
        if possible {
            return None;
        }
        Some(SatResult::Unsat)
    }
}

/// The operands of `t` as a flat `op` (`And` or `Or`), with negations pushed through the dual
/// (`¬(a ∨ b)` is a conjunction). Bounded: every step takes a subterm of `t`.
fn split(t: &Term, op: Op) -> Vec<Term> {
    let dual = if op == Op::And { Op::Or } else { Op::And };
    let mut out = Vec::new();
    let mut stack = vec![t.clone()];
    while let Some(x) = stack.pop() {
        match x.kind() {
            Kind::App(o, args) if *o == op => stack.extend(args.iter().cloned()),
            Kind::App(Op::Not, a) => match a[0].kind() {
                Kind::App(o, args) if *o == dual => stack.extend(args.iter().map(Term::not)),
                _ => out.push(x.clone()),
            },
            _ => out.push(x.clone()),
        }
    }
    out
}

/// The interval a variable's bound constraints (`k ≤ x`, `x < k`, `x = k`, their negations)
/// give it; `None` if a side is unbounded or a bound does not fit an `i64`.
fn interval(v: &Term, unary: &[&Term]) -> Option<(i64, i64)> {
    let (mut lo, mut hi): (Option<i64>, Option<i64>) = (None, None);
    let mut tighten = |l: Option<i64>, h: Option<i64>| {
        if let Some(l) = l {
            lo = Some(lo.map_or(l, |x: i64| x.max(l)));
        }
        if let Some(h) = h {
            hi = Some(hi.map_or(h, |x: i64| x.min(h)));
        }
    };
    let mut stack: Vec<(&Term, bool)> = unary.iter().map(|c| (*c, true)).collect();
    while let Some((c, pos)) = stack.pop() {
        let Kind::App(op, args) = c.kind() else { continue };
        let side = |a: &Term, b: &Term| -> Option<(bool, i64)> {
            // (true, k) for `x op k`, (false, k) for `k op x`.
            if a == v {
                Some((true, b.as_int()?.to_i64()?))
            } else if b == v {
                Some((false, a.as_int()?.to_i64()?))
            } else {
                None
            }
        };
        match (op, pos) {
            (Op::And, true) => stack.extend(args.iter().map(|a| (a, true))),
            (Op::Or, false) => stack.extend(args.iter().map(|a| (a, false))),
            (Op::Not, _) => stack.push((&args[0], !pos)),
            (Op::Eq, true) => {
                if let Some((_, k)) = side(&args[0], &args[1]) {
                    tighten(Some(k), Some(k));
                }
            }
            (Op::Le | Op::Lt, _) => {
                let Some((x_left, k)) = side(&args[0], &args[1]) else { continue };
                let strict = *op == Op::Lt;
                // Normalise to the constraint that holds: `x ≤ k`, `x ≥ k`, with strictness.
                let (upper, strict) = match (x_left, pos) {
                    (true, true) => (true, strict),    // x < k / x ≤ k
                    (true, false) => (false, !strict), // x ≥ k / x > k
                    (false, true) => (false, strict),  // k < x / k ≤ x
                    (false, false) => (true, !strict), // x ≤ k / x < k
                };
                match (upper, strict) {
                    (true, false) => tighten(None, Some(k)),
                    (true, true) => tighten(None, Some(k.checked_sub(1)?)),
                    (false, false) => tighten(Some(k), None),
                    (false, true) => tighten(Some(k.checked_add(1)?), None),
                }
            }
            _ => {}
        }
    }
    Some((lo?, hi?))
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
