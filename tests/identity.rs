//! `eq` where seecer cannot know the answer: what the SBCL differential plans (`tests/cpl/580-…`)
//! cannot show, because SBCL has no `unsupported`. SBCL boxes integers outside the fixnum range
//! (bignums), so equal bignums are `eq` only if they are one object; seecer does not model
//! that, and must say `unsupported` instead of a guess. Each case also runs under SBCL, which
//! must disagree with at least one of seecer's guesses (`t` and `nil`), so the case really is
//! one where a guess could be wrong; `eql`, which compares integers by value, is decided.

mod common;

use common::sbcl::{enumerate, Run};
use seecer::cancel::CancelToken;
use seecer::engine::{self, sched::ParMode, Verdict, ViolationKind};

fn run(text: &str) -> engine::RunResult {
    let prog = common::plan::compile_text("identity", text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    engine::run(&prog, engine::Options::default().par(ParMode::One), &CancelToken::new())
}

/// The SBCL runs of `text`.
fn sbcl(text: &str) -> Vec<Run> {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!("seecer-identity-sbcl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(format!("p{}.lisp", NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)));
    std::fs::write(&p, text).unwrap();
    enumerate(&p.to_string_lossy(), &[])
}

/// `(eq A B)` with `A`, `B` possibly equal bignums (`setup` binds them): seecer is
/// `unsupported`, and SBCL's answer is not what a by-value `eq` would say on some run.
fn unsupported(setup: &str, form: &str) {
    let plan = format!("(let* ({setup})\n  (assert {form}))\n");
    let r = run(&plan);
    assert!(
        r.violations.iter().any(|v| v.kind == ViolationKind::Unsupported && v.message.contains("fixnum")),
        "{plan}: {:?}",
        r.violations
    );
    // By value the assertion holds on every run: SBCL must fail it on one.
    let runs = sbcl(&plan);
    assert!(runs.iter().any(|r| matches!(r, Run::Violation(..))), "{plan}: SBCL agrees with by-value eq: {runs:?}");
}

#[test]
fn eq_of_possibly_equal_bignums_is_unsupported() {
    let cases = [
        ("(a (expt 2 100)) (b (* (expt 2 50) (expt 2 50)))", "(eq a b)"),
        ("(x (sym-int 'x 100 101))", "(eq (expt 2 x) (expt 2 x))"),
        ("(x (sym-int 'x 0 1))", "(eq (- (expt 2 62) 1 (- x)) (+ (expt 2 62) x -1))"),
        ("(x (sym-int 'x 0 1))", "(eq (- -1 (expt 2 62) x) (- (+ (expt 2 62) x 1)))"),
        ("(x (sym-int 'x 100 100))", "(eql (catch (expt 2 x) (throw (expt 2 x) 5)) 5)"),
        ("(b (expt 10 30))", "(member (* b 1) (list 1 (* b 1)) :test #'eq)"),
        ("(b (expt 10 30))", "(eql (position (+ b 0) (list 1 (+ b 0)) :test #'eq) 1)"),
        ("(b (expt 10 30))", "(find (+ b 0) (list (+ b 0)) :test #'eq)"),
        ("(b (expt 10 30))", "(= (count (+ b 0) (list (+ b 0)) :test #'eq) 1)"),
        ("(b (expt 10 30))", "(null (remove (+ b 0) (list (+ b 0)) :test #'eq))"),
        ("(b (expt 10 30))", "(assoc (+ b 0) (list (list (+ b 0) 1)) :test #'eq)"),
    ];
    for (setup, form) in cases {
        unsupported(setup, form);
    }
}

#[test]
fn unbounded_integers_may_be_bignums() {
    // Unbounded syms may take any value, bignums too: `eq` is undecided (SBCL's oracle draws
    // small values only, so this cannot be a differential plan).
    let r = run("(let ((x (sym-int 'x)) (y (sym-int 'y))) (assert (or (eq x y) (/= x y))))");
    assert!(r.violations.iter().any(|v| v.kind == ViolationKind::Unsupported), "{:?}", r.violations);
    // Bounded to the fixnum range they are decided.
    let r = run("(let ((x (sym-int 'x (- (expt 2 62)) (- (expt 2 62) 1))) (y (sym-int 'y)))
           (assert (or (eq x y) (/= x y))))");
    assert_eq!(r.verdict, Verdict::Verified, "{:?}", r.violations);
}

#[test]
fn what_is_decided() {
    for c in [
        // eql compares integers by value, also bignums.
        "(assert (eql (expt 2 100) (* (expt 2 50) (expt 2 50))))",
        "(let ((x (sym-int 'x))) (assert (eql (* x 1) x)))",
        // One variable read twice is one object.
        "(let ((a (expt 2 100))) (assert (eq a a)))",
        "(let ((s \"abc\")) (assert (eql s s)) (assert (eq s s)))",
        // Bignums that differ are not eq.
        "(assert (not (eq (expt 2 100) (expt 2 101))))",
        // A bignum is no fixnum.
        "(assert (not (eq (expt 2 100) 5)))",
    ] {
        let r = run(c);
        assert_eq!(r.verdict, Verdict::Verified, "{c}: {:?}", r.violations);
        let runs = sbcl(c);
        assert!(runs.iter().all(|r| *r == Run::Ok), "{c}: SBCL: {runs:?}");
    }
}

#[test]
fn eq_of_ratios_and_double_floats_is_unsupported() {
    // SBCL (x86-64) boxes ratios and double floats but not single floats: (eq 1/2 1/2) and
    // (eq 1.5d0 1.5d0) depend on identity, (eq 1.5 1.5) is T (an immediate), (eq 1 1.0) NIL.
    for (c, decided) in [
        ("(assert (eq 1.5 1.5))", true),
        ("(assert (not (eq 1 1.0)))", true),
        ("(let ((x (sym-real 'x))) (assert (eq x x)))", true),
        ("(assert (not (eq 1/2 1/2)))", false),
        ("(assert (not (eq 1.5d0 1.5d0)))", false),
    ] {
        let r = run(c);
        if decided {
            assert_eq!(r.verdict, Verdict::Verified, "{c}: {:?}", r.violations);
        } else {
            assert!(r.violations.iter().any(|v| v.kind == ViolationKind::Unsupported), "{c}: {:?}", r.violations);
        }
    }
}
