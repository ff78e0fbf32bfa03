//! End to end: `seecer-lsp --stdio` on the Wumpus World plans, over pipes.

#[path = "common/lsp_client.rs"]
mod lsp_client;

use lsp_client::{range, repo, Client};
use serde_json::{json, Value};
use std::time::Duration;

fn options() -> Value {
    json!({"seecer": {"set": {"world-size": "4", "pit-count": "1"}, "timeoutSeconds": 60, "debounceMs": 50}})
}

fn errors(d: &[Value]) -> Vec<Value> {
    d.iter().filter(|x| x["severity"] == json!(1)).cloned().collect()
}

#[test]
fn faulty_slalom_diagnostics_hover_counterexample_then_fix_then_break_the_agent() {
    let dir = repo("examples/wumpus");
    let mut c = Client::spawn();
    c.initialize(&dir, options(), json!({"textDocument": {"hover": {"contentFormat": ["plaintext"]}}}));
    let plan = dir.join("slalom-faulty.lisp");
    let text = std::fs::read_to_string(&plan).unwrap();
    let pu = c.open(&plan, &text);
    let model = lsp_client::uri(&dir.join("wumpus-world.lisp"));

    let r = c.result(&pu);
    assert_eq!(r["verdict"], "violated", "{r}");
    assert_eq!(r["version"], 1);
    assert_eq!(r["reused"], false);
    let pit =
        r["violations"].as_array().unwrap().iter().find(|v| v["message"] == "the agent walked into a pit").cloned();
    let pit = pit.unwrap_or_else(|| panic!("no pit violation in {r}"));
    assert_eq!(pit["uri"], json!(model));
    assert_eq!(pit["kind"], "assert");

    // The model's assertion and the plan's call on the failing path are Errors.
    let md = c.latest_diags(&model);
    let at_assert = errors(&md)
        .into_iter()
        .find(|d| d["message"].as_str().unwrap().contains("walked into a pit"))
        .expect("model error");
    assert_eq!(at_assert["code"], "assert");
    assert_eq!(at_assert["range"]["start"]["line"], 103); // wumpus-world.lisp:104:11
    assert!(at_assert["relatedInformation"].as_array().is_some_and(|r| r.len() >= 3), "{at_assert}");
    let pd = c.latest_diags(&pu);
    let on_plan = errors(&pd);
    let step = on_plan
        .iter()
        .find(|d| d["message"].as_str().unwrap().contains("violates assert at wumpus-world.lisp:104:11"))
        .unwrap_or_else(|| panic!("no plan error in {pd:?}"))
        .clone();
    // The innermost form of the failing path in the plan: `(step-forward)` in `go-home`.
    assert_eq!(step["range"]["start"], json!({"line": 11, "character": 4}));
    let published = c.diags[&pu].last().unwrap().clone();
    assert_eq!(published["version"], 1);

    // Hover over the plan's failing call: the violation and its counterexample, plain text.
    let h =
        c.request("textDocument/hover", json!({"textDocument": {"uri": pu}, "position": {"line": 11, "character": 6}}));
    let hv = h["contents"]["value"].as_str().unwrap();
    assert_eq!(h["contents"]["kind"], "plaintext");
    assert!(hv.contains("walked into a pit") && hv.contains("counterexample") && hv.contains("wumpus-x ="), "{hv}");
    assert!(!hv.contains("**"), "plaintext has no markdown: {hv}");
    // … the failing path's condition, and the paths reaching the form with their conditions
    // over the world's syms.
    assert!(hv.contains("on the path where:"), "{hv}");
    let reached = hv.split("reached on ").nth(1).unwrap_or_else(|| panic!("no coverage in {hv}"));
    let n: u64 = reached.split(' ').next().unwrap().parse().unwrap();
    assert!(n >= 1, "{hv}");
    assert!(reached.contains("pit-") || reached.contains("wumpus-") || reached.contains("gold-"), "{hv}");
    // A form before any branch on the world: reached on every explored path (each fork
    // adds one to the first; the CLI counts the forks).
    let cli = std::process::Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["verify", plan.to_str().unwrap(), "--json", "--set", "world-size=4", "--set", "pit-count=1"])
        .output()
        .unwrap();
    let cli: Value = serde_json::from_slice(&cli.stdout).unwrap();
    let all = cli["stats"]["forks"].as_u64().unwrap() + 1;
    let h =
        c.request("textDocument/hover", json!({"textDocument": {"uri": pu}, "position": {"line": 16, "character": 3}}));
    let hv = h["contents"]["value"].as_str().unwrap();
    assert!(
        hv.contains(&format!(
            "reached on {all} forked paths (each fork of the run counts one, pruned and merged ones too), under:\n\n(and (not (and (= gold-x pit-1-x)"
        )),
        "{hv}"
    );
    // Hover over a symbol: its signature and docstring, from the file that defines it.
    let h =
        c.request("textDocument/hover", json!({"textDocument": {"uri": pu}, "position": {"line": 10, "character": 6}}));
    let hv = h["contents"]["value"].as_str().unwrap();
    assert!(hv.contains("(defun face (direction))") && hv.contains("Turns until facing"), "{hv}");

    // The code actions and the counterexample world.
    let acts = c.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": pu}, "range": step["range"], "context": {"diagnostics": [step]}}),
    );
    let acts = acts.as_array().unwrap();
    assert_eq!(acts.len(), 2);
    let title = acts[0]["title"].as_str().unwrap();
    assert_eq!(title, format!("Show counterexample world: {}", step["message"].as_str().unwrap()));
    let cmd = acts[0]["command"].clone();
    assert_eq!(cmd["command"], "seecer.showCounterexample");
    let w = c.request("workspace/executeCommand", json!({"command": cmd["command"], "arguments": cmd["arguments"]}));
    let wt = w["text"].as_str().unwrap();
    assert!(wt.contains("world:") && wt.contains("walk → (0,1)") && wt.contains("+----+"), "{wt}");
    assert_eq!(w["kind"], "wumpus");
    assert_eq!(w["wumpus"]["size"], 4);
    assert!(w["world"]["wumpus-x"].is_number());
    let trace = w["trace"].as_array().unwrap();
    assert_eq!(trace[0]["step"], 1);
    assert!(trace.iter().any(|t| t["action"] == "walk" && t["position"] == json!([0, 1])), "{trace:?}");
    let last = w["wumpus"]["rooms"].as_array().unwrap().last().unwrap().clone();
    assert!(w["wumpus"]["pits"].as_array().unwrap().contains(&last), "the path ends in a pit: {w}");
    // The globals at the violation: the agent stands in that pit, facing as the trace says.
    let st = &w["state"];
    assert_eq!(st["*agent-x*"], json!(last[0].to_string()), "{st}");
    assert_eq!(st["*agent-y*"], json!(last[1].to_string()), "{st}");
    let heading = trace.last().unwrap()["heading"].as_str().unwrap().to_string();
    // (`*facing*`: 0 north, 1 east, 2 south, 3 west)
    let facing = ["north", "east", "south", "west"].iter().position(|h| *h == heading).unwrap();
    assert_eq!(st["*facing*"], json!(facing.to_string()), "{st}");
    assert_eq!(st["*wumpus-x*"], json!(w["wumpus"]["wumpus"][0].to_string()), "{st}");
    let cmd = acts[1]["command"].clone();
    let t = c.request("workspace/executeCommand", json!({"command": cmd["command"], "arguments": cmd["arguments"]}));
    let tt = t["text"].as_str().unwrap();
    assert!(tt.contains("--set wumpus-x=") && tt.contains("; expect: violated"), "{tt}");
    // The pinned world replays: `seecer verify` with those values has no symbolic world left
    // and walks into the same pit.
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_seecer"));
    cmd.arg("verify").arg(&plan).arg("--json");
    for l in tt.lines().filter_map(|l| l.strip_prefix(";; set: ")) {
        cmd.arg("--set").arg(l);
    }
    let out = cmd.output().unwrap();
    let rep: Value =
        serde_json::from_slice(&out.stdout).unwrap_or_else(|_| panic!("{}", String::from_utf8_lossy(&out.stderr)));
    assert_eq!(rep["verdict"], "violated", "{rep}");
    assert_eq!(rep["paths"], 1, "one concrete path: {rep}");
    assert!(
        rep["violations"].as_array().unwrap().iter().any(|v| v["message"] == "the agent walked into a pit"),
        "{rep}"
    );

    // One incremental edit turns go-home into the safe version: the Errors clear.
    let safe = "  \"Back to (0, 0) on the path the agent came, then out.\"\n  (dolist (d *path*)\n    (face (mod (+ d 2) 4))\n";
    c.change(&pu, 2, Some(range(8, 0, 11, 0)), safe);
    let r = c.result(&pu);
    assert_eq!(r["verdict"], "verified", "{r}");
    assert_eq!(r["version"], 2);
    assert!(r["paths"].as_u64().unwrap() > 100);
    assert!(errors(&c.latest_diags(&pu)).is_empty(), "{:?}", c.latest_diags(&pu));
    assert!(errors(&c.latest_diags(&model)).is_empty());

    // Break the agent in its buffer only: turning right believes it turned left.
    let agent = dir.join("agent.lisp");
    let at = std::fs::read_to_string(&agent).unwrap();
    let au = c.open(&agent, &at);
    let line = at.lines().position(|l| l.contains("(setq *bf* (mod (+ *bf* 1) 4))")).unwrap() as u32;
    c.change(&au, 2, Some(range(line, 0, line + 1, 0)), "  (setq *bf* (mod (+ *bf* 3) 4))\n");
    let r = c.result(&pu);
    assert_eq!(r["verdict"], "violated", "{r}");
    assert!(
        r["violations"].as_array().unwrap().iter().any(|v| v["message"] == "the agent's believed facing is wrong"),
        "{r}"
    );
    let ad = errors(&c.latest_diags(&au));
    assert!(ad.iter().any(|d| d["message"].as_str().unwrap().contains("believed facing is wrong")), "{ad:?}");
    assert!(!errors(&c.latest_diags(&pu)).is_empty(), "the plan shows where its path breaks");
    // The agent is no entry: its result speaks for the plan that loads it.
    let ar = c.result(&au);
    assert_eq!(ar["uri"], json!(pu));
    // On disk nothing changed.
    assert_eq!(std::fs::read_to_string(&agent).unwrap(), at);
    assert!(c.shutdown().success());
}

#[test]
fn a_comment_edit_reuses_the_result() {
    let dir = repo("examples/wumpus");
    let mut c = Client::spawn();
    c.initialize(&dir, options(), json!({}));
    let plan = dir.join("slalom-faulty.lisp");
    let text = std::fs::read_to_string(&plan).unwrap();
    let pu = c.open(&plan, &text);
    let r1 = c.result(&pu);
    assert_eq!(r1["verdict"], "violated");
    assert_eq!(r1["reused"], false);
    // A comment line above the code moves every form down by a line.
    c.change(&pu, 2, Some(range(3, 0, 3, 0)), ";; a new comment\n");
    let r2 = c.result(&pu);
    assert_eq!(r2["version"], 2);
    assert_eq!(r2["reused"], true, "{r2}");
    assert_eq!(r2["verdict"], "violated");
    assert_eq!(r2["timeMs"], r1["timeMs"]);
    // The diagnostics moved with the code.
    let d = c.latest_diags(&pu);
    let e = errors(&d);
    assert!(e.iter().any(|d| d["range"]["start"] == json!({"line": 12, "character": 4})), "{e:?}");
    assert!(e.iter().all(|d| !d["message"].as_str().unwrap().ends_with("(stale)")));
    // A real edit verifies again.
    c.change(&pu, 3, Some(range(3, 0, 4, 0)), "");
    c.change(&pu, 4, Some(range(10, 0, 10, 0)), "  (sense :glitter)\n");
    let r3 = c.result(&pu);
    assert_eq!(r3["version"], 4);
    assert_eq!(r3["reused"], false, "{r3}");
    assert!(c.shutdown().success());
}

/// The run must stop on the edit, not run on for minutes. The 100 ms budget itself is a
/// measurement (the `cancelMs` printed here and in docs/benchmarks.md, `cargo bench --bench
/// cancel`), not asserted: on a loaded 2-core machine a thread may wait longer for a core.
#[test]
fn an_edit_cancels_a_long_verification() {
    let dir = repo("examples/wumpus");
    let mut c = Client::spawn();
    c.initialize(
        &dir,
        json!({"seecer": {"set": {"world-size": "6", "pit-count": "5"}, "timeoutSeconds": 600, "debounceMs": 0}}),
        json!({}),
    );
    let plan = dir.join("column-wise.lisp");
    let pu = c.open(&plan, &std::fs::read_to_string(&plan).unwrap());
    // Wait until it has been running a while.
    let running = c.wait_note(Duration::from_secs(60), |n| {
        n["method"] == "seecer/status"
            && n["params"]["state"] == "verifying"
            && n["params"]["paths"].as_u64().unwrap_or(0) > 0
    });
    assert!(running.is_some(), "the verification did not start");
    c.change(&pu, 2, Some(range(0, 0, 0, 0)), "(defvar *unused* 1)\n");
    let t0 = std::time::Instant::now();
    let cancelled =
        c.wait_note(Duration::from_secs(10), |n| n["method"] == "seecer/status" && n["params"]["state"] == "cancelled");
    let wall = t0.elapsed();
    let cancelled = cancelled.expect("no cancellation reported");
    assert_eq!(cancelled["params"]["version"], 2, "the version the status speaks for");
    let ms = cancelled["params"]["cancelMs"].as_f64().unwrap();
    eprintln!("cancel: the run stopped {ms:.1} ms after the cancel; the client heard of it after {:?}", t0.elapsed());
    assert!(ms < 3000.0, "the run stopped {ms} ms after the cancel");
    assert!(wall < Duration::from_secs(5), "the client heard of it after {wall:?}");
    assert_eq!(cancelled["params"]["uri"], json!(pu));
    assert!(c.shutdown().success());
}
