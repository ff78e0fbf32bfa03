//! Float arithmetic on the engine's values, as SBCL computes it (`floats.rs` rounds): a
//! rational operand is first converted to the float's format (CLHS float contagion, as SBCL
//! does: `(+ 1/3 0.5)` is `(+ 0.33333334 0.5)`), a single float operand to double where the
//! other is double, then the exact result is rounded to the nearest binary value. Concrete
//! operands, and ite trees of constants (merged states, a float chosen by a symbolic `if`),
//! are computed exactly, each combination of leaves on its own (at most [`MAX_LEAVES`]).
//! Other symbolic operands get the exact result only where rounding provably changes nothing
//! (an integer result within the format's 2^p, Sterbenz's lemma, a zero operand, a product or
//! quotient by a concrete power of two whose result stays normal); where that is not proved,
//! the operands' values on the path are enumerated (`values_of`, up to 64) and each computed
//! concretely; anywhere else the path gets an `unsupported` violation, never a silently
//! different value. `floor`/`mod` follow SBCL's steps ([`floor_exact`]), the other division
//! functions a sufficient test ([`quotient_exact`]); a symbolic float only by 1, where the
//! remainder is exact ([`remainder_exact_by_one`]). seecer has no negative zero: an operation
//! whose SBCL result is `-0.0` is `unsupported` too.

use super::floats::{self, Rounded};
use super::interp::Executor;
use super::state::State;
use super::value::{FloatFormat, Value};
use super::ViolationKind;
use crate::solver::SatResult;
use crate::term::{Kind, Op, Sort, Term};
use num::{BigInt, BigRational, One, Signed, Zero};

/// The arithmetic operations with a rounded result.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FloatOp {
    Add,
    Sub,
    Mul,
    Div,
}

impl FloatOp {
    fn name(self) -> &'static str {
        match self {
            FloatOp::Add => "+",
            FloatOp::Sub => "-",
            FloatOp::Mul => "*",
            FloatOp::Div => "/",
        }
    }
}

/// At most this many combinations of ite leaves are computed one by one.
const MAX_LEAVES: usize = 64;

/// A failed float operation: the violation SBCL's error (or seecer's `unsupported`) becomes.
type Failure = (ViolationKind, String);

fn unsupported(what: String) -> Failure {
    (ViolationKind::Unsupported, what)
}

fn format_name(f: FloatFormat) -> &'static str {
    match f {
        FloatFormat::Single => "single-float",
        FloatFormat::Double => "double-float",
    }
}

/// The value of a numeric constant term.
fn rational(t: &Term) -> Option<BigRational> {
    match (t.as_int(), t.as_real()) {
        (Some(i), _) => Some(BigRational::from_integer(i.clone())),
        (_, Some(r)) => Some(r.clone()),
        _ => None,
    }
}

/// The leaves of `t` if it is a constant or an ite tree of constants: each leaf's value and
/// the condition under which `t` is it. `None` past `MAX_LEAVES` leaves or for any other term.
fn leaves(t: &Term) -> Option<Vec<(Term, BigRational)>> {
    let mut out = Vec::new();
    let mut todo = vec![(Term::bool(true), t.clone())];
    while let Some((c, t)) = todo.pop() {
        if let Some(r) = rational(&t) {
            out.push((c, r));
        } else if let Kind::App(Op::Ite, args) = t.kind() {
            let [k, a, b] = &args[..] else { return None };
            todo.push((Term::and(&c, &Term::not(k)), b.clone()));
            todo.push((Term::and(&c, k), a.clone()));
        } else {
            return None;
        }
        if out.len() + todo.len() > MAX_LEAVES {
            return None;
        }
    }
    Some(out)
}

/// `x`, the value of a number of kind `from` (`None`: a rational), converted to format `f` as
/// SBCL's `coerce` does: a single float to double exactly, else the nearest binary value.
pub fn convert(x: &BigRational, from: Option<FloatFormat>, f: FloatFormat) -> Result<BigRational, Failure> {
    if from == Some(f) || (from == Some(FloatFormat::Single) && f == FloatFormat::Double) {
        return Ok(x.clone());
    }
    // A double to single is the hardware's nearest; a rational is SBCL's `float-ratio`.
    let rounded = if from.is_some() { floats::round(x, f) } else { floats::from_rational(x, f) };
    match rounded {
        Rounded::Overflow => Err((
            ViolationKind::Error,
            format!("floating-point-overflow: {x} is too large for a {}", format_name(f)),
        )),
        // SBCL's conversion of a rational below the least normal float is not always the
        // nearest subnormal (it reads 1e-45 as 0.0).
        Rounded::Finite { value, tiny: true } if &value != x => Err(unsupported(format!(
            "converting {x} to a {}: below the least normal float, where SBCL's conversion is not always the nearest binary value",
            format_name(f)
        ))),
        Rounded::Finite { value, .. } => Ok(value),
    }
}

/// `x op y` of two numbers of kinds `fx`, `fy` in format `f` (the wider of the floats), as
/// SBCL computes it; `Err` for SBCL's error or a `-0.0` result.
pub fn compute(
    op: FloatOp,
    x: &BigRational,
    fx: Option<FloatFormat>,
    y: &BigRational,
    fy: Option<FloatFormat>,
    f: FloatFormat,
) -> Result<BigRational, Failure> {
    let x = convert(x, fx, f)?;
    let y = convert(y, fy, f)?;
    let exact = match op {
        FloatOp::Add => &x + &y,
        FloatOp::Sub => &x - &y,
        FloatOp::Mul => &x * &y,
        FloatOp::Div if y.is_zero() => {
            return Err((ViolationKind::DivisionByZero, "division by zero".into()));
        }
        FloatOp::Div => &x / &y,
    };
    let show = |v: &BigRational| floats::print_float(v, f).unwrap_or_else(|| v.to_string());
    let shown = || format!("`({} {} {})` in {}", op.name(), show(&x), show(&y), format_name(f));
    match floats::round(&exact, f) {
        Rounded::Overflow => Err((ViolationKind::Error, format!("floating-point-overflow: {}", shown()))),
        Rounded::Finite { value, .. } => {
            // IEEE's sign of a zero result: of the exact value when it underflowed, else
            // negative only for a product or quotient of a zero and a negative number.
            let negative_zero = value.is_zero()
                && if !exact.is_zero() {
                    exact.is_negative()
                } else {
                    match op {
                        FloatOp::Add | FloatOp::Sub => false,
                        FloatOp::Mul => x.is_negative() || y.is_negative(),
                        FloatOp::Div => y.is_negative(),
                    }
                };
            if negative_zero {
                return Err(unsupported(format!("{} is -0.0: seecer does not model negative zero", shown())));
            }
            Ok(value)
        }
    }
}

/// Whether floor, ceiling, truncate, round, mod and rem of `x` by `y` (binary values of `f`,
/// `y` nonzero) give their exact values under SBCL's algorithm: it truncates the rounded
/// float quotient, then takes `x - q*y` in floats and adjusts by `±y` (`floor`, `ceiling`,
/// `round` against `|y|/2`). That is exact when the rounded quotient truncates to the exact
/// one and every `q*y` and `x - q*y` it may form (q = t-1, t, t+1) is a binary value, as is
/// `|y|/2`. With `quotient`, the exact quotient must be one too (the compiled `round` divides
/// first).
pub fn quotient_exact(x: &BigRational, y: &BigRational, f: FloatFormat, quotient: bool) -> bool {
    if y.is_zero() {
        return true; // the division-by-zero check reports it
    }
    let xy = x / y;
    let Rounded::Finite { value, .. } = floats::round(&xy, f) else { return false };
    let t = xy.trunc();
    if value.trunc() != t || (quotient && value != xy) {
        return false;
    }
    let ok = |r: &BigRational| floats::representable(r, f);
    let one = BigRational::one();
    [&t - &one, t.clone(), &t + &one].iter().all(|q| ok(q) && ok(&(q * y)) && ok(&(x - q * y)))
        && ok(&(y.abs() / BigRational::from_integer(2.into())))
}

/// Whether `floor` and `mod` of `x` by `y` (binary values of `f`, `y` nonzero) give their
/// exact values (quotient and remainder) under SBCL's algorithm, followed step by step:
/// `truncate` the rounded quotient to `t`, the remainder `x - t·y` (the product and the
/// difference each rounded), and when that is nonzero and `x` of the other sign than `y`,
/// `t - 1` and the remainder `+ y` (rounded). Precise where [`quotient_exact`] (for every
/// division function) is only sufficient: `(mod 1e-9 1)` is exact, though `1e-9 + 1` is not
/// a float.
pub fn floor_exact(x: &BigRational, y: &BigRational, f: FloatFormat) -> bool {
    if y.is_zero() {
        return true; // the division-by-zero check reports it
    }
    let r = |v: &BigRational| match floats::round(v, f) {
        Rounded::Finite { value, .. } => Some(value),
        Rounded::Overflow => None,
    };
    let steps = || -> Option<(BigRational, BigRational)> {
        let t = BigRational::from_integer(r(&(x / y))?.trunc().to_integer());
        let rem = r(&(x - r(&(&t * y))?))?;
        if !rem.is_zero() && if y.is_negative() { x.is_positive() } else { x.is_negative() } {
            Some((t - BigRational::one(), r(&(rem + y))?))
        } else {
            Some((t, rem))
        }
    };
    let Some((q, rem)) = steps() else { return false };
    let exact_q = (x / y).floor();
    rem == x - &exact_q * y && q == exact_q
}

/// `base^power` in format `f` where every partial product is exact (then SBCL's repeated
/// squaring and seecer's repeated multiplication agree), else `None`.
pub fn expt_exact(base: &BigRational, power: u32, f: FloatFormat) -> Option<BigRational> {
    let r = num::pow(base.clone(), power as usize);
    floats::representable(&r, f).then_some(r)
}

/// Where the remainder of a binary float `x` by 1 is itself a binary value of `x`'s format, as
/// a condition on `x` (a real term). `x - trunc(x)` (`truncate`, `rem`) and `x - round(x)`
/// (`round`, within ±1/2) only drop integer bits, so they always are. `x - floor(x)` (`mod`,
/// and through it `floor`'s and `ceiling`'s second values) is `1 + x` for `x` in (−1/2, 0),
/// which needs bits below `x`'s: SBCL rounds it (`(mod -1e-9 1)` is 1.0); outside that
/// interval, or for an integral `x`, it is exact (for `x` ≤ −1/2 the result lies in (0, 1/2],
/// on a grid as fine as `x`'s). `floor`'s quotient is an integer and always exact.
/// (review7 F1: `mod` of a symbolic float was taken as exact.)
fn remainder_exact_by_one(name: &str, x: &Term) -> Term {
    let half = Term::real(BigRational::new(1.into(), 2.into()));
    let zero = Term::real(BigRational::zero());
    let integral = Term::eq(&crate::term::to_real(&Term::floor(x)), x);
    match name {
        "mod" => Term::or(&Term::or(&Term::le(&zero, x), &Term::le(x, &Term::neg(&half))), &integral),
        _ => Term::bool(true),
    }
}

/// Whether `v` is ±2^k.
fn power_of_two(v: &BigRational) -> bool {
    let m = v.numer().abs() * v.denom();
    (v.numer().abs().is_one() || v.denom().is_one()) && !m.is_zero() && (&m & (&m - BigInt::one())).is_zero()
}

/// `|t|` within `2^p` and integral: a number every format-`f` rounding leaves as it is.
fn small_integer(t: &Term, f: FloatFormat) -> Term {
    let (p, _, _) = floats::params(f);
    let bound = BigInt::one() << (p as usize);
    let within = Term::and(&Term::le(&Term::int(-bound.clone()), t), &Term::le(t, &Term::int(bound)));
    match t.sort() {
        Sort::Int => within,
        _ => Term::and(&Term::eq(&crate::term::to_real(&Term::floor(t)), t), &within),
    }
}

impl Executor<'_> {
    /// `a op b` where `a` or `b` is a float (the caller checked a nonzero divisor for `/`).
    pub(in crate::engine) fn float_binary(
        &mut self,
        st: &mut State,
        op: FloatOp,
        a: &Value,
        b: &Value,
    ) -> Option<Value> {
        let (fa, fb) = (a.float_format(), b.float_format());
        let (x, y) = (a.scalar()?, b.scalar()?);
        let f = match (fa, fb) {
            (Some(f), Some(g)) => f.max(g),
            (Some(f), None) | (None, Some(f)) => f,
            // Rationals: exact (not reached from the interpreter, which calls this for floats).
            (None, None) => {
                return Some(Value::Scalar(match op {
                    FloatOp::Add => Term::add(x, y),
                    FloatOp::Sub => Term::sub(x, y),
                    FloatOp::Mul => Term::mul(x, y),
                    FloatOp::Div => Term::div(x, y),
                }))
            }
        };
        let compute2 = |v: &[BigRational]| compute(op, &v[0], fa, &v[1], fb, f);
        if let Some(combos) = combos(&[x, y]) {
            return Some(Value::Float(self.by_cases(st, combos, compute2)?, f));
        }
        // Symbolic: the exact result, where rounding provably does nothing.
        let (x_orig, y_orig) = (x, y);
        let (x, cx) = self.exact_conversion(a, f);
        let (y, cy) = self.exact_conversion(b, f);
        let zero = Term::real(BigRational::zero());
        let is = |t: &Term, v: i64| Term::eq(t, &Term::real(BigRational::from_integer(v.into())));
        // x·2^k is exact for a concrete power of two k, where the result stays normal (or is
        // zero: its sign is checked apart).
        let normal = |r: &Term| {
            let lo = Term::real(floats::least_normal(f));
            let hi = Term::real(BigRational::from_integer(BigInt::one() << (floats::params(f).2 as usize)));
            let abs = Term::ite(&Term::lt(r, &zero), &Term::neg(r), r);
            Term::or(&is(r, 0), &Term::and(&Term::le(&lo, &abs), &Term::le(&abs, &hi)))
        };
        let scale = |t: &Term, r: &Term| match t.as_real().map(power_of_two) {
            Some(true) => normal(r),
            _ => Term::bool(false),
        };
        let nonneg = |t: &Term| Term::le(&zero, t);
        let (r, exact) = match op {
            FloatOp::Add | FloatOp::Sub => {
                let r = if op == FloatOp::Add { Term::add(&x, &y) } else { Term::sub(&x, &y) };
                // Sterbenz: x - y is exact when y/2 ≤ x ≤ 2y (both of one sign).
                let y2 = if op == FloatOp::Add { Term::neg(&y) } else { y.clone() };
                let two = Term::real(BigRational::from_integer(2.into()));
                let half = |t: &Term| Term::div(t, &two);
                let sterbenz = Term::or(
                    &Term::and(&Term::le(&half(&y2), &x), &Term::le(&x, &Term::mul(&two, &y2))),
                    &Term::and(&Term::le(&Term::mul(&two, &y2), &x), &Term::le(&x, &half(&y2))),
                );
                let c = [small_integer(&r, f), is(&x, 0), is(&y, 0), sterbenz]
                    .iter()
                    .fold(Term::bool(false), |a, b| Term::or(&a, b));
                (r, c)
            }
            FloatOp::Mul => {
                let r = Term::mul(&x, &y);
                let c =
                    Term::or(&Term::or(&small_integer(&r, f), &scale(&x, &r)), &Term::or(&scale(&y, &r), &is(&r, 0)));
                let sign = Term::or(&Term::not(&is(&r, 0)), &Term::and(&nonneg(&x), &nonneg(&y)));
                (r, Term::and(&c, &sign))
            }
            FloatOp::Div => {
                let r = Term::div(&x, &y);
                let c = Term::or(&Term::or(&small_integer(&r, f), &scale(&y, &r)), &is(&x, 0));
                let sign = Term::or(&Term::not(&is(&x, 0)), &Term::lt(&zero, &y));
                (r, Term::and(&c, &sign))
            }
        };
        let ok = Term::and(&Term::and(&cx, &cy), &exact);
        if !self.proved(st, &ok) {
            if let Some(combos) = self.values_of(st, &[x_orig, y_orig]) {
                return Some(Value::Float(self.by_cases(st, combos, compute2)?, f));
            }
        }
        let msg = format!(
            "`{}` of symbolic floats where SBCL's rounding may change the exact value (seecer rounds concrete floats only) or give -0.0",
            op.name()
        );
        if !self.require(st, ok, ViolationKind::Unsupported, &msg) {
            return None;
        }
        Some(Value::Float(r, f))
    }

    /// `(- a)` of a float: exact, but `-0.0` (of `0.0`) is not modelled.
    pub(in crate::engine) fn float_neg(&mut self, st: &mut State, a: &Value, f: FloatFormat) -> Option<Value> {
        let x = a.scalar()?;
        let ok = Term::not(&Term::eq(x, &Term::real(BigRational::zero())));
        if !self.require(st, ok, ViolationKind::Unsupported, "`(- 0.0)` is -0.0: seecer does not model negative zero") {
            return None;
        }
        Some(Value::Float(Term::neg(x), f))
    }

    /// The value of `v` in format `f` and when it converts exactly (a float of `f` or a
    /// single float to double always; a rational or a double float to single where it is an
    /// integer within `2^p`).
    fn exact_conversion(&self, v: &Value, f: FloatFormat) -> (Term, Term) {
        let Some(t) = v.scalar() else { return (Term::bool(false), Term::bool(false)) };
        match v.float_format() {
            Some(g) if g == f || g == FloatFormat::Single => (t.clone(), Term::bool(true)),
            _ => (crate::term::to_real(t), small_integer(t, f)),
        }
    }

    /// `(float x)` in format `f`: SBCL's `coerce`.
    pub(in crate::engine) fn coerce_float(&mut self, st: &mut State, x: &Value, f: FloatFormat) -> Option<Value> {
        let t = x.scalar()?;
        let from = x.float_format();
        let conv = |v: &[BigRational]| convert(&v[0], from, f);
        if let Some(combos) = combos(&[t]) {
            return Some(Value::Float(self.by_cases(st, combos, conv)?, f));
        }
        let (t2, ok) = self.exact_conversion(x, f);
        if !self.proved(st, &ok) {
            if let Some(combos) = self.values_of(st, &[t]) {
                return Some(Value::Float(self.by_cases(st, combos, conv)?, f));
            }
        }
        let t = t2;
        let msg = format!(
            "`float` of a symbolic number that may not be an integer within 2^{} (SBCL rounds it; seecer rounds concrete numbers only)",
            floats::params(f).0
        );
        if !self.require(st, ok, ViolationKind::Unsupported, &msg) {
            return None;
        }
        Some(Value::Float(t, f))
    }

    /// Before `floor`, `ceiling`, `truncate`, `round`, `mod`, `rem` of `a` by `b` where either
    /// is a float: whether the exact quotient and remainder are SBCL's ([`quotient_exact`];
    /// `quotient`: the exact quotient must be a binary value too). Symbolic operands only with
    /// the divisor 1 (the one-argument forms) and where the remainder by 1 is exact
    /// ([`remainder_exact_by_one`]). False if the path ended (an `unsupported` violation
    /// everywhere).
    pub(in crate::engine) fn float_division_ok(
        &mut self,
        st: &mut State,
        name: &str,
        a: &Value,
        b: &Value,
        quotient: bool,
    ) -> bool {
        let (fa, fb) = (a.float_format(), b.float_format());
        let f = match (fa, fb) {
            (Some(f), Some(g)) => f.max(g),
            (Some(f), None) | (None, Some(f)) => f,
            (None, None) => return true,
        };
        let (Some(x), Some(y)) = (a.scalar(), b.scalar()) else { return true };
        let msg = format!(
            "`{name}` of floats where SBCL's rounded quotient or remainder may differ from the exact one (seecer models it only where they agree)"
        );
        let fine = |v: &[BigRational]| -> Result<BigRational, Failure> {
            let exact = match (convert(&v[0], fa, f), convert(&v[1], fb, f)) {
                (Ok(cx), Ok(cy)) if matches!(name, "mod" | "floor") && !quotient => {
                    cx == v[0] && cy == v[1] && floor_exact(&v[0], &v[1], f)
                }
                (Ok(cx), Ok(cy)) => cx == v[0] && cy == v[1] && quotient_exact(&v[0], &v[1], f, quotient),
                _ => false,
            };
            if exact {
                Ok(BigRational::zero())
            } else {
                Err(unsupported(msg.clone()))
            }
        };
        let (xr, cx) = self.exact_conversion(a, f);
        let one = Term::eq(y, &Term::real(BigRational::one()));
        let ok = Term::and(&Term::and(&cx, &one), &remainder_exact_by_one(name, &xr));
        let cases = match combos(&[x, y]) {
            Some(c) => Some(c),
            None if !self.proved(st, &ok) => self.values_of(st, &[x, y]),
            None => return true,
        };
        if let Some(cases) = cases {
            return self.by_cases(st, cases, fine).is_some();
        }
        self.require(st, ok, ViolationKind::Unsupported, &msg)
    }
}

impl Executor<'_> {
    /// Before `(expt base power)` of a float base (an integer power ≥ 0): where a partial
    /// product is inexact SBCL's repeated squaring may round differently from seecer's
    /// repeated multiplication (`(expt 1.1 5)` is 1.6105102, the product 1.6105101), so the
    /// exact power must be a binary value; a symbolic float base is `unsupported`.
    pub(in crate::engine) fn float_expt_ok(&mut self, st: &mut State, base: &Value, power: &Value) -> Option<()> {
        let Some(f) = base.float_format() else { return Some(()) };
        let msg = "`expt` of a float where a partial product rounds (SBCL squares repeatedly, seecer multiplies: the roundings may differ) or of a symbolic float";
        let (Some(bt), Some(pt)) = (base.scalar(), power.scalar()) else { return Some(()) };
        let (Some(lb), Some(lp)) = (leaves(bt), leaves(pt)) else {
            return self.require(st, Term::bool(false), ViolationKind::Unsupported, msg).then_some(());
        };
        for (cb, vb) in &lb {
            for (cp, vp) in &lp {
                let c = Term::and(cb, cp);
                // A power of 0 or ±1 is exact; of another base, past 4096 it over- or
                // underflows (and is not computed here).
                let fine = vb.is_zero()
                    || vb.abs() == BigRational::one()
                    || match num::ToPrimitive::to_u32(&vp.to_integer()) {
                        Some(p) if p <= 4096 && vp.is_integer() => expt_exact(vb, p, f).is_some(),
                        _ => false,
                    };
                if !fine
                    && c.as_bool() != Some(false)
                    && !self.require(st, Term::not(&c), ViolationKind::Unsupported, msg)
                {
                    return None;
                }
            }
        }
        Some(())
    }
}

impl Executor<'_> {
    /// Whether `ok` holds on every path through this state (no violation reported).
    fn proved(&mut self, st: &State, ok: &Term) -> bool {
        ok.as_bool() == Some(true)
            || st.known.contains(ok)
            || matches!(self.solver.check(&st.pc, &Term::not(ok), Some(&st.model)), SatResult::Unsat)
    }

    /// The values `ts` take together on this path, if there are at most `MAX_LEAVES`
    /// combinations (a symbolic integer of a small range): a model, then another excluding
    /// the values found, until none is left. Each with its condition (the terms equal those
    /// values): the conditions partition the path.
    fn values_of(&mut self, st: &State, ts: &[&Term]) -> Option<Vec<(Term, Vec<BigRational>)>> {
        let mut out = Vec::new();
        let mut excluded = Term::bool(true);
        while out.len() <= MAX_LEAVES {
            match self.solver.check(&st.pc, &excluded, Some(&st.model)) {
                SatResult::Sat(m) => {
                    let mut vals = Vec::new();
                    let mut same = Term::bool(true);
                    for t in ts {
                        let v = crate::term::eval(t, &m).and_then(|c| rational(&Term::constant(c)))?;
                        let k = match t.sort() {
                            Sort::Int => Term::int(v.to_integer()),
                            _ => Term::real(v.clone()),
                        };
                        same = Term::and(&same, &Term::eq(t, &k));
                        vals.push(v);
                    }
                    excluded = Term::and(&excluded, &Term::not(&same));
                    out.push((same, vals));
                }
                SatResult::Unsat => return Some(out),
                SatResult::Unknown(_) => return None,
            }
        }
        None
    }

    /// `compute` on each combination of values (under its condition); a failure is reported
    /// where its condition may hold. The result as one term (an ite of the values).
    fn by_cases(
        &mut self,
        st: &mut State,
        combos: Vec<(Term, Vec<BigRational>)>,
        compute: impl Fn(&[BigRational]) -> Result<BigRational, Failure>,
    ) -> Option<Term> {
        let mut cases = Vec::new();
        for (c, vals) in combos {
            if c.as_bool() == Some(false) {
                continue;
            }
            match compute(&vals) {
                Ok(v) => cases.push((c, v)),
                Err((kind, msg)) => {
                    if !self.require(st, Term::not(&c), kind, &msg) {
                        return None;
                    }
                }
            }
        }
        ite_of(cases)
    }
}

/// The combinations of the leaves of `ts` ([`leaves`]), each with its condition, if each is a
/// constant or an ite tree of constants and there are at most `MAX_LEAVES` combinations.
fn combos(ts: &[&Term]) -> Option<Vec<(Term, Vec<BigRational>)>> {
    let mut out = vec![(Term::bool(true), Vec::new())];
    for t in ts {
        let l = leaves(t)?;
        if out.len() * l.len() > MAX_LEAVES {
            return None;
        }
        out = out
            .iter()
            .flat_map(|(c, vs)| {
                l.iter().map(move |(d, v)| {
                    let mut vs = vs.clone();
                    vs.push(v.clone());
                    (Term::and(c, d), vs)
                })
            })
            .collect();
    }
    Some(out)
}

/// One term for the cases (conditions that partition the feasible paths, each with a value):
/// an ite chain, the last case the default. `None` if there is none.
fn ite_of(cases: Vec<(Term, BigRational)>) -> Option<Term> {
    let mut it = cases.into_iter().rev();
    let (_, last) = it.next()?;
    let mut t = Term::real(last);
    for (c, v) in it {
        t = Term::ite(&c, &Term::real(v), &t);
    }
    Some(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use FloatFormat::{Double, Single};

    fn r(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    fn f32r(x: f32) -> BigRational {
        BigRational::from_float(x).unwrap_or_default()
    }

    #[test]
    fn arithmetic_agrees_with_the_hardware() {
        let vals = [0.1f32, 0.2, 0.3, 1.0, 3.0, 1e30, 1e-30, 16777216.0, -2.5, 7.0, 1e-38, 3.4e38];
        for &x in &vals {
            for &y in &vals {
                for (op, want) in
                    [(FloatOp::Add, x + y), (FloatOp::Sub, x - y), (FloatOp::Mul, x * y), (FloatOp::Div, x / y)]
                {
                    let got = compute(op, &f32r(x), Some(Single), &f32r(y), Some(Single), Single);
                    match got {
                        Ok(v) => assert_eq!(v, f32r(want), "{x:e} {op:?} {y:e}"),
                        Err((kind, _)) => assert!(
                            want.is_infinite()
                                || (want == 0.0 && want.is_sign_negative()) && kind == ViolationKind::Unsupported,
                            "{x:e} {op:?} {y:e}: {want:e}"
                        ),
                    }
                }
            }
        }
        // Contagion: the integer is converted first, (+ 16777217 1.0) is 16777216 + 1.
        assert_eq!(compute(FloatOp::Add, &r(16777217, 1), None, &r(1, 1), Some(Single), Single), Ok(r(16777216, 1)));
        // Doubles: (+ 0.1d0 0.2d0) is not 0.3d0.
        let d = |x: f64| BigRational::from_float(x).unwrap_or_default();
        assert_eq!(compute(FloatOp::Add, &d(0.1), Some(Double), &d(0.2), Some(Double), Double), Ok(d(0.1 + 0.2)));
        assert_ne!(d(0.1 + 0.2), d(0.3));
        // (* 0 -1.0) is -0.0 in SBCL: not modelled.
        assert!(compute(FloatOp::Mul, &r(0, 1), None, &r(-1, 1), Some(Single), Single).is_err());
    }

    #[test]
    fn quotients_are_exact_only_where_sbcl_agrees() {
        // (floor 7.5 2) is 3 and 1.5; (floor 1.0 0.1) is 10 and 0.0 in SBCL, not the exact 9.
        assert!(quotient_exact(&r(15, 2), &r(2, 1), Single, false));
        assert!(!quotient_exact(&r(1, 1), &f32r(0.1), Single, false));
        assert!(!quotient_exact(&f32r(1e20), &r(3, 1), Single, false));
        assert!(!quotient_exact(&r(15, 2), &r(7, 1), Single, true));
        // SBCL: (mod 1e-9 1) is 1e-9, (mod -1e-9 1) is 1.0 (not 1 - 1e-9), (floor -0.75 1) -1, 0.25.
        let tiny = f32r(1e-9);
        assert!(floor_exact(&tiny, &r(1, 1), Single) && !quotient_exact(&tiny, &r(1, 1), Single, false));
        assert!(!floor_exact(&-tiny, &r(1, 1), Single));
        assert!(floor_exact(&r(-3, 4), &r(1, 1), Single) && floor_exact(&r(15, 2), &r(-2, 1), Single));
        assert!(!floor_exact(&r(1, 1), &f32r(0.1), Single));
    }
}
