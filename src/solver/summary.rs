//! The incremental summary of a path condition, for the layers before Z3: computed once per
//! path-condition node from its parent's summary and its new constraint, and sharing structure
//! with the parent's (persistent maps and lists), so that a query looks only at its own
//! variables' entries, never at the whole condition (a path condition only ever grows by one
//! constraint between queries; walking all of it on every query cost O(|pc|) each).
//!
//! For each variable it keeps:
//! - every constraint mentioning it, with the constraint's variables and position (constraint
//!   independence follows these to the query's connected constraints);
//! - an interval from its bound conjuncts (`k ≤ x`, `x < k`, `x = k`, their negations, the
//!   constant on either side), as plans' `sym-int`s with bounds give;
//! - the keys of the *relations* it is in, and its *opaque* conjuncts.
//!
//! A relation is the set of tuples (a bitset over the box of the variables' intervals at the
//! time it was made) that satisfy every conjunct over exactly that set of at most
//! [`MAX_VARS`] bounded Int/Bool variables: `¬(wumpus-x = 3 ∧ wumpus-y = 4)` and its like are
//! evaluated once, when they join the path, instead of on every tuple of every later query.
//! A conjunct that cannot be a relation (too many variables, an unbounded one, a box of more
//! than [`MAX_REL_TUPLES`], a tuple where it is undefined) is opaque: the domain layer evaluates
//! it per query as before.

use super::list::List;
use super::vars::{collect, VarSet};
use crate::term::{eval_bool, Compiled, Const, Kind, Model, Op, Sort, Term};
use num::{BigInt, ToPrimitive};
use std::sync::Arc;

type FxBuild = std::hash::BuildHasherDefault<rustc_hash::FxHasher>;
type PMap<K, V> = imbl::GenericHashMap<K, V, FxBuild, imbl::shared_ptr::DefaultSharedPtr>;

/// At most this many variables in a relation (and in a query the domain layer decides).
pub const MAX_VARS: usize = 4;
/// At most this many tuples in a relation's box.
pub const MAX_REL_TUPLES: u64 = 1024;

/// A set of at most [`MAX_VARS`] variables: their term ids, sorted, padded with `u64::MAX`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RelKey([u64; MAX_VARS]);

impl RelKey {
    /// The key of the variables `vs` (sorted by id, as [`VarSet`]s are); `None` if too many.
    pub fn of<'a>(vs: impl IntoIterator<Item = &'a Term>) -> Option<RelKey> {
        let mut k = [u64::MAX; MAX_VARS];
        for (i, v) in vs.into_iter().enumerate() {
            *k.get_mut(i)? = v.id();
        }
        Some(RelKey(k))
    }

    /// Is every variable of the key among the sorted ids `ids`?
    pub fn within(&self, ids: &[u64]) -> bool {
        self.0.iter().filter(|&&x| x != u64::MAX).all(|x| ids.binary_search(x).is_ok())
    }
}

/// The tuples over `vars` (in their boxes) that satisfy all conjuncts over exactly `vars`.
pub struct Relation {
    pub vars: VarSet,
    lo: [i64; MAX_VARS],
    len: [u64; MAX_VARS],
    bits: Box<[u64]>,
}

impl Relation {
    /// The bit index of the tuple `vals` (one value per variable, in `vars`' order); `None`
    /// outside the box.
    fn index(&self, vals: &[i64]) -> Option<usize> {
        let mut idx: u64 = 0;
        for (i, &v) in vals.iter().enumerate().take(self.vars.len()) {
            let off = (v as i128) - (self.lo[i] as i128);
            if off < 0 || off >= self.len[i] as i128 {
                return None;
            }
            idx = idx * self.len[i] + off as u64;
        }
        Some(idx as usize)
    }

    /// Does the tuple satisfy the relation's conjuncts? `None` outside the box (not known).
    pub fn allows(&self, vals: &[i64]) -> Option<bool> {
        let i = self.index(vals)?;
        Some(self.bits.get(i / 64)? >> (i % 64) & 1 == 1)
    }

    /// The tuple of bit index `i`.
    fn tuple(&self, mut i: u64, out: &mut [i64; MAX_VARS]) {
        for k in (0..self.vars.len()).rev() {
            out[k] = self.lo[k] + (i % self.len[k]) as i64;
            i /= self.len[k];
        }
    }
}

/// A whole path constraint, as independence sees it.
#[derive(Clone)]
pub struct Entry {
    /// Its position in the path condition (1 for the oldest).
    pub pos: usize,
    pub c: Term,
    pub vars: VarSet,
}

/// What the summary knows about one variable.
#[derive(Clone)]
pub struct VarInfo {
    /// Unique to this entry (a fresh one on every change, never reused): two summaries whose
    /// entries for a set of variables have the same versions say the same about them — their
    /// bounds, opaque conjuncts and every relation over some of them (a relation changes only
    /// with a conjunct over all its variables, which gives each of them a new entry). The
    /// decide layer memoises on it.
    pub version: u64,
    pub lo: Option<i64>,
    pub hi: Option<i64>,
    /// Every constraint that mentions the variable, newest first.
    pub cons: List<Entry>,
    /// Conjuncts on it that are neither bounds nor in a relation, with their variables.
    pub opaque: List<(Term, VarSet)>,
    /// The relations it is in.
    pub rels: List<RelKey>,
}

impl VarInfo {
    fn new() -> VarInfo {
        VarInfo {
            version: 0,
            lo: None,
            hi: None,
            cons: List::default(),
            opaque: List::default(),
            rels: List::default(),
        }
    }
}

/// The next [`VarInfo::version`] (shared by every thread, so versions are unique process-wide).
fn next_version() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    thread_local! { static LOCAL: crate::term::ids::Local = const { std::cell::Cell::new((0, 0)) }; }
    crate::term::ids::take(&NEXT, &LOCAL, 1)
}

/// A connected component of the constraints (two are connected when they share a variable):
/// independence needs only the query's components, and when those hold every constraint
/// there is nothing to cut, which the counts tell without a walk.
pub struct Comp {
    /// Its constraints.
    pub ncons: usize,
    /// Its variables (by id), for re-pointing them when a smaller component joins a larger.
    vars: List<u64>,
    nvars: usize,
}

#[derive(Clone, Default)]
pub struct Summary {
    vars: PMap<u64, Arc<VarInfo>>,
    rels: PMap<RelKey, Arc<Relation>>,
    /// Variable id → the id of its component (the id of one of its variables).
    comp_of: PMap<u64, u64>,
    comps: PMap<u64, Arc<Comp>>,
}

impl Summary {
    pub fn var(&self, id: u64) -> Option<&VarInfo> {
        self.vars.get(&id).map(|a| &**a)
    }

    pub fn rel(&self, key: &RelKey) -> Option<&Relation> {
        self.rels.get(key).map(|a| &**a)
    }

    /// The relation over `key`, shared (for a memo that outlives this summary).
    pub fn rel_arc(&self, key: &RelKey) -> Option<&Arc<Relation>> {
        self.rels.get(key)
    }

    /// The values `v` can take by its bounds: `[0, 1]` for a Boolean; `None` for an Int with
    /// an unbounded side (or a type the layer does not enumerate).
    pub fn interval(&self, v: &Term) -> Option<(i64, i64)> {
        match v.sort() {
            Sort::Bool => Some((0, 1)),
            Sort::Int => {
                let i = self.var(v.id())?;
                Some((i.lo?, i.hi?))
            }
            _ => None,
        }
    }

    /// The number of constraints in the components of the variables `vs`.
    pub fn component_size<'a>(&self, vs: impl IntoIterator<Item = &'a Term>) -> usize {
        let mut ids: Vec<u64> = vs.into_iter().filter_map(|v| self.comp_of.get(&v.id()).copied()).collect();
        ids.sort_unstable();
        ids.dedup();
        ids.iter().filter_map(|c| self.comps.get(c)).map(|c| c.ncons).sum()
    }

    /// Joins the components of `vs` (and the constraint that connects them). The smaller ones
    /// are re-pointed to the largest, so a variable moves O(log n) times along a path.
    fn connect(&mut self, vs: &[Term]) {
        let Some(first) = vs.first() else { return };
        let mut ids: Vec<u64> = vs.iter().map(|v| self.comp_of.get(&v.id()).copied().unwrap_or(v.id())).collect();
        ids.sort_unstable();
        ids.dedup();
        let size = |s: &Summary, c: u64| s.comps.get(&c).map_or(0, |c| c.nvars);
        let base = ids.iter().copied().max_by_key(|&c| size(self, c)).unwrap_or(first.id());
        let (mut ncons, mut vars, mut nvars) = match self.comps.get(&base) {
            Some(c) => (c.ncons, c.vars.clone(), c.nvars),
            None => (0, List::default().push(base), 1),
        };
        self.comp_of.insert(base, base);
        for &c in ids.iter().filter(|&&c| c != base) {
            match self.comps.remove(&c) {
                Some(old) => {
                    ncons += old.ncons;
                    nvars += old.nvars;
                    for &v in old.vars.iter() {
                        vars = vars.push(v);
                        self.comp_of.insert(v, base);
                    }
                }
                // A variable new to the path: a component of its own until now.
                None => {
                    vars = vars.push(c);
                    nvars += 1;
                    self.comp_of.insert(c, base);
                }
            }
        }
        self.comps.insert(base, Arc::new(Comp { ncons: ncons + 1, vars, nvars }));
    }

    fn update(&mut self, v: &Term, f: impl FnOnce(&mut VarInfo)) {
        let mut info = self.vars.get(&v.id()).map_or_else(VarInfo::new, |a| (**a).clone());
        f(&mut info);
        info.version = next_version();
        self.vars.insert(v.id(), Arc::new(info));
    }

    /// The summary of the path condition `self ∧ c`, `c` at position `pos`.
    pub fn with(&self, pos: usize, c: &Term) -> Summary {
        let mut s = self.clone();
        let vs = collect(c);
        s.connect(&vs);
        for v in vs.iter() {
            let e = Entry { pos, c: c.clone(), vars: vs.clone() };
            s.update(v, |i| i.cons = i.cons.push(e));
        }
        // Bounds first, so that the other conjuncts of the same constraint see them.
        let mut rest: Vec<(Term, VarSet)> = Vec::new();
        for k in split(c, Op::And) {
            // A constant conjunct: `false` cannot be on a path the engine keeps.
            if k.is_const() {
                continue;
            }
            let vk = if vs.len() == 1 { vs.clone() } else { collect(&k) };
            if vk.len() == 1 {
                if let Some((l, h)) = bound(&vk[0], &k) {
                    s.update(&vk[0], |i| {
                        if let Some(l) = l {
                            i.lo = Some(i.lo.map_or(l, |x| x.max(l)));
                        }
                        if let Some(h) = h {
                            i.hi = Some(i.hi.map_or(h, |x| x.min(h)));
                        }
                    });
                    continue;
                }
            }
            if !vk.is_empty() {
                rest.push((k, vk));
            }
        }
        for (k, vk) in rest {
            if !s.absorb(&k, &vk) {
                for v in vk.iter() {
                    s.update(v, |i| i.opaque = i.opaque.push((k.clone(), vk.clone())));
                }
            }
        }
        s
    }

    /// Puts conjunct `k` over `vk` into its relation; false if it cannot be one.
    fn absorb(&mut self, k: &Term, vk: &VarSet) -> bool {
        let Some(key) = RelKey::of(vk.iter()) else { return false };
        let old = self.rels.get(&key).cloned();
        let mut rel = match &old {
            Some(r) => Relation { vars: r.vars.clone(), lo: r.lo, len: r.len, bits: r.bits.clone() },
            None => {
                let (mut lo, mut len) = ([0i64; MAX_VARS], [1u64; MAX_VARS]);
                let mut n: u64 = 1;
                for (i, v) in vk.iter().enumerate() {
                    let Some((l, h)) = self.interval(v) else { return false };
                    if h < l {
                        return false;
                    }
                    let w = (h as i128 - l as i128 + 1).min(MAX_REL_TUPLES as i128 + 1) as u64;
                    n = n.saturating_mul(w);
                    if n > MAX_REL_TUPLES {
                        return false;
                    }
                    (lo[i], len[i]) = (l, w);
                }
                let mut bits = vec![u64::MAX; n.div_ceil(64) as usize];
                if !n.is_multiple_of(64) {
                    if let Some(last) = bits.last_mut() {
                        *last = (1u64 << (n % 64)) - 1;
                    }
                }
                Relation { vars: vk.clone(), lo, len, bits: bits.into() }
            }
        };
        let ev = TupleEval::new(k, vk);
        let mut regs = Vec::new();
        let mut t = [0i64; MAX_VARS];
        for w in 0..rel.bits.len() {
            let mut word = rel.bits[w];
            while word != 0 {
                let b = word.trailing_zeros() as u64;
                word &= word - 1;
                rel.tuple(w as u64 * 64 + b, &mut t);
                match ev.eval(&t[..vk.len()], &mut regs) {
                    Some(true) => {}
                    Some(false) => rel.bits[w] &= !(1u64 << b),
                    // Undefined somewhere: the conjunct stays opaque, the relation as it was.
                    None => return false,
                }
            }
        }
        self.rels.insert(key, Arc::new(rel));
        if old.is_none() {
            for v in vk.iter() {
                self.update(v, |i| i.rels = i.rels.push(key));
            }
        }
        true
    }
}

/// Whether conjunct `k` over its variables `vars` is one the summary turns into an interval
/// (so every value inside the interval satisfies it).
pub fn is_bound(k: &Term, vars: &[Term]) -> bool {
    vars.len() == 1 && bound(&vars[0], k).is_some()
}

/// `(lo, hi)` if conjunct `k` is exactly a bound on the Int variable `v` (a side `None` when
/// it bounds only the other); `None` if it is anything else or its constant is outside `i64`.
fn bound(v: &Term, k: &Term) -> Option<(Option<i64>, Option<i64>)> {
    if v.sort() != Sort::Int {
        return None;
    }
    let (atom, pos) = match k.kind() {
        Kind::App(Op::Not, a) => (&a[0], false),
        _ => (k, true),
    };
    let Kind::App(op, args) = atom.kind() else { return None };
    if args.len() != 2 {
        return None;
    }
    // (true, k) for `x op k`, (false, k) for `k op x`.
    let (x_left, c) = if args[0] == *v {
        (true, args[1].as_int()?.to_i64()?)
    } else if args[1] == *v {
        (false, args[0].as_int()?.to_i64()?)
    } else {
        return None;
    };
    match (op, pos) {
        (Op::Eq, true) => Some((Some(c), Some(c))),
        (Op::Le | Op::Lt, _) => {
            let strict = *op == Op::Lt;
            // Normalise to the constraint that holds: `x ≤ c` or `x ≥ c`, with strictness.
            let (upper, strict) = match (x_left, pos) {
                (true, true) => (true, strict),    // x < c / x ≤ c
                (true, false) => (false, !strict), // x ≥ c / x > c
                (false, true) => (false, strict),  // c < x / c ≤ x
                (false, false) => (true, !strict), // x ≤ c / x < c
            };
            Some(match (upper, strict) {
                (true, false) => (None, Some(c)),
                (true, true) => (None, Some(c.checked_sub(1)?)),
                (false, false) => (Some(c), None),
                (false, true) => (Some(c.checked_add(1)?), None),
            })
        }
        _ => None,
    }
}

/// The operands of `t` as a flat `op` (`And` or `Or`), with negations pushed through the dual
/// (`¬(a ∨ b)` is a conjunction). Bounded: every step takes a subterm of `t`.
pub fn split(t: &Term, op: Op) -> Vec<Term> {
    let dual = if op == Op::And { Op::Or } else { Op::And };
    let mut out = Vec::new();
    let mut stack = vec![t.clone()];
    while let Some(x) = stack.pop() {
        match x.kind() {
            Kind::App(o, args) if *o == op => stack.extend(args.iter().cloned()),
            Kind::App(Op::Not, a) => match a[0].kind() {
                Kind::App(o, args) if *o == dual => stack.extend(args.iter().map(Term::not)),
                _ => out.push(x.clone()),
            },
            _ => out.push(x.clone()),
        }
    }
    out
}

/// A Boolean term evaluated on tuples of values of its variables (`vars[i]` in slot `i`):
/// compiled when it can be, else (and wherever the compiled run gives up) by the general
/// evaluator on a model of the tuple, so the answer is always the general evaluator's.
pub struct TupleEval {
    term: Term,
    vars: VarSet,
    code: Option<Compiled>,
}

impl TupleEval {
    pub fn new(t: &Term, vars: &VarSet) -> TupleEval {
        let code = Compiled::new(t, |id| vars.iter().position(|v| v.id() == id));
        TupleEval { term: t.clone(), vars: vars.clone(), code }
    }

    /// Whether the term compiled (else every evaluation goes to the general evaluator).
    pub fn is_compiled(&self) -> bool {
        self.code.is_some()
    }

    /// [`TupleEval::eval`] where the caller has the whole model `m` that `vals` came from: the
    /// fall-back evaluates on it directly instead of building one.
    pub fn eval_with(&self, vals: &[i64], regs: &mut Vec<i64>, m: &Model) -> Option<bool> {
        match self.code.as_ref().and_then(|c| c.run(vals, regs)) {
            Some(v) => Some(v != 0),
            None => eval_bool(&self.term, m),
        }
    }

    pub fn eval(&self, vals: &[i64], regs: &mut Vec<i64>) -> Option<bool> {
        if let Some(v) = self.code.as_ref().and_then(|c| c.run(vals, regs)) {
            return Some(v != 0);
        }
        let mut m = Model::default();
        for (v, &x) in self.vars.iter().zip(vals) {
            if let Kind::Var(n) = v.kind() {
                m.values.insert(n.clone(), to_const(v.sort(), x));
            }
        }
        eval_bool(&self.term, &m)
    }
}

/// A tuple value as a constant of the variable's sort (Booleans are 0/1).
pub fn to_const(sort: Sort, x: i64) -> Const {
    match sort {
        Sort::Bool => Const::Bool(x != 0),
        _ => Const::Int(BigInt::from(x)),
    }
}

/// A model's value of `v` as a tuple value; `None` for a value outside `i64` or another sort.
pub fn value_in(m: &Model, v: &Term) -> Option<i64> {
    let Kind::Var(n) = v.kind() else { return None };
    match m.get(n).cloned().unwrap_or_else(|| Const::default_of(v.sort())) {
        Const::Bool(b) => Some(b as i64),
        Const::Int(i) => i.to_i64(),
        _ => None,
    }
}
