//! The interpreter's fast paths (`--fast-paths`) and the solver's finite-domain path (the
//! `lia` layer) change what a path costs, never what a run finds: on every plan of
//! `tests/cpl/` and `examples/cpl/` (each checked against SBCL by `cpl_sbcl.rs` with the
//! defaults, all on), every IPVL example and the Wumpus plans, each one off and all off give
//! the same verdict, path count and violations (kind, place, message) as all on, and every
//! counterexample satisfies its violation's condition. (`differential.rs` also runs random
//! programs with the fast paths off against the reference interpreter; the SBCL suite runs
//! with them off under `SEECER_FAST_PATHS=none SEECER_SOLVER_LAYERS=all,-lia`.)

use seecer::cancel::CancelToken;
use seecer::compile::{Compiler, Options as CompileOptions};
use seecer::engine::fast::FastPaths;
use seecer::engine::{self, Options, RunResult};
use seecer::ipvl::Program;
use seecer::solver::Layers;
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

fn run(prog: &Program, fast: FastPaths, layers: Layers) -> RunResult {
    let opts = Options::default().jobs(1).max_steps(2_000_000).fast(fast).solver_layers(layers);
    engine::run(prog, opts, &CancelToken::new())
}

/// Verdict, paths, violations (kind, line, column, message), incomplete.
type Signature = (String, u64, BTreeSet<(String, u32, u32, String)>, bool);

fn signature(r: &RunResult) -> Signature {
    let v = r.violations.iter().map(|v| (v.kind.as_str().to_string(), v.loc.line, v.loc.col, v.message.clone()));
    (r.verdict.as_str().to_string(), r.paths, v.collect(), r.reason.is_some())
}

fn configurations() -> Vec<(&'static str, FastPaths, Layers)> {
    let no_lia = Layers { lia: false, ..Layers::all() };
    vec![
        ("-concrete", FastPaths::parse("all,-concrete").unwrap(), Layers::all()),
        ("-resolved", FastPaths::parse("all,-resolved").unwrap(), Layers::all()),
        ("-lia", FastPaths::all(), no_lia),
        ("none, -lia", FastPaths::none(), no_lia),
    ]
}

fn compare(name: &str, prog: &Program, failures: &mut Vec<String>) {
    let all = run(prog, FastPaths::all(), Layers::all());
    for (label, fast, layers) in configurations() {
        let r = run(prog, fast, layers);
        if signature(&all) != signature(&r) {
            failures.push(format!("{name}: all {:?}\n  {label} {:?}", signature(&all), signature(&r)));
        }
        for v in &r.violations {
            let m = seecer::term::Model {
                values: v.counterexample.iter().map(|(k, c)| (std::sync::Arc::from(k.as_str()), c.clone())).collect(),
            };
            if seecer::term::eval_bool(&v.condition, &m) != Some(true) {
                failures.push(format!("{name}: {label}: counterexample of `{}` misses its condition", v.message));
            }
        }
    }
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

#[test]
fn cpl_plans_give_the_same_results_with_each_fast_path_off() {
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
fn ipvl_examples_give_the_same_results_with_each_fast_path_off() {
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
fn wumpus_plans_give_the_same_results_with_each_fast_path_off() {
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
