//! Common Lisp's own names in a plan: its variables and constants (`src/compile/cl_vars.rs`)
//! and its functions and macros (package locks). Each is modelled as SBCL has it or is a
//! compile error; none is silently a name of the plan's own.

use seecer::compile::{cl_vars, Compiler, FileSet, Options, Output, Severity};

fn compile(text: &str) -> Output {
    let mut fs = FileSet::new();
    fs.insert("plan.lisp", text);
    Compiler::new().compile(&fs, "plan.lisp", &Options::default())
}

fn assert_error(text: &str, msg: &str) {
    let out = compile(text);
    assert!(
        out.program.is_none()
            && out.diagnostics.iter().any(|d| d.severity == Severity::Error && d.message.contains(msg)),
        "{text}: {:?}",
        out.diagnostics
    );
}

/// Every evaluated mention of an unmodelled variable or constant of `COMMON-LISP` (read,
/// bound by any binding form, assigned, package-qualified) is "not in the verifiable subset".
#[test]
fn unmodelled_cl_variables_and_constants_are_not_in_the_subset() {
    let names = cl_vars::SPECIAL_VARIABLES.iter().chain(cl_vars::OTHER_CONSTANTS);
    for name in names {
        let n = name.to_lowercase();
        let msg = format!("`{n}` is not in the verifiable subset yet");
        for text in [
            format!("(assert (eq {n} {n}))"),
            format!("(let ((x 1)) (let (({n} 2)) (assert (= x 1))))"),
            format!("(let* (({n} 2)) (assert t))"),
            format!("(setq {n} 1)"),
            format!("(setf {n} 1)"),
            format!("(incf {n})"),
            format!("(push 1 {n})"),
            format!("(defun f ({n}) (list 1))"),
            format!("(defun f (&optional ({n} 1)) (list 1))"),
            format!("(defun f (&key {n}) (list 1))"),
            format!("(defun f (&aux ({n} 1)) (list 1))"),
            format!("(dolist ({n} (list 1)) (assert t))"),
            format!("(dotimes ({n} 2) (assert t))"),
            format!("(multiple-value-bind ({n} y) (values 1 2) (assert (= y 2)))"),
            format!("(flet ((g () (format nil \"~a\" cl:{n}))) (g))"),
            format!("(assert (equal `(1 ,{n}) (list 1 2)))"),
            format!("(defvar {n} 1)"),
        ] {
            assert_error(&text, &msg);
        }
        // Quoted, it is only a symbol.
        let ok = compile(&format!("(assert (equal (list '{n} `({n})) (list (quote {n}) (list '{n}))))"));
        assert!(ok.program.is_some(), "{n}: {:?}", ok.diagnostics);
    }
}

/// The integer constants read as their values, and binding or assigning one is an error, in
/// every binding form, as in SBCL ("… names a constant").
#[test]
fn cl_integer_constants_cannot_be_bound_or_assigned() {
    for (name, _) in cl_vars::INT_CONSTANTS {
        let n = name.to_lowercase();
        let bind = format!("cannot bind `{n}`");
        let assign = format!("cannot assign `{n}`");
        for (text, msg) in [
            (format!("(let (({n} 2)) (assert t))"), &bind),
            (format!("(let* (({n} 2)) (assert t))"), &bind),
            (format!("(defun f ({n}) (list 1)) (f 1)"), &bind),
            (format!("(defun f (&optional ({n} 1)) (list 1)) (f)"), &bind),
            (format!("(defun f (&key {n}) (list 1)) (f)"), &bind),
            (format!("(defun f (&rest {n}) (list 1)) (f)"), &bind),
            (format!("(defun f (&aux ({n} 1)) (list 1)) (f)"), &bind),
            (format!("(flet ((g ({n}) (list 1))) (g 1))"), &bind),
            (format!("(dolist ({n} (list 1)) (assert t))"), &bind),
            (format!("(dotimes ({n} 2) (assert t))"), &bind),
            (format!("(multiple-value-bind ({n} y) (values 1 2) (assert (= y 2)))"), &bind),
            (format!("(loop for {n} in (list 1) do (assert t))"), &bind),
            (format!("(setq {n} 1)"), &assign),
            (format!("(setf {n} 1)"), &assign),
            (format!("(incf {n})"), &assign),
        ] {
            assert_error(&text, msg);
        }
    }
}

/// SBCL's package lock on `COMMON-LISP`: no definition form may define a Common Lisp
/// operator as a function or macro of the plan, globally or locally.
#[test]
fn defining_a_common_lisp_operator_violates_the_package_lock() {
    use seecer::compile::subset::{FUNCTIONS, MACROS, SPECIAL_OPERATORS};
    let all = FUNCTIONS.iter().chain(MACROS).chain(SPECIAL_OPERATORS);
    for (k, name) in all.enumerate() {
        let n = name.to_lowercase();
        let msg = format!("cannot define `{n}`");
        let forms = [
            format!("(defun {n} (x) x)"),
            format!("(flet (({n} (x) x)) (list 1))"),
            format!("(labels ((g (x) x) ({n} (x) x)) (list 1))"),
            format!("(defmacro {n} (x) x)"),
            format!("(macrolet (({n} (x) x)) (list 1))"),
            format!("(def-cram-function {n} (x) x)"),
            format!("(defun cl:{n} (x) x)"),
        ];
        // Every name with the two commonest forms; every form with a sample of names.
        let take = if k % 37 == 0 { forms.len() } else { 2 };
        for text in &forms[..take] {
            assert_error(text, &msg);
        }
    }
    // A name of the plan's own package, and the CRAM forms, are not locked.
    let ok = compile("(defun my:search (x) x)\n(defun searcher (x) x)\n(assert (= (searcher 1) 1))");
    assert!(!ok.diagnostics.iter().any(|d| d.message.contains("locked")), "{:?}", ok.diagnostics);
    // Nor is a Common Lisp constant a global of the plan.
    assert_error("(defvar most-positive-fixnum 1)", "cannot define `most-positive-fixnum`");
    assert_error("(defconstant char-code-limit 5)", "cannot define `char-code-limit`");
}

/// A second `defconstant` of a name is an error (SBCL's `defconstant-uneql`) unless both
/// values are the same integer, character or keyword literal.
#[test]
fn a_defconstant_again_with_another_value_is_an_error() {
    let msg = "defined again by `defconstant`";
    for (a, b) in
        [("1", "2"), ("1", "(+ 0 1)"), ("(list 1)", "(list 1)"), ("\"s\"", "\"s\""), (":a", ":b"), ("#\\a", "#\\b")]
    {
        assert_error(&format!("(defconstant +c+ {a})\n(defconstant +c+ {b})\n"), msg);
    }
    for v in ["1", ":a", "#\\a", "nil", "-4"] {
        let out = compile(&format!("(defconstant +c+ {v})\n(defconstant +c+ {v})\n(assert (eql +c+ {v}))\n"));
        assert!(out.program.is_some(), "{v}: {:?}", out.diagnostics);
    }
}

/// Type declarations are not checked, so none is accepted: in `declare` of every binding
/// form, and in `declaim`/`proclaim`. The declarations that change nothing are accepted.
#[test]
fn type_declarations_are_not_in_the_subset() {
    let msg = "is not in the verifiable subset yet (type declarations";
    let specs = [
        "(type fixnum x)",
        "(type (integer 0 1) x)",
        "(fixnum x)",
        "(integer x)",
        "(list x)",
        "(string x)",
        "(symbol x)",
        "(cons x)",
        "((integer 0 3) x)",
        "(ftype (function (integer) integer) f)",
        "(values x)",
    ];
    for spec in specs {
        for text in [
            format!("(defun f (x) (declare {spec}) x)"),
            format!("(defun f (&optional (x 1)) (declare {spec}) x)"),
            format!("(defun f (&key (x 1)) (declare (ignorable x) {spec}) x)"),
            format!("(defun f (&rest x) (declare {spec}) x)"),
            format!("(flet ((f (x) (declare {spec}) x)) (f 1))"),
            format!("(let ((x 1)) (declare {spec}) x)"),
            format!("(let* ((x 1)) (declare {spec}) x)"),
            format!("(dolist (x (list 1)) (declare {spec}) x)"),
            format!("(dotimes (x 2) (declare {spec}) x)"),
            format!("(multiple-value-bind (x y) (values 1 2) (declare {spec}) (list x y))"),
            format!("(declaim {spec})"),
            format!("(proclaim '{spec})"),
        ] {
            assert_error(&text, msg);
        }
    }
    for spec in ["(ignore y)", "(ignorable x)", "(optimize speed)", "(type t x)", "(dynamic-extent x)"] {
        let out = compile(&format!("(defun f (x y) (declare {spec}) x)\n(assert (= (f 1 2) 1))"));
        assert!(out.program.is_some(), "{spec}: {:?}", out.diagnostics);
    }
}

/// `defvar`/`defparameter`/`defconstant` of a symbol of Common Lisp, a `setq` of one that is
/// not bound lexically, and a `defvar` of a `defconstant`'s name are errors, as in SBCL (a
/// package-lock error, or "Cannot proclaim a CONSTANT variable SPECIAL"); a lexical binding
/// of a Common Lisp symbol is legal, and so is a `defconstant` of a `defvar`'s name.
#[test]
fn definitions_sbcl_refuses_are_errors() {
    let refused = [
        ("(defvar count 0)", "it is a symbol of Common Lisp"),
        ("(defparameter list 5)", "it is a symbol of Common Lisp"),
        ("(defconstant count 1)", "it is a symbol of Common Lisp"),
        ("(setq list 5)", "cannot assign `list`"),
        ("(defun f () (setq list 5)) (f)", "cannot assign `list`"),
        ("(defvar t 3)", "it is a constant"),
        ("(defvar pi 3)", "it is a constant"),
        ("(defconstant +c+ 5) (defvar +c+ 6)", "it is a constant (`defconstant`)"),
        ("(defconstant +c+ 5) (defparameter +c+ 5)", "it is a constant (`defconstant`)"),
    ];
    let dir = std::env::temp_dir().join(format!("seecer-cl-defs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (i, (text, msg)) in refused.iter().enumerate() {
        assert_error(text, msg);
        let p = dir.join(format!("r{i}.lisp"));
        std::fs::write(&p, text).unwrap();
        let out = std::process::Command::new("sbcl").arg("--script").arg(&p).output().expect("SBCL is installed");
        assert!(!out.status.success(), "SBCL accepts {text}");
    }
    for text in [
        "(let ((list 1)) (setq list 5) (assert (= list 5)))",
        "(defvar +d+ 5) (defconstant +d+ 5) (assert (= +d+ 5))",
        "(defun f (list) (setq list 2) list) (assert (= (f 1) 2))",
    ] {
        let out = compile(text);
        assert!(out.program.is_some(), "{text}: {:?}", out.diagnostics);
    }
}
