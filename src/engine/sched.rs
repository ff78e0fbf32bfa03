//! Interleavings of CPL's concurrent forms (`par`, `pursue`, `try-all`) at the granularity
//! of plan-interface steps, with nesting.
//!
//! The compiler lifts each branch into a function and emits `par_spawn(kind, k)`, then one
//! call instruction per branch (`b_i := branch_i(…)`), then `r := par_join()`. At the spawn the
//! state gets a *scheduler* (or, inside a branch of another form, the running task becomes a
//! nested [`Form`] of the task tree): the spawner's position (the join) is saved and each
//! branch is a task positioned at its call instruction. A task runs without interruption
//! until it is about to call `perform` (each `perform` is one atomic step; the code up to the
//! next one belongs to it), spawns a nested form, or its branch function returns. There a
//! *decision* picks the next task among the runnable leaves of the whole tree (CRAM's nested
//! branches are threads like the outer ones): with the interleaving modes the state forks
//! once per candidate; with [`ParMode::One`] the first runnable leaf in textual order runs
//! and tasks never yield at a `perform` (SBCL's sequential reading).
//!
//! A k-way decision is made by binary forks: the state continues with the first candidate,
//! and its fork is positioned at the second with the first put to sleep (or, unreduced,
//! excluded) and a "deciding" flag, so that when it runs it decides again among the rest.
//!
//! A form completes when its kind says so (`par`: every branch done, or one failed;
//! `pursue`: the first to finish; `try-all`: the first success, or every branch failed); its
//! other tasks, nested forms included, are dropped (CRAM evaporates them: a dropped task
//! inside an `unwind-protect` of its own, whose cleanup CRAM would run, makes the completion
//! `unsupported`; [`Pos::unwinding`] is that count, kept per task), and its spawner
//! resumes after the join with the result. The outermost form's spawner is the plan: the
//! scheduler ends and the plan goes on at once (no task is left to run). A nested form's is
//! the task that spawned it: it becomes a runnable task again, positioned at its
//! `par_join` and holding the result ([`Pos::joined`]), and a decision picks the next task —
//! CRAM's spawner is a thread woken by the completion, and other threads may run before it
//! does (the real CRAM ran a sibling's `perform` between a nested `par`'s end and its
//! spawner's next form, hunt2 report §4). When it is picked, its `par_join` delivers the
//! result ([`join`]) and its continuation up to its next decision is one step like any
//! other (a failure propagates: the join re-raises it in that task, whose branch then ends
//! with it and its own form completes). Nesting is bounded by [`MAX_NESTING`].
//!
//! Reduction (`por.rs` has the argument): [`ParMode::All`] uses sleep sets over dynamic step
//! footprints and state matching restricted to Godefroid's sleep-set subset condition;
//! [`ParMode::Sleep`] sleep sets only; [`ParMode::Matching`] state matching only (the
//! fingerprint of a state at a decision — every task's position and frames, the globals, the
//! path condition's constraints as a set, the `sym` counters; a state met before is not
//! explored again). [`ParMode::Unreduced`] explores every schedule (the number of paths is
//! then the multinomial of the branches' step counts; `tests/interleavings.rs` checks it).
//!
//! The running task is resumed by restoring its [`Pos`]; a task positioned at a call
//! continues with it, a resumed spawner (at its `par_join`) with the join.
//!
//! A branch that ends with a throw in flight (a failure, `_throwing` set by the compiler's
//! throw code) ends the task with that throw.

use super::cells::CellNames;
use super::por::{self, Sleeper, StepLog, Token};
use super::state::{Env, Frames, State};
use super::value::Value;
use crate::ipvl::{FuncId, Name};
use std::sync::Arc;

/// How the branches of `par`, `pursue` and `try-all` are scheduled (`--par`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ParMode {
    /// Every interleaving of the branches' plan-interface steps, reduced by sleep sets and
    /// state matching (under the subset condition).
    #[default]
    All,
    /// Every interleaving, reduced by sleep sets only.
    Sleep,
    /// Every interleaving, reduced by state matching only (the earlier reduction).
    Matching,
    /// Every interleaving, without a reduction (to measure it).
    Unreduced,
    /// The branches one after the other, in textual order.
    One,
}

impl ParMode {
    /// By its `--par` name.
    pub fn parse(s: &str) -> Option<ParMode> {
        Some(match s {
            "all" => ParMode::All,
            "sleep" => ParMode::Sleep,
            "matching" => ParMode::Matching,
            "all-unreduced" => ParMode::Unreduced,
            "one" => ParMode::One,
            _ => return None,
        })
    }
    fn sleeps(self) -> bool {
        matches!(self, ParMode::All | ParMode::Sleep)
    }
    fn matches(self) -> bool {
        matches!(self, ParMode::All | ParMode::Matching)
    }
}

/// How deep concurrent forms may nest inside each other's branches (a deeper one is an
/// `unsupported` violation; it bounds every walk of the task tree).
pub const MAX_NESTING: usize = 64;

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
    /// The task's own count of `unwind-protect`s whose cleanups are pending (the compiler's
    /// `_unwinding`): a thread-local value, saved when the task stops and restored when it
    /// runs, so that a form ending while a task it drops has one is `unsupported`.
    pub unwinding: Option<Value>,
    /// A spawner whose nested form completed: the value its join receives when it runs
    /// again (it is positioned at the `par_join`).
    pub joined: Option<Value>,
}

impl Pos {
    pub fn of(st: &State) -> Pos {
        Pos {
            func: st.func,
            ip: st.ip,
            env: st.env.clone(),
            frames: st.frames.clone(),
            depth: st.depth,
            unwinding: None,
            joined: None,
        }
    }
    /// As [`Pos::of`], with the running task's count of pending cleanups (global `unw`).
    fn of_task(st: &State, unw: Option<Name>) -> Pos {
        let mut p = Pos::of(st);
        p.unwinding = unw.and_then(|n| st.globals.get(n).cloned());
        p
    }
    fn restore(self, st: &mut State, unw: Option<Name>) {
        st.func = self.func;
        st.ip = self.ip;
        st.env = self.env;
        st.frames = self.frames;
        st.depth = self.depth;
        if let Some(n) = unw {
            // A fresh branch (a new thread) has none of its own.
            let v = self.unwinding.unwrap_or_else(|| Value::Scalar(crate::term::Term::int(0)));
            st.globals.set(n, v);
        }
    }
    /// True if the task stopped inside an `unwind-protect` of its own (a count that is not
    /// a known 0).
    fn in_unwind_protect(&self) -> bool {
        use crate::term::Const;
        match self.unwinding.as_ref().and_then(|v| v.scalar()).and_then(|t| t.as_const()) {
            None => self.unwinding.is_some(),
            Some(Const::Int(i)) => *i != 0.into(),
            Some(_) => true,
        }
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
    /// The task spawned a concurrent form and waits at its join.
    Nested(Form),
}

/// One concurrent form of the task tree.
#[derive(Clone)]
pub struct Form {
    pub kind: Kind,
    /// The spawner, at the join instruction.
    pub parent: Pos,
    /// The depth of the branch calls: a return to it ends a task.
    pub base_depth: usize,
    pub tasks: Vec<Task>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Flag {
    Normal,
    /// The task was just resumed at a call: execute it without yielding.
    Resume,
    /// This state is positioned at a candidate of a decision whose earlier candidates sleep
    /// (or are excluded): decide again when it runs.
    Deciding,
}

#[derive(Clone)]
pub struct Sched {
    pub root: Form,
    /// The running leaf's path in the task tree (task indices from the root form down).
    pub current: Vec<usize>,
    pub flag: Flag,
    /// Tasks not to be run at the next decision (`por.rs`).
    pub sleep: Vec<Sleeper>,
    /// The footprint of the running step, under sleep sets.
    pub log: Option<StepLog>,
    /// The global counting the running task's pending `unwind-protect` cleanups, if the
    /// program has one (see [`Pos::unwinding`]).
    pub unw: Option<Name>,
    /// The value for the `par_join` of the spawner just resumed (taken by [`join`]).
    pub joined: Option<Value>,
}

impl Sched {
    fn form(&self, path: &[usize]) -> Option<&Form> {
        let mut f = &self.root;
        for &i in path {
            match f.tasks.get(i) {
                Some(Task::Nested(n)) => f = n,
                _ => return None,
            }
        }
        Some(f)
    }
    fn form_mut(&mut self, path: &[usize]) -> Option<&mut Form> {
        let mut f = &mut self.root;
        for &i in path {
            match f.tasks.get_mut(i) {
                Some(Task::Nested(n)) => f = n,
                _ => return None,
            }
        }
        Some(f)
    }
    fn task_mut(&mut self, path: &[usize]) -> Option<&mut Task> {
        let (last, up) = path.split_last()?;
        self.form_mut(up)?.tasks.get_mut(*last)
    }
    /// The depth at which the running task's branch function returns (its form's).
    pub fn task_base_depth(&self) -> usize {
        let up = self.current.split_last().map_or(&[][..], |(_, up)| up);
        self.form(up).map_or(self.root.base_depth, |f| f.base_depth)
    }
    /// The runnable leaves, in textual order (depth first; bounded by [`MAX_NESTING`]).
    fn runnable(&self) -> Vec<Vec<usize>> {
        let mut out = Vec::new();
        let mut todo: Vec<(&Form, Vec<usize>)> = vec![(&self.root, Vec::new())];
        while let Some((f, path)) = todo.pop() {
            for (i, t) in f.tasks.iter().enumerate().rev() {
                let mut p = path.clone();
                p.push(i);
                match t {
                    Task::Runnable(_) => out.push(p),
                    Task::Nested(n) => todo.push((n, p)),
                    _ => {}
                }
            }
        }
        // The stack visits the tree depth first, last task first: reverse to textual order.
        out.sort();
        out
    }
    fn nesting(&self) -> usize {
        self.current.len()
    }
}

impl Form {
    /// True if a task the form drops when it completes (every task not done, nested forms
    /// and their spawners included) is inside an `unwind-protect` of its own: CRAM unwinds
    /// an evaporated task and runs those cleanups, which seecer does not model.
    fn drops_cleanups(&self) -> bool {
        let mut todo = vec![self];
        let mut seen = 0usize;
        while let Some(f) = todo.pop() {
            seen += 1;
            if seen > 1 << 16 {
                return true;
            }
            for t in &f.tasks {
                match t {
                    Task::Runnable(p) if p.in_unwind_protect() => return true,
                    Task::Nested(n) => {
                        if n.parent.in_unwind_protect() {
                            return true;
                        }
                        todo.push(n);
                    }
                    _ => {}
                }
            }
        }
        false
    }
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
    /// An equal state was met at a decision before, or every runnable task sleeps: this
    /// one need not go on.
    Merged,
}

/// Fingerprints of the states met at decisions (with their sleep sets), shared by the
/// workers of a `--jobs` run so that each state is explored once whichever worker meets it
/// first.
pub type Seen = por::Seen;

fn hash_pos(p: &Pos, h: &mut impl std::hash::Hasher, cells: &mut CellNames) {
    use std::hash::Hash;
    (p.func, p.ip, p.depth).hash(h);
    p.env.hash_into(h, cells);
    for x in [&p.unwinding, &p.joined] {
        match x {
            Some(v) => {
                1u8.hash(h);
                super::value::hash_value(v, h, cells)
            }
            None => 0u8.hash(h),
        }
    }
    for f in p.frames.iter() {
        (f.func, f.call_ip).hash(h);
        f.env.hash_into(h, cells);
    }
}

fn hash_form(f: &Form, h: &mut impl std::hash::Hasher, cells: &mut CellNames) {
    use super::value::hash_value;
    use std::hash::Hash;
    let mut todo = vec![f];
    while let Some(f) = todo.pop() {
        (f.kind as u8, f.base_depth, f.tasks.len()).hash(h);
        hash_pos(&f.parent, h, cells);
        for t in &f.tasks {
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
                Task::Nested(n) => {
                    4u8.hash(h);
                    todo.push(n);
                }
            }
        }
    }
}

/// Everything the rest of the path depends on (not the trace, step count or model, which
/// only report), at a decision (where no task is running).
fn hash_state(st: &State, h: &mut impl std::hash::Hasher) {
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
        hash_form(&s.root, h, cells);
    }
}

/// True if a state equal to `st` was met at a decision before, with a sleep set that is a
/// subset of this one (and records it).
fn met_before(st: &State, mode: ParMode, seen: &Seen) -> bool {
    if !mode.matches() {
        return false;
    }
    let mut a = rustc_hash::FxHasher::default();
    let mut b = std::collections::hash_map::DefaultHasher::new();
    hash_state(st, &mut a);
    hash_state(st, &mut b);
    use std::hash::Hasher;
    let sleep = st.sched.as_ref().map_or(&[][..], |s| &s.sleep[..]);
    por::met_before(seen, (a.finish(), b.finish()), sleep)
}

fn sched_mut(st: &mut State) -> Option<&mut Sched> {
    st.sched.as_mut().map(Arc::make_mut)
}

/// A write of global `n` by the running step (called by `State`'s setters).
pub fn note_write(st: &mut State, n: Name) {
    if st.sched.as_ref().is_some_and(|s| s.log.is_some()) {
        if let Some(l) = sched_mut(st).and_then(|s| s.log.as_mut()) {
            l.write(n);
        }
    }
}

/// Reads of globals by the running step (the interpreter collects them per instruction).
pub fn note_reads(st: &mut State, ns: &[Name]) {
    if let Some(l) = sched_mut(st).and_then(|s| s.log.as_mut()) {
        for &n in ns {
            l.read(n);
        }
    }
}

/// True if reads of globals are being recorded on this path.
pub fn logging(st: &State) -> bool {
    st.sched.as_ref().is_some_and(|s| s.log.is_some())
}

/// A `sym` named `base` consumed by the running step (its counter is shared state).
pub fn note_sym(st: &mut State, base: &Arc<str>) {
    if logging(st) {
        if let Some(l) = sched_mut(st).and_then(|s| s.log.as_mut()) {
            l.sym(base);
        }
    }
}

/// The path ended inside a step: its footprint joins the step's record (so that the record
/// is known; a path that ends does nothing more).
pub fn path_ended(st: &mut State) {
    if logging(st) {
        let log = sched_mut(st).and_then(|s| s.log.take());
        if let Some(l) = log {
            l.finish(&st.globals);
        }
    }
}

/// The running step ends (at a decision): its footprint joins its record, and the sleeping
/// tasks that conflict with it wake (without sleep sets, the exclusions of the last
/// decision are dropped).
fn end_step(st: &mut State) {
    let log = sched_mut(st).and_then(|s| s.log.take());
    let fp = log.map(|l| l.finish(&st.globals));
    if let Some(s) = sched_mut(st) {
        match fp {
            Some(fp) => por::wake(&mut s.sleep, &fp),
            None => s.sleep.clear(),
        }
    }
}

/// A fresh decision: pruned if an equal state was met before, else a choice of task.
fn fresh(st: &mut State, mode: ParMode, seen: &Seen) -> Act {
    if met_before(st, mode, seen) {
        return Act::Merged;
    }
    decide(st, mode)
}

/// `par_spawn(kind, k)` at `st.ip`: the next `k` instructions are the branches' calls, the
/// one after them the join.
pub fn spawn(st: &mut State, kind: Kind, k: usize, mode: ParMode, seen: &mut Seen, unw: Option<Name>) -> Act {
    let mut parent = Pos::of_task(st, unw);
    parent.ip = st.ip + 1 + k;
    let tasks = (0..k)
        .map(|i| {
            let mut p = Pos::of(st);
            p.ip = st.ip + 1 + i;
            Task::Runnable(p)
        })
        .collect();
    let form = Form { kind, parent, base_depth: st.depth, tasks };
    if st.sched.is_none() {
        st.sched = Some(Arc::new(Sched {
            root: form,
            current: Vec::new(),
            flag: Flag::Normal,
            sleep: Vec::new(),
            log: None,
            unw,
            joined: None,
        }));
        return fresh(st, mode, seen);
    }
    if st.sched.as_ref().is_some_and(|s| s.nesting() >= MAX_NESTING) {
        return Act::Unsupported("concurrent forms are nested too deeply");
    }
    // Inside a branch: the spawning step ends here, and the task becomes the nested form.
    end_step(st);
    let Some(s) = sched_mut(st) else {
        return Act::Unsupported("internal: no scheduler");
    };
    let cur = s.current.clone();
    match s.task_mut(&cur) {
        Some(t @ Task::Running) => *t = Task::Nested(form),
        _ => return Act::Unsupported("internal: the spawning task is not running"),
    }
    fresh(st, mode, seen)
}

/// Before a call of a plan function in a task: `perform` ends the task's step (a decision).
pub fn at_call(st: &mut State, is_perform: bool, mode: ParMode, seen: &mut Seen) -> Act {
    let Some(s) = sched_mut(st) else {
        return Act::Proceed;
    };
    match std::mem::replace(&mut s.flag, Flag::Normal) {
        Flag::Resume => Act::Proceed,
        Flag::Deciding => decide(st, mode),
        Flag::Normal if is_perform && mode != ParMode::One => {
            let unw = s.unw;
            let pos = Pos::of_task(st, unw);
            let Some(s) = sched_mut(st) else {
                return Act::Proceed;
            };
            let cur = s.current.clone();
            match s.task_mut(&cur) {
                Some(t) => *t = Task::Runnable(pos),
                None => return Act::Unsupported("internal: the running task is missing"),
            }
            end_step(st);
            fresh(st, mode, seen)
        }
        Flag::Normal => Act::Proceed,
    }
}

/// `par_join()`: a spawner whose nested form completed runs again (it was picked at a
/// decision): `Ok` with the value its join receives, or the decision to make first (a fork
/// positioned at it by an earlier decision).
pub fn join(st: &mut State, mode: ParMode) -> Result<Value, Act> {
    let Some(s) = sched_mut(st) else {
        return Err(Act::Unsupported("internal: `par_join` without a scheduler"));
    };
    match std::mem::replace(&mut s.flag, Flag::Normal) {
        Flag::Deciding => Err(decide(st, mode)),
        Flag::Resume => s.joined.take().ok_or(Act::Unsupported("internal: `par_join` without a completed form")),
        Flag::Normal => Err(Act::Unsupported("internal: `par_join` reached by a running task")),
    }
}

/// Picks the next task among the runnable ones that do not sleep.
fn decide(st: &mut State, mode: ParMode) -> Act {
    let Some(s) = sched_mut(st) else {
        return Act::Unsupported("internal: no scheduler");
    };
    let mut cands: Vec<Vec<usize>> =
        s.runnable().into_iter().filter(|p| !s.sleep.iter().any(|z| &z.task == p)).collect();
    if mode == ParMode::One {
        cands.truncate(1);
    }
    let Some(c) = cands.first().cloned() else {
        // Every runnable task sleeps: its continuations were explored with the steps swapped.
        return if s.sleep.is_empty() {
            Act::Unsupported("internal: no task of the concurrent form can run")
        } else {
            Act::Merged
        };
    };
    let (token, rec) = match mode.sleeps() {
        true => {
            let (t, r) = Token::new();
            (Some(t), Some(r))
        }
        false => (None, None),
    };
    let other = cands.get(1).map(|d| {
        let mut b = st.clone();
        if let Some(bs) = sched_mut(&mut b) {
            bs.sleep.push(Sleeper { task: c.clone(), rec });
            bs.current = d.clone();
            bs.flag = Flag::Deciding;
            let unw = bs.unw;
            if let Some(Task::Runnable(p)) = bs.task_mut(d).cloned() {
                p.restore(&mut b, unw);
            }
        }
        Box::new(b)
    });
    let globals = st.globals.clone();
    let Some(s) = sched_mut(st) else {
        return Act::Unsupported("internal: no scheduler");
    };
    let Some(Task::Runnable(mut p)) = s.task_mut(&c).map(|t| std::mem::replace(t, Task::Running)) else {
        return Act::Unsupported("internal: a scheduled task is not runnable");
    };
    s.current = c;
    s.flag = Flag::Resume;
    s.log = token.map(|t| StepLog::new(t, &globals));
    s.joined = p.joined.take();
    let unw = s.unw;
    p.restore(st, unw);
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

/// Whether `f` is complete now that one of its tasks ended with `outcome`.
fn completion(f: &Form, outcome: &Outcome) -> Option<JoinResult> {
    let done = |i: usize| match &f.tasks[i] {
        Task::Done(o) => Some(o.clone()),
        _ => None,
    };
    match (f.kind, outcome) {
        (Kind::Par | Kind::Pursue, Outcome::Thrown(t, v)) => Some(JoinResult::Thrown(t.clone(), v.clone())),
        (Kind::Pursue, Outcome::Value(v)) => Some(JoinResult::Value(v.clone())),
        (Kind::TryAll, Outcome::Value(v)) => Some(JoinResult::Value(v.clone())),
        (Kind::Par, Outcome::Value(_)) => {
            if (0..f.tasks.len()).all(|i| done(i).is_some()) {
                match done(0) {
                    Some(Outcome::Value(v)) => Some(JoinResult::Value(v)),
                    _ => None,
                }
            } else {
                None
            }
        }
        (Kind::TryAll, Outcome::Thrown(..)) => {
            let all: Option<Vec<Value>> = (0..f.tasks.len())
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
    }
}

/// A task's branch function returned (with `outcome`). Either its form is complete or the
/// next task is chosen. At the outermost form the plan resumes after the join at once (no
/// task is left to run), and the join's result is returned as `Some` for its destination; a
/// nested form's spawner becomes a runnable task again, positioned at its join and holding
/// the result (CRAM's spawner is a thread woken by the completion: other threads may run
/// before it), and a decision picks the next task.
pub fn task_end(st: &mut State, outcome: Outcome, mode: ParMode, seen: &mut Seen) -> (Act, Option<Value>) {
    let Some(s) = sched_mut(st) else {
        return (Act::Unsupported("internal: no scheduler"), None);
    };
    let cur = s.current.clone();
    let Some((&last, up)) = cur.split_last() else {
        return (Act::Unsupported("internal: no running task"), None);
    };
    let Some(form) = s.form_mut(up) else {
        return (Act::Unsupported("internal: the running task's form is missing"), None);
    };
    form.tasks[last] = Task::Done(outcome.clone());
    let result = completion(form, &outcome);
    let parent = form.parent.clone();
    // An end that does not complete the form changes only the task's own entry (and the
    // globals in its footprint): whichever order siblings end in, the last one completes the
    // form with the same result (`par`: its first branch's value; `try-all`: every failure,
    // in textual order), and an end that evaporates siblings always completes (below).
    let Some(result) = result else {
        end_step(st);
        return (fresh(st, mode, seen), None);
    };
    // CRAM unwinds the tasks it evaporates, running their pending cleanups; seecer drops
    // them, so a form ending while one is inside an `unwind-protect` is not modelled.
    if s.form(up).is_some_and(Form::drops_cleanups) {
        return (
            Act::Unsupported(
                "a concurrent form ends while another of its branches is inside an `unwind-protect`: CRAM unwinds the evaporated branch and runs its cleanup, which seecer does not model",
            ),
            None,
        );
    }
    // Ending a form disables its other tasks (and frees their paths in the tree for a later
    // form of the same spawner): the step conflicts with every other.
    if let Some(l) = s.log.as_mut() {
        l.ended_form = true;
    }
    let unw = s.unw;
    if up.is_empty() {
        end_step(st);
        st.sched = None;
        parent.restore(st, unw);
        return (Act::Switched, Some(join_value(&result)));
    }
    let mut spawner = parent;
    spawner.joined = Some(join_value(&result));
    match s.task_mut(up) {
        Some(t) => *t = Task::Runnable(spawner),
        None => return (Act::Unsupported("internal: the spawning task is missing"), None),
    }
    end_step(st);
    (fresh(st, mode, seen), None)
}
