//! The hover's coverage does not depend on `optimize` (issue 11): with the `spans` fast path
//! the optimiser removes instructions of another source span than the next one, whose spans
//! the next instruction then stands for (`Program::covers`). Per span, the paths reaching it
//! and the path conditions they had there must be the unoptimised program's, on the Wumpus
//! plans, every CPL plan and IPVL example, and random programs.

use seecer::cancel::CancelToken;
use seecer::engine::fast::FastPaths;
use seecer::engine::{self, Options, RecordingObserver};
use seecer::ipvl::Program;
use std::collections::BTreeMap;

mod common;

use common::corpus;

/// Per span (file, start, end): paths reaching it, and its kept conditions as (the
/// conjunction in Lisp syntax, paths) sorted.
type Coverage = BTreeMap<(u32, u32, u32), (u64, Vec<(String, u64)>)>;

fn coverage(prog: &Program, fast: FastPaths) -> (Coverage, u64) {
    let mut rec = RecordingObserver::new();
    let mut solver = seecer::solver::default_solver(&CancelToken::new());
    let opts =
        Options::default().jobs(1).max_steps(2_000_000).max_paths(Some(3_000)).fast(fast).merge(engine::MergeMode::Off);
    let r = engine::run_observed(prog, opts, &CancelToken::new(), &mut solver, Some(&mut rec));
    let mut out = Coverage::new();
    for (s, t) in rec.into_tallies() {
        // By text: term ids are not stable across runs (a term that died is made again).
        let mut kept: Vec<(String, u64)> = t.kept.iter().map(|(c, n)| (c.conjunction().to_lisp(1 << 20), *n)).collect();
        kept.sort();
        out.insert((s.file, s.start, s.end), (t.paths, kept));
    }
    (out, r.stats.instructions)
}

/// Compares `all` and `all,-spans` with `all,-optimize`; returns the instructions each ran.
fn compare(name: &str, prog: &Program, failures: &mut Vec<String>) -> [u64; 3] {
    let (plain, n_plain) = coverage(prog, FastPaths::parse("all,-optimize").unwrap());
    let mut counts = [n_plain, 0, 0];
    for (k, label) in ["all", "all,-spans"].into_iter().enumerate() {
        let (cov, n) = coverage(prog, FastPaths::parse(label).unwrap());
        counts[k + 1] = n;
        if cov != plain {
            let diff: Vec<String> = plain
                .keys()
                .chain(cov.keys())
                .filter(|s| plain.get(*s) != cov.get(*s))
                .take(5)
                .map(|s| format!("{s:?}: unoptimised {:?}, {label} {:?}", plain.get(s), cov.get(s)))
                .collect();
            failures.push(format!("{name} ({label}): {}", diff.join("; ")));
        }
    }
    counts
}

#[test]
fn wumpus_coverage_is_the_same_with_spans_folded() {
    let mut failures = Vec::new();
    let mut folded = 0;
    for (name, prog) in corpus::wumpus_cells() {
        let [plain, spans, no_spans] = compare(&name, &prog, &mut failures);
        // The test means something only if folding removed instructions here.
        assert!(spans < no_spans && no_spans < plain, "{name}: {plain} → {no_spans} → {spans} instructions");
        folded += usize::from(!seecer::ipvl::opt::optimize(&prog).covers.is_empty());
    }
    assert!(folded > 0);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn corpus_coverage_is_the_same_with_spans_folded() {
    let mut failures = Vec::new();
    for (name, prog) in corpus::cpl_plans().into_iter().chain(corpus::ipvl_examples()) {
        compare(&name, &prog, &mut failures);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn random_programs_coverage_is_the_same_with_spans_folded() {
    let mut failures = Vec::new();
    let mut fewer = 0;
    for seed in 0..300u64 {
        let mut rng = common::gen::Rng::new(0xc0fe_0000 + seed);
        let g = common::gen::program(&mut rng);
        let Ok(prog) = seecer::ipvl::parse("r.ipvl", &g.text) else { continue };
        let [_, spans, no_spans] = compare(&format!("seed {seed}"), &prog, &mut failures);
        fewer += usize::from(spans < no_spans);
    }
    assert!(fewer > 10, "folding spans removed instructions in only {fewer} random programs");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
