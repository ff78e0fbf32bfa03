//! Renders a [`RunResult`] for people (text) and for tools (the JSON schema of README.md).
//! Pure functions: the binaries decide where the text goes. How a violation's action trace
//! reads is the one thing a case study adds; it comes in through [`Presenter`], so this module
//! knows no case study (the Wumpus World's presenter lives in `wumpus`).

use crate::engine::state::TraceEvent;
use crate::engine::value::Value as LispValue;
use crate::engine::{RunResult, StackEntry, Violation};
use crate::ipvl::Program;
use crate::term::Const;
use num::{Signed, ToPrimitive};
use serde_json::{json, Map, Value};

/// One traced call as a report shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// The action's short name (`walk`, `turn`; `perform` for a generic call).
    pub action: String,
    /// The call's arguments in Lisp syntax.
    pub args: Vec<String>,
    /// What the call did, as the text report shows it (`turn right`, `(perform :a) → 2`).
    pub text: String,
    /// The call's result in Lisp syntax; `None` if it was still running at the violation.
    pub result: Option<String>,
    /// The agent's room after the step, when the case study tracks one.
    pub position: Option<(i64, i64)>,
    /// The agent's heading after the step (`north`, …), when the case study tracks one.
    pub heading: Option<&'static str>,
    /// The step moved or turned the agent: the text shows where it is now.
    pub moved: bool,
}

/// How a case study shows a violation: its trace as steps, and lines after the trace (the
/// Wumpus World draws its counterexample world). Chosen by the binary for the program.
pub trait Presenter {
    fn steps(&self, trace: &[TraceEvent]) -> Vec<Step>;
    /// Text after the trace (lines indented like the report's, `  world:` …).
    fn after_trace(&self, _v: &Violation, _steps: &[Step]) -> String {
        String::new()
    }
}

/// The presenter of any plan: each traced call as `(perform <args>) → <result>`, the values
/// as they are, and no positions.
pub struct Generic {
    /// The traced function's source name.
    pub function: String,
}

impl Default for Generic {
    fn default() -> Self {
        Generic { function: "perform".into() }
    }
}

/// The longest value text a step shows; a trace is for reading, the JSON `condition` has more.
const MAX_VALUE_CHARS: usize = 200;

/// `v` in Lisp syntax, cut at [`MAX_VALUE_CHARS`] with `…`.
pub fn value_text(v: &LispValue) -> String {
    let s = v.to_string();
    match s.char_indices().nth(MAX_VALUE_CHARS) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s,
    }
}

/// `(f a b) → result` (`…` for a call still running).
pub fn call_text(function: &str, args: &[String], result: Option<&str>) -> String {
    let mut call = format!("({function}");
    for a in args {
        call.push(' ');
        call.push_str(a);
    }
    format!("{call}) → {}", result.unwrap_or("…"))
}

impl Presenter for Generic {
    fn steps(&self, trace: &[TraceEvent]) -> Vec<Step> {
        trace
            .iter()
            .map(|e| {
                let args: Vec<String> = e.args.iter().map(value_text).collect();
                let result = e.result.as_ref().map(value_text);
                let text = call_text(&self.function, &args, result.as_deref());
                Step { action: self.function.clone(), args, text, result, position: None, heading: None, moved: false }
            })
            .collect()
    }
}

/// A counterexample value in JSON, exactly: integers as numbers (as strings of digits past
/// 64 bits), Booleans, strings, and a non-integral real as a string in Lisp syntax (`"1/3"`),
/// which `sym-real` replays; an integral real is its integer.
pub fn const_json(c: &Const) -> Value {
    match c {
        Const::Real(r) if r.is_integer() => match r.to_integer().to_i64() {
            Some(v) => Value::from(v),
            None => Value::String(r.to_integer().to_string()),
        },
        Const::Real(r) => {
            let sign = if r.is_negative() { "-" } else { "" };
            Value::String(format!("{sign}{}/{}", r.numer().abs(), r.denom()))
        }
        c => c.to_json(),
    }
}

fn step_json(i: usize, s: &Step) -> Value {
    let mut o = Map::new();
    o.insert("step".into(), json!(i + 1));
    o.insert("action".into(), json!(s.action));
    o.insert("args".into(), json!(s.args));
    o.insert("result".into(), json!(s.result));
    o.insert("text".into(), json!(s.text));
    o.insert("position".into(), json!(s.position.map(|(x, y)| [x, y])));
    o.insert("heading".into(), json!(s.heading));
    Value::Object(o)
}

pub fn violation_json(prog: &Program, v: &Violation, p: &dyn Presenter) -> Value {
    let mut cex = Map::new();
    for (k, c) in &v.counterexample {
        cex.insert(k.clone(), const_json(c));
    }
    let stack: Vec<Value> = v
        .stack
        .iter()
        .map(|e| json!({"function": e.function, "file": prog.file(e.loc), "line": e.loc.line, "column": e.loc.col}))
        .collect();
    let trace: Vec<Value> = p.steps(&v.trace).iter().enumerate().map(|(i, s)| step_json(i, s)).collect();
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

/// The one JSON object `--json` prints when there is no run to report: the plan does not
/// compile, a setting is invalid (`verdict: "error"`, exit 3), or compiling stopped at
/// `--max-memory` (`verdict: "unknown"` with its reason, exit 2). `--json` promises one object
/// on stdout whatever happens; the diagnostics also go to stderr as text.
pub fn no_run_json(verdict: &str, reason: Option<&str>, diagnostics: &[crate::diag::Diagnostic]) -> Value {
    let mut o = Map::new();
    o.insert("verdict".into(), json!(verdict));
    o.insert("paths".into(), json!(0));
    if let Some(r) = reason {
        o.insert("reason".into(), json!(r));
    }
    o.insert("violations".into(), json!([]));
    let ds: Vec<Value> = diagnostics
        .iter()
        .map(|d| {
            json!({
                "file": d.file.as_str(),
                "line": d.line,
                "col": d.col,
                "severity": d.severity.as_str(),
                "message": d.message,
            })
        })
        .collect();
    o.insert("diagnostics".into(), Value::Array(ds));
    Value::Object(o)
}

/// The one JSON object `--json` prints, with the generic presenter.
pub fn to_json(prog: &Program, r: &RunResult) -> Value {
    to_json_with(prog, r, &Generic::default())
}

/// The one JSON object `--json` prints; `p` shapes the `trace` arrays.
pub fn to_json_with(prog: &Program, r: &RunResult, p: &dyn Presenter) -> Value {
    let mut o = Map::new();
    o.insert("verdict".into(), json!(r.verdict.as_str()));
    o.insert("paths".into(), json!(r.paths));
    o.insert("time_ms".into(), json!(r.time.as_secs_f64() * 1000.0));
    if let Some(reason) = &r.reason {
        o.insert("reason".into(), json!(reason.to_string()));
    }
    o.insert("vacuous".into(), json!(r.vacuous));
    o.insert("violations".into(), Value::Array(r.violations.iter().map(|v| violation_json(prog, v, p)).collect()));
    o.insert(
        "stats".into(),
        json!({
            "instructions": r.stats.instructions,
            "forks": r.stats.forks,
            "merges": r.stats.merges,
            "merges_declined": r.stats.merges_declined,
            "merges_skipped": r.stats.merges_skipped,
            "workers": r.stats.workers,
            "states": r.paths - r.stats.merges,
            "queries": r.stats.solver.queries,
            "model_hits": r.stats.solver.model_hits,
            "z3_checks": r.stats.solver.z3_checks,
            "z3_ms": r.stats.solver.z3_time.as_secs_f64() * 1000.0,
            "without_z3": r.stats.solver.without_z3(),
            "domain_unsat": r.stats.solver.domain_unsat,
            "domain_sat": r.stats.solver.domain_sat,
            "decide_unsat": r.stats.solver.decide_unsat,
            "decide_sat": r.stats.solver.decide_sat,
            "decide_memo_hits": r.stats.solver.decide_memo_hits,
            "fd_sat": r.stats.solver.fd_sat,
            "fd_unsat": r.stats.solver.fd_unsat,
            "fd_passed": r.stats.solver.fd_passed,
            "sliced": r.stats.solver.sliced,
            "dropped_constraints": r.stats.solver.dropped,
            "query_cache_hits": r.stats.solver.query_cache_hits,
            "cex_unsat_hits": r.stats.solver.cex_unsat_hits,
            "cex_sat_hits": r.stats.solver.cex_sat_hits,
        }),
    );
    Value::Object(o)
}

/// The counterexample as `a = 1, b = -3`.
pub fn cex_text(v: &Violation) -> String {
    if v.counterexample.is_empty() {
        return "(no symbolic inputs)".into();
    }
    v.counterexample.iter().map(|(k, c)| format!("{} = {c}", sym_name_text(k))).collect::<Vec<_>>().join(", ")
}

/// A sym's name as the text shows it: as it is when it reads unambiguously in `name = value,
/// …`, else as a Lisp string (an empty name, spaces, control characters, `=` or `,` in it).
pub fn sym_name_text(k: &str) -> String {
    let plain = !k.is_empty() && k.chars().all(|c| !c.is_whitespace() && !c.is_control() && !"=,\"".contains(c));
    if plain {
        return k.to_string();
    }
    let mut out = String::from("\"");
    for c in k.chars() {
        match c {
            '"' | '\\' => {
                out.push('\\');
                out.push(c);
            }
            c if c.is_control() => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The innermost frame of `v`'s stack that lies in the file `plan` (the one named on the
/// command line), when the violation itself lies in another file (a model it loads): the
/// plan's own line on the failing path.
pub fn plan_frame<'a>(prog: &Program, v: &'a Violation, plan: &str) -> Option<&'a StackEntry> {
    let normal = crate::compile::normalize(std::path::Path::new(plan));
    let in_plan = |f: &str| f == plan || f == normal;
    if in_plan(prog.file(v.loc)) {
        return None;
    }
    v.stack.iter().find(|e| in_plan(prog.file(e.loc)))
}

/// The trace as numbered lines: `2. walk → (1,0)   at (1,0) facing east` (the position only
/// after a step that moved or turned the agent).
pub fn step_lines(steps: &[Step]) -> Vec<String> {
    steps
        .iter()
        .enumerate()
        .map(|(i, s)| match (s.moved, s.position, s.heading) {
            (true, Some((x, y)), Some(h)) => format!("{}. {}   at ({x},{y}) facing {h}", i + 1, s.text),
            (true, Some((x, y)), None) => format!("{}. {}   at ({x},{y})", i + 1, s.text),
            _ => format!("{}. {}", i + 1, s.text),
        })
        .collect()
}

/// Human-readable report with the generic presenter and no plan file.
pub fn to_text(prog: &Program, r: &RunResult) -> String {
    to_text_with(prog, r, &Generic::default(), None)
}

/// Human-readable report. Each violation leads with the line of `plan` on its path (see
/// [`plan_frame`]), then its own `file:line:col: kind: message`, its counterexample, stack,
/// trace (shaped by `p`) and what `p` adds.
pub fn to_text_with(prog: &Program, r: &RunResult, p: &dyn Presenter, plan: Option<&str>) -> String {
    let mut s = String::new();
    for v in &r.violations {
        if let Some(e) = plan.and_then(|plan| plan_frame(prog, v, plan)) {
            let at = if e.function == "<top>" { "at top level".to_string() } else { format!("in {}", e.function) };
            s.push_str(&format!(
                "{}:{}:{}: {}: {} ({at})\n",
                prog.file(e.loc),
                e.loc.line,
                e.loc.col,
                v.kind.as_str(),
                v.message
            ));
        }
        s.push_str(&format!("{}:{}:{}: {}: {}\n", prog.file(v.loc), v.loc.line, v.loc.col, v.kind.as_str(), v.message));
        s.push_str(&format!("  counterexample: {}\n", cex_text(v)));
        if v.stack.len() > 1 {
            s.push_str("  stack:\n");
            for e in &v.stack {
                s.push_str(&format!("    in {} at {}:{}:{}\n", e.function, prog.file(e.loc), e.loc.line, e.loc.col));
            }
        }
        if !v.trace.is_empty() {
            let steps = p.steps(&v.trace);
            s.push_str("  trace:\n");
            for l in step_lines(&steps) {
                s.push_str(&format!("    {l}\n"));
            }
            s.push_str(&p.after_trace(v, &steps));
        }
    }
    if r.vacuous {
        s.push_str("verdict: verified vacuously: every path was pruned by an assumption\n");
    } else {
        s.push_str(&format!("verdict: {}\n", r.verdict.as_str()));
    }
    if let Some(reason) = &r.reason {
        s.push_str(&format!("reason: {reason}\n"));
    }
    let merged = if r.stats.merges > 0 {
        format!(" ({} explored, {} merged away)", r.paths - r.stats.merges, r.stats.merges)
    } else {
        String::new()
    };
    s.push_str(&format!(
        "paths: {}{merged}, time: {:.1} ms, solver: {} queries ({} answered from models, {} without Z3, {} Z3 checks)\n",
        r.paths,
        r.time.as_secs_f64() * 1000.0,
        r.stats.solver.queries,
        r.stats.solver.model_hits,
        r.stats.solver.without_z3(),
        r.stats.solver.z3_checks
    ));
    s
}
