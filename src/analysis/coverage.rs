//! The hover's "reached on N explored paths, under: …": the engine's [`RecordingObserver`]
//! records, per source span, how many paths reach it and the distinct path conditions they
//! had there (at most [`observer::MAX_CONDITIONS`] per span, every path counted); this
//! prints them in Lisp syntax for the hover, once, when the run ends.

use super::adapter::{Coverage, SpanCoverage, MAX_CONDITIONS};
use crate::engine::observer::{self, RecordingObserver, Span, Tally};
use crate::term::Term;
use rustc_hash::FxHashSet;

/// Characters of one printed condition.
const CONDITION_CHARS: usize = 400;

/// The coverage of every path of a finished run, ended or still waiting when it stopped.
pub fn finish(obs: RecordingObserver) -> Coverage {
    let mut spans: Vec<SpanCoverage> = obs.into_tallies().into_iter().map(|(s, t)| render(s, &t)).collect();
    spans.sort_by_key(|s| (s.file, s.start, s.end));
    Coverage { spans }
}

fn conj(cs: &[&Term]) -> Term {
    cs.iter().fold(Term::bool(true), |acc, c| Term::and(&acc, c))
}

/// Per span, the constraints common to its kept conditions are printed once (`common`), and
/// the first [`MAX_CONDITIONS`] conditions without them (`more` counts the paths under the
/// others).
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

const _: () = assert!(MAX_CONDITIONS <= observer::MAX_CONDITIONS);
