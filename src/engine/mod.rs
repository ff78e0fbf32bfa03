//! SEECER, the symbolic execution engine for IPVL (paper §III-D).
//!
//! Three parts with narrow interfaces, as in KLEE: the [`searcher`] picks the next state, the
//! interpreter (`interp`) runs a state until it ends or forks, and the [`crate::solver`] stack
//! answers feasibility queries. [`run`] wires them together and returns a [`RunResult`]; it
//! does no I/O (progress goes to a callback).

mod builtins;
pub mod cells;
mod chars;
mod diagnostic;
pub mod env;
pub mod fast;
pub mod float_ops;
pub mod floats;
pub mod format;
pub use builtins::{format_string, BUILTINS};
mod interp;
pub mod memory;
pub mod merge;
mod numbers;
pub use memory::{peak_bytes, reset_peak};
pub mod observer;
mod parallel;
pub mod por;
pub mod profile;
mod resolved;
pub mod sched;
pub mod searcher;
pub mod state;
mod strings;
pub mod value;

use crate::cancel::{CancelToken, StopReason};
use crate::ipvl::{Loc, Program};
use crate::solver::{Solver, SolverStats};
use crate::term::{Const, Term};
use std::fmt;
use std::time::{Duration, Instant};

pub use merge::{default_merge, MergeMode};
pub use observer::{Observer, PathEnd, PathId, RecordingObserver};
pub use searcher::Strategy;

/// The kinds of violation: user assertions and the generic ones every run checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ViolationKind {
    Assert,
    DivisionByZero,
    TypeError,
    UndefinedVariable,
    UnknownFunction,
    Arity,
    /// `(error …)` in a plan, or `error(…)` in IPVL.
    Error,
    /// An operation seecer cannot model on this path (e.g. a symbolic list index).
    Unsupported,
    /// A CRAM plan failure (`fail`, `try-in-order`'s `composite-failure`) that no handler
    /// took: `unhandled_failure(…)` in IPVL.
    UnhandledFailure,
}

impl ViolationKind {
    /// Every kind, in declaration order (for documentation checks and tools). The exhaustive
    /// `match` in `as_str`'s unit test fails to compile when a kind is added and not listed.
    pub const ALL: [ViolationKind; 9] = [
        ViolationKind::Assert,
        ViolationKind::DivisionByZero,
        ViolationKind::TypeError,
        ViolationKind::UndefinedVariable,
        ViolationKind::UnknownFunction,
        ViolationKind::Arity,
        ViolationKind::Error,
        ViolationKind::Unsupported,
        ViolationKind::UnhandledFailure,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            ViolationKind::Assert => "assert",
            ViolationKind::DivisionByZero => "division-by-zero",
            ViolationKind::TypeError => "type-error",
            ViolationKind::UndefinedVariable => "undefined-variable",
            ViolationKind::UnknownFunction => "unknown-function",
            ViolationKind::Arity => "arity",
            ViolationKind::Error => "error",
            ViolationKind::Unsupported => "unsupported",
            ViolationKind::UnhandledFailure => "unhandled-failure",
        }
    }
}

#[cfg(test)]
mod kind_tests {
    use super::ViolationKind;

    #[test]
    fn all_lists_every_kind_once() {
        for (i, k) in ViolationKind::ALL.iter().enumerate() {
            // Exhaustive: a new kind does not compile until it gets a position here and in ALL.
            let pos = match k {
                ViolationKind::Assert => 0,
                ViolationKind::DivisionByZero => 1,
                ViolationKind::TypeError => 2,
                ViolationKind::UndefinedVariable => 3,
                ViolationKind::UnknownFunction => 4,
                ViolationKind::Arity => 5,
                ViolationKind::Error => 6,
                ViolationKind::Unsupported => 7,
                ViolationKind::UnhandledFailure => 8,
            };
            assert_eq!(pos, i, "{k:?}");
        }
    }
}

/// One entry of a violation's call stack, innermost first.
#[derive(Clone, Debug, PartialEq)]
pub struct StackEntry {
    pub function: String,
    pub loc: Loc,
}

#[derive(Clone, Debug)]
pub struct Violation {
    pub kind: ViolationKind,
    pub loc: Loc,
    pub message: String,
    /// Every `sym` of the program (and repeated executions as `name#k`) with its value.
    pub counterexample: Vec<(String, Const)>,
    pub stack: Vec<StackEntry>,
    /// The calls of the traced function (see [`Options::trace`]) on the violating path, with
    /// their values under the counterexample; the last one may still be running (no result).
    pub trace: Vec<state::TraceEvent>,
    /// The condition under which the violation happens: the path condition at the failing
    /// instruction, conjoined with the failure (`not ok` for an assertion). Print it with
    /// [`Term::to_lisp`], which bounds its size.
    pub condition: Term,
    /// The global variables at the failing instruction with their values under the
    /// counterexample (sorted by Lisp name; print names with `Program::source_name`).
    pub globals: Vec<(crate::ipvl::Name, value::Value)>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Verified,
    Violated,
    Unknown,
}

impl Verdict {
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Verified => "verified",
            Verdict::Violated => "violated",
            Verdict::Unknown => "unknown",
        }
    }
}

#[derive(Clone, Debug)]
pub struct RunResult {
    pub verdict: Verdict,
    /// Terminated paths: end of program, pruned by `assume`, or cut by a violation; with
    /// merging, plus the states merged away (`stats.merges`), so that the count stays
    /// comparable with a run without merging. It is that run's count exactly when no merged
    /// state forks again; otherwise an estimate (a merged state that forks may stand for
    /// fewer or more paths of the unmerged run). The states explored to their end are
    /// `paths - stats.merges`.
    pub paths: u64,
    pub time: Duration,
    /// Why exploration was incomplete (a bound, a cancellation, a solver `unknown`), if it was.
    pub reason: Option<Incomplete>,
    /// Verified only because `assume` pruned every path: no path reached the end of the
    /// program, none was cut by a violation, at least one was pruned, and exploration was
    /// complete. Editors show a warning: such a plan proves nothing.
    pub vacuous: bool,
    pub violations: Vec<Violation>,
    pub stats: Stats,
}

/// Why a run did not explore every path. `Display` gives the `reason` text of the reports,
/// which starts with the bound's option name (`max-steps: …`).
#[derive(Clone, Debug, PartialEq)]
pub enum Incomplete {
    /// `--timeout`, in seconds.
    Timeout(f64),
    /// `--max-paths`: the bound that was reached.
    MaxPaths(u64),
    /// `--max-steps`: a path ran longer than this many instructions.
    MaxSteps(u64),
    /// `--max-depth`: a call stack grew deeper than this.
    MaxDepth(usize),
    /// `--max-memory`, in bytes: the process's resident memory passed it.
    MaxMemory(u64),
    /// `--max-frontier`: more paths than this were waiting.
    MaxFrontier(usize),
    /// Stopped through the [`CancelToken`].
    Cancelled,
    /// Z3 answered `unknown`; its reason.
    SolverUnknown(String),
}

impl fmt::Display for Incomplete {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Incomplete::Timeout(s) => write!(f, "timeout: the run took longer than {s} s"),
            Incomplete::MaxPaths(n) => write!(f, "max-paths: the bound of {n} paths was reached"),
            Incomplete::MaxSteps(n) => write!(f, "max-steps: a path ran longer than {n} instructions"),
            Incomplete::MaxDepth(n) => write!(f, "max-depth: a call stack grew deeper than {n} calls"),
            Incomplete::MaxMemory(b) => {
                write!(f, "max-memory: the process used more than {} MiB", b / (1024 * 1024))
            }
            Incomplete::MaxFrontier(n) => write!(f, "max-frontier: more than {n} paths were waiting"),
            Incomplete::Cancelled => write!(f, "cancelled"),
            Incomplete::SolverUnknown(why) => write!(f, "solver: Z3 answered unknown ({why})"),
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct Stats {
    pub instructions: u64,
    pub forks: u64,
    /// States at a `par`/`pursue`/`try-all` decision not explored because an equal one was
    /// (`sched.rs`): the interleavings the reduction saved.
    pub interleavings_pruned: u64,
    /// States merged into another at a join (`--merge`): each is a path that was not
    /// explored on its own. [`RunResult::paths`] counts them.
    pub merges: u64,
    /// Pairs of states at a join that were not merged (see `merge::states::Declined`).
    pub merges_declined: u64,
    /// Of `merges_declined`, the pairs declined by the variable that stopped them at an
    /// earlier join alone, without comparing the whole states again (`merge/group.rs`).
    pub merges_skipped: u64,
    /// Workers that explored paths: 1 on one thread; with `--jobs N` and `lazy-jobs`, the
    /// others start only in a run that lasts (`parallel::HELPER_INSTRUCTIONS`).
    pub workers: u64,
    pub solver: SolverStats,
}

/// A snapshot for progress displays.
#[derive(Clone, Debug)]
pub struct Progress {
    pub paths: u64,
    pub waiting: usize,
    pub elapsed: Duration,
    pub violations: usize,
}

/// A progress callback, called a few times a second.
pub type ProgressFn = Box<dyn FnMut(&Progress) + Send>;

/// How a run is bounded and reported. Build it with `Options::default()` and the setters (or
/// struct update syntax), so new options break no caller.
pub struct Options {
    pub max_paths: Option<u64>,
    /// Instructions per path; a path that runs longer is cut (verdict `unknown`).
    pub max_steps: u64,
    /// Call-stack depth per path; a deeper call cuts the path (verdict `unknown`). Bounds the
    /// memory of a runaway recursion (a frame costs a few KB).
    pub max_depth: usize,
    /// Waiting states; more stop the run (verdict `unknown`). Bounds a breadth-first frontier.
    pub max_frontier: usize,
    /// Resident memory of the process in bytes, polled every few thousand instructions; more
    /// stop the run (verdict `unknown`). Only where `/proc/self/statm` exists (Linux).
    pub max_memory: u64,
    pub timeout: Option<f64>,
    /// Stop at the first violation (the paper's behaviour).
    pub first: bool,
    pub strategy: Strategy,
    pub progress: Option<ProgressFn>,
    /// A function whose calls are recorded for violation traces (for plans: `perform`).
    pub trace: Option<String>,
    /// The solver layers [`run`] stacks in front of Z3.
    pub solver_layers: crate::solver::Layers,
    /// Worker threads [`run`] explores with (depth-first only; 1 explores sequentially).
    pub jobs: usize,
    /// How `par`, `pursue` and `try-all` branches are scheduled (`--par all|one`).
    pub par: sched::ParMode,
    /// The interpreter's fast paths (`--fast-paths`).
    pub fast: fast::FastPaths,
    /// State merging at the joins of symbolic branches (`--merge off|always|auto`).
    pub merge: MergeMode,
}

/// The default number of workers: `SEECER_JOBS` if set (how the differential suites run with
/// one and with several), else the machine's cores.
pub fn default_jobs() -> usize {
    std::env::var("SEECER_JOBS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, MAX_JOBS)
}

/// The most workers a run starts (`--jobs`, `SEECER_JOBS`, [`Options::jobs`]): each has its own
/// Z3 context, about 15 MB before it explores anything, so a thousand workers asked for by
/// mistake took 14.6 GB before the memory bound was looked at.
pub const MAX_JOBS: usize = 64;

/// Default bounds: generous for real plans, and together well under the machine's memory.
pub const DEFAULT_MAX_STEPS: u64 = 1_000_000;
pub const DEFAULT_MAX_DEPTH: usize = 100_000;
pub const DEFAULT_MAX_FRONTIER: usize = 100_000;
pub const DEFAULT_MAX_MEMORY: u64 = 4 << 30;

impl Default for Options {
    fn default() -> Self {
        Options {
            max_paths: None,
            max_steps: DEFAULT_MAX_STEPS,
            max_depth: DEFAULT_MAX_DEPTH,
            max_frontier: DEFAULT_MAX_FRONTIER,
            max_memory: DEFAULT_MAX_MEMORY,
            timeout: None,
            first: false,
            strategy: Strategy::Dfs,
            progress: None,
            trace: None,
            solver_layers: crate::solver::Layers::default(),
            jobs: default_jobs(),
            par: sched::ParMode::All,
            fast: fast::FastPaths::default(),
            merge: default_merge(),
        }
    }
}

impl Options {
    pub fn par(mut self, mode: sched::ParMode) -> Self {
        self.par = mode;
        self
    }
    pub fn max_paths(mut self, n: Option<u64>) -> Self {
        self.max_paths = n;
        self
    }
    pub fn max_steps(mut self, n: u64) -> Self {
        self.max_steps = n;
        self
    }
    pub fn max_depth(mut self, n: usize) -> Self {
        self.max_depth = n;
        self
    }
    pub fn max_frontier(mut self, n: usize) -> Self {
        self.max_frontier = n;
        self
    }
    pub fn max_memory(mut self, bytes: u64) -> Self {
        self.max_memory = bytes;
        self
    }
    pub fn timeout(mut self, secs: Option<f64>) -> Self {
        self.timeout = secs;
        self
    }
    pub fn first(mut self, first: bool) -> Self {
        self.first = first;
        self
    }
    pub fn strategy(mut self, s: Strategy) -> Self {
        self.strategy = s;
        self
    }
    pub fn progress(mut self, p: Option<ProgressFn>) -> Self {
        self.progress = p;
        self
    }
    pub fn trace(mut self, f: Option<String>) -> Self {
        self.trace = f;
        self
    }
    pub fn solver_layers(mut self, l: crate::solver::Layers) -> Self {
        self.solver_layers = l;
        self
    }
    pub fn merge(mut self, m: MergeMode) -> Self {
        self.merge = m;
        self
    }
    pub fn jobs(mut self, n: usize) -> Self {
        self.jobs = n.clamp(1, MAX_JOBS);
        self
    }
    pub fn fast(mut self, f: fast::FastPaths) -> Self {
        self.fast = f;
        self
    }
}

/// Explores every path of `prog` with the options' solver stack, on `opts.jobs` workers.
pub fn run(prog: &Program, mut opts: Options, cancel: &CancelToken) -> RunResult {
    opts.jobs = opts.jobs.clamp(1, MAX_JOBS);
    let optimized = opts.fast.optimize.then(|| opts.fast.optimized(prog, opts.trace.as_deref()));
    let prog = optimized.as_ref().unwrap_or(prog);
    // `run_observed` must not optimise it again.
    opts.fast.optimize = false;
    if opts.jobs > 1 && opts.strategy == Strategy::Dfs {
        let start = Instant::now();
        let _watch = cancel.watch_memory(opts.max_memory, memory::resident_bytes);
        if let Some(t) = opts.timeout {
            cancel.stop_after(t);
        }
        let progress = opts.progress.take();
        let finished = parallel::run(prog, &opts, cancel, opts.jobs, progress, start);
        return conclude(finished, &opts, cancel, start);
    }
    crate::term::set_share_pinning(opts.fast.share_pin);
    let mut solver = crate::solver::stack(opts.solver_layers, cancel);
    run_with(prog, opts, cancel, &mut solver)
}

/// Explores every path of `prog`, asking `solver` the feasibility questions.
pub fn run_with(prog: &Program, opts: Options, cancel: &CancelToken, solver: &mut dyn Solver) -> RunResult {
    run_observed(prog, opts, cancel, solver, None)
}

/// Explores every path of `prog`, reporting each instruction, fork and path end to `observer`
/// (KLEE's event hooks). Without an observer this is [`run_with`].
pub fn run_observed(
    prog: &Program,
    mut opts: Options,
    cancel: &CancelToken,
    solver: &mut dyn Solver,
    mut observer: Option<&mut dyn Observer>,
) -> RunResult {
    // Reborrow both trait objects for the executor's one lifetime.
    let observer: Option<&mut dyn Observer> = match observer {
        Some(ref mut o) => Some(&mut **o),
        None => None,
    };
    let solver: &mut dyn Solver = &mut *solver;
    let optimized = opts.fast.optimize.then(|| opts.fast.optimized(prog, opts.trace.as_deref()));
    let prog = optimized.as_ref().unwrap_or(prog);
    let start = Instant::now();
    if let Some(t) = opts.timeout {
        cancel.stop_after(t);
    }
    let _watch = cancel.watch_memory(opts.max_memory, memory::resident_bytes);
    let mut progress = opts.progress.take();
    let mut searcher = opts.strategy.make();
    let mut ex = interp::Executor::new(prog, &opts, cancel, solver, observer);
    let mut joins = merge::Joins::default();
    searcher.push(state::State::initial());
    let mut last_progress = Instant::now();
    // A state is waiting in the searcher, running, or held at a join; the last resort
    // (`drain_one`) is for a held group whose siblings were lost, which the counting rules out.
    while let Some(mut st) = searcher.pop().or_else(|| {
        let group = joins.drain_one()?;
        let mut it = group.into_iter();
        let first = it.next();
        for s in it {
            searcher.push(s);
        }
        first
    }) {
        if ex.stopped() {
            break;
        }
        if let Some(m) = opts.max_paths {
            if ex.paths + ex.stats().merges >= m {
                ex.incomplete(Incomplete::MaxPaths(m));
                break;
            }
        }
        let groups = match ex.run_path(&mut st) {
            interp::Exit::Fork(mut other) => {
                if searcher.len() + joins.held() + 2 > opts.max_frontier {
                    ex.incomplete(Incomplete::MaxFrontier(opts.max_frontier));
                    break;
                }
                joins.forked(&mut st, &mut other);
                searcher.push(*other);
                searcher.push(st);
                Vec::new()
            }
            interp::Exit::End => joins.ended(&st),
            interp::Exit::Join => joins.arrived(st).into_iter().collect(),
        };
        // Complete groups merge and go on; merging may complete no further group (the merged
        // states are live at the joins below), but `settled` says so if it does.
        let mut groups = groups;
        while let Some(group) = groups.pop() {
            let before = group.len();
            let merged = ex.merge_group(group);
            if let Some(first) = merged.first() {
                groups.extend(joins.settled(&first.joins.clone(), before, merged.len()));
            }
            for s in merged.into_iter().rev() {
                searcher.push(s);
            }
        }
        if let Some(p) = progress.as_mut() {
            if last_progress.elapsed() >= Duration::from_millis(200) {
                last_progress = Instant::now();
                p(&Progress {
                    paths: ex.paths,
                    waiting: searcher.len(),
                    elapsed: start.elapsed(),
                    violations: ex.violations.len(),
                });
            }
        }
    }
    drop(searcher);
    conclude(ex.finish(), &opts, cancel, start)
}

/// The run's result from what the executor (or the workers) found.
fn conclude(mut finished: interp::Finished, opts: &Options, cancel: &CancelToken, start: Instant) -> RunResult {
    finished.stats.workers = finished.stats.workers.max(1);
    if cancel.is_cancelled() && finished.reason.is_none() {
        finished.reason = Some(match cancel.reason() {
            Some(StopReason::Timeout) => Incomplete::Timeout(opts.timeout.unwrap_or(0.0)),
            Some(StopReason::Memory) => Incomplete::MaxMemory(opts.max_memory),
            _ => Incomplete::Cancelled,
        });
    }
    let verdict = if !finished.violations.is_empty() {
        Verdict::Violated
    } else if finished.reason.is_some() {
        Verdict::Unknown
    } else {
        Verdict::Verified
    };
    let vacuous = verdict == Verdict::Verified && finished.ended == 0 && finished.pruned > 0;
    RunResult {
        verdict,
        paths: finished.paths + finished.stats.merges,
        time: start.elapsed(),
        reason: finished.reason,
        vacuous,
        violations: finished.violations,
        stats: finished.stats,
    }
}
