//! Operands and expressions: variables, constants (with the fast paths' tables), and the
//! IPVL operators on values.

use super::Executor;
use crate::engine::float_ops::FloatOp;
use crate::engine::state::State;
use crate::engine::value::{equal, equal_numbers, Value};
use crate::engine::ViolationKind;
use crate::ipvl::{BinOp, Expr, Operand, UnOp};
use crate::term::{Sort, Term};
use std::borrow::Cow;

/// An operand's value for reading: a variable's borrowed from the state (no reference
/// count touched), a constant's made. Most operands are only read (operators, conditions),
/// and cloning a `Value` and dropping the clone cost two atomic reference-count updates.
pub(in crate::engine) enum Opnd<'s> {
    Ref(&'s Value),
    Own(Value),
}

impl std::ops::Deref for Opnd<'_> {
    type Target = Value;
    #[inline]
    fn deref(&self) -> &Value {
        match self {
            Opnd::Ref(v) => v,
            Opnd::Own(v) => v,
        }
    }
}

impl Opnd<'_> {
    /// The value, owned (a variable's cloned).
    #[inline]
    pub(in crate::engine) fn into_value(self) -> Value {
        match self {
            Opnd::Ref(v) => v.clone(),
            Opnd::Own(v) => v,
        }
    }
}

impl<'a> Executor<'a> {
    /// An operand's value, owned (to store it or pass it on).
    #[inline]
    pub(in crate::engine) fn operand(&mut self, st: &State, o: &Operand) -> Option<Value> {
        self.operand_ref(st, o).map(Opnd::into_value)
    }

    /// An operand's value for reading; `None` after reporting an undefined variable.
    #[inline]
    pub(in crate::engine) fn operand_ref<'s>(&mut self, st: &'s State, o: &Operand) -> Option<Opnd<'s>> {
        // Variables first (most operands), constants out of line.
        let Operand::Var(n) = o else {
            return Some(Opnd::Own(match o {
                Operand::Float(_, f) => Value::Float(self.constant(o), *f),
                _ => Value::Scalar(self.constant(o)),
            }));
        };
        match st.lookup(*n) {
            Some(v) => {
                if crate::engine::sched::logging(st) && st.is_global(*n) {
                    self.par_reads.push(*n);
                }
                Some(Opnd::Ref(v))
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

    /// A condition operand, which must be a Boolean: borrowed from the state (most are
    /// concrete and decided without touching a reference count).
    pub(super) fn condition<'s>(&mut self, st: &'s State, o: &Operand, what: &str) -> Option<Cow<'s, Term>> {
        let v = self.operand_ref(st, o)?;
        if !matches!(&*v, Value::Scalar(t) if t.sort() == Sort::Bool) {
            self.error(st, ViolationKind::TypeError, format!("`{what}` needs a bool, got {}", v.type_name()));
            return None;
        }
        match v {
            Opnd::Ref(Value::Scalar(t)) => Some(Cow::Borrowed(t)),
            other => other.scalar().cloned().map(Cow::Owned),
        }
    }

    pub(super) fn expr(&mut self, st: &mut State, e: &Expr) -> Option<Value> {
        match e {
            Expr::Operand(o) => self.operand(st, o),
            Expr::Unary(op, o) => {
                // Owned: a float's negation may constrain the path (`float_neg`).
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
            Expr::Binary(op @ (BinOp::Div | BinOp::IntDiv | BinOp::Mod), a, b) => {
                // A division may constrain the path (`require`): the operands are owned.
                let a = self.operand(st, a)?;
                let b = self.operand(st, b)?;
                self.division(st, *op, &a, &b)
            }
            Expr::Binary(op, a, b) => {
                let a = self.operand_ref(st, a)?;
                let b = self.operand_ref(st, b)?;
                let fop = match op {
                    BinOp::Add => Some(FloatOp::Add),
                    BinOp::Sub => Some(FloatOp::Sub),
                    BinOp::Mul => Some(FloatOp::Mul),
                    _ => None,
                };
                match fop {
                    // A float operand: SBCL's rounded result (`float_ops.rs`), which may
                    // constrain the path, so the operands are owned.
                    Some(fop) if a.is_number() && b.is_number() && (a.is_float() || b.is_float()) => {
                        let (a, b) = (a.into_value(), b.into_value());
                        self.float_binary(st, fop, &a, &b)
                    }
                    _ => self.binary(st, *op, &a, &b),
                }
            }
            // Calls are executed by `call`, never evaluated in place.
            Expr::Call(_) => None,
        }
    }

    /// A binary operator other than a division (which may constrain the path: `division`)
    /// on operands that are not floats where it is `+ - *` (`expr` rounds those).
    pub(in crate::engine) fn binary(&mut self, st: &State, op: BinOp, a: &Value, b: &Value) -> Option<Value> {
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
            _ => {
                let numeric = a.is_number() && b.is_number();
                match (a.scalar(), b.scalar()) {
                    (Some(x), Some(y)) if a.is_bool() && b.is_bool() && op == BinOp::And => Term::and(x, y),
                    (Some(x), Some(y)) if a.is_bool() && b.is_bool() && op == BinOp::Or => Term::or(x, y),
                    (Some(x), Some(y)) if numeric => match op {
                        BinOp::Add | BinOp::Sub | BinOp::Mul if a.is_float() || b.is_float() => {
                            return self.float_unrounded(st, op)
                        }
                        BinOp::Add => return Some(Value::Scalar(Term::add(x, y))),
                        BinOp::Sub => return Some(Value::Scalar(Term::sub(x, y))),
                        BinOp::Mul => return Some(Value::Scalar(Term::mul(x, y))),
                        BinOp::Lt => Term::lt(x, y),
                        BinOp::Le => Term::le(x, y),
                        BinOp::Gt => Term::lt(y, x),
                        BinOp::Ge => Term::le(y, x),
                        _ => return self.operand_types(st, op, a, b),
                    },
                    _ => return self.operand_types(st, op, a, b),
                }
            }
        };
        Some(Value::Scalar(t))
    }

    /// `+ - *` of a float reached `binary` (only `expr` may round): never computed exactly.
    #[inline(never)]
    fn float_unrounded(&mut self, st: &State, op: BinOp) -> Option<Value> {
        self.error(st, ViolationKind::Unsupported, format!("`{}` of a float outside an IPVL expression", op.text()));
        None
    }

    /// The type error of a binary operator's operands.
    #[inline(never)]
    fn operand_types(&mut self, st: &State, op: BinOp, a: &Value, b: &Value) -> Option<Value> {
        let want = match op {
            BinOp::And | BinOp::Or => "bools",
            _ => "numbers",
        };
        self.error(
            st,
            ViolationKind::TypeError,
            format!("`{}` needs {want}, got {} and {}", op.text(), a.type_name(), b.type_name()),
        );
        None
    }

    /// `/`, `div`, `mod`: the divisor is required to be non-zero (a `division-by-zero`
    /// violation where it can be zero, the path going on under it).
    pub(in crate::engine) fn division(&mut self, st: &mut State, op: BinOp, a: &Value, b: &Value) -> Option<Value> {
        let (Some(x), Some(y)) = (a.scalar(), b.scalar()) else { return self.binary(st, op, a, b) };
        if !(a.is_number() && b.is_number()) {
            return self.binary(st, op, a, b);
        }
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
        Some(match op {
            BinOp::Div => Value::Scalar(Term::div(x, y)),
            BinOp::IntDiv => Value::Scalar(Term::floor_div(x, y)),
            _ => a.contagion(b, Term::floor_mod(x, y)),
        })
    }
}
