//! The engine's observer hooks (issue 8): path identities, forks, path ends, and the
//! `RecordingObserver` that the language server's hover reads.

use seecer::analysis::coverage::finish;
use seecer::cancel::CancelToken;
use seecer::engine::{self, Observer, Options, PathEnd, PathId, RecordingObserver, Verdict};
use seecer::ipvl::Loc;
use seecer::solver::PathCond;
use seecer::term::{Sort, Term};

const BRANCH: &str = "sym c bool;\nif c goto t;\ny := 2;\ngoto e;\nt:\ny := 1;\ne:\nz := y;\n";

fn offset_of(text: &str, needle: &str) -> u32 {
    text.find(needle).unwrap_or_else(|| panic!("{needle}")) as u32
}

// The recording tests run without state merging: with it, the spans after a join are reached
// once by the merged state, under the disjunction (`c ∨ ¬c` folds to true).
fn record_unmerged(prog: &seecer::ipvl::Program, opts: Options) -> (engine::RunResult, RecordingObserver) {
    let mut rec = RecordingObserver::new();
    let mut solver = seecer::solver::default_solver(&CancelToken::new());
    let opts = opts.merge(engine::MergeMode::Off);
    let r = engine::run_observed(prog, opts, &CancelToken::new(), &mut solver, Some(&mut rec));
    (r, rec)
}

#[test]
fn recording_observer_counts_paths_and_conditions_per_span() {
    let prog = seecer::ipvl::parse("b.ipvl", BRANCH).unwrap();
    let (r, rec) = record_unmerged(&prog, Options::default());
    assert_eq!((r.verdict, r.paths), (Verdict::Verified, 2));
    let c = Term::var("c", Sort::Bool);
    // Inside `then`: one path, under `c`.
    let cov = finish(rec);
    let info = cov.at(0, offset_of(BRANCH, "y := 1")).expect("the then-branch was reached");
    assert_eq!(info.tally.paths, 1);
    assert_eq!(info.conditions(), vec![c.clone()]);
    // Inside `else`: one path, under `not c`.
    let info = cov.at(0, offset_of(BRANCH, "y := 2")).unwrap();
    assert_eq!((info.tally.paths, info.conditions()), (1, vec![Term::not(&c)]));
    // Before the branch: both paths, with the same (trivial) condition once.
    let info = cov.at(0, offset_of(BRANCH, "if c")).unwrap();
    assert_eq!((info.tally.paths, info.conditions()), (2, vec![Term::bool(true)]));
    // After the join: both paths, with their two conditions.
    let info = cov.at(0, offset_of(BRANCH, "z := y")).unwrap();
    assert_eq!(info.tally.paths, 2);
    let mut got: Vec<u64> = info.conditions().iter().map(Term::id).collect();
    let mut want = vec![c.id(), Term::not(&c).id()];
    got.sort();
    want.sort();
    assert_eq!(got, want);
    // A position no instruction covers.
    assert!(cov.at(0, BRANCH.len() as u32 + 10).is_none());
}

/// Logs every event, to check the protocol.
#[derive(Default)]
struct Log {
    instrs: Vec<(PathId, u32)>,
    forks: Vec<(PathId, PathId)>,
    ends: Vec<(PathId, PathEnd)>,
}

impl Observer for Log {
    fn on_instr(&mut self, path: PathId, loc: &Loc, _pc: &PathCond) {
        self.instrs.push((path, loc.line));
    }
    fn on_fork(&mut self, parent: PathId, child: PathId) {
        self.forks.push((parent, child));
    }
    fn on_path_end(&mut self, path: PathId, end: PathEnd) {
        self.ends.push((path, end));
    }
}

#[test]
fn events_give_forks_fresh_ids_and_end_every_path_once() {
    let text =
        "sym a int;\nc := a > 0;\nif c goto t;\nd := a < -5;\nassume d;\ngoto e;\nt:\nok := a > 1;\nassert ok;\ne:\n";
    let prog = seecer::ipvl::parse("e.ipvl", text).unwrap();
    let mut log = Log::default();
    let mut solver = seecer::solver::default_solver(&CancelToken::new());
    // Without state merging (below: with it), each half runs to the end.
    let opts = || Options::default().merge(engine::MergeMode::Off);
    let r = engine::run_observed(&prog, opts(), &CancelToken::new(), &mut solver, Some(&mut log));
    assert_eq!(r.verdict, Verdict::Violated);
    assert_eq!(log.forks, vec![(0, 1)]);
    // Every path id that ran ends exactly once.
    let mut ended: Vec<PathId> = log.ends.iter().map(|e| e.0).collect();
    ended.sort();
    assert_eq!(ended, vec![0, 1]);
    assert!(log.ends.iter().all(|e| e.1 == PathEnd::Finished), "{:?}", log.ends);
    // The instructions before the fork belong to path 0; each half runs its own side.
    assert_eq!(&log.instrs[..3], &[(0, 1), (0, 2), (0, 3)]);
    assert!(log.instrs.iter().filter(|i| i.1 == 4).count() == 1);
    assert!(log.instrs.iter().filter(|i| i.1 == 8).count() == 1);
    // One event per instruction executed; each of the two states also counts a step past the
    // last instruction (where it ends), which has no instruction to report.
    assert_eq!(log.instrs.len() as u64, r.stats.instructions - 2);

    // Merged at the join (`e:`, where both sides' own variables are dead): the merged-away
    // half ends as `Merged`, the other goes on for both; every id still ends once.
    let mut log = Log::default();
    let opts = Options::default().merge(engine::MergeMode::Always);
    let r = engine::run_observed(&prog, opts, &CancelToken::new(), &mut solver, Some(&mut log));
    assert_eq!(r.verdict, Verdict::Violated);
    // The failing assertion's half, the merged state and the path merged into it: as without.
    assert_eq!((r.stats.merges, r.paths), (1, 3));
    let mut ended: Vec<PathId> = log.ends.iter().map(|e| e.0).collect();
    ended.sort();
    assert_eq!(ended, vec![0, 1]);
    let kinds: Vec<PathEnd> = log.ends.iter().map(|e| e.1).collect();
    assert!(kinds.contains(&PathEnd::Merged) && kinds.contains(&PathEnd::Finished), "{:?}", log.ends);

    // Pruned paths and violations end as such.
    let prog =
        seecer::ipvl::parse("p.ipvl", "sym b bool;\nif b goto t;\nassume false;\nt:\nerror(\"boom\");\n").unwrap();
    let mut log = Log::default();
    let mut solver = seecer::solver::default_solver(&CancelToken::new());
    engine::run_observed(
        &prog,
        Options::default().merge(engine::MergeMode::Off),
        &CancelToken::new(),
        &mut solver,
        Some(&mut log),
    );
    let mut ends = log.ends.clone();
    ends.sort_by_key(|e| e.0);
    let kinds: Vec<PathEnd> = ends.iter().map(|e| e.1).collect();
    assert!(kinds.contains(&PathEnd::Pruned) && kinds.contains(&PathEnd::Violated), "{ends:?}");
}

/// On a plan, spans are the Lisp forms: the form inside `then` is reached on one path, under
/// the branch's condition, in Lisp syntax over the sym's name.
#[test]
fn recording_observer_on_a_plan() {
    use seecer::compile::{Compiler, FileSet, Options as CompileOptions};
    let text = "(defparameter *c* (sym-bool 'c))\n(defparameter *y* 0)\n(if *c* (setq *y* 1) (setq *y* 2))\n(assert (> *y* 0))\n";
    let mut fs = FileSet::new();
    fs.insert("plan.lisp", text);
    let out = Compiler::new().compile(&fs, "plan.lisp", &CompileOptions { root: None, set: vec![] });
    let prog = out.program.expect("compiles");
    let (r, rec) = record_unmerged(&prog, Options::default());
    assert_eq!(r.verdict, Verdict::Verified);
    let file = prog.files.iter().position(|f| f == "plan.lisp").unwrap() as u32;
    let cov = finish(rec);
    let info = cov.at(file, offset_of(text, "(setq *y* 1)") + 1).unwrap();
    let span = (info.start, info.end);
    assert!(span.0 >= offset_of(text, "(setq *y* 1)") && span.1 <= offset_of(text, " (setq *y* 2)"), "{span:?}");
    assert_eq!(info.tally.paths, 1);
    let conds: Vec<String> = info.conditions().iter().map(|c| c.to_lisp(100)).collect();
    assert_eq!(conds, vec!["c"]);
    let info = cov.at(file, offset_of(text, "(setq *y* 2)") + 1).unwrap();
    let conds: Vec<String> = info.conditions().iter().map(|c| c.to_lisp(100)).collect();
    assert_eq!((info.tally.paths, conds), (1, vec!["(not c)".to_string()]));
    let info = cov.at(file, offset_of(text, "(assert") + 1).unwrap();
    assert_eq!(info.tally.paths, 2);
}

/// Memory is bounded: a span reached under more than `MAX_CONDITIONS` distinct conditions
/// keeps that many and counts every path.
#[test]
fn recording_observer_keeps_a_bounded_number_of_conditions() {
    use seecer::engine::observer::MAX_CONDITIONS;
    // 7 independent Boolean syms, then one instruction every path reaches: 128 paths, each
    // under a distinct condition.
    let mut text = String::new();
    for i in 0..7 {
        text.push_str(&format!("sym b{i} bool;\nif b{i} goto l{i};\nl{i}:\n"));
    }
    text.push_str("x := 1;\n");
    let prog = seecer::ipvl::parse("m.ipvl", &text).unwrap();
    let (r, rec) = record_unmerged(&prog, Options::default());
    assert_eq!(r.verdict, Verdict::Verified);
    let last = prog.top.last().unwrap().loc;
    let cov = finish(rec);
    let info = cov.at(last.file, last.start).unwrap();
    assert_eq!(info.tally.paths, 128);
    assert_eq!(info.conditions().len(), MAX_CONDITIONS);
}

/// The observer skips an instruction in the span of the same path's previous one: with paths
/// interleaved (breadth first) every span still counts every path that reached it, with the
/// same conditions as depth first.
#[test]
fn recording_observer_is_independent_of_the_search_order() {
    use seecer::engine::Strategy;
    let mut text = String::new();
    for i in 0..4 {
        text.push_str(&format!("sym b{i} bool;\nx := 0;\nif b{i} goto l{i};\nx := 1;\nl{i}:\ny := x;\n"));
    }
    let prog = seecer::ipvl::parse("o.ipvl", &text).unwrap();
    let record = |s: Strategy| {
        let (r, rec) = record_unmerged(&prog, Options::default().strategy(s));
        assert_eq!(r.paths, 16);
        let mut v: Vec<_> = finish(rec)
            .spans
            .iter()
            .map(|i| {
                let mut c: Vec<String> = i.conditions().iter().map(|c| c.to_lisp(1000)).collect();
                c.sort();
                ((i.file, i.start, i.end), i.tally.paths, c)
            })
            .collect();
        v.sort();
        v
    };
    let dfs = record(Strategy::Dfs);
    assert_eq!(dfs, record(Strategy::Bfs));
    // The last instruction is reached by all 16 paths under 16 distinct conditions.
    assert!(dfs.iter().any(|(_, n, c)| *n == 16 && c.len() == 16), "{dfs:?}");
}
