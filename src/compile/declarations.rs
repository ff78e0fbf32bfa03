//! `special` declarations. `(declaim (special x))` and `(proclaim '(special x))` at top level
//! make `x` special everywhere, like a `defvar` without a value (seecer's specials are special
//! in the whole plan). A local `(declare (special x))` makes only the bindings and references
//! of its form dynamic, which seecer does not model: it is an error unless `x` is special
//! anyway (then it changes nothing). Ignoring it would give wrong answers: a callee reading
//! `x` sees the dynamic binding in Lisp.
//!
//! Type declarations (`(type fixnum x)`, `(fixnum x)`, `(ftype …)`, in `declare` or
//! `declaim`) are checked by SBCL as it compiles a file, at the binding and at every
//! assignment; seecer does not check them, so they are not in the verifiable subset (ignoring
//! them gave wrong verdicts). `(type t x)` declares nothing and is accepted. The other
//! declarations (`ignore`, `ignorable`, `optimize`, `dynamic-extent`, `inline`, `notinline`)
//! do not change what a plan computes and stay ignored.

use crate::syntax::ast::head_name;
use crate::syntax::{Form, FormKind, SyntaxKind, TextRange};
use rustc_hash::FxHashSet;

/// Where a `declare` form may stand: among the first forms of a body that allows declarations
/// (after a docstring where one is allowed). Anywhere else Lisp evaluates it, and SBCL says
/// "There is no function named DECLARE" (undefined behaviour): a compile error here, where
/// ignoring it would verify a plan SBCL does not run. Decided on the syntax tree: `d`'s list
/// and that list's place in its parents.
pub fn misplaced_declare(d: &Form) -> bool {
    let Some(parent) = parent_list(d) else { return true };
    let items = parent.items();
    let Some(k) = items.iter().position(|i| i.range() == d.range()) else { return true };
    // (body start, docstring allowed) for the body `parent` is, if it is one.
    let body = match head_name(&parent).as_deref() {
        Some(
            "DEFUN"
            | "DEFMACRO"
            | "DEF-CRAM-FUNCTION"
            | "DEF-TOP-LEVEL-CRAM-FUNCTION"
            | "DEF-PLAN"
            | "DEF-TOP-LEVEL-PLAN",
        ) => Some((3, true)),
        Some("LAMBDA") => Some((2, true)),
        Some(
            "LET"
            | "LET*"
            | "DOLIST"
            | "DOTIMES"
            | "FLET"
            | "LABELS"
            | "MACROLET"
            | "SYMBOL-MACROLET"
            | "PROG"
            | "PROG*"
            | "WITH-RETRY-COUNTERS",
        ) => Some((2, false)),
        Some("MULTIPLE-VALUE-BIND" | "DESTRUCTURING-BIND" | "DO" | "DO*") => Some((3, false)),
        Some("LOCALLY") => Some((1, false)),
        _ => None,
    };
    // A local function definition `(name (params) body…)` in `flet`/`labels`/`macrolet`, or a
    // handler clause `(type (var) body…)` of `handler-case` or `with-failure-handling`.
    let body = body.or_else(|| {
        let up = parent_list(&parent)?;
        let up_head = head_name(&up);
        let clause_of = |outer: &Form, heads: &[&str]| {
            head_name(outer).is_some_and(|h| heads.contains(&h.as_str()))
                && outer.items().get(1).is_some_and(|b| b.range() == up.range())
        };
        if let Some(outer) = parent_list(&up) {
            if clause_of(&outer, &["FLET", "LABELS", "MACROLET"]) {
                return Some((2, true));
            }
            if clause_of(&outer, &["WITH-FAILURE-HANDLING"]) {
                return Some((2, false));
            }
        }
        (up_head.as_deref() == Some("HANDLER-CASE")).then_some((2, false))
    });
    let Some((start, doc)) = body else { return true };
    if k < start {
        return true;
    }
    let mut doc_seen = false;
    items[start..k].iter().any(|i| {
        let is_doc = doc && !doc_seen && matches!(i.kind(), FormKind::Str(_));
        doc_seen |= is_doc;
        !(is_doc || head_name(i).as_deref() == Some("DECLARE"))
    })
}

/// The list form directly containing `f`, if any.
fn parent_list(f: &Form) -> Option<Form> {
    let p = f.syntax().parent()?;
    let form = Form(rowan::NodeOrToken::Node(p));
    form.is_list().then_some(form)
}

/// The variables a top-level `declaim`/`proclaim` form proclaims special.
pub fn proclaimed_specials(f: &Form) -> Vec<String> {
    let specs: Vec<Form> = match head_name(f).as_deref() {
        Some("DECLAIM") => f.items().into_iter().skip(1).collect(),
        // `(proclaim '(special x))`: the argument is quoted data.
        // `(proclaim '(special x))` or `(proclaim (quote (special x)))`: quoted data.
        Some("PROCLAIM") => f
            .items()
            .into_iter()
            .skip(1)
            .filter_map(|a| match a.kind() {
                FormKind::Prefixed(SyntaxKind::QUOTE) => a.items().into_iter().next(),
                FormKind::List if head_name(&a).as_deref() == Some("QUOTE") && a.items().len() == 2 => {
                    a.items().into_iter().nth(1)
                }
                _ => None,
            })
            .collect(),
        _ => return Vec::new(),
    };
    specs.iter().flat_map(special_names).collect()
}

/// The variable names of a `(special …)` declaration specifier (none for other specifiers).
fn special_names(spec: &Form) -> Vec<String> {
    if head_name(spec).as_deref() != Some("SPECIAL") {
        return Vec::new();
    }
    spec.items().into_iter().skip(1).filter_map(|v| v.as_symbol()).map(|s| s.name).collect()
}

/// The local `(declare (special x))` in `f` whose `x` is not special in the whole plan:
/// the range of each such name and the error. The walk visits every form once, with an
/// explicit stack (no recursion on the input's depth), and skips quoted data.
pub fn local_special_errors(f: &Form, specials: &FxHashSet<String>) -> Vec<(TextRange, String)> {
    let mut out = Vec::new();
    let mut stack = vec![f.clone()];
    while let Some(g) = stack.pop() {
        match g.kind() {
            FormKind::List => {
                if head_name(&g).as_deref() == Some("DECLARE") {
                    for spec in g.items().iter().skip(1) {
                        if head_name(spec).as_deref() != Some("SPECIAL") {
                            continue;
                        }
                        for v in spec.items().iter().skip(1) {
                            match v.as_symbol() {
                                Some(s) if specials.contains(&s.name) => {}
                                _ => out.push((
                                    v.range(),
                                    format!(
                                        "a local `special` declaration of `{}` is not in the verifiable subset yet (declare it with `defvar` or `declaim` instead)",
                                        v.text().to_lowercase()
                                    ),
                                )),
                            }
                        }
                    }
                    continue;
                }
                stack.extend(g.items());
            }
            FormKind::Prefixed(SyntaxKind::QUOTE) => {}
            FormKind::Prefixed(_) | FormKind::Vector => stack.extend(g.items()),
            _ => {}
        }
    }
    out
}

/// Declaration identifiers that never change what a plan computes (besides `special`).
const HARMLESS: &[&str] = &["SPECIAL", "IGNORE", "IGNORABLE", "OPTIMIZE", "DYNAMIC-EXTENT", "INLINE", "NOTINLINE"];

/// Every type declaration in `f` (a `declare` anywhere, or a top-level `declaim`/`proclaim`):
/// its range and the error. Walks like [`local_special_errors`].
pub fn type_declaration_errors(f: &Form) -> Vec<(TextRange, String)> {
    let check = |spec: &Form, out: &mut Vec<(TextRange, String)>| {
        let head = head_name(spec);
        let harmless = head.as_deref().is_some_and(|h| HARMLESS.contains(&h))
            || (head.as_deref() == Some("TYPE")
                && spec.items().get(1).is_some_and(|t| t.as_symbol().is_some_and(|s| s.name == "T")));
        if !harmless {
            out.push((
                spec.range(),
                format!(
                    "the declaration `{}` is not in the verifiable subset yet (type declarations are not checked; use `the`)",
                    spec.text().to_lowercase()
                ),
            ));
        }
    };
    let mut out = Vec::new();
    match head_name(f).as_deref() {
        Some("DECLAIM") => f.items().iter().skip(1).for_each(|s| check(s, &mut out)),
        Some("PROCLAIM") => f
            .items()
            .iter()
            .skip(1)
            .filter(|a| matches!(a.kind(), FormKind::Prefixed(SyntaxKind::QUOTE)))
            .filter_map(|a| a.items().into_iter().next())
            .for_each(|s| check(&s, &mut out)),
        _ => {}
    }
    let mut stack = vec![f.clone()];
    while let Some(g) = stack.pop() {
        match g.kind() {
            FormKind::List => {
                if head_name(&g).as_deref() == Some("DECLARE") {
                    g.items().iter().skip(1).for_each(|s| check(s, &mut out));
                    continue;
                }
                if head_name(&g).as_deref() != Some("QUOTE") {
                    stack.extend(g.items());
                }
            }
            FormKind::Prefixed(SyntaxKind::QUOTE) => {}
            FormKind::Prefixed(_) | FormKind::Vector => stack.extend(g.items()),
            _ => {}
        }
    }
    out
}
