//! `--jobs N`: N workers explore one program's paths, each with its own executor and solver
//! stack (Z3 contexts are per thread), sharing the frontier by work stealing: a worker pushes
//! and pops its own states depth-first, and when it has none takes the oldest state of
//! another worker (the shallowest, so the largest piece of work).
//!
//! What must not depend on the number of workers: the verdict and the set of violations.
//! Workers share the set of violations reported (so one site is reported once, by whichever
//! worker gets there first) and a stop flag (`--first`, `--max-paths`, memory); the path
//! count is the same because a reported site is counted once either way.

use super::interp::{Executor, Exit, Finished};
use super::state::State;
use super::{Incomplete, Options, Progress, ViolationKind};
use crate::cancel::CancelToken;
use crate::ipvl::{Loc, Program};
use parking_lot::Mutex;
use rustc_hash::FxHashSet;
use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// What the workers of one run share besides the frontier.
#[derive(Default)]
pub struct Shared {
    reported: Mutex<FxHashSet<(ViolationKind, Loc)>>,
    stop: AtomicBool,
    /// The `par` reduction's fingerprints (`sched::Seen`), one set for every worker.
    pub(super) par_seen: super::sched::Seen,
    /// States held back at joins (`merge`): the siblings of a fork may run on any worker.
    joins: Mutex<super::merge::Joins>,
    /// States merged away, over all workers (they count as paths for `--max-paths`).
    merges: AtomicU64,
}

impl Shared {
    pub fn was_reported(&self, key: &(ViolationKind, Loc)) -> bool {
        self.reported.lock().contains(key)
    }
    pub fn claim_report(&self, key: (ViolationKind, Loc)) -> bool {
        self.reported.lock().insert(key)
    }
    pub fn stop(&self) {
        self.stop.store(true, Ordering::Relaxed)
    }
    pub fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// One deque per worker. `pending` counts states waiting or being run: the run is over when
/// it reaches zero (a state being run may still fork).
struct Frontier {
    queues: Vec<Mutex<VecDeque<State>>>,
    pending: AtomicUsize,
    waiting: AtomicUsize,
}

impl Frontier {
    fn push(&self, w: usize, s: State) {
        self.waiting.fetch_add(1, Ordering::Relaxed);
        self.queues[w].lock().push_back(s);
    }

    fn pop(&self, w: usize) -> Option<State> {
        let n = self.queues.len();
        let own = self.queues[w].lock().pop_back();
        let s = own.or_else(|| (1..n).find_map(|k| self.queues[(w + k) % n].lock().pop_front()))?;
        self.waiting.fetch_sub(1, Ordering::Relaxed);
        Some(s)
    }
}

/// How much a run does on one worker before the others start (`lazy-jobs`): a worker's
/// start-up (its executor's tables, its solver stack) and the cache lines two busy workers
/// pass back and forth cost more than they save in a short run (the first counterexample of
/// Slalom-faulty 10×10 with 5 pits, 112 000 instructions: 72 ms alone, 148 ms with a second
/// worker from the start). Counted in IPVL instructions, so that a loaded machine, which
/// stretches the wall time, does not change the decision; [`HELPER_WAIT`] bounds the wait of
/// a run whose paths spend their time in the solver instead.
pub const HELPER_INSTRUCTIONS: u64 = 250_000;
/// The longest worker 0 runs alone when a state waits for the others (`lazy-jobs`).
pub const HELPER_WAIT: Duration = Duration::from_secs(1);

/// Explores `prog` with `jobs` workers; the caller has set up the timeout. Worker 0 runs on
/// the calling thread; the others start at once, or (`lazy-jobs`) once worker 0 has run
/// [`HELPER_INSTRUCTIONS`] (or [`HELPER_WAIT`]) and a state waits for them, so a short run
/// never starts them.
pub(super) fn run(
    prog: &Program,
    opts: &Options,
    cancel: &CancelToken,
    jobs: usize,
    progress: Option<super::ProgressFn>,
    start: Instant,
) -> Finished {
    // Any worker may report (the one holding the long-running state may be any of them).
    let progress = progress.map(|p| Mutex::new((p, Instant::now())));
    let shared = Shared::default();
    let frontier = Frontier {
        queues: (0..jobs).map(|_| Mutex::new(VecDeque::new())).collect(),
        pending: AtomicUsize::new(1),
        waiting: AtomicUsize::new(0),
    };
    frontier.push(0, State::initial());
    let paths = AtomicU64::new(0);
    let violations = AtomicUsize::new(0);
    let gate = AtomicBool::new(false);
    let results: Vec<Finished> = std::thread::scope(|scope| {
        let (shared, frontier, paths, violations) = (&shared, &frontier, &paths, &violations);
        let progress = &progress;
        // `lazy-jobs`: the helpers' threads start now but wait at `gate` before they build
        // anything (see `helper_may_start`).
        let lazy = opts.fast.lazy_jobs;
        let gate = &gate;
        let mut handles = Vec::new();
        for w in 1..jobs {
            let o = copy(opts);
            let p = progress.as_ref().map(|p| (p, start));
            let g = lazy.then_some((gate, start));
            handles.push(scope.spawn(move || worker(w, prog, &o, cancel, shared, frontier, paths, violations, p, g)));
        }
        let p = progress.as_ref().map(|p| (p, start));
        let g = lazy.then_some((gate, start));
        let mut out = vec![worker(0, prog, opts, cancel, shared, frontier, paths, violations, p, g)];
        for h in handles {
            match h.join() {
                Ok(f) => out.push(f),
                Err(e) => std::panic::resume_unwind(e),
            }
        }
        out
    });
    merge(results)
}

/// A worker's own copy of the options (they hold the progress callback, which stays with the
/// calling thread).
fn copy(o: &Options) -> Options {
    Options {
        max_paths: o.max_paths,
        max_steps: o.max_steps,
        max_depth: o.max_depth,
        max_frontier: o.max_frontier,
        max_memory: o.max_memory,
        timeout: o.timeout,
        first: o.first,
        strategy: o.strategy,
        progress: None,
        trace: o.trace.clone(),
        solver_layers: o.solver_layers,
        jobs: 1,
        par: o.par,
        fast: o.fast,
        merge: o.merge,
    }
}

#[allow(clippy::too_many_arguments)]
fn worker(
    w: usize,
    prog: &Program,
    opts: &Options,
    cancel: &CancelToken,
    shared: &Shared,
    frontier: &Frontier,
    paths: &AtomicU64,
    violations: &AtomicUsize,
    progress: Option<(&Mutex<(super::ProgressFn, Instant)>, Instant)>,
    lazy: Option<(&AtomicBool, Instant)>,
) -> Finished {
    let _stop_on_panic = StopOnPanic(shared);
    if w > 0 {
        if let Some((gate, start)) = lazy {
            if !helper_may_start(gate, start, shared, frontier, paths, violations, progress) {
                return Finished {
                    paths: 0,
                    ended: 0,
                    pruned: 0,
                    reason: None,
                    violations: Vec::new(),
                    stats: super::Stats::default(),
                };
            }
        }
    }
    // Worker 0 opens the gate once the run is long enough and has a state for the others.
    let mut helpers = lazy.filter(|_| w == 0).map(|(gate, start)| (gate, start + HELPER_WAIT));
    crate::term::set_share_pinning(opts.fast.share_pin);
    let mut solver = crate::solver::stack(opts.solver_layers, cancel);
    let mut ex = Executor::new(prog, opts, cancel, &mut solver, None);
    ex.share(shared);
    let mut idle = 0u32;
    loop {
        if ex.stopped() {
            break;
        }
        // At the top, so that an idle worker 0 (the others hold the states) still reports.
        if let Some((m, start)) = progress {
            if let Some(mut g) = m.try_lock().filter(|g| g.1.elapsed() >= Duration::from_millis(200)) {
                g.1 = Instant::now();
                (g.0)(&Progress {
                    paths: paths.load(Ordering::Relaxed),
                    waiting: frontier.waiting.load(Ordering::Relaxed),
                    elapsed: start.elapsed(),
                    violations: violations.load(Ordering::Relaxed),
                });
            }
        }
        let Some(mut st) = frontier.pop(w) else {
            if frontier.pending.load(Ordering::Acquire) == 0 {
                break;
            }
            // Another worker is running a state that may fork: wait a little for it.
            idle = (idle + 1).min(10);
            std::thread::sleep(Duration::from_micros(20 << idle.min(5)));
            continue;
        };
        idle = 0;
        // Worker 0 starts the others once the run is long enough and has a state for them.
        if let Some((gate, at)) = helpers {
            let long = ex.stats().instructions >= HELPER_INSTRUCTIONS || Instant::now() >= at;
            if long && frontier.waiting.load(Ordering::Relaxed) > 0 {
                gate.store(true, Ordering::Release);
                helpers = None;
            }
        }
        if let Some(m) = opts.max_paths {
            if paths.load(Ordering::Relaxed) + shared.merges.load(Ordering::Relaxed) >= m {
                ex.incomplete(Incomplete::MaxPaths(m));
                shared.stop();
                break;
            }
        }
        let (before, vbefore) = (ex.paths, ex.violations.len());
        // A state held at a join stays pending until its group is released.
        let mut ended = false;
        let mut groups = match ex.run_path(&mut st) {
            Exit::Fork(mut other) => {
                let held = shared.joins.lock().held();
                if frontier.waiting.load(Ordering::Relaxed) + held + 2 > opts.max_frontier {
                    ex.incomplete(Incomplete::MaxFrontier(opts.max_frontier));
                    shared.stop();
                    break;
                }
                shared.joins.lock().forked(&mut st, &mut other);
                frontier.pending.fetch_add(1, Ordering::AcqRel);
                frontier.push(w, *other);
                frontier.push(w, st);
                Vec::new()
            }
            Exit::End => {
                ended = true;
                shared.joins.lock().ended(&st)
            }
            Exit::Join => shared.joins.lock().arrived(st).into_iter().collect(),
        };
        // Merge outside the lock; the merged states go on here.
        while let Some(group) = groups.pop() {
            let before = group.len();
            let merged = ex.merge_group(group);
            if let Some(first) = merged.first() {
                let below = first.joins.clone();
                groups.extend(shared.joins.lock().settled(&below, before, merged.len()));
            }
            let folded = before - merged.len();
            shared.merges.fetch_add(folded as u64, Ordering::Relaxed);
            for s in merged.into_iter().rev() {
                frontier.push(w, s);
            }
            frontier.pending.fetch_sub(folded, Ordering::AcqRel);
        }
        // After the released states are queued, so that `pending` never reads 0 too early.
        if ended {
            frontier.pending.fetch_sub(1, Ordering::AcqRel);
        }
        paths.fetch_add(ex.paths - before, Ordering::Relaxed);
        violations.fetch_add(ex.violations.len() - vbefore, Ordering::Relaxed);
    }
    let mut f = ex.finish();
    f.stats.workers = 1;
    f
}

/// A lazy helper's wait (`lazy-jobs`): true once worker 0 opened the gate, or [`HELPER_WAIT`]
/// has passed with a state waiting (worker 0 looks at the clock only between states, and a
/// path that runs long between forks, its time in the solver, would otherwise keep the
/// helpers out for good); false if the run ended first. It reports progress while it waits,
/// for the same reason.
fn helper_may_start(
    gate: &AtomicBool,
    start: Instant,
    shared: &Shared,
    frontier: &Frontier,
    paths: &AtomicU64,
    violations: &AtomicUsize,
    progress: Option<(&Mutex<(super::ProgressFn, Instant)>, Instant)>,
) -> bool {
    loop {
        if shared.stopped() || frontier.pending.load(Ordering::Acquire) == 0 {
            return false;
        }
        let waiting = frontier.waiting.load(Ordering::Relaxed);
        if gate.load(Ordering::Acquire) || (start.elapsed() >= HELPER_WAIT && waiting > 0) {
            return true;
        }
        if let Some((m, start)) = progress {
            if let Some(mut g) = m.try_lock().filter(|g| g.1.elapsed() >= Duration::from_millis(200)) {
                g.1 = Instant::now();
                (g.0)(&Progress {
                    paths: paths.load(Ordering::Relaxed),
                    waiting,
                    elapsed: start.elapsed(),
                    violations: violations.load(Ordering::Relaxed),
                });
            }
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Stops every worker when this one panics: the others would otherwise wait for ever on the
/// states it held (`pending` never reaches 0), and the panic would never reach the caller.
struct StopOnPanic<'a>(&'a Shared);

impl Drop for StopOnPanic<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.0.stop();
        }
    }
}

/// One result from the workers': sums, the first reason (by worker), violations by location.
fn merge(results: Vec<Finished>) -> Finished {
    let mut it = results.into_iter();
    let Some(mut acc) = it.next() else { unreachable!("at least one worker") };
    for f in it {
        acc.paths += f.paths;
        acc.ended += f.ended;
        acc.pruned += f.pruned;
        if acc.reason.is_none() {
            acc.reason = f.reason;
        }
        acc.violations.extend(f.violations);
        acc.stats.instructions += f.stats.instructions;
        acc.stats.forks += f.stats.forks;
        acc.stats.interleavings_pruned += f.stats.interleavings_pruned;
        acc.stats.merges += f.stats.merges;
        acc.stats.merges_declined += f.stats.merges_declined;
        acc.stats.merges_skipped += f.stats.merges_skipped;
        acc.stats.workers += f.stats.workers;
        acc.stats.solver.add(&f.stats.solver);
    }
    // Discovery order depends on scheduling; source order does not.
    acc.violations.sort_by_key(|v| (v.loc.file, v.loc.line, v.loc.col, v.loc.start, v.kind));
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A worker that panics stops the others (they would wait for its states for ever).
    #[test]
    fn a_panicking_worker_stops_the_run() {
        let shared = Shared::default();
        std::thread::scope(|scope| {
            let h = scope.spawn(|| {
                let _guard = StopOnPanic(&shared);
                panic!("a worker's bug");
            });
            assert!(h.join().is_err());
        });
        assert!(shared.stopped());
        let calm = Shared::default();
        drop(StopOnPanic(&calm));
        assert!(!calm.stopped(), "a worker that ends normally stops no one");
    }
}
