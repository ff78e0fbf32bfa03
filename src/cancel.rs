//! Cooperative cancellation shared by the engine (polls between instructions) and the solver
//! backend (interrupted in the middle of a query). Cloneable and `Send + Sync`, so an editor,
//! a timer or a test can stop a run from another thread.

use parking_lot::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};
use std::sync::Arc;

/// Why a run was stopped from outside.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    Cancelled,
    Timeout,
    /// The process's resident memory passed the run's bound ([`CancelToken::watch_memory`]).
    Memory,
}

#[derive(Default)]
struct Inner {
    flag: AtomicBool,
    reason: AtomicU8,
    /// Raw Z3 contexts currently solving for this token; interrupted on cancel.
    interrupts: Mutex<Vec<Box<dyn Fn() + Send>>>,
}

#[derive(Clone, Default)]
pub struct CancelToken(Arc<Inner>);

impl CancelToken {
    pub fn new() -> CancelToken {
        CancelToken::default()
    }

    /// Stops the run: sets the flag and interrupts every registered solver.
    pub fn cancel(&self) {
        self.stop(StopReason::Cancelled)
    }

    pub fn stop(&self, reason: StopReason) {
        let code = match reason {
            StopReason::Cancelled => 1,
            StopReason::Timeout => 2,
            StopReason::Memory => 3,
        };
        let _ = self.0.reason.compare_exchange(0, code, Ordering::SeqCst, Ordering::SeqCst);
        self.0.flag.store(true, Ordering::SeqCst);
        for f in self.0.interrupts.lock().iter() {
            f();
        }
    }

    #[inline]
    pub fn is_cancelled(&self) -> bool {
        self.0.flag.load(Ordering::Relaxed)
    }

    pub fn reason(&self) -> Option<StopReason> {
        match self.0.reason.load(Ordering::SeqCst) {
            1 => Some(StopReason::Cancelled),
            2 => Some(StopReason::Timeout),
            3 => Some(StopReason::Memory),
            _ => None,
        }
    }

    /// Registers an interrupt hook; returns its slot for [`CancelToken::unregister`].
    pub(crate) fn register(&self, f: Box<dyn Fn() + Send>) -> usize {
        let mut v = self.0.interrupts.lock();
        v.push(f);
        v.len() - 1
    }

    pub(crate) fn unregister(&self, slot: usize) {
        let mut v = self.0.interrupts.lock();
        if slot < v.len() {
            v[slot] = Box::new(|| {});
        }
    }

    /// Starts a timer thread that stops the run with [`StopReason::Timeout`] after `secs`.
    pub fn stop_after(&self, secs: f64) {
        // The timer holds the token weakly: it ends as soon as the run's tokens are dropped.
        let weak = Arc::downgrade(&self.0);
        let dur = std::time::Duration::from_secs_f64(secs.clamp(0.0, 1e9));
        std::thread::spawn(move || {
            let start = std::time::Instant::now();
            loop {
                let Some(inner) = weak.upgrade() else { return };
                let me = CancelToken(inner);
                if me.is_cancelled() {
                    return;
                }
                if start.elapsed() >= dur {
                    me.stop(StopReason::Timeout);
                    return;
                }
                drop(me);
                std::thread::sleep((dur - start.elapsed()).min(std::time::Duration::from_millis(20)));
            }
        });
    }

    /// Starts a thread that stops the run with [`StopReason::Memory`] once `resident` reports
    /// more than `bytes`, until the returned guard is dropped. The engine also polls between
    /// instructions; this catches growth inside one long solver query, which it interrupts.
    pub fn watch_memory(&self, bytes: u64, resident: fn() -> Option<u64>) -> MemoryWatch {
        let done = Arc::new(AtomicBool::new(false));
        let weak = Arc::downgrade(&self.0);
        let flag = done.clone();
        std::thread::spawn(move || {
            while !flag.load(Ordering::SeqCst) {
                let Some(inner) = weak.upgrade() else { return };
                let me = CancelToken(inner);
                if me.is_cancelled() {
                    return;
                }
                if resident().is_some_and(|b| b > bytes) {
                    me.stop(StopReason::Memory);
                    return;
                }
                drop(me);
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
        });
        MemoryWatch(done)
    }
}

/// Ends a [`CancelToken::watch_memory`] thread when dropped (at the end of the run).
pub struct MemoryWatch(Arc<AtomicBool>);

impl Drop for MemoryWatch {
    fn drop(&mut self) {
        self.0.store(true, Ordering::SeqCst);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Waits (up to 10 s, in steps) until `t` is stopped; its reason then.
    fn stopped_within(t: &CancelToken) -> Option<StopReason> {
        for _ in 0..500 {
            if t.is_cancelled() {
                return t.reason();
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        None
    }

    #[test]
    fn the_memory_watch_stops_a_run_past_its_bound_and_interrupts_its_solvers() {
        let t = CancelToken::new();
        let hit = Arc::new(AtomicBool::new(false));
        let h = hit.clone();
        t.register(Box::new(move || h.store(true, Ordering::SeqCst)));
        let _w = t.watch_memory(1 << 20, || Some(2 << 20));
        assert_eq!(stopped_within(&t), Some(StopReason::Memory));
        assert!(hit.load(Ordering::SeqCst), "the registered solver was not interrupted");
    }

    #[test]
    fn the_memory_watch_leaves_a_run_under_its_bound_and_ends_with_its_guard() {
        static RESIDENT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1 << 20);
        let t = CancelToken::new();
        let w = t.watch_memory(4 << 20, || Some(RESIDENT.load(Ordering::SeqCst)));
        std::thread::sleep(std::time::Duration::from_millis(100));
        assert!(!t.is_cancelled());
        drop(w);
        // The memory grows after the run: its finished watch stops nothing (a later run on
        // the same token must not be cancelled by it).
        RESIDENT.store(8 << 20, Ordering::SeqCst);
        std::thread::sleep(std::time::Duration::from_millis(100));
        assert!(!t.is_cancelled());
        // A process whose memory is unknown is never stopped.
        let _w = t.watch_memory(0, || None);
        std::thread::sleep(std::time::Duration::from_millis(100));
        assert!(!t.is_cancelled());
    }
}
