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
            while !flag.load(Ordering::Relaxed) {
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
        self.0.store(true, Ordering::Relaxed);
    }
}
