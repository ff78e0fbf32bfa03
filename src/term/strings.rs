//! String terms: what `format` needs to print symbolic values (paper §III-D keeps values
//! symbolic; a string built from a symbolic number must stay symbolic, never a guess) and
//! what the string comparisons need. Each operator maps onto one SMT-LIB string operation
//! (`str.++`, `str.len`, `str.<`, `str.prefixof`) except [`Op::IntToDec`], Common Lisp's
//! decimal printing of an integer, which the Z3 backend expands into `int.to.str` with a
//! sign. Constant operands fold, so concrete strings never reach the solver.

use super::{Const, Kind, Op, Sort, Term};
use num::BigInt;

impl Term {
    /// `a ++ b ++ …`. Nested concatenations are flattened, adjacent constants merged and
    /// empty constants dropped, so the result is a constant whenever every part is.
    pub fn str_concat(parts: &[Term]) -> Term {
        // `flat` holds the symbolic parts and merged constants; `text` the constant run so far.
        fn push(t: &Term, flat: &mut Vec<Term>, text: &mut String) {
            match t.as_const() {
                Some(Const::Str(s)) => text.push_str(s),
                _ => {
                    if !text.is_empty() {
                        flat.push(Term::string(text));
                        text.clear();
                    }
                    flat.push(t.clone());
                }
            }
        }
        let mut flat: Vec<Term> = Vec::with_capacity(parts.len());
        let mut text = String::new();
        for p in parts {
            debug_assert_eq!(p.sort(), Sort::Str);
            match p.kind() {
                Kind::App(Op::StrConcat, args) => {
                    for a in args.iter() {
                        push(a, &mut flat, &mut text);
                    }
                }
                _ => push(p, &mut flat, &mut text),
            }
        }
        if !text.is_empty() {
            flat.push(Term::string(&text));
        }
        match flat.len() {
            0 => Term::string(""),
            1 => flat.pop().unwrap_or_else(|| Term::string("")),
            _ => Term::app(Op::StrConcat, Sort::Str, flat),
        }
    }

    /// The length of a string in characters (`str.len`).
    pub fn str_len(s: &Term) -> Term {
        match s.kind() {
            Kind::Const(Const::Str(c)) => Term::int(c.chars().count()),
            // len(a ++ b) = len a + len b keeps the constant parts constant.
            Kind::App(Op::StrConcat, args) => {
                args.iter().fold(Term::int(0), |acc, a| Term::add(&acc, &Term::str_len(a)))
            }
            // The number of digits by magnitude (an exact `ite`; Z3 is slow on the length of
            // `int.to.str`), plus one for the sign.
            Kind::App(Op::IntToDec, n) => {
                let n = &n[0];
                let neg = Term::lt(n, &Term::int(0));
                let abs = Term::ite(&neg, &Term::neg(n), n);
                let mut digits = Term::app(Op::StrLen, Sort::Int, vec![s.clone()]);
                let mut bound = BigInt::from(10).pow(18);
                for d in (1..=18).rev() {
                    digits = Term::ite(&Term::lt(&abs, &Term::int(bound.clone())), &Term::int(d), &digits);
                    bound /= 10;
                }
                // The fallback counts the sign itself.
                Term::ite(
                    &Term::lt(&abs, &Term::int(BigInt::from(10).pow(18))),
                    &Term::add(&digits, &Term::ite(&neg, &Term::int(1), &Term::int(0))),
                    &digits,
                )
            }
            _ => Term::app(Op::StrLen, Sort::Int, vec![s.clone()]),
        }
    }

    /// `a < b` in lexicographic order of character codes (`str.<`; Common Lisp's `string<`
    /// as a Boolean, since `char<` compares codes).
    pub fn str_lt(a: &Term, b: &Term) -> Term {
        if a == b {
            return Term::bool(false);
        }
        if let (Some(Const::Str(x)), Some(Const::Str(y))) = (a.as_const(), b.as_const()) {
            // UTF-8 byte order is code point order.
            return Term::bool(x.as_bytes() < y.as_bytes());
        }
        Term::app(Op::StrLt, Sort::Bool, vec![a.clone(), b.clone()])
    }

    /// `s` starts with `p` (`str.prefixof p s`).
    pub fn str_prefix(p: &Term, s: &Term) -> Term {
        if p == s {
            return Term::bool(true);
        }
        match (p.as_const(), s.as_const()) {
            (Some(Const::Str(x)), _) if x.is_empty() => Term::bool(true),
            (Some(Const::Str(x)), Some(Const::Str(y))) => Term::bool(y.starts_with(&**x)),
            _ => Term::app(Op::StrPrefix, Sort::Bool, vec![p.clone(), s.clone()]),
        }
    }

    /// Common Lisp's decimal printing of an integer (`~d`, `~a`): digits, with `-` before a
    /// negative number.
    pub fn int_to_dec(n: &Term) -> Term {
        debug_assert_eq!(n.sort(), Sort::Int);
        match n.as_int() {
            Some(i) => Term::string(&i.to_string()),
            None => Term::app(Op::IntToDec, Sort::Str, vec![n.clone()]),
        }
    }
}

/// Concrete meaning of the string operators, shared by evaluation.
pub(super) fn apply(op: Op, v: &[Const]) -> Option<Const> {
    use Const::*;
    Some(match (op, v) {
        (Op::StrConcat, parts) => {
            let mut out = String::new();
            for p in parts {
                match p {
                    Str(s) => out.push_str(s),
                    _ => return None,
                }
            }
            Str(out.into())
        }
        (Op::StrLen, [Str(s)]) => Int(BigInt::from(s.chars().count())),
        (Op::StrLt, [Str(a), Str(b)]) => Bool(a.as_bytes() < b.as_bytes()),
        (Op::StrPrefix, [Str(p), Str(s)]) => Bool(s.starts_with(&**p)),
        (Op::IntToDec, [Int(i)]) => Str(i.to_string().into()),
        _ => return None,
    })
}

/// `a = b` on strings where one side is constant, rewritten without string reasoning where it
/// can be (Z3's `int.to.str` is slow): constant prefixes and suffixes of a concatenation are
/// matched off, `dec(n) = "42"` becomes `n = 42`, and an `ite` of constants folds. `None`
/// leaves the equality to the solver.
pub(super) fn eq_simplify(a: &Term, b: &Term) -> Option<Term> {
    let (c, t) = match (a.as_const(), b.as_const()) {
        (Some(Const::Str(c)), None) => (c.to_string(), b),
        (None, Some(Const::Str(c))) => (c.to_string(), a),
        _ => return None,
    };
    match t.kind() {
        Kind::App(Op::IntToDec, n) => Some(match canonical_int(&c) {
            Some(k) => Term::eq(&n[0], &Term::int(k)),
            None => Term::bool(false),
        }),
        Kind::App(Op::Ite, x) if x[1].is_const() || x[2].is_const() => {
            let s = Term::string(&c);
            Some(Term::ite(&x[0], &Term::eq(&x[1], &s), &Term::eq(&x[2], &s)))
        }
        Kind::App(Op::StrConcat, parts) => {
            let mut parts = parts.to_vec();
            let mut rest = c;
            let mut changed = false;
            if let Some(p) = const_str(parts.first()) {
                let Some(r) = rest.strip_prefix(p.as_str()) else { return Some(Term::bool(false)) };
                rest = r.to_string();
                parts.remove(0);
                changed = true;
            }
            if let Some(q) = const_str(parts.last()) {
                let Some(r) = rest.strip_suffix(q.as_str()) else { return Some(Term::bool(false)) };
                rest = r.to_string();
                parts.pop();
                changed = true;
            }
            changed.then(|| Term::eq(&Term::str_concat(&parts), &Term::string(&rest)))
        }
        _ => None,
    }
}

fn const_str(t: Option<&Term>) -> Option<String> {
    match t?.as_const() {
        Some(Const::Str(s)) => Some(s.to_string()),
        _ => None,
    }
}

/// The integer whose Lisp decimal printing is exactly `s` (no `+`, no leading zeros).
fn canonical_int(s: &str) -> Option<BigInt> {
    let k: BigInt = s.parse().ok()?;
    (k.to_string() == s).then_some(k)
}
