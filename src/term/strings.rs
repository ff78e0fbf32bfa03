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
