//! `--jobs`: the verdict, the path count and the set of violations (kind, place, message) are
//! the same with one worker and with several, on every plan of `tests/cpl/` and
//! `examples/cpl/`, every IPVL example, the Wumpus plans and the household plans (for plans
//! with `par`, the path count only under `--par matching`: see `concurrent`); counterexamples found by several
//! workers still satisfy their violation's condition. (The SBCL suites also run under
//! `SEECER_JOBS=2`, which replays every counterexample.)

use seecer::cancel::CancelToken;
use seecer::engine::{self, sched::ParMode, Options, RunResult};
use seecer::ipvl::Program;
use std::path::Path;

mod common;

use common::corpus::{self, compile, signature, Signature};

fn run(prog: &Program, jobs: usize, first: bool) -> RunResult {
    run_par(prog, jobs, first, ParMode::All)
}

/// Every worker from the start: with `lazy-jobs` (the default) these short runs would stay on
/// worker 0 (`tests/jobs_lazy.rs` checks that path).
fn eager(o: Options) -> Options {
    let f = engine::fast::FastPaths { lazy_jobs: false, ..o.fast };
    o.fast(f)
}

fn run_merging(prog: &Program, jobs: usize, first: bool, merge: engine::MergeMode) -> RunResult {
    let opts = eager(Options::default().jobs(jobs).first(first).max_steps(2_000_000).merge(merge));
    engine::run(prog, opts, &CancelToken::new())
}

fn run_par(prog: &Program, jobs: usize, first: bool, par: ParMode) -> RunResult {
    // Without merging: its path count is an estimate (`RunResult::paths`); merging is compared
    // separately below.
    let opts = Options::default().jobs(jobs).first(first).max_steps(2_000_000).par(par).merge(engine::MergeMode::Off);
    engine::run(prog, eager(opts), &CancelToken::new())
}

/// Does the program run a `par`, `pursue` or `try-all`? With sleep sets a sleeping task
/// whose step is still running in another worker counts as conflicting (docs/cpl.md), so the
/// number of paths may depend on the workers there; verdict and violations may not.
fn concurrent(prog: &Program) -> bool {
    prog.names.iter().any(|n| &**n == "par_spawn")
}

fn compare(name: &str, prog: &Program, failures: &mut Vec<String>) {
    compare_modes(name, prog, true, failures)
}

/// `merge_always`: false for a plan marked `;; merge-always: skip` (`plan::skips_merge_always`).
fn compare_modes(name: &str, prog: &Program, merge_always: bool, failures: &mut Vec<String>) {
    let one = run(prog, 1, false);
    let par = concurrent(prog);
    let sig = |r: &RunResult| {
        let mut s = signature(r);
        if par {
            s.1 = 0;
        }
        s
    };
    if par {
        // State matching alone shares one fingerprint set: there the paths agree too.
        let (a, b) = (run_par(prog, 1, false, ParMode::Matching), run_par(prog, 2, false, ParMode::Matching));
        if signature(&a) != signature(&b) {
            failures.push(format!(
                "{name}: --par matching: --jobs 1 {:?}\n  --jobs 2 {:?}",
                signature(&a),
                signature(&b)
            ));
        }
    }
    for jobs in [2, 3] {
        let many = run(prog, jobs, false);
        if sig(&one) != sig(&many) {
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
        if merge == engine::MergeMode::Always && !merge_always {
            continue;
        }
        let r = run_merging(prog, jobs, false, merge);
        if merged_values_hidden(without_paths(signature(&one))) != merged_values_hidden(without_paths(signature(&r))) {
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
    for (name, prog) in corpus::cpl_plans() {
        let text = std::fs::read_to_string(&name).unwrap_or_default();
        compare_modes(&name, &prog, !common::plan::skips_merge_always(&text), &mut failures);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn ipvl_examples_give_the_same_results_on_any_number_of_workers() {
    let mut failures = Vec::new();
    for (name, prog) in corpus::ipvl_examples() {
        compare(&name, &prog, &mut failures);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn wumpus_plans_give_the_same_results_on_any_number_of_workers() {
    let mut failures = Vec::new();
    for (name, prog) in corpus::wumpus_cells() {
        compare(&name, &prog, &mut failures);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Sym names Z3 could not take (empty, a NUL byte) once panicked inside the z3 crate, and with
/// two workers the other worker then waited for ever on the states the first held. Z3 now gets
/// numbered constants; each run must end with the same answer whatever the number of workers.
#[test]
fn sym_names_z3_cannot_take_are_solved_with_any_number_of_workers() {
    for name in ["(quote ||)", "\"a\u{0}b\"", "\"a b = 1, c\""] {
        let text = format!("(let ((x (sym-int {name}))) (assert (/= (* x x) 4)))\n");
        let prog = common::plan::compile_text("z3names", &text).expect("compiles");
        for jobs in [1, 2] {
            let r = run(&prog, jobs, false);
            assert_eq!(r.verdict.as_str(), "violated", "{name} with {jobs} jobs: {:?}", r.reason);
            let v = &r.violations[0];
            let x = v.counterexample.first().map(|(_, c)| c.to_string());
            assert!(matches!(x.as_deref(), Some("2") | Some("-2")), "{name}: {:?}", v.counterexample);
        }
    }
}

#[test]
fn household_plans_give_the_same_results_on_any_number_of_workers() {
    let mut failures = Vec::new();
    for plan in ["set-table", "set-table-faulty"] {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("examples/household/{plan}.lisp"));
        let sets = ["objects=2", "retries=1", "max-failures=1"].map(String::from);
        let Some(prog) = compile(&p, &sets) else { panic!("{plan} compiles") };
        assert!(concurrent(&prog), "{plan} uses par");
        compare(plan, &prog, &mut failures);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A violation's message may show a value, and a merged state's value is its `ite` (`got (if
/// (= n 0) -1 1114112)` where the unmerged path says `got -1`): with a message of that kind in
/// the set, messages are compared up to the value (as `tests/chars.rs` does).
fn merged_values_hidden<T: std::fmt::Debug>(sig: T) -> String {
    let text = format!("{sig:?}");
    if !text.contains("(if ") {
        return text;
    }
    let mut out = String::new();
    for part in text.split(", got ") {
        if out.is_empty() {
            out.push_str(part);
        } else {
            // Drop the value: up to the end of the quoted message.
            out.push_str(", got …");
            if let Some(i) = part.find("\")") {
                out.push_str(&part[i..]);
            }
        }
    }
    out
}
