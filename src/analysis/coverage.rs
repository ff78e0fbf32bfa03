//! The hover's "reached on N explored paths, under: …": an engine [`Observer`] recording, per
//! source span, how many paths reach it and the distinct path conditions they had there.
//!
//! Unlike the engine's `RecordingObserver` (which keeps every distinct condition) this one
//! is bounded for the server: at most [`KEEP_CONDITIONS`] distinct conditions per span are
//! kept, the paths under any other are only counted, so a run of 100 000 paths costs
//! memory in the number of spans, not of paths.

use super::adapter::{Coverage, SpanCoverage, MAX_CONDITIONS};
use crate::engine::observer::{Observer, PathEnd, PathId, Span};
use crate::ipvl::Loc;
use crate::solver::PathCond;
use crate::term::Term;
use rustc_hash::{FxHashMap, FxHashSet};

/// Distinct conditions kept per span (the hover shows [`MAX_CONDITIONS`] of them).
pub const KEEP_CONDITIONS: usize = 50;

/// Characters of one printed condition.
const CONDITION_CHARS: usize = 400;

type FxBuild = std::hash::BuildHasherDefault<rustc_hash::FxHasher>;
type PMap<K, V> = imbl::GenericHashMap<K, V, FxBuild, imbl::shared_ptr::DefaultSharedPtr>;

/// One span's tally: paths reaching it, the kept conditions (by node identity; shared with
/// the paths) with their path counts.
#[derive(Default)]
struct Tally {
    paths: u64,
    kept: Vec<(PathCond, u64)>,
    index: FxHashMap<usize, usize>,
}

impl Tally {
    fn add(&mut self, c: &PathCond) {
        self.paths += 1;
        if let Some(&i) = self.index.get(&c.node_id()) {
            self.kept[i].1 += 1;
        } else if self.kept.len() < KEEP_CONDITIONS {
            self.index.insert(c.node_id(), self.kept.len());
            self.kept.push((c.clone(), 1));
        }
    }
}

/// Records coverage for the hover; [`CoverageObserver::finish`] prints it. A running path
/// keeps, per span it reached, its path condition then (a shared persistent list: cheap).
#[derive(Default)]
pub struct CoverageObserver {
    live: FxHashMap<PathId, PMap<Span, PathCond>>,
    done: FxHashMap<Span, Tally>,
}

impl CoverageObserver {
    pub fn new() -> Self {
        Self::default()
    }

    fn end(&mut self, reached: &PMap<Span, PathCond>) {
        for (span, c) in reached.iter() {
            self.done.entry(*span).or_default().add(c);
        }
    }

    /// The coverage of every path, ended or still waiting when the run stopped. Per span, the
    /// constraints common to its kept conditions are printed once (`common`), and the first
    /// [`MAX_CONDITIONS`] conditions without them (`more` counts the paths under the others).
    pub fn finish(mut self) -> Coverage {
        let live: Vec<_> = self.live.drain().map(|(_, l)| l).collect();
        for l in &live {
            self.end(l);
        }
        let mut spans: Vec<SpanCoverage> = self.done.into_iter().map(|(s, t)| render(s, &t)).collect();
        spans.sort_by_key(|s| (s.file, s.start, s.end));
        Coverage { spans }
    }
}

fn conj(cs: &[&Term]) -> Term {
    cs.iter().fold(Term::bool(true), |acc, c| Term::and(&acc, c))
}

fn render(s: Span, t: &Tally) -> SpanCoverage {
    let lists: Vec<Vec<Term>> = t.kept.iter().map(|(c, _)| c.to_vec()).collect();
    let mut common: FxHashSet<u64> = lists.first().map(|l| l.iter().map(Term::id).collect()).unwrap_or_default();
    for l in lists.iter().skip(1) {
        let ids: FxHashSet<u64> = l.iter().map(Term::id).collect();
        common.retain(|i| ids.contains(i));
    }
    let shown = t.kept.len().min(MAX_CONDITIONS);
    let covered: u64 = t.kept[..shown].iter().map(|(_, n)| n).sum();
    let conditions = lists[..shown]
        .iter()
        .map(|l| {
            let rest: Vec<&Term> = l.iter().filter(|c| lists.len() == 1 || !common.contains(&c.id())).collect();
            conj(&rest).to_lisp(CONDITION_CHARS)
        })
        .collect();
    let common = if lists.len() > 1 && !common.is_empty() {
        let first: Vec<&Term> = lists[0].iter().filter(|c| common.contains(&c.id())).collect();
        Some(conj(&first).to_lisp(CONDITION_CHARS))
    } else {
        None
    };
    SpanCoverage {
        file: s.file,
        start: s.start,
        end: s.end,
        paths: t.paths,
        conditions,
        common,
        more: usize::try_from(t.paths - covered).unwrap_or(usize::MAX),
    }
}

impl Observer for CoverageObserver {
    fn on_instr(&mut self, path: PathId, loc: &Loc, pc: &PathCond) {
        let span = Span::of(loc);
        let reached = self.live.entry(path).or_default();
        if !reached.contains_key(&span) {
            reached.insert(span, pc.clone());
        }
    }

    fn on_fork(&mut self, parent: PathId, child: PathId) {
        let l = self.live.get(&parent).cloned().unwrap_or_default();
        self.live.insert(child, l);
    }

    fn on_path_end(&mut self, path: PathId, _end: PathEnd) {
        if let Some(l) = self.live.remove(&path) {
            self.end(&l);
        }
    }
}
