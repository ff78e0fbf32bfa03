//! The variables of a term, cached by term id: the independence and domain layers ask for
//! the variables of every path constraint on every query, and a path's constraints stay the
//! same from one query to the next.

use crate::term::{Kind, Term};
use rustc_hash::{FxHashMap, FxHashSet};
use std::sync::Arc;

/// A term's variables (the `Var` terms themselves), sorted by id, without duplicates.
pub type VarSet = Arc<[Term]>;

/// Above this many cached terms the cache starts over (it keeps the terms alive).
const MAX_CACHED: usize = 200_000;

#[derive(Default)]
pub struct VarCache {
    /// The term is kept with its set so that its id (and its variables' ids) stay its own.
    cache: FxHashMap<u64, (Term, VarSet)>,
}

impl VarCache {
    pub fn vars(&mut self, t: &Term) -> VarSet {
        if let Some((_, v)) = self.cache.get(&t.id()) {
            return v.clone();
        }
        let v = collect(t);
        if self.cache.len() >= MAX_CACHED {
            self.cache.clear();
        }
        self.cache.insert(t.id(), (t.clone(), v.clone()));
        v
    }
}

/// Walks the term DAG once (an explicit stack: terms may be deep).
pub fn collect(t: &Term) -> VarSet {
    let mut seen: FxHashSet<u64> = FxHashSet::default();
    let mut out: Vec<Term> = Vec::new();
    let mut stack: Vec<&Term> = vec![t];
    while let Some(x) = stack.pop() {
        if !seen.insert(x.id()) {
            continue;
        }
        match x.kind() {
            Kind::Var(_) => out.push(x.clone()),
            Kind::Const(_) => {}
            Kind::App(_, args) => stack.extend(args.iter()),
        }
    }
    out.sort_by_key(Term::id);
    out.into()
}
