//! CRAM's failure conditions as the compiler sees them: the built-in hierarchy
//! (`plan-failure` is a `serious-condition`, not an `error`, as in `cram-language`), the
//! plan's `define-condition`s, and which types a handler clause may name. Everything here is
//! known at compile time, so a clause's type test is a membership test in the condition's
//! list of ancestors, which the condition object carries (see `lower/failures.rs`).

use crate::syntax::Form;
use rustc_hash::FxHashMap;

/// Forms that establish a failure handler: a program mentioning one compiles `fail` and
/// `error` to a throw when a handler for them is active.
pub const HANDLER_FORMS: &[&str] = &["WITH-FAILURE-HANDLING", "TRY-IN-ORDER", "TRY-ALL"];

/// The supertypes every condition type has in Lisp, most specific last.
const ROOTS: &[&str] = &["SERIOUS-CONDITION", "CONDITION", "T"];

/// The built-in condition types with their direct parents (CRAM's `failures.lisp`, CL's
/// `simple-error`).
const BUILTIN: &[(&str, &[&str])] = &[
    ("PLAN-FAILURE", &["SERIOUS-CONDITION"]),
    ("SIMPLE-PLAN-FAILURE", &["SIMPLE-CONDITION", "PLAN-FAILURE"]),
    ("COMPOSITE-FAILURE", &["PLAN-FAILURE"]),
    ("SIMPLE-ERROR", &["SIMPLE-CONDITION", "ERROR"]),
    ("ERROR", &["SERIOUS-CONDITION"]),
    ("SIMPLE-CONDITION", &["CONDITION"]),
    ("SERIOUS-CONDITION", &["CONDITION"]),
    ("CONDITION", &["T"]),
    ("T", &[]),
];

/// Types whose depth of `define-condition` parents is followed at most this far (a cycle in
/// a plan's definitions must not hang the compiler).
const MAX_DEPTH: usize = 64;

/// A slot of a plan's `define-condition`.
#[derive(Clone, Debug, Hash, PartialEq, Eq)]
pub struct Slot {
    /// The slot's name (upper case): the property of the condition object.
    pub name: String,
    /// The keyword (without colon) that `fail` passes its value with.
    pub initarg: Option<String>,
    /// The text of a literal `:initform` (a number, string, keyword, `t`, `nil` or quoted
    /// symbol), compiled where a `fail` does not give the slot.
    pub initform: Option<String>,
}

/// A plan's `(define-condition NAME (PARENTS…) (SLOTS…) OPTIONS…)`.
#[derive(Clone, Debug, Hash, PartialEq, Eq)]
pub struct CondDef {
    pub name: String,
    pub parents: Vec<String>,
    pub slots: Vec<Slot>,
    /// `(:report "text")`: what printing the condition shows.
    pub report: Option<String>,
    /// Reader (and accessor) function names → slot name.
    pub readers: Vec<(String, String)>,
}

/// Reads a `define-condition` form, or says what in it is outside the subset.
pub fn parse(f: &Form) -> Result<CondDef, (Form, String)> {
    let items = f.items();
    let bad = |g: &Form, m: &str| Err((g.clone(), m.to_string()));
    let Some(name) = items.get(1).and_then(|n| n.as_symbol()).filter(|s| !s.keyword) else {
        return bad(f, "`define-condition` needs a condition name");
    };
    let Some(parents_form) = items.get(2) else { return bad(f, "`define-condition` needs a list of parent types") };
    let mut parents = Vec::new();
    if parents_form.as_symbol().is_none_or(|s| s.name != "NIL") {
        if !parents_form.is_list() {
            return bad(parents_form, "expected a list of parent condition types");
        }
        for p in parents_form.items() {
            match p.as_symbol().filter(|s| !s.keyword) {
                Some(s) => parents.push(s.name),
                None => return bad(&p, "a parent type must be a symbol"),
            }
        }
    }
    let mut slots = Vec::new();
    let mut readers = Vec::new();
    if let Some(sf) = items.get(3) {
        if sf.as_symbol().is_none_or(|s| s.name != "NIL") {
            if !sf.is_list() {
                return bad(sf, "expected a list of slot specifications");
            }
            for s in sf.items() {
                slots.push(slot(&s, &mut readers)?);
            }
        }
    }
    let mut report = None;
    for opt in items.iter().skip(4) {
        let o = opt.items();
        let key = o.first().and_then(|k| k.as_symbol()).filter(|k| k.keyword).map(|k| k.name);
        match (key.as_deref(), o.get(1).map(|v| v.kind())) {
            (Some("DOCUMENTATION"), _) => {}
            (Some("REPORT"), Some(crate::syntax::FormKind::Str(s))) if o.len() == 2 => report = Some(s),
            (Some("REPORT"), _) => {
                return bad(opt, "a `:report` other than a string is not in the verifiable subset yet")
            }
            _ => return bad(opt, "this `define-condition` option is not in the verifiable subset yet"),
        }
    }
    Ok(CondDef { name: name.name, parents, slots, report, readers })
}

fn slot(s: &Form, readers: &mut Vec<(String, String)>) -> Result<Slot, (Form, String)> {
    if let Some(n) = s.as_symbol().filter(|n| !n.keyword) {
        return Ok(Slot { name: n.name, initarg: None, initform: None });
    }
    let it = s.items();
    let Some(n) = it.first().and_then(|n| n.as_symbol()).filter(|n| !n.keyword) else {
        return Err((s.clone(), "expected a slot name".into()));
    };
    let mut slot = Slot { name: n.name.clone(), initarg: None, initform: None };
    let rest = &it[1..];
    if !rest.len().is_multiple_of(2) {
        return Err((s.clone(), "a slot's options come in pairs".into()));
    }
    for pair in rest.chunks(2) {
        let key = pair[0].as_symbol().filter(|k| k.keyword).map(|k| k.name).unwrap_or_default();
        let v = &pair[1];
        match key.as_str() {
            "INITARG" => match v.as_symbol().filter(|k| k.keyword) {
                Some(k) => slot.initarg = Some(k.name),
                None => return Err((v.clone(), "an `:initarg` must be a keyword".into())),
            },
            "READER" | "ACCESSOR" => match v.as_symbol().filter(|k| !k.keyword) {
                Some(r) => readers.push((r.name, n.name.clone())),
                None => return Err((v.clone(), "a reader must be a symbol".into())),
            },
            "INITFORM" => {
                if !literal(v) {
                    return Err((
                        v.clone(),
                        "an `:initform` other than a literal is not in the verifiable subset yet".into(),
                    ));
                }
                slot.initform = Some(v.text());
            }
            "TYPE" | "DOCUMENTATION" => {}
            _ => return Err((pair[0].clone(), "this slot option is not in the verifiable subset yet".into())),
        }
    }
    Ok(slot)
}

/// A form whose value does not depend on when it is evaluated.
fn literal(v: &Form) -> bool {
    use crate::syntax::{Atom, FormKind, SyntaxKind};
    match v.kind() {
        FormKind::Atom(Atom::Int(_) | Atom::Ratio(_) | Atom::Float(_)) | FormKind::Str(_) | FormKind::Char(_) => true,
        FormKind::Atom(Atom::Symbol(s)) => s.keyword || s.name == "T" || s.name == "NIL",
        FormKind::Prefixed(SyntaxKind::QUOTE) => v.items().first().is_some_and(|q| q.as_symbol().is_some()),
        _ => false,
    }
}

/// The plan's condition types by name.
pub type Conditions = FxHashMap<String, CondDef>;

/// `name` and all its supertypes (each once, the type itself first), or `None` if `name`
/// is no condition type the compiler knows.
pub fn ancestors(defs: &Conditions, name: &str) -> Option<Vec<String>> {
    let mut out: Vec<String> = Vec::new();
    let mut todo = vec![(name.to_string(), 0usize)];
    while let Some((n, depth)) = todo.pop() {
        if depth > MAX_DEPTH {
            return None;
        }
        if out.contains(&n) {
            continue;
        }
        let parents: Vec<String> = if let Some(d) = defs.get(&n) {
            d.parents.clone()
        } else if let Some((_, ps)) = BUILTIN.iter().find(|(b, _)| *b == n) {
            ps.iter().map(|p| p.to_string()).collect()
        } else {
            return None;
        };
        out.push(n);
        for p in parents.into_iter().rev() {
            todo.push((p, depth + 1));
        }
    }
    for r in ROOTS {
        if !out.iter().any(|o| o == r) {
            out.push(r.to_string());
        }
    }
    Some(out)
}

/// Whether `name` is a plan failure (what `fail` signals and `try-in-order` catches).
pub fn is_plan_failure(defs: &Conditions, name: &str) -> bool {
    ancestors(defs, name).is_some_and(|a| a.iter().any(|t| t == "PLAN-FAILURE"))
}

/// The slot a reader function reads, if `name` is one.
pub fn reader<'a>(defs: &'a Conditions, name: &str) -> Option<&'a str> {
    defs.values().flat_map(|d| d.readers.iter()).find(|(r, _)| r == name).map(|(_, s)| s.as_str())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_hierarchy_is_cram_s() {
        let d = Conditions::default();
        let a = ancestors(&d, "SIMPLE-PLAN-FAILURE").unwrap();
        assert!(a.contains(&"PLAN-FAILURE".to_string()) && a.contains(&"SERIOUS-CONDITION".to_string()));
        // A plan failure is not an `error`: an `error` clause does not catch it (as in CRAM).
        assert!(!a.contains(&"ERROR".to_string()));
        assert!(ancestors(&d, "SIMPLE-ERROR").unwrap().contains(&"ERROR".to_string()));
        assert!(ancestors(&d, "NO-SUCH-TYPE").is_none());
    }

    #[test]
    fn cycles_do_not_hang() {
        let mut d = Conditions::default();
        for (a, b) in [("A", "B"), ("B", "A")] {
            d.insert(
                a.into(),
                CondDef { name: a.into(), parents: vec![b.into()], slots: vec![], report: None, readers: vec![] },
            );
        }
        // Each type is visited once; neither is a plan failure.
        assert!(!is_plan_failure(&d, "A"));
    }
}
