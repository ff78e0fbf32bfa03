//! `--jobs`: the verdict, the path count and the set of violations (kind, place, message) are
//! the same with one worker and with several, on every plan of `tests/cpl/` and
//! `examples/cpl/`, every IPVL example, and the Wumpus plans; counterexamples found by several
//! workers still satisfy their violation's condition. (The SBCL suites also run under
//! `SEECER_JOBS=2`, which replays every counterexample.)

use seecer::cancel::CancelToken;
use seecer::compile::{Compiler, Options as CompileOptions};
use seecer::engine::{self, Options, RunResult};
use seecer::ipvl::Program;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

mod common;

use common::plan::sets_of;

fn compile(path: &Path, sets: &[String]) -> Option<Program> {
    let set = sets.iter().filter_map(|s| seecer::compile::parse_set(s).ok()).collect();
    let opts = CompileOptions { root: None, set };
    let p = path.to_string_lossy();
    seecer::loader::compile(&mut Compiler::new(), &seecer::loader::DiskSource, &p, &opts).program
}

fn run(prog: &Program, jobs: usize, first: bool) -> RunResult {
    run_merging(prog, jobs, first, engine::MergeMode::Off)
}

fn run_merging(prog: &Program, jobs: usize, first: bool, merge: engine::MergeMode) -> RunResult {
    let opts = Options::default().jobs(jobs).first(first).max_steps(2_000_000).merge(merge);
    engine::run(prog, opts, &CancelToken::new())
}

/// Verdict, paths, violations (kind, line, column, message), incomplete.
type Signature = (String, u64, BTreeSet<(String, u32, u32, String)>, bool);

fn signature(r: &RunResult) -> Signature {
    let v = r.violations.iter().map(|v| (v.kind.as_str().to_string(), v.loc.line, v.loc.col, v.message.clone()));
    (r.verdict.as_str().to_string(), r.paths, v.collect(), r.reason.is_some())
}

fn lisp_files(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "lisp"))
        .collect();
    v.sort();
    v
}

fn compare(name: &str, prog: &Program, failures: &mut Vec<String>) {
    let one = run(prog, 1, false);
    for jobs in [2, 3] {
        let many = run(prog, jobs, false);
        if signature(&one) != signature(&many) {
            failures.push(format!("{name}: --jobs 1 {:?}\n  --jobs {jobs} {:?}", signature(&one), signature(&many)));
        }
        for v in &many.violations {
            let m = seecer::term::Model {
                values: v.counterexample.iter().map(|(k, c)| (std::sync::Arc::from(k.as_str()), c.clone())).collect(),
            };
            if seecer::term::eval_bool(&v.condition, &m) != Some(true) {
                failures.push(format!("{name}: --jobs {jobs}: counterexample of `{}` misses its condition", v.message));
            }
        }
    }
    // State merging, on one worker and on two: the verdict and the violations of `off` (the
    // path count is an estimate with merging, see `RunResult::paths`).
    let without_paths = |s: Signature| (s.0, s.2, s.3);
    for (jobs, merge) in [(1, engine::MergeMode::Always), (1, engine::MergeMode::Auto), (2, engine::MergeMode::Always)]
    {
        let r = run_merging(prog, jobs, false, merge);
        if without_paths(signature(&one)) != without_paths(signature(&r)) {
            failures.push(format!(
                "{name}: --merge off {:?}\n  --merge {} --jobs {jobs} {:?}",
                signature(&one),
                merge.as_str(),
                signature(&r)
            ));
        }
        for v in &r.violations {
            let m = seecer::term::Model {
                values: v.counterexample.iter().map(|(k, c)| (std::sync::Arc::from(k.as_str()), c.clone())).collect(),
            };
            if seecer::term::eval_bool(&v.condition, &m) != Some(true) {
                failures.push(format!(
                    "{name}: --merge {}: counterexample of `{}` misses its condition",
                    merge.as_str(),
                    v.message
                ));
            }
        }
    }
    // `--first` with several workers still finds a violation exactly when there is one.
    let first = run(prog, 2, true);
    if (first.verdict == engine::Verdict::Violated) != (one.verdict == engine::Verdict::Violated) {
        failures.push(format!("{name}: --first --jobs 2 says {:?}, --jobs 1 {:?}", first.verdict, one.verdict));
    }
}

#[test]
fn cpl_plans_give_the_same_results_on_any_number_of_workers() {
    let mut failures = Vec::new();
    let mut n = 0;
    for p in lisp_files("tests/cpl").into_iter().chain(lisp_files("examples/cpl")) {
        let text = std::fs::read_to_string(&p).unwrap();
        let Some(prog) = compile(&p, &sets_of(&text)) else { continue };
        compare(&p.display().to_string(), &prog, &mut failures);
        n += 1;
    }
    assert!(n >= 60, "only {n} plans compiled");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn ipvl_examples_give_the_same_results_on_any_number_of_workers() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/ipvl");
    let mut failures = Vec::new();
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|e| e != "ipvl") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        let Ok(prog) = seecer::ipvl::parse(&p.to_string_lossy(), &text) else { continue };
        compare(&p.display().to_string(), &prog, &mut failures);
        n += 1;
    }
    assert!(n >= 3, "only {n} IPVL examples");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn wumpus_plans_give_the_same_results_on_any_number_of_workers() {
    let mut failures = Vec::new();
    for plan in ["slalom", "column-wise", "slalom-faulty", "column-wise-faulty"] {
        for (size, pits) in [(3, 1), (4, 1), (4, 5)] {
            let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("examples/wumpus/{plan}.lisp"));
            let sets = vec![format!("world-size={size}"), format!("pit-count={pits}")];
            let prog = compile(&p, &sets).expect("the Wumpus plans compile");
            compare(&format!("{plan} {size}×{size} {pits} pits"), &prog, &mut failures);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
