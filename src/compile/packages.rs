//! Package prefixes. A plan is read in a package that uses `COMMON-LISP`, `CRAM-LANGUAGE`
//! (`cpl`), `CRAM-DESIGNATORS` (`desig`) and `CRAM-EXECUTIVE` (`exe`), as the SBCL oracle's
//! `seecer-user` (`lisp/seecer-prelude.lisp`); seecer models that package's symbols and
//! keywords only. A qualified symbol is the plan's own symbol of that name when Lisp makes it
//! so: `pkg:name` or `pkg::name` of a used package where `name` is external (the plan's
//! package inherits it), and any symbol of `seecer-user`. `pkg:name` of a name that is not
//! external does not read in Lisp: an error (the export lists of `COMMON-LISP`,
//! `CRAM-LANGUAGE` and `CRAM-DESIGNATORS` are SBCL's and CRAM's, in `externals.txt`; for
//! `CRAM-EXECUTIVE` seecer has none and reads `exe:name` as the plan's `name`). Any other
//! (`cpl::helper`, a symbol of CRAM-LANGUAGE that the plan's `helper` is not; `foo::bar`) is
//! another symbol, with its own identity and printed name, which seecer does not model: a
//! compile error, not a guess.
//! (`keyword::x` is read as `:x` by the reader.)

use crate::syntax::Symbol;
use rustc_hash::FxHashSet;
use std::sync::OnceLock;

/// The used packages by every name (nicknames too), with the key of their externals in
/// `externals.txt` (`None`: seecer does not have the package's export list).
const USED: &[(&[&str], Option<&str>)] = &[
    (&["CL", "COMMON-LISP"], Some("CL")),
    (&["CPL", "CRAM-LANGUAGE"], Some("CPL")),
    (&["DESIG", "CRAM-DESIGNATORS"], Some("DESIG")),
    (&["EXE", "CRAM-EXECUTIVE", "CRAM-EXECUTIVES"], None),
];

/// The externals of `CRAM-EXECUTIVE` seecer knows of (it has no export list of that package).
const EXE_EXTERNALS: &[&str] = &["PERFORM"];

/// `(package key, name)` for every external symbol of `externals.txt` (generated from SBCL and
/// the real CRAM by `lisp/gen-externals.lisp`).
fn externals() -> &'static FxHashSet<(&'static str, &'static str)> {
    static SET: OnceLock<FxHashSet<(&'static str, &'static str)>> = OnceLock::new();
    SET.get_or_init(|| {
        include_str!("externals.txt")
            .lines()
            .filter(|l| !l.starts_with('#'))
            .filter_map(|l| l.split_once(' '))
            .collect()
    })
}

/// Whether `name` is an external symbol of `COMMON-LISP` (SBCL's export list).
pub fn cl_external(name: &str) -> bool {
    externals().contains(&("CL", name))
}

/// `Ok` if `s` is the plan's own symbol of its name (always, without a package prefix);
/// otherwise why not, for the error at the symbol.
pub fn plan_symbol(s: &Symbol) -> Result<(), String> {
    // `\:x` and `|:x|` are symbols named ":X" of the plan's package, not keywords; seecer's
    // values spell keywords with their colon, so it would take them for `:x`.
    if !s.keyword && s.name.starts_with(':') {
        return Err(format!(
            "the symbol `|{}|` (its name begins with a colon; it is not the keyword) is not in the verifiable subset yet",
            s.name
        ));
    }
    let Some(p) = s.package.as_deref() else { return Ok(()) };
    if p == "SEECER-USER" {
        return Ok(());
    }
    let written = format!("{}{}{}", p.to_lowercase(), if s.internal { "::" } else { ":" }, s.name.to_lowercase());
    let Some((_, key)) = USED.iter().find(|(names, _)| names.contains(&p)) else {
        return Err(format!(
            "`{written}`: symbols of the package `{}` are not modelled (plans are read in a package using cl, cpl, desig and exe)",
            p.to_lowercase()
        ));
    };
    let external = match key {
        Some(key) => externals().contains(&(*key, s.name.as_str())),
        None => EXE_EXTERNALS.contains(&s.name.as_str()),
    };
    // `pkg:name` of a package whose exports seecer does not have reads as Lisp reads it
    // only if `name` is external there; the plan then inherits it.
    if external || (!s.internal && key.is_none()) {
        Ok(())
    } else if !s.internal {
        Err(format!(
            "`{written}`: `{}` is not an external symbol of `{}` (Lisp does not read it; `{}::{}` would be another package's symbol)",
            s.name.to_lowercase(),
            p.to_lowercase(),
            p.to_lowercase(),
            s.name.to_lowercase()
        ))
    } else {
        Err(format!(
            "`{written}` is a symbol of `{}`, not the plan's `{}`: seecer does not model other packages' symbols",
            p.to_lowercase(),
            s.name.to_lowercase()
        ))
    }
}
