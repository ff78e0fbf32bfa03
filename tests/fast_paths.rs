//! The interpreter's fast paths (`--fast-paths`) and the solver's finite-domain path (the
//! `lia` layer) change what a path costs, never what a run finds: on every plan of
//! `tests/cpl/` and `examples/cpl/` (each checked against SBCL by `cpl_sbcl.rs` with the
//! defaults, all on), every IPVL example and the Wumpus plans, each one off and all off give
//! the same verdict, path count and violations (kind, place, message) as all on, and every
//! counterexample satisfies its violation's condition. (`differential.rs` also runs random
//! programs with the fast paths off against the reference interpreter; the SBCL suite runs
//! with them off under `SEECER_FAST_PATHS=none SEECER_SOLVER_LAYERS=all,-lia`.)

use seecer::cancel::CancelToken;
use seecer::engine::fast::FastPaths;
use seecer::engine::{self, Options, RunResult};
use seecer::ipvl::Program;
use seecer::solver::Layers;

mod common;

use common::corpus::{self, signature};

fn run(prog: &Program, fast: FastPaths, layers: Layers) -> RunResult {
    let opts = Options::default().jobs(1).max_steps(2_000_000).fast(fast).solver_layers(layers);
    engine::run(prog, opts, &CancelToken::new())
}

fn configurations() -> Vec<(&'static str, FastPaths, Layers)> {
    let no_lia = Layers { lia: false, ..Layers::all() };
    vec![
        ("-concrete", FastPaths::parse("all,-concrete").unwrap(), Layers::all()),
        ("-resolved", FastPaths::parse("all,-resolved").unwrap(), Layers::all()),
        ("-optimize", FastPaths::parse("all,-optimize").unwrap(), Layers::all()),
        ("-frames", FastPaths::parse("all,-frames").unwrap(), Layers::all()),
        ("-spans", FastPaths::parse("all,-spans").unwrap(), Layers::all()),
        ("-globals", FastPaths::parse("all,-globals").unwrap(), Layers::all()),
        ("-builtins", FastPaths::parse("all,-builtins").unwrap(), Layers::all()),
        ("-inline", FastPaths::parse("all,-inline").unwrap(), Layers::all()),
        ("-numbers", FastPaths::parse("all,-numbers").unwrap(), Layers::all()),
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

#[test]
fn cpl_plans_give_the_same_results_with_each_fast_path_off() {
    let mut failures = Vec::new();
    for (name, prog) in corpus::cpl_plans() {
        compare(&name, &prog, &mut failures);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn ipvl_examples_give_the_same_results_with_each_fast_path_off() {
    let mut failures = Vec::new();
    for (name, prog) in corpus::ipvl_examples() {
        compare(&name, &prog, &mut failures);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn wumpus_plans_give_the_same_results_with_each_fast_path_off() {
    let mut failures = Vec::new();
    for (name, prog) in corpus::wumpus_cells() {
        compare(&name, &prog, &mut failures);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
