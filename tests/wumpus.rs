//! The Wumpus World case study: the plans against SBCL on every valid world of 3×3 and 4×4
//! with 0 and 1 pits, the verdicts for sizes 3–5 and 0, 1, 5 pits (release mode), and the
//! drawing of a counterexample world.

mod common;

use common::sbcl::differential;
use seecer::cancel::CancelToken;
use seecer::compile::{Compiler, Options};
use seecer::engine::{self, Verdict};
use seecer::wumpus::{draw, trace_lines, World};
use std::path::Path;
use std::process::Command;

const PLANS: [&str; 4] = ["slalom", "slalom-faulty", "column-wise", "column-wise-faulty"];

fn plan_path(p: &str) -> String {
    format!("{}/examples/wumpus/{p}.lisp", env!("CARGO_MANIFEST_DIR"))
}

fn verify(plan: &str, size: u32, pits: u32, first: bool) -> engine::RunResult {
    let path = plan_path(plan);
    let opts = Options {
        root: None,
        set: vec![("world-size".into(), size.to_string()), ("pit-count".into(), pits.to_string())],
    };
    let out = seecer::loader::compile(&mut Compiler::new(), &seecer::loader::DiskSource, &path, &opts);
    let prog = out.program.unwrap_or_else(|| panic!("{plan}: {:?}", out.diagnostics));
    let opts = engine::Options { first, trace: Some("perform".into()), ..engine::Options::default() };
    engine::run(&prog, opts, &CancelToken::new())
}

#[test]
fn plans_agree_with_sbcl_on_every_world_of_3x3_and_4x4() {
    let mut jobs = Vec::new();
    for p in PLANS {
        for (n, k) in [(3, 0), (3, 1), (4, 0), (4, 1)] {
            jobs.push((p, n, k));
        }
    }
    // The 4×4 worlds with a pit are the long ones: spread them over two workers.
    let (a, b): (Vec<_>, Vec<_>) = jobs.into_iter().enumerate().partition(|(i, _)| i % 2 == 0);
    let run = |js: Vec<(usize, (&'static str, u32, u32))>| {
        std::thread::Builder::new()
            .stack_size(256 << 20)
            .spawn(move || {
                let mut errs = Vec::new();
                for (_, (p, n, k)) in js {
                    let sets = vec![format!("world-size={n}"), format!("pit-count={k}")];
                    match differential(Path::new(&plan_path(p)), &sets) {
                        Ok(v) => {
                            let want = if p.ends_with("-faulty") { None } else { Some(Verdict::Verified) };
                            if let Some(w) = want {
                                if v != w {
                                    errs.push(format!("{p} {n}×{n} {k} pits: {v:?}"));
                                }
                            }
                        }
                        Err(e) => errs.push(format!("{p} {n}×{n} {k} pits: {e}")),
                    }
                }
                errs
            })
            .unwrap()
    };
    let (ha, hb) = (run(a), run(b));
    let mut errs = ha.join().unwrap();
    errs.extend(hb.join().unwrap());
    assert!(errs.is_empty(), "{}", errs.join("\n"));
}

#[test]
#[cfg_attr(debug_assertions, ignore = "release mode only (cargo test --release): the 5×5 worlds take a while")]
fn safe_plans_verify_and_faulty_ones_are_violated_for_sizes_3_to_5() {
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(|| {
            for p in PLANS {
                for n in 3..=5 {
                    for k in [0, 1, 5] {
                        let faulty = p.ends_with("-faulty");
                        let r = verify(p, n, k, faulty);
                        let want = if faulty { Verdict::Violated } else { Verdict::Verified };
                        assert_eq!(
                            r.verdict,
                            want,
                            "{p} {n}×{n} with {k} pits: {:?} {:?}",
                            r.reason,
                            r.violations.first().map(|v| &v.message)
                        );
                    }
                }
            }
        })
        .unwrap()
        .join()
        .unwrap();
}

#[test]
fn faulty_plans_fail_in_small_worlds_too() {
    for p in ["slalom-faulty", "column-wise-faulty"] {
        let r = verify(p, 3, 1, false);
        assert_eq!(r.verdict, Verdict::Violated, "{p}");
        assert!(r.violations.iter().any(|v| v.message.starts_with("the agent walked into")), "{p}: {:?}", r.violations);
    }
}

#[test]
fn counterexample_grid_snapshot() {
    let w = World { size: 4, wumpus: (1, 2), gold: (3, 2), pits: vec![(3, 3), (2, 0)] };
    let rooms = [(0, 0), (0, 1), (0, 2), (0, 3), (1, 3), (1, 2)];
    let expected = "    +----+----+----+----+
  3 | *  | *  |    | P  |
    +----+----+----+----+
  2 | *  | W@ |    | G  |
    +----+----+----+----+
  1 | *  |    |    |    |
    +----+----+----+----+
  0 | A* |    | P  |    |
    +----+----+----+----+
       0    1    2    3  
legend: A entrance (0,0)  W Wumpus  G gold  P pit  * agent's path  @ agent at the violation
";
    assert_eq!(draw(&w, &rooms), expected);
}

#[test]
fn trace_replays_the_agents_rooms() {
    let r = verify("column-wise-faulty", 3, 0, true);
    let v = &r.violations[0];
    let (lines, rooms) = trace_lines(&v.trace);
    let w = World::from_counterexample(&v.counterexample, 3).unwrap();
    // The violation is the agent entering the Wumpus' room: the last room of the trace.
    assert_eq!(rooms.last(), Some(&w.wumpus));
    assert!(lines.iter().any(|l| l == "perceive stench → t"), "{lines:?}");
    assert!(lines.iter().any(|l| l.starts_with("shoot")), "{lines:?}");
    assert!(lines.last().unwrap().starts_with("walk → "), "{lines:?}");
}

#[test]
fn cli_verify_prints_trace_and_world_and_table_runs() {
    let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["verify", &plan_path("slalom-faulty"), "--set", "world-size=4", "--set", "pit-count=1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let s = String::from_utf8_lossy(&out.stdout);
    for want in [
        "the agent walked into",
        "  trace:\n    perceive glitter → nil\n",
        "walk → (0,1)",
        "  world:\n",
        "legend: A entrance",
        "verdict: violated",
        "paths: ",
        "    in step-forward at ",
    ] {
        assert!(s.contains(want), "missing {want:?} in\n{s}");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["verify", &plan_path("slalom-faulty"), "--set", "world-size=3", "--json", "--first"])
        .output()
        .unwrap();
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let v = &j["violations"][0];
    for k in ["wumpus-x", "wumpus-y", "gold-x", "gold-y", "pit-1-x", "pit-1-y"] {
        assert!(v["counterexample"][k].is_i64(), "{k}: {v}");
    }
    assert!(v["trace"].as_array().unwrap().len() > 3);

    let dir = std::env::temp_dir().join(format!("seecer-table-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("t.svg");
    let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["table", "--plans", "slalom,column-wise-faulty", "--sizes", "3..4", "--pits", "0,1", "--timeout", "60"])
        .args(["--dir", &format!("{}/examples/wumpus", env!("CARGO_MANIFEST_DIR")), "--svg", &svg.to_string_lossy()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("### slalom\n") && s.contains("| 0 | T |") && s.contains("(1s)") && s.contains("(10) |"), "{s}");
    assert!(s.contains("### column-wise-faulty (time to the first counterexample)"), "{s}");
    let svg = std::fs::read_to_string(svg).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("polyline") && svg.contains("dashed: paper"));
    let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["table", "--plans", "slalom", "--sizes", "3", "--pits", "0", "--format", "csv"])
        .args(["--dir", &format!("{}/examples/wumpus", env!("CARGO_MANIFEST_DIR"))])
        .output()
        .unwrap();
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.starts_with("plan,size,pits,verdict,time_s,paths,paper_time_s,paper_paths\nslalom,3,0,verified,"), "{s}");
}

#[test]
fn table_exits_1_when_a_plan_does_not_behave_as_named() {
    // A plan named `…-faulty` that verifies is a finding: exit code 1.
    let dir = std::env::temp_dir().join(format!("seecer-table-exit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("fine-faulty.lisp"),
        "(defparameter *world-size* 3)\n(defparameter *pit-count* 0)\n(assert (> *world-size* 0))\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["table", "--plans", "fine-faulty", "--sizes", "3", "--pits", "0", "--dir", &dir.to_string_lossy()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
}
