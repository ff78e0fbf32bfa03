//! SEECER, the symbolic execution engine for IPVL (paper §III-D).
//!
//! Three parts with narrow interfaces, as in KLEE: the [`searcher`] picks the next state, the
//! interpreter (`interp`) runs a state until it ends or forks, and the [`crate::solver`] stack
//! answers feasibility queries. [`run`] wires them together and returns a [`RunResult`]; it
//! does no I/O (progress goes to a callback).

mod builtins;
pub mod format;
pub use builtins::{format_string, BUILTINS};
mod interp;
pub mod searcher;
pub mod state;
mod strings;
pub mod value;

use crate::cancel::{CancelToken, StopReason};
use crate::ipvl::{Loc, Program};
use crate::solver::{Solver, SolverStats};
use crate::term::Const;
use std::time::{Duration, Instant};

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
}

impl ViolationKind {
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
    /// Terminated paths: end of program, pruned by `assume`, or cut by a violation.
    pub paths: u64,
    pub time: Duration,
    /// Why exploration was incomplete (a bound, a cancellation, a solver `unknown`), if it was.
    pub reason: Option<String>,
    pub violations: Vec<Violation>,
    pub stats: Stats,
}

#[derive(Clone, Debug, Default)]
pub struct Stats {
    pub instructions: u64,
    pub forks: u64,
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

pub struct Options {
    pub max_paths: Option<u64>,
    /// Instructions per path; a path that runs longer is cut (verdict `unknown`).
    pub max_steps: u64,
    pub timeout: Option<f64>,
    /// Stop at the first violation (the paper's behaviour).
    pub first: bool,
    pub strategy: Strategy,
    pub progress: Option<ProgressFn>,
    /// A function whose calls are recorded for violation traces (for plans: `perform`).
    pub trace: Option<String>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            max_paths: None,
            max_steps: 1_000_000,
            timeout: None,
            first: false,
            strategy: Strategy::Dfs,
            progress: None,
            trace: None,
        }
    }
}

/// Explores every path of `prog` with the default solver stack.
pub fn run(prog: &Program, opts: Options, cancel: &CancelToken) -> RunResult {
    let mut solver = crate::solver::default_solver(cancel);
    run_with(prog, opts, cancel, &mut solver)
}

/// Explores every path of `prog`, asking `solver` the feasibility questions.
pub fn run_with(prog: &Program, mut opts: Options, cancel: &CancelToken, solver: &mut dyn Solver) -> RunResult {
    let start = Instant::now();
    if let Some(t) = opts.timeout {
        cancel.stop_after(t);
    }
    let mut progress = opts.progress.take();
    let mut searcher = opts.strategy.make();
    let mut ex = interp::Executor::new(prog, &opts, cancel, solver);
    searcher.push(state::State::initial());
    let mut last_progress = Instant::now();
    while let Some(mut st) = searcher.pop() {
        if ex.stopped() {
            break;
        }
        if let Some(m) = opts.max_paths {
            if ex.paths >= m {
                ex.incomplete(format!("max-paths: the bound of {m} paths was reached"));
                break;
            }
        }
        if let interp::Exit::Fork(other) = ex.run_path(&mut st) {
            searcher.push(*other);
            searcher.push(st);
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
    if cancel.is_cancelled() && ex.reason.is_none() {
        ex.incomplete(match cancel.reason() {
            Some(StopReason::Timeout) => format!("timeout: the run took longer than {} s", opts.timeout.unwrap_or(0.0)),
            _ => "cancelled".to_string(),
        });
    }
    let finished = ex.finish();
    let verdict = if !finished.violations.is_empty() {
        Verdict::Violated
    } else if finished.reason.is_some() {
        Verdict::Unknown
    } else {
        Verdict::Verified
    };
    RunResult {
        verdict,
        paths: finished.paths,
        time: start.elapsed(),
        reason: finished.reason,
        violations: finished.violations,
        stats: finished.stats,
    }
}
