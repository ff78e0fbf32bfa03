//! The symbolic interpreter (paper §III-D2): runs one state instruction by instruction until
//! its path ends or it forks at a branch whose condition is feasible both ways.

use super::observer::{Observer, PathEnd, PathId};
use super::state::{sym_key, State};
use super::value::Value;
use super::{Incomplete, Options, StackEntry, Stats, Violation, ViolationKind};
use crate::cancel::CancelToken;
use crate::ipvl::{Expr, FuncId, InstrKind, Loc, Program, SymType};
use crate::solver::{SatResult, Solver};
use crate::term::{eval_bool, Const, Model, Sort, Term};
use rustc_hash::FxHashSet;
use std::sync::Arc;

mod calls;
mod eval;
mod hot;
mod par;
mod violations;

pub enum Exit {
    /// The path ended (or the run must stop); nothing to schedule.
    End,
    /// The state forked; both halves go back to the searcher.
    Fork(Box<State>),
    /// The state reached its innermost join (`merge`): it waits there for its siblings.
    Join,
}

/// Control flow after one instruction.
enum Flow {
    Next,
    Jump(usize),
    Stay,
    End,
    Fork(Box<State>),
}

pub struct Finished {
    pub paths: u64,
    /// Paths that reached the end of the program, and paths pruned by `assume` (vacuity).
    pub ended: u64,
    pub pruned: u64,
    pub reason: Option<Incomplete>,
    pub violations: Vec<Violation>,
    pub stats: Stats,
}

pub struct Executor<'a> {
    pub(super) prog: &'a Program,
    max_steps: u64,
    max_depth: usize,
    max_memory: u64,
    first: bool,
    cancel: &'a CancelToken,
    pub(super) solver: &'a mut dyn Solver,
    syms: Vec<(Arc<str>, SymType)>,
    reported: FxHashSet<(ViolationKind, Loc)>,
    /// With `--jobs`: what the workers share (violations reported, the stop flag).
    shared: Option<&'a super::parallel::Shared>,
    pub violations: Vec<Violation>,
    pub paths: u64,
    ended: u64,
    pruned: u64,
    /// How the current path ended, set where it ends (for the observer).
    end: Option<PathEnd>,
    pub reason: Option<Incomplete>,
    stop: bool,
    stats: Stats,
    trace_fn: Option<FuncId>,
    observer: Option<&'a mut dyn Observer>,
    next_path: PathId,
    /// Scheduling of concurrent forms (`sched.rs`): the mode, the plan's `perform` (each call
    /// is a step), and the compiler's throw flag, tag and value (a branch ending with a throw
    /// in flight fails).
    par: super::sched::ParMode,
    perform_fn: Option<FuncId>,
    throw_names: Option<[crate::ipvl::Name; 3]>,
    /// The compiler's count of pending `unwind-protect` cleanups (`sched::Pos::unwinding`).
    unwinding_name: Option<crate::ipvl::Name>,
    par_seen: super::sched::Seen,
    /// Globals read by the current instruction while a step's footprint is recorded
    /// (`por.rs`); moved into the state after each instruction.
    par_reads: Vec<crate::ipvl::Name>,
    /// Where the violation being reported happened, if not at the current instruction: the
    /// position and the callers' call sites (`violation_at`, a failure re-signalled after
    /// every handler declined it is reported at its `fail`).
    site: Option<Vec<(Option<FuncId>, usize)>>,
    fast: super::fast::FastPaths,
    /// With the `resolved` fast path: built-ins and constant operands, resolved at the start.
    resolved: Option<super::resolved::Resolved>,
    /// With the `builtins` fast path: the calls `interp/hot.rs` runs, decoded at the start.
    hot: Option<Box<super::resolved::HotCalls>>,
    /// State merging: the mode, and the program's joins and value flow (none when off).
    merge: super::merge::MergeMode,
    merge_plan: Option<Arc<super::merge::MergePlan>>,
    /// Pairs of states already found unmergeable (`merge/group.rs`).
    declines: super::merge::Declines,
    /// Each function's frame slots (`env.rs`), by function index.
    layouts: Vec<Arc<super::env::Layout>>,
    /// The argument vector `call` fills, kept empty between calls (its capacity is reused).
    args: Vec<Value>,
    /// With the `frames` fast path: returned frames' slots and call-stack nodes, reused.
    frame_pool: super::env::FramePool,
    frame_nodes: super::state::FrameNodes,
}

/// Resident memory is polled once per this many instructions (a read of `/proc/self/statm`
/// costs a few microseconds; an instruction a fraction of one).
const MEMORY_POLL: u64 = 1 << 14;

impl<'a> Executor<'a> {
    pub fn new(
        prog: &'a Program,
        opts: &Options,
        cancel: &'a CancelToken,
        solver: &'a mut dyn Solver,
        observer: Option<&'a mut dyn Observer>,
    ) -> Self {
        // Terms are built on the thread that runs the paths: the setting is per thread.
        crate::term::set_concrete_fast_path(opts.fast.concrete);
        Executor {
            prog,
            max_steps: opts.max_steps,
            max_depth: opts.max_depth,
            max_memory: opts.max_memory,
            first: opts.first,
            cancel,
            solver,
            syms: prog.syms(),
            reported: FxHashSet::default(),
            shared: None,
            violations: Vec::new(),
            paths: 0,
            ended: 0,
            pruned: 0,
            end: None,
            reason: None,
            stop: false,
            stats: Stats::default(),
            trace_fn: opts.trace.as_deref().and_then(|t| prog.functions.iter().position(|f| prog.name(f.name) == t)),
            observer,
            next_path: 1,
            par: opts.par,
            par_seen: Default::default(),
            par_reads: Vec::new(),
            site: None,
            merge: opts.merge,
            merge_plan: (opts.merge != super::merge::MergeMode::Off)
                .then(|| Arc::new(super::merge::MergePlan::new(prog))),
            declines: Default::default(),
            perform_fn: prog.functions.iter().position(|f| prog.name(f.name) == "perform"),
            throw_names: {
                let find = |s: &str| prog.names.iter().position(|n| &**n == s).map(|i| crate::ipvl::Name(i as u32));
                match (find("_throwing"), find("_throw_tag"), find("_throw_val")) {
                    (Some(a), Some(b), Some(c)) => Some([a, b, c]),
                    _ => None,
                }
            },
            unwinding_name: prog.names.iter().position(|n| &**n == "_unwinding").map(|i| crate::ipvl::Name(i as u32)),
            fast: opts.fast,
            resolved: opts.fast.resolved.then(|| super::resolved::Resolved::new(prog)),
            hot: opts.fast.builtins.then(|| Box::new(super::resolved::HotCalls::new(prog))),
            layouts: prog.functions.iter().map(|f| Arc::new(super::env::Layout::of(f))).collect(),
            args: Vec::new(),
            frame_pool: Default::default(),
            frame_nodes: Default::default(),
        }
    }

    pub fn stats(&self) -> &Stats {
        &self.stats
    }

    pub fn stopped(&self) -> bool {
        self.stop || self.cancel.is_cancelled() || self.shared.is_some_and(|s| s.stopped())
    }

    /// Makes this executor one of several workers of a run (see `parallel`).
    pub(super) fn share(&mut self, shared: &'a super::parallel::Shared) {
        self.shared = Some(shared);
        self.par_seen = shared.par_seen.clone();
    }

    /// Has any worker reported a violation of `kind` at `loc`?
    fn was_reported(&self, key: &(ViolationKind, Loc)) -> bool {
        match self.shared {
            Some(s) => s.was_reported(key),
            None => self.reported.contains(key),
        }
    }

    /// Claims the report of `kind` at `loc`; false if it was reported already.
    fn claim_report(&mut self, key: (ViolationKind, Loc)) -> bool {
        match self.shared {
            Some(s) => s.claim_report(key),
            None => self.reported.insert(key),
        }
    }

    /// Stops this run (every worker of it).
    fn stop_run(&mut self) {
        self.stop = true;
        if let Some(s) = self.shared {
            s.stop();
        }
    }

    /// Records that exploration is incomplete; the first reason wins.
    pub fn incomplete(&mut self, why: Incomplete) {
        if self.reason.is_none() {
            self.reason = Some(why);
        }
    }

    pub fn finish(self) -> Finished {
        let mut stats = self.stats;
        stats.solver = self.solver.stats();
        Finished {
            paths: self.paths,
            ended: self.ended,
            pruned: self.pruned,
            reason: self.reason,
            violations: self.violations,
            stats,
        }
    }

    /// Counts the current path as terminated, and how.
    fn end_path(&mut self, how: PathEnd) {
        self.paths += 1;
        match how {
            PathEnd::Finished => self.ended += 1,
            PathEnd::Pruned => self.pruned += 1,
            _ => {}
        }
        self.end = Some(how);
    }

    pub fn run_path(&mut self, st: &mut State) -> Exit {
        let exit = self.run_until_exit(st);
        match &exit {
            Exit::End => {
                self.flush_reads(st);
                super::sched::path_ended(st);
                let how = self.end.take().unwrap_or(PathEnd::Cut);
                if let Some(o) = self.observer.as_deref_mut() {
                    o.on_path_end(st.id, how);
                }
            }
            Exit::Fork(_) | Exit::Join => self.end = None,
        }
        exit
    }

    /// Merges what it can of a group of states that met at a join (`merge::merge_group`).
    pub fn merge_group(&mut self, group: Vec<State>) -> Vec<State> {
        let Some(plan) = self.merge_plan.clone() else { return group };
        let mut gs = super::merge::group::GroupStats::default();
        let obs = &mut self.observer;
        let out = super::merge::merge_group(group, self.merge, &plan, &mut self.declines, &mut gs, |id| {
            if let Some(o) = obs.as_deref_mut() {
                o.on_path_end(id, PathEnd::Merged);
            }
        });
        self.stats.merges += gs.merges;
        self.stats.merges_declined += gs.declined;
        self.stats.merges_skipped += gs.quick;
        out
    }

    fn run_until_exit(&mut self, st: &mut State) -> Exit {
        self.end = None;
        loop {
            if self.stop || self.shared.is_some_and(|s| s.stopped()) {
                return Exit::End;
            }
            if st.joins.arrived(st.func, st.ip, st.depth) {
                return Exit::Join;
            }
            if self.cancel.is_cancelled() {
                self.stop = true;
                return Exit::End;
            }
            st.steps += 1;
            self.stats.instructions += 1;
            if st.steps > self.max_steps {
                self.incomplete(Incomplete::MaxSteps(self.max_steps));
                return Exit::End;
            }
            if self.stats.instructions & (MEMORY_POLL - 1) == 0 && self.over_memory() {
                return Exit::End;
            }
            let body = self.prog.body(st.func);
            if st.ip >= body.len() {
                if st.func.is_some() {
                    // Falling off `end defun` returns false.
                    match self.do_return(st, Value::Scalar(Term::bool(false))) {
                        Flow::Stay => continue,
                        _ => return Exit::End,
                    }
                }
                self.end_path(PathEnd::Finished);
                return Exit::End;
            }
            if let Some(o) = self.observer.as_deref_mut() {
                // The spans of instructions `optimize` removed in front of this one first.
                for l in self.prog.covered(st.func, st.ip) {
                    o.on_covered(st.id, l, &st.pc);
                }
                o.on_instr(st.id, &body[st.ip].loc, &st.pc);
                o.on_step(st.id, st.func, st.ip);
            }
            let mut flow = self.step(st);
            if !self.par_reads.is_empty() {
                if let Flow::Fork(other) = &mut flow {
                    // Forked inside the instruction: both halves read what it read.
                    super::sched::note_reads(other, &self.par_reads);
                }
                self.flush_reads(st);
            }
            match flow {
                Flow::Next => st.ip += 1,
                Flow::Jump(t) => st.ip = t,
                Flow::Stay => {}
                Flow::End => return Exit::End,
                Flow::Fork(other) => return self.forked(st, other),
            }
        }
    }

    fn forked(&mut self, st: &mut State, mut other: Box<State>) -> Exit {
        self.flush_reads(st);
        self.stats.forks += 1;
        other.id = self.next_path;
        self.next_path += 1;
        if let Some(o) = self.observer.as_deref_mut() {
            o.on_fork(st.id, other.id);
        }
        Exit::Fork(other)
    }

    /// Moves the globals the last instruction read into the running step's footprint.
    pub(super) fn flush_reads(&mut self, st: &mut State) {
        if !self.par_reads.is_empty() {
            super::sched::note_reads(st, &self.par_reads);
            self.par_reads.clear();
        }
    }

    /// True (and the run stops) if the process holds more memory than `--max-memory`.
    fn over_memory(&mut self) -> bool {
        match super::memory::resident_bytes() {
            Some(b) if b > self.max_memory => {
                self.incomplete(Incomplete::MaxMemory(self.max_memory));
                self.stop_run();
                true
            }
            _ => false,
        }
    }

    fn step(&mut self, st: &mut State) -> Flow {
        let prog = self.prog;
        let instr = &prog.body(st.func)[st.ip];
        match &instr.kind {
            InstrKind::Label(_) => Flow::Next,
            InstrKind::Assign { dst, expr, is_let } => {
                if let Expr::Call(c) = expr {
                    if let Some(table) = self.hot.take() {
                        // Taken out for the call (a move, no reference count touched).
                        let flow = table.at(st.func, st.ip).and_then(|h| self.hot_call(st, h, c, *dst, *is_let));
                        self.hot = Some(table);
                        if let Some(flow) = flow {
                            return flow;
                        }
                    }
                    return self.call(st, c);
                }
                let Some(v) = self.expr(st, expr) else {
                    return Flow::End;
                };
                if *is_let {
                    st.bind(*dst, v)
                } else {
                    st.assign(*dst, v)
                }
                Flow::Next
            }
            InstrKind::Unlet(n) => {
                if st.unbind(*n) {
                    Flow::Next
                } else {
                    self.error(
                        st,
                        ViolationKind::UndefinedVariable,
                        format!("`unlet` of undefined variable `{}`", prog.source_name(*n)),
                    );
                    Flow::End
                }
            }
            InstrKind::Sym(n, t, display) => {
                let base: Arc<str> = match display {
                    None => prog.names[n.0 as usize].clone(),
                    Some(o) => {
                        let Some(v) = self.operand_ref(st, o) else { return Flow::End };
                        match &*v {
                            // Names are lower case, whether written or computed (a `~a`
                            // of a symbol prints it upper case): "pit-1-x", as in docs/cpl.md.
                            Value::Scalar(t) => match t.as_const() {
                                Some(Const::Str(s)) => Arc::from(s.to_lowercase()),
                                None if t.sort() == Sort::Str => {
                                    self.error(
                                        st,
                                        ViolationKind::Unsupported,
                                        "a `sym` name computed from a symbolic value is not supported".into(),
                                    );
                                    return Flow::End;
                                }
                                _ => {
                                    self.error(
                                        st,
                                        ViolationKind::TypeError,
                                        format!("a `sym` name must be a concrete string, got {}", v.type_name()),
                                    );
                                    return Flow::End;
                                }
                            },
                            Value::Symbol(s) => Arc::from(s.to_lowercase()),
                            _ => {
                                self.error(
                                    st,
                                    ViolationKind::TypeError,
                                    format!("a `sym` name must be a string, got {}", v.type_name()),
                                );
                                return Flow::End;
                            }
                        }
                    }
                };
                super::sched::note_sym(st, &base);
                let count = st.sym_counts.get(&base).map_or(0, |c| c.0) + 1;
                st.sym_counts.insert(base.clone(), (count, *t));
                let name = sym_key(&base, count);
                st.assign(*n, Value::Scalar(Term::var(&name, sort_of(*t))));
                Flow::Next
            }
            InstrKind::Goto { target, .. } => Flow::Jump(*target),
            InstrKind::If { cond, target, .. } => {
                let Some(c) = self.condition(st, cond, "if") else {
                    return Flow::End;
                };
                // A concrete condition jumps without a term cloned.
                if let Some(b) = c.as_bool() {
                    return if b { Flow::Jump(*target) } else { Flow::Next };
                }
                let c = c.into_owned();
                self.branch(st, c, *target)
            }
            InstrKind::Assume(o) => {
                let Some(c) = self.condition(st, o, "assume") else {
                    return Flow::End;
                };
                if c.as_bool() == Some(true) {
                    return Flow::Next;
                }
                let c = c.into_owned();
                if self.assume(st, c) {
                    Flow::Next
                } else {
                    self.end_path(PathEnd::Pruned);
                    Flow::End
                }
            }
            InstrKind::Assert(o, msg) => {
                let Some(c) = self.condition(st, o, "assert") else {
                    return Flow::End;
                };
                // A concrete `true` (most): no term cloned, no message made.
                if c.as_bool() == Some(true) {
                    return Flow::Next;
                }
                let c = c.into_owned();
                let message = match msg {
                    Some(m) => m.to_string(),
                    None => format!("assertion `{}` may fail", crate::ipvl::print_operand(prog, o)),
                };
                if self.require(st, c, ViolationKind::Assert, &message) {
                    Flow::Next
                } else {
                    Flow::End
                }
            }
            InstrKind::Return(o) => {
                let Some(v) = self.operand(st, o) else {
                    return Flow::End;
                };
                if st.func.is_none() {
                    self.end_path(PathEnd::Finished);
                    return Flow::End;
                }
                self.do_return(st, v)
            }
            InstrKind::Call(c) => self.call(st, c),
        }
    }

    // ----- verification primitives -----

    /// Adds `c` to the path condition if feasible; false if the path is infeasible under it.
    fn assume(&mut self, st: &mut State, c: Term) -> bool {
        match c.as_bool() {
            Some(true) => return true,
            Some(false) => return false,
            None => {}
        }
        if st.known.contains(&c) {
            return true;
        }
        match self.solver.check(&st.pc, &c, Some(&st.model)) {
            SatResult::Sat(m) => {
                st.known.insert(c.clone());
                st.pc = st.pc.and(c);
                st.model = m;
                true
            }
            SatResult::Unsat => false,
            SatResult::Unknown(r) => {
                self.solver_unknown(r);
                false
            }
        }
    }

    /// Checks that `ok` holds on this path; reports a violation if it can fail, then continues
    /// under `ok`. False if the path cannot continue.
    pub(super) fn require(&mut self, st: &mut State, ok: Term, kind: ViolationKind, message: &str) -> bool {
        if ok.as_bool() == Some(true) || st.known.contains(&ok) {
            return true;
        }
        let loc = self.prog.body(st.func)[st.ip].loc;
        if !self.was_reported(&(kind, loc)) {
            match self.solver.check(&st.pc, &Term::not(&ok), Some(&st.model)) {
                SatResult::Sat(m) => {
                    let cond = st.pc.and(Term::not(&ok)).conjunction();
                    // The violating half ends here (unless another worker just reported the
                    // same violation); this state goes on under `ok`.
                    if self.report(st, kind, message.to_string(), &m, cond) {
                        self.paths += 1;
                    }
                    if self.stop {
                        self.end = Some(PathEnd::Violated);
                        return false;
                    }
                }
                SatResult::Unsat => {
                    st.known.insert(ok);
                    return true;
                }
                SatResult::Unknown(r) => self.solver_unknown(r),
            }
        }
        self.assume(st, ok)
    }

    fn branch(&mut self, st: &mut State, c: Term, target: usize) -> Flow {
        if let Some(b) = c.as_bool() {
            return if b { Flow::Jump(target) } else { Flow::Next };
        }
        let not_c = Term::not(&c);
        // Decided earlier on this path: no solver call.
        if st.known.contains(&c) {
            return Flow::Jump(target);
        }
        if st.known.contains(&not_c) {
            return Flow::Next;
        }
        // The state's model decides one side; only the other needs the solver.
        let decided = eval_bool(&c, &st.model);
        let (first, second) = match decided {
            Some(false) => (not_c.clone(), c.clone()),
            _ => (c.clone(), not_c.clone()),
        };
        // The side the model decides is satisfiable with that very model.
        let r1 = match decided {
            Some(_) => SatResult::Sat(st.model.clone()),
            None => self.solver.check(&st.pc, &first, Some(&st.model)),
        };
        let r2 = self.solver.check(&st.pc, &second, Some(&st.model));
        let taken = |r: &SatResult| matches!(r, SatResult::Sat(_));
        for r in [&r1, &r2] {
            if let SatResult::Unknown(why) = r {
                self.solver_unknown(why.clone());
            }
        }
        let first_is_true = first == c;
        let (rt, rf) = if first_is_true { (r1, r2) } else { (r2, r1) };
        match (taken(&rt), taken(&rf)) {
            (true, true) => {
                // The halves may meet again at the branch's join (`merge`), outside any
                // concurrent form.
                if let Some(plan) = &self.merge_plan {
                    if st.sched.is_none() {
                        if let Some(ip) = plan.join_of(st.func, st.ip) {
                            let j = super::merge::JoinPoint { id: 0, func: st.func, ip, depth: st.depth };
                            st.joins = st.joins.push(j);
                        }
                    }
                }
                let mut other = st.clone();
                if let SatResult::Sat(m) = rf {
                    other.known.insert(not_c.clone());
                    other.pc = other.pc.and(not_c);
                    other.model = m;
                    other.ip += 1;
                }
                if let SatResult::Sat(m) = rt {
                    st.known.insert(c.clone());
                    st.pc = st.pc.and(c);
                    st.model = m;
                    st.ip = target;
                }
                Flow::Fork(Box::new(other))
            }
            // One side infeasible: the other is implied by the path condition.
            (true, false) => {
                st.known.insert(c);
                Flow::Jump(target)
            }
            (false, true) => {
                st.known.insert(not_c);
                Flow::Next
            }
            (false, false) => Flow::End,
        }
    }
}

pub(super) fn sort_of(t: SymType) -> Sort {
    match t {
        SymType::Int => Sort::Int,
        SymType::Real => Sort::Real,
        SymType::Bool => Sort::Bool,
        SymType::Str => Sort::Str,
    }
}

/// `v` with every scalar replaced by its value under `m`.
pub fn concretize(v: &Value, m: &Model) -> Value {
    match v {
        Value::Scalar(t) => match crate::term::eval(t, m) {
            Some(c) => Value::Scalar(Term::constant(c)),
            None => v.clone(),
        },
        Value::Float(t, f) => match crate::term::eval(t, m) {
            Some(c) => Value::Float(Term::constant(c), *f),
            None => v.clone(),
        },
        Value::Char(t) => match crate::term::eval(t, m) {
            Some(c) => Value::Char(Term::constant(c)),
            None => v.clone(),
        },
        Value::Symbol(_) => v.clone(),
        Value::List(l) => Value::List(l.with_items(l.iter().map(|x| concretize(x, m)).collect())),
        Value::Desig(d) => Value::Desig(Arc::new(super::value::Designator {
            kind: d.kind.clone(),
            props: d.props.iter().map(|(k, x)| (k.clone(), concretize(x, m))).collect(),
        })),
    }
}
