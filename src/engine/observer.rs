//! Event hooks on the engine (KLEE's `ExecutionState` events): every instruction with the
//! identity of the path executing it, every fork, every path end. The language server uses a
//! [`RecordingObserver`] to say on hover how many paths reach a form and under which
//! conditions. A run without observer pays one `Option` check per instruction
//! (`docs/benchmarks.md`).

use crate::ipvl::Loc;
use crate::solver::PathCond;
use crate::term::Term;
use rustc_hash::{FxHashMap, FxHashSet};

/// A path's identity. The initial state is path 0; at a fork the half that continues keeps
/// its id and the other half gets a fresh one. (The violating half of an assertion that can
/// fail has none: the state continues, as the same path, under the assertion.)
pub type PathId = u64;

/// How a path ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathEnd {
    /// It reached the end of the program.
    Finished,
    /// An `assume` was infeasible.
    Pruned,
    /// A violation ended it.
    Violated,
    /// A bound, a cancellation or a solver `unknown` cut it.
    Cut,
}

/// Engine events. All methods default to doing nothing.
pub trait Observer {
    /// Before `path` executes the instruction at `loc`, with its path condition so far.
    fn on_instr(&mut self, _path: PathId, _loc: &Loc, _pc: &PathCond) {}
    /// `parent` forked; `child` is the new half (it shares the history before the fork).
    fn on_fork(&mut self, _parent: PathId, _child: PathId) {}
    /// `path` ended and will run no more.
    fn on_path_end(&mut self, _path: PathId, _end: PathEnd) {}
}

/// A source span: file index (into `Program::files`) and byte range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Span {
    pub file: u32,
    pub start: u32,
    pub end: u32,
}

impl Span {
    pub fn of(loc: &Loc) -> Span {
        Span { file: loc.file, start: loc.start, end: loc.end }
    }
    pub fn contains(&self, file: u32, offset: u32) -> bool {
        self.file == file && self.start <= offset && offset < self.end.max(self.start + 1)
    }
}

/// The most distinct path conditions kept per span (a hover shows a few; the count covers all).
pub const MAX_CONDITIONS: usize = 50;

/// What is known about one span: how many paths reached it, and the distinct path conditions
/// they had on first reaching it (oldest first, at most [`MAX_CONDITIONS`]).
#[derive(Clone, Debug, Default)]
pub struct SpanInfo {
    pub paths: u64,
    pub conditions: Vec<Term>,
}

type FxBuild = std::hash::BuildHasherDefault<rustc_hash::FxHasher>;
type PMap<K, V> = imbl::GenericHashMap<K, V, FxBuild, imbl::shared_ptr::DefaultSharedPtr>;

/// A running path: the spans it reached, each with its condition then, and the conjunction
/// of its path condition as far as it has been built (the condition only ever grows).
#[derive(Clone)]
struct Live {
    reached: PMap<Span, Term>,
    pc_len: usize,
    pc: Term,
}

impl Default for Live {
    fn default() -> Self {
        Live { reached: PMap::default(), pc_len: 0, pc: Term::bool(true) }
    }
}

/// Collects, per span, the number of paths reaching it and their path conditions. A fork's
/// new half inherits what its parent reached, so a span before a branch counts both paths.
#[derive(Default)]
pub struct RecordingObserver {
    live: FxHashMap<PathId, Live>,
    done: FxHashMap<Span, (u64, Vec<Term>, FxHashSet<Term>)>,
}

impl RecordingObserver {
    pub fn new() -> Self {
        Self::default()
    }

    fn add(done: &mut FxHashMap<Span, (u64, Vec<Term>, FxHashSet<Term>)>, live: &Live) {
        for (span, c) in live.reached.iter() {
            let e = done.entry(*span).or_default();
            e.0 += 1;
            // Memory stays bounded by spans × MAX_CONDITIONS: past the cap a path is counted
            // but its condition is not kept.
            if e.1.len() < MAX_CONDITIONS && e.2.insert(c.clone()) {
                e.1.push(c.clone());
            }
        }
    }

    /// Every span reached, by paths that ended and paths still running (or left waiting when
    /// the run stopped).
    pub fn spans(&self) -> FxHashMap<Span, SpanInfo> {
        let mut all = self.done.clone();
        for l in self.live.values() {
            Self::add(&mut all, l);
        }
        all.into_iter().map(|(s, (paths, conditions, _))| (s, SpanInfo { paths, conditions })).collect()
    }

    /// The spans containing byte `offset` of file `file`, innermost (shortest) first.
    pub fn at(&self, file: u32, offset: u32) -> Vec<(Span, SpanInfo)> {
        let mut v: Vec<_> = self.spans().into_iter().filter(|(s, _)| s.contains(file, offset)).collect();
        v.sort_by_key(|(s, _)| (s.end - s.start, s.start));
        v
    }
}

impl Observer for RecordingObserver {
    fn on_instr(&mut self, path: PathId, loc: &Loc, pc: &PathCond) {
        let span = Span::of(loc);
        let live = self.live.entry(path).or_default();
        if live.reached.contains_key(&span) {
            return;
        }
        if pc.len() > live.pc_len {
            let mut new: Vec<&Term> = pc.iter().take(pc.len() - live.pc_len).collect();
            new.reverse();
            for c in new {
                live.pc = Term::and(&live.pc, c);
            }
            live.pc_len = pc.len();
        }
        live.reached.insert(span, live.pc.clone());
    }

    fn on_fork(&mut self, parent: PathId, child: PathId) {
        let l = self.live.get(&parent).cloned().unwrap_or_default();
        self.live.insert(child, l);
    }

    fn on_path_end(&mut self, path: PathId, _end: PathEnd) {
        if let Some(l) = self.live.remove(&path) {
            Self::add(&mut self.done, &l);
        }
    }
}
