//! The Lisp printer `format` uses (`princ` for `~a`, `prin1` for `~s`), split from
//! `format.rs` by job: values (numbers in a radix, strings, symbols with SBCL's `|…|`, lists,
//! designators, conditions) to string terms.

use super::*;

/// `princ` (`escape` false) or `prin1` of a value, numbers in `base`.
pub fn print(v: &Value, escape: bool, base: u32) -> Res<Term> {
    Ok(match v {
        Value::Scalar(t) => match t.as_const() {
            Some(c) => Term::string(&print_const(c, escape, base)),
            None => match t.sort() {
                Sort::Bool => Term::ite(t, &Term::string("T"), &Term::string("NIL")),
                Sort::Int if base == 10 => Term::int_to_dec(t),
                Sort::Int => return unsupported(format!("printing the symbolic integer `{t}` in base {base}")),
                Sort::Real => return unsupported(format!("printing the symbolic real `{t}`")),
                Sort::Str if !escape => t.clone(),
                Sort::Str if quote_free(t) => Term::str_concat(&[Term::string("\""), t.clone(), Term::string("\"")]),
                Sort::Str => return unsupported(format!("`~s` of the symbolic string `{t}`")),
            },
        },
        Value::Float(t, f) => match t.as_real().and_then(|r| crate::engine::floats::print_float(r, *f)) {
            Some(text) => Term::string(&text),
            None => {
                return unsupported(format!(
                    "printing the float `{t}` (SBCL prints the nearest binary float, seecer's floats are exact)"
                ))
            }
        },
        Value::Char(t) => {
            let style = if escape { CharStyle::Prin1 } else { CharStyle::Princ };
            match print_char(t, style) {
                Some(text) => text,
                None => {
                    return unsupported(format!(
                        "printing the character {v} (its code is symbolic, or SBCL prints it by its Unicode name)"
                    ))
                }
            }
        }
        Value::Symbol(name) => Term::string(&print_symbol(name, escape)),
        // SBCL's pretty printer (on by default) abbreviates `(quote x)` and `(function f)`.
        Value::List(items) if items.len() == 2 && reader_macro(&items[0]).is_some() => {
            let prefix = reader_macro(&items[0]).unwrap_or_default();
            Term::str_concat(&[Term::string(prefix), print(&items[1], escape, base)?])
        }
        Value::List(items) => {
            let mut parts = vec![Term::string("(")];
            for (i, x) in items.iter().enumerate() {
                if i > 0 {
                    parts.push(Term::string(" "));
                }
                parts.push(print(x, escape, base)?);
            }
            parts.push(Term::string(")"));
            Term::str_concat(&parts)
        }
        // A condition object (the compiler's `fail`, `lower/failures.rs`): `princ` prints its
        // report; `prin1` prints `#<TYPE {address}>` in SBCL, which seecer cannot know.
        Value::Desig(d) if d.props.first().is_some_and(|(k, _)| &**k == CONDITION_KEY) => {
            let msg = d.props.iter().find(|(k, _)| &**k == ":%MESSAGE").map(|(_, v)| v);
            match msg {
                // Its control string did not fit its arguments: printing it is the error.
                Some(Value::Symbol(s)) if &**s == BAD_FORMAT => return Err(FormatError::Error(String::new())),
                Some(m) if !escape => print(m, false, base)?,
                Some(_) => return unsupported(format!("`~s` of the condition {}", no_colon(&d.kind))),
                None => {
                    return unsupported(format!(
                        "printing the condition {}: it has no `:report`, and SBCL's default names the plan's package",
                        no_colon(&d.kind)
                    ))
                }
            }
        }
        // As CRAM's `print-object` for designators: quantifier and class, then one
        // `(KEY VALUE)` per line, keywords without their colon.
        Value::Desig(d) => {
            let mut parts = vec![Term::string(&format!("#<A {}", no_colon(&d.kind)))];
            for (k, v) in &d.props {
                parts.push(Term::string(&format!("\n    ({} ", print_symbol(no_colon(k), escape))));
                parts.push(match v {
                    Value::Symbol(s) => Term::string(&print_symbol(no_colon(s), escape)),
                    _ => print(v, escape, base)?,
                });
                parts.push(Term::string(")"));
            }
            parts.push(Term::string(">"));
            Term::str_concat(&parts)
        }
    })
}

/// The first property of a condition object, which tells it from a designator.
pub const CONDITION_KEY: &str = ":%TYPE";
/// The message of a condition whose `format` would signal an error (when printed).
pub const BAD_FORMAT: &str = ":%BAD-FORMAT";

pub(super) fn no_colon(s: &str) -> &str {
    s.strip_prefix(':').unwrap_or(s)
}

pub(super) fn print_const(c: &Const, escape: bool, base: u32) -> String {
    match c {
        Const::Bool(true) => "T".into(),
        Const::Bool(false) => "NIL".into(),
        Const::Int(i) => radix(i, base),
        // seecer's reals are exact rationals: printed as Lisp prints a rational.
        Const::Real(r) => print_ratio(r, base),
        Const::Str(s) if escape => quote(s),
        Const::Str(s) => s.to_string(),
    }
}

pub(super) fn radix(i: &BigInt, base: u32) -> String {
    i.to_str_radix(base).to_uppercase()
}

pub(super) fn print_ratio(r: &BigRational, base: u32) -> String {
    if r.denom().is_one() {
        radix(r.numer(), base)
    } else {
        format!("{}/{}", radix(r.numer(), base), radix(r.denom(), base))
    }
}

/// A string as `prin1` writes it: in double quotes, `"` and `\` escaped.
pub(super) fn quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        if c == '"' || c == '\\' {
            out.push('\\');
        }
        out.push(c);
    }
    out.push('"');
    out
}

/// Whether a symbolic string can contain no `"` or `\` (so `~s` only adds the quotes):
/// true for printed integers and Booleans and constants without them.
pub(super) fn quote_free(t: &Term) -> bool {
    match t.kind() {
        Kind::Const(Const::Str(s)) => !s.contains(['"', '\\']),
        Kind::App(Op::IntToDec, _) => true,
        Kind::App(Op::StrConcat, a) => a.iter().all(quote_free),
        Kind::App(Op::Ite, a) => quote_free(&a[1]) && quote_free(&a[2]),
        _ => false,
    }
}

/// A symbol as `princ` (its name; a keyword without the colon) or `prin1` writes it.
pub(super) fn print_symbol(name: &str, escape: bool) -> String {
    let (colon, bare) = match name.strip_prefix(':') {
        Some(b) => (":", b),
        None => ("", name),
    };
    if !escape {
        return bare.to_string();
    }
    if needs_bars(bare) {
        let mut out = format!("{colon}|");
        for c in bare.chars() {
            if c == '|' || c == '\\' {
                out.push('\\');
            }
            out.push(c);
        }
        out.push('|');
        out
    } else {
        format!("{colon}{bare}")
    }
}

/// SBCL's test for `|…|` around a symbol name: empty, all dots, a character that does not read
/// as itself unescaped (lower case, or changed by the reader's NFKC and `char-upcase`: `ß`
/// stays bare, `Ⅰ` reads as `I` and gets bars; the reader's own table, `syntax::case`), or a
/// token that could read as a number (CLHS 2.3.1.1).
pub(super) fn needs_bars(s: &str) -> bool {
    if s.is_empty() || s.chars().all(|c| c == '.') {
        return true;
    }
    let plain = |c: char| {
        c.is_ascii_uppercase()
            || c.is_ascii_digit()
            || "!$%&*+-./<=>?@[]^_{}~".contains(c)
            || (!c.is_ascii() && !c.is_whitespace() && crate::syntax::reads_as_itself(c))
    };
    if !s.chars().all(plain) {
        return true;
    }
    potential_number(s)
}

pub(super) fn potential_number(s: &str) -> bool {
    let cs: Vec<char> = s.chars().collect();
    let allowed = |c: char| c.is_ascii_digit() || "+-/.^_".contains(c) || c.is_ascii_alphabetic();
    cs.iter().all(|&c| allowed(c))
        && cs.iter().any(|c| c.is_ascii_digit())
        && cs.first().is_some_and(|&c| c.is_ascii_digit() || "+-.^_".contains(c))
        && cs.last().is_some_and(|&c| c != '+' && c != '-')
        && !cs.windows(2).any(|w| w[0].is_ascii_alphabetic() && w[1].is_ascii_alphabetic())
}
