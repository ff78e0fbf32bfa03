//! Built-in functions: called when a call names no function of the program. They give IPVL
//! the Lisp data the compiler needs (lists, symbols, designators, strings) and the numeric
//! functions that are terms rather than control flow (`abs`, `min`, `truncate`, …).
//! None of them forks: where Lisp would branch on a symbolic value they build `ite` terms.

use super::format::{format_term, FormatError};
use super::interp::{concretize, Executor};
use super::state::State;
use super::value::{equal, Designator, Value};
use super::ViolationKind;
use crate::term::{Const, Model, Sort, Term};
use num::{ToPrimitive, Zero};
use std::sync::Arc;

/// Names of the built-ins, for documentation and for the compiler.
pub const BUILTINS: &[&str] = &[
    "truthy",
    "null",
    "list",
    "cons",
    "car",
    "cdr",
    "nth",
    "length",
    "append",
    "reverse",
    "equal",
    "symbol",
    "designator",
    "desig_prop",
    "abs",
    "min",
    "max",
    "truncate",
    "rem",
    "format",
    "error",
    "set_nth",
    "listp",
    "numberp",
    "symbolp",
    "stringp",
    "type_error",
    "string_eq",
    "string_lt",
    "string_mismatch",
    "string",
    "string_upcase",
    "string_downcase",
    "string_capitalize",
    "concatenate_string",
];

pub(super) type R = Option<Option<Value>>;

impl Executor<'_> {
    /// Runs built-in `name`; `None` if there is no such built-in, `Some(None)` if the path
    /// ended (a violation was reported).
    pub(super) fn builtin(&mut self, st: &mut State, name: &str, args: &[Value]) -> R {
        let v = match name {
            "truthy" => {
                let [x] = self.arity(st, name, args)?;
                Value::Scalar(x.truthy())
            }
            "null" => {
                let [x] = self.arity(st, name, args)?;
                Value::Scalar(Term::not(&x.truthy()))
            }
            "listp" => {
                let [x] = self.arity(st, name, args)?;
                match x {
                    Value::List(_) => Value::bool(true),
                    Value::Scalar(t) if t.sort() == Sort::Bool => Value::Scalar(Term::not(t)),
                    _ => Value::bool(false),
                }
            }
            "numberp" | "symbolp" | "stringp" => {
                let [x] = self.arity(st, name, args)?;
                Value::bool(match name {
                    "numberp" => x.is_number(),
                    "stringp" => x.sort() == Some(Sort::Str),
                    // nil and t are symbols in Lisp.
                    _ => matches!(x, Value::Symbol(_)) || x.is_bool(),
                })
            }
            "list" => Value::list(args.to_vec()),
            "cons" => {
                let [a, b] = self.arity(st, name, args)?;
                let Some(rest) = b.list_items() else {
                    return self.fail(
                        st,
                        ViolationKind::Unsupported,
                        format!("`cons` onto a {} (dotted pairs are not supported)", b.type_name()),
                    );
                };
                let mut v = Vec::with_capacity(rest.len() + 1);
                v.push(a.clone());
                v.extend_from_slice(rest);
                Value::list(v)
            }
            "car" | "cdr" => {
                let [l] = self.arity(st, name, args)?;
                let items = self.list_arg(st, name, l)?;
                match (name, items.first()) {
                    (_, None) => Value::nil(),
                    ("car", Some(x)) => x.clone(),
                    _ => Value::list(items[1..].to_vec()),
                }
            }
            "nth" => {
                let [i, l] = self.arity(st, name, args)?;
                let i = self.index_arg(st, name, i)?;
                let items = self.list_arg(st, name, l)?;
                items.get(i).cloned().unwrap_or_else(Value::nil)
            }
            "set_nth" => {
                let [i, l, x] = self.arity(st, name, args)?;
                let i = self.index_arg(st, name, i)?;
                let mut items = self.list_arg(st, name, l)?.to_vec();
                if i >= items.len() {
                    return self.fail(
                        st,
                        ViolationKind::Error,
                        format!("index {i} is past the end of a list of length {}", items.len()),
                    );
                }
                items[i] = x.clone();
                Value::list(items)
            }
            "length" => {
                let [l] = self.arity(st, name, args)?;
                if let Some(t) = l.scalar().filter(|t| t.sort() == Sort::Str) {
                    return Some(Some(Value::Scalar(Term::str_len(t))));
                }
                let items = self.list_arg(st, name, l)?;
                Value::Scalar(Term::int(items.len()))
            }
            "append" => {
                let mut out = Vec::new();
                for a in args {
                    out.extend_from_slice(self.list_arg(st, name, a)?);
                }
                Value::list(out)
            }
            "reverse" => {
                let [l] = self.arity(st, name, args)?;
                let mut items = self.list_arg(st, name, l)?.to_vec();
                items.reverse();
                Value::list(items)
            }
            "equal" => {
                let [a, b] = self.arity(st, name, args)?;
                Value::Scalar(equal(a, b))
            }
            "symbol" => {
                let [s] = self.arity(st, name, args)?;
                let text = self.string_arg(st, name, s)?;
                Value::Symbol(text)
            }
            "designator" => {
                let Some((kind, props)) = args.split_first() else {
                    return self.fail(st, ViolationKind::Arity, "`designator` needs a kind".into());
                };
                let Value::Symbol(kind) = kind else {
                    return self.fail(
                        st,
                        ViolationKind::TypeError,
                        format!("a designator kind must be a symbol, got {}", kind.type_name()),
                    );
                };
                if !props.len().is_multiple_of(2) {
                    return self.fail(st, ViolationKind::Arity, "`designator` needs key/value pairs".into());
                }
                let mut ps = Vec::new();
                for kv in props.chunks(2) {
                    let Value::Symbol(k) = &kv[0] else {
                        return self.fail(
                            st,
                            ViolationKind::TypeError,
                            format!("a designator key must be a symbol, got {}", kv[0].type_name()),
                        );
                    };
                    ps.push((k.clone(), kv[1].clone()));
                }
                Value::Desig(Arc::new(Designator { kind: kind.clone(), props: ps }))
            }
            "desig_prop" => {
                let [d, k] = self.arity(st, name, args)?;
                let (Value::Desig(d), Value::Symbol(k)) = (d, k) else {
                    return self.fail(
                        st,
                        ViolationKind::TypeError,
                        format!(
                            "`desig-prop-value` needs a designator and a keyword, got {} and {}",
                            d.type_name(),
                            k.type_name()
                        ),
                    );
                };
                d.props.iter().find(|(key, _)| key == k).map(|(_, v)| v.clone()).unwrap_or_else(Value::nil)
            }
            "abs" => {
                let [x] = self.arity(st, name, args)?;
                let x = self.number_arg(st, name, x)?;
                let zero = Term::int(0);
                Value::Scalar(Term::ite(&Term::lt(&x, &zero), &Term::neg(&x), &x))
            }
            "min" | "max" => {
                let Some((first, rest)) = args.split_first() else {
                    return self.fail(st, ViolationKind::Arity, format!("`{name}` needs at least one argument"));
                };
                let mut acc = self.number_arg(st, name, first)?;
                for a in rest {
                    let y = self.number_arg(st, name, a)?;
                    let (p, q) = promote(&acc, &y);
                    let c = if name == "min" { Term::lt(&q, &p) } else { Term::lt(&p, &q) };
                    acc = Term::ite(&c, &q, &p);
                }
                Value::Scalar(acc)
            }
            "truncate" | "rem" => {
                let [a, b] = self.arity(st, name, args)?;
                let a = self.number_arg(st, name, a)?;
                let b = self.number_arg(st, name, b)?;
                let nonzero = Term::not(&Term::eq(&b, &Term::int(0)));
                if !self.require(st, nonzero, ViolationKind::DivisionByZero, "division by zero") {
                    return Some(None);
                }
                // truncate = floor, plus one when the quotient is negative and inexact.
                let q = Term::floor_div(&a, &b);
                let exact = Term::eq(&Term::mul(&q, &b), &a);
                let neg = Term::lt(&Term::mul(&a, &b), &Term::int(0));
                let fix = Term::and(&neg, &Term::not(&exact));
                let tq = Term::ite(&fix, &Term::add(&q, &Term::int(1)), &q);
                if name == "truncate" {
                    Value::Scalar(tq)
                } else {
                    Value::Scalar(Term::sub(&a, &Term::mul(&b, &tq)))
                }
            }
            "format" => {
                let Some((f, rest)) = args.split_first() else {
                    return self.fail(st, ViolationKind::Arity, "`format` needs a format string".into());
                };
                let f = self.string_arg(st, name, f)?;
                match format_term(&f, rest) {
                    Ok(r) => {
                        let msg = "`format`: a list printed past column 80 (SBCL's pretty printer breaks the line there; seecer does not)";
                        if !self.require(st, r.fits, ViolationKind::Unsupported, msg) {
                            return Some(None);
                        }
                        Value::Scalar(r.text)
                    }
                    Err(FormatError::Unsupported(what)) => {
                        return self.fail(st, ViolationKind::Unsupported, format!("`format`: {what}"))
                    }
                    Err(FormatError::Error(m)) => return self.fail(st, ViolationKind::Error, m),
                }
            }
            // A type error with a message (the compiler's `ecase` fall-through, as in Lisp).
            "type_error" => {
                let msg = if args.is_empty() { "type error".to_string() } else { message(args, &st.model) };
                return self.fail(st, ViolationKind::TypeError, msg);
            }
            "error" => {
                let msg = if args.is_empty() { "error".to_string() } else { message(args, &st.model) };
                return self.fail(st, ViolationKind::Error, msg);
            }
            _ => return self.string_builtin(st, name, args),
        };
        Some(Some(v))
    }

    pub(super) fn fail(&mut self, st: &State, kind: ViolationKind, msg: String) -> R {
        self.error(st, kind, msg);
        Some(None)
    }

    /// Checks the argument count; `None` (path ended) if it is wrong.
    pub(super) fn arity<'v, const N: usize>(
        &mut self,
        st: &State,
        name: &str,
        args: &'v [Value],
    ) -> Option<&'v [Value; N]> {
        match args.try_into() {
            Ok(a) => Some(a),
            Err(_) => {
                self.error(
                    st,
                    ViolationKind::Arity,
                    format!(
                        "`{name}` takes {N} argument{} but was called with {}",
                        if N == 1 { "" } else { "s" },
                        args.len()
                    ),
                );
                None
            }
        }
    }

    fn list_arg<'v>(&mut self, st: &State, name: &str, v: &'v Value) -> Option<&'v [Value]> {
        match v.list_items() {
            Some(items) => Some(items),
            None => {
                self.error(st, ViolationKind::TypeError, format!("`{name}` needs a list, got {}", v.type_name()));
                None
            }
        }
    }

    fn number_arg(&mut self, st: &State, name: &str, v: &Value) -> Option<Term> {
        match v.scalar() {
            Some(t) if v.is_number() => Some(t.clone()),
            _ => {
                self.error(st, ViolationKind::TypeError, format!("`{name}` needs a number, got {}", v.type_name()));
                None
            }
        }
    }

    fn string_arg(&mut self, st: &State, name: &str, v: &Value) -> Option<Arc<str>> {
        match v.scalar().and_then(|t| t.as_const()) {
            Some(Const::Str(s)) => Some(s.clone()),
            None if v.sort() == Some(Sort::Str) => {
                self.error(
                    st,
                    ViolationKind::Unsupported,
                    format!("`{name}` of a symbolic string (one computed from a symbolic value) is not supported"),
                );
                None
            }
            _ => {
                self.error(
                    st,
                    ViolationKind::TypeError,
                    format!("`{name}` needs a concrete string, got {}", v.type_name()),
                );
                None
            }
        }
    }

    fn index_arg(&mut self, st: &State, name: &str, v: &Value) -> Option<usize> {
        match v.scalar().and_then(|t| t.as_int()) {
            Some(i) if !i.is_zero() && i < &num::BigInt::zero() => {
                self.error(st, ViolationKind::TypeError, format!("`{name}` needs a non-negative index, got {i}"));
                None
            }
            Some(i) => Some(i.to_usize().unwrap_or(usize::MAX)),
            None if v.is_number() => {
                self.error(st, ViolationKind::Unsupported, format!("`{name}` with a symbolic index is not supported"));
                None
            }
            None => {
                self.error(
                    st,
                    ViolationKind::TypeError,
                    format!("`{name}` needs an integer index, got {}", v.type_name()),
                );
                None
            }
        }
    }
}

fn promote(a: &Term, b: &Term) -> (Term, Term) {
    match (a.sort(), b.sort()) {
        (Sort::Int, Sort::Real) => (crate::term::to_real(a), b.clone()),
        (Sort::Real, Sort::Int) => (a.clone(), crate::term::to_real(b)),
        _ => (a.clone(), b.clone()),
    }
}

/// The message of `error` (or of a `type-error`): the format string and its arguments as
/// Lisp prints them, with every symbolic value taken from `model` — the counterexample the
/// violation is reported with. A message Lisp prints but seecer cannot is shown as the
/// control string and its arguments, marked as such.
fn message(args: &[Value], model: &Model) -> String {
    let args: Vec<Value> = args.iter().map(|a| concretize(a, model)).collect();
    let Some((f, rest)) = args.split_first() else { return String::new() };
    match f.scalar().and_then(|t| t.as_const()) {
        Some(Const::Str(s)) => format_string(s, rest),
        _ => f.to_string(),
    }
}

/// `(format nil f args…)` of concrete arguments, as text. Where the result is not a
/// constant string (symbolic arguments, or a directive seecer cannot print), the control
/// string and the arguments are shown instead, so a message is never silently wrong.
pub fn format_string(f: &str, args: &[Value]) -> String {
    let fallback = |why: &str| {
        let shown: Vec<String> = args.iter().map(|a| a.to_string()).collect();
        format!("{f:?} {} [seecer cannot print this message: {why}]", shown.join(" "))
    };
    match format_term(f, args) {
        Ok(r) => match (r.text.as_const(), r.fits.as_bool()) {
            (Some(Const::Str(s)), Some(true)) => s.to_string(),
            (_, Some(false)) => fallback("SBCL's pretty printer breaks a list printed past column 80"),
            _ => fallback("it depends on symbolic values"),
        },
        Err(FormatError::Unsupported(w)) | Err(FormatError::Error(w)) => fallback(&w),
    }
}
