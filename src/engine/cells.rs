//! Cons-cell identity. A Lisp list is a chain of cons cells, and a destructive write
//! (`(setf (car x) v)`, `(setf (nth i x) v)`, `incf`/`push`/`pop` of such a place) changes a
//! cell, which every other reference to it sees: another variable, a caller's argument, a list
//! sharing the tail, a list holding the list. seecer's lists are values (cheap to fork), so
//! each list value carries the identity of each of its cells ([`Cell`], parallel to its
//! elements) and a write rewrites every list value in the state that holds the cell
//! ([`write_car`]).
//!
//! Invariant (every state): two list values holding one cell hold the same cells from it on
//! and the same elements there (setting a cdr is not in the subset, so a cell's cdr never
//! changes; a write changes the car in every holder at once).
//!
//! Cells are allocated by the list built-ins as SBCL allocates conses (`builtins.rs`): `list`,
//! `reverse`, `remove` are fresh; `cdr`/`nthcdr`/`member`/`last` share; `cons`/`push` share
//! the tail; `append` copies all but its last argument. Cells of quoted literals are marked:
//! modifying a literal is undefined in Lisp (SBCL's persists across calls), so writing one is
//! `unsupported`, and two distinct literal lists may be one object (coalescing), so their
//! `eql` is decided by contents only where that is enough.

use super::sched::{Outcome, Pos, Task};
use super::state::State;
use super::value::{Designator, List, Value};
use rustc_hash::FxHashMap;
use std::sync::atomic::AtomicU64;
use std::sync::Arc;

/// A cons cell's identity: unique in a run (ids come from one counter); the low bit marks a
/// literal's cell.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct Cell(u64);

impl Cell {
    /// Whether the cell belongs to a quoted literal (not to be modified).
    pub fn is_literal(self) -> bool {
        self.0 & 1 == 1
    }
}

static NEXT: AtomicU64 = AtomicU64::new(1);
thread_local! { static CELLS: crate::term::ids::Local = const { std::cell::Cell::new((0, 0)) }; }

/// `n` newly allocated cells (numbers unique process-wide, taken in blocks per thread).
pub fn fresh(n: usize, literal: bool) -> Vec<Cell> {
    let base = crate::term::ids::take(&NEXT, &CELLS, n as u64);
    (0..n as u64).map(|i| Cell(((base + i) << 1) | u64::from(literal))).collect()
}

/// Canonical names of cells, by order of first occurrence, for state fingerprints: one per
/// state hashed (see `value::hash_value`).
#[derive(Default)]
pub struct CellNames(FxHashMap<Cell, u32>);

impl CellNames {
    /// The cell's name, and whether it was met here for the first time.
    pub fn name(&mut self, c: Cell) -> (u32, bool) {
        let next = self.0.len() as u32;
        match self.0.entry(c) {
            std::collections::hash_map::Entry::Occupied(e) => (*e.get(), false),
            std::collections::hash_map::Entry::Vacant(e) => {
                e.insert(next);
                (next, true)
            }
        }
    }
}

/// Why a write cannot be made.
#[derive(Debug, PartialEq, Eq)]
pub enum WriteError {
    /// The cell is a quoted literal's.
    Literal,
    /// The value holds the cell: the list would contain itself (circular structure, which list
    /// values cannot represent).
    Circular,
}

/// Whether `v` holds `cell` (at any depth). Iterative, each list or designator visited once.
pub fn contains(v: &Value, cell: Cell) -> bool {
    let mut seen = rustc_hash::FxHashSet::default();
    let mut todo = vec![v];
    while let Some(v) = todo.pop() {
        match v {
            Value::List(l) => {
                if !seen.insert(l.addr()) {
                    continue;
                }
                if l.cells().contains(&cell) {
                    return true;
                }
                todo.extend(l.iter());
            }
            Value::Desig(d) if seen.insert(Arc::as_ptr(d) as usize) => {
                todo.extend(d.props.iter().map(|(_, x)| x));
            }
            _ => {}
        }
    }
    false
}

/// Sets the car of `cell` to `v` in every list value of the state: the current frame, every
/// caller's frame, the globals (with every binding stack, so the values special bindings
/// saved), the `par` scheduler's parent, suspended tasks and finished results; nested in lists
/// and designators (condition objects are designators). The trace keeps what was performed.
/// The walk visits each list once (memoised by allocation), so it is linear in the state.
pub fn write_car(st: &mut State, cell: Cell, v: &Value) -> Result<(), WriteError> {
    if cell.is_literal() {
        return Err(WriteError::Literal);
    }
    if contains(v, cell) {
        return Err(WriteError::Circular);
    }
    let mut w = Rewriter { cell, new: v.clone(), lists: FxHashMap::default(), desigs: FxHashMap::default() };
    let mut f = |x: &Value| w.value(x);
    st.env.rewrite(&mut f);
    st.globals.rewrite(&mut f);
    st.frames.rewrite(&mut f);
    if let Some(s) = &mut st.sched {
        let s = Arc::make_mut(s);
        // The footprints of the partial-order reduction (`por.rs`) see globals only, and this
        // write may change what any task's variables hold: the step conflicts with every
        // other.
        if let Some(l) = s.log.as_mut() {
            l.ended_form = true;
        }
        let mut forms = vec![&mut s.root];
        while let Some(form) = forms.pop() {
            rewrite_pos(&mut form.parent, &mut f);
            for t in &mut form.tasks {
                match t {
                    Task::Runnable(p) => rewrite_pos(p, &mut f),
                    Task::Running => {}
                    Task::Done(Outcome::Value(x)) => {
                        if let Some(n) = f(x) {
                            *x = n;
                        }
                    }
                    Task::Done(Outcome::Thrown(a, b)) => {
                        for x in [a, b] {
                            if let Some(n) = f(x) {
                                *x = n;
                            }
                        }
                    }
                    Task::Nested(n) => forms.push(n),
                }
            }
        }
    }
    Ok(())
}

fn rewrite_pos(p: &mut Pos, f: &mut impl FnMut(&Value) -> Option<Value>) {
    p.env.rewrite(f);
    p.frames.rewrite(f);
    // A resumed spawner's join result (a list its nested form returned).
    if let Some(n) = p.joined.as_ref().and_then(&mut *f) {
        p.joined = Some(n);
    }
}

/// A list or designator met by the rewrite.
enum Node {
    L(List),
    D(Arc<Designator>),
}

impl Node {
    fn of(v: &Value) -> Option<Node> {
        match v {
            Value::List(l) => Some(Node::L(l.clone())),
            Value::Desig(d) => Some(Node::D(d.clone())),
            _ => None,
        }
    }
}

/// The rewrite of one write: each list and designator's new version (`None`: unchanged),
/// keyed by allocation. The memo holds the old objects too, so no address is reused while
/// it lives.
struct Rewriter {
    cell: Cell,
    new: Value,
    lists: FxHashMap<usize, (List, Option<List>)>,
    desigs: FxHashMap<usize, (Arc<Designator>, Option<Arc<Designator>>)>,
}

impl Rewriter {
    fn done(&self, n: &Node) -> bool {
        match n {
            Node::L(l) => self.lists.contains_key(&l.addr()),
            Node::D(d) => self.desigs.contains_key(&(Arc::as_ptr(d) as usize)),
        }
    }

    /// The rewritten child `v` (after its node is done), or `None` if unchanged.
    fn result(&self, v: &Value) -> Option<Value> {
        match v {
            Value::List(l) => self.lists.get(&l.addr()).and_then(|(_, r)| r.clone()).map(Value::List),
            Value::Desig(d) => {
                self.desigs.get(&(Arc::as_ptr(d) as usize)).and_then(|(_, r)| r.clone()).map(Value::Desig)
            }
            _ => None,
        }
    }

    /// `v` with the write made, or `None` if `v` does not hold the cell. Post-order over the
    /// value's lists and designators with an explicit stack (nesting may be deep).
    fn value(&mut self, v: &Value) -> Option<Value> {
        let root = Node::of(v)?;
        let mut stack = vec![(root, false)];
        while let Some((n, expanded)) = stack.pop() {
            if self.done(&n) {
                continue;
            }
            if !expanded {
                let children: Vec<Node> = match &n {
                    Node::L(l) => l.iter().filter_map(Node::of).collect(),
                    Node::D(d) => d.props.iter().filter_map(|(_, x)| Node::of(x)).collect(),
                };
                stack.push((n, true));
                stack.extend(children.into_iter().filter(|c| !self.done(c)).map(|c| (c, false)));
                continue;
            }
            match n {
                Node::L(l) => {
                    let mut items: Option<Vec<Value>> = None;
                    for (i, (x, c)) in l.iter().zip(l.cells()).enumerate() {
                        let r = if *c == self.cell { Some(self.new.clone()) } else { self.result(x) };
                        if let Some(r) = r {
                            items.get_or_insert_with(|| l.to_vec())[i] = r;
                        }
                    }
                    let r = items.map(|items| l.with_items(items));
                    self.lists.insert(l.addr(), (l, r));
                }
                Node::D(d) => {
                    let mut props: Option<Vec<(Arc<str>, Value)>> = None;
                    for (i, (_, x)) in d.props.iter().enumerate() {
                        if let Some(r) = self.result(x) {
                            props.get_or_insert_with(|| d.props.clone())[i].1 = r;
                        }
                    }
                    let r = props.map(|props| Arc::new(Designator { kind: d.kind.clone(), props }));
                    self.desigs.insert(Arc::as_ptr(&d) as usize, (d, r));
                }
            }
        }
        self.result(v)
    }
}
