//! Fast evaluation of a term over many assignments to a few variables (the solver's domain
//! layer tries up to a thousand tuples per query): the term is compiled once into straight-line
//! code over `i64` registers, with its variables as slots of an array, so that each tuple costs
//! a few machine operations instead of a hash-map model and `BigInt` clones.
//!
//! Only terms whose every subterm is an `Int` or a `Bool` (Booleans as 0/1), with integer
//! constants that fit an `i64`, compile. A run answers `None` where the general evaluator might
//! differ: on overflow, on division by zero (the general evaluator is lazy in `ite`, `and` and
//! `or`, so an unused branch may divide by zero there), so the caller falls back to
//! [`super::eval`] for that tuple and the answers are always the general evaluator's.

use super::{Const, Kind, Op, Sort, Term};
use num::{Integer, ToPrimitive};
use rustc_hash::FxHashMap;

/// One instruction; operands are earlier registers (`usize` indices into the register file).
#[derive(Clone, Copy, Debug)]
enum Ins {
    Const(i64),
    Slot(usize),
    Not(usize),
    And(usize, usize),
    Or(usize, usize),
    Ite(usize, usize, usize),
    Eq(usize, usize),
    Lt(usize, usize),
    Le(usize, usize),
    Add(usize, usize),
    Sub(usize, usize),
    Mul(usize, usize),
    Neg(usize),
    FloorDiv(usize, usize),
    FloorMod(usize, usize),
}

/// A compiled Int/Bool term: register `i` holds the value of the `i`-th instruction.
#[derive(Clone, Debug)]
pub struct Compiled {
    code: Vec<Ins>,
}

/// Above this many distinct subterms a term is not compiled (the general evaluator is used).
const MAX_CODE: usize = 100_000;

impl Compiled {
    /// Compiles `t`, whose variables are given slots by `slot` (by variable term id); `None`
    /// if a subterm is outside Int/Bool, a constant outside `i64`, an unknown variable or an
    /// operator this evaluator does not have.
    pub fn new(t: &Term, slot: impl Fn(u64) -> Option<usize>) -> Option<Compiled> {
        let mut code: Vec<Ins> = Vec::new();
        let mut reg: FxHashMap<u64, usize> = FxHashMap::default();
        // Post-order with an explicit stack (terms may be deep): (term, children pushed).
        let mut stack: Vec<(&Term, bool)> = vec![(t, false)];
        while let Some((x, done)) = stack.pop() {
            if reg.contains_key(&x.id()) {
                continue;
            }
            if !matches!(x.sort(), Sort::Int | Sort::Bool) || code.len() >= MAX_CODE {
                return None;
            }
            let ins = match x.kind() {
                Kind::Const(Const::Bool(b)) => Ins::Const(*b as i64),
                Kind::Const(Const::Int(i)) => Ins::Const(i.to_i64()?),
                Kind::Const(_) => return None,
                Kind::Var(_) => Ins::Slot(slot(x.id())?),
                Kind::App(op, args) => {
                    if !done {
                        stack.push((x, true));
                        stack.extend(args.iter().map(|a| (a, false)));
                        continue;
                    }
                    let r = |i: usize| args.get(i).and_then(|a| reg.get(&a.id()).copied());
                    let arity = args.len();
                    match (op, arity) {
                        (Op::Not, 1) => Ins::Not(r(0)?),
                        (Op::Neg, 1) => Ins::Neg(r(0)?),
                        (Op::Ite, 3) => Ins::Ite(r(0)?, r(1)?, r(2)?),
                        (_, 2) => {
                            let (a, b) = (r(0)?, r(1)?);
                            match op {
                                Op::And => Ins::And(a, b),
                                Op::Or => Ins::Or(a, b),
                                // Operands of `=` share a sort, so 0/1 Booleans compare as they should.
                                Op::Eq => Ins::Eq(a, b),
                                Op::Lt => Ins::Lt(a, b),
                                Op::Le => Ins::Le(a, b),
                                Op::Add => Ins::Add(a, b),
                                Op::Sub => Ins::Sub(a, b),
                                Op::Mul => Ins::Mul(a, b),
                                Op::FloorDiv => Ins::FloorDiv(a, b),
                                Op::FloorMod => Ins::FloorMod(a, b),
                                _ => return None,
                            }
                        }
                        _ => return None,
                    }
                }
            };
            reg.insert(x.id(), code.len());
            code.push(ins);
        }
        // The root is at the bottom of the stack, so it is compiled last: `run` answers the
        // last register.
        let last = code.len().checked_sub(1);
        (last.is_some() && reg.get(&t.id()).copied() == last).then_some(Compiled { code })
    }

    /// The term's value (0/1 for a Boolean) with slot `i` holding `vals[i]`; `None` on overflow,
    /// division by zero or a slot outside `vals`: the caller then asks the general evaluator.
    /// `regs` is scratch space reused between runs.
    pub fn run(&self, vals: &[i64], regs: &mut Vec<i64>) -> Option<i64> {
        regs.clear();
        for ins in &self.code {
            let g = |i: usize| regs[i];
            let v = match *ins {
                Ins::Const(k) => k,
                Ins::Slot(s) => *vals.get(s)?,
                Ins::Not(a) => (g(a) == 0) as i64,
                Ins::And(a, b) => (g(a) != 0 && g(b) != 0) as i64,
                Ins::Or(a, b) => (g(a) != 0 || g(b) != 0) as i64,
                Ins::Ite(c, a, b) => {
                    if g(c) != 0 {
                        g(a)
                    } else {
                        g(b)
                    }
                }
                Ins::Eq(a, b) => (g(a) == g(b)) as i64,
                Ins::Lt(a, b) => (g(a) < g(b)) as i64,
                Ins::Le(a, b) => (g(a) <= g(b)) as i64,
                Ins::Add(a, b) => g(a).checked_add(g(b))?,
                Ins::Sub(a, b) => g(a).checked_sub(g(b))?,
                Ins::Mul(a, b) => g(a).checked_mul(g(b))?,
                Ins::Neg(a) => g(a).checked_neg()?,
                Ins::FloorDiv(a, b) => {
                    let (x, y) = (g(a), g(b));
                    if y == 0 || (y == -1 && x == i64::MIN) {
                        return None;
                    }
                    Integer::div_floor(&x, &y)
                }
                Ins::FloorMod(a, b) => {
                    let (x, y) = (g(a), g(b));
                    match y {
                        0 => return None,
                        // `x mod -1` is 0; computing it would overflow for `i64::MIN`.
                        -1 => 0,
                        _ => Integer::mod_floor(&x, &y),
                    }
                }
            };
            regs.push(v);
        }
        regs.last().copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::term::{eval, Model};
    use num::BigInt;

    use crate::test_rng::Rng;

    fn int_term(r: &mut Rng, vars: &[Term], depth: u32) -> Term {
        let consts = [0i64, 1, -1, 2, 3, -7, 1 << 40, i64::MAX, i64::MIN];
        if depth == 0 || r.below(4) == 0 {
            return if r.below(2) == 0 {
                vars[r.below(vars.len() as u64) as usize].clone()
            } else {
                Term::int(consts[r.below(consts.len() as u64) as usize])
            };
        }
        let a = int_term(r, vars, depth - 1);
        let b = int_term(r, vars, depth - 1);
        match r.below(7) {
            0 => Term::add(&a, &b),
            1 => Term::sub(&a, &b),
            2 => Term::mul(&a, &b),
            3 => Term::neg(&a),
            4 => Term::floor_div(&a, &b),
            5 => Term::floor_mod(&a, &b),
            _ => Term::ite(&bool_term(r, vars, depth - 1), &a, &b),
        }
    }

    fn bool_term(r: &mut Rng, vars: &[Term], depth: u32) -> Term {
        let a = int_term(r, vars, depth.saturating_sub(1));
        let b = int_term(r, vars, depth.saturating_sub(1));
        let atom = match r.below(3) {
            0 => Term::lt(&a, &b),
            1 => Term::le(&a, &b),
            _ => Term::eq(&a, &b),
        };
        if depth == 0 {
            return atom;
        }
        let other = bool_term(r, vars, depth - 1);
        match r.below(5) {
            0 => Term::and(&atom, &other),
            1 => Term::or(&atom, &other),
            2 => Term::not(&atom),
            3 => Term::eq(&atom, &other),
            _ => Term::ite(&other, &atom, &Term::not(&atom)),
        }
    }

    /// Random Int/Bool terms over two variables, with constants at `i64`'s edges (overflow) and
    /// divisions (by zero): wherever the compiled run answers, it is the general evaluator's
    /// value; and it answers on most tuples.
    #[test]
    fn compiled_runs_agree_with_the_general_evaluator() {
        let vars = [Term::var("fe-x", Sort::Int), Term::var("fe-y", Sort::Int)];
        let slot = |id: u64| vars.iter().position(|v| v.id() == id);
        let mut r = Rng(0x9e37_79b9_7f4a_7c15);
        let (mut answered, mut total) = (0, 0);
        let mut regs = Vec::new();
        for _ in 0..3000 {
            let t = if r.below(2) == 0 { bool_term(&mut r, &vars, 3) } else { int_term(&mut r, &vars, 3) };
            let Some(c) = Compiled::new(&t, slot) else {
                // Only a constant outside `i64` (folded from the edge constants) stops it.
                let text = t.to_lisp(100_000);
                let big = text.split(|c: char| !c.is_ascii_digit()).any(|d| d.len() >= 19);
                assert!(big, "{t} did not compile");
                continue;
            };
            for x in [-3i64, 0, 1, 5, i64::MAX] {
                for y in [-1i64, 0, 2, i64::MIN] {
                    total += 1;
                    let mut m = Model::default();
                    m.values.insert("fe-x".into(), Const::Int(BigInt::from(x)));
                    m.values.insert("fe-y".into(), Const::Int(BigInt::from(y)));
                    let Some(fast) = c.run(&[x, y], &mut regs) else { continue };
                    answered += 1;
                    let want = match eval(&t, &m) {
                        Some(Const::Int(i)) => i,
                        Some(Const::Bool(b)) => BigInt::from(b as i64),
                        other => panic!("{t} at ({x}, {y}): compiled {fast}, general {other:?}"),
                    };
                    assert_eq!(BigInt::from(fast), want, "{t} at ({x}, {y})");
                }
            }
        }
        assert!(answered * 2 > total, "the compiled evaluator answered only {answered} of {total}");
    }

    #[test]
    fn terms_outside_int_and_bool_do_not_compile() {
        let x = Term::var("fe-r", Sort::Real);
        assert!(
            Compiled::new(&Term::lt(&x, &Term::real(num::BigRational::from_integer(1.into()))), |_| Some(0)).is_none()
        );
        let big = Term::int(BigInt::from(i64::MAX) * 4);
        let y = Term::var("fe-z", Sort::Int);
        assert!(Compiled::new(&Term::lt(&y, &big), |_| Some(0)).is_none());
        assert!(Compiled::new(&Term::lt(&y, &Term::int(3)), |_| None).is_none());
        let c = Compiled::new(&Term::lt(&y, &Term::int(3)), |_| Some(0)).expect("compiles");
        assert_eq!(c.run(&[2], &mut Vec::new()), Some(1));
        assert_eq!(c.run(&[3], &mut Vec::new()), Some(0));
        assert_eq!(c.run(&[], &mut Vec::new()), None);
    }
}
