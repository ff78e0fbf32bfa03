//! The solver stack: path conditions, the query interface the engine sees, and the backends
//! behind it. The engine asks one question, "is `pc ∧ q` satisfiable, and if so give me a
//! model", through [`Solver`]; the layers answer it as cheaply as they can:
//! [`ModelReuse`] (is the candidate model already a witness?), then [`Z3Solver`] (incremental:
//! it keeps the current path's constraints asserted and only pushes and pops the difference).

mod z3backend;

pub use z3backend::Z3Solver;

use crate::term::{eval_bool, Model, Term};
use std::sync::Arc;

/// A path condition: a persistent stack of Boolean constraints. Forking shares the prefix.
#[derive(Clone, Default)]
pub struct PathCond(Option<Arc<PcNode>>);

struct PcNode {
    c: Term,
    parent: PathCond,
    len: usize,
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
        PathCond(Some(Arc::new(PcNode { c, parent: self.clone(), len: self.len() + 1 })))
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
}

/// A satisfiability oracle for `pc ∧ q`.
pub trait Solver {
    /// Is `pc ∧ q` satisfiable? `hint` is a model known to satisfy `pc` (or `None`).
    fn check(&mut self, pc: &PathCond, q: &Term, hint: Option<&Arc<Model>>) -> SatResult;
    fn stats(&self) -> SolverStats;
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

/// The default stack: model reuse in front of incremental Z3.
pub fn default_solver(cancel: &crate::cancel::CancelToken) -> ModelReuse<Z3Solver> {
    ModelReuse::new(Z3Solver::new(cancel))
}
