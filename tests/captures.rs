//! What lifted local functions capture (`src/compile/lower/captures.rs`): exactly the
//! bindings they use, directly or through the local functions they call, shadowed ones
//! included, and a call of a local function with the wrong number of arguments still fails
//! at run time. (Parameters are compared with each other, not with IPVL names, which
//! `compile::names` chooses.) The values are checked against SBCL by `tests/cpl/700-…`–`706-…`.

use seecer::cancel::CancelToken;
use seecer::compile::{Compiler, FileSet, Options};
use seecer::engine::{self, Verdict, ViolationKind};
use seecer::ipvl::Program;

fn program(text: &str) -> Program {
    let mut fs = FileSet::new();
    fs.insert("plan.lisp", text);
    let out = Compiler::new().compile(&fs, "plan.lisp", &Options::default());
    out.program.unwrap_or_else(|| panic!("{:?}", out.diagnostics))
}

/// The IPVL parameters of the function the plan calls `lisp`, by their names.
fn params(p: &Program, lisp: &str) -> Vec<String> {
    let f = p.functions.iter().find(|f| f.display.as_deref() == Some(lisp)).unwrap_or_else(|| panic!("no {lisp}"));
    f.params.iter().map(|n| p.names[n.0 as usize].to_string()).collect()
}

fn verdict(p: &Program) -> engine::RunResult {
    engine::run(p, engine::Options::default(), &CancelToken::new())
}

#[test]
fn a_local_function_captures_only_what_it_uses() {
    // hunt3 f08g: h6 uses its parameter only; h9 captures h7's `b`, not run's.
    let p = program(
        "(defun run (b) (flet ((h6 (x) x)) (flet ((h7 (b) (flet ((h9 () (h6 b))) (h9)))) (h7 5))))
         (assert (eql (run 1) 5))",
    );
    assert_eq!(params(&p, "h6").len(), 1);
    assert_eq!(params(&p, "h7").len(), 1);
    assert_eq!(params(&p, "h9"), params(&p, "h7"));
    assert_eq!(verdict(&p).verdict, Verdict::Verified);
}

#[test]
fn a_caller_passes_on_a_binding_it_shadows() {
    // hunt3 f08a: h8 does not use its own `v` but must pass the outer one to h5.
    let p = program(
        "(defun f0 () (let ((v 1)) (labels ((h5 () v)) (let ((v 2)) (flet ((h8 () (h5))) (list (h8) v))))))
         (assert (equal (f0) (list 1 2)))",
    );
    assert_eq!(params(&p, "h5").len(), 1);
    assert_eq!(params(&p, "h8"), params(&p, "h5"));
    assert_eq!(verdict(&p).verdict, Verdict::Verified);
    // Both bindings, in the definition's order, when the caller uses its own too; through
    // an intermediate function that uses neither.
    let p = program(
        "(defun f0 () (let ((v 1)) (flet ((h5 () v)) (let ((v 2))
           (flet ((h8 () (list v (h5)))) (flet ((mid () (h8))) (mid)))))))
         (assert (equal (f0) (list 2 1)))",
    );
    let (h5, h8) = (params(&p, "h5"), params(&p, "h8"));
    assert!(h8.len() == 2 && h8[0] == h5[0] && h8[1] != h5[0], "{h8:?}");
    assert_eq!(params(&p, "mid"), h8);
    assert_eq!(verdict(&p).verdict, Verdict::Verified);
}

#[test]
fn labels_recursion_captures_what_any_of_them_needs() {
    let p = program(
        "(defun f (n k) (labels ((ev (m) (if (= m 0) k (od (- m 1)))) (od (m) (if (= m 0) n (ev (- m 1)))))
           (ev 3)))
         (assert (eql (f 7 8) 7))",
    );
    let (ev, od) = (params(&p, "ev"), params(&p, "od"));
    assert!(ev.len() == 3 && ev[1..] == od[1..] && ev[0] != od[0], "{ev:?} {od:?}");
    assert_eq!(verdict(&p).verdict, Verdict::Verified);
}

#[test]
fn a_wrong_number_of_arguments_to_a_capturing_local_function_is_an_arity_violation() {
    for call in ["(h 1 2)", "(h)", "(funcall #'h 1 2)"] {
        let p = program(&format!("(defun f (k) (flet ((h (x) (+ x k))) {call})) (f 1)"));
        let r = verdict(&p);
        assert_eq!(r.verdict, Verdict::Violated, "{call}");
        assert!(r.violations.iter().all(|v| v.kind == ViolationKind::Arity), "{call}: {:?}", r.violations);
    }
}
