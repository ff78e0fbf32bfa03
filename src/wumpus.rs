//! The Wumpus World case study (paper §II-D, §IV): what is specific to it on the output side —
//! its [`Presenter`] (the action trace with the agent's room and heading, and the
//! counterexample world drawn as a grid) — and Table I (the figures of
//! the paper, and formatting ours beside them). No I/O: the binary runs the cells.

use crate::engine::state::TraceEvent;
use crate::engine::value::Value;
use crate::engine::Violation;
use crate::ipvl::{Expr, InstrKind, Name, Operand, Program};
use crate::report::{call_text, value_text, Presenter, Step};
use crate::term::Const;
use num::ToPrimitive;
use std::fmt::Write;

mod plot;
pub use plot::{ablation_svg, svg};

/// A counterexample world.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    pub size: i64,
    pub wumpus: (i64, i64),
    pub gold: (i64, i64),
    pub pits: Vec<(i64, i64)>,
}

fn int_of(cex: &[(String, Const)], name: &str) -> Option<i64> {
    cex.iter().find(|(k, _)| k == name).and_then(|(_, c)| match c {
        Const::Int(i) => i.to_i64(),
        _ => None,
    })
}

impl World {
    /// The world a counterexample describes, if it names the Wumpus World's symbols.
    pub fn from_counterexample(cex: &[(String, Const)], size: i64) -> Option<World> {
        let wumpus = (int_of(cex, "wumpus-x")?, int_of(cex, "wumpus-y")?);
        let gold = (int_of(cex, "gold-x")?, int_of(cex, "gold-y")?);
        let mut pits = Vec::new();
        for i in 1.. {
            match (int_of(cex, &format!("pit-{i}-x")), int_of(cex, &format!("pit-{i}-y"))) {
                (Some(x), Some(y)) => pits.push((x, y)),
                _ => break,
            }
        }
        Some(World { size, wumpus, gold, pits })
    }
}

/// The IPVL name of the global whose Lisp name is `lisp` (`*world-size*`), found through the
/// program's source names so the compiler's mangling (`g_world_size`) is not assumed here.
fn global(prog: &Program, lisp: &str) -> Option<Name> {
    prog.source_names.iter().find(|(_, s)| s.eq_ignore_ascii_case(lisp)).map(|(n, _)| *n)
}

/// The globals of the Wumpus World model (`examples/wumpus/wumpus-world.lisp`) whose presence
/// says a program is that model; a plan with only its own `perform` has none of them.
pub const MODEL_GLOBALS: &[&str] =
    &["*world-size*", "*agent-x*", "*agent-y*", "*facing*", "*wumpus-x*", "*wumpus-y*", "*gold-x*", "*gold-y*"];

/// Whether `prog` is (a plan over) the Wumpus World model: it defines every one of
/// [`MODEL_GLOBALS`] and a function `perform`.
pub fn is_wumpus(prog: &Program) -> bool {
    MODEL_GLOBALS.iter().all(|g| global(prog, g).is_some())
        && prog.functions.iter().any(|f| prog.source_name(f.name).eq_ignore_ascii_case("perform"))
}

/// The world size a compiled model starts with (`*world-size*`'s initial value).
pub fn world_size(prog: &Program) -> Option<i64> {
    let name = global(prog, "*world-size*")?;
    prog.top.iter().find_map(|i| match &i.kind {
        InstrKind::Assign { dst, expr: Expr::Operand(Operand::Int(v)), .. } if *dst == name => v.to_i64(),
        _ => None,
    })
}

fn prop<'a>(d: &'a Value, key: &str) -> Option<&'a Value> {
    match d {
        Value::Desig(d) => d.props.iter().find(|(k, _)| &**k == key).map(|(_, v)| v),
        _ => None,
    }
}

fn word(v: Option<&Value>) -> String {
    match v {
        Some(Value::Symbol(s)) => s.trim_start_matches(':').to_lowercase(),
        Some(v) => value_text(v),
        None => "?".into(),
    }
}

fn is_nil(v: &Value) -> bool {
    matches!(v, Value::Scalar(t) if t.as_bool() == Some(false))
}

const HEADINGS: [&str; 4] = ["north", "east", "south", "west"];

/// The steps of a Wumpus World trace: each `perform` of an action designator, replaying
/// walks and turns from the entrance (0, 0) facing north as the model does (`*facing*` 0
/// north, 1 east; a walk that returns nil bumped into a wall). A call the model would not
/// accept is shown as the generic `(perform …) → …`.
pub fn steps(trace: &[TraceEvent]) -> Vec<Step> {
    let (mut x, mut y, mut facing) = (0i64, 0i64, 0usize);
    let mut out = Vec::new();
    for e in trace {
        let result = e.result.as_ref().map(value_text);
        let res = result.clone().unwrap_or_else(|| "…".into());
        let d = e.args.first().filter(|_| e.args.len() == 1);
        let kind = d.map(|d| word(prop(d, ":TYPE"))).unwrap_or_default();
        let args: Vec<String> = e.args.iter().map(value_text).collect();
        let mut moved = false;
        let text = match (kind.as_str(), d) {
            ("turning", Some(d)) => {
                let dir = word(prop(d, ":DIRECTION"));
                match dir.as_str() {
                    "right" => facing = (facing + 1) % 4,
                    "left" => facing = (facing + 3) % 4,
                    _ => {}
                }
                moved = true;
                format!("turn {dir}")
            }
            ("walking", Some(_)) => {
                moved = true;
                // Still running (no result): the violation is in the room it walked into.
                if e.result.as_ref().is_some_and(is_nil) {
                    "walk → bump".to_string()
                } else {
                    match facing {
                        0 => y += 1,
                        1 => x += 1,
                        2 => y -= 1,
                        _ => x -= 1,
                    }
                    format!("walk → ({x},{y})")
                }
            }
            ("perceive", Some(d)) => format!("perceive {} → {res}", word(prop(d, ":SIGNAL"))),
            ("grabbing", Some(_)) => format!("grab → {res}"),
            ("shooting", Some(_)) => format!("shoot → {res}"),
            ("climbing", Some(_)) => format!("climb → {res}"),
            _ => call_text("perform", &args, result.as_deref()),
        };
        let action = match text.split_once(' ') {
            Some((w, _)) if !w.starts_with('(') => w.to_string(),
            _ => "perform".to_string(),
        };
        out.push(Step { action, args, text, result, position: Some((x, y)), heading: Some(HEADINGS[facing]), moved });
    }
    out
}

/// The action trace of a violating path, one line per `perform` (unnumbered), and the rooms
/// the agent occupied (starting at (0, 0)).
pub fn trace_lines(trace: &[TraceEvent]) -> (Vec<String>, Vec<(i64, i64)>) {
    let steps = steps(trace);
    (steps.iter().map(|s| s.text.clone()).collect(), rooms(&steps))
}

/// The rooms the agent occupied: the entrance, then each room a walk entered.
fn rooms(steps: &[Step]) -> Vec<(i64, i64)> {
    let mut rooms = vec![(0, 0)];
    for s in steps {
        if let Some(p) = s.position.filter(|p| rooms.last() != Some(p)) {
            rooms.push(p);
        }
    }
    rooms
}

/// The presenter for `prog`: the Wumpus World's when the program is that model, else the
/// generic one (the CLI and the language server choose alike).
pub fn presenter_for(prog: &Program) -> Box<dyn Presenter> {
    if is_wumpus(prog) {
        Box::new(WumpusPresenter::new(prog))
    } else {
        Box::new(crate::report::Generic::default())
    }
}

/// The Wumpus World's [`Presenter`]: the replayed trace and the counterexample world drawn as
/// a grid.
pub struct WumpusPresenter {
    /// The model's `*world-size*`, if it starts with a literal one.
    pub size: Option<i64>,
}

impl WumpusPresenter {
    pub fn new(prog: &Program) -> WumpusPresenter {
        WumpusPresenter { size: world_size(prog) }
    }
}

impl Presenter for WumpusPresenter {
    fn steps(&self, trace: &[TraceEvent]) -> Vec<Step> {
        steps(trace)
    }

    fn after_trace(&self, v: &Violation, steps: &[Step]) -> String {
        let mut s = String::new();
        if let Some(w) = self.size.and_then(|n| World::from_counterexample(&v.counterexample, n)) {
            s.push_str("  world:\n");
            for l in draw(&w, &rooms(steps)).lines() {
                let _ = writeln!(s, "    {l}");
            }
        }
        s
    }
}

/// Draws `w` with the agent's path (`rooms`, the last one where the violation happened).
pub fn draw(w: &World, rooms: &[(i64, i64)]) -> String {
    let n = w.size.max(1);
    let mut s = String::new();
    let sep = format!("    +{}\n", "----+".repeat(n as usize));
    s.push_str(&sep);
    for y in (0..n).rev() {
        let _ = write!(s, "{y:>3} |");
        for x in 0..n {
            let mut cell = String::new();
            if (x, y) == (0, 0) {
                cell.push('A');
            }
            if w.wumpus == (x, y) {
                cell.push('W');
            }
            if w.gold == (x, y) {
                cell.push('G');
            }
            if w.pits.contains(&(x, y)) {
                cell.push('P');
            }
            if rooms.last() == Some(&(x, y)) {
                cell.push('@');
            } else if rooms.contains(&(x, y)) {
                cell.push('*');
            }
            let _ = write!(s, "{cell:^4}|");
        }
        s.push('\n');
        s.push_str(&sep);
    }
    s.push_str("     ");
    for x in 0..n {
        let _ = write!(s, "{x:^5}");
    }
    s.push('\n');
    s.push_str("legend: A entrance (0,0)  W Wumpus  G gold  P pit  * agent's path  @ agent at the violation\n");
    s
}

/// A row of Table I: plan, pits, and per size 3..=10 (time in seconds, paths); `None` is TO.
pub type PaperRow = (&'static str, u32, [Option<(f64, u64)>; 8]);

/// The paper's Table I.
pub const PAPER: &[PaperRow] = &[
    (
        "slalom",
        0,
        [
            Some((1.0, 10)),
            Some((3.0, 22)),
            Some((7.0, 38)),
            Some((14.0, 58)),
            Some((27.0, 82)),
            Some((46.0, 110)),
            Some((60.0, 142)),
            Some((120.0, 178)),
        ],
    ),
    (
        "slalom",
        1,
        [
            Some((2.0, 13)),
            Some((5.0, 31)),
            Some((14.0, 55)),
            Some((32.0, 85)),
            Some((60.0, 121)),
            Some((120.0, 163)),
            Some((180.0, 211)),
            Some((360.0, 265)),
        ],
    ),
    (
        "slalom",
        5,
        [
            Some((2.0, 4)),
            Some((7.0, 19)),
            Some((26.0, 43)),
            Some((60.0, 73)),
            Some((180.0, 109)),
            Some((300.0, 151)),
            Some((540.0, 199)),
            Some((960.0, 153)),
        ],
    ),
    (
        "column-wise",
        0,
        [
            Some((1.0, 6)),
            Some((4.0, 13)),
            Some((11.0, 22)),
            Some((26.0, 33)),
            Some((54.0, 46)),
            Some((120.0, 61)),
            Some((180.0, 78)),
            Some((240.0, 97)),
        ],
    ),
    (
        "column-wise",
        1,
        [
            Some((5.0, 21)),
            Some((40.0, 102)),
            Some((180.0, 306)),
            Some((720.0, 722)),
            Some((2040.0, 1464)),
            Some((5580.0, 2670)),
            Some((13140.0, 4502)),
            Some((28560.0, 7146)),
        ],
    ),
    (
        "column-wise",
        5,
        [Some((1.0, 2)), Some((60.0, 115)), Some((1260.0, 1319)), Some((13740.0, 10357)), None, None, None, None],
    ),
];

/// The paper's figure for a cell, if the table has one.
pub fn paper(plan: &str, pits: u32, size: u32) -> Option<Option<(f64, u64)>> {
    let row = PAPER.iter().find(|(p, k, _)| *p == plan && *k == pits)?;
    row.2.get(size.checked_sub(3)? as usize).copied()
}

/// One measured cell of the table.
#[derive(Clone, Debug)]
pub struct Cell {
    pub plan: String,
    pub size: u32,
    pub pits: u32,
    /// Seconds, or `None` if the cell timed out.
    pub time: Option<f64>,
    /// Paths as the paper counts them: with state merging, each merged state counts as the
    /// paths it stands for (`RunResult::paths`), so the #P column stays comparable.
    pub paths: u64,
    /// States merged away (`Stats::merges`): `paths - merged` states were explored.
    pub merged: u64,
    pub verdict: String,
    /// The process's peak resident memory during the cell, in bytes (where Linux tells).
    pub peak_bytes: Option<u64>,
    /// The SBCL brute-force baseline, if it was run.
    pub baseline: Option<Baseline>,
}

/// Running the plan under SBCL on every assignment of the world's symbols.
#[derive(Clone, Debug)]
pub struct Baseline {
    /// Assignments run, and how many were valid worlds (not pruned by an `assume`).
    pub runs: u64,
    pub worlds: u64,
    /// Worlds where the plan violated a property.
    pub violations: u64,
    /// Wall time of the whole SBCL process (reading and compiling the plan included).
    pub time: f64,
}

/// Runs `plan` under SBCL with `prelude`'s `brute` mode on a `size`×`size` world with `pits`
/// pits, and reads its summary line.
pub fn run_sbcl(prelude: &str, plan: &str, size: u32, pits: u32) -> Result<Baseline, String> {
    let start = std::time::Instant::now();
    let out = std::process::Command::new("sbcl")
        .arg("--script")
        .arg(prelude)
        .arg("brute")
        .arg(plan)
        .arg(format!("world-size={size}"))
        .arg(format!("pit-count={pits}"))
        .stdin(std::process::Stdio::null())
        .output()
        .map_err(|e| format!("cannot run sbcl: {e}"))?;
    let time = start.elapsed().as_secs_f64();
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().find(|l| l.starts_with("RUNS ")).ok_or_else(|| {
        format!("sbcl printed no summary ({}): {}", out.status, String::from_utf8_lossy(&out.stderr).trim())
    })?;
    let words: Vec<&str> = line.split_whitespace().collect();
    let field = |name: &str| -> Result<u64, String> {
        let i = words.iter().position(|w| *w == name).ok_or_else(|| format!("no {name} in `{line}`"))?;
        words.get(i + 1).and_then(|v| v.parse().ok()).ok_or_else(|| format!("bad {name} in `{line}`"))
    };
    let (runs, ok, violations) = (field("RUNS")?, field("OK")?, field("VIOLATIONS")?);
    Ok(Baseline { runs, worlds: ok + violations, violations, time })
}

/// The number of assignments the brute force runs through: every sym (Wumpus, gold, each
/// pit; x and y) over the `size` rooms of a row.
pub fn assignments(size: u32, pits: u32) -> Option<u64> {
    (size as u64).checked_pow(2 * (pits + 2))
}

/// Human-readable seconds as the paper writes them (`1s`, `2m`, `3h49m`), but more precise
/// below a minute.
pub fn fmt_time(t: f64) -> String {
    if t < 1.0 {
        format!("{:.0}ms", t * 1000.0)
    } else if t < 60.0 {
        format!("{t:.1}s")
    } else if t < 3600.0 {
        format!("{}m{:02}s", (t / 60.0) as u64, (t % 60.0) as u64)
    } else {
        format!("{}h{:02}m", (t / 3600.0) as u64, ((t % 3600.0) / 60.0) as u64)
    }
}

fn fmt_paper(t: f64) -> String {
    if t < 60.0 {
        format!("{t:.0}s")
    } else if t < 3600.0 {
        format!("{:.0}m", t / 60.0)
    } else {
        format!("{}h{:02}m", (t / 3600.0) as u64, ((t % 3600.0) / 60.0).round() as u64)
    }
}

/// Markdown: per plan, rows by pit count with our T and #P and the paper's beside them.
pub fn markdown(cells: &[Cell], timeout: f64) -> String {
    let mut s = String::new();
    let mut plans: Vec<&str> = Vec::new();
    for c in cells {
        if !plans.contains(&c.plan.as_str()) {
            plans.push(&c.plan);
        }
    }
    for plan in plans {
        let mine: Vec<&Cell> = cells.iter().filter(|c| c.plan == plan).collect();
        let mut sizes: Vec<u32> = mine.iter().map(|c| c.size).collect();
        sizes.sort();
        sizes.dedup();
        let mut pits: Vec<u32> = mine.iter().map(|c| c.pits).collect();
        pits.sort();
        pits.dedup();
        let faulty = plan.ends_with("-faulty");
        let _ = writeln!(s, "### {plan}{}\n", if faulty { " (time to the first counterexample)" } else { "" });
        let _ = write!(s, "| pits | |");
        for n in &sizes {
            let _ = write!(s, " {n}×{n} |");
        }
        let _ = write!(s, "\n|---|---|");
        for _ in &sizes {
            s.push_str("---|");
        }
        s.push('\n');
        for k in &pits {
            let get = |n: u32| mine.iter().find(|c| c.size == n && c.pits == *k);
            let _ = write!(s, "| {k} | T |");
            for n in &sizes {
                let ours = match get(*n) {
                    Some(Cell { time: Some(t), .. }) => fmt_time(*t),
                    Some(_) => format!("TO ({timeout}s)"),
                    None => "—".into(),
                };
                let theirs = match paper(plan, *k, *n) {
                    Some(Some((t, _))) => fmt_paper(t),
                    Some(None) => "TO".into(),
                    None => "—".into(),
                };
                if faulty {
                    let _ = write!(s, " {ours} |");
                } else {
                    let _ = write!(s, " {ours} ({theirs}) |");
                }
            }
            if mine.iter().any(|c| c.baseline.is_some()) {
                let _ = write!(s, "\n| | SBCL |");
                for n in &sizes {
                    let cell = match get(*n) {
                        Some(Cell { baseline: Some(b), time, .. }) => match time {
                            Some(t) if *t > 0.0 => {
                                format!("{} ({} worlds, {:.1}×)", fmt_time(b.time), b.worlds, b.time / t)
                            }
                            _ => format!("{} ({} worlds)", fmt_time(b.time), b.worlds),
                        },
                        _ => "—".into(),
                    };
                    let _ = write!(s, " {cell} |");
                }
            }
            if mine.iter().any(|c| c.peak_bytes.is_some()) {
                let _ = write!(s, "\n| | MiB |");
                for n in &sizes {
                    let cell = match get(*n).and_then(|c| c.peak_bytes) {
                        Some(b) => format!("{}", b >> 20),
                        None => "—".into(),
                    };
                    let _ = write!(s, " {cell} |");
                }
            }
            let _ = write!(s, "\n| | #P |");
            for n in &sizes {
                let ours = match get(*n) {
                    Some(Cell { time: Some(_), paths, merged: 0, .. }) => paths.to_string(),
                    Some(Cell { time: Some(_), paths, merged, .. }) => {
                        format!("{paths} [{} explored]", paths.saturating_sub(*merged))
                    }
                    Some(_) => "—".into(),
                    None => "—".into(),
                };
                let theirs = match paper(plan, *k, *n) {
                    Some(Some((_, p))) => p.to_string(),
                    _ => "—".into(),
                };
                if faulty {
                    let _ = write!(s, " {ours} |");
                } else {
                    let _ = write!(s, " {ours} ({theirs}) |");
                }
            }
            s.push('\n');
        }
        s.push('\n');
    }
    s.push_str(
        "Ours, with the paper's figure in parentheses (T: time, #P: paths; TO: timeout; \
         with state merging, [N explored]: the states explored, each merged state counted as its paths in #P).\n",
    );
    if cells.iter().any(|c| c.baseline.is_some()) {
        s.push_str(
            "SBCL: the plan run under SBCL on every assignment of the world's symbols (valid worlds counted), \
             and that time over ours (above 1: seecer is faster). MiB: peak resident memory.\n",
        );
    }
    s
}

pub fn csv(cells: &[Cell]) -> String {
    let mut s = String::from(
        "plan,size,pits,verdict,time_s,paths,merged,paper_time_s,paper_paths,peak_mib,sbcl_time_s,sbcl_worlds\n",
    );
    for c in cells {
        let (pt, pp) = match paper(&c.plan, c.pits, c.size) {
            Some(Some((t, p))) => (t.to_string(), p.to_string()),
            Some(None) => ("TO".into(), String::new()),
            None => (String::new(), String::new()),
        };
        let t = c.time.map(|t| format!("{t:.3}")).unwrap_or_else(|| "TO".into());
        let mem = c.peak_bytes.map(|b| (b >> 20).to_string()).unwrap_or_default();
        let (bt, bw) = match &c.baseline {
            Some(b) => (format!("{:.3}", b.time), b.worlds.to_string()),
            None => (String::new(), String::new()),
        };
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            c.plan, c.size, c.pits, c.verdict, t, c.paths, c.merged, pt, pp, mem, bt, bw
        );
    }
    s
}

pub fn json(cells: &[Cell]) -> serde_json::Value {
    serde_json::Value::Array(
        cells
            .iter()
            .map(|c| {
                let paper = paper(&c.plan, c.pits, c.size).flatten();
                serde_json::json!({
                    "plan": c.plan, "size": c.size, "pits": c.pits, "verdict": c.verdict,
                    "time_s": c.time, "paths": c.paths, "merged": c.merged,
                    "paper_time_s": paper.map(|p| p.0), "paper_paths": paper.map(|p| p.1),
                    "peak_bytes": c.peak_bytes,
                    "sbcl": c.baseline.as_ref().map(|b| serde_json::json!({
                        "time_s": b.time, "runs": b.runs, "worlds": b.worlds, "violations": b.violations,
                    })),
                })
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_figures_are_where_the_table_has_them() {
        assert_eq!(paper("slalom", 0, 3), Some(Some((1.0, 10))));
        assert_eq!(paper("column-wise", 5, 7), Some(None));
        assert_eq!(paper("column-wise", 1, 10), Some(Some((28560.0, 7146))));
        assert_eq!(paper("slalom-faulty", 0, 3), None);
        assert_eq!(fmt_time(0.5), "500ms");
        assert_eq!(fmt_time(75.0), "1m15s");
        assert_eq!(fmt_paper(13740.0), "3h49m");
    }
}
