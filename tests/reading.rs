//! What the reader and the compiler accept as Lisp does: package-qualified symbols (the
//! export lists of the packages a plan uses), symbols named with a leading colon, and where a
//! `declare` may stand. Each rejected form is one SBCL refuses too.

use seecer::cancel::CancelToken;
use seecer::compile::{Compiler, FileSet, Options, Output, Severity};
use seecer::engine::{self, Verdict};
use std::process::Command;

fn compile(text: &str) -> Output {
    let mut fs = FileSet::new();
    fs.insert("plan.lisp", text);
    Compiler::new().compile(&fs, "plan.lisp", &Options::default())
}

/// A used package's external symbols, with one colon or two, are the plan's own: every name of
/// SBCL's `COMMON-LISP` and of the real CRAM's `CRAM-LANGUAGE` and `CRAM-DESIGNATORS` export
/// lists (`src/compile/externals.txt`) reads, and the operators seecer models work with the
/// prefix.
#[test]
fn external_symbols_of_used_packages_are_the_plans() {
    let list = include_str!("../src/compile/externals.txt");
    let mut quoted = String::from("(print (list");
    for (pkg, name) in list.lines().filter(|l| !l.starts_with('#')).filter_map(|l| l.split_once(' ')) {
        // Names the reader needs escaped (`|`, `(`…) are not in the lists; `'pkg:name` is data.
        quoted.push_str(&format!(" '{}:{}", pkg.to_lowercase(), name.to_lowercase()));
    }
    quoted.push_str("))");
    let out = compile(&quoted);
    assert!(
        out.program.is_some(),
        "{:?}",
        out.diagnostics.iter().filter(|d| d.severity == Severity::Error).take(5).collect::<Vec<_>>()
    );
    for text in [
        "(cpl:top-level (cpl:par (print 1) (print 2)))",
        "(assert (cl:= (cl:car (cl:list 1 2)) 1))",
        "(print (cpl:with-failure-handling ((cpl:plan-failure (e) (declare (ignore e)) (cpl:return 1))) (cpl:fail \"x\")))",
        "(print (desig:desig-prop-value (desig:an object (type cup)) :type))",
        "(assert (eq 'cpl::par 'par))",
        "(assert (eq 'cl::car 'car))",
    ] {
        let out = compile(text);
        assert!(out.program.is_some(), "{text}: {:?}", out.diagnostics);
    }
}

/// `declare` begins a body (after a docstring where one is allowed) of the forms that take
/// declarations; anywhere else Lisp evaluates it as a call of the undefined function DECLARE
/// (SBCL refuses the file; the prelude reports `unknown-function`), so it is a compile error,
/// never silently ignored. `(proclaim (quote (special x)))` is `(proclaim '(special x))`.
#[test]
fn declarations_are_only_accepted_where_a_body_begins() {
    let accepted = [
        "(defun f (x) (declare (ignore x)) 1) (assert (= (f 2) 1))",
        "(defun f (x y) \"doc\" (declare (ignorable x)) (declare (ignore y)) 1) (assert (= (f 2 3) 1))",
        "(defun f (x) (declare (ignore x)) \"doc after decl\" 3) (assert (= (f 1) 3))",
        "(defun f () (declare) 1) (assert (= (f) 1))",
        "(defun f (x) (let ((y x)) (declare (ignorable y)) x)) (assert (= (f 2) 2))",
        "(let* ((x 1)) (declare (ignorable x)) (declare (optimize speed)) (assert (= x 1)))",
        "(defun f (l) (dotimes (i 2) (declare (ignore i))) (dolist (x l 7) (declare (ignorable x)))) (assert (= (f (list 1)) 7))",
        "(defun f () (multiple-value-bind (q r) (truncate 7 2) (declare (ignore r)) q)) (assert (= (f) 3))",
        "(defun f (x) (flet ((g (y) \"doc\" (declare (ignore y)) x)) (declare (inline g)) (g 1))) (assert (= (f 2) 2))",
        "(defun f (x) (labels ((g (y) (declare (ignore y)) x)) (declare (notinline g)) (g 2))) (assert (= (f 1) 1))",
        "(cpl:def-cram-function f (x) \"doc\" (declare (ignorable x)) 1) (assert (= (cpl:top-level (f 2)) 1))",
        "(cpl:top-level (assert (= (cpl:with-failure-handling ((cpl:plan-failure (e) (declare (ignore e)) (return 1))) (cpl:fail \"x\")) 1)))",
        "(defun f (x) (cl:declare (cl:ignore x)) 1) (assert (= (f 1) 1))",
        "(proclaim (quote (special zz))) (setq zz 3) (defun g () zz) (assert (= (let ((zz 4)) (g)) 4))",
    ];
    for text in accepted {
        let out = compile(text);
        assert!(out.program.is_some(), "{text}: {:?}", out.diagnostics);
        let r = engine::run(&out.program.unwrap(), engine::Options::default(), &CancelToken::new());
        assert_eq!(r.verdict, Verdict::Verified, "{text}");
    }
    let misplaced = [
        "(defun f (x) (progn (declare (ignore x)) 1)) (assert (= (f 1) 1))",
        "(defun f (x) (when x (declare (ignorable x)) 1)) (assert (= (f 1) 1))",
        "(defun f (x) (if x (declare (ignore x)) 2)) (f 1)",
        "(defun f (x) (let ((y 1)) y (declare (ignore x)))) (f 1)",
        "(defun f () (dolist (x (list 1 2)) (print x) (declare (ignore x)))) (f)",
        "(defun f (x) (cond (x (declare (ignore x)) 1))) (assert (= (f 1) 1))",
        "(defun f (x) (dolist (y (list 1)) \"s\" (declare (ignore y))) x) (f 1)",
        "(defun f (l) (loop for i from 1 to 2 do (declare (ignore i)))) (f nil)",
        "(defun f (x) 1 (declare (ignore x))) (f 1)",
        "(declare (ignore x))",
    ];
    let dir = std::env::temp_dir().join(format!("seecer-declare-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (i, text) in misplaced.iter().enumerate() {
        let out = compile(text);
        assert!(
            out.program.is_none()
                && out
                    .diagnostics
                    .iter()
                    .any(|d| d.severity == Severity::Error && d.message.contains("misplaced `declare`")),
            "{text}: {:?}",
            out.diagnostics
        );
        // SBCL does not run it either.
        let p = dir.join(format!("m{i}.lisp"));
        std::fs::write(&p, text).unwrap();
        let prelude = concat!(env!("CARGO_MANIFEST_DIR"), "/lisp/seecer-prelude.lisp");
        let sbcl = Command::new("sbcl").args(["--script", prelude, "enumerate"]).arg(&p).output().expect("SBCL");
        let said = String::from_utf8_lossy(&sbcl.stdout);
        assert!(said.contains("unknown-function"), "SBCL on {text}: {said}");
    }
}

/// `\:x` and `|:x|` are symbols of the plan's package whose names begin with a colon, not
/// keywords (SBCL: `(eq '\:x :x)` is false); seecer does not model them, so they are errors
/// rather than taken for `:x`.
#[test]
fn symbols_named_with_a_leading_colon_are_not_keywords() {
    for text in [
        "(assert (eq '\\:x :x))",
        "(assert (not (typep '|:| 'keyword)))",
        "(print (format nil \"~s\" '\\:x))",
        "(let ((|:v| 1)) (print |:v|))",
    ] {
        let out = compile(text);
        assert!(
            out.program.is_none() && out.diagnostics.iter().any(|d| d.message.contains("begins with a colon")),
            "{text}: {:?}",
            out.diagnostics
        );
    }
    let out = compile("(assert (eq ':x :x)) (assert (eq 'keyword::y :y)) (assert (not (eq '|:x| :x)))");
    assert!(out.program.is_none(), "the last one is such a symbol");
    let out = compile("(assert (eq ':x :x)) (assert (eq 'keyword::y :y))");
    assert!(out.program.is_some(), "{:?}", out.diagnostics);
}
