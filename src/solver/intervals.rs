//! Interval reasoning before Z3: a query that is false whatever values its integer variables
//! take within their bounds on the path is `Unsat`, without Z3. It exists for the side
//! conditions of float arithmetic (`float_ops`): whether `n·n + 2n` stays an integer within
//! 2^24 is nonlinear, Z3 may not decide it at all (hunt7 006: `(+ (* n 2.0) (* n n))` with
//! n ∈ 0..4000 ran for 400 s), while the bounds decide it at once (4000² + 8000 < 2^24).
//!
//! Each numeric subterm gets an interval (exact rational bounds, a side unbounded where
//! unknown) and whether it is surely an integer; each Boolean one a three-valued truth. Every
//! rule over-approximates (an unknown operator is "anything of its sort"), so `Some(false)`
//! for the query holds on every point of the bounds, which hold on the path: `Unsat` is sound.
//! The layer never answers `Sat` (a point of the intervals need not satisfy the path's other
//! conjuncts). Evaluation visits at most [`MAX_NODES`] distinct subterms and recurses at most
//! [`MAX_DEPTH`] deep; past either the query goes on to the inner solver.

use super::summary::Summary;
use super::{PathCond, SatResult, Solver, SolverStats};
use crate::term::{Kind, Model, Op, Sort, Term};
use num::{BigRational, Signed, Zero};
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// At most this many distinct subterms are evaluated per query.
const MAX_NODES: usize = 4096;
/// Bounds of more bits than this make a product unbounded.
const MAX_BOUND_BITS: u64 = 1 << 14;
/// At most this deep a recursion over a query's subterms.
const MAX_DEPTH: usize = 256;

/// The values a numeric term may take: `lo ≤ t ≤ hi` (`None`: unbounded), and whether `t` is
/// an integer on every point.
#[derive(Clone, Debug)]
struct Iv {
    lo: Option<BigRational>,
    hi: Option<BigRational>,
    int: bool,
}

impl Iv {
    fn top(int: bool) -> Iv {
        Iv { lo: None, hi: None, int }
    }
    fn point(v: BigRational) -> Iv {
        let int = v.is_integer();
        Iv { lo: Some(v.clone()), hi: Some(v), int }
    }
    fn hull(a: Iv, b: Iv) -> Iv {
        let lo = match (a.lo, b.lo) {
            (Some(x), Some(y)) => Some(x.min(y)),
            _ => None,
        };
        let hi = match (a.hi, b.hi) {
            (Some(x), Some(y)) => Some(x.max(y)),
            _ => None,
        };
        Iv { lo, hi, int: a.int && b.int }
    }
    fn neg(self) -> Iv {
        Iv { lo: self.hi.map(|x| -x), hi: self.lo.map(|x| -x), int: self.int }
    }
    fn add(self, o: Iv) -> Iv {
        let add = |a: Option<BigRational>, b: Option<BigRational>| Some(a? + b?);
        Iv { lo: add(self.lo, o.lo), hi: add(self.hi, o.hi), int: self.int && o.int }
    }
    fn mul(self, o: Iv) -> Iv {
        let int = self.int && o.int;
        let (Some(a), Some(b), Some(c), Some(d)) = (self.lo, self.hi, o.lo, o.hi) else {
            return Iv::top(int);
        };
        // Bounds squared again and again grow without bound (2^k bits after k squarings):
        // past `MAX_BOUND_BITS` a product is unbounded, which over-approximates it.
        if [&a, &b, &c, &d].iter().any(|x| x.numer().bits() + x.denom().bits() > MAX_BOUND_BITS) {
            return Iv::top(int);
        }
        let ps = [&a * &c, &a * &d, &b * &c, &b * &d];
        let lo = ps.iter().min().cloned();
        let hi = ps.iter().max().cloned();
        Iv { lo, hi, int }
    }
    /// Surely below `o` (`strict`) or at most `o`: `Some(true)`; surely not: `Some(false)`.
    fn cmp(&self, o: &Iv, strict: bool) -> Option<bool> {
        let before = |x: &Option<BigRational>, y: &Option<BigRational>, strict: bool| match (x, y) {
            (Some(x), Some(y)) => Some(if strict { x < y } else { x <= y }),
            _ => None,
        };
        if before(&self.hi, &o.lo, strict) == Some(true) {
            return Some(true);
        }
        // Not below: o ≤ self everywhere (for `<`) or o < self everywhere (for `≤`).
        if before(&o.hi, &self.lo, !strict) == Some(true) {
            return Some(false);
        }
        None
    }
}

/// The evaluation of one query over one summary's bounds.
struct Eval<'a> {
    s: &'a Summary,
    nums: FxHashMap<u64, Iv>,
    bools: FxHashMap<u64, Option<bool>>,
    visited: usize,
}

impl Eval<'_> {
    /// Whether another subterm may be visited at `depth` (counts it).
    fn room(&mut self, depth: usize) -> bool {
        self.visited += 1;
        depth < MAX_DEPTH && self.visited <= MAX_NODES
    }

    fn num(&mut self, t: &Term, depth: usize) -> Iv {
        let int = t.sort() == Sort::Int;
        if let Some(i) = t.as_int() {
            return Iv::point(BigRational::from_integer(i.clone()));
        }
        if let Some(r) = t.as_real() {
            return Iv::point(r.clone());
        }
        if let Some(v) = self.nums.get(&t.id()) {
            return v.clone();
        }
        if !self.room(depth) {
            return Iv::top(int);
        }
        let d = depth + 1;
        let v = match t.kind() {
            Kind::Var(_) if int => match self.s.var(t.id()) {
                Some(i) => Iv {
                    lo: i.lo.map(|x| BigRational::from_integer(x.into())),
                    hi: i.hi.map(|x| BigRational::from_integer(x.into())),
                    int: true,
                },
                None => Iv::top(true),
            },
            Kind::App(op, args) => match (op, &args[..]) {
                (Op::Add, _) if !args.is_empty() => {
                    let mut acc = Iv::point(BigRational::zero());
                    for a in args.iter() {
                        let x = self.num(a, d);
                        acc = acc.add(x);
                    }
                    acc
                }
                (Op::Mul, _) if !args.is_empty() => {
                    let mut acc = Iv::point(BigRational::from_integer(1.into()));
                    for a in args.iter() {
                        let x = self.num(a, d);
                        acc = acc.mul(x);
                    }
                    acc
                }
                (Op::Sub, [a, b]) => {
                    let x = self.num(a, d);
                    let y = self.num(b, d);
                    x.add(y.neg())
                }
                (Op::Neg, [a]) => self.num(a, d).neg(),
                (Op::ToReal, [a]) => self.num(a, d),
                (Op::Div, [a, b]) => match b.as_real().filter(|k| !k.is_zero()) {
                    Some(k) => {
                        let x = self.num(a, d);
                        let inv = BigRational::from_integer(1.into()) / k;
                        Iv { int: false, ..x.mul(Iv::point(inv)) }
                    }
                    None => Iv::top(false),
                },
                (Op::Floor, [a]) => {
                    let x = self.num(a, d);
                    Iv { lo: x.lo.map(|v| v.floor()), hi: x.hi.map(|v| v.floor()), int: true }
                }
                (Op::FloorMod, [_, b]) => match b.as_int().filter(|k| k.is_positive()) {
                    Some(k) => {
                        Iv { lo: Some(BigRational::zero()), hi: Some(BigRational::from_integer(k - 1)), int: true }
                    }
                    None => Iv::top(true),
                },
                (Op::Ite, [c, a, b]) => match self.boolean(c, d) {
                    Some(true) => self.num(a, d),
                    Some(false) => self.num(b, d),
                    None => {
                        let x = self.num(a, d);
                        let y = self.num(b, d);
                        Iv::hull(x, y)
                    }
                },
                (Op::StrLen, _) => Iv { lo: Some(BigRational::zero()), hi: None, int: true },
                _ => Iv::top(int),
            },
            _ => Iv::top(int),
        };
        self.nums.insert(t.id(), v.clone());
        v
    }

    fn boolean(&mut self, t: &Term, depth: usize) -> Option<bool> {
        if let Some(b) = t.as_bool() {
            return Some(b);
        }
        if let Some(v) = self.bools.get(&t.id()) {
            return *v;
        }
        if !self.room(depth) {
            return None;
        }
        let d = depth + 1;
        let v = match t.kind() {
            Kind::App(op, args) => match (op, &args[..]) {
                (Op::Not, [a]) => self.boolean(a, d).map(|b| !b),
                (Op::And, _) => {
                    let mut all = Some(true);
                    for a in args.iter() {
                        match self.boolean(a, d) {
                            Some(false) => {
                                all = Some(false);
                                break;
                            }
                            None => all = None,
                            Some(true) => {}
                        }
                    }
                    all
                }
                (Op::Or, _) => {
                    let mut any = Some(false);
                    for a in args.iter() {
                        match self.boolean(a, d) {
                            Some(true) => {
                                any = Some(true);
                                break;
                            }
                            None => any = None,
                            Some(false) => {}
                        }
                    }
                    any
                }
                (Op::Ite, [c, a, b]) if t.sort() == Sort::Bool => match self.boolean(c, d) {
                    Some(true) => self.boolean(a, d),
                    Some(false) => self.boolean(b, d),
                    None => {
                        let (x, y) = (self.boolean(a, d), self.boolean(b, d));
                        if x == y {
                            x
                        } else {
                            None
                        }
                    }
                },
                (Op::Lt | Op::Le, [a, b]) if is_number(a) => {
                    let x = self.num(a, d);
                    let y = self.num(b, d);
                    x.cmp(&y, *op == Op::Lt)
                }
                (Op::Eq, [a, b]) if is_number(a) => self.num_eq(a, b, d),
                (Op::Eq, [a, b]) if a.sort() == Sort::Bool => match (self.boolean(a, d), self.boolean(b, d)) {
                    (Some(x), Some(y)) => Some(x == y),
                    _ => None,
                },
                _ => None,
            },
            _ => None,
        };
        self.bools.insert(t.id(), v);
        v
    }

    /// `a = b` of numbers: decided when both are one same point, or their intervals are
    /// disjoint, or it is the integrality test `floor(x) = x` of a surely integral `x`.
    fn num_eq(&mut self, a: &Term, b: &Term, d: usize) -> Option<bool> {
        for (f, x) in [(a, b), (b, a)] {
            if floor_of(f).is_some_and(|z| z.id() == x.id()) && self.num(x, d).int {
                return Some(true);
            }
        }
        let x = self.num(a, d);
        let y = self.num(b, d);
        if x.cmp(&y, true) == Some(true) || y.cmp(&x, true) == Some(true) {
            return Some(false);
        }
        match (&x.lo, &x.hi, &y.lo, &y.hi) {
            (Some(a), Some(b), Some(c), Some(e)) if a == b && c == e => Some(a == c),
            _ => None,
        }
    }
}

fn is_number(t: &Term) -> bool {
    matches!(t.sort(), Sort::Int | Sort::Real)
}

/// `z` if `t` is `floor(z)` or `to_real(floor(z))`.
fn floor_of(t: &Term) -> Option<&Term> {
    match t.kind() {
        Kind::App(Op::ToReal, args) if args.len() == 1 => floor_of(&args[0]),
        Kind::App(Op::Floor, args) if args.len() == 1 => Some(&args[0]),
        _ => None,
    }
}

/// Whether `q` is false on every point of the bounds `s` gives its variables.
pub(super) fn surely_false(s: &Summary, q: &Term) -> bool {
    let mut e = Eval { s, nums: FxHashMap::default(), bools: FxHashMap::default(), visited: 0 };
    e.boolean(q, 0) == Some(false)
}

/// The layer: [`surely_false`] before the inner solver.
pub struct Intervals<S> {
    inner: S,
    own_answer: bool,
    unsat: u64,
}

impl<S: Solver> Intervals<S> {
    pub fn new(inner: S) -> Self {
        Intervals { inner, own_answer: false, unsat: 0 }
    }
}

impl<S: Solver> Solver for Intervals<S> {
    fn check(&mut self, pc: &PathCond, q: &Term, hint: Option<&Arc<Model>>) -> SatResult {
        if surely_false(&pc.summary(), q) {
            self.own_answer = true;
            self.unsat += 1;
            return SatResult::Unsat;
        }
        self.own_answer = false;
        self.inner.check(pc, q, hint)
    }

    fn stats(&self) -> SolverStats {
        let mut s = self.inner.stats();
        s.interval_unsat = self.unsat;
        s
    }

    fn take_core(&mut self) -> Option<Vec<u64>> {
        if self.own_answer {
            return None;
        }
        self.inner.take_core()
    }
}

#[cfg(test)]
mod tests {
    use super::surely_false;
    use crate::solver::PathCond;
    use crate::term::{eval_bool, Const, Model, Sort, Term};
    use crate::test_rng::Rng;
    use num::{BigInt, BigRational};

    fn num(r: &mut Rng, vs: &[Term], depth: u32) -> Term {
        let leaf = |r: &mut Rng| match r.below(3) {
            0 => Term::int(BigInt::from(r.below(9) as i64 - 4)),
            _ => vs[r.below(vs.len() as u64) as usize].clone(),
        };
        if depth == 0 || r.below(4) == 0 {
            return leaf(r);
        }
        let a = num(r, vs, depth - 1);
        let b = num(r, vs, depth - 1);
        match r.below(7) {
            0 => Term::add(&a, &b),
            1 => Term::sub(&a, &b),
            2 => Term::mul(&a, &b),
            3 => Term::neg(&a),
            4 => Term::floor_mod(&a, &Term::int(BigInt::from(1 + r.below(5) as i64))),
            5 => Term::ite(&boolean(r, vs, depth - 1), &a, &b),
            _ => Term::mul(&a, &a),
        }
    }

    /// A Real term over the integers: halves, floors and integrality tests.
    fn real(r: &mut Rng, vs: &[Term], depth: u32) -> Term {
        let x = crate::term::to_real(&num(r, vs, depth));
        match r.below(3) {
            0 => Term::div(&x, &Term::real(BigRational::new(2.into(), 1.into()))),
            1 => Term::add(&x, &Term::real(BigRational::new(1.into(), 2.into()))),
            _ => x,
        }
    }

    fn boolean(r: &mut Rng, vs: &[Term], depth: u32) -> Term {
        if depth == 0 || r.below(3) == 0 {
            return match r.below(4) {
                0 => Term::le(&num(r, vs, 2), &num(r, vs, 2)),
                1 => Term::lt(&num(r, vs, 2), &num(r, vs, 2)),
                2 => Term::eq(&num(r, vs, 2), &num(r, vs, 2)),
                _ => {
                    let x = real(r, vs, 2);
                    Term::eq(&crate::term::to_real(&Term::floor(&x)), &x)
                }
            };
        }
        let a = boolean(r, vs, depth - 1);
        let b = boolean(r, vs, depth - 1);
        match r.below(3) {
            0 => Term::and(&a, &b),
            1 => Term::or(&a, &b),
            _ => Term::not(&a),
        }
    }

    /// Against brute force: whatever the layer calls surely false is false on every point of
    /// the bounds, and it decides a fair share of the queries that are.
    #[test]
    fn surely_false_is_false_on_every_point() {
        let vs: Vec<Term> = (0..2).map(|i| Term::var(&format!("iv{i}"), Sort::Int)).collect();
        let mut r = Rng(0x1e7e7a15);
        let (mut decided, mut false_everywhere) = (0, 0);
        for _ in 0..3000 {
            let bounds: Vec<(i64, i64)> = (0..2)
                .map(|_| {
                    let lo = r.below(11) as i64 - 5;
                    (lo, lo + r.below(6) as i64)
                })
                .collect();
            let mut pc = PathCond::new();
            for (v, (lo, hi)) in vs.iter().zip(&bounds) {
                pc = pc.and(Term::le(&Term::int(BigInt::from(*lo)), v));
                pc = pc.and(Term::le(v, &Term::int(BigInt::from(*hi))));
            }
            let q = boolean(&mut r, &vs, 3);
            let mut all_false = true;
            for a in bounds[0].0..=bounds[0].1 {
                for b in bounds[1].0..=bounds[1].1 {
                    let mut m = Model::default();
                    m.values.insert("iv0".into(), Const::Int(a.into()));
                    m.values.insert("iv1".into(), Const::Int(b.into()));
                    all_false &= eval_bool(&q, &m) == Some(false);
                }
            }
            let sure = surely_false(&pc.summary(), &q);
            assert!(!sure || all_false, "{q} under {bounds:?}: called surely false, but true somewhere");
            decided += usize::from(sure);
            false_everywhere += usize::from(all_false);
        }
        assert!(decided * 3 > false_everywhere, "decided {decided} of {false_everywhere}");
    }

    /// hunt7 006's side condition: `n·n + 2n` an integer within 2^24 for n ∈ 0..4000 (and not
    /// for n ∈ 0..5000, where it is false for some n: then the layer must not answer).
    #[test]
    fn the_float_side_condition_of_a_bounded_square() {
        let n = Term::var("n", Sort::Int);
        let check = |hi: i64| {
            let pc = PathCond::new()
                .and(Term::le(&Term::int(BigInt::from(0)), &n))
                .and(Term::le(&n, &Term::int(BigInt::from(hi))));
            let r = Term::add(
                &Term::mul(&crate::term::to_real(&n), &Term::real(BigRational::from_integer(2.into()))),
                &crate::term::to_real(&Term::mul(&n, &n)),
            );
            let bound = Term::real(BigRational::from_integer(BigInt::from(1) << 24));
            let ok = Term::and(
                &Term::eq(&crate::term::to_real(&Term::floor(&r)), &r),
                &Term::and(&Term::le(&Term::neg(&bound), &r), &Term::le(&r, &bound)),
            );
            surely_false(&pc.summary(), &Term::not(&ok))
        };
        assert!(check(4000));
        assert!(!check(5000));
    }
}
