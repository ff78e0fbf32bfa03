//! The analysis's typed answers as the JSON the clients read (notes/lsp-contract.md): paths
//! become URIs, ranges LSP ranges. The only place the server's own payloads are serialised.

use super::convert::uri_string;
use crate::analysis::{CounterexampleView, Range, Status, VerificationReport, ViolationRef, ViolationReport};
use serde_json::{json, Map, Value};

pub fn range(r: Range) -> Value {
    json!({"start": {"line": r.start.line, "character": r.start.character},
           "end": {"line": r.end.line, "character": r.end.character}})
}

fn pair((x, y): (i64, i64)) -> Value {
    json!([x, y])
}

/// A diagnostic's `data`: which violation it reports, for the code actions.
pub fn violation_ref(d: &ViolationRef) -> Value {
    json!({"violation": d.violation, "uri": uri_string(&d.entry), "version": d.version})
}

/// The arguments of a code action's counterexample command (on document `doc`): the
/// diagnostic's `data` (its entry URI, violation index and the entry version it is of).
pub fn command_arguments(doc: &str, entry: Option<&Value>, violation: u64, version: Option<&Value>) -> Value {
    let mut o = json!({"uri": doc, "entry": entry.cloned().unwrap_or(Value::Null), "violation": violation});
    if let Some(v) = version {
        o["version"] = v.clone();
    }
    o
}

/// A violation as `seecer verify --json` prints it, with its file's URI and range.
fn violation(v: &ViolationReport) -> Value {
    let presenter = crate::wumpus::presenter_for(&v.program);
    let mut o = crate::report::violation_json(&v.program, v.violation(), presenter.as_ref());
    o["uri"] = json!(uri_string(&v.path));
    o["range"] = range(v.range);
    o
}

/// The answer of `seecer/verificationResult`.
pub fn verification_result(r: &VerificationReport) -> Value {
    let mut o = json!({
        "uri": uri_string(&r.path),
        "version": r.version,
        "verdict": r.verdict.as_str(),
        "paths": r.paths,
        "timeMs": r.time.as_secs_f64() * 1000.0,
        "reused": r.reused,
        "reason": r.reason,
        "violations": r.violations.iter().map(violation).collect::<Vec<_>>(),
    });
    if let Some(v) = r.vacuous {
        o["vacuous"] = json!(v);
    }
    if r.stale {
        o["stale"] = json!(true);
    }
    o
}

/// The `seecer/status` notification of an entry.
pub fn status(s: &Status) -> Value {
    json!({"uri": uri_string(&s.path), "version": s.version, "state": s.state.as_str(), "paths": s.paths,
           "violations": s.violations, "message": s.message})
}

/// The `seecer/status` notification when an edit cancelled a run, `ms` after the cancel.
pub fn cancelled(entry: &str, version: Option<i32>, ms: f64) -> Value {
    json!({"uri": uri_string(entry), "version": version, "state": "cancelled", "cancelMs": ms,
           "message": format!("verification cancelled ({ms:.0} ms)")})
}

/// The answer of `seecer/documentText`.
pub fn document_text(version: i32, text: &str) -> Value {
    json!({"version": version, "text": text})
}

/// The answer of `seecer.showCounterexample`.
pub fn counterexample(c: &CounterexampleView) -> Value {
    let world: Map<String, Value> = c.world.iter().map(|(k, v)| (k.clone(), v.to_json())).collect();
    let state: Map<String, Value> = c.state.iter().map(|(k, v)| (k.clone(), json!(v))).collect();
    let trace: Vec<Value> = c
        .trace
        .iter()
        .map(|t| {
            json!({
                "step": t.step,
                "action": t.action,
                "args": t.args,
                "result": t.result,
                "text": t.text,
                "position": t.position.map(pair),
                "heading": t.heading,
            })
        })
        .collect();
    let mut o = json!({
        "text": c.text,
        "world": world,
        "trace": trace,
        "kind": if c.wumpus.is_some() { "wumpus" } else { "generic" },
        "state": state,
        "violation": {"kind": c.kind, "message": c.message, "uri": uri_string(&c.path), "range": c.range.map(range)},
    });
    if let Some(w) = &c.wumpus {
        o["wumpus"] = json!({
            "size": w.size,
            "wumpus": pair(w.wumpus),
            "gold": pair(w.gold),
            "pits": w.pits.iter().copied().map(pair).collect::<Vec<_>>(),
            "entrance": [0, 0],
            "rooms": w.rooms.iter().copied().map(pair).collect::<Vec<_>>(),
        });
    }
    o
}

/// The answer of `seecer.copyCounterexampleAsTest`.
pub fn counterexample_test(text: String) -> Value {
    json!({ "text": text })
}
