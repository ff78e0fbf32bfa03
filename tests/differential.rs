//! Differential test of the symbolic engine against the concrete reference interpreter on
//! random programs: for every program, the verdict, the set of violated (kind, line) pairs and
//! every counterexample (replayed concretely) must agree with running all inputs.

mod common;

use common::gen::{program, Rng};
use common::reference::{run as concrete, CVal, Outcome};
use num::BigInt;
use seecer::cancel::CancelToken;
use seecer::engine::fast::FastPaths;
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

fn check_one(seed: u64, strategy: Strategy, modes: Modes, cov: &mut Coverage) {
    let Modes { fast, merge, jobs } = modes;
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

    let opts = Options { max_steps: STEPS, strategy, fast, merge, ..Options::default() }.jobs(jobs);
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
    run_range_with(from, to, strategy, Modes::default())
}

/// What a run may switch besides the strategy: each setting must give the reference's outcomes.
#[derive(Clone, Copy)]
struct Modes {
    fast: FastPaths,
    merge: MergeMode,
    jobs: usize,
}

impl Default for Modes {
    fn default() -> Self {
        Modes { fast: FastPaths::default(), merge: seecer::engine::default_merge(), jobs: 1 }
    }
}

fn run_range_with(from: u64, to: u64, strategy: Strategy, modes: Modes) {
    // The engine walks deep terms recursively; give it room as the CLI does.
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || {
            let mut cov = Coverage::default();
            for seed in from..to {
                check_one(seed, strategy, modes, &mut cov);
            }
            let n = to - from;
            eprintln!(
                "{n} programs: {} violated, {} forked, {} Z3 checks, kinds {:?}",
                cov.violated, cov.forked, cov.checks, cov.kinds
            );
            assert!(cov.violated * 5 >= n, "too few programs with violations");
            assert!(cov.forked * 3 >= n, "too few programs that fork");
            if modes.merge == MergeMode::Always {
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
    run_range_with(0, PROGRAMS, Strategy::Dfs, Modes { merge: MergeMode::Always, ..Modes::default() });
}

#[test]
fn random_programs_agree_with_reference_merge_off() {
    run_range_with(0, PROGRAMS, Strategy::Dfs, Modes { merge: MergeMode::Off, ..Modes::default() });
}

#[test]
fn random_programs_agree_with_reference_merge_always_bfs_and_two_workers() {
    run_range_with(20_000, 20_100, Strategy::Bfs, Modes { merge: MergeMode::Always, ..Modes::default() });
    run_range_with(0, 200, Strategy::Dfs, Modes { merge: MergeMode::Always, jobs: 2, ..Modes::default() });
}

#[test]
fn random_programs_agree_with_reference_bfs() {
    run_range(10_000, 10_100, Strategy::Bfs);
}

/// The interpreter's fast paths (concrete values without terms, built-ins and constants
/// resolved at the start, the program optimised by `ipvl::opt`, also with spans folded or
/// bound globals as copy sources, getters inlined, type checks of numeric names dropped, frames
/// reused, hot built-ins) each alone, and none: the same violations as the reference. (The other
/// tests run with all of them on.)
#[test]
fn random_programs_agree_with_reference_fast_paths_off() {
    for (k, fast) in [
        "none",
        "resolved",
        "concrete",
        "optimize",
        "optimize,spans",
        "frames",
        "optimize,globals",
        "optimize,spans,globals",
        "builtins",
        "optimize,spans,globals,inline",
        "optimize,globals,numbers",
        "optimize,spans,globals,inline,numbers",
    ]
    .iter()
    .enumerate()
    {
        // The `numbers` configurations rerun earlier ranges: 21 000.. has 33 programs in 100
        // that fork, under the coverage check's third.
        let from = match *fast {
            "optimize,globals,numbers" => 20_800,
            "optimize,spans,globals,inline,numbers" => 20_900,
            _ => 20_000 + 100 * k as u64,
        };
        run_range_with(
            from,
            from + 100,
            Strategy::Dfs,
            Modes { fast: FastPaths::parse(fast).unwrap(), ..Modes::default() },
        );
    }
}
