//! Cons-cell identity (`engine::cells`): what the SBCL differential plans (`tests/cpl/52x-…`)
//! cannot show, because SBCL has no `unsupported`: writes to literals and circular writes are
//! refused, literal identity is not guessed, and the interleaving reduction tells states
//! apart by their aliasing, not only by their values.

mod common;

use seecer::cancel::CancelToken;
use seecer::engine::{self, sched::ParMode, Verdict, ViolationKind};

fn run(text: &str, mode: ParMode) -> engine::RunResult {
    let prog = common::plan::compile_text("aliasing", text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    engine::run(&prog, engine::Options::default().par(mode), &CancelToken::new())
}

/// The one violation of `text`: its kind and message.
fn only_violation(text: &str) -> (ViolationKind, String) {
    let r = run(text, ParMode::One);
    assert_eq!(r.violations.len(), 1, "{text}\n{:?}", r.violations);
    (r.violations[0].kind, r.violations[0].message.clone())
}

#[test]
fn writing_a_literal_is_unsupported() {
    let cases = [
        "(defun f () '(1 2)) (let ((x (f))) (setf (car x) 5))",
        "(let ((x '(1 (2 3)))) (setf (car (second x)) 5))",
        "(let ((x '(1 2 3))) (incf (nth 2 x)))",
        "(let ((x '((a) b))) (push 1 (first x)))",
        // SBCL's backquote makes constant parts literals: the tail after the last unquote
        "(let* ((k (sym-int 'k 0 1)) (x `(,k 3 4))) (setf (second x) 0))",
        // and a constant element.
        "(let* ((k (sym-int 'k 0 1)) (x `((1 2) ,k))) (setf (car (car x)) 0))",
        "(let ((x `(a b))) (setf (car x) 0))",
    ];
    for c in cases {
        let (kind, msg) = only_violation(c);
        assert_eq!(kind, ViolationKind::Unsupported, "{c}: {msg}");
        assert!(msg.contains("quoted literal"), "{c}: {msg}");
    }
}

#[test]
fn fresh_parts_of_a_backquote_and_copies_of_literals_can_be_written() {
    let cases = [
        "(let* ((k (sym-int 'k 0 1)) (x `(,k 3 4))) (setf (car x) 0) (assert (equal x '(0 3 4))))",
        "(let* ((k (sym-int 'k 0 1)) (x `(a ,k b))) (setf (second x) 0) (assert (equal x '(a 0 b))))",
        "(let* ((y (list 1 2)) (x `(a ,@y))) (setf (second x) 0) (assert (equal y '(0 2))))",
        "(let* ((y (list 1 2)) (x `(,@y b))) (setf (car x) 0) (assert (equal y '(1 2))))",
        "(let ((x (append '(1 2) nil))) (setf (car x) 0) (assert (equal x '(0 2))))",
        "(let ((x (reverse '(1 2)))) (setf (car x) 0) (assert (equal x '(0 1))))",
        "(let ((x (cons 0 '(1 2)))) (setf (car x) 5) (assert (equal x '(5 1 2))))",
    ];
    for c in cases {
        let r = run(c, ParMode::One);
        assert_eq!(r.verdict, Verdict::Verified, "{c}: {:?}", r.violations);
    }
}

#[test]
fn a_list_cannot_be_made_to_contain_itself() {
    for c in [
        "(let ((x (list 1 2))) (setf (car x) x))",
        "(let* ((x (list 1 (list 2))) (y (second x))) (setf (car y) x))",
        "(let* ((x (list 1 2 3))) (setf (car x) (cdr x)) (setf (second x) x))",
    ] {
        let (kind, msg) = only_violation(c);
        assert_eq!(kind, ViolationKind::Unsupported, "{c}: {msg}");
        assert!(msg.contains("contain itself"), "{c}: {msg}");
    }
    // A tail into an earlier cell is no cycle.
    let r = run("(let ((x (list 1 2 3))) (setf (car x) (cdr x)) (assert (equal x '((2 3) 2 3))))", ParMode::One);
    assert_eq!(r.verdict, Verdict::Verified, "{:?}", r.violations);
}

#[test]
fn identity_of_literals_is_not_guessed() {
    // `(eq (f) (f))` is true in SBCL (one literal), `(eq '(1) '(1))` false: seecer cannot
    // tell, so equal contents are `unsupported`; different contents or a fresh list decide.
    let (kind, msg) = only_violation("(defun f () '(1 2)) (assert (eq (f) (f)))");
    assert_eq!(kind, ViolationKind::Unsupported, "{msg}");
    assert!(msg.contains("literal"), "{msg}");
    for c in [
        "(assert (not (eq '(1 2) '(1 3))))",
        "(assert (not (eq '(1 2) (list 1 2))))",
        "(let ((x '(1 2))) (assert (eq x x)) (assert (eq (cdr x) (cdr x))))",
    ] {
        let r = run(c, ParMode::One);
        assert_eq!(r.verdict, Verdict::Verified, "{c}: {:?}", r.violations);
    }
}

/// Two orders of the branches reach states with equal values but different aliasing (`*y*`
/// is `*x*` itself, or an equal copy) before the third branch's step: the reduction must
/// not take one for the other, since the write after the `par` tells them apart.
#[test]
fn the_interleaving_reduction_keeps_states_that_alias_differently() {
    let plan = r#"
(defvar *x* (list 1 2))
(defvar *y* nil)
(defun perform (a) a)
(cpl:top-level
  (cpl:par
    (progn (perform :a) (setq *y* *x*))
    (progn (perform :b) (setq *y* (list 1 2)))
    (progn (perform :c1) (perform :c2) (perform :c3))))
(setf (car *x*) 5)
(assert (= (car *y*) 1) () "y is a copy")
"#;
    for mode in [ParMode::All, ParMode::Unreduced] {
        let r = run(plan, mode);
        assert_eq!(r.verdict, Verdict::Violated, "{mode:?}");
        assert!(r.violations.iter().any(|v| v.message == "y is a copy"), "{mode:?}: {:?}", r.violations);
    }
    // Equal aliasing is still matched: the reduction prunes.
    let r = run(plan, ParMode::All);
    assert!(r.stats.interleavings_pruned > 0, "nothing pruned");
}

#[test]
fn a_throw_to_an_equal_but_other_list_is_uncaught() {
    // SBCL: a control-error (two conses are two tags), seecer's uncaught-throw `error`.
    let (kind, msg) = only_violation("(catch (list 1) (throw (list 1) 2))");
    assert_eq!(kind, ViolationKind::Error, "{msg}");
    assert!(msg.contains("no catch"), "{msg}");
}
