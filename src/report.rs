//! Renders a [`RunResult`] for people (text) and for tools (the JSON schema of README.md).
//! Pure functions: the binaries decide where the text goes.

use crate::engine::{RunResult, Violation};
use crate::ipvl::Program;
use serde_json::{json, Map, Value};

pub fn violation_json(prog: &Program, v: &Violation) -> Value {
    let mut cex = Map::new();
    for (k, c) in &v.counterexample {
        cex.insert(k.clone(), c.to_json());
    }
    let stack: Vec<Value> = v
        .stack
        .iter()
        .map(|e| json!({"function": e.function, "file": prog.file(e.loc), "line": e.loc.line, "column": e.loc.col}))
        .collect();
    let (trace, _) = crate::wumpus::trace_lines(&v.trace);
    json!({
        "trace": trace,
        "kind": v.kind.as_str(),
        "file": prog.file(v.loc),
        "line": v.loc.line,
        "column": v.loc.col,
        "message": v.message,
        "condition": v.condition.to_lisp(crate::term::print::DEFAULT_MAX_CHARS),
        "counterexample": cex,
        "stack": stack,
    })
}

/// The one JSON object `--json` prints.
pub fn to_json(prog: &Program, r: &RunResult) -> Value {
    let mut o = Map::new();
    o.insert("verdict".into(), json!(r.verdict.as_str()));
    o.insert("paths".into(), json!(r.paths));
    o.insert("time_ms".into(), json!(r.time.as_secs_f64() * 1000.0));
    if let Some(reason) = &r.reason {
        o.insert("reason".into(), json!(reason.to_string()));
    }
    o.insert("vacuous".into(), json!(r.vacuous));
    o.insert("violations".into(), Value::Array(r.violations.iter().map(|v| violation_json(prog, v)).collect()));
    o.insert(
        "stats".into(),
        json!({
            "instructions": r.stats.instructions,
            "forks": r.stats.forks,
            "queries": r.stats.solver.queries,
            "model_hits": r.stats.solver.model_hits,
            "z3_checks": r.stats.solver.z3_checks,
            "z3_ms": r.stats.solver.z3_time.as_secs_f64() * 1000.0,
        }),
    );
    Value::Object(o)
}

/// The counterexample as `a = 1, b = -3`.
pub fn cex_text(v: &Violation) -> String {
    if v.counterexample.is_empty() {
        return "(no symbolic inputs)".into();
    }
    v.counterexample.iter().map(|(k, c)| format!("{k} = {c}")).collect::<Vec<_>>().join(", ")
}

/// Human-readable report.
pub fn to_text(prog: &Program, r: &RunResult) -> String {
    to_text_with(prog, r, &|_| String::new())
}

/// Human-readable report, with `extra(v)` printed after each violation (the trace and the
/// counterexample world, for plans).
pub fn to_text_with(prog: &Program, r: &RunResult, extra: &dyn Fn(&Violation) -> String) -> String {
    let mut s = String::new();
    for v in &r.violations {
        s.push_str(&format!("{}:{}:{}: {}: {}\n", prog.file(v.loc), v.loc.line, v.loc.col, v.kind.as_str(), v.message));
        s.push_str(&format!("  counterexample: {}\n", cex_text(v)));
        if v.stack.len() > 1 {
            s.push_str("  stack:\n");
            for e in &v.stack {
                s.push_str(&format!("    in {} at {}:{}:{}\n", e.function, prog.file(e.loc), e.loc.line, e.loc.col));
            }
        }
        s.push_str(&extra(v));
    }
    if r.vacuous {
        s.push_str("verdict: verified vacuously: every path was pruned by an assumption\n");
    } else {
        s.push_str(&format!("verdict: {}\n", r.verdict.as_str()));
    }
    if let Some(reason) = &r.reason {
        s.push_str(&format!("reason: {reason}\n"));
    }
    s.push_str(&format!(
        "paths: {}, time: {:.1} ms, solver: {} queries ({} answered from models, {} Z3 checks)\n",
        r.paths,
        r.time.as_secs_f64() * 1000.0,
        r.stats.solver.queries,
        r.stats.solver.model_hits,
        r.stats.solver.z3_checks
    ));
    s
}
