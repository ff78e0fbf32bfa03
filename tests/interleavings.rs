//! `par`, `pursue` and `try-all` under `--par all`: the paths explored are exactly the
//! interleavings of the branches' plan-interface steps (each `perform` atomic, the code up
//! to the next one with it), counted against a brute-force enumeration of all schedules;
//! every order of `perform`s a schedule allows is reached and no other; "first to finish"
//! ranges over every branch; failures stop `par`/`pursue`; `--par one` is textual order.

use seecer::cancel::CancelToken;
use seecer::engine::{self, sched::ParMode, Verdict};
use std::collections::BTreeSet;

mod common;

fn compile(text: &str) -> seecer::ipvl::Program {
    common::plan::compile_text("interleavings", text).unwrap_or_else(|e| panic!("{text}: {e}"))
}

/// One worker: with sleep sets the path count may depend on how workers interleave (a sleeping
/// task whose step runs in another worker counts as conflicting); the counts below must not.
fn run(text: &str, mode: ParMode) -> engine::RunResult {
    engine::run(&compile(text), engine::Options::default().par(mode).jobs(1), &CancelToken::new())
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Par,
    Pursue,
    TryAll,
}

/// A branch: how many `perform`s it makes, and whether it then fails.
#[derive(Clone, Copy)]
struct Branch {
    performs: usize,
    fails: bool,
}

/// Brute force: every schedule of the branches' steps (a branch with `p` performs has `p + 1`
/// steps: before the first, and each perform with what follows), until the form is done.
/// Returns the number of schedules and the set of `perform` orders (branch numbers).
fn schedules(kind: Kind, bs: &[Branch]) -> (u64, BTreeSet<Vec<usize>>) {
    fn go(
        kind: Kind,
        bs: &[Branch],
        done: &mut Vec<usize>,
        log: &mut Vec<usize>,
        out: &mut (u64, BTreeSet<Vec<usize>>),
    ) {
        let finished = |i: usize, d: &Vec<usize>| d[i] == bs[i].performs + 1;
        // Is the form complete?
        let all = (0..bs.len()).all(|i| finished(i, done));
        let any_fail = (0..bs.len()).any(|i| finished(i, done) && bs[i].fails);
        let any_ok = (0..bs.len()).any(|i| finished(i, done) && !bs[i].fails);
        let complete = match kind {
            Kind::Par => all || any_fail,
            Kind::Pursue => any_ok || any_fail,
            Kind::TryAll => any_ok || all,
        };
        if complete {
            out.0 += 1;
            out.1.insert(log.clone());
            return;
        }
        for i in 0..bs.len() {
            if finished(i, done) {
                continue;
            }
            // Step `done[i]` of branch i: step 0 reaches the first perform; step k ≥ 1 is
            // perform k.
            let performs = usize::from(done[i] >= 1);
            if performs == 1 {
                log.push(i);
            }
            done[i] += 1;
            go(kind, bs, done, log, out);
            done[i] -= 1;
            if performs == 1 {
                log.pop();
            }
        }
    }
    let mut out = (0, BTreeSet::new());
    go(kind, bs, &mut vec![0; bs.len()], &mut Vec::new(), &mut out);
    out
}

fn plan(kind: Kind, bs: &[Branch], tail: &str) -> String {
    let form = match kind {
        Kind::Par => "cpl:par",
        Kind::Pursue => "cpl:pursue",
        Kind::TryAll => "cpl:try-all",
    };
    let mut branches = String::new();
    for (i, b) in bs.iter().enumerate() {
        branches.push_str("(progn");
        for _ in 0..b.performs {
            branches.push_str(&format!(" (perform {i})"));
        }
        if b.fails {
            branches.push_str(" (cpl:fail \"branch failed\")");
        }
        branches.push_str(&format!(" :b{i}) "));
    }
    let wrap = if bs.iter().any(|b| b.fails) {
        format!("(cpl:with-failure-handling ((cpl:plan-failure (e) (return :failed))) ({form} {branches}))")
    } else {
        format!("({form} {branches})")
    };
    format!(
        "(defvar *log* nil)
         (defun perform (x) (push x *log*) x)
         (let ((v (cpl:top-level {wrap})))
           {tail})"
    )
}

fn cases() -> Vec<(Kind, Vec<Branch>)> {
    let b = |performs, fails| Branch { performs, fails };
    vec![
        (Kind::Par, vec![b(1, false), b(1, false)]),
        (Kind::Par, vec![b(2, false), b(1, false)]),
        (Kind::Par, vec![b(2, false), b(2, false)]),
        (Kind::Par, vec![b(1, false), b(0, false), b(2, false)]),
        (Kind::Par, vec![b(1, false), b(1, true)]),
        (Kind::Par, vec![b(2, true), b(1, false), b(1, false)]),
        (Kind::Pursue, vec![b(2, false), b(1, false)]),
        (Kind::Pursue, vec![b(1, false), b(1, false), b(1, false)]),
        (Kind::Pursue, vec![b(1, true), b(2, false)]),
        (Kind::TryAll, vec![b(1, true), b(1, false)]),
        (Kind::TryAll, vec![b(1, true), b(2, true)]),
        (Kind::TryAll, vec![b(2, false), b(1, false), b(0, true)]),
    ]
}

#[test]
fn paths_are_exactly_the_schedules() {
    for (kind, bs) in cases() {
        let (n, _) = schedules(kind, &bs);
        let p = plan(kind, &bs, "v");
        let r = run(&p, ParMode::Unreduced);
        assert_eq!(r.verdict, Verdict::Verified, "{p}");
        assert_eq!(r.paths, n, "{p}: {} paths, {n} schedules", r.paths);
        // The reduction explores at most as many (equal states are merged).
        let reduced = run(&p, ParMode::All);
        assert_eq!(reduced.verdict, Verdict::Verified, "{p}");
        assert!(reduced.paths >= 1 && reduced.paths <= n, "{p}");
        // Textual order is one schedule.
        let one = run(&p, ParMode::One);
        assert_eq!(one.paths, 1, "{p}");
    }
}

#[test]
fn every_possible_perform_order_is_reached_and_no_other() {
    for (kind, bs) in cases() {
        let (_, orders) = schedules(kind, &bs);
        let quoted: Vec<String> = orders
            .iter()
            .map(|o| format!("'({})", o.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")))
            .collect();
        // No other order happens.
        let any = format!(
            "(assert (or {}))",
            quoted.iter().map(|q| format!("(equal (reverse *log*) {q})")).collect::<Vec<_>>().join(" ")
        );
        let p = plan(kind, &bs, &any);
        assert_eq!(run(&p, ParMode::All).verdict, Verdict::Verified, "{p}");
        // Each of them does.
        for q in &quoted {
            let p = plan(kind, &bs, &format!("(assert (not (equal (reverse *log*) {q})))"));
            assert_eq!(run(&p, ParMode::All).verdict, Verdict::Violated, "{p}");
        }
    }
}

/// Under the reduction (`--par all`) every order is still reached (the test above runs with
/// it); branches on disjoint state are not interleaved: fewer paths, same verdicts.
#[test]
fn independent_branches_are_not_interleaved() {
    let p = |tail: &str| {
        format!(
            "(defvar *a* 0) (defvar *b* 0)
             (defun perform (x) (if (= x 0) (incf *a*) (incf *b*)))
             (cpl:top-level (cpl:par (progn (perform 0) (perform 0) (perform 0)) (progn (perform 1) (perform 1) (perform 1))))
             {tail}"
        )
    };
    let ok = p("(assert (and (= *a* 3) (= *b* 3)))");
    let full = run(&ok, ParMode::Unreduced);
    let reduced = run(&ok, ParMode::All);
    assert_eq!(full.paths, 70, "C(8, 4) schedules of 4 steps each");
    assert_eq!((full.verdict, reduced.verdict), (Verdict::Verified, Verdict::Verified));
    assert!(reduced.paths * 4 < full.paths, "{} vs {}", reduced.paths, full.paths);
    // Dependent branches (a shared log) keep one path per distinct order at least.
    let bad = p("(assert (< *a* 3))");
    assert_eq!(run(&bad, ParMode::All).verdict, Verdict::Violated);
}

#[test]
fn values_range_over_the_schedules() {
    let b = |performs, fails| Branch { performs, fails };
    // par: the first branch's value, whatever the order.
    let p = plan(Kind::Par, &[b(1, false), b(2, false)], "(assert (eq v :b0))");
    assert_eq!(run(&p, ParMode::All).verdict, Verdict::Verified);
    // pursue: each branch can finish first.
    for i in 0..3 {
        let p = plan(Kind::Pursue, &[b(1, false), b(2, false), b(1, false)], &format!("(assert (not (eq v :b{i})))"));
        assert_eq!(run(&p, ParMode::All).verdict, Verdict::Violated, "{p}");
    }
    // pursue whose first finisher fails: the failure propagates (caught around it).
    let p = plan(Kind::Pursue, &[b(1, true), b(2, false)], "(assert (not (eq v :failed)))");
    assert_eq!(run(&p, ParMode::All).verdict, Verdict::Violated, "{p}");
    // try-all: the first success; all failing is a failure.
    let p = plan(Kind::TryAll, &[b(1, true), b(1, false), b(1, false)], "(assert (member v '(:b1 :b2)))");
    assert_eq!(run(&p, ParMode::All).verdict, Verdict::Verified, "{p}");
    let p = plan(Kind::TryAll, &[b(1, false), b(1, false)], "(assert (not (eq v :b1)))");
    assert_eq!(run(&p, ParMode::All).verdict, Verdict::Violated, "{p}");
    let p = plan(Kind::TryAll, &[b(1, true), b(0, true)], "(assert (eq v :failed))");
    assert_eq!(run(&p, ParMode::All).verdict, Verdict::Verified, "{p}");
    // par: a failing branch stops the others: some schedule has the other not finished.
    let p = plan(Kind::Par, &[b(0, true), b(2, false)], "(assert (= (length *log*) 2))");
    assert_eq!(run(&p, ParMode::All).verdict, Verdict::Violated, "{p}");
}

#[test]
fn an_interleaving_bug_is_found_only_under_all() {
    // The tester's cpl03: passing the door may run before opening it.
    let p = "(defparameter *door* :closed)
             (defun perform (a) (if (eq a :open) (setq *door* :open) (assert (eq *door* :open) () \"door closed\")))
             (cpl:top-level (cpl:par (perform :open) (perform :pass)))";
    assert_eq!(run(p, ParMode::All).verdict, Verdict::Violated);
    assert_eq!(run(p, ParMode::One).verdict, Verdict::Verified);
}

#[test]
fn failures_and_syms_inside_branches() {
    // A sym in a branch forks inside a task; an unhandled failure in a branch is reported.
    let p = "(defvar *n* 0)
             (defun perform (x) (incf *n* x))
             (cpl:top-level (cpl:par (when (sym-bool 'slip) (cpl:fail \"slipped\")) (perform 1)))";
    let r = run(p, ParMode::All);
    assert_eq!(r.verdict, Verdict::Violated);
    assert_eq!(r.violations[0].kind.as_str(), "unhandled-failure");
    // Nested concurrent forms run (their branches interleave with the outer ones).
    let p = "(defun perform (x) x) (cpl:top-level (assert (eql (cpl:par (cpl:par (perform 1) (perform 2)) (perform 3)) 1)))";
    let r = run(p, ParMode::All);
    assert_eq!(r.verdict, Verdict::Verified, "{:?}", r.violations);
}

#[test]
fn the_reduction_never_merges_states_with_different_path_conditions() {
    // Two schedules reach the same positions and globals (`*g*` = 1, both branches at their
    // last perform) with different path conditions: a1 before b1 assumes x > 1, b1 before a1
    // assumes x > 0. Only the second admits x = 1, the violation. Merging the states by
    // positions and globals alone would lose it for one of the two textual orders.
    let a = "(progn (perform :a1) (setf *g* 1) (perform :a2))";
    let b = "(progn (perform :b1) (assume (> x *g*)) (perform :b2))";
    for (first, second) in [(a, b), (b, a)] {
        let text = format!(
            "(defun perform (x) x) (defvar *g* 0)
             (let ((x (sym-int 'x 0 3))) (cpl:top-level (cpl:par {first} {second})) (assert (/= x 1)))"
        );
        let r = run(&text, ParMode::All);
        assert_eq!(r.verdict, Verdict::Violated, "{text}");
        for v in &r.violations {
            let x = v.counterexample.iter().find(|(n, _)| n == "x").map(|(_, c)| format!("{c:?}"));
            assert_eq!(x.as_deref(), Some("Int(1)"), "{text}: {v:?}");
        }
        // Where the assumption does not depend on the order, the same point is merged.
        let same = text.replace("(assume (> x *g*))", "(assume (> x 1))");
        let r = run(&same, ParMode::All);
        assert!(r.stats.interleavings_pruned > 0, "{same}");
    }
}

#[test]
fn special_bindings_and_branches_are_unsupported_never_verified() {
    // CRAM's branches are threads: they read a special's global value, not a binding around
    // the form (`a` reads :global in CRAM), and a branch's own binding is private to it (`b`:
    // CRAM's branch returns 1 whatever the other branch sets). seecer shares the globals, so
    // each is an `unsupported` violation, also through a call, never "verified".
    let pre = "(defun perform (x) x) (defvar *mode* :global)";
    for body in [
        "(cpl:top-level (assert (eq (let ((*mode* :bound)) (cpl:par (perform *mode*) (perform :other))) :bound)))",
        "(cpl:top-level (assert (eql (cpl:par (let ((*mode* 1)) (perform :a) *mode*) (progn (perform :b) (setf *mode* 5))) 1)))",
        "(defun f () (cpl:try-all (perform *mode*))) (cpl:top-level (let ((*mode* :bound)) (assert (eq (f) :bound))))",
        "(defun g (*mode*) (perform *mode*)) (cpl:top-level (cpl:pursue (g 1) (perform :b)))",
    ] {
        let text = format!("{pre} {body}");
        let r = run(&text, ParMode::All);
        assert_ne!(r.verdict, Verdict::Verified, "{text}");
        assert!(r.violations.iter().any(|v| v.kind.as_str() == "unsupported"), "{text}: {:?}", r.violations);
    }
    // Bindings that end before the form, and setf of a global in a branch, are fine.
    let text = format!(
        "{pre} (let ((*mode* 1)) (perform *mode*))
         (cpl:top-level (cpl:par (perform *mode*) (setf *mode* :set))) (assert (eq *mode* :set))"
    );
    let r = run(&text, ParMode::All);
    assert_eq!(r.verdict, Verdict::Verified, "{text}: {:?}", r.violations);
}

#[path = "common/por_oracle.rs"]
mod oracle;

/// Random small programs (2–3 branches of 1–3 steps, shared or disjoint globals, syms that
/// fork inside steps, failures, every kind of form, one nested form in half of them): every
/// reduction reaches exactly the outcomes (the form's value, the globals, the log) of the
/// brute-force enumeration of every schedule and sym choice; unreduced, the paths are
/// exactly its executions; reduced, never more.
/// Checks that every reduction mode reaches exactly the brute-force outcomes of the program
/// (and, unreduced, one path per execution); returns the paths of each mode.
fn check_outcomes(kind: oracle::Kind, bs: &[oracle::Branch]) -> [u64; 4] {
    let modes = [ParMode::All, ParMode::Sleep, ParMode::Matching, ParMode::Unreduced];
    let (n, outs) = oracle::outcomes(kind, bs);
    let quoted: Vec<String> = outs.iter().map(oracle::quote).collect();
    // One assertion per outcome, failing where it is reached (each is reported once, at its
    // own place, and the path goes on), and one that no other outcome is.
    let mut tail: String =
        quoted.iter().enumerate().map(|(i, q)| format!("(assert (not (equal out {q})) () \"o{i}\") ")).collect();
    let member = quoted.iter().map(|q| format!("(equal out {q})")).collect::<Vec<_>>().join(" ");
    tail.push_str(&format!("(assert (or {member}) () \"other\")"));
    let p = oracle::plan(kind, bs, &format!("(progn {tail})"));
    let prog = compile(&p);
    let only = compile(&oracle::plan(kind, bs, &format!("(assert (or {member}))")));
    let mut paths = [0u64; 4];
    for (m, mode) in modes.iter().enumerate() {
        let r = engine::run(&prog, engine::Options::default().par(*mode).jobs(1), &CancelToken::new());
        let reached: BTreeSet<String> = r.violations.iter().map(|v| v.message.clone()).collect();
        let want: BTreeSet<String> = (0..quoted.len()).map(|i| format!("o{i}")).collect();
        assert_eq!(reached, want, "{mode:?}: the outcomes reached: {p}\n{:?}", r.violations);
        assert!(r.reason.is_none(), "{mode:?}: complete: {p}");
        // No other outcome, and the paths explored.
        let r = engine::run(&only, engine::Options::default().par(*mode).jobs(1), &CancelToken::new());
        assert_eq!(r.verdict, Verdict::Verified, "{mode:?}: {p}");
        paths[m] = r.paths;
    }
    assert_eq!(paths[3], n, "unreduced: one path per execution: {p}");
    for m in 0..3 {
        assert!(paths[m] <= n, "{:?}: {} paths of {n}: {p}", modes[m], paths[m]);
    }
    paths
}

/// Random small programs (2–3 branches of 1–3 steps, shared or disjoint globals, syms that
/// fork inside steps, failures, every kind of form, one nested form in half of them): every
/// reduction reaches exactly the outcomes (the form's value, the globals, the log) of the
/// brute-force enumeration of every schedule and sym choice; unreduced, the paths are
/// exactly its executions; reduced, never more. (Run locally also over 300 programs with a
/// nested form each, seeds 100..400.)
#[test]
fn every_reduction_reaches_exactly_the_outcomes_of_every_schedule() {
    let mut fewer = [0u32; 3];
    for seed in 0..36u64 {
        let (kind, bs) = oracle::Gen::new(seed).program(seed % 2 == 1);
        let (n, _) = oracle::outcomes(kind, &bs);
        let paths = check_outcomes(kind, &bs);
        for m in 0..3 {
            fewer[m] += u32::from(paths[m] < n);
        }
    }
    // The reductions do reduce (on most of these programs).
    assert!(fewer.iter().all(|&f| f >= 10), "{fewer:?}");
}

/// The program (from the random test over nested forms) on which sleep sets lost outcomes
/// while the end of a nested task counted only its own globals: the spawner's code after the
/// nested `par` (`(setf *g1* 2)`) runs within whichever child's end completes it.
#[test]
fn a_nested_forms_completion_is_not_reordered_away() {
    use oracle::{Branch::*, Op::*};
    let bs = vec![
        Leaf(vec![vec![Incr(2), Log(0)], vec![]]),
        Leaf(vec![vec![Copy(1, 1), Set(0, 1)], vec![Set(2, 0), Incr(2)], vec![]]),
        Nested {
            pre: vec![],
            kind: oracle::Kind::Par,
            branches: vec![Leaf(vec![vec![]]), Leaf(vec![vec![Log(2)], vec![Copy(0, 1)], vec![Incr(1), Incr(2)]])],
            post: vec![Set(1, 2)],
            handled: false,
        },
    ];
    check_outcomes(oracle::Kind::TryAll, &bs);
}

/// Branches on disjoint globals: one interleaving under sleep sets, whatever the sizes; as
/// soon as they share a global, more (and the unreduced count is the multinomial).
#[test]
fn disjoint_branches_give_one_interleaving() {
    let leaf = |g: usize, steps: usize| oracle::Branch::Leaf((0..steps).map(|_| vec![oracle::Op::Incr(g)]).collect());
    for sizes in [[1, 1, 1], [2, 3, 1], [3, 3, 3]] {
        let bs: Vec<_> = sizes.iter().enumerate().map(|(g, &s)| leaf(g, s)).collect();
        let p = oracle::plan(oracle::Kind::Par, &bs, "out");
        for mode in [ParMode::All, ParMode::Sleep] {
            let r = run(&p, mode);
            assert_eq!((r.verdict, r.paths), (Verdict::Verified, 1), "{mode:?}: {p}");
        }
        let (n, _) = oracle::outcomes(oracle::Kind::Par, &bs);
        assert_eq!(run(&p, ParMode::Unreduced).paths, n, "{p}");
        let mut shared = bs.clone();
        shared[1] = leaf(0, sizes[1]);
        let r = run(&oracle::plan(oracle::Kind::Par, &shared, "out"), ParMode::Sleep);
        assert!(r.paths > 1, "{shared:?}");
    }
}

/// The hunt2 report's p021 (§4): the real CRAM ran `:c` after the nested `par` completed
/// and before its spawner's `(push :after …)`; the spawner is a task of its own at its join,
/// so every mode but textual order finds that order.
#[test]
fn a_sibling_may_run_between_a_nested_forms_end_and_its_spawner() {
    let p = "(defvar *log* nil) (defun perform (x) (push x *log*) x)
             (top-level (par (progn (par (perform :a) (perform :b)) (push :after *log*)) (perform :c)))
             (assert (not (and (eq (first *log*) :after) (eq (second *log*) :c))) () \"c between join and continuation\")";
    for mode in [ParMode::All, ParMode::Sleep, ParMode::Matching, ParMode::Unreduced] {
        let r = run(p, mode);
        assert_eq!(r.verdict, Verdict::Violated, "{mode:?}");
        assert!(r.violations.iter().all(|v| v.message == "c between join and continuation"), "{mode:?}");
    }
    assert_eq!(run(p, ParMode::One).verdict, Verdict::Verified);
    // Without the assertion: the spawner's resumed step makes 168 schedules (126 when it went
    // on within the step that completed the nested form).
    let ok = &p[..p.find("(assert").unwrap_or(p.len())];
    assert_eq!(run(ok, ParMode::Unreduced).paths, 168);
}

/// The class of nested forms against the brute-force enumeration (whose spawner is a task of
/// its own at its join): every kind as the inner and the outer form, a sibling of the spawner
/// with 0, 1 or 2 `perform`s, an inner branch that fails (re-raised in the resumed spawner,
/// or taken by a handler there), `pursue`/`try-all` completions that evaporate siblings, two
/// levels of nesting.
#[test]
fn nested_forms_reach_exactly_the_outcomes_of_every_schedule() {
    use oracle::{Branch, Kind::*, Op::*};
    // A branch that performs, then logs `x` (so the log shows the order of the steps).
    let leaf = |x: i64| Branch::Leaf(vec![vec![], vec![Log(x)]]);
    let nested = |kind, branches, post, handled| Branch::Nested { pre: vec![], kind, branches, post, handled };
    let sibling = |steps: usize| Branch::Leaf((0..=steps).map(|_| vec![Log(1)]).collect());
    let mut cases = Vec::new();
    for outer in [Par, Pursue, TryAll] {
        for inner in [Par, Pursue, TryAll] {
            cases.push((
                outer,
                vec![nested(inner, vec![leaf(10), leaf(11)], vec![Log(0)], false), leaf(1)],
                outer == Par,
            ));
        }
    }
    for steps in 0..3 {
        cases.push((Par, vec![nested(Par, vec![leaf(10), leaf(11)], vec![Log(0)], false), sibling(steps)], true));
    }
    // `(when (= *g0* 0) (fail …))` after the perform: the inner branch fails.
    let failing = Branch::Leaf(vec![vec![], vec![Log(10), FailIf(0, 0)]]);
    for inner in [Par, Pursue, TryAll] {
        for handled in [false, true] {
            let bs = vec![nested(inner, vec![failing.clone(), leaf(11)], vec![Log(0)], handled), sibling(1)];
            // The spawner goes on to `post` if the failure is handled or the other branch
            // wins (`pursue`, `try-all`); the sibling's first step logs without ending it.
            let between = handled || inner != Par;
            cases.push((Par, bs.clone(), between));
            cases.push((Pursue, bs, between));
        }
    }
    // Both branches of a `try-all` fail: the composite failure, handled or not.
    let failing2 = Branch::Leaf(vec![vec![], vec![Log(11), FailIf(0, 0)]]);
    for handled in [false, true] {
        cases.push((
            Par,
            vec![nested(TryAll, vec![failing.clone(), failing2.clone()], vec![Log(0)], handled), leaf(1)],
            handled,
        ));
    }
    // Two levels, the inner spawner's step and the outer one's both resumed.
    for (k1, k2) in [(Par, Par), (TryAll, Pursue), (Pursue, TryAll)] {
        let deep = nested(k2, vec![leaf(20), leaf(21)], vec![Log(2)], false);
        cases.push((Par, vec![nested(k1, vec![deep, leaf(11)], vec![Log(0)], false), leaf(1)], true));
    }
    for (kind, bs, between) in &cases {
        let (_, outs) = oracle::outcomes(*kind, bs);
        check_outcomes(*kind, bs);
        // The oracle itself lets the sibling (`1`) log between the nested form's end and the
        // spawner's `post` (`0`) where the spawner goes on to it and the outer form waits.
        assert_eq!(outs.iter().any(|o| o.2.starts_with(&[0, 1])), *between, "{kind:?} {bs:?}");
    }
}

/// Random programs with two levels of nested forms (smaller leaves: the schedules multiply).
/// (Run locally also over 150 seeds, 0..150, and 300 programs with one level, 100..400.)
#[test]
fn two_levels_of_nesting_reach_exactly_the_outcomes_of_every_schedule() {
    for seed in 0..8u64 {
        let (kind, bs) = oracle::Gen::new(seed).program_at(2);
        check_outcomes(kind, &bs);
    }
}
