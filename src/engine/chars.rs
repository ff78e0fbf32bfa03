//! Characters ([`Value::Char`]): a character is its code point, an `Int` term, so a character
//! chosen by a symbolic value stays one term and `char=`, `char<`, `char-code`, `code-char`
//! are exact for every code. The case and class functions (`char-upcase`, `alpha-char-p`,
//! `digit-char-p`, …) and `prin1` are exact on ASCII (codes below 128), where SBCL's answers
//! are the standard's; outside it SBCL follows Unicode tables (and prints characters by their
//! Unicode names) that seecer does not carry, so such a character — or a symbolic one that may
//! be such — is `unsupported` there, never a guess.

use super::builtins::R;
use super::interp::Executor;
use super::state::State;
use super::value::Value;
use super::ViolationKind;
use crate::term::{Const, Kind, Op, Term};
use num::ToPrimitive;

/// `char-code-limit` in SBCL: codes are 0 … 1114111.
pub const CODE_LIMIT: u32 = 1_114_112;

/// The most `ite` leaves a symbolic character's printing is unrolled over.
const MAX_LEAVES: usize = 4096;

/// SBCL's names of the ASCII characters that are not graphic (`char-name`, `prin1`, `~:c`).
const CONTROL_NAMES: [&str; 32] = [
    "Nul",
    "Soh",
    "Stx",
    "Etx",
    "Eot",
    "Enq",
    "Ack",
    "Bel",
    "Backspace",
    "Tab",
    "Newline",
    "Vt",
    "Page",
    "Return",
    "So",
    "Si",
    "Dle",
    "Dc1",
    "Dc2",
    "Dc3",
    "Dc4",
    "Nak",
    "Syn",
    "Etb",
    "Can",
    "Em",
    "Sub",
    "Esc",
    "Fs",
    "Gs",
    "Rs",
    "Us",
];

/// The constant code of a character term, if it is one.
fn code_of(t: &Term) -> Option<u32> {
    match t.as_const() {
        Some(Const::Int(i)) => i.to_u32(),
        _ => None,
    }
}

/// The `char` of a code (`None` for a surrogate or a code past the limit).
fn to_char(code: u32) -> Option<char> {
    char::from_u32(code)
}

/// How a character prints: `princ` (`~a`, `~c`), `prin1` (`~s`, `~@c`: `#\a`, `#\ ` for the
/// space, `#\Newline`), or `~:c` (the name of a non-graphic character, else the character).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum CharStyle {
    Princ,
    Prin1,
    Name,
}

/// The text of character `code` in `style`, as SBCL prints it; `None` where SBCL uses its
/// Unicode tables (`prin1` and `~:c` of a code of 128 or more: `#\LATIN_SMALL_LETTER_E_…`)
/// or the code is no `char` (a surrogate).
pub fn char_text(code: u32, style: CharStyle) -> Option<String> {
    let c = to_char(code)?;
    let name = match code {
        0..=31 => Some(CONTROL_NAMES[code as usize]),
        127 => Some("Rubout"),
        _ => None,
    };
    Some(match style {
        CharStyle::Princ => c.to_string(),
        _ if code >= 128 => return None,
        CharStyle::Prin1 => format!("#\\{}", name.map_or_else(|| c.to_string(), str::to_string)),
        CharStyle::Name if code == 32 => "Space".to_string(),
        CharStyle::Name => name.map_or_else(|| c.to_string(), str::to_string),
    })
}

/// `f` applied to every constant leaf of `t`, an `ite` tree over constant codes (what `char`
/// of a constant string at a symbolic index gives); `None` if a leaf is not constant, `f`
/// fails on one, or there are more than [`MAX_LEAVES`].
pub fn map_leaves(t: &Term, f: &mut dyn FnMut(u32) -> Option<Term>) -> Option<Term> {
    fn go(t: &Term, f: &mut dyn FnMut(u32) -> Option<Term>, budget: &mut usize) -> Option<Term> {
        *budget = budget.checked_sub(1)?;
        if let Some(c) = code_of(t) {
            return f(c);
        }
        match t.kind() {
            Kind::App(Op::Ite, a) if a.len() == 3 => {
                let x = go(&a[1], f, budget)?;
                let y = go(&a[2], f, budget)?;
                Some(Term::ite(&a[0], &x, &y))
            }
            _ => None,
        }
    }
    let mut budget = 2 * MAX_LEAVES;
    go(t, f, &mut budget)
}

/// Character `t` printed in `style` as a string term; `None` where it has no exact text.
pub fn print_char(t: &Term, style: CharStyle) -> Option<Term> {
    map_leaves(t, &mut |c| char_text(c, style).map(|s| Term::string(&s)))
}

/// The character as seecer's messages show it (`#\a`), or `(code-char N)` of its code term.
pub fn display(t: &Term) -> String {
    match code_of(t).and_then(|c| char_text(c, CharStyle::Prin1)) {
        Some(s) => s,
        None => match code_of(t).and_then(to_char) {
            Some(c) => format!("#\\{c}"),
            None => format!("(code-char {t})"),
        },
    }
}

fn in_range(t: &Term, lo: u32, hi: u32) -> Term {
    Term::and(&Term::le(&Term::int(lo), t), &Term::le(t, &Term::int(hi)))
}

fn ascii(t: &Term) -> Term {
    Term::lt(t, &Term::int(128))
}

/// The class tests, over an ASCII code term (see the module doc).
fn class(name: &str, c: &Term) -> Option<Term> {
    let upper = in_range(c, 65, 90);
    let lower = in_range(c, 97, 122);
    let alpha = Term::or(&upper, &lower);
    let graphic = in_range(c, 32, 126);
    Some(match name {
        "upper-case-p" => upper,
        "lower-case-p" => lower,
        "both-case-p" | "alpha-char-p" => alpha,
        "alphanumericp" => Term::or(&alpha, &in_range(c, 48, 57)),
        "graphic-char-p" => graphic,
        "standard-char-p" => Term::or(&graphic, &Term::eq(c, &Term::int(10))),
        _ => return None,
    })
}

/// `digit-char-p`'s weight of ASCII code `c` in `radix` (2 … 36) and whether it has one.
fn digit(c: &Term, radix: u32) -> (Term, Term) {
    let dec = in_range(c, 48, 48 + radix.min(10) - 1);
    let mut has = dec.clone();
    let mut weight = Term::sub(c, &Term::int(48));
    if radix > 10 {
        let up = in_range(c, 65, 65 + radix - 11);
        let low = in_range(c, 97, 97 + radix - 11);
        has = Term::or(&has, &Term::or(&up, &low));
        weight =
            Term::ite(&dec, &weight, &Term::ite(&up, &Term::sub(c, &Term::int(55)), &Term::sub(c, &Term::int(87))));
    }
    (weight, has)
}

/// `char-upcase` (`up`) or `char-downcase` of an ASCII code term.
fn case(c: &Term, up: bool) -> Term {
    if up {
        Term::ite(&in_range(c, 97, 122), &Term::sub(c, &Term::int(32)), c)
    } else {
        Term::ite(&in_range(c, 65, 90), &Term::add(c, &Term::int(32)), c)
    }
}

impl Executor<'_> {
    /// Runs character built-in `name`; `None` if the path ended.
    pub(super) fn char_builtin(&mut self, st: &mut State, name: &str, args: &[Value]) -> R {
        let v = match name {
            // A character literal: `character(CODE)`.
            "character" => {
                let [c] = self.arity(st, name, args)?;
                match c.scalar().and_then(code_of_value) {
                    Some(code) if code < CODE_LIMIT => Value::Char(Term::int(code)),
                    _ => return self.fail(st, ViolationKind::TypeError, "`character` needs a character code".into()),
                }
            }
            "characterp" => {
                let [x] = self.arity(st, name, args)?;
                Value::bool(matches!(x, Value::Char(_)))
            }
            "char_code" => {
                let [x] = self.arity(st, name, args)?;
                Value::Scalar(self.char_arg(st, "char-code", x)?)
            }
            "code_char" => {
                let [x] = self.arity(st, name, args)?;
                let n = match x.scalar() {
                    Some(t) if x.sort() == Some(crate::term::Sort::Int) => t.clone(),
                    _ => {
                        return self.fail(
                            st,
                            ViolationKind::TypeError,
                            format!("`code-char` needs a character code, got {}", x.type_name()),
                        )
                    }
                };
                let ok = in_range(&n, 0, CODE_LIMIT - 1);
                let msg = format!("`code-char` needs a character code (0 to {}), got {x}", CODE_LIMIT - 1);
                if !self.require(st, ok, ViolationKind::TypeError, &msg) {
                    return None;
                }
                Value::Char(n)
            }
            // `char_case(\"up\"|\"down\", c)`.
            "char_case" => {
                let [which, x] = self.arity(st, name, args)?;
                let up = const_str(which).as_deref() == Some("up");
                let shown = if up { "char-upcase" } else { "char-downcase" };
                let c = self.ascii_char_arg(st, shown, x)?;
                Value::Char(case(&c, up))
            }
            // `char_test(NAME, c)`: a class predicate; `char_test(\"digit-char-p\", c, radix)`
            // whether `c` is a digit (its weight is `digit_weight`).
            "char_test" | "digit_weight" => {
                let (which, x, radix) = match args {
                    [w, x] => (const_str(w).unwrap_or_default(), x, None),
                    [w, x, r] => (const_str(w).unwrap_or_default(), x, Some(r)),
                    _ => return self.fail(st, ViolationKind::Arity, format!("`{name}`: wrong argument count")),
                };
                let shown = if name == "digit_weight" { "digit-char-p" } else { which.as_str() };
                let radix = match radix {
                    None => None,
                    Some(r) => match r.scalar().and_then(code_of_value) {
                        Some(r) if (2..=36).contains(&r) => Some(r),
                        _ if r.is_number() && r.scalar().is_some_and(|t| !t.is_const()) => {
                            return self.fail(
                                st,
                                ViolationKind::Unsupported,
                                format!("`{shown}` with a symbolic radix is not supported"),
                            )
                        }
                        _ => {
                            return self.fail(
                                st,
                                ViolationKind::TypeError,
                                format!("`{shown}` needs a radix from 2 to 36, got {r}"),
                            )
                        }
                    },
                };
                let c = self.ascii_char_arg(st, shown, x)?;
                match (name, radix) {
                    ("digit_weight", Some(r)) => Value::Scalar(digit(&c, r).0),
                    (_, Some(r)) => Value::Scalar(digit(&c, r).1),
                    (_, None) => match class(&which, &c) {
                        Some(t) => Value::Scalar(t),
                        None => {
                            return self.fail(
                                st,
                                ViolationKind::UnknownFunction,
                                format!("unknown character test `{which}`"),
                            )
                        }
                    },
                }
            }
            // `char_cmp(NAME, c…)`: `char=` … `char>=`, and `char-equal` … ignoring case
            // (SBCL compares the `char-downcase`d codes).
            "char_cmp" => {
                let Some((which, chars)) = args.split_first() else {
                    return self.fail(st, ViolationKind::Arity, "`char_cmp` needs a comparison".into());
                };
                let which = const_str(which).unwrap_or_default();
                if chars.is_empty() {
                    return self.fail(st, ViolationKind::Arity, format!("`{which}` needs at least one argument"));
                }
                let fold = which.contains('-');
                let mut codes = Vec::with_capacity(chars.len());
                for c in chars {
                    codes.push(if fold {
                        case(&self.ascii_char_arg(st, &which, c)?, false)
                    } else {
                        self.char_arg(st, &which, c)?
                    });
                }
                let rel = |a: &Term, b: &Term| -> Term {
                    match which.as_str() {
                        "char=" | "char-equal" => Term::eq(a, b),
                        "char/=" | "char-not-equal" => Term::not(&Term::eq(a, b)),
                        "char<" | "char-lessp" => Term::lt(a, b),
                        "char>" | "char-greaterp" => Term::lt(b, a),
                        "char<=" | "char-not-greaterp" => Term::le(a, b),
                        _ => Term::le(b, a),
                    }
                };
                let mut acc = Term::bool(true);
                if which == "char/=" || which == "char-not-equal" {
                    // Every pair differs.
                    for i in 0..codes.len() {
                        for j in i + 1..codes.len() {
                            acc = Term::and(&acc, &rel(&codes[i], &codes[j]));
                        }
                    }
                } else {
                    for w in codes.windows(2) {
                        acc = Term::and(&acc, &rel(&w[0], &w[1]));
                    }
                }
                Value::Scalar(acc)
            }
            // `char_at(NAME, s, i)`: `(char s i)`, `(schar s i)`, `(aref s i)` of a string.
            "char_at" => {
                let [which, s, i] = self.arity(st, name, args)?;
                let which = const_str(which).unwrap_or_else(|| "char".into());
                return self.char_at(st, &which, s, i);
            }
            _ => return self.fail(st, ViolationKind::UnknownFunction, format!("call of unknown function `{name}`")),
        };
        Some(v)
    }

    fn char_at(&mut self, st: &mut State, which: &str, s: &Value, i: &Value) -> R {
        let text = match s.scalar().map(|t| (t.sort(), t.as_const())) {
            Some((_, Some(Const::Str(text)))) => text.clone(),
            Some((crate::term::Sort::Str, None)) => {
                return self.fail(
                    st,
                    ViolationKind::Unsupported,
                    format!("`{which}` of a symbolic string (one computed from a symbolic value) is not supported"),
                )
            }
            _ => {
                return self.fail(
                    st,
                    ViolationKind::TypeError,
                    format!("`{which}` needs a string, got {}", s.type_name()),
                )
            }
        };
        let Some(idx) = i.scalar().filter(|_| i.sort() == Some(crate::term::Sort::Int)).cloned() else {
            return self.fail(
                st,
                ViolationKind::TypeError,
                format!("`{which}` needs an integer index, got {}", i.type_name()),
            );
        };
        let codes: Vec<u32> = text.chars().map(u32::from).collect();
        if codes.len() > MAX_LEAVES && !idx.is_const() {
            return self.fail(
                st,
                ViolationKind::Unsupported,
                format!("`{which}` at a symbolic index of a string longer than {MAX_LEAVES} characters"),
            );
        }
        // SBCL signals `invalid-array-index-error` (not a `type-error`).
        let ok = Term::and(&Term::le(&Term::int(0), &idx), &Term::lt(&idx, &Term::int(codes.len())));
        let msg = format!("`{which}`: invalid index {i} for a string of length {}", codes.len());
        if !self.require(st, ok, ViolationKind::Error, &msg) {
            return None;
        }
        if let Some(k) = code_of(&idx) {
            return codes.get(k as usize).map(|c| Value::Char(Term::int(*c)));
        }
        let last = codes.len().saturating_sub(1);
        let mut t = Term::int(codes.get(last).copied().unwrap_or(0));
        for k in (0..last).rev() {
            t = Term::ite(&Term::eq(&idx, &Term::int(k)), &Term::int(codes[k]), &t);
        }
        Some(Value::Char(t))
    }

    /// The code term of a character argument; a `type-error` for anything else.
    fn char_arg(&mut self, st: &State, name: &str, v: &Value) -> Option<Term> {
        match v {
            Value::Char(t) => Some(t.clone()),
            _ => {
                self.error(st, ViolationKind::TypeError, format!("`{name}` needs a character, got {}", v.type_name()));
                None
            }
        }
    }

    /// [`Self::char_arg`] where the answer is exact on ASCII only: a code that is, or may be,
    /// 128 or more is `unsupported` (see the module doc).
    fn ascii_char_arg(&mut self, st: &mut State, name: &str, v: &Value) -> Option<Term> {
        let c = self.char_arg(st, name, v)?;
        let msg = format!("`{name}` of a character outside ASCII (SBCL follows Unicode tables seecer does not model)");
        if !self.require(st, ascii(&c), ViolationKind::Unsupported, &msg) {
            return None;
        }
        Some(c)
    }

    /// `typep` of a character type (`character`, `base-char`, `standard-char`); `None` if
    /// `ty` is none of them.
    pub(super) fn char_typep(ty: &str, x: &Value) -> Option<Term> {
        let c = match x {
            Value::Char(c) => c,
            _ => return matches!(ty, "CHARACTER" | "BASE-CHAR" | "STANDARD-CHAR").then(|| Term::bool(false)),
        };
        Some(match ty {
            "CHARACTER" => Term::bool(true),
            // SBCL's base characters are the codes below 128.
            "BASE-CHAR" => ascii(c),
            "STANDARD-CHAR" => Term::and(&ascii(c), &class("standard-char-p", c)?),
            _ => return None,
        })
    }
}

/// The code of a constant non-negative integer term.
fn code_of_value(t: &Term) -> Option<u32> {
    code_of(t)
}

fn const_str(v: &Value) -> Option<String> {
    match v.scalar().and_then(|t| t.as_const()) {
        Some(Const::Str(s)) => Some(s.to_string()),
        _ => None,
    }
}

/// Character `v` as a one-character string term (`string`, string designators); `None` if
/// `v` is no character or its text is not exact (a symbolic code that is no `ite` of
/// constants).
pub fn char_string(v: &Value) -> Option<Term> {
    match v {
        Value::Char(t) => print_char(t, CharStyle::Princ),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prints_as_sbcl() {
        assert_eq!(char_text(97, CharStyle::Prin1).as_deref(), Some("#\\a"));
        assert_eq!(char_text(32, CharStyle::Prin1).as_deref(), Some("#\\ "));
        assert_eq!(char_text(32, CharStyle::Name).as_deref(), Some("Space"));
        assert_eq!(char_text(10, CharStyle::Prin1).as_deref(), Some("#\\Newline"));
        assert_eq!(char_text(9, CharStyle::Name).as_deref(), Some("Tab"));
        assert_eq!(char_text(127, CharStyle::Prin1).as_deref(), Some("#\\Rubout"));
        assert_eq!(char_text(233, CharStyle::Princ).as_deref(), Some("é"));
        assert_eq!(char_text(233, CharStyle::Prin1), None);
        assert_eq!(char_text(0xD800, CharStyle::Princ), None);
    }

    #[test]
    fn ascii_tables_match_rust() {
        for code in 0u32..128 {
            let c = char::from(code as u8);
            let t = Term::int(code);
            let b = |name: &str| class(name, &t).and_then(|x| x.as_bool());
            assert_eq!(b("upper-case-p"), Some(c.is_ascii_uppercase()));
            assert_eq!(b("lower-case-p"), Some(c.is_ascii_lowercase()));
            assert_eq!(b("alphanumericp"), Some(c.is_ascii_alphanumeric()));
            assert_eq!(b("graphic-char-p"), Some(c == ' ' || c.is_ascii_graphic()));
            assert_eq!(code_of(&case(&t, true)), Some(u32::from(c.to_ascii_uppercase())));
            assert_eq!(code_of(&case(&t, false)), Some(u32::from(c.to_ascii_lowercase())));
            for radix in [2, 8, 10, 16, 36] {
                let (w, has) = digit(&t, radix);
                let want = c.to_digit(radix);
                assert_eq!(has.as_bool(), Some(want.is_some()), "{c:?} {radix}");
                if let Some(d) = want {
                    assert_eq!(code_of(&w), Some(d));
                }
            }
        }
    }
}
