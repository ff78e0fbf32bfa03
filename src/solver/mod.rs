//! The solver stack: path conditions, the query interface the engine sees, and the backends
//! behind it. The engine asks one question, "is `pc ∧ q` satisfiable, and if so give me a
//! model", through [`Solver`]; the layers answer it as cheaply as they can, each one a
//! [`Solver`] wrapping the next (KLEE's solver chain), each one switchable ([`Layers`]):
//! [`ModelReuse`] (is the candidate model already a witness?), [`Decide`] (the domain layer's
//! decision, memoised, before anything else is built), [`Independence`] (only the
//! constraints sharing variables with the query), [`Caches`] (query cache and counterexample
//! cache), [`Domain`] (enumeration over a few bounded variables), [`Fd`] (backtracking search
//! over many bounded variables, with a budget), then [`Z3Solver`] (incremental:
//! it keeps the current path's constraints asserted and only pushes and pops the difference;
//! optionally it names each constraint so that an `unsat` answer comes with a core).

mod cache;
mod decide;
mod domain;
mod fd;
mod fd_memo;
mod independence;
mod intervals;
mod list;
mod model_eval;
pub mod summary;
mod vars;
mod z3backend;

pub use cache::Caches;
pub use decide::Decide;
pub use domain::Domain;
pub use fd::Fd;
pub use independence::Independence;
pub use z3backend::{LazyZ3, Z3Solver};

use crate::term::{eval_bool, Model, Term};
use std::sync::{Arc, OnceLock};
use summary::Summary;

/// A path condition: a persistent stack of Boolean constraints. Forking shares the prefix.
#[derive(Clone, Default)]
pub struct PathCond(Option<Arc<PcNode>>);

struct PcNode {
    c: Term,
    parent: PathCond,
    len: usize,
    /// The condition's [`Summary`], made on first use from the parent's (so each node's is
    /// computed once, however many queries ask).
    summary: OnceLock<Arc<Summary>>,
    /// A slice made by [`PathCond::slice`]: its summary is the whole condition's.
    slice: bool,
}

impl PathCond {
    pub fn new() -> PathCond {
        PathCond(None)
    }

    /// `self ∧ c`. Trivially true constraints are not recorded.
    pub fn and(&self, c: Term) -> PathCond {
        if c.as_bool() == Some(true) {
            return self.clone();
        }
        let len = self.len() + 1;
        PathCond(Some(Arc::new(PcNode { c, parent: self.clone(), len, summary: OnceLock::new(), slice: false })))
    }

    /// The condition's summary (per-variable bounds, relations and constraints). Each node's is
    /// made once, from its parent's: the nodes up to the nearest one that has a summary are
    /// summarised oldest first (no recursion; a path condition can be long).
    pub fn summary(&self) -> Arc<Summary> {
        let mut todo: Vec<&PcNode> = Vec::new();
        let mut base: Option<Arc<Summary>> = None;
        let mut cur = &self.0;
        while let Some(n) = cur {
            if let Some(s) = n.summary.get() {
                base = Some(s.clone());
                break;
            }
            todo.push(n);
            cur = &n.parent.0;
        }
        let mut s = base.unwrap_or_default();
        for n in todo.iter().rev() {
            s = Arc::new(s.with(n.len, &n.c));
            // Another thread may have made the same summary meanwhile; either is right.
            let _ = n.summary.set(s.clone());
        }
        s
    }

    /// The sub-condition of `cs` (constraints of `self`, oldest first), which must hold every
    /// constraint of `self` that shares a variable with one of them (constraint independence's
    /// slice). Its summary is `self`'s: for the variables of the slice, which are the only
    /// ones a query on it mentions, the two summaries say the same.
    pub fn slice(&self, cs: &[Term]) -> PathCond {
        let Some((last, init)) = cs.split_last() else { return PathCond::new() };
        let mut sub = PathCond::new();
        for c in init {
            sub = sub.and(c.clone());
        }
        let summary = OnceLock::new();
        let _ = summary.set(self.summary());
        let len = sub.len() + 1;
        PathCond(Some(Arc::new(PcNode { c: last.clone(), parent: sub, len, summary, slice: true })))
    }

    /// Whether this condition is a slice ([`PathCond::slice`]): its summary then describes the
    /// condition it was cut from.
    pub fn is_slice(&self) -> bool {
        self.0.as_ref().is_some_and(|n| n.slice)
    }

    pub fn len(&self) -> usize {
        self.0.as_ref().map_or(0, |n| n.len)
    }

    /// The identity of this condition's newest node (0 for the empty one): conditions with
    /// equal ids are equal (used by the server's coverage to count distinct conditions).
    pub fn node_id(&self) -> usize {
        self.0.as_ref().map_or(0, |n| Arc::as_ptr(n) as usize)
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_none()
    }

    /// The newest constraint and the condition before it (for state merging's common prefix).
    pub fn split_last(&self) -> Option<(&Term, &PathCond)> {
        self.0.as_ref().map(|n| (&n.c, &n.parent))
    }

    /// The constraints, oldest first.
    pub fn to_vec(&self) -> Vec<Term> {
        let mut v = Vec::with_capacity(self.len());
        let mut cur = &self.0;
        while let Some(n) = cur {
            v.push(n.c.clone());
            cur = &n.parent.0;
        }
        v.reverse();
        v
    }

    /// The constraints, newest first (no allocation).
    pub fn iter(&self) -> impl Iterator<Item = &Term> {
        let mut cur = &self.0;
        std::iter::from_fn(move || {
            let n = cur.as_ref()?;
            cur = &n.parent.0;
            Some(&n.c)
        })
    }

    /// The conjunction as a single term.
    pub fn conjunction(&self) -> Term {
        self.to_vec().iter().fold(Term::bool(true), |acc, c| Term::and(&acc, c))
    }
}

impl Drop for PcNode {
    // Unlink iteratively: a long path condition would otherwise drop recursively.
    fn drop(&mut self) {
        let mut next = self.parent.0.take();
        while let Some(n) = next {
            match Arc::try_unwrap(n) {
                Ok(mut node) => next = node.parent.0.take(),
                Err(_) => break,
            }
        }
    }
}

/// The answer to a satisfiability query.
#[derive(Clone, Debug)]
pub enum SatResult {
    Sat(Arc<Model>),
    Unsat,
    /// The solver gave up (timeout, interrupt, incompleteness); the reason says why.
    Unknown(String),
}

/// Statistics every layer contributes to.
#[derive(Clone, Debug, Default)]
pub struct SolverStats {
    /// Queries the engine made.
    pub queries: u64,
    /// Queries answered from a model without calling Z3.
    pub model_hits: u64,
    /// Calls to Z3's `check`.
    pub z3_checks: u64,
    pub z3_time: std::time::Duration,
    /// Queries the domain layer answered `unsat` / `sat`.
    pub domain_unsat: u64,
    pub domain_sat: u64,
    /// Queries the finite-domain search answered `sat` / `unsat`, and those it passed on
    /// (outside its scope, undefined somewhere, or over its budget).
    pub fd_sat: u64,
    pub fd_unsat: u64,
    pub fd_passed: u64,
    /// Queries independence sent on with fewer constraints, and the constraints it dropped.
    pub sliced: u64,
    pub dropped: u64,
    /// Queries answered by the query cache, and by the counterexample cache.
    pub query_cache_hits: u64,
    pub cex_unsat_hits: u64,
    pub cex_sat_hits: u64,
    /// Queries the decide layer answered `unsat` / `sat`, and its scans reused from the memo.
    pub decide_unsat: u64,
    pub decide_sat: u64,
    pub decide_memo_hits: u64,
    /// Queries the interval layer answered `unsat` (it answers nothing else).
    pub interval_unsat: u64,
}

impl SolverStats {
    /// Adds another solver's counts (the workers of a parallel run).
    pub fn add(&mut self, o: &SolverStats) {
        self.queries += o.queries;
        self.model_hits += o.model_hits;
        self.z3_checks += o.z3_checks;
        self.z3_time += o.z3_time;
        self.domain_unsat += o.domain_unsat;
        self.domain_sat += o.domain_sat;
        self.fd_sat += o.fd_sat;
        self.fd_unsat += o.fd_unsat;
        self.fd_passed += o.fd_passed;
        self.sliced += o.sliced;
        self.dropped += o.dropped;
        self.query_cache_hits += o.query_cache_hits;
        self.cex_unsat_hits += o.cex_unsat_hits;
        self.cex_sat_hits += o.cex_sat_hits;
        self.decide_unsat += o.decide_unsat;
        self.decide_sat += o.decide_sat;
        self.decide_memo_hits += o.decide_memo_hits;
        self.interval_unsat += o.interval_unsat;
    }

    /// Queries some layer answered before Z3.
    pub fn without_z3(&self) -> u64 {
        self.queries.saturating_sub(self.z3_checks)
    }
}

/// A satisfiability oracle for `pc ∧ q`.
pub trait Solver {
    /// Is `pc ∧ q` satisfiable? `hint` is a model known to satisfy `pc` (or `None`).
    fn check(&mut self, pc: &PathCond, q: &Term, hint: Option<&Arc<Model>>) -> SatResult;
    fn stats(&self) -> SolverStats;
    /// After an `Unsat` answer: term ids of constraints (and possibly `q`) that are already
    /// unsatisfiable together, if this solver knows such a core. Taken once.
    fn take_core(&mut self) -> Option<Vec<u64>> {
        None
    }
}

impl<S: Solver + ?Sized> Solver for Box<S> {
    fn check(&mut self, pc: &PathCond, q: &Term, hint: Option<&Arc<Model>>) -> SatResult {
        (**self).check(pc, q, hint)
    }
    fn stats(&self) -> SolverStats {
        (**self).stats()
    }
    fn take_core(&mut self) -> Option<Vec<u64>> {
        (**self).take_core()
    }
}

/// Which layers of the stack are on. Every layer answers only what it can prove, so each
/// combination gives the same verdicts; they differ in how many queries reach Z3.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layers {
    pub domain: bool,
    pub independence: bool,
    pub query_cache: bool,
    pub cex_cache: bool,
    /// Z3 names each path constraint so that `unsat` comes with a core (for the cex cache).
    pub cores: bool,
    /// The finite-domain path: Z3 configured for linear integer arithmetic while every term
    /// is one (`Z3Solver::with_options`), the general configuration after.
    pub lia: bool,
    /// The domain layer's decision first, memoised per disjunct and summary entries
    /// ([`Decide`]); the domain layer itself is then not built (it would find nothing more).
    /// It is the domain reasoning, moved: with `domain` off it is not built either, so
    /// `all,-domain` measures the stack without finite-domain enumeration.
    pub decide: bool,
    /// Backtracking search over the bounded variables of a query ([`Fd`]), before Z3.
    pub fd: bool,
    /// The counterexample cache's model checks made cheap ([`Caches`]): a stored model
    /// remembers the constraint that refuted it and is not evaluated again on a query that
    /// contains it; the others are evaluated by compiled code.
    pub cex_fast: bool,
    /// The fd layer leaves the path's bounds out of its set-up: they hold on every tuple of
    /// the intervals they make ([`Fd`]).
    pub fd_setup: bool,
    /// Z3's context and solver are made at the first query that reaches Z3 ([`LazyZ3`]),
    /// not when the stack is: a run (or a `--jobs` worker) that Z3 never sees pays nothing.
    pub lazy_z3: bool,
    /// Queries false on every point of their variables' bounds answered `unsat` before the
    /// finite-domain search and Z3 ([`intervals::Intervals`]): float side conditions over
    /// products of bounded integers, which Z3 may never decide.
    pub intervals: bool,
}

impl Layers {
    pub const NAMES: [&'static str; 12] = [
        "domain",
        "independence",
        "query-cache",
        "cex-cache",
        "cores",
        "lia",
        "decide",
        "fd",
        "cex-fast",
        "fd-setup",
        "lazy-z3",
        "intervals",
    ];

    pub fn all() -> Layers {
        Layers {
            domain: true,
            independence: true,
            query_cache: true,
            cex_cache: true,
            cores: true,
            lia: true,
            decide: true,
            fd: true,
            cex_fast: true,
            fd_setup: true,
            lazy_z3: true,
            intervals: true,
        }
    }
    pub fn none() -> Layers {
        Layers {
            domain: false,
            independence: false,
            query_cache: false,
            cex_cache: false,
            cores: false,
            lia: false,
            decide: false,
            fd: false,
            cex_fast: false,
            fd_setup: false,
            lazy_z3: false,
            intervals: false,
        }
    }

    fn flag(&mut self, name: &str) -> Option<&mut bool> {
        Some(match name {
            "domain" => &mut self.domain,
            "independence" => &mut self.independence,
            "query-cache" => &mut self.query_cache,
            "cex-cache" => &mut self.cex_cache,
            "cores" => &mut self.cores,
            "lia" => &mut self.lia,
            "decide" => &mut self.decide,
            "fd" => &mut self.fd,
            "cex-fast" => &mut self.cex_fast,
            "fd-setup" => &mut self.fd_setup,
            "lazy-z3" => &mut self.lazy_z3,
            "intervals" => &mut self.intervals,
            _ => return None,
        })
    }

    /// `all`, `none`, or a comma-separated list of layer names, each optionally prefixed with
    /// `-` to turn it off (`all,-cex-cache`); items apply left to right, from `none`.
    pub fn parse(s: &str) -> Result<Layers, String> {
        crate::switches::parse(s, Layers::all(), Layers::none(), Layers::flag, "solver layer", &Layers::NAMES)
    }

    /// The names of the layers that are on, comma-separated (`none` if none).
    pub fn describe(&self) -> String {
        let mut c = *self;
        let on: Vec<&str> = Layers::NAMES.iter().copied().filter(|n| c.flag(n).is_some_and(|f| *f)).collect();
        if on.is_empty() {
            "none".into()
        } else {
            on.join(",")
        }
    }
}

impl Default for Layers {
    /// Every layer, unless the environment variable `SEECER_SOLVER_LAYERS` says otherwise (in
    /// [`Layers::parse`]'s syntax): that is how the differential suites run with layers off.
    fn default() -> Layers {
        match std::env::var("SEECER_SOLVER_LAYERS") {
            Ok(s) => Layers::parse(&s).unwrap_or_else(|e| panic!("SEECER_SOLVER_LAYERS: {e}")),
            Err(_) => Layers::all(),
        }
    }
}

/// Answers a query from the caller's model when that model already satisfies `q`: the model
/// satisfies `pc` by the caller's invariant, so it is a witness for `pc ∧ q`. Otherwise the
/// query goes to the inner solver.
pub struct ModelReuse<S> {
    inner: S,
    hits: u64,
    queries: u64,
}

impl<S: Solver> ModelReuse<S> {
    pub fn new(inner: S) -> Self {
        ModelReuse { inner, hits: 0, queries: 0 }
    }
}

impl<S: Solver> Solver for ModelReuse<S> {
    fn check(&mut self, pc: &PathCond, q: &Term, hint: Option<&Arc<Model>>) -> SatResult {
        self.queries += 1;
        if let Some(b) = q.as_bool() {
            return if b {
                match hint {
                    Some(m) => SatResult::Sat(m.clone()),
                    None => self.inner.check(pc, q, None),
                }
            } else {
                SatResult::Unsat
            };
        }
        if let Some(m) = hint {
            if eval_bool(q, m) == Some(true) {
                self.hits += 1;
                return SatResult::Sat(m.clone());
            }
        }
        self.inner.check(pc, q, hint)
    }

    fn stats(&self) -> SolverStats {
        let mut s = self.inner.stats();
        s.queries = self.queries;
        s.model_hits = self.hits;
        s
    }
}

/// The stack with the given layers on: model reuse, decide, independence, caches, domain,
/// intervals, the finite-domain search, Z3. The caches sit above the domain layer because a cache hit is
/// cheaper than an enumeration without a memo, and below independence so that the sets they
/// key on are small and recur; the decide layer, the same enumeration memoised, is cheaper
/// than either and comes first (and replaces the domain layer, which would scan the same
/// summary again); the search takes what enumeration over a few variables cannot.
pub fn stack(layers: Layers, cancel: &crate::cancel::CancelToken) -> ModelReuse<Box<dyn Solver>> {
    let cores = layers.cores && layers.cex_cache;
    let mut s: Box<dyn Solver> = if layers.lazy_z3 {
        Box::new(LazyZ3::new(cancel, cores, layers.lia))
    } else {
        Box::new(Z3Solver::with_options(cancel, cores, layers.lia))
    };
    if layers.fd {
        s = Box::new(Fd::new(s, layers.fd_setup));
    }
    if layers.intervals {
        s = Box::new(intervals::Intervals::new(s));
    }
    if layers.domain && !layers.decide {
        s = Box::new(Domain::new(s));
    }
    if layers.query_cache || layers.cex_cache {
        s = Box::new(Caches::new(s, layers.query_cache, layers.cex_cache, layers.cex_fast));
    }
    if layers.independence {
        s = Box::new(Independence::new(s));
    }
    if layers.decide && layers.domain {
        s = Box::new(Decide::new(s));
    }
    ModelReuse::new(s)
}

/// The default stack ([`Layers::default`]).
pub fn default_solver(cancel: &crate::cancel::CancelToken) -> ModelReuse<Box<dyn Solver>> {
    stack(Layers::default(), cancel)
}

#[cfg(test)]
mod decide_tests;
#[cfg(test)]
mod fd_tests;
#[cfg(test)]
mod summary_tests;
