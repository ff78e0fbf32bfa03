//! Package prefixes. A plan is read in a package that uses `COMMON-LISP`, `CRAM-LANGUAGE`
//! (`cpl`), `CRAM-DESIGNATORS` (`desig`) and `CRAM-EXECUTIVE` (`exe`), as the SBCL oracle's
//! `seecer-user` (`lisp/seecer-prelude.lisp`); seecer models that package's symbols and
//! keywords only. A qualified symbol is the plan's own symbol of that name when Lisp makes it
//! so: `pkg:name` of a used package (the symbol is external there, else it does not read, and
//! the plan's package inherits it), `pkg::name` of a used package if seecer knows `name` is
//! external there, and any symbol of `seecer-user`. Any other (`cpl::helper`, a symbol of
//! CRAM-LANGUAGE that the plan's `helper` is not; `foo::bar`) is another symbol, with its own
//! identity and printed name, which seecer does not model: a compile error, not a guess.
//! (`keyword::x` is read as `:x` by the reader.)

use super::subset;
use crate::syntax::Symbol;

/// The used packages by every name (nicknames too), with the externals seecer knows of each
/// besides the `COMMON-LISP` operators of [`subset`] (`None`: `COMMON-LISP`).
const USED: &[(&[&str], Option<&[&str]>)] = &[
    (&["CL", "COMMON-LISP"], None),
    (
        &["CPL", "CRAM-LANGUAGE"],
        Some(&[
            "PAR",
            "SEQ",
            "TOP-LEVEL",
            "DEF-CRAM-FUNCTION",
            "DEF-TOP-LEVEL-CRAM-FUNCTION",
            "PLAN-FAILURE",
            "SIMPLE-PLAN-FAILURE",
            "COMPOSITE-FAILURE",
            "COMPOSITE-FAILURES",
            "FAIL",
            "WITH-FAILURE-HANDLING",
            "RETRY",
            "WITH-RETRY-COUNTERS",
            "DO-RETRY",
            "GET-COUNTER",
            "RESET-COUNTER",
            "TRY-IN-ORDER",
            "PURSUE",
            "TRY-ALL",
        ]),
    ),
    (&["DESIG", "CRAM-DESIGNATORS"], Some(&["A", "AN", "DESIG-PROP-VALUE"])),
    (&["EXE", "CRAM-EXECUTIVE", "CRAM-EXECUTIVES"], Some(&["PERFORM"])),
];

/// `COMMON-LISP` externals that are not operators but plans name as data or types.
const CL_DATA: &[&str] = &[
    "T",
    "NIL",
    "INTEGER",
    "FIXNUM",
    "NUMBER",
    "REAL",
    "RATIONAL",
    "RATIO",
    "FLOAT",
    "STRING",
    "SYMBOL",
    "KEYWORD",
    "LIST",
    "CONS",
    "NULL",
    "BOOLEAN",
    "ATOM",
    "OTHERWISE",
    "ERROR",
    "CONDITION",
    "SERIOUS-CONDITION",
    "QUOTE",
    "FUNCTION",
];

/// `Ok` if `s` is the plan's own symbol of its name (always, without a package prefix);
/// otherwise why not, for the error at the symbol.
pub fn plan_symbol(s: &Symbol) -> Result<(), String> {
    let Some(p) = s.package.as_deref() else { return Ok(()) };
    if p == "SEECER-USER" {
        return Ok(());
    }
    let written = format!("{}{}{}", p.to_lowercase(), if s.internal { "::" } else { ":" }, s.name.to_lowercase());
    let Some((_, externals)) = USED.iter().find(|(names, _)| names.contains(&p)) else {
        return Err(format!(
            "`{written}`: symbols of the package `{}` are not modelled (plans are read in a package using cl, cpl, desig and exe)",
            p.to_lowercase()
        ));
    };
    let external = match externals {
        None => subset::kind(&s.name).is_some() || CL_DATA.contains(&s.name.as_str()),
        Some(list) => list.contains(&s.name.as_str()),
    };
    if !s.internal || external {
        Ok(())
    } else {
        Err(format!(
            "`{written}` is a symbol of `{}`, not the plan's `{}`: seecer does not model other packages' symbols",
            p.to_lowercase(),
            s.name.to_lowercase()
        ))
    }
}
