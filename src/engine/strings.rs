//! The string built-ins behind `string=`, `string<`, `string-upcase`, `concatenate 'string`
//! and friends. They accept Lisp's string designators (strings, symbols, `nil`/`t`,
//! characters) and work on symbolic strings through the string terms; the one thing without
//! an exact term — the mismatch index of two symbolic strings — is `unsupported`.

use super::builtins::R;
use super::format::{convert_case, print, Case, FormatError};
use super::interp::Executor;
use super::state::State;
use super::value::Value;
use super::ViolationKind;
use crate::term::{Const, Sort, Term};

/// Longest constant string the mismatch index is unrolled over.
const MAX_UNROLL: usize = 4096;

impl Executor<'_> {
    /// Runs string built-in `name` (one of `BUILTINS`); `None` if the path ended.
    pub(super) fn string_builtin(&mut self, st: &mut State, name: &str, args: &[Value]) -> R {
        let v = match name {
            "string_eq" | "string_lt" | "string_mismatch" => {
                let [a, b] = self.arity(st, name, args)?;
                let a = self.designator_arg(st, name, a)?;
                let b = self.designator_arg(st, name, b)?;
                match name {
                    "string_eq" => Value::Scalar(Term::eq(&a, &b)),
                    "string_lt" => Value::Scalar(Term::str_lt(&a, &b)),
                    _ => match mismatch(&a, &b) {
                        Some(t) => Value::Scalar(t),
                        None => {
                            return self.fail(
                                st,
                                ViolationKind::Unsupported,
                                "the mismatch index of two symbolic strings (the value of `string/=`, `string<`, …) is not supported".into(),
                            )
                        }
                    },
                }
            }
            "string" => {
                let [a] = self.arity(st, name, args)?;
                Value::Scalar(self.designator_arg(st, name, a)?)
            }
            "string_upcase" | "string_downcase" | "string_capitalize" => {
                let [a] = self.arity(st, name, args)?;
                let s = self.designator_arg(st, name, a)?;
                let case = match name {
                    "string_upcase" => Case::Up,
                    "string_downcase" => Case::Down,
                    _ => Case::Words,
                };
                match convert_case(&s, case) {
                    Ok(t) => Value::Scalar(t),
                    Err(FormatError::Unsupported(m) | FormatError::Error(m) | FormatError::Type(m)) => {
                        return self.fail(st, ViolationKind::Unsupported, format!("`{}`: {m}", name.replace('_', "-")))
                    }
                }
            }
            "concatenate_string" => {
                let mut parts = Vec::with_capacity(args.len());
                for a in args {
                    match a {
                        Value::Scalar(t) if t.sort() == Sort::Str => parts.push(t.clone()),
                        // nil is the empty sequence.
                        Value::Scalar(t) if t.as_bool() == Some(false) => {}
                        // A list of characters is a sequence of them.
                        Value::List(l) if l.iter().all(|x| matches!(x, Value::Char(_))) => {
                            for x in l.iter() {
                                parts.push(self.char_text_arg(st, "concatenate", x)?);
                            }
                        }
                        _ => {
                            return self.fail(
                                st,
                                ViolationKind::TypeError,
                                format!("`concatenate 'string` needs strings, got {}", a.type_name()),
                            )
                        }
                    }
                }
                Value::Scalar(Term::str_concat(&parts))
            }
            _ => return self.char_builtin(st, name, args),
        };
        Some(v)
    }

    /// A character's one-character string. A symbolic code that is no `ite` of constants
    /// gives an `ite` over the 128 ASCII codes, where it is one of them (else `unsupported`);
    /// a surrogate code is `unsupported` too.
    fn char_text_arg(&mut self, st: &mut State, name: &str, v: &Value) -> Option<Term> {
        match super::chars::char_string(v) {
            Some(t) => Some(t),
            None if matches!(v, Value::Char(c) if !c.is_const()) => {
                let Value::Char(c) = v else { return None };
                let ascii = Term::lt(c, &Term::int(128));
                let msg = format!("`{}` of a symbolic character that may be outside ASCII", name.replace('_', "-"));
                if !self.require(st, ascii, ViolationKind::Unsupported, &msg) {
                    return None;
                }
                let mut t = Term::string("\u{7f}");
                for code in (0u8..127).rev() {
                    let text = char::from(code).to_string();
                    t = Term::ite(&Term::eq(c, &Term::int(code)), &Term::string(&text), &t);
                }
                Some(t)
            }
            None => {
                self.error(
                    st,
                    ViolationKind::Unsupported,
                    format!("`{}` of the character {v}: its text depends on a symbolic code", name.replace('_', "-")),
                );
                None
            }
        }
    }

    /// A string designator (string, symbol, `nil`, `t`, character) as a string term.
    fn designator_arg(&mut self, st: &mut State, name: &str, v: &Value) -> Option<Term> {
        match v {
            Value::Scalar(t) if t.sort() == Sort::Str => Some(t.clone()),
            Value::Char(_) => self.char_text_arg(st, name, v),
            Value::Symbol(_) => print(v, false, 10).ok(),
            Value::Scalar(t) if t.sort() == Sort::Bool => print(v, false, 10).ok(),
            _ => {
                self.error(
                    st,
                    ViolationKind::TypeError,
                    format!("`{}` needs a string, got {}", name.replace('_', "-"), v.type_name()),
                );
                None
            }
        }
    }
}

/// Lisp's mismatch index of two strings known to differ: the first position where they
/// differ or one ends. Exact when at least one side is constant (an `ite` over its
/// prefixes); `None` when both are symbolic.
fn mismatch(a: &Term, b: &Term) -> Option<Term> {
    let (ca, cb) = (const_str(a), const_str(b));
    if let (Some(x), Some(y)) = (&ca, &cb) {
        let n = x.chars().zip(y.chars()).take_while(|(p, q)| p == q).count();
        return Some(Term::int(n));
    }
    let (c, s) = match (ca, cb) {
        (Some(c), None) => (c, b),
        (None, Some(c)) => (c, a),
        _ => return None,
    };
    let chars: Vec<char> = c.chars().collect();
    if chars.len() > MAX_UNROLL {
        return None;
    }
    // The first i whose prefix c[..=i] is not a prefix of s; len(c) if all are.
    let mut idx = Term::int(chars.len());
    for i in (0..chars.len()).rev() {
        let prefix: String = chars[..=i].iter().collect();
        let matches = Term::str_prefix(&Term::string(&prefix), s);
        idx = Term::ite(&matches, &idx, &Term::int(i));
    }
    Some(idx)
}

fn const_str(t: &Term) -> Option<String> {
    match t.as_const() {
        Some(Const::Str(s)) => Some(s.to_string()),
        _ => None,
    }
}
