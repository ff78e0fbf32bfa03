//! A violation's counterexample for the editor: the world as `seecer verify` draws it, the
//! action trace step by step, and `--set` values that pin the world for a replay.

use super::text::{Encoding, Range, Text};
use crate::engine::Violation;
use crate::ipvl::Program;
use crate::syntax::{self, FormKind};
use crate::term::Const;
use crate::wumpus;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

fn heading(f: i64) -> &'static str {
    ["north", "east", "south", "west"][f.rem_euclid(4) as usize]
}

/// The `seecer verify` text of one violation: location, counterexample, stack, trace, world.
fn text(prog: &Program, v: &Violation, size: Option<i64>) -> String {
    let mut s = String::new();
    s.push_str(&format!("{}:{}:{}: {}: {}\n", prog.file(v.loc), v.loc.line, v.loc.col, v.kind.as_str(), v.message));
    s.push_str(&format!("  counterexample: {}\n", crate::report::cex_text(v)));
    if v.stack.len() > 1 {
        s.push_str("  stack:\n");
        for e in &v.stack {
            s.push_str(&format!("    in {} at {}:{}:{}\n", e.function, prog.file(e.loc), e.loc.line, e.loc.col));
        }
    }
    if v.trace.is_empty() {
        return s;
    }
    let (lines, rooms) = wumpus::trace_lines(&v.trace);
    s.push_str("  trace:\n");
    for (i, l) in lines.iter().enumerate() {
        s.push_str(&format!("    {:>3}. {l}\n", i + 1));
    }
    if let Some(w) = size.and_then(|n| wumpus::World::from_counterexample(&v.counterexample, n)) {
        s.push_str("  world:\n");
        for l in wumpus::draw(&w, &rooms).lines() {
            s.push_str(&format!("    {l}\n"));
        }
    }
    s
}

/// The global variables at the violation by their Lisp names, printed as Lisp prints them.
pub fn state(prog: &Program, v: &Violation) -> Vec<(String, String)> {
    v.globals.iter().map(|(n, x)| (prog.source_name(*n).to_string(), x.to_string())).collect()
}

/// One step of the action trace.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceStep {
    /// From 1.
    pub step: usize,
    pub action: String,
    pub args: Vec<String>,
    pub result: Option<String>,
    /// As `seecer verify` prints it (`walk → (0,1)`).
    pub text: String,
    /// The agent's room and heading after the step (Wumpus World only).
    pub position: Option<(i64, i64)>,
    pub heading: Option<&'static str>,
}

/// The Wumpus World of a counterexample, for drawing it.
#[derive(Clone, Debug, PartialEq)]
pub struct WumpusView {
    pub size: i64,
    pub wumpus: (i64, i64),
    pub gold: (i64, i64),
    pub pits: Vec<(i64, i64)>,
    /// The agent's path.
    pub rooms: Vec<(i64, i64)>,
}

/// `seecer.showCounterexample`'s answer (see notes/lsp-contract.md).
#[derive(Clone, Debug, PartialEq)]
pub struct CounterexampleView {
    /// What `seecer verify` prints for the violation.
    pub text: String,
    /// The counterexample's values.
    pub world: Vec<(String, Const)>,
    pub trace: Vec<TraceStep>,
    /// `Some` when the program is a Wumpus World whose world the counterexample fixes.
    pub wumpus: Option<WumpusView>,
    /// The globals at the violation ([`state`]).
    pub state: Vec<(String, String)>,
    pub kind: &'static str,
    pub message: String,
    /// The violated form: its file and range there (if the context read it).
    pub path: String,
    pub range: Option<Range>,
}

pub fn show(prog: &Program, v: &Violation, texts: &BTreeMap<String, Text>, enc: Encoding) -> CounterexampleView {
    let size = wumpus::world_size(prog);
    let (lines, _) = wumpus::trace_lines(&v.trace);
    let world = size.and_then(|n| wumpus::World::from_counterexample(&v.counterexample, n));
    let mut facing = 0i64;
    let mut trace = Vec::new();
    for (i, (e, line)) in v.trace.iter().zip(&lines).enumerate() {
        let (_, rooms) = wumpus::trace_lines(&v.trace[..=i]);
        if let Some(dir) = line.strip_prefix("turn ") {
            facing += if dir == "right" { 1 } else { 3 };
        }
        let pos = rooms.last().copied();
        trace.push(TraceStep {
            step: i + 1,
            action: line.split_whitespace().next().unwrap_or("").to_string(),
            args: e.args.iter().map(|a| a.to_string()).collect(),
            result: e.result.as_ref().map(|r| r.to_string()),
            text: line.clone(),
            position: world.as_ref().and(pos),
            heading: world.as_ref().map(|_| heading(facing)),
        });
    }
    let file = super::compile::normalize(Path::new(prog.file(v.loc)));
    let range = texts.get(&file).map(|t| t.range(v.loc.start as usize, v.loc.end as usize, enc));
    let wumpus = world.map(|w| WumpusView {
        size: w.size,
        wumpus: w.wumpus,
        gold: w.gold,
        pits: w.pits.clone(),
        rooms: wumpus::trace_lines(&v.trace).1,
    });
    CounterexampleView {
        text: text(prog, v, size),
        world: v.counterexample.clone(),
        trace,
        wumpus,
        state: state(prog, v),
        kind: v.kind.as_str(),
        message: v.message.clone(),
        path: file,
        range,
    }
}

fn lisp_value(c: &Const) -> String {
    match c {
        Const::Bool(b) => if *b { "t" } else { "nil" }.into(),
        Const::Int(i) => i.to_string(),
        Const::Real(r) => r.to_string(),
        Const::Str(s) => format!("{s:?}"),
    }
}

/// Top-level `(defvar|defparameter *v* (sym-… 'name …))`: sym name → variable name (`v`).
fn sym_globals(texts: &[(String, Arc<str>)]) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    for (_, t) in texts {
        for f in syntax::parse(t).forms() {
            if !f.is_list() || !matches!(super::compile::head_name(&f).as_deref(), Some("DEFVAR" | "DEFPARAMETER")) {
                continue;
            }
            let items = f.items();
            let (Some(var), Some(init)) = (items.get(1).and_then(|x| x.as_symbol()), items.get(2)) else { continue };
            if !(init.is_list() && super::compile::head_name(init).is_some_and(|h| h.starts_with("SYM-"))) {
                continue;
            }
            let name = match init.items().get(1).map(|n| (n.kind(), n.items())) {
                Some((FormKind::Prefixed(_), inner)) => inner.first().and_then(|s| s.as_symbol()).map(|s| s.name),
                Some((FormKind::Str(s), _)) => Some(s.to_uppercase()),
                _ => None,
            };
            if let Some(n) = name {
                m.insert(n.to_lowercase(), var.name.trim_matches('*').to_lowercase());
            }
        }
    }
    m
}

/// Text that pins the counterexample's world: `--set` values for the command line (and as
/// `;; set:` lines of a `tests/cpl` plan), comments for inputs no global holds.
pub fn as_test(
    entry: &str,
    prog: &Program,
    v: &Violation,
    texts: &[(String, Arc<str>)],
    settings: &super::Settings,
) -> String {
    let globals = sym_globals(texts);
    let mut set: Vec<(String, String)> = settings.set.clone();
    let mut unpinned = Vec::new();
    let put = |set: &mut Vec<(String, String)>, k: &str, v: String| {
        set.retain(|(n, _)| n != k);
        set.push((k.to_string(), v));
    };
    let size = wumpus::world_size(prog);
    let world = size.and_then(|n| wumpus::World::from_counterexample(&v.counterexample, n));
    for (k, c) in &v.counterexample {
        if let Some(var) = globals.get(k) {
            put(&mut set, var, lisp_value(c));
        } else if !(world.is_some() && k.starts_with("pit-")) {
            unpinned.push(format!("{k} = {}", lisp_value(c)));
        }
    }
    if let Some(w) = &world {
        // The model makes its pits in a loop over *pit-count*: pin the list instead.
        let pits: Vec<String> = w.pits.iter().rev().map(|(x, y)| format!("({x} {y})")).collect();
        put(&mut set, "pit-count", "0".into());
        put(&mut set, "pits", format!("'({})", pits.join(" ")));
    }
    let mut s = format!(
        ";; counterexample of {} at {}:{}:{}: {}\n",
        v.kind.as_str(),
        prog.file(v.loc),
        v.loc.line,
        v.loc.col,
        v.message
    );
    let args: Vec<String> =
        set.iter()
            .map(|(k, v)| {
                if v.contains(['\'', ' ', '(', '"']) {
                    format!("--set \"{k}={v}\"")
                } else {
                    format!("--set {k}={v}")
                }
            })
            .collect();
    s.push_str(&format!(";; replay: seecer verify {entry} {}\n", args.join(" ")));
    s.push_str("; expect: violated\n");
    for (k, v) in &set {
        s.push_str(&format!(";; set: {k}={v}\n"));
    }
    for u in unpinned {
        s.push_str(&format!(";; not pinned (no global holds it): {u}\n"));
    }
    s
}
