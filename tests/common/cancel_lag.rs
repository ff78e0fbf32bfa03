//! Shared by `tests/cancel.rs` and `benches/cancel.rs`: run an IPVL program, cancel it after a
//! while, and time how long it takes to stop.

use seecer::cancel::CancelToken;
use seecer::engine::{self, Options};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Endless, forking at every iteration.
pub const SYMBOLIC_LOOP: &str = "sym a int;\ni := 0;\nl:\ni := i + a;\nc := i != 12345678;\nif c goto l;\n";
/// Endless, no symbolic values.
pub const CONCRETE_LOOP: &str = "i := 0;\nl:\ni := i + 1;\ngoto l;\n";
/// x³ + y³ = z³ over positive integers: Z3's nonlinear reasoning does not finish quickly.
pub const SOLVER_QUERY: &str = "sym x int;\nsym y int;\nsym z int;\n\
    c := x > 0;\nassume c;\nc := y > 0;\nassume c;\nc := z > 0;\nassume c;\n\
    x2 := x * x;\nx3 := x2 * x;\ny2 := y * y;\ny3 := y2 * y;\nz2 := z * z;\nz3 := z2 * z;\n\
    s := x3 + y3;\ne := s = z3;\nassume e;\nassert false;\n";

/// Runs `text` without a step bound, cancels it after `wait`, and returns the time from the
/// cancel to the run's end with the result. Errors say what went wrong (the program did not
/// parse, the run ended before the cancel, or it did not stop within `limit`).
pub fn cancel_after(text: &str, wait: Duration, limit: Duration) -> Result<(Duration, engine::RunResult), String> {
    let prog = seecer::ipvl::parse("t.ipvl", text).map_err(|e| format!("{e:?}"))?;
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
        .map_err(|e| e.to_string())?;
    std::thread::sleep(wait);
    if rx.try_recv().is_ok() {
        return Err("the run ended on its own before it was cancelled".into());
    }
    let cancelled_at = Instant::now();
    token.cancel();
    let ended_at = rx.recv_timeout(limit).map_err(|_| format!("the run did not stop within {limit:?}"))?;
    let r = h.join().map_err(|_| "the run panicked".to_string())?;
    Ok((ended_at.duration_since(cancelled_at), r))
}
