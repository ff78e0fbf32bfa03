//! Verifications on worker threads: starting those that are due, cancelling obsolete ones,
//! and taking the workers' reports (progress, result, or a crash of the verifier).

use super::{adapter, update::remap, Analysis, Job, VerifyMode, VerifyResult};
use crate::cancel::CancelToken;
use crate::engine::RunResult;

use std::sync::Arc;
use std::time::Instant;

/// A verification thread's stack: the engine's term walks are iterative, so what the CLI's
/// worker has (`WORKER_STACK` in main.rs).
const VERIFY_STACK: usize = 16 << 20;

/// What a verification worker reports back; the owner of the [`Analysis`] passes it to
/// [`Analysis::on_event`] on its own thread.
pub enum Event {
    Progress {
        entry: String,
        job: u64,
        paths: u64,
    },
    Finished {
        entry: String,
        job: u64,
        result: Box<RunResult>,
        coverage: Option<super::coverage::Coverage>,
    },
    /// The worker panicked (a bug): the entry shows an error instead of waiting forever.
    Failed {
        entry: String,
        job: u64,
        message: String,
    },
}

pub type Notify = Arc<dyn Fn(Event) + Send + Sync>;

/// What the owner should tell the client after [`Analysis::on_event`].
#[derive(Debug, Default)]
pub struct Outcome {
    /// Files whose diagnostics may have changed.
    pub files: Vec<String>,
    /// Entries whose status changed (for status notifications and progress).
    pub status: Vec<String>,
    /// A cancelled run stopped: (entry, milliseconds from the cancel to the stop).
    pub cancelled: Option<(String, f64)>,
}

/// Runs `f`, turning a panic (a bug) into `Err` with its message, so that the thread running
/// it (a verification worker, the server's analysis thread) reports the failure and goes on
/// instead of dying.
pub fn catch_panic<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|p| {
        p.downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "panic".into())
    })
}

impl Analysis {
    /// When the next debounced verification is due.
    pub fn next_deadline(&self) -> Option<Instant> {
        self.contexts.values().filter_map(|c| c.due).min()
    }

    /// Starts the verifications that are due; returns their entries.
    pub fn start_due(&mut self, now: Instant) -> Vec<String> {
        let mut started = Vec::new();
        for (root, c) in self.contexts.iter_mut() {
            if c.due.is_none_or(|d| d > now) || (self.settings.verify == VerifyMode::Off && !c.forced) {
                continue;
            }
            c.due = None;
            let (Some(prog), Some(fp)) = (c.compiled.as_ref().and_then(|x| x.program.clone()), c.fingerprint) else {
                continue;
            };
            let texts: Arc<[(String, Arc<str>)]> =
                c.compiled.as_ref().map_or_else(|| Arc::from([]), |x| x.texts.clone().into());
            if let Some(j) = c.job.take() {
                j.cancel.cancel();
                c.cancelling.insert(j.id, now);
            }
            let id = self.next_job;
            self.next_job += 1;
            let cancel = CancelToken::new();
            let job =
                Job { id, gen: c.gen, cancel: cancel.clone(), fingerprint: fp, program: prog.clone(), texts, paths: 0 };
            let notify = self.notify.clone();
            let settings = self.settings.clone();
            let entry = root.clone();
            let spawned =
                std::thread::Builder::new().name("seecer-verify".into()).stack_size(VERIFY_STACK).spawn(move || {
                    let n2 = notify.clone();
                    let e2 = entry.clone();
                    let progress = Box::new(move |paths| n2(Event::Progress { entry: e2.clone(), job: id, paths }));
                    match catch_panic(|| adapter::verify(&prog, &settings, &cancel, progress)) {
                        Ok((r, coverage)) => notify(Event::Finished { entry, job: id, result: Box::new(r), coverage }),
                        Err(message) => notify(Event::Failed { entry, job: id, message }),
                    }
                });
            if spawned.is_ok() {
                c.job = Some(job);
                started.push(root.clone());
            }
        }
        started
    }

    /// After a bug interrupted a step half way (a caught panic), any context may be half
    /// updated: each is recompiled from scratch and re-verified, its running job cancelled and
    /// dropped (its report is then ignored), so that `seecer/verificationResult` waiters are
    /// answered by a fresh run rather than left waiting on state no step will finish.
    pub fn recover(&mut self, now: Instant) {
        for c in self.contexts.values_mut() {
            if let Some(j) = c.job.take() {
                j.cancel.cancel();
                c.cancelling.insert(j.id, now);
            }
            c.compiler = crate::compile::Compiler::new();
            c.compiled = None;
            c.fingerprint = None;
            c.due = None;
            c.dirty = true;
        }
    }

    /// Takes a worker's report.
    pub fn on_event(&mut self, ev: Event, now: Instant) -> Outcome {
        let mut out = Outcome::default();
        match ev {
            Event::Progress { entry, job, paths } => {
                if let Some(j) = self.contexts.get_mut(&entry).and_then(|c| c.job.as_mut()).filter(|j| j.id == job) {
                    j.paths = paths;
                    out.status.push(entry);
                }
            }
            Event::Failed { entry, job, message } => {
                if let Some(c) = self.contexts.get_mut(&entry) {
                    c.cancelling.remove(&job);
                    if c.job.take_if(|j| j.id == job).is_some() {
                        c.failure = Some((c.gen, format!("internal error in the verifier: {message}")));
                        c.result = None;
                        out.files.extend(c.texts.keys().cloned());
                        out.status.push(entry);
                    }
                }
            }
            Event::Finished { entry, job, result, coverage } => {
                let Some(c) = self.contexts.get_mut(&entry) else { return out };
                if let Some(at) = c.cancelling.remove(&job) {
                    out.cancelled = Some((entry.clone(), now.saturating_duration_since(at).as_secs_f64() * 1000.0));
                }
                let Some(j) = c.job.take_if(|j| j.id == job) else { return out };
                if adapter::was_cancelled(&result) {
                    return out;
                }
                let mut r = VerifyResult {
                    gen: j.gen,
                    version: self.docs.get(&entry).map(|d| d.version),
                    program: j.program.clone(),
                    texts: j.texts.clone(),
                    run: Arc::from(result),
                    reused: false,
                    fingerprint: j.fingerprint,
                    coverage: coverage.map(Arc::new),
                };
                if let Some(x) = c.compiled.as_ref() {
                    if let Some(prog) = x.program.clone() {
                        if c.fingerprint == Some(j.fingerprint) && !Arc::ptr_eq(&prog, &j.program) {
                            remap(&mut r, &prog, &x.texts);
                        }
                    }
                }
                c.result = Some(r);
                out.files.extend(c.texts.keys().cloned());
                out.status.push(entry);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::catch_panic;

    #[test]
    fn a_panic_becomes_its_message() {
        assert_eq!(catch_panic(|| 7), Ok(7));
        assert_eq!(catch_panic(|| -> u8 { panic!("boom") }), Err("boom".to_string()));
        let n = 3;
        assert_eq!(catch_panic(|| -> u8 { panic!("bad {n}") }), Err("bad 3".to_string()));
        assert_eq!(catch_panic(|| -> u8 { std::panic::panic_any(5u32) }), Err("panic".to_string()));
    }
}
