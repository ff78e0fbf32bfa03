//! Partial-order reduction of the scheduler's interleavings: dynamic footprints of task
//! steps and sleep sets (Godefroid's thesis, ch. 5; Flanagan and Godefroid, POPL 2005).
//!
//! A *transition* is one task's step: from its position (a `perform` call, or the call of its
//! branch function) to its next decision (the next `perform`, a nested spawn, its end). Its
//! *footprint* on one path is recorded while it runs ([`StepLog`]): the globals it reads, the
//! globals whose value it changes (a global written and left with the value it had at the
//! step's start counts as read: other tasks only see values at step boundaries), the `sym`
//! names it consumes (a counter read and written), and whether it ended the concurrent form
//! (which disables every other task of it: a conflict with every step). A spawner resumed
//! after its nested form completed takes a step of its own (from its join), with a footprint
//! like any other. An end that does not complete its form commutes with its siblings' ends:
//! whichever order they end in, the last completes the form with the same result (`par`:
//! the first branch's value; `try-all`: every failure, in textual order) and the same
//! runnable spawner, and no end that evaporates a sibling is order-dependent (a `pursue`
//! end, a `par` failure and a `try-all` success always complete their form, so their record
//! conflicts with every step whatever the order).
//!
//! Two steps conflict when one changes a global the other reads or changes, or both consume
//! the same `sym` name, or either ends a form. Steps that do not conflict commute: each reads
//! the same values whichever runs first, so it takes the same branches, writes the same
//! values and adds the same constraints to the path condition (a conjunction, so the order
//! does not matter, and the pair of paths is feasible in one order exactly if in the other).
//!
//! Symbolic forks: a step may fork into several paths with different footprints, and the
//! paths of one step run in any order, in any `--jobs` worker. So a step is a *set* of
//! deterministic transitions, and its footprint is the **union** over all its paths. The
//! union is collected in a shared [`Record`]: every path of the step holds a [`Token`] (a
//! state clone at a fork clones it), and on reaching its next decision or its end merges its
//! footprint and gives the token back. The record is *known* only when no token is out and
//! none was dropped without merging (a state discarded mid-step poisons it). A sleeping task
//! whose record is not known (yet) is woken — treated as conflicting — so the reduction never
//! relies on the order in which paths are explored: under depth-first search the sibling
//! that put a task to sleep has finished its step before the state that sleeps reaches its
//! next decision, and the reduction is complete; under other orders it is only weaker.
//!
//! Sleep sets: at a decision with sleep set Z, the candidates are the runnable tasks not in
//! Z, c1…ck; the branch of c_i sleeps Z ∪ {c1…c_{i-1}} (their records), and after c_i's step
//! along a path π, a sleeping task stays asleep only if its record is known and does not
//! conflict with π's footprint. A decision whose runnable tasks all sleep is pruned: every
//! continuation from it is an interleaving of one explored elsewhere with independent steps
//! swapped. Because the sleeping task's record is the union over its step's paths from an
//! earlier state, and the steps between are independent of it, its step from here has a
//! subset of those paths (the path condition only grew): the record over-approximates it.
//!
//! State matching on top (`--par all`): a state met before is pruned only if the sleep set it
//! was met with is a subset of the current one (with a larger sleep set the earlier visit
//! explored a superset of the current continuations: Godefroid's condition for combining
//! sleep sets with state caching).

use crate::ipvl::Name;
use parking_lot::Mutex;
use rustc_hash::FxHashSet;
use std::sync::Arc;

/// What one step did to shared state (on one path, or the union over a step's paths).
#[derive(Clone, Default, Debug)]
pub struct Footprint {
    pub reads: FxHashSet<Name>,
    pub writes: FxHashSet<Name>,
    pub syms: FxHashSet<Arc<str>>,
    /// The step ended the concurrent form (or is unknown): conflicts with every step.
    pub all: bool,
}

impl Footprint {
    pub fn conflicts(&self, o: &Footprint) -> bool {
        self.all
            || o.all
            || self.writes.iter().any(|n| o.writes.contains(n) || o.reads.contains(n))
            || o.writes.iter().any(|n| self.reads.contains(n))
            || self.syms.iter().any(|s| o.syms.contains(s))
    }
    fn union(&mut self, o: &Footprint) {
        self.reads.extend(o.reads.iter().copied());
        self.writes.extend(o.writes.iter().copied());
        self.syms.extend(o.syms.iter().cloned());
        self.all |= o.all;
    }
}

#[derive(Default)]
struct RecInner {
    fp: Footprint,
    /// Tokens out (states running the step).
    live: usize,
    /// A token was dropped without its footprint: the union is not known.
    poisoned: bool,
}

/// The union footprint of one step taken at one decision, over all the step's paths.
#[derive(Default)]
pub struct Record(Mutex<RecInner>);

impl Record {
    /// True unless the step's footprint is known and does not conflict with `fp`.
    pub fn conflicts(&self, fp: &Footprint) -> bool {
        let r = self.0.lock();
        r.live > 0 || r.poisoned || r.fp.conflicts(fp)
    }
}

/// A path's share of a step in progress (see the module header).
pub struct Token {
    rec: Arc<Record>,
    merged: bool,
}

impl Token {
    pub fn new() -> (Token, Arc<Record>) {
        let rec = Arc::new(Record::default());
        rec.0.lock().live = 1;
        (Token { rec: rec.clone(), merged: false }, rec)
    }
    fn finish(mut self, fp: &Footprint) {
        self.rec.0.lock().fp.union(fp);
        self.merged = true;
    }
}

impl Clone for Token {
    fn clone(&self) -> Token {
        self.rec.0.lock().live += 1;
        Token { rec: self.rec.clone(), merged: false }
    }
}

impl Drop for Token {
    fn drop(&mut self) {
        let mut r = self.rec.0.lock();
        r.live -= 1;
        if !self.merged {
            r.poisoned = true;
        }
    }
}

/// The footprint of the step running on this path, recorded as it runs.
#[derive(Clone)]
pub struct StepLog {
    token: Option<Token>,
    /// The globals at the step's start (a persistent map: a clone is cheap).
    start: super::state::Env,
    reads: FxHashSet<Name>,
    written: FxHashSet<Name>,
    syms: FxHashSet<Arc<str>>,
    /// The step ended a concurrent form.
    pub ended_form: bool,
}

impl StepLog {
    pub fn new(token: Token, globals: &super::state::Env) -> StepLog {
        StepLog {
            token: Some(token),
            start: globals.clone(),
            reads: FxHashSet::default(),
            written: FxHashSet::default(),
            syms: FxHashSet::default(),
            ended_form: false,
        }
    }
    pub fn read(&mut self, n: Name) {
        self.reads.insert(n);
    }
    pub fn write(&mut self, n: Name) {
        self.written.insert(n);
    }
    pub fn sym(&mut self, s: &Arc<str>) {
        if !self.syms.contains(s) {
            self.syms.insert(s.clone());
        }
    }
    /// This path's footprint, given the globals now.
    pub fn footprint(&self, globals: &super::state::Env) -> Footprint {
        let mut fp = Footprint {
            reads: self.reads.clone(),
            syms: self.syms.clone(),
            all: self.ended_form,
            ..Default::default()
        };
        for &n in &self.written {
            if globals.same_binding(&self.start, n) {
                fp.reads.insert(n);
            } else {
                fp.writes.insert(n);
            }
        }
        fp
    }
    /// Ends the step on this path: its footprint joins the step's record.
    pub fn finish(mut self, globals: &super::state::Env) -> Footprint {
        let fp = self.footprint(globals);
        if let Some(t) = self.token.take() {
            t.finish(&fp);
        }
        fp
    }
}

/// A sleeping task: its position in the task tree, and the record of the step it took in the
/// sibling branch that put it to sleep (`None`: excluded at this decision only, as the
/// unreduced modes' k-way decisions do).
#[derive(Clone)]
pub struct Sleeper {
    pub task: Vec<usize>,
    pub rec: Option<Arc<Record>>,
}

/// The sleep set after a step with footprint `fp`: the sleepers independent of it.
pub fn wake(sleep: &mut Vec<Sleeper>, fp: &Footprint) {
    sleep.retain(|s| s.rec.as_ref().is_some_and(|r| !r.conflicts(fp)));
}

/// The fingerprints of states met at decisions, each with the sleep sets (task paths,
/// sorted) it was met with; shared by the workers of a `--jobs` run.
pub type Seen = Arc<Mutex<rustc_hash::FxHashMap<(u64, u64), Vec<Vec<Vec<usize>>>>>>;

/// True if the state with fingerprint `key` was met before with a sleep set that is a subset
/// of `sleep` (then this visit's continuations were explored there); else records it.
pub fn met_before(seen: &Seen, key: (u64, u64), sleep: &[Sleeper]) -> bool {
    let mut cur: Vec<Vec<usize>> = sleep.iter().map(|s| s.task.clone()).collect();
    cur.sort();
    cur.dedup();
    let mut map = seen.lock();
    let e = map.entry(key).or_default();
    if e.iter().any(|old| old.iter().all(|t| cur.binary_search(t).is_ok())) {
        return true;
    }
    // Keep the antichain small: a new subset replaces its supersets.
    e.retain(|old| !cur.iter().all(|t| old.binary_search(t).is_ok()));
    e.push(cur);
    false
}

/// True if `a` and `b` are the same value (by two independent 64-bit hashes of
/// `value::hash_value`, equal for equal values: a collision is negligible), lists with the
/// same cells: both are hashed with one naming of cells, so a list rebuilt with equal
/// contents but new cells (which `eq` tells apart) is another value.
pub fn same_value(a: &super::value::Value, b: &super::value::Value) -> bool {
    use std::hash::Hasher;
    let hash = |h: &mut dyn FnMut() -> Box<dyn Hasher>| {
        let mut names = super::cells::CellNames::default();
        let mut x = h();
        super::value::hash_value(a, &mut x, &mut names);
        let mut y = h();
        super::value::hash_value(b, &mut y, &mut names);
        x.finish() == y.finish()
    };
    hash(&mut || Box::new(rustc_hash::FxHasher::default()))
        && hash(&mut || Box::new(std::collections::hash_map::DefaultHasher::new()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fp(reads: &[u32], writes: &[u32]) -> Footprint {
        Footprint {
            reads: reads.iter().map(|&n| Name(n)).collect(),
            writes: writes.iter().map(|&n| Name(n)).collect(),
            ..Default::default()
        }
    }

    #[test]
    fn conflicts_are_write_read_write_write_syms_and_form_ends() {
        assert!(!fp(&[1], &[2]).conflicts(&fp(&[1], &[3])));
        assert!(fp(&[1], &[]).conflicts(&fp(&[], &[1])));
        assert!(fp(&[], &[1]).conflicts(&fp(&[], &[1])));
        let mut a = fp(&[], &[]);
        a.syms.insert(Arc::from("slip"));
        assert!(a.conflicts(&a.clone()));
        let mut e = fp(&[], &[]);
        e.all = true;
        assert!(e.conflicts(&fp(&[], &[])));
    }

    #[test]
    fn a_record_is_known_only_when_every_path_merged() {
        let (t, rec) = Token::new();
        let t2 = t.clone();
        t.finish(&fp(&[1], &[]));
        assert!(rec.conflicts(&fp(&[], &[5])), "a path is still running");
        t2.finish(&fp(&[2], &[]));
        assert!(!rec.conflicts(&fp(&[], &[5])));
        assert!(rec.conflicts(&fp(&[], &[2])), "the union of both paths");
        let (t, rec) = Token::new();
        drop(t);
        assert!(rec.conflicts(&fp(&[], &[])), "dropped unmerged: poisoned");
    }

    #[test]
    fn matching_prunes_only_with_a_subset_sleep_set() {
        let seen = Seen::default();
        let s = |ts: &[usize]| ts.iter().map(|&t| Sleeper { task: vec![t], rec: None }).collect::<Vec<_>>();
        assert!(!met_before(&seen, (1, 1), &s(&[0])));
        assert!(!met_before(&seen, (1, 1), &s(&[])), "smaller sleep set: explore again");
        assert!(met_before(&seen, (1, 1), &s(&[0])));
        assert!(met_before(&seen, (1, 1), &s(&[1])));
        assert_eq!(seen.lock()[&(1, 1)].len(), 1, "the superset was replaced");
    }
}
