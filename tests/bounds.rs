//! Engine bounds (issue 7): a runaway recursion, an exploding breadth-first frontier and a
//! growing process end with verdict `unknown` and the bound named, quickly and in bounded
//! memory; and vacuity: a plan whose every path is pruned by `assume` says so.

use seecer::cancel::CancelToken;
use seecer::engine::{self, Incomplete, Options, Strategy, Verdict};
use serde_json::Value;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn write_temp(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("seecer-bounds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// Runs seecer with `--json`, sampling the child's peak resident memory (`VmHWM`) while it
/// runs. Returns the JSON, the exit code, the wall time and the peak in MiB (0 if unknown).
fn run_measured(args: &[&str]) -> (Value, Option<i32>, Duration, u64) {
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(args)
        .arg("--json")
        .stdout(Stdio::piped())
        .spawn()
        .expect("runs seecer");
    let status_file = format!("/proc/{}/status", child.id());
    let mut peak_kib = 0u64;
    let status = loop {
        if let Ok(s) = std::fs::read_to_string(&status_file) {
            if let Some(v) = s.lines().find_map(|l| l.strip_prefix("VmHWM:")) {
                peak_kib = peak_kib.max(v.trim().trim_end_matches("kB").trim().parse().unwrap_or(0));
            }
        }
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        assert!(start.elapsed() < Duration::from_secs(120), "seecer {args:?} did not stop");
        std::thread::sleep(Duration::from_millis(10));
    };
    let out = child.wait_with_output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let j: Value = serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("{e}: {text}"));
    (j, status.code(), start.elapsed(), peak_kib / 1024)
}

const DEEP: &str = "(defun f (n) (+ 1 (f (+ n 1))))\n(f 0)\n";

#[test]
fn deep_recursion_ends_at_max_depth_quickly() {
    let f = write_temp("deep.lisp", DEEP);
    // The default bound, with steps enough for the recursion to reach it.
    let (j, code, time, peak) = run_measured(&["verify", &f, "--max-steps", "100000000"]);
    assert_eq!(code, Some(2));
    assert_eq!(j["verdict"], "unknown");
    assert_eq!(j["reason"], "max-depth: a call stack grew deeper than 100000 calls");
    assert!(time < Duration::from_secs(30), "{time:?}");
    assert!(peak < 1024, "peak {peak} MiB");
    let (j, _, _, _) = run_measured(&["verify", &f, "--max-depth", "50"]);
    assert_eq!(j["reason"], "max-depth: a call stack grew deeper than 50 calls");
}

#[test]
fn growing_memory_ends_at_max_memory() {
    let f = write_temp("deep-mem.lisp", DEEP);
    let (j, code, time, peak) =
        run_measured(&["verify", &f, "--max-steps", "1000000000", "--max-depth", "1000000000", "--max-memory", "200"]);
    assert_eq!(code, Some(2));
    assert_eq!(j["verdict"], "unknown");
    assert_eq!(j["reason"], "max-memory: the process used more than 200 MiB");
    assert!(time < Duration::from_secs(60), "{time:?}");
    // Polled every few thousand instructions: a little over the bound at most.
    assert!(peak == 0 || peak < 400, "peak {peak} MiB");
}

/// Every iteration forks on a fresh symbol: 2^k states after k rounds of breadth-first search.
const EXPLODING: &str = "l:\nsym a int;\nc := a > 0;\nif c goto l;\ngoto l;\n";

#[test]
fn exploding_bfs_frontier_ends_at_max_frontier() {
    let f = write_temp("bfs.ipvl", EXPLODING);
    let (j, code, time, peak) =
        run_measured(&["run", &f, "--strategy", "bfs", "--max-frontier", "3000", "--max-steps", "100000000"]);
    assert_eq!(code, Some(2));
    assert_eq!(j["verdict"], "unknown");
    assert_eq!(j["reason"], "max-frontier: more than 3000 paths were waiting");
    assert!(time < Duration::from_secs(60), "{time:?}");
    assert!(peak == 0 || peak < 512, "peak {peak} MiB");
}

#[test]
fn incomplete_reasons_print_as_before() {
    let cases = [
        (Incomplete::Timeout(2.5), "timeout: the run took longer than 2.5 s"),
        (Incomplete::MaxPaths(7), "max-paths: the bound of 7 paths was reached"),
        (Incomplete::MaxSteps(10), "max-steps: a path ran longer than 10 instructions"),
        (Incomplete::MaxDepth(3), "max-depth: a call stack grew deeper than 3 calls"),
        (Incomplete::MaxMemory(4 << 30), "max-memory: the process used more than 4096 MiB"),
        (Incomplete::MaxFrontier(9), "max-frontier: more than 9 paths were waiting"),
        (Incomplete::Cancelled, "cancelled"),
        (Incomplete::SolverUnknown("incomplete".into()), "solver: Z3 answered unknown (incomplete)"),
    ];
    for (r, text) in cases {
        assert_eq!(r.to_string(), text);
    }
}

fn run_ipvl(text: &str, opts: Options) -> engine::RunResult {
    let prog = seecer::ipvl::parse("t.ipvl", text).unwrap();
    engine::run(&prog, opts, &CancelToken::new())
}

#[test]
fn vacuity_is_exactly_every_path_pruned() {
    let opts = Options::default;
    // Contradictory assumptions: the only path is pruned.
    let r =
        run_ipvl("sym x int;\nc := x > 5;\nassume c;\nd := x < 3;\nassume d;\nok := x > 100;\nassert ok;\n", opts());
    assert_eq!((r.verdict, r.vacuous), (Verdict::Verified, true));
    // Both sides of a branch pruned.
    let both = "sym b bool;\nif b goto t;\nassume false;\ngoto e;\nt:\nnb := not b;\nassume nb;\ne:\n";
    let r = run_ipvl(both, opts());
    assert_eq!((r.verdict, r.vacuous, r.paths), (Verdict::Verified, true, 2));
    // The same under breadth-first search.
    let r = run_ipvl(both, opts().strategy(Strategy::Bfs));
    assert_eq!((r.verdict, r.vacuous), (Verdict::Verified, true));
    // One side pruned, the other reaches the end: not vacuous.
    let r = run_ipvl("sym b bool;\nif b goto t;\nassume false;\nt:\n", opts());
    assert_eq!((r.verdict, r.vacuous, r.paths), (Verdict::Verified, false, 2));
    // The end reached through `return` at top level, and inside a function.
    let r = run_ipvl("sym b bool;\nassume b;\nreturn 1;\n", opts());
    assert_eq!((r.verdict, r.vacuous), (Verdict::Verified, false));
    // No assume at all.
    let r = run_ipvl("x := 1;\n", opts());
    assert_eq!((r.verdict, r.vacuous), (Verdict::Verified, false));
    // A violation on the only unpruned path: violated, not vacuous.
    let r = run_ipvl("sym b bool;\nif b goto t;\nassume false;\nt:\nassert false;\n", opts());
    assert_eq!((r.verdict, r.vacuous), (Verdict::Violated, false));
    // Incomplete exploration knows nothing about the paths it did not see.
    let r = run_ipvl("sym b bool;\nif b goto t;\nassume false;\nt:\nassume false;\n", opts().max_paths(Some(1)));
    assert_eq!((r.verdict, r.vacuous), (Verdict::Unknown, false));
}

#[test]
fn vacuous_plans_say_so_in_text_and_json() {
    let empty = write_temp("vac.lisp", "(defparameter *x* (sym-int 'x 5 1))\n(assert (> *x* 0))\n");
    let out = Command::new(env!("CARGO_BIN_EXE_seecer")).args(["verify", &empty]).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("verdict: verified vacuously: every path was pruned by an assumption"), "{text}");
    let (j, code, _, _) = run_measured(&["verify", &empty]);
    assert_eq!((code, &j["verdict"], &j["vacuous"]), (Some(0), &Value::from("verified"), &Value::Bool(true)));
    let contradictory = write_temp(
        "vac2.lisp",
        "(defparameter *x* (sym-int 'x 0 10))\n(assume (> *x* 5))\n(assume (< *x* 3))\n(assert (> *x* 100))\n",
    );
    let (j, _, _, _) = run_measured(&["verify", &contradictory]);
    assert_eq!(j["vacuous"], true);
    let fine =
        write_temp("fine.lisp", "(defparameter *x* (sym-int 'x 0 10))\n(assume (> *x* 5))\n(assert (> *x* 0))\n");
    let (j, _, _, _) = run_measured(&["verify", &fine]);
    assert_eq!((&j["verdict"], &j["vacuous"]), (&Value::from("verified"), &Value::Bool(false)));
    let out = Command::new(env!("CARGO_BIN_EXE_seecer")).args(["verify", &fine]).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("verdict: verified\n"));
}

/// A `cond` of K tests (hunt8 002): every test's join holds the states of the clauses so far,
/// none of which merge (each holds another result, compared by the assert). Merging compared
/// each pair again at each of the K joins, K³/6 comparisons (29 s at K = 401); now only pairs
/// whose decider keys agree are compared, so the full comparisons stay far below K².
#[test]
fn a_long_cond_compares_few_pairs_when_merging() {
    let k: i64 = 201;
    let clauses: String = (0..k).map(|i| format!("\n    ((= n {}) {})", i - 100, 3 * (i - 100))).collect();
    let plan = write_temp(
        "cond.lisp",
        &format!("(let ((n (sym-int 'n -100 100)))\n  (assert (equal (* n 3) (cond {clauses}))))\n"),
    );
    let (j, code, _, _) = run_measured(&["verify", &plan, "--jobs", "1"]);
    assert_eq!(code, Some(0), "{j}");
    let s = &j["stats"];
    let full = s["merges_declined"].as_u64().unwrap_or(0) - s["merges_skipped"].as_u64().unwrap_or(0);
    assert!(s["merges_declined"].as_u64().unwrap_or(0) > 1_000_000, "{s}");
    assert!(full < 10 * k as u64, "{full} full comparisons for {k} clauses: {s}");
}
