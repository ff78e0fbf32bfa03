//! Cancellation: a run stops soon after `CancelToken::cancel`, whether it is executing
//! instructions or waiting in Z3, with the verdict `unknown` ("cancelled").
//!
//! The budget is 100 ms; that figure is measured by `cargo bench --bench cancel` (median and
//! worst of several trials, in docs/benchmarks.md), not asserted here: on a loaded 2-core
//! machine a thread may wait longer than that for a core. These tests check that the run
//! notices the token at all (a missed check would run on to the 10 s limit below).

#[path = "common/cancel_lag.rs"]
mod cancel_lag;
use cancel_lag::{CONCRETE_LOOP, SOLVER_QUERY, SYMBOLIC_LOOP};
use seecer::engine::{self, Verdict};
use std::time::Duration;

/// Far above the 100 ms budget (measured by the bench) and far below a run's own end: a
/// run that missed the token would not stop at all.
const STOPS_WITHIN: Duration = Duration::from_secs(3);

fn cancel_after(text: &str, wait: Duration) -> (Duration, engine::RunResult) {
    match cancel_lag::cancel_after(text, wait, Duration::from_secs(10)) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn endless_symbolic_loop_stops_when_cancelled() {
    let (lag, r) = cancel_after(SYMBOLIC_LOOP, Duration::from_millis(400));
    assert!(lag < STOPS_WITHIN, "took {lag:?} to stop");
    assert_eq!(r.verdict, Verdict::Unknown);
    assert_eq!(r.reason.as_ref().map(ToString::to_string).as_deref(), Some("cancelled"));
    assert!(r.stats.forks > 0, "the loop forked");
}

#[test]
fn endless_concrete_loop_stops_when_cancelled() {
    let (lag, r) = cancel_after(CONCRETE_LOOP, Duration::from_millis(200));
    assert!(lag < STOPS_WITHIN, "took {lag:?} to stop");
    assert_eq!(r.verdict, Verdict::Unknown);
}

#[test]
fn a_long_solver_query_is_interrupted() {
    let (lag, r) = cancel_after(SOLVER_QUERY, Duration::from_millis(500));
    assert!(lag < STOPS_WITHIN, "took {lag:?} to stop");
    assert_eq!(r.verdict, Verdict::Unknown);
}
