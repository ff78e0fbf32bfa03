//! Symbolic execution states (paper §III-D1): path condition, instruction pointer, variable
//! maps and call stack. Everything is shared at a fork, so forking a state is a handful of
//! reference-count increments; variables are slots copied on write (`env.rs`).

use super::value::Value;
use crate::ipvl::{FuncId, Name};
use crate::solver::PathCond;
use crate::term::Model;
use std::sync::Arc;

/// Variable maps are hashed by small integers and term ids: no need for SipHash.
type FxBuild = std::hash::BuildHasherDefault<rustc_hash::FxHasher>;
/// A persistent hash map (cheap to clone at a fork).
type PMap<K, V> = imbl::GenericHashMap<K, V, FxBuild, imbl::shared_ptr::DefaultSharedPtr>;
/// A persistent hash set.
type PSet<T> = imbl::GenericHashSet<T, FxBuild, imbl::shared_ptr::DefaultSharedPtr>;

pub use super::env::Env;

/// A suspended caller: where to resume and its local variables.
#[derive(Clone, Default)]
pub struct Frame {
    pub func: Option<FuncId>,
    /// Index of the call instruction in the caller's body.
    pub call_ip: usize,
    pub env: Env,
    /// The arguments of the call this frame waits for, if that function is traced.
    pub traced: Option<Arc<[Value]>>,
}

/// One call of the traced function (the plan interface `perform`): its arguments and, once it
/// returned, its result.
#[derive(Clone, Debug)]
pub struct TraceEvent {
    pub args: Arc<[Value]>,
    pub result: Option<Value>,
}

/// The calls of the traced function on a path, as a persistent list (latest first). A merged
/// state's trace is a choice between its two paths' traces (`Trace::choice`), resolved under a
/// model of the merged path condition: the trace of the path that model takes.
#[derive(Clone, Default)]
pub struct Trace(Option<Arc<TraceNode>>);

enum TraceNode {
    Event(TraceEvent, Trace),
    /// `if cond then a else b`.
    Choice(crate::term::Term, Trace, Trace),
}

impl Trace {
    /// The same list (shared, so equal).
    pub fn same(&self, other: &Trace) -> bool {
        match (&self.0, &other.0) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
    pub fn push(&self, e: TraceEvent) -> Trace {
        Trace(Some(Arc::new(TraceNode::Event(e, self.clone()))))
    }
    /// The trace of `a` where `cond` holds, else of `b` (a merge, `merge::states`).
    pub fn choice(cond: &crate::term::Term, a: &Trace, b: &Trace) -> Trace {
        if a.same(b) {
            return a.clone();
        }
        Trace(Some(Arc::new(TraceNode::Choice(cond.clone(), a.clone(), b.clone()))))
    }
    /// The events under `model`, oldest first. A choice whose condition `model` does not
    /// decide (it always does for a model of the path condition: the condition is over the
    /// path's syms) takes its first trace.
    pub fn to_vec(&self, model: &crate::term::Model) -> Vec<TraceEvent> {
        let mut v = Vec::new();
        let mut cur = &self.0;
        while let Some(n) = cur {
            match &**n {
                TraceNode::Event(e, rest) => {
                    v.push(e.clone());
                    cur = &rest.0;
                }
                TraceNode::Choice(c, a, b) => {
                    cur = if crate::term::eval_bool(c, model) == Some(false) { &b.0 } else { &a.0 };
                }
            }
        }
        v.reverse();
        v
    }
}

/// Call-stack nodes kept for reuse by [`Frames::push_reusing`] (issue 11: a call allocated
/// one and its return freed it). Each holds an empty frame and no rest; at most
/// [`FrameNodes::MAX`].
#[derive(Default)]
pub struct FrameNodes(Vec<Arc<(Frame, Frames)>>);

impl FrameNodes {
    const MAX: usize = 64;
}

/// A persistent call stack (innermost caller first).
#[derive(Clone, Default)]
pub struct Frames(Option<Arc<(Frame, Frames)>>);

// Both lists are unlinked iteratively: a deep recursion (or a long trace) would otherwise be
// dropped by a recursion as deep as the list.
impl Drop for Frames {
    fn drop(&mut self) {
        let mut next = self.0.take();
        while let Some(n) = next {
            next = Arc::into_inner(n).and_then(|(_, mut rest)| rest.0.take());
        }
    }
}

impl Drop for Trace {
    fn drop(&mut self) {
        let mut todo: Vec<Arc<TraceNode>> = self.0.take().into_iter().collect();
        while let Some(n) = todo.pop() {
            match Arc::into_inner(n) {
                Some(TraceNode::Event(_, mut rest)) => todo.extend(rest.0.take()),
                Some(TraceNode::Choice(_, mut a, mut b)) => {
                    todo.extend(a.0.take());
                    todo.extend(b.0.take());
                }
                None => {}
            }
        }
    }
}

impl Frames {
    /// The same stack (shared, so equal).
    pub fn same(&self, other: &Frames) -> bool {
        match (&self.0, &other.0) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
    pub fn push(&self, f: Frame) -> Frames {
        Frames(Some(Arc::new((f, self.clone()))))
    }
    pub fn pop(&self) -> Option<(Frame, Frames)> {
        self.0.as_ref().map(|n| (n.0.clone(), n.1.clone()))
    }
    /// Removes the innermost frame and returns it: moved out when this stack is its only
    /// holder (a return on an unforked path), else cloned.
    pub fn pop_owned(&mut self) -> Option<Frame> {
        let n = self.0.take()?;
        match Arc::try_unwrap(n) {
            Ok((f, mut rest)) => {
                self.0 = rest.0.take();
                Some(f)
            }
            Err(n) => {
                self.0 = n.1 .0.clone();
                Some(n.0.clone())
            }
        }
    }
    /// Pushes `f`, in a node from `spare` if it has one (no allocation).
    pub fn push_reusing(&mut self, f: Frame, spare: &mut FrameNodes) {
        let rest = Frames(self.0.take());
        if let Some(mut n) = spare.0.pop() {
            if let Some(slot) = Arc::get_mut(&mut n) {
                *slot = (f, rest);
                self.0 = Some(n);
                return;
            }
        }
        self.0 = Some(Arc::new((f, rest)));
    }
    /// [`Self::pop_owned`], keeping the emptied node in `spare` for the next push.
    pub fn pop_reusing(&mut self, spare: &mut FrameNodes) -> Option<Frame> {
        let mut n = self.0.take()?;
        match Arc::get_mut(&mut n) {
            Some((f, rest)) => {
                let f = std::mem::take(f);
                self.0 = rest.0.take();
                if spare.0.len() < FrameNodes::MAX {
                    spare.0.push(n);
                }
                Some(f)
            }
            None => {
                self.0 = n.1 .0.clone();
                Some(n.0.clone())
            }
        }
    }
    /// Rewrites every frame's variables with `f` (see [`Env::rewrite`]); the stack is
    /// rebuilt only if a frame changed.
    pub fn rewrite(&mut self, f: &mut impl FnMut(&Value) -> Option<Value>) {
        let mut frames: Vec<Frame> = self.iter().cloned().collect();
        let mut any = false;
        for fr in &mut frames {
            any |= fr.env.rewrite(f);
        }
        if any {
            let mut out = Frames::default();
            for fr in frames.into_iter().rev() {
                out = out.push(fr);
            }
            *self = out;
        }
    }

    pub fn iter(&self) -> impl Iterator<Item = &Frame> {
        let mut cur = &self.0;
        std::iter::from_fn(move || {
            let n = cur.as_ref()?;
            cur = &n.1 .0;
            Some(&n.0)
        })
    }
}

#[derive(Clone)]
pub struct State {
    /// This path's identity for observers (a fork's new half gets a fresh one).
    pub id: super::observer::PathId,
    pub pc: PathCond,
    /// A model of `pc` (invariant): lets most queries be answered without the solver.
    pub model: Arc<Model>,
    /// The function executing (`None`: top level) and the next instruction in its body.
    pub func: Option<FuncId>,
    pub ip: usize,
    /// The current function's frame (unused at top level, where `globals` is the frame).
    pub env: Env,
    pub globals: Env,
    pub frames: Frames,
    pub depth: usize,
    /// Instructions executed on this path (for `--max-steps`).
    pub steps: u64,
    /// How often each `sym` name has been executed on this path (for unique variable names),
    /// and its type.
    pub sym_counts: PMap<Arc<str>, (u32, crate::ipvl::SymType)>,
    pub trace: Trace,
    /// Conditions known to hold on this path (implied by `pc`, or in it): a condition found
    /// here again needs no solver call.
    pub known: PSet<crate::term::Term>,
    /// The scheduler of the `par`/`pursue`/`try-all` running, if any (`sched.rs`).
    pub sched: Option<Arc<super::sched::Sched>>,
    /// The joins this state is on the way to (`merge`), innermost first.
    pub joins: super::merge::JoinStack,
}

impl State {
    pub fn initial() -> State {
        State {
            id: 0,
            pc: PathCond::new(),
            model: Arc::new(Model::default()),
            func: None,
            ip: 0,
            env: Env::default(),
            globals: Env::default(),
            frames: Frames::default(),
            depth: 0,
            steps: 0,
            sym_counts: PMap::default(),
            trace: Trace::default(),
            known: PSet::default(),
            sched: None,
            joins: Default::default(),
        }
    }

    fn frame_has(&self, n: Name) -> bool {
        self.func.is_some() && self.env.has(n)
    }

    /// True if `n` here names a global (the current frame does not bind it).
    pub fn is_global(&self, n: Name) -> bool {
        !self.frame_has(n)
    }

    #[inline]
    pub fn lookup(&self, n: Name) -> Option<&Value> {
        if self.func.is_some() {
            if let Some(v) = self.env.get(n) {
                return Some(v);
            }
        }
        self.globals.get(n)
    }

    /// `n := v`: the innermost binding in this frame, else the top-level one, else a new
    /// binding in this frame.
    pub fn assign(&mut self, n: Name, v: Value) {
        let v = if self.func.is_some() {
            match self.env.set_bound(n, v) {
                Ok(()) => return,
                Err(v) => v,
            }
        } else {
            v
        };
        if self.func.is_none() || self.globals.has(n) {
            super::sched::note_write(self, n);
            self.globals.set(n, v)
        } else {
            self.env.set(n, v)
        }
    }

    /// `let n := v`: a new binding in the current frame.
    pub fn bind(&mut self, n: Name, v: Value) {
        if self.func.is_some() {
            self.env.push(n, v)
        } else {
            super::sched::note_write(self, n);
            self.globals.push(n, v)
        }
    }

    /// `unlet n`; false if `n` is unbound.
    pub fn unbind(&mut self, n: Name) -> bool {
        if self.frame_has(n) {
            self.env.pop(n)
        } else {
            super::sched::note_write(self, n);
            self.globals.pop(n)
        }
    }
}

/// The name of the `k`-th draw (from 1) of the sym named `base`: `base` itself, then
/// `base#2`, `base#3`… A name that contains `#` is always suffixed (`x#2` first drawn is
/// `x#2#1`), so no draw of one name can be taken for a draw of another: the suffix after the
/// last `#` is the draw number. `lisp/seecer-prelude.lisp`'s `sym-key` is the same rule.
pub fn sym_key(base: &str, k: u32) -> String {
    if k == 1 && !base.contains('#') {
        base.to_string()
    } else {
        format!("{base}#{k}")
    }
}
