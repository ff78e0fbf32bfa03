//! `--set NAME=VALUE`: the check that the name is a symbol and the value one Lisp form,
//! before any compilation, so that a bad override is an error naming its problem.

use crate::syntax::{self, Atom, FormKind};

/// Splits and checks a `--set` argument: `(name, value text)`, both trimmed, or what is wrong.
pub fn parse_set(arg: &str) -> Result<(String, String), String> {
    let Some((name, value)) = arg.split_once('=') else {
        return Err("expected NAME=VALUE".into());
    };
    let (name, value) = (name.trim(), value.trim());
    if name.is_empty() {
        return Err("the name before `=` is empty".into());
    }
    let p = syntax::parse(name);
    let forms = p.forms();
    match forms.first().map(|f| f.kind()) {
        Some(FormKind::Atom(Atom::Symbol(s)))
            if p.errors.is_empty() && forms.len() == 1 && !s.keyword && s.package.is_none() && !s.uninterned => {}
        _ => return Err(format!("the name `{name}` is not a symbol")),
    }
    if value.is_empty() {
        return Err("the value after `=` is empty".into());
    }
    let p = syntax::parse(value);
    if let Some(e) = p.errors.first() {
        return Err(format!("the value does not read: {}", e.message));
    }
    match p.forms().len() {
        1 => Ok((name.to_string(), value.to_string())),
        0 => Err("the value is no Lisp form".into()),
        n => Err(format!("the value is {n} forms, not one")),
    }
}

#[cfg(test)]
mod tests {
    use super::parse_set;

    #[test]
    fn names_and_values_are_checked() {
        let ok = |s: &str, n: &str, v: &str| assert_eq!(parse_set(s), Ok((n.to_string(), v.to_string())), "{s}");
        ok("world-size=5", "world-size", "5");
        ok(" *pits* = (list 1 2) ", "*pits*", "(list 1 2)");
        ok("x='(a b)", "x", "'(a b)");
        ok("x=\"a=b\"", "x", "\"a=b\"");
        ok("r=1/2", "r", "1/2");
        let bad = |s: &str, want: &str| {
            let e = parse_set(s).unwrap_err();
            assert!(e.contains(want), "{s}: {e}");
        };
        bad("scale", "expected NAME=VALUE");
        bad("scale=1 2", "2 forms, not one");
        bad("scale=1/0", "division by zero");
        bad("2=3", "`2` is not a symbol");
        bad(":k=3", "not a symbol");
        bad("a b=3", "not a symbol");
        bad("p:x=3", "not a symbol");
        bad("(x)=3", "not a symbol");
        bad("=3", "name before `=` is empty");
        bad("x=", "value after `=` is empty");
        bad("x=  ", "value after `=` is empty");
        bad("x=(", "does not read: unclosed");
        bad("x=)", "does not read: unmatched");
        bad("x=\"ab", "does not read: unterminated string");
        bad("x=#z", "does not read");
        bad("x=#+nope 1", "no Lisp form");
        bad("x=;c", "no Lisp form");
    }
}
