//! A dynamic profile of a run (issue 11, a bench option): how often each IPVL instruction
//! kind executes and which source forms the executed instructions come from, so that the
//! compiler's output is trimmed where it costs, not where it looks wasteful.
//! `SEECER_PROFILE_OPS=N` (see [`from_env`]) makes `seecer verify` run through [`run`] and
//! print the top `N` entries of each table to stderr; it runs on one worker (the observer is
//! not shared).

use super::observer::{Observer, PathId};
use crate::ipvl::{Expr, FuncId, Instr, InstrKind, Loc, Operand, Program, UnOp};
use rustc_hash::FxHashMap;
use std::fmt::Write;

/// Counts executions per instruction (by function and index; the kind and position are
/// read back from the program when the report is made).
#[derive(Default)]
pub struct ProfileObserver {
    counts: FxHashMap<(Option<FuncId>, usize), u64>,
    total: u64,
}

/// The number of entries per table that `SEECER_PROFILE_OPS` asks for, if set.
pub fn from_env() -> Option<usize> {
    let v = std::env::var("SEECER_PROFILE_OPS").ok()?;
    Some(v.trim().parse().unwrap_or(30).clamp(1, 10_000))
}

/// `engine::run` on one worker with a profile: the result and the report ([`ProfileObserver::
/// report`], `top` entries a table) of the program as run (optimised if `opts.fast` says so).
pub fn run(
    prog: &Program,
    mut opts: super::Options,
    cancel: &crate::cancel::CancelToken,
    top: usize,
) -> (super::RunResult, String) {
    let optimized = opts.fast.optimize.then(|| opts.fast.optimized(prog, opts.trace.as_deref()));
    let prog = optimized.as_ref().unwrap_or(prog);
    opts.fast.optimize = false;
    let mut solver = crate::solver::stack(opts.solver_layers, cancel);
    let mut p = ProfileObserver::new();
    let r = super::run_observed(prog, opts, cancel, &mut solver, Some(&mut p));
    let text = p.report(prog, top);
    (r, text)
}

impl Observer for ProfileObserver {
    fn on_step(&mut self, _path: PathId, func: Option<FuncId>, ip: usize) {
        *self.counts.entry((func, ip)).or_default() += 1;
        self.total += 1;
    }
}

/// The kind of an instruction, with the operator or built-in for assignments and calls.
pub fn kind_name(prog: &Program, i: &Instr) -> String {
    let op = |o: &Operand| if matches!(o, Operand::Var(_)) { "var" } else { "const" };
    match &i.kind {
        InstrKind::Label(_) => "label".into(),
        InstrKind::Assign { expr, is_let, .. } => {
            let pre = if *is_let { "let " } else { "" };
            match expr {
                Expr::Operand(o) => format!("{pre}copy {}", op(o)),
                Expr::Binary(b, _, _) => format!("{pre}binary {}", b.text()),
                Expr::Unary(u, _) => format!("{pre}unary {}", if *u == UnOp::Not { "not" } else { "neg" }),
                Expr::Call(c) if c.target.is_some() => format!("{pre}call user"),
                Expr::Call(c) => format!("{pre}call {}", prog.name(c.func)),
            }
        }
        InstrKind::Unlet(_) => "unlet".into(),
        InstrKind::Sym(..) => "sym".into(),
        InstrKind::If { cond, .. } => format!("if {}", op(cond)),
        InstrKind::Goto { .. } => "goto".into(),
        InstrKind::Assume(_) => "assume".into(),
        InstrKind::Assert(..) => "assert".into(),
        InstrKind::Return(_) => "return".into(),
        InstrKind::Call(c) if c.target.is_some() => "call(drop) user".into(),
        InstrKind::Call(c) => format!("call(drop) {}", prog.name(c.func)),
    }
}

impl ProfileObserver {
    pub fn new() -> Self {
        Self::default()
    }

    /// Instructions counted.
    pub fn total(&self) -> u64 {
        self.total
    }

    /// Executions per instruction kind ([`kind_name`]), most first.
    pub fn by_kind(&self, prog: &Program) -> Vec<(String, u64)> {
        let mut m: FxHashMap<String, u64> = FxHashMap::default();
        for (&(f, ip), &n) in &self.counts {
            if let Some(i) = prog.body(f).get(ip) {
                *m.entry(kind_name(prog, i)).or_default() += n;
            }
        }
        sorted(m)
    }

    /// The text report: per kind, per source form (`file:line:col`, with the kinds run there)
    /// and per function; `top` entries each.
    pub fn report(&self, prog: &Program, top: usize) -> String {
        let mut out = String::new();
        let pct = |n: u64| 100.0 * n as f64 / self.total.max(1) as f64;
        let _ = writeln!(out, "profile: {} instructions executed", self.total);
        let _ = writeln!(out, "-- by kind");
        for (k, n) in self.by_kind(prog).into_iter().take(top) {
            let _ = writeln!(out, "{n:>12} {:>5.1}%  {k}", pct(n));
        }
        let mut forms: FxHashMap<Loc, (u64, FxHashMap<String, u64>)> = FxHashMap::default();
        let mut funcs: FxHashMap<Option<FuncId>, u64> = FxHashMap::default();
        for (&(f, ip), &n) in &self.counts {
            let Some(i) = prog.body(f).get(ip) else { continue };
            let e = forms.entry(i.loc).or_default();
            e.0 += n;
            *e.1.entry(kind_name(prog, i)).or_default() += n;
            *funcs.entry(f).or_default() += n;
        }
        let mut forms: Vec<_> = forms.into_iter().collect();
        forms.sort_by(|a, b| b.1 .0.cmp(&a.1 .0).then(a.0.start.cmp(&b.0.start)));
        let _ = writeln!(out, "-- by source form");
        for (loc, (n, kinds)) in forms.into_iter().take(top) {
            let kinds: Vec<String> = sorted(kinds).into_iter().map(|(k, n)| format!("{k} {n}")).collect();
            let _ = writeln!(
                out,
                "{n:>12} {:>5.1}%  {}:{}:{} [{}..{}]  {}",
                pct(n),
                prog.file(loc),
                loc.line,
                loc.col,
                loc.start,
                loc.end,
                kinds.join(", ")
            );
        }
        let _ = writeln!(out, "-- by function");
        let funcs = sorted(funcs.into_iter().map(|(f, n)| {
            let name = match f {
                None => "<top level>".to_string(),
                Some(f) => {
                    let func = &prog.functions[f];
                    func.display.as_deref().map_or_else(|| prog.name(func.name).to_string(), str::to_string)
                }
            };
            (name, n)
        }));
        for (f, n) in funcs.into_iter().take(top) {
            let _ = writeln!(out, "{n:>12} {:>5.1}%  {f}", pct(n));
        }
        out
    }
}

fn sorted<K: Ord>(m: impl IntoIterator<Item = (K, u64)>) -> Vec<(K, u64)> {
    let mut v: Vec<(K, u64)> = m.into_iter().collect();
    v.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    v
}
