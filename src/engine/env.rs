//! Variable maps as slots (issue 11). A state executes ~10⁴ instructions between forks, so
//! its variables are mutable arrays written in place, not persistent hash maps that allocate
//! a node on every write. A name finds its slot without hashing:
//!
//! - a function's frame has one slot per name its body can bind in the frame (parameters,
//!   assignment and `let` targets, `sym` targets), by a [`Layout`] built once per run, in a
//!   vector the frame owns (a fork copies the current frame's; callers' frames are shared
//!   through the call stack's nodes and copied only when a shared one is popped);
//! - every other name (all globals, and anything a frame binds outside its layout) has the
//!   slot of its IPVL name index in chunks of [`CHUNK`] slots, each behind its own `Arc`:
//!   a fork is O(1) and a write after it copies one chunk and the chunk table.
//!
//! A slot holds its innermost value inline; only `let` shadowing (rare) allocates, for the
//! shadowed bindings kept out of line. Every `Name` indexes `Program::names`, so the chunk
//! table is bounded by the program's name count.

use super::value::Value;
use crate::ipvl::{Function, InstrKind, Name};
use std::sync::Arc;

/// Slots per chunk of the name-indexed part.
pub const CHUNK: usize = 32;
const NONE: u32 = u32::MAX;

/// The bindings a `let` shadows, innermost first.
#[derive(Clone)]
struct Shadowed(Arc<(Value, Option<Shadowed>)>);

/// One variable: its innermost binding (`None`: unbound) and the ones it shadows. Invariant:
/// an unbound slot shadows nothing.
#[derive(Clone, Default)]
struct Slot {
    value: Option<Value>,
    shadowed: Option<Shadowed>,
}

#[derive(Clone)]
struct Chunk([Slot; CHUNK]);

impl Chunk {
    fn empty() -> Chunk {
        Chunk(std::array::from_fn(|_| Slot::default()))
    }
}

/// The local slot of each name one function can bind in its frame.
pub struct Layout {
    /// Runs of nearby name indices, each a table: the slot of name `base + i` is `index[i]`
    /// (`NONE`: not local). A function's names are interned in a few clusters (the compiler's
    /// temporaries `_t1…`, shared by every function, and the function's own names), so a
    /// handful of small tables find every local without a search (session 7: one table
    /// over the whole spread was too large for most functions, which then searched).
    runs: Vec<Run>,
    /// Local names past the last run's (only when there are [`MAX_RUNS`]), with their slots,
    /// sorted: searched.
    rest: Vec<(u32, u32)>,
    /// The local names, sorted by index; slot `i` is `names[i]`'s.
    names: Vec<Name>,
}

/// One table of [`Layout`].
struct Run {
    base: u32,
    index: Vec<u32>,
}

/// A gap between two local names' indices wider than this starts a new run (so a run's table
/// has at most this many empty entries per name).
const RUN_GAP: u32 = 64;
/// At most this many runs (the look-up's cost); names after them are searched.
const MAX_RUNS: usize = 8;

impl Layout {
    /// The names `f` can bind in its frame: parameters and the targets of its assignments
    /// and `sym`s (a frame binds nothing else; a name outside still works, in the
    /// name-indexed part).
    pub fn of(f: &Function) -> Layout {
        let mut names = f.params.clone();
        for i in &f.body {
            match &i.kind {
                InstrKind::Assign { dst, .. } => names.push(*dst),
                InstrKind::Sym(n, _, _) => names.push(*n),
                _ => {}
            }
        }
        names.sort_by_key(|n| n.0);
        names.dedup();
        let mut runs: Vec<Run> = Vec::new();
        let mut rest = Vec::new();
        for (i, n) in names.iter().enumerate() {
            let slot = i as u32;
            if let Some(r) = runs.last_mut().filter(|r| n.0 - (r.base + r.index.len() as u32 - 1) <= RUN_GAP) {
                r.index.resize((n.0 - r.base) as usize + 1, NONE);
                r.index[(n.0 - r.base) as usize] = slot;
            } else if runs.len() < MAX_RUNS {
                runs.push(Run { base: n.0, index: vec![slot] });
            } else {
                rest.push((n.0, slot));
            }
        }
        Layout { runs, rest, names }
    }

    #[inline]
    fn local(&self, n: Name) -> Option<usize> {
        for r in &self.runs {
            if let Some(&i) = r.index.get(n.0.wrapping_sub(r.base) as usize) {
                return (i != NONE).then_some(i as usize);
            }
        }
        if self.rest.is_empty() {
            return None;
        }
        self.rest.binary_search_by_key(&n.0, |&(m, _)| m).ok().map(|k| self.rest[k].1 as usize)
    }
}

/// Frames' slot vectors kept for reuse (issue 11: a call allocated one and its return freed
/// it, ~10 % of a run in malloc and free). Per function index; every slot of a kept vector is
/// unbound and the vector unshared. At most [`FramePool::PER_FUNCTION`] a function, so the
/// pool is bounded by the program, not by a recursion's depth.
#[derive(Default)]
pub struct FramePool {
    spare: Vec<Vec<Vec<Slot>>>,
}

impl FramePool {
    const PER_FUNCTION: usize = 8;
}

/// Where a name's slot is.
#[derive(Clone, Copy)]
enum At {
    Local(usize),
    Dense(usize, usize),
}

/// A variable map: a frame's (with its function's [`Layout`]) or the globals (none).
#[derive(Clone, Default)]
pub struct Env {
    layout: Option<Arc<Layout>>,
    /// One slot per layout name (made at the first write; empty before). Owned, not behind
    /// an `Arc`: a clone (a fork) copies it, so a write is a plain store instead of
    /// `Arc::make_mut`'s atomic uniqueness test on every assignment (session 7: ~10 000
    /// writes between two forks, against one copy of a few dozen slots at the fork).
    local: Vec<Slot>,
    /// Chunk `i` holds names `i * CHUNK ..`; `None` where none was ever bound.
    dense: Option<Arc<Vec<Option<Arc<Chunk>>>>>,
}

impl Env {
    /// An empty frame of a function with `layout`.
    pub fn with_layout(layout: Arc<Layout>) -> Env {
        Env { layout: Some(layout), local: Vec::new(), dense: None }
    }

    /// An empty frame of function `f` (with `layout`), its slots taken from `pool` if a
    /// returned frame of `f` left some there (no allocation).
    pub fn for_call(layout: Arc<Layout>, pool: &mut FramePool, f: usize) -> Env {
        let local = pool.spare.get_mut(f).and_then(Vec::pop).unwrap_or_default();
        debug_assert!(local.is_empty() || local.len() == layout.names.len());
        Env { layout: Some(layout), local, dense: None }
    }

    /// Gives a returned frame of function `f` back: its slots (an owned `Vec`, never shared
    /// with another state) are unbound and kept in `pool` for the next call of `f`, unless the
    /// pool holds `FramePool::PER_FUNCTION` of them already (then they are dropped).
    pub fn recycle(self, pool: &mut FramePool, f: usize) {
        let Env { mut local, .. } = self;
        if local.is_empty() {
            return;
        }
        for s in local.iter_mut() {
            *s = Slot::default();
        }
        if pool.spare.len() <= f {
            pool.spare.resize_with(f + 1, Vec::new);
        }
        if pool.spare[f].len() < FramePool::PER_FUNCTION {
            pool.spare[f].push(local);
        }
    }

    #[inline]
    fn at(&self, n: Name) -> At {
        if let Some(i) = self.layout.as_ref().and_then(|l| l.local(n)) {
            return At::Local(i);
        }
        let k = n.0 as usize;
        At::Dense(k / CHUNK, k % CHUNK)
    }

    #[inline]
    fn slot(&self, n: Name) -> Option<&Slot> {
        self.slot_at(self.at(n))
    }

    /// `n`'s slot for writing: copied first if shared with another state.
    fn slot_mut(&mut self, n: Name) -> &mut Slot {
        let at = self.at(n);
        self.slot_mut_at(at)
    }

    #[inline]
    fn slot_at(&self, at: At) -> Option<&Slot> {
        match at {
            At::Local(i) => self.local.get(i),
            At::Dense(c, o) => self.dense.as_ref()?.get(c)?.as_ref().map(|ch| &ch.0[o]),
        }
    }

    fn slot_mut_at(&mut self, at: At) -> &mut Slot {
        match at {
            At::Local(i) => {
                let len = self.layout.as_ref().map_or(0, |l| l.names.len());
                if self.local.is_empty() {
                    self.local.resize(len, Slot::default());
                }
                &mut self.local[i]
            }
            At::Dense(c, o) => {
                let d = Arc::make_mut(self.dense.get_or_insert_with(Default::default));
                if d.len() <= c {
                    d.resize(c + 1, None);
                }
                &mut Arc::make_mut(d[c].get_or_insert_with(|| Arc::new(Chunk::empty()))).0[o]
            }
        }
    }

    /// Every bound slot (locals in layout order, then by name index).
    fn slots(&self) -> impl Iterator<Item = (Name, &Slot)> {
        let names = self.layout.as_ref().map_or(&[][..], |l| &l.names[..]);
        let local = &self.local[..];
        let dense = self.dense.as_ref().map_or(&[][..], |v| &v[..]);
        let dense = dense.iter().enumerate().flat_map(|(c, ch)| {
            ch.iter().flat_map(move |ch| ch.0.iter().enumerate().map(move |(o, s)| (Name((c * CHUNK + o) as u32), s)))
        });
        names.iter().copied().zip(local).chain(dense).filter(|(_, s)| s.value.is_some())
    }

    /// Every variable with its innermost value (in no particular order).
    pub fn bindings(&self) -> impl Iterator<Item = (Name, &Value)> {
        self.slots().filter_map(|(n, s)| Some((n, s.value.as_ref()?)))
    }
    #[inline]
    pub fn get(&self, n: Name) -> Option<&Value> {
        self.slot(n)?.value.as_ref()
    }
    #[inline]
    pub fn has(&self, n: Name) -> bool {
        self.get(n).is_some()
    }
    pub fn len(&self) -> usize {
        self.slots().count()
    }
    pub fn is_empty(&self) -> bool {
        self.slots().next().is_none()
    }
    /// The bound names (in no particular order).
    pub fn names(&self) -> impl Iterator<Item = Name> + '_ {
        self.slots().map(|(n, _)| n)
    }
    /// `n`'s binding stack, innermost first (`None`: unbound), for merging (`merge::states`).
    pub fn levels(&self, n: Name) -> Option<Vec<&Value>> {
        let s = self.slot(n)?;
        let mut out = vec![s.value.as_ref()?];
        let mut cur = &s.shadowed;
        while let Some(b) = cur {
            out.push(&b.0 .0);
            cur = &b.0 .1;
        }
        Some(out)
    }
    /// Makes `levels` (innermost first) `n`'s binding stack; empty unbinds `n`.
    pub fn set_levels(&mut self, n: Name, levels: Vec<Value>) {
        let mut it = levels.into_iter();
        let value = it.next();
        let rest: Vec<Value> = it.collect();
        let mut shadowed = None;
        for v in rest.into_iter().rev() {
            shadowed = Some(Shadowed(Arc::new((v, shadowed))));
        }
        if value.is_none() && self.slot(n).is_none() {
            return;
        }
        let s = self.slot_mut(n);
        s.shadowed = value.as_ref().and(shadowed);
        s.value = value;
    }
    /// The same map (shared, so equal): no local slots (those are never shared) and the same
    /// globals' chunks.
    pub fn same(&self, other: &Env) -> bool {
        fn eq<T>(a: &Option<Arc<T>>, b: &Option<Arc<T>>) -> bool {
            match (a, b) {
                (None, None) => true,
                (Some(x), Some(y)) => Arc::ptr_eq(x, y),
                _ => false,
            }
        }
        eq(&self.layout, &other.layout)
            && self.local.is_empty()
            && other.local.is_empty()
            && eq(&self.dense, &other.dense)
    }
    /// Replaces the innermost binding of `n` (or binds `n` if it is unbound).
    #[inline]
    pub fn set(&mut self, n: Name, v: Value) {
        self.slot_mut(n).value = Some(v);
    }
    /// Replaces the innermost binding of `n` if `n` is bound (one slot look-up for the test
    /// and the write: `State::assign`'s common case); gives `v` back if it is unbound.
    #[inline]
    pub fn set_bound(&mut self, n: Name, v: Value) -> Result<(), Value> {
        let at = self.at(n);
        if self.slot_at(at).is_some_and(|s| s.value.is_some()) {
            self.slot_mut_at(at).value = Some(v);
            Ok(())
        } else {
            Err(v)
        }
    }
    /// Pushes a new binding that shadows any existing one.
    pub fn push(&mut self, n: Name, v: Value) {
        let s = self.slot_mut(n);
        if let Some(old) = s.value.take() {
            s.shadowed = Some(Shadowed(Arc::new((old, s.shadowed.take()))));
        }
        s.value = Some(v);
    }
    /// Drops the innermost binding; false if `n` was unbound.
    pub fn pop(&mut self, n: Name) -> bool {
        if !self.has(n) {
            return false;
        }
        let s = self.slot_mut(n);
        match s.shadowed.take() {
            None => s.value = None,
            Some(b) => {
                let (v, rest) = Arc::try_unwrap(b.0).unwrap_or_else(|a| (a.0.clone(), a.1.clone()));
                s.value = Some(v);
                s.shadowed = rest;
            }
        }
        true
    }
}

/// The same value object (a clone of it): cheaper than comparing values, and implies it.
fn identical(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Scalar(x), Value::Scalar(y)) => x == y,
        (Value::Symbol(x), Value::Symbol(y)) => Arc::ptr_eq(x, y),
        (Value::List(x), Value::List(y)) => x.ptr_eq(y),
        (Value::Desig(x), Value::Desig(y)) => Arc::ptr_eq(x, y),
        _ => false,
    }
}

impl Env {
    /// True if `n` has the same binding stack here and in `other` (an equal innermost value
    /// over the same shadowed bindings): for a step's footprint (`por.rs`), a global written
    /// and left as it was is not a change other tasks can see.
    pub fn same_binding(&self, other: &Env, n: Name) -> bool {
        fn bound(e: &Env, n: Name) -> Option<&Slot> {
            e.slot(n).filter(|s| s.value.is_some())
        }
        match (bound(self, n), bound(other, n)) {
            (None, None) => true,
            (Some(a), Some(b)) => {
                let same_rest = match (&a.shadowed, &b.shadowed) {
                    (None, None) => true,
                    (Some(x), Some(y)) => Arc::ptr_eq(&x.0, &y.0),
                    _ => false,
                };
                let (Some(x), Some(y)) = (&a.value, &b.value) else { return false };
                same_rest && (identical(x, y) || super::por::same_value(x, y))
            }
            _ => false,
        }
    }

    /// Feeds every variable (sorted by name) with its whole binding stack to `h`: equal maps
    /// hash equally whatever their layout or history (for the scheduler's state
    /// fingerprints, `sched.rs`).
    pub fn hash_into(&self, h: &mut impl std::hash::Hasher, cells: &mut super::cells::CellNames) {
        use std::hash::Hash;
        let mut all: Vec<(Name, &Slot)> = self.slots().collect();
        all.sort_by_key(|(n, _)| n.0);
        for (n, s) in all {
            n.0.hash(h);
            if let Some(v) = &s.value {
                super::value::hash_value(v, h, cells);
            }
            let mut b = s.shadowed.as_ref();
            while let Some(x) = b {
                super::value::hash_value(&x.0 .0, h, cells);
                b = x.0 .1.as_ref();
            }
            u32::MAX.hash(h);
        }
    }

    /// Replaces every value, shadowed bindings' too, that `f` gives a new one for (a
    /// destructive list write, `cells::write_car`); false if none changed. Unchanged maps
    /// stay shared.
    pub fn rewrite(&mut self, f: &mut impl FnMut(&Value) -> Option<Value>) -> bool {
        let mut changed = Vec::new();
        for (n, _) in self.slots() {
            let Some(levels) = self.levels(n) else { continue };
            let new: Vec<Option<Value>> = levels.iter().map(|v| f(v)).collect();
            if new.iter().any(Option::is_some) {
                let vals = new.into_iter().zip(levels).map(|(nv, v)| nv.unwrap_or_else(|| v.clone())).collect();
                changed.push((n, vals));
            }
        }
        let any = !changed.is_empty();
        for (n, vals) in changed {
            self.set_levels(n, vals);
        }
        any
    }
}

#[cfg(test)]
#[path = "env_tests.rs"]
mod tests;
