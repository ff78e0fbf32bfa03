//! The kinds of Lisp numbers (docs/cpl.md "Numbers"): an integer, a rational (an integer where
//! its value is integral, else a ratio) or a float of a format. Whether a number is a float is
//! part of its [`Value`] (`Value::Float`), concrete, never a term, so `eq`, `typep` and the
//! printer answer from it exactly; only whether a symbolic rational is integral is a term.

use super::interp::Executor;
use super::state::State;
use super::value::{FloatFormat, Value};
use super::ViolationKind;
use crate::term::{Const, Sort, Term};

/// SBCL's (x86-64) `most-positive-fixnum` (`upper`) or `most-negative-fixnum`.
fn fixnum_bound(upper: bool) -> Term {
    if upper {
        Term::int64((1i64 << 62) - 1)
    } else {
        Term::int64(-(1i64 << 62))
    }
}

impl Executor<'_> {
    /// `eq` of two numbers whose `eql` is `e`: SBCL (x86-64) keeps fixnums and single floats
    /// immediate, but boxes bignums, ratios and double floats, and two boxed numbers are `eq`
    /// only if they are one object, which seecer does not model: where they may be `eql`,
    /// that is an `unsupported` violation (on the paths where they can be, for integers).
    pub(super) fn eq_numbers(&mut self, st: &mut State, a: &Value, b: &Value, e: &Term) -> Option<()> {
        if e.as_bool() == Some(false) {
            return Some(());
        }
        let boxed = match (a, b) {
            (Value::Scalar(x), Value::Scalar(y)) if x.sort() == Sort::Int && y.sort() == Sort::Int => {
                let fixnum = Term::and(&Term::le(&fixnum_bound(false), x), &Term::le(x, &fixnum_bound(true)));
                let ok = Term::or(&Term::not(e), &fixnum);
                let msg = "`eq` of integers that may be equal and outside SBCL's fixnum range (-2^62 … 2^62-1): seecer does not model whether two bignums are one object";
                return self.require(st, ok, ViolationKind::Unsupported, msg).then_some(());
            }
            (Value::Float(_, FloatFormat::Double), Value::Float(..)) => "two double floats",
            (Value::Scalar(x), Value::Scalar(y))
                if matches!((x.sort(), y.sort()), (Sort::Real, Sort::Int | Sort::Real) | (Sort::Int, Sort::Real)) =>
            {
                "a rational that may be a ratio and a number it may equal"
            }
            _ => return Some(()),
        };
        self.fail(
            st,
            ViolationKind::Unsupported,
            format!(
                "`eq` of {boxed}: SBCL boxes them, and seecer does not model whether two boxed numbers are one object"
            ),
        )
        .map(|_| ())
    }

    /// Whether `v` is an integer, as a Boolean term, exactly: an `int` is; a float never is (a
    /// property of the value); a rational is where its value is integral (`(/ 4 2)` is the
    /// integer 2 in Lisp); `None` for a non-number.
    pub(super) fn integer_term(v: &Value) -> Option<Term> {
        match v {
            Value::Float(..) => Some(Term::bool(false)),
            Value::Scalar(t) => match t.sort() {
                Sort::Int => Some(Term::bool(true)),
                Sort::Real => Some(match t.as_real() {
                    Some(r) => Term::bool(r.is_integer()),
                    None => Term::eq(&crate::term::to_real(&Term::floor(t)), t),
                }),
                _ => None,
            },
            _ => None,
        }
    }

    /// `typep(x, TYPE)` and `typep(x, "INTEGER", LOW, HIGH)` (bounds an int or `"*"`): the
    /// atomic types of `compile::types`. Types are concrete, so the answer is a constant except
    /// where it depends on a symbolic Boolean (nil is a list, t is not), integer (ranges) or
    /// rational (whether its value is integral: an integer or a ratio). Whether a number is a
    /// float is part of its value, so the number types are exact; so are `string` and the
    /// character types (`chars.rs`).
    pub(super) fn typep(&mut self, st: &State, args: &[Value]) -> Option<Term> {
        let (x, ty) = match args {
            [x, ty] | [x, ty, _, _] => (x, ty),
            _ => {
                self.fail(st, ViolationKind::Arity, "`typep` takes a value and a type".into());
                return None;
            }
        };
        let Some(Const::Str(ty)) = ty.scalar().and_then(|t| t.as_const()) else {
            self.fail(st, ViolationKind::TypeError, "`typep` needs a type name".into());
            return None;
        };
        let yes = |b: bool| Some(Term::bool(b));
        let range = |x: &Term, lo: &Value, hi: &Value| {
            let mut c = Term::bool(true);
            if let Some(l) = lo.scalar().filter(|_| lo.sort() == Some(Sort::Int)) {
                c = Term::and(&c, &Term::le(l, x));
            }
            if let Some(h) = hi.scalar().filter(|_| hi.sort() == Some(Sort::Int)) {
                c = Term::and(&c, &Term::le(x, h));
            }
            c
        };
        match (&**ty, x) {
            ("INTEGER" | "FIXNUM", _) => {
                let (Some(int), Some(t)) = (Self::integer_term(x), x.scalar()) else { return yes(false) };
                let t = t.clone();
                let bounds = if ty.as_ref() == "FIXNUM" {
                    let most = num::BigInt::from(i64::MAX >> 1);
                    let lo = Value::Scalar(Term::int(-most.clone() - 1));
                    range(&t, &lo, &Value::Scalar(Term::int(most)))
                } else {
                    match args {
                        [_, _, lo, hi] => range(&t, lo, hi),
                        _ => Term::bool(true),
                    }
                };
                Some(Term::and(&int, &bounds))
            }
            ("NUMBER" | "REAL", _) => yes(x.is_number()),
            ("RATIONAL", _) => yes(x.is_number() && x.float_format().is_none()),
            ("RATIO", Value::Scalar(_)) => match Self::integer_term(x) {
                Some(int) => Some(Term::not(&int)),
                None => yes(false),
            },
            ("FLOAT", _) => yes(x.float_format().is_some()),
            ("SINGLE-FLOAT" | "SHORT-FLOAT", _) => yes(x.float_format() == Some(FloatFormat::Single)),
            ("DOUBLE-FLOAT" | "LONG-FLOAT", _) => yes(x.float_format() == Some(FloatFormat::Double)),
            ("RATIO", _) => yes(false),
            // A character is never a string (`Value::Char`).
            ("STRING", _) => yes(x.sort() == Some(Sort::Str)),
            ("CHARACTER" | "BASE-CHAR" | "STANDARD-CHAR", _) => Self::char_typep(ty, x),
            ("SYMBOL", _) => yes(matches!(x, Value::Symbol(_)) || x.is_bool()),
            ("KEYWORD", Value::Symbol(s)) => yes(s.starts_with(':')),
            ("LIST", Value::Scalar(t)) if x.is_bool() => Some(Term::not(t)),
            ("NULL", Value::Scalar(t)) if x.is_bool() => Some(Term::not(t)),
            ("LIST" | "CONS", Value::List(_)) => yes(true),
            ("BOOLEAN", _) => yes(x.is_bool()),
            ("ATOM", _) => yes(!matches!(x, Value::List(_))),
            ("KEYWORD" | "LIST" | "NULL" | "CONS", _) => yes(false),
            _ => {
                self.fail(st, ViolationKind::Unsupported, format!("`typep` of the type `{}`", ty.to_lowercase()));
                None
            }
        }
    }
}
