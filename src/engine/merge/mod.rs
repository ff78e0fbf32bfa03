//! State merging (issue 11; paper §V, Kuznetsov et al., PLDI 2012): the two halves of a fork
//! at a symbolic branch are held back where they meet again — the branch's immediate
//! post-dominator in the same function activation — and merged into one state whose path
//! condition is the disjunction of theirs and whose differing scalars are `ite` terms.
//!
//! - [`plan`]: what is computed once per program: post-dominators of every body, and which
//!   variables feed branch conditions (`--merge auto` declines merges that would make such a
//!   variable an `ite`: the branch would split the merged state again, at the price of harder
//!   queries).
//! - [`states`]: the merge of two states (or why not).
//! - [`Joins`]: the waiting area. Each state carries the stack of joins it is on the way to;
//!   a join knows how many live states carry it and which have arrived. When every live state
//!   of a join has arrived (the others ended), the arrived ones are merged and go on.

pub mod group;
pub mod plan;
pub mod states;

use super::state::State;
use crate::ipvl::FuncId;
use rustc_hash::FxHashMap;
use std::sync::Arc;

pub use group::{merge_group, Declines};
pub use plan::MergePlan;

/// `--merge`: when states that forked are merged where they meet again.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MergeMode {
    /// Never: every path is explored on its own.
    Off,
    /// Whenever the states can be merged soundly.
    Always,
    /// States equal but for their path condition always; others only when no variable they
    /// differ in feeds a branch condition (a static estimate, after Kuznetsov et al.).
    #[default]
    Auto,
}

impl MergeMode {
    pub fn parse(s: &str) -> Option<MergeMode> {
        match s {
            "off" => Some(MergeMode::Off),
            "always" => Some(MergeMode::Always),
            "auto" => Some(MergeMode::Auto),
            _ => None,
        }
    }
    pub fn as_str(self) -> &'static str {
        match self {
            MergeMode::Off => "off",
            MergeMode::Always => "always",
            MergeMode::Auto => "auto",
        }
    }
}

/// The default mode: `SEECER_MERGE` if set (how the suites run with each mode), else auto.
pub fn default_merge() -> MergeMode {
    match std::env::var("SEECER_MERGE") {
        Ok(s) => {
            MergeMode::parse(&s).unwrap_or_else(|| panic!("SEECER_MERGE: expected off, always or auto, got {s:?}"))
        }
        Err(_) => MergeMode::Auto,
    }
}

/// Where the halves of one fork meet: instruction `ip` of `func`'s body in the activation at
/// call depth `depth`. `id` 0 marks a join the run loop has not registered yet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct JoinPoint {
    pub id: u64,
    pub func: Option<FuncId>,
    pub ip: usize,
    pub depth: usize,
}

/// The joins a state is on the way to, innermost first (persistent: a fork shares it).
#[derive(Clone, Default)]
pub struct JoinStack(Option<Arc<(JoinPoint, JoinStack)>>);

impl JoinStack {
    pub fn push(&self, j: JoinPoint) -> JoinStack {
        JoinStack(Some(Arc::new((j, self.clone()))))
    }
    pub fn top(&self) -> Option<&JoinPoint> {
        self.0.as_ref().map(|n| &n.0)
    }
    /// The stack without its innermost join.
    pub fn rest(&self) -> JoinStack {
        self.0.as_ref().map_or_else(JoinStack::default, |n| n.1.clone())
    }
    pub fn iter(&self) -> impl Iterator<Item = &JoinPoint> {
        let mut cur = &self.0;
        std::iter::from_fn(move || {
            let n = cur.as_ref()?;
            cur = &n.1 .0;
            Some(&n.0)
        })
    }
    /// Whether `st` stands at this stack's innermost join.
    pub fn arrived(&self, func: Option<FuncId>, ip: usize, depth: usize) -> bool {
        self.top().is_some_and(|j| j.ip == ip && j.depth == depth && j.func == func && j.id != 0)
    }
}

// A loop that forks on every iteration stacks a join per iteration: unlink iteratively.
impl Drop for JoinStack {
    fn drop(&mut self) {
        let mut next = self.0.take();
        while let Some(n) = next {
            next = Arc::into_inner(n).and_then(|(_, mut rest)| rest.0.take());
        }
    }
}

struct Join {
    /// States carrying this join (waiting for it, arrived, or running).
    live: usize,
    arrived: Vec<State>,
}

/// The waiting area of a run (behind a mutex with `--jobs`).
#[derive(Default)]
pub struct Joins {
    next: u64,
    open: FxHashMap<u64, Join>,
    /// States held in `open` (for the frontier bound).
    held: usize,
}

impl Joins {
    /// States held back at joins.
    pub fn held(&self) -> usize {
        self.held
    }

    /// After a fork into `a` and `b` (`b` a copy of `a`'s joins): a fresh join on top (id 0)
    /// is registered with both halves live; every join below gains a live state.
    pub fn forked(&mut self, a: &mut State, b: &mut State) {
        let mut below = &a.joins;
        let fresh = a.joins.top().filter(|j| j.id == 0).copied();
        let rest;
        if let Some(j) = fresh {
            self.next += 1;
            let id = self.next;
            rest = a.joins.rest();
            self.open.insert(id, Join { live: 2, arrived: Vec::new() });
            a.joins = rest.push(JoinPoint { id, ..j });
            b.joins = a.joins.clone();
            below = &rest;
        }
        for j in below.iter() {
            if let Some(e) = self.open.get_mut(&j.id) {
                e.live += 1;
            }
        }
    }

    /// `st` ended: it no longer holds up its joins. Returns the groups now complete.
    pub fn ended(&mut self, st: &State) -> Vec<Vec<State>> {
        self.release_from(&st.joins, 1)
    }

    /// `st` arrived at its innermost join; the group, if it is now complete.
    pub fn arrived(&mut self, st: State) -> Option<Vec<State>> {
        let Some(id) = st.joins.top().map(|j| j.id) else { return Some(vec![st]) };
        let Some(e) = self.open.get_mut(&id) else { return Some(vec![st]) };
        e.arrived.push(st);
        self.held += 1;
        if e.arrived.len() < e.live {
            return None;
        }
        self.open.remove(&id).map(|e| self.take(e))
    }

    /// A group of `merged.len()` states came out of `before` states: the joins below them
    /// lose the difference. Returns the groups now complete (none, in practice: the merged
    /// states are live and not waiting there).
    pub fn settled(&mut self, below: &JoinStack, before: usize, after: usize) -> Vec<Vec<State>> {
        self.release_from(below, before.saturating_sub(after))
    }

    /// Any held group, to go on unmerged: only if the run loop ran dry with states held,
    /// which the counting rules out; a safety net, so that no state is ever lost.
    pub fn drain_one(&mut self) -> Option<Vec<State>> {
        let id = *self.open.iter().find(|(_, e)| !e.arrived.is_empty())?.0;
        let e = self.open.remove(&id)?;
        Some(self.take(e))
    }

    fn take(&mut self, e: Join) -> Vec<State> {
        self.held -= e.arrived.len();
        let mut group = e.arrived;
        for s in &mut group {
            s.joins = s.joins.rest();
        }
        group
    }

    fn release_from(&mut self, stack: &JoinStack, gone: usize) -> Vec<Vec<State>> {
        let mut out = Vec::new();
        if gone == 0 {
            return out;
        }
        for j in stack.iter() {
            let Some(e) = self.open.get_mut(&j.id) else { continue };
            e.live = e.live.saturating_sub(gone);
            if e.live == 0 {
                self.open.remove(&j.id);
            } else if e.arrived.len() >= e.live {
                if let Some(e) = self.open.remove(&j.id) {
                    out.push(self.take(e));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests;
