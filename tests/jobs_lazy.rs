//! `lazy-jobs` and `lazy-z3` (session 8, issue 11): with `--jobs N` the other workers start
//! only in a run that lasts, and a worker's Z3 context is made only when a query reaches Z3.
//! Oracles: the same run with every worker from the start and with one worker (verdict, paths,
//! violations), and plain Z3 for the lazy solver's answers.

use seecer::cancel::CancelToken;
use seecer::engine::{self, fast::FastPaths, Options, RunResult, Verdict};
use seecer::solver::{LazyZ3, PathCond, SatResult, Solver, Z3Solver};
use seecer::term::{Sort, Term};

fn run(text: &str, jobs: usize, lazy: bool, first: bool) -> RunResult {
    let prog = seecer::ipvl::parse("t.ipvl", text).unwrap_or_else(|d| panic!("{}", d[0]));
    let fast = FastPaths { lazy_jobs: lazy, ..FastPaths::all() };
    let opts = Options::default().jobs(jobs).first(first).fast(fast).merge(engine::MergeMode::Off);
    engine::run(&prog, opts, &CancelToken::new())
}

/// What must not depend on the workers: verdict, paths, violations by place and message.
fn signature(r: &RunResult) -> (Verdict, u64, Vec<String>) {
    let mut v: Vec<String> = r.violations.iter().map(|v| format!("{:?} {}", v.loc, v.message)).collect();
    v.sort();
    (r.verdict, r.paths, v)
}

/// `n` symbolic Booleans, each branched on (2^n paths), then a loop of `count` rounds on
/// every path, and one path (all true) violating the assertion.
fn forking(n: usize, count: u32) -> String {
    let mut t = String::new();
    for i in 0..n {
        t += &format!("sym b{i} bool;\nif b{i} goto l{i};\nl{i}:\n");
    }
    t += &format!("i := 0;\nloop:\ni := i + 1;\nk := i < {count};\nif k goto loop;\nx := true;\n");
    for i in 0..n {
        t += &format!("x := x and b{i};\n");
    }
    t + "ok := not x;\nassert ok;\n"
}

#[test]
fn a_one_path_program_never_starts_the_second_worker() {
    let text = "i := 0;\nloop:\ni := i + 1;\nc := i < 100;\nif c goto loop;\nok := i = 100;\nassert ok;\n";
    let lazy = run(text, 2, true, false);
    assert_eq!((lazy.verdict, lazy.paths, lazy.stats.workers), (Verdict::Verified, 1, 1));
    let eager = run(text, 2, false, false);
    assert_eq!((eager.verdict, eager.paths, eager.stats.workers), (Verdict::Verified, 1, 2));
    assert_eq!(run(text, 1, true, false).stats.workers, 1);
}

#[test]
fn a_short_forking_run_stays_on_one_worker_and_finds_the_same() {
    // 16 paths, a few hundred instructions: a state waits for the helper at every fork.
    let text = &forking(4, 2);
    let lazy = run(text, 2, true, false);
    assert_eq!(lazy.paths, 16);
    assert_eq!(lazy.stats.workers, 1);
    assert_eq!(signature(&lazy), signature(&run(text, 1, true, false)));
    assert_eq!(signature(&lazy), signature(&run(text, 2, false, false)));
    assert_eq!(lazy.verdict, Verdict::Violated);
}

#[test]
fn a_long_run_starts_every_worker_and_finds_the_same() {
    // 256 paths of 3 000 rounds: far past what worker 0 runs alone.
    let long = &forking(8, 3000);
    let one = run(long, 1, true, false);
    assert_eq!((one.verdict, one.paths), (Verdict::Violated, 256));
    for jobs in [2, 3] {
        let lazy = run(long, jobs, true, false);
        assert_eq!(lazy.stats.workers, jobs as u64, "--jobs {jobs}: every worker started");
        assert_eq!(signature(&lazy), signature(&one), "--jobs {jobs}, lazy");
        let eager = run(long, jobs, false, false);
        assert_eq!(signature(&eager), signature(&one), "--jobs {jobs}, eager");
    }
    // `--first` finds the violation either way.
    assert_eq!(run(long, 2, true, true).verdict, Verdict::Violated);
}

#[test]
fn lazy_z3_is_made_only_for_a_query_and_answers_as_z3() {
    let cancel = CancelToken::new();
    let mut lazy = LazyZ3::new(&cancel, true, true);
    assert!(!lazy.is_made());
    assert_eq!(lazy.stats().z3_checks, 0);
    assert!(lazy.take_core().is_none());
    let mut z3 = Z3Solver::with_options(&cancel, true, true);
    let x = Term::var("x", Sort::Int);
    let pc = PathCond::new().and(Term::le(&Term::int(0), &x)).and(Term::le(&x, &Term::int(3)));
    for (q, sat) in [(Term::lt(&Term::int(2), &x), true), (Term::lt(&Term::int(5), &x), false)] {
        let (a, b) = (lazy.check(&pc, &q, None), z3.check(&pc, &q, None));
        assert_eq!(matches!(a, SatResult::Sat(_)), sat);
        assert_eq!(matches!(b, SatResult::Sat(_)), sat);
        assert_eq!(matches!(a, SatResult::Unsat), matches!(b, SatResult::Unsat));
    }
    assert!(lazy.is_made());
    assert_eq!(lazy.stats().z3_checks, z3.stats().z3_checks);
}

/// A path that runs long between forks (each step a Z3 check: `i = k·a` against a constant)
/// never brings worker 0 back to where it looks at the clock: the helper starts by itself once
/// `HELPER_WAIT` has passed with a state waiting, and ends the states worker 0 left behind.
/// (The first lazy start waited for worker 0, so these states waited for good: 0 paths.)
#[test]
fn a_long_path_does_not_keep_the_helper_out() {
    let text = "sym a int;\ni := 0;\nl:\ni := i + a;\nc := i != 12345678;\nif c goto l;\n";
    let prog = seecer::ipvl::parse("t.ipvl", text).unwrap_or_else(|d| panic!("{}", d[0]));
    let opts = Options::default().jobs(2).merge(engine::MergeMode::Off).timeout(Some(3.0));
    let r = engine::run(&prog, opts, &CancelToken::new());
    assert_eq!(r.verdict, Verdict::Unknown);
    assert_eq!(r.stats.workers, 2, "the helper never started");
    assert!(r.paths >= 1, "no waiting state was explored: {}", r.paths);
}
