//! Cancellation latency: how long a run takes to stop after `CancelToken::cancel`, executing
//! instructions (concrete and symbolic loops) or waiting in Z3. `cargo bench --bench cancel`
//! prints the median and worst of several trials per case; the budget is 100 ms (issue 11).
//! This is a measurement, not a test: `tests/cancel.rs` only checks that a run stops at all.

#[path = "../tests/common/cancel_lag.rs"]
mod cancel_lag;
use cancel_lag::{cancel_after, CONCRETE_LOOP, SOLVER_QUERY, SYMBOLIC_LOOP};
use std::time::Duration;

fn lag(text: &str, wait: Duration) -> Option<Duration> {
    cancel_after(text, wait, Duration::from_secs(30)).ok().map(|(lag, _)| lag)
}

fn main() {
    let trials: usize = std::env::var("SEECER_CANCEL_TRIALS").ok().and_then(|s| s.parse().ok()).unwrap_or(9);
    let filter = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let cases = [
        ("symbolic loop", SYMBOLIC_LOOP, 400),
        ("concrete loop", CONCRETE_LOOP, 200),
        ("solver query", SOLVER_QUERY, 500),
    ];
    for (name, text, wait) in cases {
        if filter.as_deref().is_some_and(|f| !name.contains(f)) {
            continue;
        }
        let mut lags: Vec<Duration> = (0..trials).filter_map(|_| lag(text, Duration::from_millis(wait))).collect();
        lags.sort();
        if lags.is_empty() {
            println!("{name}: did not stop");
            continue;
        }
        let median = lags[lags.len() / 2];
        let worst = lags[lags.len() - 1];
        println!("cancel/{name}: median {median:.1?}, worst {worst:.1?} of {} trials (budget 100 ms)", lags.len());
    }
}
