//! Branches of `par`/`pursue`/`try-all` and local functions sharing the lexical variables
//! around them (`compile/lower/cells.rs`): under `--par all-unreduced` every schedule runs and
//! the values the shared variables end with are exactly those a brute-force enumeration of
//! the schedules gives; `--par all` (the reduction) reaches the same set.

use seecer::cancel::CancelToken;
use seecer::engine::{self, sched::ParMode, Verdict};
use std::collections::BTreeSet;

mod common;

fn run(text: &str, mode: ParMode) -> engine::RunResult {
    let prog = common::plan::compile_text("shared_variables", text).unwrap_or_else(|e| panic!("{text}: {e}"));
    engine::run(&prog, engine::Options::default().par(mode), &CancelToken::new())
}

/// Every interleaving of the branches' step sequences (each step a branch number).
fn shuffles(steps: &[usize]) -> BTreeSet<Vec<usize>> {
    fn go(left: &mut [usize], cur: &mut Vec<usize>, out: &mut BTreeSet<Vec<usize>>) {
        if left.iter().all(|&n| n == 0) {
            out.insert(cur.clone());
            return;
        }
        for i in 0..left.len() {
            if left[i] > 0 {
                left[i] -= 1;
                cur.push(i);
                go(left, cur, out);
                cur.pop();
                left[i] += 1;
            }
        }
    }
    let mut out = BTreeSet::new();
    go(&mut steps.to_vec(), &mut Vec::new(), &mut out);
    out
}

fn quoted(o: &[usize]) -> String {
    format!("'({})", o.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" "))
}

/// A `par` whose branch `i` makes `steps[i]` performs, each followed by a push of `i` onto
/// the lexical `log` (part of that perform's atomic step), from the branch itself or through
/// a local function defined around the `par`; `tail` then runs with `log` in scope.
fn plan(steps: &[usize], via_flet: bool, tail: &str) -> String {
    let mut branches = String::new();
    for (i, &n) in steps.iter().enumerate() {
        branches.push_str("(progn");
        for _ in 0..n {
            if via_flet {
                branches.push_str(&format!(" (perform {i}) (note {i})"));
            } else {
                branches.push_str(&format!(" (perform {i}) (push {i} log)"));
            }
        }
        branches.push_str(") ");
    }
    format!(
        "(defun perform (x) x)
         (cpl:top-level
           (let ((log nil))
             (flet ((note (i) (push i log)))
               (cpl:par {branches}))
             {tail}))"
    )
}

#[test]
fn the_shared_log_holds_exactly_the_orders_of_the_schedules() {
    for steps in [vec![1, 1], vec![2, 1], vec![2, 2], vec![1, 0, 2], vec![1, 1, 1]] {
        let orders = shuffles(&steps);
        for via_flet in [false, true] {
            let any = format!(
                "(assert (or {}))",
                orders.iter().map(|o| format!("(equal (reverse log) {})", quoted(o))).collect::<Vec<_>>().join(" ")
            );
            let p = plan(&steps, via_flet, &any);
            let full = run(&p, ParMode::Unreduced);
            assert_eq!(full.verdict, Verdict::Verified, "{p}: {:?}", full.violations);
            assert_eq!(run(&p, ParMode::All).verdict, Verdict::Verified, "{p}");
            for o in &orders {
                let p = plan(&steps, via_flet, &format!("(assert (not (equal (reverse log) {})))", quoted(o)));
                for mode in [ParMode::Unreduced, ParMode::All] {
                    assert_eq!(run(&p, mode).verdict, Verdict::Violated, "{p}: order {o:?} not reached");
                }
            }
        }
    }
}

/// A read-modify-write split by a `perform`: the lost update (both branches read 0) and the
/// sequential outcome are both reached, and nothing else; in textual order only the latter.
#[test]
fn a_lost_update_between_branches_is_found() {
    let text = |tail: &str| {
        format!(
            "(defun perform (x) x)
             (cpl:top-level
               (let ((n 0))
                 (cpl:par (let ((seen n)) (perform :a) (setf n (+ seen 1)))
                          (let ((seen n)) (perform :b) (setf n (+ seen 1))))
                 {tail}))"
        )
    };
    // Brute force: a branch reads before its perform and writes after it; the write of the
    // branch whose read came after the other's write sees 1.
    let mut outcomes = BTreeSet::new();
    for order in shuffles(&[2, 2]) {
        let (mut n, mut seen) = (0, [0, 0]);
        let mut done = [0, 0];
        for b in order {
            if done[b] == 0 {
                seen[b] = n;
            } else {
                n = seen[b] + 1;
            }
            done[b] += 1;
        }
        outcomes.insert(n);
    }
    assert_eq!(outcomes, BTreeSet::from([1, 2]));
    for mode in [ParMode::Unreduced, ParMode::All] {
        let all = text(&format!(
            "(assert (member n '({})))",
            outcomes.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(" ")
        ));
        assert_eq!(run(&all, mode).verdict, Verdict::Verified, "{all}");
        for n in &outcomes {
            let p = text(&format!("(assert (/= n {n}))"));
            assert_eq!(run(&p, mode).verdict, Verdict::Violated, "{p}: n = {n} not reached");
        }
    }
    assert_eq!(run(&text("(assert (= n 2))"), ParMode::One).verdict, Verdict::Verified);
}

/// Each activation of a binding has its own cell: branches of a recursive plan assign the
/// variable of their own activation only, and a `pursue`'s stopped branch wrote what it
/// wrote before it was stopped.
#[test]
fn cells_are_per_activation_and_writes_of_stopped_branches_stay() {
    // Two activations of `count` run interleaved, each counting in its own cell.
    let p = "(defun perform (x) x)
             (defun count-to (k)
               (let ((c 0))
                 (labels ((r (i) (when (> i 0) (incf c) (perform i) (r (- i 1)))))
                   (r k))
                 c))
             (cpl:top-level
               (let ((x nil) (y nil))
                 (cpl:par (setf x (count-to 2)) (setf y (count-to 3)))
                 (assert (and (eql x 2) (eql y 3)))))";
    for mode in [ParMode::One, ParMode::Unreduced, ParMode::All] {
        let r = run(p, mode);
        assert_eq!(r.verdict, Verdict::Verified, "{p}: {:?}", r.violations);
    }
    assert_eq!(run(&p.replace("(eql y 3)", "(eql y 2)"), ParMode::All).verdict, Verdict::Violated);
    let p = |tail: &str| {
        format!(
            "(defun perform (x) x)
             (cpl:top-level
               (let ((a nil) (b nil))
                 (cpl:pursue (progn (setf a 1) (perform :a) (setf a 2))
                             (progn (setf b 1) (perform :b) (setf b 2)))
                 {tail}))"
        )
    };
    // Whoever finishes first, the other has run up to its perform (or not started).
    let ok = p("(assert (or (and (eql a 2) (member b '(nil 1))) (and (eql b 2) (member a '(nil 1)))))");
    assert_eq!(run(&ok, ParMode::Unreduced).verdict, Verdict::Verified, "{ok}");
    for (x, y) in [("2", "1"), ("1", "2")] {
        let q = p(&format!("(assert (not (and (eql a {x}) (eql b {y}))))"));
        assert_eq!(run(&q, ParMode::All).verdict, Verdict::Violated, "{q}");
    }
}
