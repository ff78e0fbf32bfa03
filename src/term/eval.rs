//! Concrete evaluation of terms under a model. Used to answer solver queries from a model the
//! state already has (no Z3 call), and to replay counterexamples.

use super::{Const, Kind, Op, Sort, Term};
use num::{BigRational, Integer, Zero};
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// An assignment of constants to variable names. Variables it does not mention take
/// [`Const::default_of`] their sort, so every model is total.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Model {
    pub values: FxHashMap<Arc<str>, Const>,
}

impl Model {
    pub fn get(&self, name: &str) -> Option<&Const> {
        self.values.get(name)
    }
}

/// Evaluates `t` under `m`. Returns `None` only for an undefined operation (division by zero),
/// which the engine rules out on every feasible path before the term is built.
///
/// Iterative (an explicit stack and a memo by term id), so a term a million nodes deep needs
/// no deep native stack. `ite`, `and` and `or` are lazy: an unused branch is not evaluated
/// (it may divide by zero where the condition rules that out).
pub fn eval(t: &Term, m: &Model) -> Option<Const> {
    let mut memo: FxHashMap<u64, Const> = FxHashMap::default();
    let mut stack: Vec<&Term> = vec![t];
    while let Some(&x) = stack.last() {
        if is_known(x, &memo) {
            stack.pop();
            continue;
        }
        let Kind::App(op, args) = x.kind() else { unreachable!("leaves are always known") };
        let r = match op {
            Op::Ite => match known(&args[0], m, &memo) {
                None => {
                    stack.push(&args[0]);
                    continue;
                }
                Some(c) => {
                    let branch = if as_bool(c)? { &args[1] } else { &args[2] };
                    match known(branch, m, &memo) {
                        None => {
                            stack.push(branch);
                            continue;
                        }
                        Some(v) => v,
                    }
                }
            },
            Op::And | Op::Or => match known(&args[0], m, &memo) {
                None => {
                    stack.push(&args[0]);
                    continue;
                }
                Some(c) => {
                    let a = as_bool(c)?;
                    if a == (*op == Op::Or) {
                        Const::Bool(a)
                    } else {
                        match known(&args[1], m, &memo) {
                            None => {
                                stack.push(&args[1]);
                                continue;
                            }
                            Some(v) => Const::Bool(as_bool(v)?),
                        }
                    }
                }
            },
            _ => {
                let before = stack.len();
                for a in args.iter() {
                    if !is_known(a, &memo) {
                        stack.push(a);
                    }
                }
                if stack.len() > before {
                    continue;
                }
                let vals: Option<Vec<Const>> = args.iter().map(|a| known(a, m, &memo)).collect();
                apply(*op, x.sort(), &vals?)?
            }
        };
        memo.insert(x.id(), r);
        stack.pop();
    }
    known(t, m, &memo)
}

fn is_known(t: &Term, memo: &FxHashMap<u64, Const>) -> bool {
    !matches!(t.kind(), Kind::App(..)) || memo.contains_key(&t.id())
}

/// The value of `t` if it is a leaf or already evaluated.
fn known(t: &Term, m: &Model, memo: &FxHashMap<u64, Const>) -> Option<Const> {
    match t.kind() {
        Kind::Const(c) => Some(c.clone()),
        Kind::Var(n) => Some(m.values.get(n).cloned().unwrap_or_else(|| Const::default_of(t.sort()))),
        Kind::App(..) => memo.get(&t.id()).cloned(),
    }
}

/// Evaluates a Boolean term; `None` if undefined.
pub fn eval_bool(t: &Term, m: &Model) -> Option<bool> {
    match eval(t, m)? {
        Const::Bool(b) => Some(b),
        _ => None,
    }
}

fn as_bool(c: Const) -> Option<bool> {
    match c {
        Const::Bool(b) => Some(b),
        _ => None,
    }
}

fn real(c: &Const) -> Option<BigRational> {
    match c {
        Const::Int(i) => Some(BigRational::from_integer(i.clone())),
        Const::Real(r) => Some(r.clone()),
        _ => None,
    }
}

/// The largest product (in bits of its operands) evaluation forms: a term squared again and
/// again (`(setq x (* x x))` in a loop) has a value of 2^k bits, which would take memory
/// without bound; past this, the term has no value here (a cache miss: Z3 decides, bounded by
/// its query timeout).
const MAX_PRODUCT_BITS: u64 = 1 << 20;

fn bits(r: &BigRational) -> u64 {
    r.numer().bits() + r.denom().bits()
}

fn apply(op: Op, sort: Sort, v: &[Const]) -> Option<Const> {
    use Const::*;
    Some(match (op, v) {
        (Op::Not, [Bool(a)]) => Bool(!a),
        (Op::Eq, [a, b]) => Bool(a == b),
        (Op::Lt, [Int(a), Int(b)]) => Bool(a < b),
        (Op::Lt, [Real(a), Real(b)]) => Bool(a < b),
        (Op::Le, [Int(a), Int(b)]) => Bool(a <= b),
        (Op::Le, [Real(a), Real(b)]) => Bool(a <= b),
        (Op::Add, [Int(a), Int(b)]) => Int(a + b),
        (Op::Add, [Real(a), Real(b)]) => Real(a + b),
        (Op::Sub, [Int(a), Int(b)]) => Int(a - b),
        (Op::Sub, [Real(a), Real(b)]) => Real(a - b),
        (Op::Mul, [Int(a), Int(b)]) if a.bits() + b.bits() <= MAX_PRODUCT_BITS => Int(a * b),
        (Op::Mul, [Real(a), Real(b)]) if bits(a) + bits(b) <= MAX_PRODUCT_BITS => Real(a * b),
        (Op::Neg, [Int(a)]) => Int(-a),
        (Op::Neg, [Real(a)]) => Real(-a),
        (Op::Div, [Real(a), Real(b)]) => {
            if b.is_zero() || bits(a) + bits(b) > MAX_PRODUCT_BITS {
                return None;
            }
            Real(a / b)
        }
        (Op::FloorDiv, [Int(a), Int(b)]) => {
            if b.is_zero() {
                return None;
            }
            Int(a.div_floor(b))
        }
        (Op::FloorMod, [Int(a), Int(b)]) => {
            if b.is_zero() {
                return None;
            }
            Int(a.mod_floor(b))
        }
        (Op::ToReal, [a]) => Real(real(a)?),
        (Op::Floor, [Real(a)]) => Int(a.floor().to_integer()),
        (Op::StrConcat | Op::StrLen | Op::StrLt | Op::StrPrefix | Op::IntToDec, _) => super::strings::apply(op, v)?,
        _ => {
            let _ = sort;
            return None;
        }
    })
}
