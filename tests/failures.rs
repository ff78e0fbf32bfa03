//! CRAM failure handling beyond what the SBCL differential (`tests/cpl/500-…`–`509-…`) can
//! show: an unbounded retry ends at the engine's bounds as `unknown`, never a hang; an
//! unhandled failure is reported with the stack where it was signalled; compile errors.

use seecer::cancel::CancelToken;
use seecer::engine::{self, Incomplete, Verdict, ViolationKind};
use std::time::{Duration, Instant};

mod common;

fn compile(text: &str) -> Result<seecer::ipvl::Program, String> {
    common::plan::compile_text("failures", text)
}

#[test]
fn unbounded_retry_is_incomplete_not_a_hang() {
    let prog = compile(
        "(let ((n 0))
           (cpl:with-failure-handling ((cpl:plan-failure (e) (cpl:retry)))
             (incf n)
             (when (sym-bool 'slips) (cpl:fail \"slipped\"))
             n))",
    )
    .unwrap();
    let start = Instant::now();
    let r = engine::run(&prog, engine::Options::default().max_steps(20_000), &CancelToken::new());
    assert!(start.elapsed() < Duration::from_secs(20));
    assert_eq!(r.verdict, Verdict::Unknown);
    assert!(matches!(r.reason, Some(Incomplete::MaxSteps(_))), "{:?}", r.reason);
    assert!(r.violations.is_empty());
}

#[test]
fn unbounded_retry_through_recursion_hits_a_bound() {
    // The retry re-enters a function that recurses: either bound ends it.
    let prog = compile(
        "(defun again (k)
           (cpl:with-failure-handling ((cpl:plan-failure (e) (return (again (+ k 1)))))
             (cpl:fail \"no ~a\" k)))
         (again 0)",
    )
    .unwrap();
    let r = engine::run(&prog, engine::Options::default().max_steps(50_000), &CancelToken::new());
    assert_eq!(r.verdict, Verdict::Unknown);
    assert!(matches!(r.reason, Some(Incomplete::MaxSteps(_) | Incomplete::MaxDepth(_))), "{:?}", r.reason);
}

#[test]
fn unhandled_failure_has_the_signalling_stack() {
    let prog = compile(
        "(defun grasp (slips) (when slips (cpl:fail \"the ~a slipped\" 'cup)) :held)
         (defun fetch (slips) (grasp slips))
         (fetch (sym-bool 'slips))",
    )
    .unwrap();
    let r = engine::run(&prog, engine::Options::default(), &CancelToken::new());
    assert_eq!(r.verdict, Verdict::Violated);
    let v = &r.violations[0];
    assert_eq!(v.kind, ViolationKind::UnhandledFailure);
    assert_eq!(v.message, "unhandled failure SIMPLE-PLAN-FAILURE: the CUP slipped");
    assert_eq!(v.loc.line, 1, "reported at the `fail`");
    let names: Vec<&str> = v.stack.iter().map(|s| s.function.as_str()).collect();
    assert_eq!(names, ["grasp", "fetch", "<top>"], "{:?}", v.stack);
}

#[test]
fn handled_failures_leave_no_violation_and_no_throw_behind() {
    // After a handled failure, code after the handler runs normally (no throw in flight),
    // also when the handler is in a function that returns normally.
    let prog = compile(
        "(defun safe (b) (cpl:with-failure-handling ((cpl:plan-failure (e) (return :recovered)))
                           (when b (cpl:fail)) :fine))
         (defun caller (b) (list (safe b) (safe (not b))))
         (let ((b (sym-bool 'b)))
           (assert (equal (caller b) (if b '(:recovered :fine) '(:fine :recovered)))))",
    )
    .unwrap();
    let r = engine::run(&prog, engine::Options::default(), &CancelToken::new());
    assert_eq!(r.verdict, Verdict::Verified, "{:?}", r.violations);
}

#[test]
fn malformed_failure_forms_are_compile_errors() {
    for (plan, msg) in [
        ("(cpl:retry)", "`retry` outside `with-failure-handling`"),
        ("(cpl:do-retry tries 1)", "no retry counter named `tries`"),
        ("(cpl:fail 'nothing-defined)", "unknown condition type `nothing-defined`"),
        ("(cpl:with-failure-handling ((no-such-type (e) 1)) 2)", "unknown condition type `no-such-type`"),
        ("(cpl:with-failure-handling ((cpl:plan-failure () 1)) 2)", "a clause's lambda list is `(var)`"),
        ("(define-condition c (error) ()) (cpl:fail 'c)", "needs `cpl:plan-failure`"),
        (
            "(define-condition c (cpl:plan-failure) ((s :initarg :s))) (cpl:fail 'c :t 1)",
            "has no slot with `:initarg :t`",
        ),
        ("(let ((x \"f\")) (cpl:fail x))", "`fail` takes a literal control string or a quoted condition type"),
        ("(define-condition plan-failure (error) ())", "built-in condition type"),
    ] {
        let e = compile(plan).expect_err(plan);
        assert!(e.contains(msg), "{plan}: {e}");
    }
}

#[test]
fn an_outer_retry_counter_inside_an_inner_with_retry_counters_is_a_compile_error() {
    // CRAM's counters are a `macrolet` knowing only its own: an outer counter named inside an
    // inner `with-retry-counters` is NIL there (`do-retry` a type error in CRAM). Never verify.
    for use_ in ["(assert (eql (cpl:get-counter a) k))", "(cpl:do-retry a 1)", "(cpl:reset-counter a)"] {
        let plan = format!(
            "(let ((k (sym-int 'k 1 2)))
               (cpl:with-retry-counters ((a k)) (cpl:with-retry-counters ((b 1)) {use_})))"
        );
        let e = compile(&plan).expect_err(&plan);
        assert!(e.contains("belongs to an outer `with-retry-counters`"), "{plan}: {e}");
    }
    // Its own counters, and the outer one after the inner form ends, are fine.
    let prog = compile(
        "(cpl:with-retry-counters ((a 2))
           (cpl:with-retry-counters ((b 1)) (assert (eql (cpl:get-counter b) 1)))
           (assert (eql (cpl:get-counter a) 2)))",
    )
    .unwrap();
    let r = engine::run(&prog, engine::Options::default(), &CancelToken::new());
    assert_eq!(r.verdict, Verdict::Verified, "{:?}", r.violations);
}

#[test]
fn a_clause_for_a_failure_inside_an_unwind_protect_or_a_special_binding_is_unsupported() {
    // CRAM's clauses run at the signal, before unwinding (handler-bind): the cleanup runs
    // after the clause (CRAM logs (:cleanup :handler) with push) and the clause sees a special
    // bound between. seecer runs clauses after unwinding: `unsupported`, never "verified".
    let pre = "(defvar *log* nil) (defvar *mode* :global)";
    for body in [
        "(cpl:with-failure-handling ((cpl:plan-failure (e) (push :handler *log*) (return nil)))
           (unwind-protect (cpl:fail \"x\") (push :cleanup *log*)))
         (assert (equal *log* '(:handler :cleanup)))",
        "(defun f () (let ((*mode* :bound)) (cpl:fail \"x\")))
         (assert (eq (cpl:with-failure-handling ((cpl:plan-failure (e) (return *mode*))) (f)) :global))",
        "(cpl:with-failure-handling ((error (e) (return *mode*))) (let ((*mode* :bound)) (error \"x\")))",
    ] {
        let text = format!("{pre} {body}");
        let r = engine::run(&compile(&text).unwrap(), engine::Options::default(), &CancelToken::new());
        assert_ne!(r.verdict, Verdict::Verified, "{text}");
        assert!(r.violations.iter().any(|v| v.kind == ViolationKind::Unsupported), "{text}: {:?}", r.violations);
    }
    // Nothing between the signal and the clause (bindings around the form, ended before the
    // signal, or inside the clause): as CRAM.
    let text = format!(
        "{pre} (let ((*mode* :outer))
           (assert (eq (cpl:with-failure-handling
                           ((cpl:plan-failure (e) (unwind-protect (return *mode*) (push :c *log*))))
                         (let ((*mode* :inner)) (push *mode* *log*))
                         (unwind-protect (push :p *log*) (push :q *log*))
                         (cpl:fail \"x\"))
                       :outer)))
         (assert (equal *log* '(:c :q :p :inner)))"
    );
    let r = engine::run(&compile(&text).unwrap(), engine::Options::default(), &CancelToken::new());
    assert_eq!(r.verdict, Verdict::Verified, "{text}: {:?}", r.violations);
}

/// A failure every matching handler declines (a clause that falls through, an exhausted
/// `do-retry`, nested handlers both declining, a `try-in-order` passing a Lisp error on, a
/// failure re-raised from a `par` branch) is reported where it was signalled, with the stack
/// there, as a failure no handler takes — not at a handler.
#[test]
fn a_failure_every_handler_declines_is_reported_at_its_signal() {
    let pre = "(defun perform (x) x)
               (defun grasp (n) (perform n) (cpl:fail \"slipped ~a\" n))
               (defun oops (n) (error \"broke ~a\" n))
               ";
    // (body, kind, expected function names of the stack)
    let cases = [
        (
            "(defun fetch () (cpl:with-failure-handling ((cpl:plan-failure (e) (perform :declined))) (grasp 1)))
          (fetch)",
            ViolationKind::UnhandledFailure,
            vec!["grasp", "fetch", "<top>"],
        ),
        (
            "(defun fetch () (cpl:with-retry-counters ((tries 2))
                            (cpl:with-failure-handling ((cpl:plan-failure (e) (cpl:do-retry tries (cpl:retry))))
                              (grasp 2))))
          (fetch)",
            ViolationKind::UnhandledFailure,
            vec!["grasp", "fetch", "<top>"],
        ),
        (
            "(defun inner () (cpl:with-failure-handling ((cpl:simple-plan-failure (e) nil)) (grasp 3)))
          (defun outer () (cpl:with-failure-handling ((cpl:plan-failure (e) nil) (condition (e) nil)) (inner)))
          (outer)",
            ViolationKind::UnhandledFailure,
            vec!["grasp", "inner", "outer", "<top>"],
        ),
        (
            "(defun fetch () (cpl:with-failure-handling ((simple-error (e) nil)) (oops 4)))
          (fetch)",
            ViolationKind::Error,
            vec!["oops", "fetch", "<top>"],
        ),
        (
            "(defun fetch () (cpl:with-failure-handling ((error (e) nil)) (cpl:try-in-order (oops 5) 1)))
          (fetch)",
            ViolationKind::Error,
            vec!["oops", "fetch", "<top>"],
        ),
        (
            "(cpl:def-top-level-cram-function main ()
            (cpl:with-failure-handling ((cpl:plan-failure (e) nil))
              (cpl:par (perform :a) (grasp 6))))
          (main)",
            ViolationKind::UnhandledFailure,
            vec!["grasp", "branch", "main", "<top>"],
        ),
    ];
    for (body, kind, stack) in cases {
        let text = format!("{pre}{body}");
        let prog = compile(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
        let r = engine::run(&prog, engine::Options::default(), &CancelToken::new());
        assert_eq!(r.verdict, Verdict::Violated, "{text}");
        assert_eq!(r.violations.len(), 1, "{text}: {:?}", r.violations);
        let v = &r.violations[0];
        assert_eq!(v.kind, kind, "{text}: {v:?}");
        let at = if kind == ViolationKind::Error { (3, 32) } else { (2, 45) };
        assert_eq!((v.loc.line, v.loc.col), at, "{text}: reported at {}:{}, not at the signal", v.loc.line, v.loc.col);
        // (a branch's function is named `\u{1}branch`, which the report shows as `branch`)
        let names: Vec<&str> = v.stack.iter().map(|s| s.function.trim_start_matches('\u{1}')).collect();
        assert_eq!(names, stack, "{text}: {:?}", v.stack);
        assert_eq!(v.stack[0].loc, v.loc, "{text}");
    }
}
