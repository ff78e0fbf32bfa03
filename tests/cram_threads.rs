//! CRAM's branches are threads: what the sequential SBCL differential (`tests/cpl/`) cannot
//! show, checked against the real CRAM's behaviour (`/work/shared/tools/cram-oracle`,
//! `run-cpl`; the probes of the hunt2 report, `/work/hunt2/cram/h2-*.lisp`):
//! - a `throw` from a branch to a `catch` around the concurrent form is SBCL's control error
//!   "attempt to THROW to a tag that does not exist: OUT" (`OUTCOME: FAILURE
//!   CONDITION-TYPE: SB-INT:SIMPLE-CONTROL-ERROR`): the catch is in another thread;
//! - a task the form evaporates is unwound, and its pending `unwind-protect` cleanups run
//!   (`SHOW clean: T` for a `pursue`/`try-all` whose losing branch was inside one): seecer
//!   does not run them, so that is an `unsupported` violation, never "verified";
//! - a nested form's spawner is woken by the completion, and other threads may run before
//!   it goes on (a sibling's `perform` between a nested failure and the spawner's handler).
//!
//! Every `--par` mode must agree.

use seecer::cancel::CancelToken;
use seecer::engine::{self, sched::ParMode, Verdict, ViolationKind};

mod common;

const MODES: [ParMode; 5] = [ParMode::All, ParMode::Sleep, ParMode::Matching, ParMode::Unreduced, ParMode::One];

fn run(text: &str, mode: ParMode) -> engine::RunResult {
    let prog = common::plan::compile_text("cram-threads", text).unwrap_or_else(|e| panic!("{text}: {e}"));
    engine::run(&prog, engine::Options::default().par(mode), &CancelToken::new())
}

const PRE: &str = "(defun perform (x) x) (defun perform-free () 1) (defun thr (x) (throw 'out x)) (defvar *clean* nil)";

#[test]
fn a_throw_out_of_a_branch_is_an_uncaught_throw_error() {
    for form in ["par", "pursue", "try-all"] {
        for throw in
            ["(throw 'out :thrown)", "(thr :thrown)", "(let ((y 1)) (unwind-protect (thr y) (setq *clean* t)))"]
        {
            // The throwing branch runs first in textual order, so `--par one` meets it too.
            let text = format!(
                "{PRE} (top-level (let ((r (catch 'out ({form} (progn (perform :a) {throw}) (progn (perform :b) :b)))))
                   (assert (eq r :b) () \"not caught\")))"
            );
            for mode in MODES {
                let r = run(&text, mode);
                assert_eq!(r.verdict, Verdict::Violated, "{mode:?} {text}");
                assert!(
                    r.violations.iter().any(|v| v.kind == ViolationKind::Error
                        && v.message == "throw to tag OUT: no catch is waiting"),
                    "{mode:?} {text}: {:?}",
                    r.violations
                );
                assert!(
                    r.violations.iter().all(|v| v.kind == ViolationKind::Error),
                    "{mode:?} {text}: {:?}",
                    r.violations
                );
            }
        }
    }
}

#[test]
fn a_catch_inside_the_branch_still_takes_its_throw() {
    for form in ["par", "pursue", "try-all"] {
        for throw in ["(throw 'out :thrown)", "(thr :thrown)"] {
            let text = format!(
                "{PRE} (top-level (let ((r ({form} (catch 'out (perform :a) {throw}) (progn (perform :b) (perform :b) :b))))
                   (assert (member r '(:thrown :b)) () \"caught\")
                   (assert (or (eq r :thrown) (not (eq '{form} 'par))) () \"par returns its first\")))"
            );
            for mode in MODES {
                let r = run(&text, mode);
                assert_eq!(r.verdict, Verdict::Verified, "{mode:?} {text}: {:?}", r.violations);
            }
        }
    }
}

#[test]
fn a_handler_around_the_form_takes_the_control_error() {
    // As any Lisp error of a branch, CRAM hands it to the spawner, where a handler takes it.
    let text = format!(
        "{PRE} (top-level (let ((r (with-failure-handling ((error (e) (return :err)))
                       (catch 'out (par (progn (perform :a) (thr :thrown)) (progn (perform :b) :b))))))
           (assert (eq r :err) () \"handled\")))"
    );
    for mode in MODES {
        let r = run(&text, mode);
        assert_eq!(r.verdict, Verdict::Verified, "{mode:?}: {:?}", r.violations);
    }
    // A plan failure still leaves the branch for the spawner's handler.
    let text = format!(
        "{PRE} (top-level (let ((r (with-failure-handling ((plan-failure (e) (return :failed)))
                       (par (progn (perform :a) (fail \"x\")) (progn (perform :b) :b)))))
           (assert (eq r :failed) () \"handled\")))"
    );
    for mode in MODES {
        let r = run(&text, mode);
        assert_eq!(r.verdict, Verdict::Verified, "{mode:?}: {:?}", r.violations);
    }
}

fn unsupported(r: &engine::RunResult) -> bool {
    r.violations
        .iter()
        .any(|v| v.kind == ViolationKind::Unsupported && v.message.contains("inside an `unwind-protect`"))
}

#[test]
fn a_form_ending_while_a_dropped_branch_has_a_cleanup_pending_is_unsupported() {
    // `a` can end its form while `b` waits at a `perform` inside its `unwind-protect`
    // (CRAM: `clean` is T although `b` never finished); a nested form inside it, and a
    // `par` ended by a failure, too.
    let cases = [
        "(pursue (progn (perform :a) :a) (unwind-protect (progn (perform :b) (perform :b2) :b) (setf *clean* t)))",
        "(try-all (progn (perform :a) :a) (unwind-protect (progn (perform :b) (perform :b2) :b) (setf *clean* t)))",
        "(pursue (progn (perform :a) :a) (unwind-protect (par (perform :b) (perform :b2)) (setf *clean* t)))",
        "(pursue (progn (perform :a) :a) (par (perform :c) (unwind-protect (perform :b) (setf *clean* t))))",
        "(with-failure-handling ((plan-failure (e) (return nil)))
           (par (progn (perform :a) (fail \"x\")) (unwind-protect (progn (perform :b) (perform :b2)) (setf *clean* t))))",
    ];
    for c in cases {
        let text = format!("{PRE} (top-level {c}) (assert (not *clean*) () \"no cleanup\")");
        for mode in [ParMode::All, ParMode::Sleep, ParMode::Matching, ParMode::Unreduced] {
            let r = run(&text, mode);
            assert_eq!(r.verdict, Verdict::Violated, "{mode:?} {text}");
            assert!(unsupported(&r), "{mode:?} {text}: {:?}", r.violations);
        }
    }
}

#[test]
fn cleanups_that_ran_or_belong_to_the_spawner_are_no_problem() {
    let cases = [
        // `par` waits for every branch: nothing is dropped.
        ("(par (unwind-protect (perform :a) (setf *clean* t)) (unwind-protect (perform :b) (perform :b2)))", "*clean*"),
        // The cleanup ran before the last `perform`: nothing pending when `a` wins.
        ("(pursue (progn (perform :a) (perform :a2) :a) (progn (perform :b) (unwind-protect (perform-free) (setf *clean* t)) (perform :b2)))", "t"),
        // The spawner's own `unwind-protect` around the form: it resumes, its cleanup runs.
        ("(unwind-protect (pursue (perform :a) (perform :b)) (setf *clean* t))", "*clean*"),
        // Around a nested form in the winning branch.
        ("(par (unwind-protect (par (perform :a) (perform :a2)) (setf *clean* t)) (perform :b))", "*clean*"),
    ];
    for (c, post) in cases {
        let text = format!("{PRE} (top-level {c}) (assert {post} () \"post\")");
        for mode in MODES {
            let r = run(&text, mode);
            assert_eq!(r.verdict, Verdict::Verified, "{mode:?} {text}: {:?}", r.violations);
        }
    }
}

/// Checks that `body` (a plan leaving a log in `*log*`) reaches exactly the logs `want` in
/// every interleaving mode: one assertion per log that fails where it is reached, and one
/// that no other is.
fn reaches_exactly(body: &str, want: &[&str]) {
    let mut tail: String =
        want.iter().enumerate().map(|(i, w)| format!("(assert (not (equal *log* '{w})) () \"o{i}\") ")).collect();
    let member = want.iter().map(|w| format!("(equal *log* '{w})")).collect::<Vec<_>>().join(" ");
    tail.push_str(&format!("(assert (or {member}) () \"other\")"));
    let text = format!("{body} {tail}");
    for mode in [ParMode::All, ParMode::Sleep, ParMode::Matching, ParMode::Unreduced] {
        let r = run(&text, mode);
        let got: std::collections::BTreeSet<String> = r.violations.iter().map(|v| v.message.clone()).collect();
        let expected: std::collections::BTreeSet<String> = (0..want.len()).map(|i| format!("o{i}")).collect();
        assert_eq!(got, expected, "{mode:?} {text}: {:?}", r.violations);
    }
}

#[test]
fn a_throw_to_the_spawners_catch_is_taken_by_its_handler_when_it_resumes() {
    // A nested form's branch throws to a `catch` in its spawner: the uncaught-throw error
    // ends the nested form, and the spawner's handler takes it when the spawner runs again;
    // the sibling's `perform :c` may come between (the logs are those of hunt2's thread
    // oracle, `par-prelude.lisp` with HUNT2_JOIN_DECIDE=1, over every schedule).
    let plan = |inner: &str| {
        format!(
            "(defvar *log* nil) (defun perform (x) (push x *log*) x)
             (top-level
               (par (progn (with-failure-handling ((error (e) (push :err *log*) (return :e)))
                             (catch 'out ({inner} (progn (perform :a) (throw 'out :t)) (perform :b))))
                           (push :after *log*))
                    (perform :c)))"
        )
    };
    reaches_exactly(
        &plan("par"),
        &[
            "(:after :err :a :b :c)",
            "(:after :err :a :c :b)",
            "(:after :err :a :c)",
            "(:after :err :c :a :b)",
            "(:after :err :c :a)",
            "(:c :after :err :a :b)",
            "(:c :after :err :a)",
        ],
    );
    reaches_exactly(
        &plan("pursue"),
        &[
            "(:after :b :c)",
            "(:after :c :b)",
            "(:after :err :a :c)",
            "(:after :err :c :a)",
            "(:c :after :b)",
            "(:c :after :err :a)",
        ],
    );
}

#[test]
fn a_joined_value_sees_a_write_made_before_its_spawner_resumes() {
    // The nested form returns the list `*l*`; the sibling may change its car after the form
    // completed and before the spawner runs again: the value the join delivers is that list,
    // so it sees the change (and `(eq v *l*)` holds).
    let text = "(defvar *l* (list 1 2)) (defvar *done* nil) (defvar *late* nil) (defun perform (x) x)
        (top-level
          (par (let ((v (par (progn (perform :a) *l*) (progn (perform :b) (setf *done* t)))))
                 (assert (and (eq v *l*) (eql (car v) (car *l*))) () \"same cell\")
                 (assert (not (and *late* (eql (car v) 9))) () \"written late\"))
               (progn (perform :c) (setf *late* *done*) (setf (car *l*) 9))))";
    for mode in MODES {
        let r = run(text, mode);
        assert!(r.violations.iter().all(|v| v.message == "written late"), "{mode:?}: {:?}", r.violations);
        assert_eq!(r.verdict == Verdict::Violated, mode != ParMode::One, "{mode:?}");
    }
}

#[test]
fn a_sibling_may_run_before_the_spawners_handler_of_a_nested_failure() {
    // The real CRAM (run-cpl, 6 runs; `perform :c` waited until `:a` was logged, `:b` slept
    // 0.2 s) logged `(:AFTER :HANDLED :C :A)`: `:c` after the failing branch, before the
    // spawner's handler. The failing step (`perform :a`, then `fail`) is atomic, so that
    // order needs a decision between the nested form's end and its spawner's resumption.
    let text = "(defvar *log* nil) (defun perform (x) (push x *log*) x)
        (top-level
          (par (progn (with-failure-handling ((plan-failure (e) (push :handled *log*) (return nil)))
                        (par (progn (perform :a) (fail \"x\")) (perform :b)))
                      (push :after *log*))
               (perform :c)))
        (assert (not (equal *log* '(:after :handled :c :a))) () \"CRAM's order\")";
    for mode in MODES {
        let r = run(text, mode);
        assert_eq!(r.verdict == Verdict::Violated, mode != ParMode::One, "{mode:?}: {:?}", r.violations);
        assert!(r.violations.iter().all(|v| v.message == "CRAM's order"), "{mode:?}: {:?}", r.violations);
    }
}

// ----- `top-level` and CRAM functions: threads too -----
//
// The real CRAM (`run-cpl --no-wrap`; hunt3's probes `/work/hunt3/cram/c0NN.lisp` and this
// helper's) runs `top-level`'s body in the root task's thread ("[TOP-LEVEL]-5") and a
// `def-cram-function`'s as a replaceable-function task in its own ("[REPLACEABLE-FUNCTION-CF]-3").
// These plans are sequential: `--par` modes cannot differ, `run_one` uses the default.

/// Definitions for the cases below: `cf` throws, `tl` throws as a plan, `rd` reads a special.
const TPRE: &str = "(defun thr (x) (throw 'k x)) (defvar *s* :global) (defun rd () *s*)
  (def-cram-function cf () (throw 'k :thrown)) (def-top-level-cram-function tl () (throw 'k :thrown))
  (def-cram-function cfr () (rd)) (def-cram-function cfs () (setq *s* :set-in-cf))
  (def-cram-function cfb () (let ((*s* :bound)) (cfr)))
  (def-top-level-cram-function tlr () (rd))";

fn run_one(text: &str) -> engine::RunResult {
    run(&format!("{TPRE} {text}"), ParMode::All)
}

fn has(r: &engine::RunResult, kind: ViolationKind, msg: &str) -> bool {
    r.violations.iter().any(|v| v.kind == kind && v.message.contains(msg))
}

#[test]
fn a_throw_out_of_a_cram_thread_is_the_control_error() {
    // CRAM: c020 (top-level), c028 (def-top-level-cram-function), c047 (def-cram-function):
    // `SB-INT:SIMPLE-CONTROL-ERROR "attempt to THROW to a tag that does not exist: K"`.
    let cases = [
        "(catch 'k (top-level (throw 'k :thrown)) :normal)",
        "(catch 'k (top-level (thr :thrown)) :normal)",
        "(catch 'k (top-level (let ((y 1)) (unwind-protect (thr y) (setq *s* :clean)))) :normal)",
        "(catch 'k (tl) :normal)",
        "(top-level (catch 'k (cf) :normal))",
        // Through a nested plan: `tl`'s body is a thread of its own (CRAM rejects the nesting).
        "(top-level (catch 'k (tl) :normal))",
        "(defun run () (catch 'k (top-level (thr 1)))) (run)",
    ];
    for c in cases {
        let r = run_one(c);
        assert_eq!(r.verdict, Verdict::Violated, "{c}");
        assert!(has(&r, ViolationKind::Error, "throw to tag K: no catch is waiting"), "{c}: {:?}", r.violations);
        assert!(r.violations.iter().all(|v| v.kind == ViolationKind::Error), "{c}: {:?}", r.violations);
    }
    // Reported at the throw.
    let c = "(catch 'k (top-level (throw 'k :thrown)) :normal)";
    let r = run_one(c);
    let text = format!("{TPRE} {c}");
    let at = |v: &engine::Violation| text.get(v.loc.start as usize..v.loc.end as usize) == Some("(throw 'k :thrown)");
    assert!(r.violations.iter().any(at), "{c}: {:?}", r.violations);
}

#[test]
fn inside_a_cram_thread_its_own_catches_blocks_and_bindings_work() {
    // CRAM: `(top-level (catch 'k (throw 'k :in)))` :IN; `(block b (dolist … (return-from b x)))`
    // inside top-level 2; a `block nil`/`return` inside a def-cram-function (c049) fine; a
    // binding inside top-level's body seen by a defun :BOUND; a special parameter of a
    // def-cram-function seen by a defun in its body :PARAM; a failure inside top-level handled
    // around it :HANDLED (also c030, c031); a def-cram-function's failure handled around its
    // call (c051).
    let cases = [
        "(assert (eq (top-level (catch 'k (throw 'k :in))) :in))",
        "(assert (eq (top-level (catch 'k (thr :in))) :in))",
        "(def-cram-function cc () (catch 'k (thr :in))) (assert (eq (top-level (cc)) :in))",
        "(def-top-level-cram-function tc () (catch 'k (thr :in))) (assert (eq (tc) :in))",
        "(assert (eql (top-level (block b (dolist (x (list 1 2)) (when (= x 2) (return-from b x))))) 2))",
        "(def-cram-function bl (xs) (dolist (x xs) (when (> x 1) (return x)))) (assert (eql (top-level (bl (list 1 2 3))) 2))",
        "(def-cram-function bb (x) (block b (when (> x 1) (return-from b :early)) :late)) (assert (equal (top-level (list (bb 5) (bb 0))) '(:early :late)))",
        "(assert (eq (top-level (let ((*s* :bound)) (rd))) :bound))",
        "(def-cram-function cp (*s*) (rd)) (assert (eq (top-level (cp :param)) :param))",
        "(assert (eq (top-level (cfb)) :global) () \"cfb binds, but the call is inside the binding\")",
        "(assert (eq (with-failure-handling ((plan-failure (e) (return :handled))) (top-level (fail \"x\"))) :handled))",
        "(def-cram-function cff () (fail \"x\")) (assert (eq (top-level (with-failure-handling ((plan-failure (e) (return :handled))) (cff))) :handled))",
        "(assert (eq (top-level (tlr)) :global))",
        "(def-cram-function c4 () (block x (flet ((g () (return-from x 1))) (g)))) (assert (eql (top-level (c4)) 1))",
        "(assert (eql (top-level (block x (flet ((g () (return-from x 1))) (g)))) 1))",
        "(top-level (cfs)) (assert (eq *s* :set-in-cf))",
    ];
    for c in cases {
        let r = run_one(c);
        // `cfb` binds `*s*` around a call of `cfr`: unsupported, checked below.
        if c.contains("(cfb)") {
            assert!(has(&r, ViolationKind::Unsupported, "a call of `cfr` inside a binding"), "{c}: {:?}", r.violations);
            continue;
        }
        assert_eq!(r.verdict, Verdict::Verified, "{c}: {:?}", r.violations);
    }
}

#[test]
fn a_return_out_of_a_cram_thread_is_an_error() {
    // CRAM (c021, c037, c041, c045): the thread's "Attempt to RETURN-FROM a block or GO to a
    // tag that no longer exists", then a SIMPLE-ERROR in the caller, `OUTCOME: FAILURE`.
    let cases = [
        ("(defun f () (top-level (return-from f :left)) :normal) (f)", "`return-from f` leaves a CRAM thread"),
        ("(block nil (top-level (return :out)) :normal)", "`return` leaves a CRAM thread"),
        ("(dolist (x (list 1 2)) (top-level (when (= x 1) (return :out))))", "`return` leaves a CRAM thread"),
        ("(block b (top-level (top-level (return-from b 1))))", "`return-from b` leaves a CRAM thread"),
        // From a local function: a throw to the block's tag, which the thread does not see.
        ("(block b (top-level (flet ((g () (return-from b 1))) (g))))", "no catch is waiting"),
        ("(def-cram-function c3 () (flet ((g () (return-from c3 1))) (g)) 2) (top-level (c3))", "no catch is waiting"),
        (
            "(def-top-level-cram-function t2 (x) (when (> x 1) (return-from t2 :early)) :late) (list (t2 0) (t2 5))",
            "`return-from t2` leaves a CRAM thread",
        ),
        (
            "(def-cram-function c2 (x) (when (> x 1) (return-from c2 :early)) :late) (top-level (list (c2 0) (c2 5)))",
            "`return-from c2` leaves a CRAM thread",
        ),
    ];
    for (c, msg) in cases {
        let r = run_one(c);
        assert_eq!(r.verdict, Verdict::Violated, "{c}");
        assert!(has(&r, ViolationKind::Error, msg), "{c}: {:?}", r.violations);
        assert!(r.violations.iter().all(|v| v.kind == ViolationKind::Error), "{c}: {:?}", r.violations);
    }
    // Not reached: no error (c2 returns early only for x > 1).
    let r = run_one(
        "(def-cram-function c2 (x) (when (> x 1) (return-from c2 :early)) :late) (assert (eq (top-level (c2 0)) :late))",
    );
    assert_eq!(r.verdict, Verdict::Verified, "{:?}", r.violations);
}

#[test]
fn a_handler_around_a_cram_thread_takes_its_errors() {
    // CRAM: a `with-failure-handling` `error` clause around the `top-level` took the
    // return-from's error (:ERR), and one around `(catch 'k (cf))` the throw's (:ERR).
    let cases = [
        "(defun f () (with-failure-handling ((error (e) (return :err))) (top-level (return-from f :left)))) (assert (eq (f) :err))",
        "(assert (eq (top-level (with-failure-handling ((error (e) (return :err))) (catch 'k (cf)))) :err))",
        "(assert (eq (with-failure-handling ((error (e) (return :err))) (catch 'k (top-level (thr 1)))) :err))",
    ];
    for c in cases {
        let r = run_one(c);
        assert_eq!(r.verdict, Verdict::Verified, "{c}: {:?}", r.violations);
    }
}

#[test]
fn a_special_bound_around_a_cram_thread_is_unsupported() {
    // CRAM: c022, c026 (`SHOW r: :GLOBAL` for a binding around top-level, also through a
    // function), c027 (def-top-level-cram-function), c029 (`setq` inside top-level sets the
    // global: 5 after the binding), c046 (def-cram-function: :GLOBAL), c048 (its `setq`
    // sets the global), and a def-cram-function binding around another's call (:GLOBAL).
    let cases = [
        ("(let ((*s* :bound)) (top-level (rd)))", "`top-level` inside a binding"),
        ("(defun run () (top-level (rd))) (let ((*s* :bound)) (run))", "`top-level` inside a binding"),
        ("(let ((*s* :bound)) (tlr))", "a call of `tlr` inside a binding"),
        ("(let ((*s* 1)) (top-level (setq *s* 5)))", "`top-level` inside a binding"),
        ("(top-level (let ((*s* :bound)) (cfr)))", "a call of `cfr` inside a binding"),
        ("(top-level (let ((*s* :bound)) (cfs) *s*))", "a call of `cfs` inside a binding"),
        ("(top-level (cfb))", "a call of `cfr` inside a binding"),
        ("(top-level (let ((*s* :bound)) (tlr)))", "a call of `tlr` inside a binding"),
    ];
    for (c, msg) in cases {
        let r = run_one(c);
        assert_eq!(r.verdict, Verdict::Violated, "{c}");
        assert!(has(&r, ViolationKind::Unsupported, msg), "{c}: {:?}", r.violations);
    }
}

#[test]
fn a_def_cram_function_outside_a_plan_is_a_type_error() {
    // CRAM: `TYPE-ERROR "The value NIL is not of type CRAM-LANGUAGE-IMPLEMENTATION:TASK-TREE-NODE"`.
    for c in ["(cfr)", "(defun via () (cfr)) (via)"] {
        let r = run_one(c);
        assert_eq!(r.verdict, Verdict::Violated, "{c}");
        assert!(has(&r, ViolationKind::TypeError, "is called while no plan runs"), "{c}: {:?}", r.violations);
    }
    // Inside a plan, through a defun, fine; recursion too.
    let r = run_one(
        "(def-cram-function fact (n) (if (<= n 1) 1 (* n (fact (- n 1))))) (defun via () (fact 5)) (assert (= (top-level (via)) 120))",
    );
    assert_eq!(r.verdict, Verdict::Verified, "{:?}", r.violations);
}
