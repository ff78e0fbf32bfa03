//! A brute-force oracle for `par`/`pursue`/`try-all` programs (with nesting): small random
//! programs over three globals and a log, their CPL text, and every outcome of every
//! schedule of their steps with every choice of their `sym-bool`s, computed without seecer.
//!
//! A leaf branch is a list of segments: segment 0 runs before its first `perform`, segment j
//! is the j-th `perform` (pure) and the code up to the next. A nested branch runs its `pre`
//! code, then a concurrent form of leaf branches, then its `post` code; the spawn ends its
//! step, and when the nested form completes the spawner becomes a runnable task again (a
//! `Post` task: its resumed step is the `post` code, or the re-raised failure of the nested
//! form), which a schedule may run after other tasks' steps (docs/cpl.md). A failure ends
//! the branch; forms complete as CRAM's do.

use std::collections::BTreeSet;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Par,
    Pursue,
    TryAll,
}

#[derive(Clone, Debug)]
pub enum Op {
    Incr(usize),
    Set(usize, i64),
    /// `g_d := g_s + 1`.
    Copy(usize, usize),
    Log(i64),
    /// Fails if `g = k`.
    FailIf(usize, i64),
    /// `(when (sym-bool 'name) (incf g))`.
    SymIncr(&'static str, usize),
    /// `(when (sym-bool 'name) (cpl:fail …))`.
    SymFail(&'static str),
}

#[derive(Clone, Debug)]
pub enum Branch {
    Leaf(Vec<Vec<Op>>),
    /// `handled`: the nested form is inside a `with-failure-handling` of the spawner whose
    /// clause returns `nil` (its failure is taken there, and `post` runs).
    Nested {
        pre: Vec<Op>,
        kind: Kind,
        branches: Vec<Branch>,
        post: Vec<Op>,
        handled: bool,
    },
}

/// The observable outcome: the form's value (`None`: it failed), the globals, the log
/// (latest first, as `push` builds it).
pub type Outcome = (Option<usize>, [i64; 3], Vec<i64>);

fn form_name(k: Kind) -> &'static str {
    match k {
        Kind::Par => "cpl:par",
        Kind::Pursue => "cpl:pursue",
        Kind::TryAll => "cpl:try-all",
    }
}

fn op_text(o: &Op) -> String {
    match o {
        Op::Incr(g) => format!("(incf *g{g}*)"),
        Op::Set(g, k) => format!("(setf *g{g}* {k})"),
        Op::Copy(d, s) => format!("(setf *g{d}* (+ *g{s}* 1))"),
        Op::Log(i) => format!("(push {i} *log*)"),
        Op::FailIf(g, k) => format!("(when (= *g{g}* {k}) (cpl:fail \"g{g} is {k}\"))"),
        Op::SymIncr(n, g) => format!("(when (sym-bool '{n}) (incf *g{g}*))"),
        Op::SymFail(n) => format!("(when (sym-bool '{n}) (cpl:fail \"{n}\"))"),
    }
}

fn branch_text(b: &Branch, i: usize, out: &mut String) {
    match b {
        Branch::Leaf(segs) => {
            out.push_str("(progn");
            for (j, seg) in segs.iter().enumerate() {
                if j > 0 {
                    out.push_str(&format!(" (perform {i})"));
                }
                for o in seg {
                    out.push(' ');
                    out.push_str(&op_text(o));
                }
            }
            out.push_str(&format!(" :b{i})"));
        }
        Branch::Nested { pre, kind, branches, post, handled } => {
            out.push_str("(progn");
            for o in pre {
                out.push(' ');
                out.push_str(&op_text(o));
            }
            if *handled {
                out.push_str(" (cpl:with-failure-handling ((cpl:plan-failure (e) (return nil)))");
            }
            out.push_str(&format!(" ({}", form_name(*kind)));
            for (j, c) in branches.iter().enumerate() {
                out.push(' ');
                branch_text(c, 10 * (i + 1) + j, out);
            }
            out.push(')');
            if *handled {
                out.push(')');
            }
            for o in post {
                out.push(' ');
                out.push_str(&op_text(o));
            }
            out.push_str(&format!(" :b{i})"));
        }
    }
}

/// The plan: `tail` sees the outcome as `out`, a list `(v g0 g1 g2 log)`.
pub fn plan(kind: Kind, bs: &[Branch], tail: &str) -> String {
    let mut form = format!("({}", form_name(kind));
    for (i, b) in bs.iter().enumerate() {
        form.push(' ');
        branch_text(b, i, &mut form);
    }
    form.push(')');
    format!(
        "(defvar *g0* 0) (defvar *g1* 0) (defvar *g2* 0) (defvar *log* nil)
         (defun perform (x) x)
         (let* ((v (cpl:top-level (cpl:with-failure-handling ((cpl:plan-failure (e) (return :failed))) {form})))
                (out (list v *g0* *g1* *g2* *log*)))
           {tail})"
    )
}

/// An outcome as a quoted Lisp list, comparable with `out` by `equal`.
pub fn quote(o: &Outcome) -> String {
    let v = match o.0 {
        Some(i) => format!(":b{i}"),
        None => ":failed".into(),
    };
    let log = if o.2.is_empty() {
        "nil".to_string()
    } else {
        format!("({})", o.2.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(" "))
    };
    format!("'({v} {} {} {} {log})", o.1[0], o.1[1], o.1[2])
}

#[derive(Clone)]
enum T<'a> {
    Leaf {
        segs: &'a [Vec<Op>],
        next: usize,
        id: usize,
    },
    Owner {
        b: &'a Branch,
        id: usize,
    },
    Nested {
        kind: Kind,
        tasks: Vec<T<'a>>,
        post: &'a [Op],
        id: usize,
        handled: bool,
    },
    /// A spawner whose nested form completed (`failed`: with a failure, which it re-raises
    /// unless `handled`).
    Post {
        post: &'a [Op],
        id: usize,
        failed: bool,
    },
    Done(Option<usize>),
}

#[derive(Clone)]
struct World<'a> {
    g: [i64; 3],
    log: Vec<i64>,
    root: Vec<T<'a>>,
    result: Option<Option<usize>>,
}

/// Runs `ops` from `w`: every choice of the syms, each with whether it failed.
fn exec<'a>(w: World<'a>, ops: &[Op]) -> Vec<(World<'a>, bool)> {
    let mut out = Vec::new();
    let mut todo = vec![(w, 0usize)];
    while let Some((mut w, mut i)) = todo.pop() {
        let mut failed = false;
        while i < ops.len() && !failed {
            match &ops[i] {
                Op::Incr(g) => w.g[*g] += 1,
                Op::Set(g, k) => w.g[*g] = *k,
                Op::Copy(d, s) => w.g[*d] = w.g[*s] + 1,
                Op::Log(x) => w.log.insert(0, *x),
                Op::FailIf(g, k) => failed = w.g[*g] == *k,
                Op::SymIncr(_, g) => {
                    todo.push((w.clone(), i + 1));
                    w.g[*g] += 1;
                }
                Op::SymFail(_) => {
                    todo.push((w.clone(), i + 1));
                    failed = true;
                }
            }
            i += 1;
        }
        out.push((w, failed));
    }
    out
}

fn complete(kind: Kind, tasks: &[T]) -> Option<Option<usize>> {
    let done: Vec<Option<Option<usize>>> =
        tasks.iter().map(|t| if let T::Done(r) = t { Some(*r) } else { None }).collect();
    let any_fail = done.contains(&Some(None));
    let first_ok = done.iter().flatten().flatten().next().copied();
    let all = done.iter().all(|d| d.is_some());
    match kind {
        Kind::Par if any_fail => Some(None),
        Kind::Par if all => done[0].flatten().map(Some),
        Kind::Pursue if first_ok.is_some() || any_fail => Some(first_ok),
        Kind::TryAll if first_ok.is_some() => Some(first_ok),
        Kind::TryAll if all => Some(None),
        _ => None,
    }
}

fn task_at<'a, 'b>(ts: &'b mut [T<'a>], path: &[usize]) -> &'b mut T<'a> {
    let (first, rest) = path.split_first().expect("a path");
    let t = &mut ts[*first];
    if rest.is_empty() {
        return t;
    }
    match t {
        T::Nested { tasks, .. } => task_at(tasks, rest),
        _ => panic!("not nested"),
    }
}

/// The task at `path` ended with `r` (exactly one task ends at a time, so at most one form
/// completes; its spawner then waits to be scheduled).
fn end_task<'a>(mut w: World<'a>, path: &[usize], r: Option<usize>) -> Vec<World<'a>> {
    *task_at(&mut w.root, path) = T::Done(r);
    let (_, up) = path.split_last().expect("a path");
    let done = if up.is_empty() {
        complete(w.kind_root(), &w.root)
    } else {
        match task_at(&mut w.root, up) {
            T::Nested { kind, tasks, .. } => complete(*kind, tasks),
            _ => panic!("not nested"),
        }
    };
    let Some(res) = done else { return vec![w] };
    if up.is_empty() {
        w.result = Some(res);
        return vec![w];
    }
    let t = task_at(&mut w.root, up);
    let (post, id, handled) = match t {
        T::Nested { post, id, handled, .. } => (*post, *id, *handled),
        _ => panic!("not nested"),
    };
    *t = T::Post { post, id, failed: res.is_none() && !handled };
    vec![w]
}

impl World<'_> {
    fn kind_root(&self) -> Kind {
        ROOT_KIND.with(|k| k.get())
    }
}

thread_local! {
    static ROOT_KIND: std::cell::Cell<Kind> = const { std::cell::Cell::new(Kind::Par) };
}

fn runnable(ts: &[T], path: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
    for (i, t) in ts.iter().enumerate() {
        path.push(i);
        match t {
            T::Leaf { .. } | T::Owner { .. } | T::Post { .. } => out.push(path.clone()),
            T::Nested { tasks, .. } => runnable(tasks, path, out),
            T::Done(_) => {}
        }
        path.pop();
    }
}

fn step<'a>(w: &World<'a>, path: &[usize]) -> Vec<World<'a>> {
    let mut w = w.clone();
    match task_at(&mut w.root, path).clone() {
        T::Leaf { segs, next, id } => exec(w, &segs[next])
            .into_iter()
            .flat_map(|(mut w, failed)| {
                if failed {
                    end_task(w, path, None)
                } else if next + 1 == segs.len() {
                    end_task(w, path, Some(id))
                } else {
                    *task_at(&mut w.root, path) = T::Leaf { segs, next: next + 1, id };
                    vec![w]
                }
            })
            .collect(),
        T::Owner { b: Branch::Nested { pre, kind, branches, post, handled }, id } => exec(w, pre)
            .into_iter()
            .flat_map(|(mut w, failed)| {
                if failed {
                    return end_task(w, path, None);
                }
                let tasks = branches.iter().enumerate().map(|(j, c)| task_of(c, 10 * (id + 1) + j)).collect();
                *task_at(&mut w.root, path) = T::Nested { kind: *kind, tasks, post, id, handled: *handled };
                vec![w]
            })
            .collect(),
        // The nested form failed: so does its spawner, when it runs again.
        T::Post { failed: true, .. } => end_task(w, path, None),
        T::Post { post, id, failed: false } => exec(w, post)
            .into_iter()
            .flat_map(|(w, failed)| end_task(w, path, if failed { None } else { Some(id) }))
            .collect(),
        _ => panic!("not runnable"),
    }
}

fn task_of(b: &Branch, id: usize) -> T<'_> {
    match b {
        Branch::Leaf(segs) => T::Leaf { segs, next: 0, id },
        Branch::Nested { .. } => T::Owner { b, id },
    }
}

/// Every outcome of every schedule and sym choice, and how many executions there are.
pub fn outcomes(kind: Kind, bs: &[Branch]) -> (u64, BTreeSet<Outcome>) {
    ROOT_KIND.with(|k| k.set(kind));
    let root = bs.iter().enumerate().map(|(i, b)| task_of(b, i)).collect();
    let mut todo = vec![World { g: [0; 3], log: Vec::new(), root, result: None }];
    let (mut n, mut out) = (0, BTreeSet::new());
    while let Some(w) = todo.pop() {
        if let Some(r) = w.result {
            n += 1;
            out.insert((r, w.g, w.log.clone()));
            continue;
        }
        let mut ps = Vec::new();
        runnable(&w.root, &mut Vec::new(), &mut ps);
        for p in ps {
            todo.extend(step(&w, &p));
        }
    }
    (n, out)
}

/// A deterministic generator of small programs.
pub struct Gen {
    state: u64,
    /// A leaf has 1 to `max_segs` steps.
    max_segs: u64,
}

impl Gen {
    pub fn new(seed: u64) -> Gen {
        Gen { state: seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1, max_segs: 3 }
    }
    fn next(&mut self, n: u64) -> u64 {
        self.state ^= self.state << 13;
        self.state ^= self.state >> 7;
        self.state ^= self.state << 17;
        self.state % n
    }
    fn op(&mut self, branch: usize, shared: bool) -> Op {
        // With `shared` off, each branch keeps to its own global (independent branches).
        let g = |s: &mut Gen| if shared { s.next(3) as usize } else { branch % 3 };
        const SYMS: [&str; 3] = ["c0", "c1", "c2"];
        match self.next(9) {
            0 | 1 => Op::Incr(g(self)),
            2 => Op::Set(g(self), self.next(3) as i64),
            3 => Op::Copy(g(self), g(self)),
            4 if shared => Op::Log(branch as i64),
            5 => Op::FailIf(g(self), 1 + self.next(2) as i64),
            6 => Op::SymIncr(if shared { SYMS[self.next(2) as usize] } else { SYMS[branch % 3] }, g(self)),
            7 if self.next(2) == 0 => Op::SymFail(if shared { "s" } else { SYMS[branch % 3] }),
            _ => Op::Incr(g(self)),
        }
    }
    fn leaf(&mut self, branch: usize, shared: bool) -> Branch {
        let segs = 1 + self.next(self.max_segs) as usize;
        Branch::Leaf((0..segs).map(|_| (0..self.next(3)).map(|_| self.op(branch, shared)).collect()).collect())
    }
    /// A nested branch (number `i` of its form) of two leaves, or (if `deeper`) of a leaf
    /// and another nested branch of two leaves; its form's failure is handled in the spawner
    /// one time in three.
    fn nested(&mut self, i: usize, shared: bool, deeper: bool) -> Branch {
        let kind = [Kind::Par, Kind::Pursue, Kind::TryAll][self.next(3) as usize];
        let pre = (0..self.next(2)).map(|_| self.op(i, shared)).collect();
        let post = (0..self.next(2)).map(|_| self.op(i, shared)).collect();
        let mut branches: Vec<Branch> = (0..2).map(|_| self.leaf(i, shared)).collect();
        if deeper {
            let j = self.next(2) as usize;
            branches[j] = self.nested(i, shared, false);
        }
        let handled = self.next(3) == 0;
        Branch::Nested { pre, kind, branches, post, handled }
    }
    /// A program: its form's kind and 2–3 branches, one of them nested if `nest`.
    pub fn program(&mut self, nest: bool) -> (Kind, Vec<Branch>) {
        self.program_at(if nest { 1 } else { 0 })
    }
    /// As [`Gen::program`], with `depth` levels of nested forms (0–2) in one branch; with two,
    /// the outer form has 2 branches and leaves at most 2 steps (to keep the schedules few).
    pub fn program_at(&mut self, depth: usize) -> (Kind, Vec<Branch>) {
        self.max_segs = if depth >= 2 { 2 } else { 3 };
        let kind = [Kind::Par, Kind::Pursue, Kind::TryAll][self.next(3) as usize];
        let shared = self.next(3) != 0;
        let n = if depth >= 2 { 2 } else { 2 + self.next(2) as usize };
        let mut bs: Vec<Branch> = (0..n).map(|i| self.leaf(i, shared)).collect();
        if depth >= 1 {
            let i = self.next(n as u64) as usize;
            bs[i] = self.nested(i, shared, depth >= 2);
        }
        (kind, bs)
    }
}
