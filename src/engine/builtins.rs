//! Built-in functions: called when a call names no function of the program. They give IPVL
//! the Lisp data the compiler needs (lists, symbols, designators, strings) and the numeric
//! functions that are terms rather than control flow (`abs`, `min`, `truncate`, …).
//! None of them forks: where Lisp would branch on a symbolic value they build `ite` terms.

use super::format::{format_term, FormatError, BAD_FORMAT};
use super::interp::{concretize, Executor};
use super::state::State;
use super::value::{equal, Designator, FloatFormat, Value};
use super::ViolationKind;
use crate::term::{Const, Model, Sort, Term};
use num::{ToPrimitive, Zero};
use std::sync::Arc;

/// The names live in IPVL (the compiler must not reach into the engine for them).
pub use crate::ipvl::builtins::BUILTINS;

/// A built-in's result: `None` if the path ended (exactly one violation was reported).
pub(super) type R = Option<Value>;

/// The name a plan knows a built-in by, for messages (`set_nth` is `(setf nth)`).
fn shown(name: &str) -> &str {
    match name {
        "set_nth" => "(setf nth)",
        "desig_prop" => "desig-prop-value",
        "type_error" => "ecase",
        "format_later" => "format",
        "symbol" => "quote",
        "designator" => "a",
        _ => name,
    }
}

/// The built-ins that are Lisp sequence functions (a string is a sequence), by the name the
/// plan knows them by.
const SEQUENCE_FUNCTIONS: &[&str] =
    &["length", "reverse", "find", "position", "count", "remove", "elt", "subseq", "every", "some", "reduce"];

/// `car` (or else `cdr`) of list value `l`, whose elements are `items`: the one place that
/// says what they give (the `builtins` fast path calls it too).
pub(super) fn car_cdr(car: bool, items: &[Value], l: &Value) -> Value {
    match (car, items.first(), l) {
        (_, None, _) => Value::nil(),
        (true, Some(x), _) => x.clone(),
        (false, _, Value::List(l)) => Value::list_of(l[1..].to_vec(), l.cells()[1..].to_vec()),
        _ => Value::nil(),
    }
}

impl Executor<'_> {
    /// Runs built-in `name`; `None` if there is no such built-in, `Some(None)` if the path
    /// ended (a violation was reported). The check for the name comes first and apart from
    /// the body, so an argument error inside the body (`?` on a failed check) can only end
    /// the path, never fall back to "unknown function" (which gave a second violation).
    pub(super) fn builtin(&mut self, st: &mut State, name: &str, args: &[Value]) -> Option<Option<Value>> {
        if !BUILTINS.contains(&name) {
            return None;
        }
        Some(self.builtin_body(st, name, args))
    }

    /// Runs built-in `name`, which must be one of [`BUILTINS`].
    pub(super) fn builtin_body(&mut self, st: &mut State, name: &str, args: &[Value]) -> R {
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
            // `(= x y)` and `zerop` compare numbers only: anything else is a type error, as
            // in Lisp (IPVL's `=` itself is structural).
            "check_number" => {
                let [x, op] = self.arity(st, name, args)?;
                let op = match op.scalar().and_then(|t| t.as_const()) {
                    Some(Const::Str(s)) => s.clone(),
                    _ => Arc::from("="),
                };
                self.number_arg(st, &op, x)?;
                x.clone()
            }
            // Before `round` by a divisor and `expt` (the compiler's arithmetic for them
            // would not round as SBCL does): `float_ops.rs`.
            "float_check" => {
                let [what, a, b] = self.arity(st, name, args)?;
                let what = match what.scalar().and_then(|t| t.as_const()) {
                    Some(Const::Str(s)) => s.clone(),
                    _ => Arc::from("round"),
                };
                if &*what == "expt" {
                    self.float_expt_ok(st, a, b)?;
                } else if !self.float_division_ok(st, &what, a, b, true) {
                    return None;
                }
                Value::nil()
            }
            // `float_widen(y, x)`: `y` in the format Lisp's contagion gives `x` and `y` when
            // both are floats and `x`'s is the wider (a single to a double is exact: the value
            // stays, the format changes); else `y` itself. The remainder of `floor` and its
            // kin is `x - q*y` after that contagion (hunt8 003: `(truncate 6d0 0.3)` rounded
            // `q*y` to single first).
            "float_widen" => {
                let [y, x] = self.arity(st, name, args)?;
                match (y, x.float_format()) {
                    (Value::Float(t, fy), Some(fx)) if fx > *fy => Value::Float(t.clone(), fx),
                    _ => y.clone(),
                }
            }
            // A list argument of a function the compiler inlines (`endp`): its value if it is
            // a list, else a type error naming that function.
            "check_list" => {
                let [x, op] = self.arity(st, name, args)?;
                let op = match op.scalar().and_then(|t| t.as_const()) {
                    Some(Const::Str(s)) => s.to_string(),
                    _ => "endp".to_string(),
                };
                self.list_arg(st, &op, x)?;
                x.clone()
            }
            // `evenp`/`oddp` take integers only.
            "check_integer" => {
                let [x, op] = self.arity(st, name, args)?;
                let op = match op.scalar().and_then(|t| t.as_const()) {
                    Some(Const::Str(s)) => s.clone(),
                    _ => Arc::from("evenp"),
                };
                let int = Self::integer_term(x).unwrap_or_else(|| Term::bool(false));
                let msg = format!(
                    "`{op}` needs an integer, got {}",
                    match x {
                        Value::Scalar(t) if x.is_number() && t.is_const() => x.to_string(),
                        _ => x.type_name().to_string(),
                    }
                );
                if !self.require(st, int, ViolationKind::TypeError, &msg) {
                    return None;
                }
                x.clone()
            }
            "typep" => Value::Scalar(self.typep(st, args)?),
            // An operation outside what seecer models, found at run time (`expt` with a
            // non-integer exponent): the message says which.
            "unsupported" => {
                let msg = match args.first().and_then(|a| a.scalar()).and_then(|t| t.as_const()) {
                    Some(Const::Str(s)) => s.to_string(),
                    _ => "an operation seecer does not model".to_string(),
                };
                return self.fail(st, ViolationKind::Unsupported, msg);
            }
            // A call the compiler found to have the wrong number of arguments (SBCL warns and
            // signals a program-error when it runs): the plan's function name and the count.
            "wrong_arity" => {
                let shown = match args.first().and_then(|a| a.scalar()).and_then(|t| t.as_const()) {
                    Some(Const::Str(s)) => s.to_string(),
                    _ => "a function".to_string(),
                };
                let n = args.len().saturating_sub(1);
                return self.fail(
                    st,
                    ViolationKind::Arity,
                    format!("`{shown}` was called with {n} argument{}", if n == 1 { "" } else { "s" }),
                );
            }
            "list" => Value::list(args.to_vec()),
            // A quoted literal's list (the compiler's `quote`): its cells are the literal's.
            "quote_list" => Value::literal_list(args.to_vec()),
            // One new cell in front of the tail's (shared, as in Lisp).
            "cons" => {
                let [a, b] = self.arity(st, name, args)?;
                let (Some(rest), Some(cells)) = (b.list_items(), b.list_cells()) else {
                    return self.fail(
                        st,
                        ViolationKind::Unsupported,
                        format!("`cons` onto a {} (dotted pairs are not supported)", b.type_name()),
                    );
                };
                let mut v = Vec::with_capacity(rest.len() + 1);
                v.push(a.clone());
                v.extend_from_slice(rest);
                let mut c = super::cells::fresh(1, false);
                c.extend_from_slice(cells);
                Value::list_of(v, c)
            }
            "car" | "cdr" => {
                let [l] = self.arity(st, name, args)?;
                let items = self.list_arg(st, name, l)?;
                car_cdr(name == "car", items, l)
            }
            "nth" => {
                let [i, l] = self.arity(st, name, args)?;
                let i = self.index_arg(st, name, i)?;
                let items = self.list_arg(st, name, l)?;
                items.get(i).cloned().unwrap_or_else(Value::nil)
            }
            // `(setf (nth i l) x)`: the `i`-th cell's car, in every list of the state that holds
            // it (`cells::write_car`); the value is `x`, as `setf`'s.
            "set_nth" => {
                // An optional fourth argument names the place as the plan wrote it (`car`, `nth`).
                let (args, place) = match args {
                    [_, _, _, p] => match p.scalar().and_then(|t| t.as_const()) {
                        Some(Const::Str(s)) => (&args[..3], s.to_string()),
                        _ => (&args[..3], "nth".to_string()),
                    },
                    _ => (args, "nth".to_string()),
                };
                let [i, l, x] = self.arity(st, name, args)?;
                let i = self.index_arg(st, name, i)?;
                let items = self.list_arg(st, name, l)?;
                let Some(&cell) = l.list_cells().and_then(|c| c.get(i)) else {
                    // Lisp sets the car of the `i`th tail, which is nil: a type error.
                    return self.fail(
                        st,
                        ViolationKind::TypeError,
                        format!(
                            "`(setf {place})`: index {i} is past the end of a list of length {}: the value nil is not a cons",
                            items.len()
                        ),
                    );
                };
                match super::cells::write_car(st, cell, x) {
                    Ok(()) => x.clone(),
                    Err(super::cells::WriteError::Literal) => {
                        return self.fail(
                            st,
                            ViolationKind::Unsupported,
                            format!(
                                "`(setf {place})` of a quoted literal list: modifying a literal is undefined in Lisp"
                            ),
                        )
                    }
                    Err(super::cells::WriteError::Circular) => {
                        return self.fail(
                            st,
                            ViolationKind::Unsupported,
                            format!(
                                "`(setf {place})` would make a list contain itself: circular lists are not supported"
                            ),
                        )
                    }
                }
            }
            "length" => {
                let [l] = self.arity(st, name, args)?;
                if let Some(t) = l.scalar().filter(|t| t.sort() == Sort::Str) {
                    return Some(Value::Scalar(Term::str_len(t)));
                }
                let items = self.list_arg(st, name, l)?;
                Value::Scalar(Term::int(items.len()))
            }
            // Copies every argument but the last, whose cells the result shares (as in Lisp).
            "append" => {
                let mut out = Vec::new();
                let mut cells = Vec::new();
                for (i, a) in args.iter().enumerate() {
                    let last = i + 1 == args.len();
                    if last && a.list_items().is_none() {
                        // Lisp's `(append '(1) 2)` is the dotted list `(1 . 2)`, no error.
                        return self.fail(
                            st,
                            ViolationKind::Unsupported,
                            format!("`append` onto a {} (dotted lists are not supported)", a.type_name()),
                        );
                    }
                    let items = self.list_arg(st, name, a)?;
                    out.extend_from_slice(items);
                    match (last, a.list_cells()) {
                        (true, Some(c)) => cells.extend_from_slice(c),
                        _ => cells.extend(super::cells::fresh(items.len(), false)),
                    }
                }
                Value::list_of(out, cells)
            }
            "reverse" => {
                let [l] = self.arity(st, name, args)?;
                let mut items = self.list_arg(st, name, l)?.to_vec();
                items.reverse();
                Value::list(items)
            }
            // `eq`/`eql`: identity. Lists are the same object iff their first cells are (cells
            // are allocated as Lisp allocates conses, `cells.rs`); two distinct literals may be
            // one object (Lisp may coalesce constants), so their `eql` is decided only where
            // their contents differ. Strings and designators are values: when both sides are
            // such objects with possibly equal contents the answer depends on identity, which
            // is not modelled for them (the same object, by sharing, is identical).
            // `eq` is `eql` but for integers: SBCL boxes those outside the fixnum range
            // (bignums), and two bignums are `eq` only if they are one object, which seecer
            // does not model; equal integers that may be bignums are an identity question.
            "eql" | "eq" => {
                let [a, b] = self.arity(st, name, args)?;
                let object = |v: &Value| match v {
                    Value::List(_) | Value::Desig(_) => true,
                    Value::Scalar(t) => t.sort() == Sort::Str,
                    Value::Symbol(_) | Value::Float(..) | Value::Char(_) => false,
                };
                let (same, known) = match (a, b) {
                    (Value::List(x), Value::List(y)) => {
                        let same = x.head() == y.head();
                        (same, same || !x.head().is_literal() || !y.head().is_literal())
                    }
                    (Value::Desig(x), Value::Desig(y)) => (Arc::ptr_eq(x, y), false),
                    _ => (false, false),
                };
                if known {
                    return Some(Value::bool(same));
                }
                // Numbers: `equal` compares them as `eql` does (a float never equals a
                // rational or a float of the other format).
                let e = equal(a, b);
                if object(a) && object(b) && !same && e.as_bool() != Some(false) {
                    let what = match a {
                        Value::List(_) => {
                            "two literal lists: seecer does not model whether Lisp coalesced them".to_string()
                        }
                        _ => format!(
                            "two {}s: seecer does not model the identity of strings and designators",
                            a.type_name()
                        ),
                    };
                    return self.fail(st, ViolationKind::Unsupported, format!("`{name}` of {what}"));
                }
                if name == "eq" {
                    self.eq_numbers(st, a, b, &e)?;
                }
                Value::Scalar(if same { Term::bool(true) } else { e })
            }
            // `(float x)` (a single float) and `(float x proto)` (of `proto`'s format); a float
            // without a prototype stays as it is.
            "float" => {
                let (x, proto) = match args {
                    [x] => (x, None),
                    [x, p] => (x, Some(p)),
                    _ => return self.fail(st, ViolationKind::Arity, "`float` takes 1 or 2 arguments".into()),
                };
                self.number_arg(st, name, x)?;
                let f = match proto {
                    None => x.float_format().unwrap_or(FloatFormat::Single),
                    Some(p) => match p.float_format() {
                        Some(f) => f,
                        None => {
                            return self.fail(
                                st,
                                ViolationKind::TypeError,
                                format!("`float` needs a float as its prototype, got {}", p.type_name()),
                            )
                        }
                    },
                };
                self.coerce_float(st, x, f)?
            }
            "rational" => {
                let [x] = self.arity(st, name, args)?;
                Value::Scalar(self.number_arg(st, name, x)?)
            }
            "equal" => {
                let [a, b] = self.arity(st, name, args)?;
                Value::Scalar(equal(a, b))
            }
            "symbol" => {
                let [s] = self.arity(st, name, args)?;
                match s.scalar().and_then(|t| t.as_const()) {
                    Some(Const::Str(text)) => Value::symbol_in(text),
                    _ => Value::Symbol(self.string_arg(st, name, s)?),
                }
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
                let v = x;
                let x = self.number_arg(st, name, x)?;
                let zero = Term::int(0);
                v.contagion(v, Term::ite(&Term::lt(&x, &zero), &Term::neg(&x), &x))
            }
            "min" | "max" => {
                let Some((first, rest)) = args.split_first() else {
                    return self.fail(
                        st,
                        ViolationKind::Arity,
                        format!("`{}` needs at least one argument", shown(name)),
                    );
                };
                self.number_arg(st, name, first)?;
                let mut acc = first.clone();
                for a in rest {
                    let y = self.number_arg(st, name, a)?;
                    let Some(x) = acc.scalar().cloned() else { break };
                    let (p, q) = promote(&x, &y);
                    let c = if name == "min" { Term::lt(&q, &p) } else { Term::lt(&p, &q) };
                    // The result is one of the arguments as it is (SBCL: `(max 1 2.0)` is 2.0,
                    // `(max 3 2.0)` is 3), so its kind is the chosen argument's.
                    acc = match (c.as_bool(), acc.float_format() == a.float_format()) {
                        (Some(true), _) => a.clone(),
                        (Some(false), _) => acc,
                        (None, true) => acc.contagion(a, Term::ite(&c, &q, &p)),
                        (None, false) => {
                            return self.fail(
                                st,
                                ViolationKind::Unsupported,
                                format!("`{name}` of a float and a rational where which is greater depends on symbolic values: whether the result is a float would be symbolic"),
                            )
                        }
                    };
                }
                acc
            }
            "truncate" | "rem" => {
                let [va, vb] = self.arity(st, name, args)?;
                let a = self.number_arg(st, name, va)?;
                let b = self.number_arg(st, name, vb)?;
                let nonzero = Term::not(&Term::eq(&b, &Term::int(0)));
                if !self.require(st, nonzero, ViolationKind::DivisionByZero, "division by zero") {
                    return None;
                }
                if !self.float_division_ok(st, name, va, vb, false) {
                    return None;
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
                    va.contagion(vb, Term::sub(&a, &Term::mul(&b, &tq)))
                }
            }
            "format" | "format_later" => {
                let Some((f, rest)) = args.split_first() else {
                    return self.fail(st, ViolationKind::Arity, "`format` needs a format string".into());
                };
                let f = self.string_arg(st, name, f)?;
                match format_term(&f, rest) {
                    Ok(r) => {
                        let msg = "`format`: a list printed past column 80 (SBCL's pretty printer breaks the line there; seecer does not)";
                        if !self.require(st, r.fits, ViolationKind::Unsupported, msg) {
                            return None;
                        }
                        Value::Scalar(r.text)
                    }
                    Err(FormatError::Unsupported(what)) => {
                        return self.fail(st, ViolationKind::Unsupported, format!("`format`: {what}"))
                    }
                    // SBCL's `format-error`; the message is the SBCL prelude's too.
                    // A condition's message (`fail "…"`, `error "…"`): Lisp formats it only when
                    // the condition is printed, so the error waits for that (`format.rs`).
                    Err(FormatError::Error(_) | FormatError::Type(_)) if name == "format_later" => {
                        Value::Symbol(Arc::from(BAD_FORMAT))
                    }
                    Err(FormatError::Type(m)) => return self.fail(st, ViolationKind::TypeError, m),
                    Err(FormatError::Error(_)) => {
                        return self.fail(st, ViolationKind::Error, format!("format error in control string: {f}"))
                    }
                }
            }
            // A type error with a message (the compiler's `ecase` fall-through, as in Lisp).
            "type_error" => {
                let msg = if args.is_empty() { "type error".to_string() } else { message(args, &st.model) };
                return self.fail(st, ViolationKind::TypeError, msg);
            }
            "error" => {
                // A number, character or list is no condition designator: SBCL signals a
                // type-error (hunt6 013).
                let bad = match args.first() {
                    Some(Value::Scalar(t)) => matches!(t.sort(), Sort::Int | Sort::Real),
                    Some(Value::Float(..) | Value::Char(_) | Value::List(_)) => true,
                    _ => false,
                };
                if bad {
                    let msg = format!(
                        "the value {} is not of type (OR STRING SYMBOL CONDITION)",
                        message(&args[..1], &st.model)
                    );
                    return self.fail(st, ViolationKind::TypeError, msg);
                }
                // A symbol reaches here only computed at run time (the compiler takes a quoted
                // condition type itself, and its own calls pass a control string). A keyword,
                // `nil` or `t` names no condition class: SBCL's type-error (hunt7 001). Another
                // symbol might name one, which is not modelled.
                let symbol = match args.first() {
                    Some(Value::Symbol(s)) => Some((s.to_string(), s.starts_with(':'))),
                    Some(Value::Scalar(t)) if t.sort() == Sort::Bool => {
                        t.as_bool().map(|b| (if b { "T" } else { "NIL" }.to_string(), true))
                    }
                    _ => None,
                };
                if let Some((name, keyword_or_constant)) = symbol {
                    if !keyword_or_constant {
                        return self.fail(
                            st,
                            ViolationKind::Unsupported,
                            format!("`error` of the symbol {name} computed at run time (it may name a condition type)"),
                        );
                    }
                    let msg = format!("{} does not designate a condition class.", name.to_uppercase());
                    return self.fail(st, ViolationKind::TypeError, msg);
                }
                let msg = if args.is_empty() { "error".to_string() } else { message(args, &st.model) };
                return self.fail(st, ViolationKind::Error, msg);
            }
            // A CRAM failure no handler took (the compiler's `fail`, see `lower/failures.rs`).
            "unhandled_failure" => {
                let msg = if args.is_empty() { "unhandled failure".to_string() } else { message(args, &st.model) };
                return self.fail(st, ViolationKind::UnhandledFailure, msg);
            }
            // Where a failure is signalled, kept in its condition object: the position and
            // the callers' call sites as integers (function index, or -1 for the top level;
            // instruction index), innermost first.
            "signal_site" => {
                let mut out = Vec::new();
                for (f, ip) in Self::site_of(st) {
                    out.push(Value::Scalar(Term::int(f.map_or(-1, |f| f as i64))));
                    out.push(Value::Scalar(Term::int(ip as i64)));
                }
                Value::list(out)
            }
            // `violation_at(site, kind, fmt, args…)`: the violation `kind` ("error" or
            // "unhandled-failure") reported at `site` (from `signal_site`) with that stack:
            // a failure every handler declined is reported where it was signalled.
            "violation_at" => {
                let kind = match args.get(1).and_then(|k| k.scalar()).and_then(|t| t.as_const()) {
                    Some(Const::Str(k)) if &**k == "error" => ViolationKind::Error,
                    _ => ViolationKind::UnhandledFailure,
                };
                let msg = if args.len() > 2 { message(&args[2..], &st.model) } else { "unhandled failure".to_string() };
                let site = args.first().and_then(|s| self.decode_site(s));
                return match site {
                    Some(site) => {
                        self.error_at(st, kind, msg, site);
                        None
                    }
                    None => self.fail(st, kind, msg),
                };
            }
            // Whether two lists of symbols share one: the active handlers' condition types
            // against a condition's types (both built by the compiler, always concrete).
            "fh_active" => {
                let [a, b] = self.arity(st, name, args)?;
                let syms = |v: &Value| -> Vec<Arc<str>> {
                    match v {
                        Value::List(xs) => xs
                            .iter()
                            .filter_map(|x| if let Value::Symbol(s) = x { Some(s.clone()) } else { None })
                            .collect(),
                        _ => Vec::new(),
                    }
                };
                let (a, b) = (syms(a), syms(b));
                Value::bool(a.iter().any(|x| b.contains(x)))
            }
            _ => return self.string_builtin(st, name, args),
        };
        Some(v)
    }

    /// A site made by `signal_site`, checked against the program (else `None`: reported at
    /// the current instruction instead).
    fn decode_site(&self, v: &Value) -> Option<Vec<(Option<crate::ipvl::FuncId>, usize)>> {
        let items = v.list_items()?;
        let int = |x: &Value| match x.scalar().and_then(|t| t.as_const()) {
            Some(Const::Int(i)) => i64::try_from(i).ok(),
            _ => None,
        };
        let mut out = Vec::new();
        for pair in items.chunks(2) {
            let [f, ip] = pair else { return None };
            let (f, ip) = (int(f)?, usize::try_from(int(ip)?).ok()?);
            let f = if f < 0 { None } else { Some(usize::try_from(f).ok()?) };
            if f.is_some_and(|f| f >= self.prog.functions.len()) || ip >= self.prog.body(f).len() {
                return None;
            }
            out.push((f, ip));
        }
        (!out.is_empty()).then_some(out)
    }

    pub(super) fn fail(&mut self, st: &State, kind: ViolationKind, msg: String) -> R {
        self.error(st, kind, msg);
        None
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
                        "`{}` takes {N} argument{} but was called with {}",
                        shown(name),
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
            // Lisp's sequence functions take strings too, which seecer's take only as lists:
            // not a `type-error` Lisp would never signal.
            None if v.sort() == Some(Sort::Str) && SEQUENCE_FUNCTIONS.contains(&shown(name)) => {
                self.error(
                    st,
                    ViolationKind::Unsupported,
                    format!("`{}` of a string: seecer's sequence functions take lists only", shown(name)),
                );
                None
            }
            None => {
                self.error(
                    st,
                    ViolationKind::TypeError,
                    format!("`{}` needs a list, got {}", shown(name), v.type_name()),
                );
                None
            }
        }
    }

    fn number_arg(&mut self, st: &State, name: &str, v: &Value) -> Option<Term> {
        match v.scalar() {
            Some(t) if v.is_number() => Some(t.clone()),
            _ => {
                self.error(
                    st,
                    ViolationKind::TypeError,
                    format!("`{}` needs a number, got {}", shown(name), v.type_name()),
                );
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
                    format!("`{}` needs a concrete string, got {}", shown(name), v.type_name()),
                );
                None
            }
        }
    }

    fn index_arg(&mut self, st: &State, name: &str, v: &Value) -> Option<usize> {
        match v.scalar().and_then(|t| t.as_int()) {
            Some(i) if !i.is_zero() && i < &num::BigInt::zero() => {
                self.error(
                    st,
                    ViolationKind::TypeError,
                    format!("`{}` needs a non-negative index, got {i}", shown(name)),
                );
                None
            }
            Some(i) => Some(i.to_usize().unwrap_or(usize::MAX)),
            None if v.is_number() => {
                self.error(
                    st,
                    ViolationKind::Unsupported,
                    format!("`{}` with a symbolic index is not supported", shown(name)),
                );
                None
            }
            None => {
                self.error(
                    st,
                    ViolationKind::TypeError,
                    format!("`{}` needs an integer index, got {}", shown(name), v.type_name()),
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
        Err(FormatError::Unsupported(w) | FormatError::Error(w) | FormatError::Type(w)) => fallback(&w),
    }
}
