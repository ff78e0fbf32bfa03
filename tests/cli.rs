//! The `seecer` binary end to end: the paper's listings, exit codes, JSON schema, bounds and
//! bad input.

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

/// Every `par` gets the hint that only one interleaving is verified, printed by `verify`.
#[test]
fn par_gets_a_hint_on_stderr() {
    let plan = write_temp("par-hint.lisp", "(let ((x 0))\n  (cpl:par (setq x 1) (setq x 2))\n  (par x))\n");
    let out = seecer(&["verify", &plan]);
    let err = String::from_utf8_lossy(&out.stderr);
    let hints: Vec<&str> = err.lines().filter(|l| l.contains(": hint: ") && l.contains("one interleaving")).collect();
    assert_eq!(hints.len(), 2, "{err}");
    assert!(hints[0].ends_with("one interleaving") && hints[0].contains("par-hint.lisp:2:3: hint: "), "{err}");
    assert!(hints[1].contains("par-hint.lisp:3:3: hint: "), "{err}");
}
