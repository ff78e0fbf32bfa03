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
pub fn eval(t: &Term, m: &Model) -> Option<Const> {
    let mut memo = FxHashMap::default();
    ev(t, m, &mut memo)
}

/// Evaluates a Boolean term; `None` if undefined.
pub fn eval_bool(t: &Term, m: &Model) -> Option<bool> {
    match eval(t, m)? {
        Const::Bool(b) => Some(b),
        _ => None,
    }
}

fn ev(t: &Term, m: &Model, memo: &mut FxHashMap<u64, Const>) -> Option<Const> {
    if let Some(c) = memo.get(&t.id()) {
        return Some(c.clone());
    }
    let r = match t.kind() {
        Kind::Const(c) => return Some(c.clone()),
        Kind::Var(n) => m.values.get(n).cloned().unwrap_or_else(|| Const::default_of(t.sort())),
        Kind::App(op, args) => {
            // Short-circuit the lazy operators so unused branches are not evaluated.
            match op {
                Op::Ite => {
                    let c = as_bool(ev(&args[0], m, memo)?)?;
                    return ev(if c { &args[1] } else { &args[2] }, m, memo);
                }
                Op::And => {
                    let a = as_bool(ev(&args[0], m, memo)?)?;
                    if !a {
                        Const::Bool(false)
                    } else {
                        Const::Bool(as_bool(ev(&args[1], m, memo)?)?)
                    }
                }
                Op::Or => {
                    let a = as_bool(ev(&args[0], m, memo)?)?;
                    if a {
                        Const::Bool(true)
                    } else {
                        Const::Bool(as_bool(ev(&args[1], m, memo)?)?)
                    }
                }
                _ => {
                    let mut vals = Vec::with_capacity(args.len());
                    for a in args.iter() {
                        vals.push(ev(a, m, memo)?);
                    }
                    apply(*op, t.sort(), &vals)?
                }
            }
        }
    };
    memo.insert(t.id(), r.clone());
    Some(r)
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
        (Op::Mul, [Int(a), Int(b)]) => Int(a * b),
        (Op::Mul, [Real(a), Real(b)]) => Real(a * b),
        (Op::Neg, [Int(a)]) => Int(-a),
        (Op::Neg, [Real(a)]) => Real(-a),
        (Op::Div, [Real(a), Real(b)]) => {
            if b.is_zero() {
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
