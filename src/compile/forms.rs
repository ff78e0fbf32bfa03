//! The one table of the heads whose meaning depends on *where* a form stands: definitions
//! (compiled at top level only), declarations ignored at top level, `load` (expanded by the
//! program assembler) and definitions outside the subset. The Globals pre-pass, the
//! compilation of top-level forms and the check of nested forms all consult [`class`], so a
//! head cannot be a definition in one place and a function call in another.

use crate::syntax::ast::DefunKind;

/// What a head means for the place a form may appear in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    /// `defun`, `def-cram-function`, `def-top-level-cram-function`, `def-plan`.
    DefineFunction,
    /// `defvar`, `defparameter`, `defconstant`.
    DefineVariable,
    /// Declarations without a meaning for verification (`in-package`, `declaim`, …).
    IgnoredAtTop,
    /// `load`: expanded at top level by the assembler.
    Load,
    /// `define-condition`: read by the Globals pre-pass, no code (`conditions.rs`).
    DefineCondition,
    /// Definitions and macro forms outside the subset, wherever they appear.
    Unsupported,
}

/// Top-level declarations without a meaning for verification.
const IGNORED_AT_TOP: &[&str] = &["IN-PACKAGE", "DEFPACKAGE", "DECLAIM", "PROCLAIM"];

/// Definitions and macro forms outside the subset.
const UNSUPPORTED_DEFINERS: &[&str] = &[
    "DEFMACRO",
    "DEFINE-SYMBOL-MACRO",
    "DEFINE-COMPILER-MACRO",
    "DEFINE-MODIFY-MACRO",
    "MACROLET",
    "SYMBOL-MACROLET",
    "DEFSTRUCT",
    "DEFCLASS",
    "DEFMETHOD",
    "DEFGENERIC",
    "DEFTYPE",
    "DEFSETF",
    "DEFINE-SETF-EXPANDER",
];

/// The class of a head (upper-case, package dropped as by `syntax::ast::head_name`).
pub fn class(head: &str) -> Option<Class> {
    match DefunKind::of_head(head) {
        Some(DefunKind::Defmacro) => return Some(Class::Unsupported),
        Some(_) => return Some(Class::DefineFunction),
        None => {}
    }
    match head {
        "DEFVAR" | "DEFPARAMETER" | "DEFCONSTANT" => Some(Class::DefineVariable),
        "LOAD" => Some(Class::Load),
        "DEFINE-CONDITION" => Some(Class::DefineCondition),
        h if IGNORED_AT_TOP.contains(&h) => Some(Class::IgnoredAtTop),
        h if UNSUPPORTED_DEFINERS.contains(&h) => Some(Class::Unsupported),
        _ => None,
    }
}

/// The error for a form of class `c` headed by `head` that stands inside another form.
pub fn nested_error(c: Class, head: &str) -> String {
    let h = head.to_lowercase();
    match c {
        Class::DefineFunction | Class::DefineVariable | Class::IgnoredAtTop | Class::DefineCondition => format!(
            "`{h}` inside another form is not in the verifiable subset yet: seecer compiles definitions at top level only"
        ),
        Class::Load => "`load` is only supported at top level".into(),
        Class::Unsupported => format!("`{h}` is not in the verifiable subset yet"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_definer_has_one_class() {
        for h in ["DEFUN", "DEF-PLAN", "DEF-CRAM-FUNCTION", "DEF-TOP-LEVEL-CRAM-FUNCTION"] {
            assert_eq!(class(h), Some(Class::DefineFunction), "{h}");
        }
        for h in ["DEFVAR", "DEFPARAMETER", "DEFCONSTANT"] {
            assert_eq!(class(h), Some(Class::DefineVariable), "{h}");
        }
        assert_eq!(class("DEFMACRO"), Some(Class::Unsupported));
        assert_eq!(class("IN-PACKAGE"), Some(Class::IgnoredAtTop));
        assert_eq!(class("LOAD"), Some(Class::Load));
        assert_eq!(class("DEFINE-CONDITION"), Some(Class::DefineCondition));
        assert_eq!(class("CAR"), None);
    }
}
