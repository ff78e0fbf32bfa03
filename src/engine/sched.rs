//! Interleavings of CPL's concurrent forms (`par`, `pursue`, `try-all`) at the granularity
//! of plan-interface steps.
//!
//! The compiler lifts each branch into a function and emits `par_spawn(kind, k)`, then one
//! call instruction per branch (`b_i := branch_i(…)`), then `r := par_join()`. At the spawn the
//! state becomes a *scheduler*: the parent's position (the join) is saved and each branch is
//! a task positioned at its call instruction. A task runs without interruption until it is
//! about to call `perform` (each `perform` is one atomic step; the code up to the next one
//! belongs to it) or its branch function returns. There a *decision* picks the next task:
//! with [`ParMode::All`] the state forks once per runnable task, so every interleaving of
//! the branches' steps is explored; with [`ParMode::One`] the lowest-numbered runnable task
//! runs and tasks never yield, which is textual order (what SBCL's sequential reading does).
//!
//! A k-way decision is made by binary forks: the state continues with the first candidate,
//! and its fork is positioned at the second with the first excluded and a "deciding" flag,
//! so that when it runs it decides again among the rest.
//!
//! Reduction ([`ParMode::All`]): at every fresh decision (after a spawn, a step, a task's end)
//! the state's fingerprint is taken — position and frames of every task and of the parent,
//! globals, the path condition's constraints (as a set), the `sym` counters — and a state
//! whose fingerprint was met before is not explored again: its future is the other's. Two
//! orders of steps that touch disjoint state reach the same state, so independent branches
//! are not interleaved twice (the effect of a partial-order reduction, by state matching,
//! not sleep sets). The fingerprint is 128 bits of two independent hashes of everything the
//! rest of the path depends on (not the trace, step count or model, which only report).
//! [`ParMode::Unreduced`] explores every interleaving (the number of paths is then the
//! multinomial of the branches' step counts; `tests/interleavings.rs` checks it).
//!
//! A branch that ends with a throw in flight (a failure, `_throwing` set by the compiler's
//! throw code) ends the task with that throw; `par` and `pursue` then stop the others
//! (CRAM evaporates them) and the join re-raises it; `try-all` waits for a success.
//! Nested concurrent forms inside a branch are reported `unsupported`.

use super::cells::CellNames;
use super::state::{Env, Frames, State};
use super::value::Value;
use crate::ipvl::FuncId;
use std::sync::Arc;

/// How the branches of `par`, `pursue` and `try-all` are scheduled (`--par`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ParMode {
    /// Every interleaving of the branches' plan-interface steps, up to equal states.
    #[default]
    All,
    /// Every interleaving, without the reduction (to measure it).
    Unreduced,
    /// The branches one after the other, in textual order.
    One,
}

/// Which concurrent form a scheduler runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Par,
    Pursue,
    TryAll,
}

impl Kind {
    pub fn from_code(c: i64) -> Option<Kind> {
        match c {
            0 => Some(Kind::Par),
            1 => Some(Kind::Pursue),
            2 => Some(Kind::TryAll),
            _ => None,
        }
    }
}

/// Where a suspended task (or the parent) resumes.
#[derive(Clone)]
pub struct Pos {
    pub func: Option<FuncId>,
    pub ip: usize,
    pub env: Env,
    pub frames: Frames,
    pub depth: usize,
}

impl Pos {
    pub fn of(st: &State) -> Pos {
        Pos { func: st.func, ip: st.ip, env: st.env.clone(), frames: st.frames.clone(), depth: st.depth }
    }
    fn restore(self, st: &mut State) {
        st.func = self.func;
        st.ip = self.ip;
        st.env = self.env;
        st.frames = self.frames;
        st.depth = self.depth;
    }
}

#[derive(Clone)]
pub enum Outcome {
    Value(Value),
    /// A throw in flight when the branch ended: tag and value.
    Thrown(Value, Value),
}

#[derive(Clone)]
pub enum Task {
    Runnable(Pos),
    Running,
    Done(Outcome),
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Flag {
    Normal,
    /// The task was just resumed at a call: execute it without yielding.
    Resume,
    /// This state is positioned at a candidate of a decision whose earlier candidates (and
    /// sleeping tasks) are excluded: decide again when it runs.
    Deciding(Vec<usize>),
}

#[derive(Clone)]
pub struct Sched {
    pub kind: Kind,
    /// The parent, at the join instruction.
    pub parent: Pos,
    pub base_depth: usize,
    pub tasks: Vec<Task>,
    pub current: usize,
    pub flag: Flag,
    /// Tasks in the order they finished.
    pub finished: Vec<usize>,
}

/// What a scheduling hook did to the state.
pub enum Act {
    /// Go on with the instruction.
    Proceed,
    /// The state now runs another task (re-execute at its position).
    Switched,
    /// As `Switched`, and here is the sibling state for the other choices.
    Fork(Box<State>),
    /// The state cannot go on: message of an `unsupported` violation.
    Unsupported(&'static str),
    /// An equal state was met at a decision before: this one need not go on.
    Merged,
}

/// Fingerprints of the states met at decisions, shared by the workers of a `--jobs` run so
/// that each state is explored once whichever worker meets it first (the path count then
/// does not depend on the number of workers).
pub type Seen = std::sync::Arc<parking_lot::Mutex<rustc_hash::FxHashSet<(u64, u64)>>>;

fn hash_pos(p: &Pos, h: &mut impl std::hash::Hasher, cells: &mut CellNames) {
    use std::hash::Hash;
    (p.func, p.ip, p.depth).hash(h);
    p.env.hash_into(h, cells);
    for f in p.frames.iter() {
        (f.func, f.call_ip).hash(h);
        f.env.hash_into(h, cells);
    }
}

fn hash_state(st: &State, h: &mut impl std::hash::Hasher) {
    use super::value::hash_value;
    use std::hash::Hash;
    // Cells by first occurrence over the whole state: the same aliasing, the same hash.
    let cells = &mut CellNames::default();
    hash_pos(&Pos::of(st), h, cells);
    st.globals.hash_into(h, cells);
    // By structure, not id: an equal condition rebuilt after its terms were dropped has new
    // ids, and whether they were dropped depends on what else (another worker) holds them.
    let mut memo = rustc_hash::FxHashMap::default();
    let mut pc: Vec<u64> = st.pc.iter().map(|t| t.structural_hash(&mut memo)).collect();
    pc.sort_unstable();
    pc.dedup();
    pc.hash(h);
    let mut syms: Vec<(&str, u32)> = st.sym_counts.iter().map(|(k, v)| (&**k, v.0)).collect();
    syms.sort_unstable();
    syms.hash(h);
    if let Some(s) = &st.sched {
        (s.kind as u8, s.base_depth, s.current, s.tasks.len()).hash(h);
        hash_pos(&s.parent, h, cells);
        for t in &s.tasks {
            match t {
                Task::Runnable(p) => {
                    0u8.hash(h);
                    hash_pos(p, h, cells);
                }
                Task::Running => 1u8.hash(h),
                Task::Done(Outcome::Value(v)) => {
                    2u8.hash(h);
                    hash_value(v, h, cells);
                }
                Task::Done(Outcome::Thrown(t, v)) => {
                    3u8.hash(h);
                    hash_value(t, h, cells);
                    hash_value(v, h, cells);
                }
            }
        }
    }
}

/// True if a state equal to `st` was met at a decision before (and records it).
fn met_before(st: &State, mode: ParMode, seen: &Seen) -> bool {
    if mode != ParMode::All {
        return false;
    }
    let mut a = rustc_hash::FxHasher::default();
    let mut b = std::collections::hash_map::DefaultHasher::new();
    hash_state(st, &mut a);
    hash_state(st, &mut b);
    use std::hash::Hasher;
    !seen.lock().insert((a.finish(), b.finish()))
}

fn sched_mut(st: &mut State) -> &mut Sched {
    Arc::make_mut(st.sched.as_mut().expect("a scheduler is active"))
}

/// `par_spawn(kind, k)` at `st.ip`: the next `k` instructions are the branches' calls, the
/// one after them the join.
pub fn spawn(st: &mut State, kind: Kind, k: usize, mode: ParMode, seen: &mut Seen) -> Act {
    if st.sched.is_some() {
        return Act::Unsupported("a `par`, `pursue` or `try-all` inside a branch of another is not supported yet");
    }
    let mut parent = Pos::of(st);
    parent.ip = st.ip + 1 + k;
    let tasks = (0..k)
        .map(|i| {
            let mut p = Pos::of(st);
            p.ip = st.ip + 1 + i;
            Task::Runnable(p)
        })
        .collect();
    st.sched = Some(Arc::new(Sched {
        kind,
        parent,
        base_depth: st.depth,
        tasks,
        current: 0,
        flag: Flag::Normal,
        finished: Vec::new(),
    }));
    if met_before(st, mode, seen) {
        return Act::Merged;
    }
    decide(st, Vec::new(), mode)
}

/// Before a call of a plan function in a task: `perform` ends the task's step (a decision).
pub fn at_call(st: &mut State, is_perform: bool, mode: ParMode, seen: &mut Seen) -> Act {
    let s = sched_mut(st);
    match std::mem::replace(&mut s.flag, Flag::Normal) {
        Flag::Resume => Act::Proceed,
        Flag::Deciding(ex) => decide(st, ex, mode),
        Flag::Normal if is_perform && mode != ParMode::One => {
            let pos = Pos::of(st);
            let s = sched_mut(st);
            let c = s.current;
            s.tasks[c] = Task::Runnable(pos);
            if met_before(st, mode, seen) {
                return Act::Merged;
            }
            decide(st, Vec::new(), mode)
        }
        Flag::Normal => Act::Proceed,
    }
}

/// Picks the next task among the runnable ones not in `excluded`.
fn decide(st: &mut State, excluded: Vec<usize>, mode: ParMode) -> Act {
    let s = sched_mut(st);
    let runnable: Vec<usize> =
        (0..s.tasks.len()).filter(|i| matches!(s.tasks[*i], Task::Runnable(_)) && !excluded.contains(i)).collect();
    let runnable = if mode == ParMode::One { runnable.into_iter().take(1).collect() } else { runnable };
    let Some(&c) = runnable.first() else {
        return Act::Unsupported("internal: no task of the concurrent form can run");
    };
    let other = runnable.get(1).map(|&d| {
        let mut b = st.clone();
        let bs = sched_mut(&mut b);
        let mut ex = excluded.clone();
        ex.push(c);
        if let Task::Runnable(p) = bs.tasks[d].clone() {
            p.restore(&mut b);
        }
        sched_mut(&mut b).flag = Flag::Deciding(ex);
        Box::new(b)
    });
    let s = sched_mut(st);
    let Task::Runnable(p) = std::mem::replace(&mut s.tasks[c], Task::Running) else {
        return Act::Unsupported("internal: a scheduled task is not runnable");
    };
    s.current = c;
    s.flag = Flag::Resume;
    p.restore(st);
    match other {
        Some(b) => Act::Fork(b),
        None => Act::Switched,
    }
}

/// The result the join receives: `(nil value nil)`, `(t tag value)` for a throw to re-raise,
/// or `(:all failures)` when every branch of a `try-all` failed (the thrown values in reverse
/// textual order, as CRAM's: its child tasks are consed up in reverse and the failures are
/// `(mapcar #'result failed-tasks)`, whatever order they failed in).
fn join_value(r: &JoinResult) -> Value {
    let sym = |s: &str| Value::Symbol(Arc::from(s));
    let list = Value::list;
    match r {
        JoinResult::Value(v) => list(vec![Value::nil(), v.clone(), Value::nil()]),
        JoinResult::Thrown(t, v) => list(vec![Value::bool(true), t.clone(), v.clone()]),
        JoinResult::AllFailed(vs) => list(vec![sym(":ALL"), list(vs.clone())]),
    }
}

enum JoinResult {
    Value(Value),
    Thrown(Value, Value),
    AllFailed(Vec<Value>),
}

/// A task's branch function returned `v` (with `thrown` the throw in flight, if any). Either
/// the form is complete (the parent resumes after the join, whose destination gets the
/// result: returned as `Some`), or the next task is chosen.
pub fn task_end(st: &mut State, outcome: Outcome, mode: ParMode, seen: &mut Seen) -> (Act, Option<Value>) {
    let s = sched_mut(st);
    let c = s.current;
    s.tasks[c] = Task::Done(outcome.clone());
    s.finished.push(c);
    let done = |i: usize| match &s.tasks[i] {
        Task::Done(o) => Some(o.clone()),
        _ => None,
    };
    let result = match (s.kind, &outcome) {
        (Kind::Par | Kind::Pursue, Outcome::Thrown(t, v)) => Some(JoinResult::Thrown(t.clone(), v.clone())),
        (Kind::Pursue, Outcome::Value(v)) => Some(JoinResult::Value(v.clone())),
        (Kind::TryAll, Outcome::Value(v)) => Some(JoinResult::Value(v.clone())),
        (Kind::Par, Outcome::Value(_)) => {
            if (0..s.tasks.len()).all(|i| done(i).is_some()) {
                match done(0) {
                    Some(Outcome::Value(v)) => Some(JoinResult::Value(v)),
                    _ => None,
                }
            } else {
                None
            }
        }
        (Kind::TryAll, Outcome::Thrown(..)) => {
            let all: Option<Vec<Value>> = (0..s.tasks.len())
                .map(|i| match done(i) {
                    Some(Outcome::Thrown(_, v)) => Some(v),
                    _ => None,
                })
                .collect();
            all.map(|mut vs| {
                vs.reverse();
                JoinResult::AllFailed(vs)
            })
        }
    };
    match result {
        Some(r) => {
            let parent = s.parent.clone();
            st.sched = None;
            parent.restore(st);
            (Act::Switched, Some(join_value(&r)))
        }
        None if met_before(st, mode, seen) => (Act::Merged, None),
        None => (decide(st, Vec::new(), mode), None),
    }
}
