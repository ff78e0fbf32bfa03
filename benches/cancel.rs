//! Cancellation latency: how long a run takes to stop after `CancelToken::cancel`, executing
//! instructions (concrete and symbolic loops) or waiting in Z3. `cargo bench --bench cancel`
//! prints the median and worst of several trials per case; the budget is 100 ms (issue 11).
//! This is a measurement, not a test: `tests/cancel.rs` only checks that a run stops at all.

use seecer::cancel::CancelToken;
use seecer::engine::{self, Options};
use std::sync::mpsc;
use std::time::{Duration, Instant};

const SYMBOLIC_LOOP: &str = "sym a int;\ni := 0;\nl:\ni := i + a;\nc := i != 12345678;\nif c goto l;\n";
const CONCRETE_LOOP: &str = "i := 0;\nl:\ni := i + 1;\ngoto l;\n";
/// x³ + y³ = z³ over positive integers: Z3's nonlinear reasoning does not finish quickly.
const SOLVER_QUERY: &str = "sym x int;\nsym y int;\nsym z int;\n\
    c := x > 0;\nassume c;\nc := y > 0;\nassume c;\nc := z > 0;\nassume c;\n\
    x2 := x * x;\nx3 := x2 * x;\ny2 := y * y;\ny3 := y2 * y;\nz2 := z * z;\nz3 := z2 * z;\n\
    s := x3 + y3;\ne := s = z3;\nassume e;\nassert false;\n";

/// One trial: start the run, cancel after `wait`, return the time from cancel to the run's end.
fn lag(text: &str, wait: Duration) -> Option<Duration> {
    let prog = seecer::ipvl::parse("t.ipvl", text).ok()?;
    let token = CancelToken::new();
    let t2 = token.clone();
    let (tx, rx) = mpsc::channel();
    let h = std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || {
            let opts = Options { max_steps: u64::MAX, ..Options::default() };
            let _ = engine::run(&prog, opts, &t2);
            let _ = tx.send(Instant::now());
        })
        .ok()?;
    std::thread::sleep(wait);
    let at = Instant::now();
    token.cancel();
    let ended = rx.recv_timeout(Duration::from_secs(30)).ok()?;
    let _ = h.join();
    Some(ended.duration_since(at))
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
