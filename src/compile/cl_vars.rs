//! Common Lisp's own variables and constants. A plan that binds, assigns or reads one of
//! them would otherwise compile it as a variable of its own: `(let ((*print-base* 2)) …)`
//! a lexical binding that changes nothing, `most-positive-fixnum` an undefined variable.
//! SBCL gives each its meaning, so seecer either models it (the integer constants, with
//! SBCL x86-64's values) or rejects every evaluated mention ("… is not in the verifiable
//! subset yet"); assigning or binding a constant is an error, as in SBCL.
//!
//! The lists are the external symbols of `COMMON-LISP` that SBCL 2.x says are `boundp`
//! (special variables) or `constantp` (constants), generated with `do-external-symbols`.
//! The REPL variables `+ ++ +++ - * ** *** / // ///` are left out: they name functions
//! too, and a plan that binds one gets what SBCL gives (its own value).

use crate::syntax::ast::head_name;
use crate::syntax::{Atom, Form, FormKind, Symbol, SyntaxKind, TextRange};

/// The special variables of `COMMON-LISP` (sorted).
pub const SPECIAL_VARIABLES: &[&str] = &[
    "*BREAK-ON-SIGNALS*",
    "*COMPILE-FILE-PATHNAME*",
    "*COMPILE-FILE-TRUENAME*",
    "*COMPILE-PRINT*",
    "*COMPILE-VERBOSE*",
    "*DEBUG-IO*",
    "*DEBUGGER-HOOK*",
    "*DEFAULT-PATHNAME-DEFAULTS*",
    "*ERROR-OUTPUT*",
    "*FEATURES*",
    "*GENSYM-COUNTER*",
    "*LOAD-PATHNAME*",
    "*LOAD-PRINT*",
    "*LOAD-TRUENAME*",
    "*LOAD-VERBOSE*",
    "*MACROEXPAND-HOOK*",
    "*MODULES*",
    "*PACKAGE*",
    "*PRINT-ARRAY*",
    "*PRINT-BASE*",
    "*PRINT-CASE*",
    "*PRINT-CIRCLE*",
    "*PRINT-ESCAPE*",
    "*PRINT-GENSYM*",
    "*PRINT-LENGTH*",
    "*PRINT-LEVEL*",
    "*PRINT-LINES*",
    "*PRINT-MISER-WIDTH*",
    "*PRINT-PPRINT-DISPATCH*",
    "*PRINT-PRETTY*",
    "*PRINT-RADIX*",
    "*PRINT-READABLY*",
    "*PRINT-RIGHT-MARGIN*",
    "*QUERY-IO*",
    "*RANDOM-STATE*",
    "*READ-BASE*",
    "*READ-DEFAULT-FLOAT-FORMAT*",
    "*READ-EVAL*",
    "*READ-SUPPRESS*",
    "*READTABLE*",
    "*STANDARD-INPUT*",
    "*STANDARD-OUTPUT*",
    "*TERMINAL-IO*",
    "*TRACE-OUTPUT*",
];

/// The integer constants of `COMMON-LISP` with their SBCL x86-64 values (sorted).
pub const INT_CONSTANTS: &[(&str, i64)] = &[
    ("ARRAY-DIMENSION-LIMIT", 4611686018427387901),
    ("ARRAY-RANK-LIMIT", 129),
    ("ARRAY-TOTAL-SIZE-LIMIT", 4611686018427387901),
    ("BOOLE-1", 2),
    ("BOOLE-2", 3),
    ("BOOLE-AND", 6),
    ("BOOLE-ANDC1", 12),
    ("BOOLE-ANDC2", 13),
    ("BOOLE-C1", 4),
    ("BOOLE-C2", 5),
    ("BOOLE-CLR", 0),
    ("BOOLE-EQV", 9),
    ("BOOLE-IOR", 7),
    ("BOOLE-NAND", 10),
    ("BOOLE-NOR", 11),
    ("BOOLE-ORC1", 14),
    ("BOOLE-ORC2", 15),
    ("BOOLE-SET", 1),
    ("BOOLE-XOR", 8),
    ("CALL-ARGUMENTS-LIMIT", 4611686018427387903),
    ("CHAR-CODE-LIMIT", 1114112),
    ("INTERNAL-TIME-UNITS-PER-SECOND", 1000000),
    ("LAMBDA-PARAMETERS-LIMIT", 4611686018427387903),
    ("MOST-NEGATIVE-FIXNUM", -4611686018427387904),
    ("MOST-POSITIVE-FIXNUM", 4611686018427387903),
    ("MULTIPLE-VALUES-LIMIT", 4611686018427387903),
];

/// The other constants of `COMMON-LISP` (floats, and the list `lambda-list-keywords`), not
/// modelled (sorted).
pub const OTHER_CONSTANTS: &[&str] = &[
    "DOUBLE-FLOAT-EPSILON",
    "DOUBLE-FLOAT-NEGATIVE-EPSILON",
    "LAMBDA-LIST-KEYWORDS",
    "LEAST-NEGATIVE-DOUBLE-FLOAT",
    "LEAST-NEGATIVE-LONG-FLOAT",
    "LEAST-NEGATIVE-NORMALIZED-DOUBLE-FLOAT",
    "LEAST-NEGATIVE-NORMALIZED-LONG-FLOAT",
    "LEAST-NEGATIVE-NORMALIZED-SHORT-FLOAT",
    "LEAST-NEGATIVE-NORMALIZED-SINGLE-FLOAT",
    "LEAST-NEGATIVE-SHORT-FLOAT",
    "LEAST-NEGATIVE-SINGLE-FLOAT",
    "LEAST-POSITIVE-DOUBLE-FLOAT",
    "LEAST-POSITIVE-LONG-FLOAT",
    "LEAST-POSITIVE-NORMALIZED-DOUBLE-FLOAT",
    "LEAST-POSITIVE-NORMALIZED-LONG-FLOAT",
    "LEAST-POSITIVE-NORMALIZED-SHORT-FLOAT",
    "LEAST-POSITIVE-NORMALIZED-SINGLE-FLOAT",
    "LEAST-POSITIVE-SHORT-FLOAT",
    "LEAST-POSITIVE-SINGLE-FLOAT",
    "LONG-FLOAT-EPSILON",
    "LONG-FLOAT-NEGATIVE-EPSILON",
    "MOST-NEGATIVE-DOUBLE-FLOAT",
    "MOST-NEGATIVE-LONG-FLOAT",
    "MOST-NEGATIVE-SHORT-FLOAT",
    "MOST-NEGATIVE-SINGLE-FLOAT",
    "MOST-POSITIVE-DOUBLE-FLOAT",
    "MOST-POSITIVE-LONG-FLOAT",
    "MOST-POSITIVE-SHORT-FLOAT",
    "MOST-POSITIVE-SINGLE-FLOAT",
    "PI",
    "SHORT-FLOAT-EPSILON",
    "SHORT-FLOAT-NEGATIVE-EPSILON",
    "SINGLE-FLOAT-EPSILON",
    "SINGLE-FLOAT-NEGATIVE-EPSILON",
];

/// Whether `s` is (or may be, without a package prefix) a symbol of `COMMON-LISP`.
fn in_cl(s: &Symbol) -> bool {
    !s.keyword && !s.uninterned && s.package.as_deref().is_none_or(|p| p == "CL" || p == "COMMON-LISP")
}

/// The value of the integer constant `s` names, if it names one.
pub fn int_constant(s: &Symbol) -> Option<i64> {
    if !in_cl(s) {
        return None;
    }
    INT_CONSTANTS.binary_search_by(|(n, _)| n.cmp(&s.name.as_str())).ok().map(|i| INT_CONSTANTS[i].1)
}

/// Whether `s` names a variable or constant of `COMMON-LISP` that seecer does not model.
pub fn unmodelled(s: &Symbol) -> bool {
    in_cl(s)
        && (SPECIAL_VARIABLES.binary_search(&s.name.as_str()).is_ok()
            || OTHER_CONSTANTS.binary_search(&s.name.as_str()).is_ok())
}

/// Every evaluated mention in `f` of an unmodelled Common Lisp variable or constant, and every
/// `pkg:name` anywhere in `f` that Lisp does not read (`name` not external in `pkg`): its
/// range and the error. Quoted data (`'x`, `(quote x)`, a backquote outside its commas) is
/// skipped. The walk uses an explicit stack (no recursion on the input's depth).
pub fn errors(f: &Form) -> Vec<(TextRange, String)> {
    let mut out = Vec::new();
    // (form, inside a backquote and outside its commas)
    let mut stack = vec![(f.clone(), false)];
    while let Some((g, quoted)) = stack.pop() {
        match g.kind() {
            FormKind::List => {
                if !quoted && head_name(&g).as_deref() == Some("QUOTE") {
                    continue;
                }
                if !quoted {
                    out.extend(lock_errors(&g));
                }
                stack.extend(g.items().into_iter().map(|i| (i, quoted)));
            }
            FormKind::Prefixed(SyntaxKind::QUOTE) => {}
            FormKind::Prefixed(SyntaxKind::QUASIQUOTE) => stack.extend(g.items().into_iter().map(|i| (i, true))),
            FormKind::Prefixed(SyntaxKind::UNQUOTE | SyntaxKind::UNQUOTE_SPLICING) => {
                stack.extend(g.items().into_iter().map(|i| (i, false)))
            }
            FormKind::Prefixed(_) | FormKind::Vector => stack.extend(g.items().into_iter().map(|i| (i, quoted))),
            _ => {
                if let Some(s) = g.as_symbol().filter(|s| !quoted && unmodelled(s)) {
                    out.push((g.range(), format!("`{}` is not in the verifiable subset yet", s.name.to_lowercase())));
                }
                // `pkg:name` of a name not external in `pkg` does not read, wherever it is.
                if let Some(m) =
                    g.as_symbol().filter(|s| !s.internal).and_then(|s| super::packages::plan_symbol(&s).err())
                {
                    out.push((g.range(), m));
                }
            }
        }
    }
    out
}

/// Whether two `defconstant` value forms surely give `eql` values: the same integer,
/// character or keyword literal (or both absent). Anything else may differ (a list, a string,
/// a computed value), and SBCL signals `defconstant-uneql` when it does.
pub fn same_eql_literal(a: Option<&Form>, b: Option<&Form>) -> bool {
    let literal = |f: &Form| match f.kind() {
        FormKind::Atom(Atom::Int(_)) | FormKind::Char(_) => true,
        _ => f.as_symbol().is_some_and(|s| s.keyword || s.name == "NIL" || s.name == "T"),
    };
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => literal(a) && literal(b) && a.text().to_uppercase() == b.text().to_uppercase(),
        _ => false,
    }
}

/// The names a definition form `f` defines that SBCL's package lock on `COMMON-LISP` forbids:
/// a function or macro (`defun`, `defmacro`, `flet`, `labels`, `macrolet`, the CRAM
/// definitions) named by an operator of Common Lisp, a global (`defvar`, `defparameter`,
/// `defconstant`) named by one of its constants.
fn lock_errors(f: &Form) -> Vec<(TextRange, String)> {
    let items = f.items();
    let names: Vec<Form> = match head_name(f).as_deref() {
        Some("DEFUN" | "DEFMACRO" | "DEF-CRAM-FUNCTION" | "DEF-TOP-LEVEL-CRAM-FUNCTION" | "DEFGENERIC") => {
            items.get(1).cloned().into_iter().collect()
        }
        Some("FLET" | "LABELS" | "MACROLET") => items
            .get(1)
            .map(|defs| defs.items().into_iter().filter_map(|d| d.items().into_iter().next()).collect())
            .unwrap_or_default(),
        Some("DEFVAR" | "DEFPARAMETER" | "DEFCONSTANT") => {
            // SBCL: a constant cannot be proclaimed special, and any other symbol of
            // `COMMON-LISP` is locked (`(defvar count 0)`, `(defparameter list 5)`).
            return items
                .get(1)
                .and_then(|n| n.as_symbol().filter(in_cl).map(|s| (n.range(), s)))
                .and_then(|(r, s)| {
                    let n = s.name.to_lowercase();
                    if int_constant(&s).is_some() || matches!(s.name.as_str(), "T" | "NIL") || OTHER_CONSTANTS.contains(&s.name.as_str()) {
                        Some((r, format!("cannot define `{n}`: it is a constant of Common Lisp")))
                    } else if super::packages::cl_external(&s.name) && !unmodelled(&s) {
                        Some((r, format!("cannot define `{n}`: it is a symbol of Common Lisp (the package `COMMON-LISP` is locked)")))
                    } else {
                        None
                    }
                })
                .into_iter()
                .collect();
        }
        _ => return Vec::new(),
    };
    names
        .iter()
        .filter_map(|n| {
            let s = n.as_symbol().filter(in_cl)?;
            let kind = super::subset::kind(&s.name).filter(|k| *k != "CRAM form")?;
            Some((
                n.range(),
                format!(
                    "cannot define `{}`: it is a Common Lisp {kind} (the package `COMMON-LISP` is locked)",
                    s.name.to_lowercase()
                ),
            ))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_are_sorted_for_binary_search() {
        assert!(SPECIAL_VARIABLES.windows(2).all(|w| w[0] < w[1]));
        assert!(OTHER_CONSTANTS.windows(2).all(|w| w[0] < w[1]));
        assert!(INT_CONSTANTS.windows(2).all(|w| w[0].0 < w[1].0));
    }
}
