//! The `seecer` binary end to end: the paper's listings, exit codes, JSON schema, bounds and
//! bad input.

mod common;

use serde_json::Value;
use std::process::{Command, Output};

fn seecer(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_seecer")).args(args).output().expect("runs seecer")
}

fn json_of(out: &Output) -> Value {
    let s = String::from_utf8_lossy(&out.stdout);
    assert_eq!(s.trim().lines().count(), 1, "exactly one JSON line: {s}");
    serde_json::from_str(s.trim()).expect("stdout is JSON")
}

fn write_temp(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("seecer-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn listings_have_their_expected_verdicts() {
    for (n, verdict, code) in
        [(3, "verified", 0), (4, "verified", 0), (5, "verified", 0), (6, "violated", 1), (7, "verified", 0)]
    {
        let f = format!("examples/ipvl/listing{n}.ipvl");
        let out = seecer(&["run", &f, "--json"]);
        assert_eq!(out.status.code(), Some(code), "{f}");
        let j = json_of(&out);
        assert_eq!(j["verdict"], verdict, "{f}");
    }
}

#[test]
fn listing6_counterexample_violates_the_assertion() {
    let out = seecer(&["run", "examples/ipvl/listing6.ipvl", "--json"]);
    let j = json_of(&out);
    let v = &j["violations"][0];
    assert_eq!(v["kind"], "assert");
    assert_eq!(v["line"], 9);
    assert_eq!(v["column"], 1);
    assert_eq!(v["file"], "examples/ipvl/listing6.ipvl");
    let a = v["counterexample"]["a"].as_i64().unwrap();
    let b = v["counterexample"]["b"].as_i64().unwrap();
    assert!(a < 100 && a * b <= 50, "a = {a}, b = {b}");
    assert_eq!(v["stack"][0]["function"], "<top>");
    assert!(j["paths"].as_u64().unwrap() >= 1);
    assert!(j["time_ms"].is_number());
}

#[test]
fn human_output_names_location_kind_and_counterexample() {
    let out = seecer(&["run", "examples/ipvl/listing6.ipvl"]);
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("examples/ipvl/listing6.ipvl:9:1: assert: "), "{s}");
    assert!(s.contains("counterexample: a = "), "{s}");
    assert!(s.contains("verdict: violated"), "{s}");
    assert!(s.contains("paths: "), "{s}");
}

#[test]
fn every_violated_location_is_reported_once_unless_first() {
    let f = write_temp(
        "two.ipvl",
        "sym a int;\nc := a > 0;\nassert c;\nd := a > 5;\nassert d;\ni := 0;\nl:\ni := i + 1;\ne := a != 7;\nassert e;\nk := i < 3;\nif k goto l;\n",
    );
    let j = json_of(&seecer(&["run", &f, "--json"]));
    let lines: Vec<i64> = j["violations"].as_array().unwrap().iter().map(|v| v["line"].as_i64().unwrap()).collect();
    // Line 5 can fail only while line 3 holds (a in 1..=5): still reported. Line 10 once.
    assert_eq!(lines, vec![3, 5, 10]);
    let d = &j["violations"][1]["counterexample"]["a"];
    assert!((1..=5).contains(&d.as_i64().unwrap()));
    let j = json_of(&seecer(&["run", &f, "--json", "--first"]));
    assert_eq!(j["violations"].as_array().unwrap().len(), 1);
}

#[test]
fn generic_violations_have_their_kinds_and_stacks() {
    let f = write_temp(
        "gen.ipvl",
        "defun f(x)\n  y := 10 div x;\n  return y;\nend defun;\nsym a int;\nr := f(a);\nt := true + 1;\n",
    );
    let out = seecer(&["run", &f, "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let j = json_of(&out);
    let v = &j["violations"][0];
    assert_eq!(v["kind"], "division-by-zero");
    assert_eq!(v["line"], 2);
    assert_eq!(v["counterexample"]["a"], 0);
    assert_eq!(v["stack"][0]["function"], "f");
    assert_eq!(v["stack"][1]["function"], "<top>");
    assert_eq!(v["stack"][1]["line"], 6);
    assert_eq!(j["violations"][1]["kind"], "type-error");
    assert_eq!(j["violations"][1]["line"], 7);

    let f = write_temp("kinds.ipvl", "sym k int;\nc := k = 1;\nif c goto a;\nc := k = 2;\nif c goto b;\nx := nope(1);\na:\ny := z + 1;\nb:\ndefun g(p)\nreturn p;\nend defun;\nq := g(1, 2);\n");
    let j = json_of(&seecer(&["run", &f, "--json"]));
    let mut kinds: Vec<String> =
        j["violations"].as_array().unwrap().iter().map(|v| v["kind"].as_str().unwrap().to_string()).collect();
    kinds.sort();
    assert_eq!(kinds, vec!["arity", "undefined-variable", "unknown-function"]);
}

#[test]
fn bounds_give_unknown_with_a_reason() {
    let f = write_temp("endless.ipvl", "i := 0;\nl:\ni := i + 1;\ngoto l;\n");
    let out = seecer(&["run", &f, "--json", "--max-steps", "1000"]);
    assert_eq!(out.status.code(), Some(2));
    let j = json_of(&out);
    assert_eq!(j["verdict"], "unknown");
    assert!(j["reason"].as_str().unwrap().contains("max-steps"));

    let f = write_temp("many.ipvl", "sym a int;\nc := a > 0;\nif c goto x;\nx:\nd := a > 5;\nif d goto y;\ny:\n");
    let j = json_of(&seecer(&["run", &f, "--json", "--max-paths", "1"]));
    assert_eq!(j["verdict"], "unknown");
    assert!(j["reason"].as_str().unwrap().contains("max-paths"));
    let j = json_of(&seecer(&["run", &f, "--json"]));
    assert_eq!(j["verdict"], "verified");
    assert_eq!(j["paths"], 3);

    let f = write_temp("slow.ipvl", "sym a int;\ni := 0;\nl:\ni := i + a;\nc := i != 12345678;\nif c goto l;\n");
    let start = std::time::Instant::now();
    let out = seecer(&["run", &f, "--json", "--timeout", "0.5", "--max-steps", "100000000"]);
    assert!(start.elapsed().as_secs_f64() < 5.0);
    assert_eq!(out.status.code(), Some(2));
    assert!(json_of(&out)["reason"].as_str().unwrap().contains("timeout"));
}

#[test]
fn bad_input_is_one_error_line_and_exit_3() {
    for (text, line, col, what) in [
        ("x := 1 +;\n", 1, 9, "expected an operand"),
        ("x := 1;\ny = 2;\n", 2, 3, "expected `:=`"),
        ("goto nowhere;\n", 1, 6, "undefined label `nowhere`"),
        ("l:\nl:\n", 2, 1, "already defined"),
        ("defun f()\nx := 1;\n", 1, 1, "no `end defun;`"),
        ("x := \"abc\n", 1, 6, "unterminated string"),
        ("x := 1 $ 2;\n", 1, 8, "unexpected character"),
        ("sym a float;\n", 1, 7, "a type"),
        ("end defun;\n", 1, 1, "without a matching"),
    ] {
        let f = write_temp("bad.ipvl", text);
        let out = seecer(&["run", &f]);
        assert_eq!(out.status.code(), Some(3), "{text}");
        let err = String::from_utf8_lossy(&out.stderr);
        let first = err.lines().next().unwrap_or("");
        assert!(first.starts_with(&format!("{f}:{line}:{col}: error: ")), "{text:?}: {err}");
        assert!(first.contains(what), "{text:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    let out = seecer(&["run", "/no/such/file.ipvl"]);
    assert_eq!(out.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&out.stderr).starts_with("/no/such/file.ipvl:1:1: error: "));
    let out = seecer(&["run"]);
    assert_eq!(out.status.code(), Some(3));
    let out = seecer(&["frobnicate"]);
    assert_eq!(out.status.code(), Some(3));
    let out = seecer(&["run", "examples/ipvl/listing3.ipvl", "--timeout", "-1"]);
    assert_eq!(out.status.code(), Some(3));
    // Workers are bounded (each has its own Z3 context): 0 and more than 64 are errors.
    for jobs in ["0", "65", "1000"] {
        let out = seecer(&["run", "examples/ipvl/listing3.ipvl", "--jobs", jobs]);
        assert_eq!(out.status.code(), Some(3), "--jobs {jobs}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("from 1 to 64"), "--jobs {jobs}");
    }
    assert_eq!(seecer(&["run", "examples/ipvl/listing3.ipvl", "--jobs", "64"]).status.code(), Some(0));
}

/// `--json` prints exactly one JSON object on stdout also when nothing runs: a file that
/// cannot be read or does not parse or compile, an invalid setting (`verdict: "error"`, exit 3,
/// with the diagnostics the text mode prints), compiling past `--max-memory` (`unknown`, exit 2).
#[test]
fn json_is_one_object_when_nothing_runs() {
    let ipvl = write_temp("bad-json.ipvl", "x := 1 +;\n");
    let plan = write_temp("bad-json.lisp", "(defun f (x)\n  (+ x 1)\n(assert (f 1))\n");
    let constant = write_temp("const-json.lisp", "(assert (let ((t 1)) t))\n");
    let good = write_temp("good-json.lisp", "(assert (= 1 1))\n");
    let wide = write_temp("wide-json.lisp", &format!("(assert (= (+ {}) 1))\n", vec!["1"; 400_000].join(" ")));
    // (arguments, exit code, verdict, the first diagnostic's message part, line and column)
    type Case<'a> = (Vec<&'a str>, i32, &'a str, Option<(&'a str, u64, u64)>);
    let cases: Vec<Case> = vec![
        (vec!["run", &ipvl], 3, "error", Some(("expected an operand", 1, 9))),
        (vec!["run", "/no/such/file.ipvl"], 3, "error", Some(("cannot read", 1, 1))),
        (vec!["verify", &plan], 3, "error", Some(("unclosed", 1, 1))),
        (vec!["verify", &constant], 3, "error", Some(("constant", 1, 15))),
        (vec!["verify", &good, "--set", "nonsense"], 3, "error", Some(("--set", 1, 1))),
        (vec!["verify", &good, "--timeout", "0"], 3, "error", Some(("--timeout", 1, 1))),
        (vec!["verify", &wide, "--max-memory", "40"], 2, "unknown", None),
    ];
    for (mut args, code, verdict, diag) in cases {
        args.push("--json");
        let out = seecer(&args);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(stdout.trim().lines().count(), 1, "{args:?}: one object: {stdout}");
        let j = json_of(&out);
        assert_eq!(j["verdict"], verdict, "{args:?}: {j}");
        assert_eq!(j["paths"], 0);
        assert_eq!(j["violations"].as_array().map(Vec::len), Some(0));
        match diag {
            Some((what, line, col)) => {
                let d = &j["diagnostics"][0];
                assert_eq!(d["severity"], "error", "{args:?}: {j}");
                assert!(d["message"].as_str().unwrap_or("").contains(what), "{args:?}: {j}");
                assert_eq!((d["line"].as_u64(), d["col"].as_u64()), (Some(line), Some(col)), "{args:?}: {j}");
                // The text on stderr is the same diagnostic.
                let err = String::from_utf8_lossy(&out.stderr);
                assert!(err.contains(d["message"].as_str().unwrap_or("?")), "{args:?}: {err}");
            }
            None => assert!(j["reason"].as_str().unwrap_or("").contains("max-memory"), "{j}"),
        }
    }
}

#[test]
fn no_progress_line_when_piped() {
    let f = write_temp("quick.ipvl", "sym a int;\nc := a > 0;\nassert c;\n");
    let out = seecer(&["run", &f]);
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn progress_line_on_a_terminal_after_a_second() {
    // `script` gives the command a terminal; its output (with the progress line) comes back.
    if Command::new("script").arg("--version").output().is_err() {
        panic!("`script` (util-linux) is needed for this test");
    }
    let f =
        write_temp("slow-progress.ipvl", "sym a int;\ni := 0;\nl:\ni := i + a;\nc := i != 12345678;\nif c goto l;\n");
    let cmd = format!("{} run {f} --timeout 1.6 --max-steps 100000000", env!("CARGO_BIN_EXE_seecer"));
    let out = Command::new("script").args(["-qec", &cmd, "/dev/null"]).output().unwrap();
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("paths done") && s.contains("waiting"), "{s}");
    assert!(s.contains("verdict: unknown"), "{s}");
}

#[test]
fn strategy_bfs_gives_the_same_verdicts() {
    for (n, code) in [(3, 0), (6, 1), (7, 0)] {
        let f = format!("examples/ipvl/listing{n}.ipvl");
        let out = seecer(&["run", &f, "--json", "--strategy", "bfs"]);
        assert_eq!(out.status.code(), Some(code), "{f}");
    }
    assert_eq!(seecer(&["run", "examples/ipvl/listing3.ipvl", "--strategy", "astar"]).status.code(), Some(3));
}

/// The lines of README.md's table rows that start with `` | `NAME` | ``: the names listed.
fn readme_table_names() -> Vec<String> {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    readme
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split_once("` |").map(|(n, _)| n.to_string()))
        .collect()
}

#[test]
fn readme_lists_every_violation_kind_and_incomplete_reason() {
    use seecer::engine::{Incomplete, ViolationKind};
    let listed = readme_table_names();
    for k in ViolationKind::ALL {
        assert!(listed.iter().any(|n| n == k.as_str()), "README.md's kind table lacks `{}`", k.as_str());
    }
    let reasons = [
        Incomplete::Timeout(1.0),
        Incomplete::MaxPaths(1),
        Incomplete::MaxSteps(1),
        Incomplete::MaxDepth(1),
        Incomplete::MaxMemory(1 << 20),
        Incomplete::MaxFrontier(1),
        Incomplete::Cancelled,
        Incomplete::SolverUnknown("timeout".into()),
    ];
    for (i, r) in reasons.iter().enumerate() {
        // Exhaustive: a new reason does not compile until it is listed above.
        let pos = match r {
            Incomplete::Timeout(_) => 0,
            Incomplete::MaxPaths(_) => 1,
            Incomplete::MaxSteps(_) => 2,
            Incomplete::MaxDepth(_) => 3,
            Incomplete::MaxMemory(_) => 4,
            Incomplete::MaxFrontier(_) => 5,
            Incomplete::Cancelled => 6,
            Incomplete::SolverUnknown(_) => 7,
        };
        assert_eq!(pos, i);
        let text = r.to_string();
        let word = text.split(':').next().unwrap();
        assert!(listed.iter().any(|n| n == word), "README.md's reason table lacks `{word}` ({text})");
    }
}

#[test]
fn violation_in_a_loaded_file_leads_with_the_plans_line() {
    let lib = write_temp("two-lib.lisp", "(defun check (x)\n  (assert (< x 3) () \"x is too big\"))\n");
    let plan =
        write_temp("two-plan.lisp", "(load \"two-lib.lisp\")\n(defun run (y)\n  (check y))\n(run (sym-int 'y 0 5))\n");
    let out = seecer(&["verify", &plan]);
    assert_eq!(out.status.code(), Some(1));
    let s = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines[0], format!("{plan}:3:3: assert: x is too big (in run)"), "{s}");
    assert_eq!(lines[1], format!("{lib}:2:3: assert: x is too big"), "{s}");
    assert!(lines[2].starts_with("  counterexample: y = "), "{s}");

    // An assertion in the plan itself: just its line.
    let own = write_temp("two-own.lisp", "(load \"two-lib.lisp\")\n(assert (< (sym-int 'z 0 5) 2))\n");
    let out = seecer(&["verify", &own]);
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.starts_with(&format!("{own}:2:1: assert: ")), "{s}");
    assert!(s.lines().nth(1).unwrap().starts_with("  counterexample: z = "), "{s}");
}

#[test]
fn a_plans_own_perform_is_traced_as_it_is() {
    let f = write_temp(
        "own-perform.lisp",
        "(defun perform (x) (cond ((eq x :a) 2) ((eq x :b) :left) (t :cup)))
(let ((r (sym-int 'r)))
  (perform :a)
  (perform :b)
  (perform (list 1 \"s\"))
  (let ((v (perform :c)))
    (assert (not (and (eq v :cup) (> r 3))) () \"cup with big r\")))
",
    );
    let out = seecer(&["verify", &f]);
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(
        s.contains(
            "  trace:\n    1. (perform :a) → 2\n    2. (perform :b) → :left\n    3. (perform (1 \"s\")) → :cup\n    4. (perform :c) → :cup\nverdict: violated\n"
        ),
        "{s}"
    );
    for bad in ["walk", "turn", " at (", "world:"] {
        assert!(!s.contains(bad), "{bad:?} in\n{s}");
    }
    let j = json_of(&seecer(&["verify", &f, "--json"]));
    let t = j["violations"][0]["trace"].as_array().unwrap();
    assert_eq!(t.len(), 4);
    assert_eq!(t[0]["step"], 1);
    assert_eq!(t[0]["result"], "2");
    assert_eq!(t[3]["result"], ":cup");
    assert_eq!(t[3]["text"], "(perform :c) → :cup");
    assert_eq!(t[3]["action"], "perform");
    assert_eq!(t[2]["args"], serde_json::json!(["(1 \"s\")"]));
    assert!(t.iter().all(|e| e["position"].is_null() && e["heading"].is_null()), "{t:?}");
}

#[test]
fn only_a_perform_is_traced() {
    // A plan without `perform`: no trace (its other functions are not recorded).
    let f = write_temp("no-perform.lisp", "(defun act (x) x)\n(act 1)\n(assert (< (sym-int 'n 0 3) 2))\n");
    let j = json_of(&seecer(&["verify", &f, "--json"]));
    assert_eq!(j["violations"][0]["trace"], serde_json::json!([]));
    let s = String::from_utf8_lossy(&seecer(&["verify", &f]).stdout).to_string();
    assert!(!s.contains("trace:"), "{s}");
}

#[test]
fn vacuous_verification_warns_on_stderr_and_in_json() {
    let f = write_temp("vacuous.lisp", "(let ((x (sym-int 'x 5 1)))\n  (assert (= x 0)))\n");
    let out = seecer(&["verify", &f]);
    assert_eq!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("{f}:1:1: warning: verified vacuously: every path was pruned by an assumption\n")),
        "{err}"
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("verdict: verified vacuously"));
    let out = seecer(&["verify", &f, "--json"]);
    assert_eq!(json_of(&out)["vacuous"], true);
    // Not vacuous: no warning.
    let g = write_temp("not-vacuous.lisp", "(assert (< (sym-int 'x 0 3) 9))\n");
    let out = seecer(&["verify", &g]);
    assert_eq!(out.status.code(), Some(0));
    assert!(!String::from_utf8_lossy(&out.stderr).contains("vacuously"));
    assert_eq!(json_of(&seecer(&["verify", &g, "--json"]))["vacuous"], false);
}

/// A counterexample value of `--json` as the Lisp text the SBCL prelude replays.
fn lisp_of_json(v: &Value) -> String {
    match v {
        Value::Bool(true) => "t".into(),
        Value::Bool(false) => "nil".into(),
        Value::Number(n) => n.to_string(),
        Value::String(s) => s.clone(),
        other => panic!("unexpected counterexample value {other}"),
    }
}

#[test]
fn json_reals_are_exact_and_replay_in_sbcl() {
    let cases = [
        // The nearest float, 0.333…, would not replay: it is not 1/3.
        ("(let ((r (sym-real 'r)))\n  (assert (/= r (/ 1 3))))\n", "r", "1/3"),
        ("(let ((r (sym-real 'r)))\n  (assert (/= (* 3 r) 1)))\n", "r", "1/3"),
        ("(let ((r (sym-real 'r)))\n  (assert (/= (* 2 r) -5)))\n", "r", "-5/2"),
        ("(let ((r (sym-real 'r)) (b (sym-bool 'b)))\n  (assert (or (not b) (/= r 7))))\n", "r", "7"),
    ];
    for (i, (text, name, want)) in cases.iter().enumerate() {
        let f = write_temp(&format!("real-{i}.lisp"), text);
        let j = json_of(&seecer(&["verify", &f, "--json"]));
        let v = &j["violations"][0];
        let cex = v["counterexample"].as_object().unwrap();
        assert_eq!(lisp_of_json(&cex[*name]), *want, "{v}");
        let assignment: Vec<String> = cex.iter().map(|(k, v)| format!("{k}={}", lisp_of_json(v))).collect();
        let runs = common::sbcl::replay(&f, &[], &[assignment.join(" ")]);
        assert_eq!(runs.len(), 1, "{runs:?}");
        assert!(
            matches!(&runs[0], common::sbcl::Run::Violation(k, _) if k == "assert"),
            "{f}: {assignment:?} does not replay: {runs:?}"
        );
    }
}

/// Under `--par all` (the default) every interleaving of a `par` is explored: no hint; under
/// `--par one` a note says that one interleaving is verified.
#[test]
fn par_one_notes_the_single_interleaving() {
    let plan = write_temp(
        "par-hint.lisp",
        "(defvar *x* 0)\n(defun perform (v) (setq *x* v))\n(cpl:top-level (cpl:par (perform 1) (perform 2)))\n(assert (= *x* 2))\n",
    );
    let all = seecer(&["verify", &plan]);
    let err = String::from_utf8_lossy(&all.stderr);
    assert!(!err.contains("hint") && !err.contains("interleaving"), "{err}");
    assert_eq!(all.status.code(), Some(1), "the order 2, 1 violates the assertion");
    let one = seecer(&["verify", "--par", "one", &plan]);
    let err = String::from_utf8_lossy(&one.stderr);
    assert_eq!(err.lines().filter(|l| l.contains("one interleaving is verified")).count(), 1, "{err}");
    assert_eq!(one.status.code(), Some(0));
}
