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
