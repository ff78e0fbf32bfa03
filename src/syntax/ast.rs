//! Typed views over the syntax tree, in rust-analyzer's manner: each view wraps a [`Form`]
//! that is known to have a certain shape and offers accessors for its parts. The compiler,
//! the outline and go-to-definition read definitions, bindings and annotations through these
//! views, so what counts as "a `defun`" or "an assertion" is decided in one place.
//!
//! Views never fail on malformed input: `cast` checks only the head symbol, and accessors
//! return `None` (or an empty list) for missing or ill-shaped parts, leaving error messages
//! to the caller that knows the context.

use super::{Atom, Form, FormKind, Symbol};

/// Packages whose prefix is dropped when a form's head is named: `cpl:par` is `PAR`.
pub const KNOWN_PACKAGES: &[&str] = &[
    "CL",
    "COMMON-LISP",
    "CPL",
    "CRAM-LANGUAGE",
    "CPL-IMPL",
    "CRAM-LANGUAGE-IMPLEMENTATION",
    "DESIG",
    "CRAM-DESIGNATORS",
    "EXE",
    "CRAM-EXECUTIVES",
    "CL-USER",
    "COMMON-LISP-USER",
];

/// The head name of a list form (upper-case), package prefixes of [`KNOWN_PACKAGES`] dropped;
/// other prefixes are kept as `PKG:NAME`. `None` for atoms, empty lists and keyword heads.
pub fn head_name(f: &Form) -> Option<String> {
    if !f.is_list() {
        return None;
    }
    let h = f.items().into_iter().next()?;
    let s = h.as_symbol()?;
    if s.keyword {
        return None;
    }
    match &s.package {
        Some(p) if !KNOWN_PACKAGES.contains(&p.as_str()) => Some(format!("{p}:{}", s.name)),
        _ => Some(s.name),
    }
}

/// A typed view of a form.
pub trait AstForm: Sized {
    /// The view of `f` if its head says it is one.
    fn cast(f: Form) -> Option<Self>;
    /// The form viewed.
    fn form(&self) -> &Form;
}

macro_rules! view {
    ($(#[$m:meta])* $name:ident, |$h:ident| $test:expr) => {
        $(#[$m])*
        #[derive(Clone, Debug, PartialEq, Eq)]
        pub struct $name(Form);

        impl AstForm for $name {
            fn cast(f: Form) -> Option<Self> {
                let $h = head_name(&f)?;
                let ok: bool = $test;
                ok.then_some($name(f))
            }
            fn form(&self) -> &Form {
                &self.0
            }
        }
    };
}

/// The item `i` of a list form.
fn item(f: &Form, i: usize) -> Option<Form> {
    f.items().into_iter().nth(i)
}

fn string_of(f: &Form) -> Option<String> {
    match f.kind() {
        FormKind::Str(s) => Some(s),
        _ => None,
    }
}

/// What kind of function definition a [`Defun`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DefunKind {
    Defun,
    Defmacro,
    DefCramFunction,
    DefTopLevelCramFunction,
    DefPlan,
}

impl DefunKind {
    /// The kind named by a head (upper-case, package dropped).
    pub fn of_head(h: &str) -> Option<DefunKind> {
        Some(match h {
            "DEFUN" => DefunKind::Defun,
            "DEFMACRO" => DefunKind::Defmacro,
            "DEF-CRAM-FUNCTION" => DefunKind::DefCramFunction,
            "DEF-TOP-LEVEL-CRAM-FUNCTION" => DefunKind::DefTopLevelCramFunction,
            "DEF-PLAN" => DefunKind::DefPlan,
            _ => return None,
        })
    }

    /// The Lisp spelling of the defining macro.
    pub fn keyword(self) -> &'static str {
        match self {
            DefunKind::Defun => "defun",
            DefunKind::Defmacro => "defmacro",
            DefunKind::DefCramFunction => "def-cram-function",
            DefunKind::DefTopLevelCramFunction => "def-top-level-cram-function",
            DefunKind::DefPlan => "def-plan",
        }
    }
}

view!(
    /// `(defun NAME LAMBDA-LIST [DOC] BODY…)` and its CRAM relatives (`def-cram-function`,
    /// `def-top-level-cram-function`, `def-plan`) and `defmacro`.
    Defun,
    |h| DefunKind::of_head(&h).is_some()
);

impl Defun {
    pub fn kind(&self) -> DefunKind {
        head_name(&self.0).and_then(|h| DefunKind::of_head(&h)).unwrap_or(DefunKind::Defun)
    }

    /// The name form (a symbol when well formed).
    pub fn name(&self) -> Option<Form> {
        item(&self.0, 1)
    }

    pub fn name_symbol(&self) -> Option<Symbol> {
        self.name().and_then(|n| n.as_symbol())
    }

    pub fn lambda_list(&self) -> Option<Form> {
        item(&self.0, 2)
    }

    /// The docstring: a string followed by more forms (a lone string is the body's value).
    pub fn docstring(&self) -> Option<String> {
        let items = self.0.items();
        match items.get(3..) {
            Some([doc, _, ..]) => string_of(doc),
            _ => None,
        }
    }

    /// The body forms, docstring left out (declarations are kept: the caller ignores them).
    pub fn body(&self) -> Vec<Form> {
        let items = self.0.items();
        let skip = if self.docstring().is_some() { 4 } else { 3 };
        items.into_iter().skip(skip).collect()
    }
}

/// What kind of global definition a [`DefGlobal`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GlobalKind {
    Defvar,
    Defparameter,
    Defconstant,
}

impl GlobalKind {
    pub fn keyword(self) -> &'static str {
        match self {
            GlobalKind::Defvar => "defvar",
            GlobalKind::Defparameter => "defparameter",
            GlobalKind::Defconstant => "defconstant",
        }
    }
}

view!(
    /// `(defvar NAME [VALUE [DOC]])`, `defparameter`, `defconstant`.
    DefGlobal,
    |h| matches!(h.as_str(), "DEFVAR" | "DEFPARAMETER" | "DEFCONSTANT")
);

impl DefGlobal {
    pub fn kind(&self) -> GlobalKind {
        match head_name(&self.0).as_deref() {
            Some("DEFPARAMETER") => GlobalKind::Defparameter,
            Some("DEFCONSTANT") => GlobalKind::Defconstant,
            _ => GlobalKind::Defvar,
        }
    }

    pub fn name(&self) -> Option<Form> {
        item(&self.0, 1)
    }

    pub fn name_symbol(&self) -> Option<Symbol> {
        self.name().and_then(|n| n.as_symbol())
    }

    pub fn value(&self) -> Option<Form> {
        item(&self.0, 2)
    }

    pub fn docstring(&self) -> Option<String> {
        item(&self.0, 3).and_then(|d| string_of(&d))
    }
}

view!(
    /// `(let ((VAR INIT)|VAR…) BODY…)` and `let*`.
    Let,
    |h| matches!(h.as_str(), "LET" | "LET*")
);

/// One binding of a `let`: `VAR` or `(VAR [INIT])`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LetBinding {
    /// The whole binding form.
    pub form: Form,
    /// The variable (a symbol form when well formed).
    pub var: Option<Form>,
    pub init: Option<Form>,
}

impl Let {
    pub fn is_star(&self) -> bool {
        head_name(&self.0).as_deref() == Some("LET*")
    }

    /// The binding list form.
    pub fn binding_list(&self) -> Option<Form> {
        item(&self.0, 1)
    }

    pub fn bindings(&self) -> Vec<LetBinding> {
        let Some(list) = self.binding_list().filter(Form::is_list) else { return Vec::new() };
        list.items()
            .into_iter()
            .map(|b| {
                if b.is_list() {
                    let parts = b.items();
                    LetBinding { var: parts.first().cloned(), init: parts.get(1).cloned(), form: b }
                } else {
                    LetBinding { var: Some(b.clone()), init: None, form: b }
                }
            })
            .collect()
    }

    pub fn body(&self) -> Vec<Form> {
        self.0.items().into_iter().skip(2).collect()
    }
}

view!(
    /// `(load "PATH")`.
    Load,
    |h| h == "LOAD"
);

impl Load {
    pub fn path_form(&self) -> Option<Form> {
        item(&self.0, 1)
    }

    /// The path when it is a literal string.
    pub fn path(&self) -> Option<String> {
        self.path_form().and_then(|p| string_of(&p))
    }
}

view!(
    /// `(assert TEST [PLACES [MESSAGE ARGS…]])`.
    Assert,
    |h| h == "ASSERT"
);

impl Assert {
    pub fn test(&self) -> Option<Form> {
        item(&self.0, 1)
    }

    /// The message when it is a literal string.
    pub fn message(&self) -> Option<String> {
        item(&self.0, 3).and_then(|m| string_of(&m))
    }

    /// The format arguments after the message.
    pub fn message_args(&self) -> Vec<Form> {
        self.0.items().into_iter().skip(4).collect()
    }
}

view!(
    /// `(assume TEST)`.
    Assume,
    |h| h == "ASSUME"
);

impl Assume {
    pub fn test(&self) -> Option<Form> {
        item(&self.0, 1)
    }
}

/// The sort a [`SymDecl`] introduces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SymSort {
    Int,
    Bool,
    Real,
}

view!(
    /// `(sym-int NAME [LOW HIGH])`, `(sym-bool NAME)`, `(sym-real NAME)`: a symbolic input.
    SymDecl,
    |h| matches!(h.as_str(), "SYM-INT" | "SYM-BOOL" | "SYM-REAL")
);

impl SymDecl {
    pub fn sort(&self) -> SymSort {
        match head_name(&self.0).as_deref() {
            Some("SYM-BOOL") => SymSort::Bool,
            Some("SYM-REAL") => SymSort::Real,
            _ => SymSort::Int,
        }
    }

    /// The name form (usually `'name`).
    pub fn name_form(&self) -> Option<Form> {
        item(&self.0, 1)
    }

    /// The sym's name when it is a quoted symbol or a literal string, lower-cased as in
    /// counterexamples.
    pub fn literal_name(&self) -> Option<String> {
        let n = self.name_form()?;
        match n.kind() {
            FormKind::Str(s) => Some(s),
            FormKind::Prefixed(crate::syntax::SyntaxKind::QUOTE) => {
                n.items().first().and_then(|s| s.as_symbol()).map(|s| s.name.to_lowercase())
            }
            _ => None,
        }
    }

    /// The bounds of a `sym-int`, when given.
    pub fn bounds(&self) -> Option<(Form, Form)> {
        Some((item(&self.0, 2)?, item(&self.0, 3)?))
    }

    /// Any argument past those the form takes.
    pub fn arg_count(&self) -> usize {
        self.0.items().len().saturating_sub(1)
    }
}

view!(
    /// `(a KIND (KEY VALUE…)…)` / `(an …)`: a designator.
    Designator,
    |h| matches!(h.as_str(), "A" | "AN")
);

/// One property of a designator: `(KEY VALUE…)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DesigProp {
    pub form: Form,
    pub key: Option<Form>,
    pub values: Vec<Form>,
}

impl Designator {
    pub fn kind_form(&self) -> Option<Form> {
        item(&self.0, 1)
    }

    pub fn props(&self) -> Vec<DesigProp> {
        self.0
            .items()
            .into_iter()
            .skip(2)
            .map(|p| {
                let parts = if p.is_list() { p.items() } else { Vec::new() };
                let mut it = parts.into_iter();
                let key = it.next();
                DesigProp { form: p, key, values: it.collect() }
            })
            .collect()
    }
}

/// A definition a file makes at top level, for outlines and go-to-definition.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Definition {
    Function(Defun),
    Global(DefGlobal),
}

impl Definition {
    pub fn form(&self) -> &Form {
        match self {
            Definition::Function(d) => d.form(),
            Definition::Global(d) => d.form(),
        }
    }

    /// The defined symbol.
    pub fn name_symbol(&self) -> Option<Symbol> {
        match self {
            Definition::Function(d) => d.name_symbol(),
            Definition::Global(d) => d.name_symbol(),
        }
    }

    /// The name's form (for a precise selection range).
    pub fn name(&self) -> Option<Form> {
        match self {
            Definition::Function(d) => d.name(),
            Definition::Global(d) => d.name(),
        }
    }
}

/// The definitions among `forms` (top-level forms of a file), in order; definitions nested
/// in `progn`/`eval-when` at top level count too, as they do for the Lisp compiler.
pub fn definitions(forms: &[Form]) -> Vec<Definition> {
    let mut out = Vec::new();
    let mut stack: Vec<Form> = forms.iter().rev().cloned().collect();
    // Bounded by the number of forms in the file: each form is visited once.
    while let Some(f) = stack.pop() {
        if let Some(d) = Defun::cast(f.clone()) {
            out.push(Definition::Function(d));
        } else if let Some(g) = DefGlobal::cast(f.clone()) {
            out.push(Definition::Global(g));
        } else if matches!(head_name(&f).as_deref(), Some("PROGN" | "EVAL-WHEN")) {
            let skip = if head_name(&f).as_deref() == Some("EVAL-WHEN") { 2 } else { 1 };
            let inner: Vec<Form> = f.items().into_iter().skip(skip).collect();
            stack.extend(inner.into_iter().rev());
        }
    }
    out
}

/// True for a symbol atom (not a keyword) whose name is `name` (upper-case).
pub fn is_symbol_named(f: &Form, name: &str) -> bool {
    matches!(f.kind(), FormKind::Atom(Atom::Symbol(s)) if !s.keyword && s.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::parse;

    fn first(text: &str) -> Form {
        parse(text).forms().remove(0)
    }

    #[test]
    fn defun_parts() {
        let d = Defun::cast(first("(cpl:def-cram-function go (x &optional y) \"Walks.\" (walk x) y)")).unwrap();
        assert_eq!(d.kind(), DefunKind::DefCramFunction);
        assert_eq!(d.name_symbol().unwrap().name, "GO");
        assert_eq!(d.lambda_list().unwrap().text(), "(x &optional y)");
        assert_eq!(d.docstring().as_deref(), Some("Walks."));
        assert_eq!(d.body().iter().map(Form::text).collect::<Vec<_>>(), ["(walk x)", "y"]);
        // A lone string is the body, not a docstring.
        let d = Defun::cast(first("(defun f () \"x\")")).unwrap();
        assert_eq!(d.docstring(), None);
        assert_eq!(d.body().len(), 1);
        assert!(Defun::cast(first("(defunx f ())")).is_none());
        assert!(Defun::cast(first("defun")).is_none());
    }

    #[test]
    fn malformed_views_do_not_fail() {
        let d = Defun::cast(first("(defun)")).unwrap();
        assert!(d.name().is_none() && d.lambda_list().is_none() && d.body().is_empty());
        let l = Let::cast(first("(let x)")).unwrap();
        assert!(l.bindings().is_empty());
        let s = SymDecl::cast(first("(sym-int)")).unwrap();
        assert!(s.literal_name().is_none() && s.bounds().is_none());
    }

    #[test]
    fn globals_lets_loads_annotations() {
        let g = DefGlobal::cast(first("(defparameter *size* 4 \"The size.\")")).unwrap();
        assert_eq!(g.kind(), GlobalKind::Defparameter);
        assert_eq!(g.name_symbol().unwrap().name, "*SIZE*");
        assert_eq!(g.value().unwrap().text(), "4");
        assert_eq!(g.docstring().as_deref(), Some("The size."));

        let l = Let::cast(first("(let* ((a 1) b (c)) a)")).unwrap();
        assert!(l.is_star());
        let b = l.bindings();
        assert_eq!(b.len(), 3);
        assert_eq!(b[0].init.as_ref().unwrap().text(), "1");
        assert_eq!(b[1].var.as_ref().unwrap().text(), "b");
        assert!(b[2].init.is_none());

        assert_eq!(Load::cast(first("(load \"agent.lisp\")")).unwrap().path().as_deref(), Some("agent.lisp"));
        let a = Assert::cast(first("(assert (> x 0) () \"x is ~a\" x)")).unwrap();
        assert_eq!(a.test().unwrap().text(), "(> x 0)");
        assert_eq!(a.message().as_deref(), Some("x is ~a"));
        assert_eq!(a.message_args().len(), 1);
        let s = SymDecl::cast(first("(sym-int 'Wumpus-X 0 3)")).unwrap();
        assert_eq!(s.sort(), SymSort::Int);
        assert_eq!(s.literal_name().as_deref(), Some("wumpus-x"));
        assert_eq!(s.bounds().unwrap().1.text(), "3");
    }

    #[test]
    fn designators() {
        let d = Designator::cast(first("(desig:an action (type walking) (to ?loc 1))")).unwrap();
        assert_eq!(d.kind_form().unwrap().text(), "action");
        let p = d.props();
        assert_eq!(p.len(), 2);
        assert_eq!(p[1].key.as_ref().unwrap().text(), "to");
        assert_eq!(p[1].values.len(), 2);
    }

    #[test]
    fn definitions_in_order_through_progn() {
        let p = parse("(defvar *a* 1)\n(progn (defun f () 1) (eval-when (:load-toplevel) (defmacro m () 2)))\n(f)");
        let d = definitions(&p.forms());
        let names: Vec<_> = d.iter().map(|d| d.name_symbol().unwrap().name).collect();
        assert_eq!(names, ["*A*", "F", "M"]);
    }
}
