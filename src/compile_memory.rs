//! `--max-memory` while a plan is read, lowered and assembled (and its IPVL printed): the
//! engine polls the bound itself once a run starts, but a huge plan can exhaust memory
//! before that. A watchdog thread polls the resident set (`/proc/self/statm`, microseconds)
//! every few milliseconds and, past the bound, ends the process with the `unknown` exit code
//! and a message naming the bound (with `--json`, also as the JSON object on stdout); the
//! compiler has no partial state worth keeping.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

/// The exit code of verdict `unknown`.
const UNKNOWN: i32 = 2;

/// Watches the memory while it lives.
pub struct Guard {
    stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<()>>,
}

/// A guard for `max_bytes` (none for `u64::MAX`); with `json`, the stop also prints the one
/// JSON object `--json` promises on stdout.
pub fn guard(max_bytes: u64, json: bool) -> Guard {
    let stop = Arc::new(AtomicBool::new(false));
    if max_bytes == u64::MAX || seecer::engine::memory::resident_bytes().is_none() {
        return Guard { stop, handle: None };
    }
    let s = stop.clone();
    let handle = std::thread::Builder::new()
        .name("max-memory".into())
        .spawn(move || {
            while !s.load(Ordering::Relaxed) {
                if seecer::engine::memory::resident_bytes().is_some_and(|b| b > max_bytes) {
                    let reason = format!(
                        "max-memory: the process used more than {} MiB while compiling the plan (--max-memory)",
                        max_bytes >> 20
                    );
                    eprintln!("seecer: unknown: {reason}");
                    if json {
                        println!("{}", seecer::report::no_run_json("unknown", Some(&reason), &[]));
                    }
                    std::process::exit(UNKNOWN);
                }
                std::thread::sleep(Duration::from_millis(5));
            }
        })
        .ok();
    Guard { stop, handle }
}

impl Drop for Guard {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
