//! The hover's "reached on N explored paths, under: …": the engine's [`RecordingObserver`]
//! records, per source span, how many paths reach it and the distinct path conditions they
//! had there (at most [`observer::MAX_CONDITIONS`] per span, every path counted). A run keeps
//! those tallies (shared lists, a pointer per condition) and a hover prints the one span it
//! shows, in Lisp syntax: printing every span at the end of every run would cost more than
//! the recording itself (docs/benchmarks.md).

use crate::engine::observer::{self, RecordingObserver, Tally};
use crate::term::Term;
use rustc_hash::FxHashSet;

/// Conditions a hover shows (the others are counted as "… and N more paths").
pub const SHOWN_CONDITIONS: usize = 4;

/// Characters of one printed condition.
const CONDITION_CHARS: usize = 400;

/// One source span of a run: where it is (file index into `Program::files`, byte range) and
/// the paths reaching it.
#[derive(Clone, Default)]
pub struct CoveredSpan {
    pub file: u32,
    pub start: u32,
    pub end: u32,
    pub tally: Tally,
}

impl CoveredSpan {
    /// Its distinct path conditions, each as one conjunction, oldest first (equal conjunctions
    /// reached through different paths are one).
    pub fn conditions(&self) -> Vec<Term> {
        let mut seen: FxHashSet<Term> = FxHashSet::default();
        self.tally.kept.iter().map(|(c, _)| c.conjunction()).filter(|c| seen.insert(c.clone())).collect()
    }
}

/// Per source span, the paths reaching it (for hover): the one way to read what a
/// [`RecordingObserver`] recorded.
#[derive(Clone, Default)]
pub struct Coverage {
    pub spans: Vec<CoveredSpan>,
}

impl Coverage {
    /// The innermost span of `file` containing byte `off`.
    pub fn at(&self, file: u32, off: u32) -> Option<&CoveredSpan> {
        self.spans
            .iter()
            .filter(|s| s.file == file && s.start <= off && off < s.end.max(s.start + 1))
            .min_by_key(|s| s.end - s.start)
    }
}

/// A span's coverage as a hover prints it: how many explored paths reached it, and their path
/// conditions on reaching it in Lisp syntax (at most [`SHOWN_CONDITIONS`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SpanCoverage {
    pub paths: u64,
    /// Each shown condition without the constraints common to all kept ones.
    pub conditions: Vec<String>,
    /// The constraints common to every kept condition, when more than one was kept.
    pub common: Option<String>,
    /// Paths under conditions not shown.
    pub more: usize,
}

/// The coverage of every path of a finished run, ended or still waiting when it stopped.
pub fn finish(obs: RecordingObserver) -> Coverage {
    let mut spans: Vec<CoveredSpan> = obs
        .into_tallies()
        .into_iter()
        .map(|(s, tally)| CoveredSpan { file: s.file, start: s.start, end: s.end, tally })
        .collect();
    spans.sort_by_key(|s| (s.file, s.start, s.end));
    Coverage { spans }
}

fn conj(cs: &[&Term]) -> Term {
    cs.iter().fold(Term::bool(true), |acc, c| Term::and(&acc, c))
}

/// Prints a span's tally: the constraints common to its kept conditions once (`common`), and
/// the first [`SHOWN_CONDITIONS`] conditions without them (`more` counts the paths under the
/// others).
pub fn render(t: &Tally) -> SpanCoverage {
    let lists: Vec<Vec<Term>> = t.kept.iter().map(|(c, _)| c.to_vec()).collect();
    let mut common: FxHashSet<u64> = lists.first().map(|l| l.iter().map(Term::id).collect()).unwrap_or_default();
    for l in lists.iter().skip(1) {
        let ids: FxHashSet<u64> = l.iter().map(Term::id).collect();
        common.retain(|i| ids.contains(i));
    }
    let shown = t.kept.len().min(SHOWN_CONDITIONS);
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
    SpanCoverage { paths: t.paths, conditions, common, more: usize::try_from(t.paths - covered).unwrap_or(usize::MAX) }
}

const _: () = assert!(SHOWN_CONDITIONS <= observer::MAX_CONDITIONS);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cancel::CancelToken;
    use crate::engine;

    /// 7 independent Boolean syms, then one instruction every path reaches: 128 paths, each
    /// under its own condition. Depth first, the 50 kept ones share the first sym's side.
    #[test]
    fn a_span_prints_four_conditions_their_common_part_once_and_counts_the_rest() {
        let mut text = String::new();
        for i in 0..7 {
            text.push_str(&format!("sym b{i} bool;\nif b{i} goto l{i};\nl{i}:\n"));
        }
        text.push_str("x := 1;\n");
        let prog = crate::ipvl::parse("m.ipvl", &text).unwrap();
        let mut obs = RecordingObserver::new();
        let mut solver = crate::solver::default_solver(&CancelToken::new());
        // Without merging: with it the 128 states are equal but for their conditions and meet
        // at every join, so one state reaches the end (below).
        let opts = engine::Options::default().merge(engine::MergeMode::Off);
        engine::run_observed(&prog, opts, &CancelToken::new(), &mut solver, Some(&mut obs));
        let cov = finish(obs);
        let last = prog.top.last().unwrap().loc;
        let s = render(&cov.at(last.file, last.start).unwrap().tally);
        assert_eq!((s.paths, s.conditions.len(), s.more), (128, SHOWN_CONDITIONS, 128 - SHOWN_CONDITIONS));
        let common = s.common.expect("the kept conditions share b0's side");
        assert!(common == "b0" || common == "(not b0)", "{common}");
        assert!(s.conditions.iter().all(|c| !c.contains("b0")), "{:?}", s.conditions);
        // The first instruction: every path, under no condition.
        let first = render(&cov.at(0, 0).unwrap().tally);
        assert_eq!((first.paths, first.conditions.as_slice(), first.more), (128, &["t".to_string()][..], 0));

        let mut obs = RecordingObserver::new();
        let opts = engine::Options::default().merge(engine::MergeMode::Auto);
        engine::run_observed(&prog, opts, &CancelToken::new(), &mut solver, Some(&mut obs));
        let s = render(&finish(obs).at(last.file, last.start).unwrap().tally);
        assert_eq!((s.paths, s.conditions.as_slice(), s.more), (1, &["t".to_string()][..], 0));
    }
}
