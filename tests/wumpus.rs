//! The Wumpus World case study: the plans against SBCL on every valid world of 3×3 and 4×4
//! with 0 and 1 pits, the verdicts for sizes 3–5 and 0, 1, 5 pits (release mode), and the
//! drawing of a counterexample world.

mod common;

use common::sbcl::differential;
use seecer::cancel::CancelToken;
use seecer::compile::{Compiler, Options};
use seecer::engine::state::TraceEvent;
use seecer::engine::value::{Designator, Value};
use seecer::engine::{self, Verdict};
use seecer::wumpus::{draw, is_wumpus, steps, trace_lines, world_size, World};
use std::path::Path;
use std::process::Command;
use std::sync::Arc;

const PLANS: [&str; 4] = ["slalom", "slalom-faulty", "column-wise", "column-wise-faulty"];

fn plan_path(p: &str) -> String {
    format!("{}/examples/wumpus/{p}.lisp", env!("CARGO_MANIFEST_DIR"))
}

fn compile_at(path: &str, size: u32, pits: u32) -> seecer::ipvl::Program {
    let opts = Options {
        root: None,
        set: vec![("world-size".into(), size.to_string()), ("pit-count".into(), pits.to_string())],
    };
    let out = seecer::loader::compile(&mut Compiler::new(), &seecer::loader::DiskSource, path, &opts);
    out.program.unwrap_or_else(|| panic!("{path}: {:?}", out.diagnostics))
}

fn verify(plan: &str, size: u32, pits: u32, first: bool) -> engine::RunResult {
    let prog = compile_at(&plan_path(plan), size, pits);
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
    // One worker: which of the violating paths a site is reported from (and so the trace
    // below) depends on scheduling with several.
    let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["verify", &plan_path("slalom-faulty"), "--set", "world-size=4", "--set", "pit-count=1", "--jobs", "1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let s = String::from_utf8_lossy(&out.stdout);
    // The plan's own line on the failing path first, then the model's assertion.
    let lines: Vec<&str> = s.lines().collect();
    let plan = plan_path("slalom-faulty");
    assert!(lines[0].starts_with(&format!("{plan}:")) && lines[0].contains(": assert: the agent walked into"), "{s}");
    assert!(lines[0].ends_with("(in go-home)"), "{s}");
    let model = plan_path("wumpus-world");
    assert!(lines[1].starts_with(&format!("{model}:")) && lines[1].contains(": assert: the agent walked into"), "{s}");
    assert!(lines[2].starts_with("  counterexample: "), "{s}");
    for want in [
        "the agent walked into",
        "  trace:\n    1. perceive glitter → nil\n",
        "walk → (0,1)",
        "4. walk → (0,1)   at (0,1) facing north\n",
        "17. turn right   at (0,3) facing east\n",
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
    let trace = v["trace"].as_array().unwrap();
    assert!(trace.len() > 3);
    for (i, e) in trace.iter().enumerate() {
        assert_eq!(e["step"], i + 1, "{e}");
        assert!(e["position"].as_array().is_some_and(|p| p.len() == 2) && e["heading"].is_string(), "{e}");
        assert!(e["text"].is_string() && e["action"].is_string() && e["args"].is_array(), "{e}");
    }
    // The violation (walking into the Wumpus or a pit) is in the room of the last step.
    let last = trace.last().unwrap();
    let at = |k: &str| v["counterexample"][k].as_i64().unwrap();
    let room = [last["position"][0].as_i64().unwrap(), last["position"][1].as_i64().unwrap()];
    let msg = v["message"].as_str().unwrap();
    if msg.contains("Wumpus") {
        assert_eq!(room, [at("wumpus-x"), at("wumpus-y")], "{v}");
    } else {
        assert!(msg.contains("pit") && room == [at("pit-1-x"), at("pit-1-y")], "{v}");
    }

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
    // Slalom 4×4 with a pit merges states (default `--merge auto`): #P shows the paths as the
    // paper counts them and the states explored.
    assert!(s.contains(" explored] ("), "{s}");
    let svg = std::fs::read_to_string(svg).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("polyline") && svg.contains("dashed: paper"));
    let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["table", "--plans", "slalom", "--sizes", "3", "--pits", "0", "--format", "csv"])
        .args(["--dir", &format!("{}/examples/wumpus", env!("CARGO_MANIFEST_DIR"))])
        .output()
        .unwrap();
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(
        s.starts_with(
            "plan,size,pits,verdict,time_s,paths,merged,paper_time_s,paper_paths,peak_mib,sbcl_time_s,sbcl_worlds\nslalom,3,0,verified,"
        ),
        "{s}"
    );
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

fn action(props: &[(&str, &str)]) -> Value {
    Value::Desig(Arc::new(Designator {
        kind: Arc::from("ACTION"),
        props: props.iter().map(|(k, v)| (Arc::from(*k), Value::Symbol(Arc::from(*v)))).collect(),
    }))
}

fn event(a: Value, result: Option<bool>) -> TraceEvent {
    TraceEvent { args: Arc::from(vec![a]), result: result.map(Value::bool) }
}

#[test]
fn steps_replay_position_and_heading() {
    let turn = |d| action(&[(":TYPE", "TURNING"), (":DIRECTION", d)]);
    let walk = || action(&[(":TYPE", "WALKING")]);
    let trace = vec![
        event(turn("RIGHT"), Some(true)),
        event(walk(), Some(true)),
        event(walk(), Some(false)),
        event(turn("LEFT"), Some(true)),
        event(turn("LEFT"), Some(true)),
        event(action(&[(":TYPE", "PERCEIVE"), (":SIGNAL", "BREEZE")]), Some(false)),
        event(walk(), Some(true)),
        event(turn("LEFT"), Some(true)),
        event(walk(), None),
    ];
    let got: Vec<(String, (i64, i64), &str, bool)> =
        steps(&trace).into_iter().map(|s| (s.text, s.position.unwrap(), s.heading.unwrap(), s.moved)).collect();
    let want = [
        ("turn right", (0, 0), "east", true),
        ("walk → (1,0)", (1, 0), "east", true),
        ("walk → bump", (1, 0), "east", true),
        ("turn left", (1, 0), "north", true),
        ("turn left", (1, 0), "west", true),
        ("perceive breeze → nil", (1, 0), "west", false),
        ("walk → (0,0)", (0, 0), "west", true),
        ("turn left", (0, 0), "south", true),
        // Still running (the violation is inside it): the agent is in the room it entered.
        ("walk → (0,-1)", (0, -1), "south", true),
    ];
    let want: Vec<(String, (i64, i64), &str, bool)> =
        want.iter().map(|(a, p, h, m)| (a.to_string(), *p, *h, *m)).collect();
    assert_eq!(got, want);
    let lines = seecer::report::step_lines(&steps(&trace));
    assert_eq!(lines[1], "2. walk → (1,0)   at (1,0) facing east");
    assert_eq!(lines[5], "6. perceive breeze → nil");
    // Something the model does not perform reads as the call it is.
    let odd = steps(&[TraceEvent { args: Arc::from(vec![Value::Symbol(Arc::from(":CUP"))]), result: None }]);
    assert_eq!((odd[0].action.as_str(), odd[0].text.as_str()), ("perform", "(perform :cup) → …"));
    assert_eq!(steps(&trace)[1].action, "walk");
    assert_eq!(steps(&trace)[5].args, vec!["(a action (type perceive) (signal breeze))".to_string()]);
}

#[test]
fn the_model_is_recognised_by_its_lisp_globals() {
    for n in [3, 5] {
        let prog = compile_at(&plan_path("slalom"), n, 1);
        assert!(is_wumpus(&prog));
        assert_eq!(world_size(&prog), Some(n as i64));
    }
    let dir = std::env::temp_dir().join(format!("seecer-not-wumpus-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A plan with its own `perform` and a `*world-size*`, but not the model's other globals.
    let f = dir.join("own.lisp");
    std::fs::write(
        &f,
        "(defparameter *world-size* 3)\n(defparameter *pit-count* 0)\n(defun perform (x) x)\n(perform :walk)\n",
    )
    .unwrap();
    let prog = compile_at(&f.to_string_lossy(), 3, 0);
    assert!(!is_wumpus(&prog));
    assert_eq!(world_size(&prog), Some(3));
}
