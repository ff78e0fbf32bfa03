//! Event hooks on the engine (KLEE's `ExecutionState` events): every instruction with the
//! identity of the path executing it, every fork, every path end. The language server uses a
//! [`RecordingObserver`] to say on hover how many paths reach a form and under which
//! conditions. A run without observer pays one `Option` check per instruction
//! (`docs/benchmarks.md`).

use crate::ipvl::Loc;
use crate::solver::PathCond;
use rustc_hash::FxHashMap;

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
    /// It met another path at a join and was merged into it (`--merge`); the other path
    /// goes on for both.
    Merged,
}

/// Engine events. All methods default to doing nothing.
pub trait Observer {
    /// Before `path` executes the instruction at `loc`, with its path condition so far.
    fn on_instr(&mut self, _path: PathId, _loc: &Loc, _pc: &PathCond) {}
    /// Before `on_instr`, once for each source span the instruction also stands for (what
    /// `ipvl::opt` removed in front of it, `Program::covers`): a coverage observer counts
    /// `loc` as reached here, with this path condition. Not an instruction executed, so
    /// apart from `on_instr` (one call per instruction executed).
    fn on_covered(&mut self, _path: PathId, _loc: &Loc, _pc: &PathCond) {}
    /// Right after `on_instr`: which instruction it is (function, index in its body), for
    /// profiles (`profile.rs`).
    fn on_step(&mut self, _path: PathId, _func: Option<crate::ipvl::FuncId>, _ip: usize) {}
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

/// One span's tally as recorded: the paths reaching it, and the distinct path conditions
/// they had there (by node identity, shared with the paths, so keeping one costs a pointer)
/// with how many paths had each, oldest first.
#[derive(Clone, Default)]
pub struct Tally {
    pub paths: u64,
    pub kept: Vec<(PathCond, u64)>,
}

/// A span's tally while recording, with the index of its kept conditions by node (needed
/// only to count a condition seen again; finished results drop it).
#[derive(Clone, Default)]
struct Recording {
    tally: Tally,
    index: FxHashMap<usize, usize>,
}

impl Recording {
    fn add(&mut self, c: &PathCond) {
        let t = &mut self.tally;
        t.paths += 1;
        if let Some(&i) = self.index.get(&c.node_id()) {
            t.kept[i].1 += 1;
        } else if t.kept.len() < MAX_CONDITIONS {
            // Memory stays bounded by spans × MAX_CONDITIONS: past the cap a path is counted
            // but its condition is not kept.
            self.index.insert(c.node_id(), t.kept.len());
            t.kept.push((c.clone(), 1));
        }
    }
}

type FxBuild = std::hash::BuildHasherDefault<rustc_hash::FxHasher>;
type PMap<K, V> = imbl::GenericHashMap<K, V, FxBuild, imbl::shared_ptr::DefaultSharedPtr>;

/// A running path: the spans it reached, each with its path condition then (a persistent
/// map of shared lists: a fork copies it in O(1)), and the span of its last instruction.
#[derive(Clone, Default)]
struct Live {
    reached: PMap<Span, PathCond>,
    last: Option<Span>,
}

/// Collects, per span, the number of paths reaching it and their path conditions (the
/// language server's hover: "reached on N explored paths, under: …"). A fork's new half
/// inherits what its parent reached, so a span before a branch counts both paths.
///
/// Cheap per instruction: consecutive instructions of one form share a span (a form
/// compiles to many instructions), so an instruction in the span of the one before it on
/// the same path costs two comparisons; a new span, one lookup in the path's map.
#[derive(Default)]
pub struct RecordingObserver {
    live: FxHashMap<PathId, Live>,
    done: FxHashMap<Span, Recording>,
    /// The path and span of the last event (most events repeat both).
    last: Option<(PathId, Span)>,
}

impl RecordingObserver {
    pub fn new() -> Self {
        Self::default()
    }

    fn add(done: &mut FxHashMap<Span, Recording>, live: &Live) {
        for (span, c) in live.reached.iter() {
            done.entry(*span).or_default().add(c);
        }
    }

    /// Per span, the tally over every path: paths that ended and paths still running (or
    /// left waiting when the run stopped).
    pub fn tallies(&self) -> FxHashMap<Span, Tally> {
        let mut all = self.done.clone();
        for l in self.live.values() {
            Self::add(&mut all, l);
        }
        all.into_iter().map(|(s, r)| (s, r.tally)).collect()
    }

    /// [`Self::tallies`], consuming the observer (no copy of what ended).
    pub fn into_tallies(mut self) -> FxHashMap<Span, Tally> {
        let live: Vec<Live> = self.live.drain().map(|(_, l)| l).collect();
        for l in &live {
            Self::add(&mut self.done, l);
        }
        self.done.into_iter().map(|(s, r)| (s, r.tally)).collect()
    }
}

impl Observer for RecordingObserver {
    fn on_instr(&mut self, path: PathId, loc: &Loc, pc: &PathCond) {
        let span = Span::of(loc);
        if self.last == Some((path, span)) {
            return;
        }
        self.last = Some((path, span));
        let live = self.live.entry(path).or_default();
        if live.last == Some(span) {
            return;
        }
        live.last = Some(span);
        if !live.reached.contains_key(&span) {
            live.reached.insert(span, pc.clone());
        }
    }

    fn on_covered(&mut self, path: PathId, loc: &Loc, pc: &PathCond) {
        self.on_instr(path, loc, pc);
    }

    fn on_fork(&mut self, parent: PathId, child: PathId) {
        let l = self.live.get(&parent).cloned().unwrap_or_default();
        self.live.insert(child, l);
    }

    fn on_path_end(&mut self, path: PathId, _end: PathEnd) {
        if self.last.is_some_and(|(p, _)| p == path) {
            self.last = None;
        }
        if let Some(l) = self.live.remove(&path) {
            Self::add(&mut self.done, &l);
        }
    }
}
