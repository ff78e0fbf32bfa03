//! Operands and expressions: variables, constants (with the fast paths' tables), and the
//! IPVL operators on values.

use super::Executor;
use crate::engine::float_ops::FloatOp;
use crate::engine::state::State;
use crate::engine::value::{equal, equal_numbers, Value};
use crate::engine::ViolationKind;
use crate::ipvl::{BinOp, Expr, Operand, UnOp};
use crate::term::{Sort, Term};

impl<'a> Executor<'a> {
    #[inline]
    pub(in crate::engine) fn operand(&mut self, st: &State, o: &Operand) -> Option<Value> {
        // Variables first (most operands), constants out of line.
        let Operand::Var(n) = o else {
            return Some(match o {
                Operand::Float(_, f) => Value::Float(self.constant(o), *f),
                _ => Value::Scalar(self.constant(o)),
            });
        };
        match st.lookup(*n) {
            Some(v) => {
                if crate::engine::sched::logging(st) && st.is_global(*n) {
                    self.par_reads.push(*n);
                }
                Some(v.clone())
            }
            None => {
                self.error(
                    st,
                    ViolationKind::UndefinedVariable,
                    format!("undefined variable `{}`", self.prog.source_name(*n)),
                );
                None
            }
        }
    }

    /// The term of a constant operand: a small integer from the table, any other constant as
    /// resolved at the start (the fast paths), else made now.
    #[inline(never)]
    pub(super) fn constant(&self, o: &Operand) -> Term {
        match o {
            Operand::Bool(b) => return Term::bool(*b),
            Operand::Int(i) if self.fast.concrete => {
                if let Some(t) = Term::small_int(i) {
                    return t;
                }
            }
            _ => {}
        }
        if let Some(t) = self.resolved.as_ref().and_then(|r| r.constant(o)) {
            return t.clone();
        }
        match o {
            Operand::Int(i) => Term::int(i.clone()),
            Operand::Real(r) | Operand::Float(r, _) => Term::real(r.clone()),
            Operand::Bool(b) => Term::bool(*b),
            Operand::Str(s) => Term::string(s),
            // `operand` looks variables up itself; a variable is never a constant.
            Operand::Var(_) => Term::bool(false),
        }
    }

    /// A condition operand, which must be a Boolean.
    pub(super) fn condition(&mut self, st: &State, o: &Operand, what: &str) -> Option<Term> {
        let v = self.operand(st, o)?;
        match v.scalar() {
            Some(t) if t.sort() == Sort::Bool => Some(t.clone()),
            _ => {
                self.error(st, ViolationKind::TypeError, format!("`{what}` needs a bool, got {}", v.type_name()));
                None
            }
        }
    }

    pub(super) fn expr(&mut self, st: &mut State, e: &Expr) -> Option<Value> {
        match e {
            Expr::Operand(o) => self.operand(st, o),
            Expr::Unary(op, o) => {
                let v = self.operand(st, o)?;
                match (op, v.scalar()) {
                    (UnOp::Not, Some(t)) if v.is_bool() => Some(Value::Scalar(Term::not(t))),
                    (UnOp::Neg, Some(t)) if v.is_number() => match v.float_format() {
                        Some(f) => self.float_neg(st, &v, f),
                        None => Some(Value::Scalar(Term::neg(t))),
                    },
                    _ => {
                        let sym = if *op == UnOp::Not { "not" } else { "-" };
                        let want = if *op == UnOp::Not { "a bool" } else { "a number" };
                        self.error(
                            st,
                            ViolationKind::TypeError,
                            format!("`{sym}` needs {want}, got {}", v.type_name()),
                        );
                        None
                    }
                }
            }
            Expr::Binary(op, a, b) => {
                let a = self.operand(st, a)?;
                let b = self.operand(st, b)?;
                self.binary(st, *op, &a, &b)
            }
            // Calls are executed by `call`, never evaluated in place.
            Expr::Call(_) => None,
        }
    }

    pub(in crate::engine) fn binary(&mut self, st: &mut State, op: BinOp, a: &Value, b: &Value) -> Option<Value> {
        let dummy = Term::bool(false);
        let (x, y) = (a.scalar().unwrap_or(&dummy), b.scalar().unwrap_or(&dummy));
        let numeric = a.is_number() && b.is_number();
        let t = match op {
            BinOp::Eq | BinOp::Ne => {
                let same = equal_numbers(a, b);
                if op == BinOp::Eq {
                    same
                } else {
                    Term::not(&same)
                }
            }
            BinOp::Eql => equal(a, b),
            BinOp::And | BinOp::Or if a.is_bool() && b.is_bool() => {
                if op == BinOp::And {
                    Term::and(x, y)
                } else {
                    Term::or(x, y)
                }
            }
            // A float operand: SBCL's rounded result (`float_ops.rs`).
            BinOp::Add | BinOp::Sub | BinOp::Mul if numeric && (a.is_float() || b.is_float()) => {
                let fop = match op {
                    BinOp::Add => FloatOp::Add,
                    BinOp::Sub => FloatOp::Sub,
                    _ => FloatOp::Mul,
                };
                return self.float_binary(st, fop, a, b);
            }
            BinOp::Add if numeric => return Some(Value::Scalar(Term::add(x, y))),
            BinOp::Sub if numeric => return Some(Value::Scalar(Term::sub(x, y))),
            BinOp::Mul if numeric => return Some(Value::Scalar(Term::mul(x, y))),
            BinOp::Lt if numeric => Term::lt(x, y),
            BinOp::Le if numeric => Term::le(x, y),
            BinOp::Gt if numeric => Term::lt(y, x),
            BinOp::Ge if numeric => Term::le(y, x),
            BinOp::Div | BinOp::IntDiv | BinOp::Mod if numeric => {
                let nonzero = Term::not(&Term::eq(y, &Term::int(0)));
                if !self.require(st, nonzero, ViolationKind::DivisionByZero, "division by zero") {
                    return None;
                }
                if a.is_float() || b.is_float() {
                    if op == BinOp::Div {
                        return self.float_binary(st, FloatOp::Div, a, b);
                    }
                    let name = if op == BinOp::Mod { "mod" } else { "floor" };
                    if !self.float_division_ok(st, name, a, b, false) {
                        return None;
                    }
                }
                // `div` is `floor`'s quotient, an integer whatever the operands.
                return Some(match op {
                    BinOp::Div => Value::Scalar(Term::div(x, y)),
                    BinOp::IntDiv => Value::Scalar(Term::floor_div(x, y)),
                    _ => a.contagion(b, Term::floor_mod(x, y)),
                });
            }
            _ => {
                let want = match op {
                    BinOp::And | BinOp::Or => "bools",
                    _ => "numbers",
                };
                self.error(
                    st,
                    ViolationKind::TypeError,
                    format!("`{}` needs {want}, got {} and {}", op.text(), a.type_name(), b.type_name()),
                );
                return None;
            }
        };
        Some(Value::Scalar(t))
    }
}
