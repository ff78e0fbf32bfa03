//! A finite-domain search before Z3, for queries whose every variable is a bounded integer
//! or a Boolean (the Wumpus World's coordinates: fourteen `sym-int`s of five to ten values,
//! more than the domain layer's four). The query's conjuncts (the path condition's slice and
//! `q`, split at `and`) are decided by backtracking over the variables' intervals from the
//! path condition's [`Summary`](super::summary::Summary):
//!
//! - Variables joined by two-variable conjuncts (a pit's `x` and `y`) form a *block* whose
//!   values are the tuples those conjuncts allow: the search assigns a block at a time, so
//!   "not in this room" never splits into two guesses. With `skip_bounds` (layer
//!   `fd-setup`) the path condition's bounds are not evaluated on the tuples (they come from
//!   the intervals those bounds make, so they all hold), and a block's tuples after the path's
//!   conjuncts are extended from a memo of its prefix's ([`BlockMemo`]).
//! - The query's blocks go first, then the fewest tuples left per conflict weight of the
//!   conjuncts on a block (dom/wdeg); after each assignment the conjuncts
//!   on it are revised: one whose blocks are all fixed is evaluated, one with a single open
//!   block filters that block's values (forward checking), and a disjunction with more open
//!   blocks fails when no disjunct can still hold (each disjunct over at most one open block
//!   is tried on that block's values), or filters the block of its only possible disjunct.
//! - Every evaluation counts against a budget, the set-up's (one per tuple enumerated and
//!   per conjunct evaluated on it) as the search's: when it is spent, the query goes to Z3
//!   unchanged. A solution is a model of every variable, checked by evaluating the slice and
//!   `q` on it before it is returned; an exhausted search is `Unsat` only if no evaluation on
//!   the way was undefined (division by zero: the general evaluator's `None`), else the
//!   query goes to Z3 too.

use super::fd_memo::{filter_block, BlockMemo, Scratch};
use super::summary::{is_bound, split, to_const, value_in, TupleEval};
use super::vars::{collect, VarSet};
use super::{PathCond, SatResult, Solver, SolverStats};
use crate::term::{eval_bool, Kind, Model, Op, Sort, Term};
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// At most this many variables in a query the layer searches.
const MAX_VARS: usize = 64;
/// At most this many values per variable, and tuples per block.
const MAX_BLOCK: u64 = 1024;
/// At most this many conjuncts in a query.
const MAX_CONJUNCTS: usize = 4096;
/// At most this many evaluations per query (a few milliseconds); then Z3 answers.
const MAX_EVALS: u64 = 60_000;
/// Above this many cached constraints the cache starts over (it keeps the terms alive).
const MAX_CACHED: usize = 100_000;

/// A conjunct, compiled once (cached by term id across queries).
pub(super) struct Conjunct {
    /// The conjunct's term id (the evaluator keeps the term alive).
    id: u64,
    pub(super) eval: TupleEval,
    vars: VarSet,
    /// A bound the summary makes an interval of ([`is_bound`]).
    bound: bool,
    /// Its disjuncts when it is a disjunction of more than one, for the look-ahead.
    disj: Vec<(TupleEval, VarSet)>,
}

/// A constraint's conjuncts.
type Conjuncts = Arc<[Arc<Conjunct>]>;

pub struct Fd<S> {
    inner: S,
    /// A constraint's id → the constraint (kept so the id stays its own) and its conjuncts.
    cache: FxHashMap<u64, (Term, Conjuncts)>,
    /// The last query was answered here (so any core is this layer's).
    own_answer: bool,
    /// Leave the path condition's bounds out of the blocks' filtering (they hold on every
    /// tuple of the intervals they make).
    skip_bounds: bool,
    /// Blocks' tuples by their members' intervals and inside conjuncts (with `skip_bounds`).
    blocks: Option<BlockMemo>,
    /// After an own `Unsat`: the constraints the refutation used.
    core: Option<Vec<u64>>,
    sat: u64,
    unsat: u64,
    gave_up: u64,
}

impl<S: Solver> Fd<S> {
    pub fn new(inner: S, skip_bounds: bool) -> Self {
        Fd {
            inner,
            cache: FxHashMap::default(),
            own_answer: false,
            skip_bounds,
            blocks: skip_bounds.then(BlockMemo::default),
            core: None,
            sat: 0,
            unsat: 0,
            gave_up: 0,
        }
    }

    fn conjuncts(&mut self, c: &Term) -> Conjuncts {
        if let Some((_, v)) = self.cache.get(&c.id()) {
            return v.clone();
        }
        let v: Conjuncts = split(c, Op::And)
            .iter()
            .map(|k| {
                let vars = collect(k);
                let ds = split(k, Op::Or);
                let disj = if ds.len() > 1 {
                    ds.iter()
                        .map(|d| {
                            let dv = collect(d);
                            (TupleEval::new(d, &dv), dv)
                        })
                        .collect()
                } else {
                    Vec::new()
                };
                let bound = is_bound(k, &vars);
                Arc::new(Conjunct { id: k.id(), eval: TupleEval::new(k, &vars), vars, bound, disj })
            })
            .collect();
        if self.cache.len() >= MAX_CACHED {
            self.cache.clear();
        }
        self.cache.insert(c.id(), (c.clone(), v.clone()));
        v
    }

    /// `Some(answer)` when the search decides `pc ∧ q`; `None` hands it to Z3.
    fn decide(&mut self, pc: &PathCond, q: &Term, hint: Option<&Arc<Model>>) -> Option<SatResult> {
        // Each conjunct once, attributed to its oldest constraint (the query's last), so that a
        // path's conjuncts in oldest-first order extend its prefix's (the block memo); listed
        // newest first, the query's last.
        let lists: Vec<(u64, Conjuncts)> =
            pc.iter().chain(std::iter::once(q)).map(|c| (c.id(), self.conjuncts(c))).collect();
        let npc = lists.len() - 1;
        let mut owner: FxHashMap<u64, usize> = FxHashMap::default();
        for ci in (0..npc).rev().chain(std::iter::once(npc)) {
            for k in lists[ci].1.iter() {
                owner.entry(k.id).or_insert(ci);
            }
            if owner.len() > MAX_CONJUNCTS {
                return None;
            }
        }
        let mut cons: Vec<Arc<Conjunct>> = Vec::with_capacity(owner.len());
        // The constraint (term id) each conjunct came from, for the core.
        let mut src: Vec<u64> = Vec::with_capacity(owner.len());
        for (ci, (cid, ks)) in lists.iter().enumerate() {
            for k in ks.iter() {
                if owner.get(&k.id) == Some(&ci) {
                    owner.remove(&k.id);
                    cons.push(k.clone());
                    src.push(*cid);
                }
            }
        }
        let summary = pc.summary();
        let in_q: Vec<bool> = src.iter().map(|&c| c == q.id()).collect();
        // The path's bounds hold on every tuple of the summary's intervals (the query's are
        // not in the summary).
        let skip: Vec<bool> = cons.iter().zip(&in_q).map(|(k, &q)| self.skip_bounds && k.bound && !q).collect();
        let memo = self.blocks.as_mut();
        let p = Problem::new(&cons, &in_q, &skip, |v| summary.interval(v), memo)?;
        let mut s = Search::new(&p, hint.map(|h| &**h));
        match s.run() {
            Ok(Some(vals)) => {
                let mut m = hint.map_or_else(Model::default, |h| (**h).clone());
                for (v, &x) in p.vars.iter().zip(&vals) {
                    if let Kind::Var(name) = v.kind() {
                        m.values.insert(name.clone(), to_const(v.sort(), x));
                    }
                }
                // The search's model, checked on every conjunct (compiled, else the general
                // evaluator: the same answers as `eval_bool` on the terms, much cheaper).
                let (mut buf, mut regs) = (Vec::new(), Vec::new());
                let holds = cons.iter().all(|k| {
                    buf.clear();
                    buf.extend(k.vars.iter().filter_map(|v| p.index.get(&v.id()).map(|&i| vals[i])));
                    buf.len() == k.vars.len() && k.eval.eval(&buf, &mut regs) == Some(true)
                });
                debug_assert!(!holds || pc.iter().chain(std::iter::once(q)).all(|c| eval_bool(c, &m) == Some(true)));
                holds.then(|| SatResult::Sat(Arc::new(m)))
            }
            Ok(None) if !s.incomplete => {
                self.core = s.core(&cons, &src);
                Some(SatResult::Unsat)
            }
            _ => None,
        }
    }
}

/// A conjunct over more than one block, with its variables' and disjuncts' positions.
struct Con {
    c: Arc<Conjunct>,
    /// Its index in the query's conjuncts.
    idx: usize,
    /// Variable index of each of `c.vars`.
    slots: Vec<usize>,
    blocks: Vec<usize>,
    /// Per disjunct: its variables' indices and its blocks.
    disj: Vec<(Vec<usize>, Vec<usize>)>,
}

/// Variables assigned together: `tuples` holds one value per member, tuple after tuple.
struct Block {
    vars: Vec<usize>,
    tuples: Vec<i64>,
}

/// The query as blocks of variables and the conjuncts between blocks.
struct Problem {
    vars: Vec<Term>,
    /// Variable id → its index in `vars`.
    index: FxHashMap<u64, usize>,
    block_of: Vec<usize>,
    blocks: Vec<Block>,
    cons: Vec<Con>,
    /// Block → the conjuncts on it.
    touching: Vec<Vec<usize>>,
    /// A conjunct was undefined on some tuple of a block (the tuple was left out).
    incomplete: bool,
    /// A conjunct is constant false, or a variable's interval is empty.
    empty: bool,
    /// Per conjunct of the query: it removed a tuple of its block.
    used: Vec<bool>,
    /// Per block: a conjunct of `q` is on it. The path condition alone is satisfiable (the
    /// hint), so a conflict involves `q`: its blocks are assigned first.
    in_q: Vec<bool>,
    /// Evaluations the set-up spent (the search's budget starts from them).
    evals: u64,
}

impl Problem {
    /// `in_q`: per conjunct, whether it is one of the query's; `skip`: conjuncts known to hold
    /// on every tuple (not evaluated). `None` when the query is outside the layer's scope or
    /// the set-up alone spends the budget.
    fn new(
        cons: &[Arc<Conjunct>],
        in_q: &[bool],
        skip: &[bool],
        interval: impl Fn(&Term) -> Option<(i64, i64)>,
        mut memo: Option<&mut BlockMemo>,
    ) -> Option<Problem> {
        let mut vars: Vec<Term> = Vec::new();
        let mut index: FxHashMap<u64, usize> = FxHashMap::default();
        let mut ranges: Vec<(i64, u64)> = Vec::new();
        for k in cons {
            for v in k.vars.iter() {
                if index.contains_key(&v.id()) {
                    continue;
                }
                if vars.len() >= MAX_VARS || !matches!(v.sort(), Sort::Int | Sort::Bool) {
                    return None;
                }
                let (lo, hi) = interval(v)?;
                let width = hi as i128 - lo as i128 + 1;
                if width > MAX_BLOCK as i128 {
                    return None;
                }
                index.insert(v.id(), vars.len());
                vars.push(v.clone());
                ranges.push((lo, width.max(0) as u64));
            }
        }
        let slots = |vs: &VarSet| -> Vec<usize> { vs.iter().filter_map(|v| index.get(&v.id()).copied()).collect() };
        // Blocks: union–find over two-variable conjuncts while the product stays small.
        let n = vars.len();
        let mut parent: Vec<usize> = (0..n).collect();
        let mut size: Vec<u64> = ranges.iter().map(|r| r.1).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for k in cons.iter().filter(|k| k.vars.len() == 2) {
            let s = slots(&k.vars);
            let (a, b) = (root(&mut parent, s[0]), root(&mut parent, s[1]));
            if a != b && size[a].saturating_mul(size[b]) <= MAX_BLOCK {
                parent[b] = a;
                size[a] *= size[b];
            }
        }
        let mut block_of = vec![usize::MAX; n];
        let mut blocks: Vec<Block> = Vec::new();
        for i in 0..n {
            let r = root(&mut parent, i);
            if block_of[r] == usize::MAX {
                block_of[r] = blocks.len();
                blocks.push(Block { vars: Vec::new(), tuples: Vec::new() });
            }
            block_of[i] = block_of[r];
            blocks[block_of[i]].vars.push(i);
        }
        let mut p = Problem {
            vars,
            index: FxHashMap::default(),
            block_of,
            blocks,
            cons: Vec::new(),
            touching: Vec::new(),
            incomplete: false,
            empty: false,
            used: vec![false; cons.len()],
            in_q: Vec::new(),
            evals: 0,
        };
        p.in_q = vec![false; p.blocks.len()];
        p.index = index.clone();
        // Each conjunct: inside one block (filters its tuples) or between blocks.
        let mut inside: Vec<Vec<(usize, &Conjunct, Vec<usize>)>> = (0..p.blocks.len()).map(|_| Vec::new()).collect();
        for (idx, k) in cons.iter().enumerate() {
            let s = slots(&k.vars);
            let mut bs: Vec<usize> = s.iter().map(|&i| p.block_of[i]).collect();
            bs.sort_unstable();
            bs.dedup();
            if in_q.get(idx).copied().unwrap_or(false) {
                for &b in &bs {
                    p.in_q[b] = true;
                }
            }
            match bs.len() {
                0 => {
                    if k.eval.eval(&[], &mut Vec::new()) != Some(true) {
                        p.empty = true;
                    }
                }
                1 if skip.get(idx).copied().unwrap_or(false) => {}
                1 => inside[bs[0]].push((idx, k, s)),
                _ => {
                    let disj = k
                        .disj
                        .iter()
                        .map(|(_, dv)| {
                            let ds = slots(dv);
                            let mut db: Vec<usize> = ds.iter().map(|&i| p.block_of[i]).collect();
                            db.sort_unstable();
                            db.dedup();
                            (ds, db)
                        })
                        .collect();
                    p.cons.push(Con { c: k.clone(), idx, slots: s, blocks: bs, disj });
                }
            }
        }
        let mut scratch = Scratch { cur: vec![0i64; n], buf: Vec::new(), regs: Vec::new(), tuples: Vec::new() };
        for ks in inside.iter_mut() {
            // Oldest first: the path's conjuncts were collected newest first, the query's last.
            let npc = ks.iter().take_while(|(idx, _, _)| !in_q.get(*idx).copied().unwrap_or(false)).count();
            ks[..npc].reverse();
        }
        for (b, ks) in inside.iter().enumerate() {
            let members = p.blocks[b].vars.clone();
            if members.iter().any(|&i| ranges[i].1 == 0) {
                p.empty = true;
                continue;
            }
            // The path's conjuncts (oldest first) before the query's: a block's tuples after the
            // path's part depend only on its members' intervals and those conjuncts, and the
            // part of a longer path extends the part of its prefix (the memo's entries).
            let npc = ks.iter().take_while(|(idx, _, _)| !in_q.get(*idx).copied().unwrap_or(false)).count();
            let budget = MAX_EVALS.saturating_sub(p.evals);
            let path_part = match memo.as_deref_mut() {
                Some(m) => {
                    let mut key: Vec<i64> = Vec::with_capacity(3 * members.len());
                    for &i in &members {
                        key.extend([p.vars[i].id() as i64, ranges[i].0, ranges[i].1 as i64]);
                    }
                    let ids: Vec<u64> = ks[..npc].iter().map(|(_, k, _)| k.id).collect();
                    match m.longest_prefix(&key, &ids) {
                        Some((n, bt)) if n == npc => bt,
                        found => {
                            let (from, base) = found.map_or((0, None), |(n, bt)| (n, Some(bt)));
                            let bt =
                                filter_block(&members, &ranges, ks, base.as_deref(), from..npc, budget, &mut scratch)?;
                            let bt = Arc::new(bt);
                            m.insert(key, ids, bt.clone());
                            bt
                        }
                    }
                }
                None => Arc::new(filter_block(&members, &ranges, ks, None, 0..npc, budget, &mut scratch)?),
            };
            let bt = if npc < ks.len() {
                Arc::new(filter_block(&members, &ranges, ks, Some(&path_part), npc..ks.len(), budget, &mut scratch)?)
            } else {
                path_part
            };
            p.evals += bt.evals;
            if p.evals > MAX_EVALS {
                return None;
            }
            p.incomplete |= bt.incomplete;
            for &j in &bt.used {
                p.used[ks[j].0] = true;
            }
            p.blocks[b].tuples = bt.tuples.clone();
        }
        p.touching = (0..p.blocks.len()).map(|_| Vec::new()).collect();
        for (ci, c) in p.cons.iter().enumerate() {
            for &b in &c.blocks {
                p.touching[b].push(ci);
            }
        }
        Some(p)
    }

    fn tuple_count(&self, b: usize) -> usize {
        self.blocks[b].tuples.len() / self.blocks[b].vars.len().max(1)
    }
}

/// The budget ran out.
struct OutOfBudget;

/// What revising a conjunct found.
enum Revised {
    Conflict,
    Nothing,
    Shrunk(usize),
}

/// Backtracking over the blocks' tuples (a block is fixed when one tuple is left).
struct Search<'a> {
    p: &'a Problem,
    /// Each variable's value (meaningful for the variables of fixed blocks).
    cur: Vec<i64>,
    /// Each block's tuples left (indices into its `tuples`).
    dom: Vec<Vec<u32>>,
    /// Domains to restore on backtracking.
    trail: Vec<(usize, Vec<u32>)>,
    /// The hint's tuple index per block, tried first.
    first: Vec<Option<u32>>,
    evals: u64,
    /// Some evaluation was undefined (so an exhausted search proves nothing).
    incomplete: bool,
    /// Per conjunct of the query: it removed a tuple or failed somewhere in the search.
    used: Vec<bool>,
    /// Per conjunct between blocks: 1 + the conflicts it caused (dom/wdeg ordering).
    weight: Vec<u64>,
    buf: Vec<i64>,
    regs: Vec<i64>,
}

impl<'a> Search<'a> {
    fn new(p: &'a Problem, hint: Option<&Model>) -> Search<'a> {
        let dom: Vec<Vec<u32>> = (0..p.blocks.len()).map(|b| (0..p.tuple_count(b) as u32).collect()).collect();
        let first = (0..p.blocks.len())
            .map(|b| {
                let h = hint?;
                let want: Vec<i64> =
                    p.blocks[b].vars.iter().map(|&i| value_in(h, &p.vars[i])).collect::<Option<_>>()?;
                let w = want.len().max(1);
                p.blocks[b].tuples.chunks(w).position(|t| t == want.as_slice()).map(|i| i as u32)
            })
            .collect();
        Search {
            p,
            cur: vec![0; p.vars.len()],
            dom,
            trail: Vec::new(),
            first,
            evals: p.evals,
            incomplete: p.incomplete,
            used: p.used.clone(),
            weight: vec![1; p.cons.len()],
            buf: Vec::new(),
            regs: Vec::new(),
        }
    }

    /// The variables' values of a solution, `None` if there is none.
    fn run(&mut self) -> Result<Option<Vec<i64>>, OutOfBudget> {
        if self.p.empty || self.dom.iter().any(Vec::is_empty) {
            return Ok(None);
        }
        for b in 0..self.dom.len() {
            if self.dom[b].len() == 1 {
                self.set(b, self.dom[b][0]);
            }
        }
        let all: Vec<usize> = (0..self.dom.len()).collect();
        if !self.propagate(&all)? {
            return Ok(None);
        }
        Ok(self.solve(0)?.then(|| self.cur.clone()))
    }

    /// After an exhausted search: the constraints (`src` per conjunct) of every conjunct that
    /// removed a tuple or failed, and of every one-variable conjunct (the bounds the intervals
    /// came from) on their variables. Every assignment inside the intervals was ruled out by a
    /// used conjunct, so these constraints are unsatisfiable together. `None` when the
    /// problem was empty from the start (an empty interval's reason is not tracked).
    fn core(&self, cons: &[Arc<Conjunct>], src: &[u64]) -> Option<Vec<u64>> {
        if self.p.empty {
            return None;
        }
        let mut vars = rustc_hash::FxHashSet::default();
        let mut out: Vec<u64> = Vec::new();
        for (i, k) in cons.iter().enumerate() {
            if self.used[i] {
                out.push(src[i]);
                vars.extend(k.vars.iter().map(Term::id));
            }
        }
        for (i, k) in cons.iter().enumerate() {
            if k.vars.len() == 1 && vars.contains(&k.vars[0].id()) {
                out.push(src[i]);
            }
        }
        out.sort_unstable();
        out.dedup();
        Some(out)
    }

    fn set(&mut self, b: usize, t: u32) {
        let blk = &self.p.blocks[b];
        let w = blk.vars.len();
        for (j, &i) in blk.vars.iter().enumerate() {
            self.cur[i] = blk.tuples[t as usize * w + j];
        }
    }

    fn eval(&mut self, e: &TupleEval, slots: &[usize]) -> Result<Option<bool>, OutOfBudget> {
        self.evals += 1;
        if self.evals > MAX_EVALS {
            return Err(OutOfBudget);
        }
        self.buf.clear();
        self.buf.extend(slots.iter().map(|&i| self.cur[i]));
        Ok(e.eval(&self.buf, &mut self.regs))
    }

    fn open(&self, b: usize) -> bool {
        self.dom[b].len() > 1
    }

    /// Keeps the tuples of block `b` on which `e` holds (an undefined value drops the tuple
    /// and makes the search incomplete).
    fn filter(&mut self, idx: usize, b: usize, e: &TupleEval, slots: &[usize]) -> Result<Revised, OutOfBudget> {
        let old = std::mem::take(&mut self.dom[b]);
        let mut kept = Vec::with_capacity(old.len());
        for &t in &old {
            self.set(b, t);
            match self.eval(e, slots) {
                Ok(Some(true)) => kept.push(t),
                Ok(Some(false)) => {}
                Ok(None) => self.incomplete = true,
                Err(x) => {
                    self.dom[b] = old;
                    return Err(x);
                }
            }
        }
        let shrunk = kept.len() < old.len();
        self.dom[b] = kept;
        if !shrunk {
            return Ok(Revised::Nothing);
        }
        self.trail.push((b, old));
        self.used[idx] = true;
        match self.dom[b].len() {
            0 => Ok(Revised::Conflict),
            1 => {
                self.set(b, self.dom[b][0]);
                Ok(Revised::Shrunk(b))
            }
            _ => Ok(Revised::Shrunk(b)),
        }
    }

    /// Revises conjunct `ci` against the current domains.
    fn revise(&mut self, ci: usize) -> Result<Revised, OutOfBudget> {
        let p = self.p;
        let c = &p.cons[ci];
        let mut open = c.blocks.iter().copied().filter(|&b| self.open(b));
        match (open.next(), open.next()) {
            (None, _) => Ok(match self.eval(&c.c.eval, &c.slots)? {
                Some(true) => Revised::Nothing,
                Some(false) => {
                    self.used[c.idx] = true;
                    Revised::Conflict
                }
                None => {
                    self.incomplete = true;
                    Revised::Conflict
                }
            }),
            (Some(b), None) => self.filter(c.idx, b, &c.c.eval, &c.slots),
            _ if c.disj.is_empty() => Ok(Revised::Nothing),
            _ => {
                // Which disjuncts can still hold: (index, its one open block) or unknown.
                let mut possible: Option<(usize, Option<usize>)> = None;
                let mut count = 0;
                for (di, (ds, db)) in c.disj.iter().enumerate() {
                    let e = &c.c.disj[di].0;
                    let mut dopen = db.iter().copied().filter(|&b| self.open(b));
                    let can = match (dopen.next(), dopen.next()) {
                        (None, _) => match self.eval(e, ds)? {
                            Some(true) => return Ok(Revised::Nothing),
                            Some(false) => None,
                            None => Some(None),
                        },
                        (Some(b), None) => {
                            let mut any = false;
                            for k in 0..self.dom[b].len() {
                                let t = self.dom[b][k];
                                self.set(b, t);
                                if self.eval(e, ds)? != Some(false) {
                                    any = true;
                                    break;
                                }
                            }
                            any.then_some(Some(b))
                        }
                        _ => Some(None),
                    };
                    if let Some(ob) = can {
                        count += 1;
                        possible = Some((di, ob));
                        if count > 1 {
                            return Ok(Revised::Nothing);
                        }
                    }
                }
                match possible {
                    None => {
                        self.used[c.idx] = true;
                        Ok(Revised::Conflict)
                    }
                    // The only disjunct that can hold must: filter its open block by it.
                    Some((di, Some(b))) => self.filter(c.idx, b, &c.c.disj[di].0, &c.disj[di].0),
                    Some((_, None)) => Ok(Revised::Nothing),
                }
            }
        }
    }

    /// Revises the conjuncts on the blocks `start` and on every block that shrinks meanwhile;
    /// false on a conflict. Ends: each round takes a queued block, and a block is queued again
    /// only when its domain shrank.
    fn propagate(&mut self, start: &[usize]) -> Result<bool, OutOfBudget> {
        let mut queue: Vec<usize> = start.to_vec();
        let mut queued = vec![false; self.dom.len()];
        for &b in start {
            queued[b] = true;
        }
        while let Some(b) = queue.pop() {
            queued[b] = false;
            for &ci in &self.p.touching[b] {
                match self.revise(ci)? {
                    Revised::Conflict => {
                        self.weight[ci] += 1;
                        return Ok(false);
                    }
                    Revised::Nothing => {}
                    Revised::Shrunk(s) => {
                        if !queued[s] {
                            queued[s] = true;
                            queue.push(s);
                        }
                    }
                }
            }
        }
        Ok(true)
    }

    fn undo(&mut self, mark: usize) {
        while self.trail.len() > mark {
            if let Some((b, d)) = self.trail.pop() {
                self.dom[b] = d;
            }
        }
    }

    /// The open block to assign next: the query's blocks first, then the fewest tuples per
    /// weight of the conjuncts on it (dom/wdeg: blocks in many conflicts early, blocks on no
    /// conjunct last, since any of their tuples will do).
    fn pick(&self) -> Option<usize> {
        (0..self.dom.len()).filter(|&b| self.open(b)).min_by_key(|&b| {
            let wdeg: u64 = self.p.touching[b].iter().map(|&ci| self.weight[ci]).sum();
            let ratio = ((self.dom[b].len() as u64) * 1024).checked_div(wdeg).unwrap_or(u64::MAX);
            (!self.p.in_q[b], ratio)
        })
    }

    /// Depth-first over the open blocks ([`Search::pick`]); at most one level per block.
    fn solve(&mut self, depth: usize) -> Result<bool, OutOfBudget> {
        let Some(b) = self.pick() else {
            return Ok(true);
        };
        if depth > self.dom.len() {
            return Ok(false);
        }
        let mut order = self.dom[b].clone();
        if let Some(f) = self.first[b] {
            if let Some(i) = order.iter().position(|&t| t == f) {
                order[..=i].rotate_right(1);
            }
        }
        for t in order {
            let mark = self.trail.len();
            let old = std::mem::replace(&mut self.dom[b], vec![t]);
            self.trail.push((b, old));
            self.set(b, t);
            if self.propagate(&[b])? && self.solve(depth + 1)? {
                return Ok(true);
            }
            self.undo(mark);
        }
        Ok(false)
    }
}

impl<S: Solver> Solver for Fd<S> {
    fn check(&mut self, pc: &PathCond, q: &Term, hint: Option<&Arc<Model>>) -> SatResult {
        self.own_answer = true;
        self.core = None;
        match self.decide(pc, q, hint) {
            Some(r) => {
                match r {
                    SatResult::Unsat => self.unsat += 1,
                    _ => self.sat += 1,
                }
                r
            }
            None => {
                self.gave_up += 1;
                self.own_answer = false;
                self.inner.check(pc, q, hint)
            }
        }
    }

    fn stats(&self) -> SolverStats {
        let mut s = self.inner.stats();
        s.fd_sat = self.sat;
        s.fd_unsat = self.unsat;
        s.fd_passed = self.gave_up;
        s
    }

    fn take_core(&mut self) -> Option<Vec<u64>> {
        if self.own_answer {
            return self.core.take();
        }
        self.inner.take_core()
    }
}
