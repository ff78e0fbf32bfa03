//! Differential test of the symbolic engine against the concrete reference interpreter on
//! random programs: for every program, the verdict, the set of violated (kind, line) pairs and
//! every counterexample (replayed concretely) must agree with running all inputs.

mod common;

use common::gen::{program, Rng};
use common::reference::{run as concrete, CVal, Outcome};
use num::BigInt;
use seecer::cancel::CancelToken;
use seecer::engine::{self, MergeMode, Options, Strategy, Verdict};
use seecer::term::Const;
use std::collections::{BTreeSet, HashMap};

const PROGRAMS: u64 = 520;
const STEPS: u64 = 100_000;

fn inputs_of(syms: &[(String, i64, i64)], bools: &[String]) -> Vec<HashMap<String, CVal>> {
    let mut all = vec![HashMap::new()];
    for (s, lo, hi) in syms {
        let mut next = Vec::new();
        for m in &all {
            // One value past each bound too, so the assumes are exercised.
            for v in (lo - 1)..=(hi + 1) {
                let mut m2: HashMap<String, CVal> = m.clone();
                m2.insert(s.clone(), CVal::Int(BigInt::from(v)));
                next.push(m2);
            }
        }
        all = next;
    }
    for b in bools {
        let mut next = Vec::new();
        for m in &all {
            for v in [false, true] {
                let mut m2 = m.clone();
                m2.insert(b.clone(), CVal::Bool(v));
                next.push(m2);
            }
        }
        all = next;
    }
    all
}

fn to_cval(c: &Const) -> CVal {
    match c {
        Const::Int(i) => CVal::Int(i.clone()),
        Const::Real(r) => CVal::Real(r.clone()),
        Const::Bool(b) => CVal::Bool(*b),
        Const::Str(s) => CVal::Str(s.to_string()),
    }
}

/// What one program exercised, to make sure the test is not vacuous.
#[derive(Default)]
struct Coverage {
    violated: u64,
    forked: u64,
    kinds: BTreeSet<String>,
    checks: u64,
    merged: u64,
}

fn check_one(seed: u64, strategy: Strategy, merge: MergeMode, jobs: usize, cov: &mut Coverage) {
    let mut rng = Rng::new(seed);
    let g = program(&mut rng);
    let prog = seecer::ipvl::parse("gen.ipvl", &g.text)
        .unwrap_or_else(|d| panic!("seed {seed}: generated program does not parse: {}\n{}", d[0], g.text));

    let mut expected: BTreeSet<(String, u32)> = BTreeSet::new();
    for input in inputs_of(&g.syms, &g.bool_syms) {
        match concrete(&prog, &input, STEPS) {
            Outcome::Violation(k, l) => {
                expected.insert((k, l));
            }
            Outcome::OutOfSteps => panic!("seed {seed}: reference ran out of steps\n{}", g.text),
            _ => {}
        }
    }

    let opts = Options { max_steps: STEPS, strategy, merge, ..Options::default() }.jobs(jobs);
    let r = engine::run(&prog, opts, &CancelToken::new());
    assert!(r.reason.is_none(), "seed {seed}: incomplete run: {:?}\n{}", r.reason, g.text);
    let got: BTreeSet<(String, u32)> = r.violations.iter().map(|v| (v.kind.as_str().to_string(), v.loc.line)).collect();
    assert_eq!(got, expected, "seed {seed}: violated locations differ\n{}", g.text);
    assert_eq!(r.verdict == Verdict::Violated, !expected.is_empty(), "seed {seed}");
    assert_eq!(got.len(), r.violations.len(), "seed {seed}: a location was reported twice");

    cov.violated += u64::from(!r.violations.is_empty());
    cov.forked += u64::from(r.stats.forks > 0);
    cov.merged += u64::from(r.stats.merges > 0);
    cov.checks += r.stats.solver.z3_checks;
    cov.kinds.extend(got.iter().map(|(k, _)| k.clone()));
    for v in &r.violations {
        let input: HashMap<String, CVal> = v.counterexample.iter().map(|(k, c)| (k.clone(), to_cval(c))).collect();
        for (s, _, _) in &g.syms {
            assert!(input.contains_key(s), "seed {seed}: counterexample does not name sym {s}");
        }
        let out = concrete(&prog, &input, STEPS);
        assert_eq!(
            out,
            Outcome::Violation(v.kind.as_str().to_string(), v.loc.line),
            "seed {seed}: counterexample {:?} does not replay\n{}",
            v.counterexample,
            g.text
        );
    }
}

fn run_range(from: u64, to: u64, strategy: Strategy) {
    run_range_with(from, to, strategy, seecer::engine::default_merge(), 1)
}

fn run_range_with(from: u64, to: u64, strategy: Strategy, merge: MergeMode, jobs: usize) {
    // The engine walks deep terms recursively; give it room as the CLI does.
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || {
            let mut cov = Coverage::default();
            for seed in from..to {
                check_one(seed, strategy, merge, jobs, &mut cov);
            }
            let n = to - from;
            eprintln!(
                "{n} programs: {} violated, {} forked, {} Z3 checks, kinds {:?}",
                cov.violated, cov.forked, cov.checks, cov.kinds
            );
            assert!(cov.violated * 5 >= n, "too few programs with violations");
            assert!(cov.forked * 3 >= n, "too few programs that fork");
            if merge == MergeMode::Always {
                eprintln!("{} programs merged states", cov.merged);
                assert!(cov.merged * 10 >= n, "too few programs that merge");
            }
            if n >= 200 {
                for k in ["assert", "division-by-zero", "type-error", "undefined-variable", "unknown-function", "arity"]
                {
                    assert!(cov.kinds.contains(k), "no program exercised {k}");
                }
            }
        })
        .unwrap()
        .join()
        .unwrap();
}

#[test]
fn random_programs_agree_with_reference_dfs_first_half() {
    run_range(0, PROGRAMS / 2, Strategy::Dfs);
}

#[test]
fn random_programs_agree_with_reference_dfs_second_half() {
    run_range(PROGRAMS / 2, PROGRAMS, Strategy::Dfs);
}

// State merging (`--merge`): every mode must agree with the reference on every program (the
// halves above run with the default, auto, unless `SEECER_MERGE` says otherwise).
#[test]
fn random_programs_agree_with_reference_merge_always() {
    run_range_with(0, PROGRAMS, Strategy::Dfs, MergeMode::Always, 1);
}

#[test]
fn random_programs_agree_with_reference_merge_off() {
    run_range_with(0, PROGRAMS, Strategy::Dfs, MergeMode::Off, 1);
}

#[test]
fn random_programs_agree_with_reference_merge_always_bfs_and_two_workers() {
    run_range_with(20_000, 20_100, Strategy::Bfs, MergeMode::Always, 1);
    run_range_with(0, 200, Strategy::Dfs, MergeMode::Always, 2);
}

#[test]
fn random_programs_agree_with_reference_bfs() {
    run_range(10_000, 10_100, Strategy::Bfs);
}
