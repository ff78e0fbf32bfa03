//! Cancellation: a run stops soon after `CancelToken::cancel`, whether it is executing
//! instructions or waiting in Z3, with the verdict `unknown` ("cancelled").
//!
//! The budget is 100 ms; that figure is measured by `cargo bench --bench cancel` (median and
//! worst of several trials, in docs/benchmarks.md), not asserted here: on a loaded 2-core
//! machine a thread may wait longer than that for a core. These tests check that the run
//! notices the token at all (a missed check would run on to the 10 s limit below).

use seecer::cancel::CancelToken;
use seecer::engine::{self, Options, Verdict};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Far above the 100 ms budget (measured by the bench) and far below a run's own end: a
/// run that missed the token would not stop before the test's 10 s wait.
const STOPS_WITHIN: Duration = Duration::from_secs(3);

fn cancel_after(text: &str, wait: Duration) -> (Duration, engine::RunResult) {
    let prog = seecer::ipvl::parse("t.ipvl", text).unwrap();
    let token = CancelToken::new();
    let t2 = token.clone();
    let (tx, rx) = mpsc::channel();
    let h = std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || {
            let opts = Options { max_steps: u64::MAX, ..Options::default() };
            let r = engine::run(&prog, opts, &t2);
            let _ = tx.send(Instant::now());
            r
        })
        .unwrap();
    std::thread::sleep(wait);
    assert!(rx.try_recv().is_err(), "the run ended on its own before it was cancelled");
    let cancelled_at = Instant::now();
    token.cancel();
    let ended_at = rx.recv_timeout(Duration::from_secs(10)).expect("run stops");
    let r = h.join().unwrap();
    (ended_at.duration_since(cancelled_at), r)
}

#[test]
fn endless_symbolic_loop_stops_when_cancelled() {
    let (lag, r) = cancel_after(
        "sym a int;\ni := 0;\nl:\ni := i + a;\nc := i != 12345678;\nif c goto l;\n",
        Duration::from_millis(400),
    );
    assert!(lag < STOPS_WITHIN, "took {lag:?} to stop");
    assert_eq!(r.verdict, Verdict::Unknown);
    assert_eq!(r.reason.as_ref().map(ToString::to_string).as_deref(), Some("cancelled"));
    assert!(r.stats.forks > 0, "the loop forked");
}

#[test]
fn endless_concrete_loop_stops_when_cancelled() {
    let (lag, r) = cancel_after("i := 0;\nl:\ni := i + 1;\ngoto l;\n", Duration::from_millis(200));
    assert!(lag < STOPS_WITHIN, "took {lag:?} to stop");
    assert_eq!(r.verdict, Verdict::Unknown);
}

#[test]
fn a_long_solver_query_is_interrupted() {
    // x³ + y³ = z³ over positive integers: Z3's nonlinear reasoning does not finish quickly.
    let text = "sym x int;\nsym y int;\nsym z int;\n\
                c := x > 0;\nassume c;\nc := y > 0;\nassume c;\nc := z > 0;\nassume c;\n\
                x2 := x * x;\nx3 := x2 * x;\ny2 := y * y;\ny3 := y2 * y;\nz2 := z * z;\nz3 := z2 * z;\n\
                s := x3 + y3;\ne := s = z3;\nassume e;\nassert false;\n";
    let (lag, r) = cancel_after(text, Duration::from_millis(500));
    assert!(lag < STOPS_WITHIN, "took {lag:?} to stop");
    assert_eq!(r.verdict, Verdict::Unknown);
}
