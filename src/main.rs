//! The `seecer` command line: reads files, runs the library, prints, sets the exit code
//! (0 verified, 1 violated, 2 unknown, 3 bad input or usage).

mod compile_memory;

use clap::{Parser, Subcommand};
use seecer::cancel::CancelToken;
use seecer::diag::{Diagnostic, FileId, Severity};
use seecer::engine::{self, Options, Progress, ProgressFn, Strategy, Verdict};
use std::io::{IsTerminal, Write};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "seecer", version, about = "Symbolic verification of CRAM plans (IPVL + SEECER)")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(clap::Args, Clone)]
struct RunArgs {
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Stop at the first violation.
    #[arg(long)]
    first: bool,
    /// Stop after this many terminated paths (verdict unknown if more remain).
    #[arg(long, value_name = "N")]
    max_paths: Option<u64>,
    /// Cut a path after this many instructions (verdict unknown).
    #[arg(long, value_name = "N", default_value_t = engine::DEFAULT_MAX_STEPS)]
    max_steps: u64,
    /// Cut a path whose call stack grows deeper than this (verdict unknown).
    #[arg(long, value_name = "N", default_value_t = engine::DEFAULT_MAX_DEPTH)]
    max_depth: usize,
    /// Stop when more than this many paths wait to be explored (verdict unknown).
    #[arg(long, value_name = "N", default_value_t = engine::DEFAULT_MAX_FRONTIER)]
    max_frontier: usize,
    /// Stop when the process's resident memory passes this many MiB (verdict unknown).
    #[arg(long, value_name = "MIB", default_value_t = engine::DEFAULT_MAX_MEMORY >> 20)]
    max_memory: u64,
    /// Stop after this many seconds (verdict unknown).
    #[arg(long, value_name = "S")]
    timeout: Option<f64>,
    /// Search strategy.
    #[arg(long, value_parser = ["dfs", "bfs"], default_value = "dfs")]
    strategy: String,
    /// Solver layers in front of Z3: `all`, `none`, or a list such as `all,-cex-cache`
    /// (domain, independence, query-cache, cex-cache, cores, lia, decide, fd, fd-setup, cex-fast,
    /// lazy-z3, intervals).
    #[arg(long, value_name = "LIST")]
    solver_layers: Option<String>,
    /// The interpreter's fast paths: `all`, `none`, or a list such as `all,-concrete`
    /// (concrete: no terms for concrete operations; resolved: built-ins resolved at start).
    #[arg(long, value_name = "LIST")]
    fast_paths: Option<String>,
    /// Worker threads, 1 to 64 (default: the machine's cores; depth-first search only).
    #[arg(long, value_name = "N", value_parser = parse_jobs)]
    jobs: Option<usize>,
    /// Branches of `par`, `pursue`, `try-all`: every interleaving of their `perform` steps
    /// (all: reduced by sleep sets and state matching) or textual order (one); to measure
    /// the reduction: sleep (sleep sets only), matching (state matching only), all-unreduced.
    #[arg(long, value_parser = ["all", "sleep", "matching", "all-unreduced", "one"], default_value = "all")]
    par: String,
    /// State merging where the sides of a symbolic branch meet again: never, whenever sound,
    /// or when no differing variable feeds a later branch (default auto, or `SEECER_MERGE`).
    #[arg(long, value_parser = ["off", "always", "auto"])]
    merge: Option<String>,
}

#[derive(clap::Args, Clone)]
struct PlanArgs {
    /// The plan (annotated CPL); files it `load`s are read relative to it.
    plan: String,
    /// Replace the initial value of `*NAME*` (repeatable), e.g. `--set world-size=5`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Files outside this directory cannot be loaded (default: the plan's directory).
    #[arg(long, value_name = "DIR")]
    root: Option<String>,
}

#[derive(clap::Args, Clone)]
struct TableArgs {
    /// Plans (files `DIR/PLAN.lisp`), comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "slalom,column-wise,slalom-faulty,column-wise-faulty")]
    plans: Vec<String>,
    /// World sizes: `A..B` or a comma-separated list.
    #[arg(long, default_value = "3..10")]
    sizes: String,
    /// Pit counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0,1,5")]
    pits: Vec<u32>,
    /// Per-cell timeout in seconds.
    #[arg(long, default_value_t = 600.0)]
    timeout: f64,
    #[arg(long, value_parser = ["md", "csv", "json"], default_value = "md")]
    format: String,
    /// Also draw time and paths against world size (log scale), ours and the paper's, as SVG
    /// (with `--ablation`: each configuration's time relative to the first, per cell).
    #[arg(long, value_name = "FILE")]
    svg: Option<String>,
    /// Where the plans are.
    #[arg(long, default_value = "examples/wumpus")]
    dir: String,
    /// Also run each cell's plan under SBCL on every assignment of the world (brute force) and
    /// print its time and the ratio to ours.
    #[arg(long, value_parser = ["sbcl"])]
    baseline: Option<String>,
    /// Skip the baseline in cells with more assignments than this.
    #[arg(long, value_name = "N", default_value_t = 2_000_000)]
    baseline_bound: u64,
    /// The SBCL prelude (`sbcl --script PRELUDE brute PLAN`).
    #[arg(long, value_name = "FILE", default_value = "lisp/seecer-prelude.lisp")]
    prelude: String,
    /// Solver layers (as for `verify`).
    #[arg(long, value_name = "LIST")]
    solver_layers: Option<String>,
    /// Worker threads per cell (as for `verify`).
    #[arg(long, value_name = "N", value_parser = parse_jobs)]
    jobs: Option<usize>,
    /// State merging (as for `verify`; default auto, or `SEECER_MERGE`).
    #[arg(long, value_parser = ["off", "always", "auto"])]
    merge: Option<String>,
    /// Instead of the table: run each cell with every solver layer on, with each one off, with
    /// none, and with one worker against `--jobs`, and print the times and their ratios.
    #[arg(long)]
    ablation: bool,
    /// The case study: the Wumpus World (the paper's Table I) or the household
    /// (`examples/household`, objects 1-4 × retry bound 1-3; docs/household.md).
    #[arg(long = "case", value_parser = ["wumpus", "household"], default_value = "wumpus")]
    case: String,
}

/// `--jobs`: each worker has its own Z3 context (about 15 MB before it explores anything), so
/// the number is bounded; more workers than cores only cost memory.
fn parse_jobs(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if (1..=engine::MAX_JOBS).contains(&n) => Ok(n),
        _ => Err(format!("expected a number of workers from 1 to {}", engine::MAX_JOBS)),
    }
}

#[derive(Subcommand)]
enum Cmd {
    /// Verify an IPVL program.
    Run {
        file: String,
        #[command(flatten)]
        args: RunArgs,
    },
    /// Compile a CPL plan (and what it loads) to IPVL.
    Compile {
        #[command(flatten)]
        plan: PlanArgs,
        /// Write the IPVL here instead of stdout.
        #[arg(short = 'o', value_name = "OUT.ipvl")]
        out: Option<String>,
        /// Stop when the process's resident memory passes this many MiB (exit 2, unknown).
        #[arg(long, value_name = "MIB", default_value_t = engine::DEFAULT_MAX_MEMORY >> 20)]
        max_memory: u64,
    },
    /// Compile a CPL plan and verify it.
    Verify {
        #[command(flatten)]
        plan: PlanArgs,
        #[command(flatten)]
        args: RunArgs,
    },
    /// Reproduce the paper's Table I on the Wumpus World plans.
    Table(TableArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 3 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let mut cli = cli;
    if let Err(e) = apply_seecer_toml(&mut cli.cmd) {
        eprintln!("{}", whole_file("seecer.toml", Severity::Error, e.to_string()));
        return ExitCode::from(3);
    }
    // Term walks are iterative; the stack is for the compiler's recursion over nested forms.
    let worker = std::thread::Builder::new().stack_size(WORKER_STACK).spawn(move || match cli.cmd {
        Cmd::Run { file, args } => cmd_run(&file, &args),
        Cmd::Compile { plan, out, max_memory } => {
            cmd_compile(&plan, out.as_deref(), max_memory.saturating_mul(1 << 20))
        }
        Cmd::Verify { plan, args } => cmd_verify(&plan, &args),
        Cmd::Table(t) if t.case == "household" => cmd_household_table(t.timeout),
        Cmd::Table(t) => cmd_table(&t),
    });
    match worker.map(|h| h.join()) {
        Ok(Ok(code)) => ExitCode::from(code),
        _ => {
            eprintln!("seecer: internal error");
            ExitCode::from(4)
        }
    }
}

/// The worker thread's stack: 16 MiB (terms of any depth need no stack; see
/// `tests/deep_terms.rs`).
const WORKER_STACK: usize = 16 << 20;

/// `seecer.toml` in the current directory (the language server reads it at the workspace
/// root): its `[set]` values come before the command line's `--set`s (so those win), its
/// `max-paths` and `timeout` apply when the options are not given.
fn apply_seecer_toml(cmd: &mut Cmd) -> Result<(), String> {
    let Some(cfg) = seecer::analysis::config::read_toml("seecer.toml")? else { return Ok(()) };
    let (plan, args) = match cmd {
        Cmd::Verify { plan, args } => (Some(plan), Some(args)),
        Cmd::Compile { plan, .. } => (Some(plan), None),
        Cmd::Run { args, .. } => (None, Some(args)),
        Cmd::Table { .. } => (None, None),
    };
    if let Some(p) = plan {
        let mut set: Vec<String> = cfg.set.iter().map(|(k, v)| format!("{k}={v}")).collect();
        set.append(&mut p.set);
        p.set = set;
    }
    if let Some(a) = args {
        a.max_paths = a.max_paths.or(cfg.max_paths);
        a.timeout = a.timeout.or(cfg.timeout);
    }
    Ok(())
}

/// A diagnostic about the file `path` as a whole (`path:1:1: severity: message`).
fn whole_file(path: &str, severity: Severity, message: String) -> Diagnostic {
    Diagnostic::whole_file(FileId::normalized(path), severity, message)
}

/// Reads a file named on the command line (only a regular file of at most 64 MiB).
/// On failure, the diagnostic (already printed to stderr).
fn read(file: &str) -> Result<String, Diagnostic> {
    use seecer::loader::FileSource;
    match seecer::loader::DiskSource.read(file, None) {
        Ok(t) => Ok(t.to_string()),
        Err(e) => {
            let d = whole_file(file, Severity::Error, format!("cannot read file: {e}"));
            eprintln!("{d}");
            Err(d)
        }
    }
}

fn options(args: &RunArgs) -> Result<Options, String> {
    if let Some(t) = args.timeout {
        if !(t.is_finite() && t > 0.0) {
            return Err(format!("--timeout must be a positive number of seconds, got {t}"));
        }
    }
    let layers = match &args.solver_layers {
        Some(l) => seecer::solver::Layers::parse(l).map_err(|e| format!("--solver-layers: {e}"))?,
        None => seecer::solver::Layers::default(),
    };
    let fast = match &args.fast_paths {
        Some(l) => engine::fast::FastPaths::parse(l).map_err(|e| format!("--fast-paths: {e}"))?,
        None => engine::fast::FastPaths::default(),
    };
    let show = !args.json && std::io::stderr().is_terminal();
    let progress: Option<ProgressFn> = if show {
        Some(Box::new(|p: &Progress| {
            if p.elapsed.as_secs_f64() >= 1.0 {
                eprint!(
                    "\r\x1b[2K{} paths done, {} waiting, {} violations, {:.1} s",
                    p.paths,
                    p.waiting,
                    p.violations,
                    p.elapsed.as_secs_f64()
                );
                let _ = std::io::stderr().flush();
            }
        }))
    } else {
        None
    };
    Ok(Options::default()
        .max_paths(args.max_paths)
        .max_steps(args.max_steps)
        .max_depth(args.max_depth)
        .max_frontier(args.max_frontier)
        .max_memory(args.max_memory.saturating_mul(1 << 20))
        .timeout(args.timeout)
        .first(args.first)
        .strategy(if args.strategy == "bfs" { Strategy::Bfs } else { Strategy::Dfs })
        .solver_layers(layers)
        .fast(fast)
        .jobs(args.jobs.unwrap_or_else(engine::default_jobs))
        .par(engine::sched::ParMode::parse(&args.par).unwrap_or_default())
        .merge(args.merge.as_deref().and_then(engine::MergeMode::parse).unwrap_or_else(engine::default_merge))
        .progress(progress))
}

/// The IPVL name of the program's `perform` (by its source name), the function a violation's
/// trace records; `None` if the program has none.
fn traced_perform(prog: &seecer::ipvl::Program) -> Option<String> {
    prog.functions
        .iter()
        .find(|f| prog.source_name(f.name).eq_ignore_ascii_case("perform"))
        .map(|f| prog.name(f.name).to_string())
}

/// Compiles a plan, reading the files it loads from disk. Prints diagnostics (errors and
/// warnings) to stderr; `Err(3)` if it does not compile.
fn compile_plan(p: &PlanArgs, max_memory: u64, json: bool) -> Result<seecer::ipvl::Program, u8> {
    let _guard = compile_memory::guard(max_memory, json);
    use seecer::compile::{Compiler, Options};
    let mut set = Vec::new();
    for s in &p.set {
        match seecer::compile::parse_set(s) {
            Ok(nv) => set.push(nv),
            Err(m) => {
                eprintln!("seecer: error: --set `{s}`: {m}");
                json_error(json, &[whole_file(&p.plan, Severity::Error, format!("--set `{s}`: {m}"))]);
                return Err(3);
            }
        }
    }
    let opts = Options { root: p.root.clone(), set };
    let out = seecer::loader::compile(&mut Compiler::new(), &seecer::loader::DiskSource, &p.plan, &opts);
    // Hints too: the `par` hint says which interleaving was verified (docs/cpl.md).
    for d in &out.diagnostics {
        eprintln!("{d}");
    }
    if out.program.is_none() {
        json_error(json, &out.diagnostics);
    }
    out.program.ok_or(3)
}

/// With `--json`, the one object on stdout when there is no run to report (exit 3).
fn json_error(json: bool, diagnostics: &[Diagnostic]) {
    if json {
        println!("{}", seecer::report::no_run_json("error", None, diagnostics));
    }
}

fn cmd_compile(p: &PlanArgs, out: Option<&str>, max_memory: u64) -> u8 {
    // Printing a huge program takes memory too.
    let _guard = compile_memory::guard(max_memory, false);
    let prog = match compile_plan(p, u64::MAX, false) {
        Ok(prog) => prog,
        Err(c) => return c,
    };
    let text = seecer::ipvl::print(&prog, true);
    match out {
        Some(path) => {
            if let Err(e) = std::fs::write(path, text) {
                eprintln!("{}", whole_file(path, Severity::Error, format!("cannot write file: {e}")));
                return 3;
            }
        }
        None => print!("{text}"),
    }
    0
}

fn cmd_verify(p: &PlanArgs, args: &RunArgs) -> u8 {
    let prog = match compile_plan(p, args.max_memory.saturating_mul(1 << 20), args.json) {
        Ok(prog) => prog,
        Err(c) => return c,
    };
    if args.par == "one" && prog.names.iter().any(|n| &**n == "par_spawn") {
        eprintln!("seecer: note: --par one: the branches of par, pursue and try-all run in textual order; one interleaving is verified");
    }
    verify(&prog, args, &p.plan)
}

fn cmd_run(file: &str, args: &RunArgs) -> u8 {
    let text = match read(file) {
        Ok(t) => t,
        Err(d) => {
            json_error(args.json, &[d]);
            return 3;
        }
    };
    let prog = match seecer::ipvl::parse(file, &text) {
        Ok(p) => p,
        Err(ds) => {
            for d in &ds {
                eprintln!("{d}");
            }
            json_error(args.json, &ds);
            return 3;
        }
    };
    verify(&prog, args, file)
}

/// Runs `prog` (from the file `plan` named on the command line) and prints the report.
fn verify(prog: &seecer::ipvl::Program, args: &RunArgs, plan: &str) -> u8 {
    let opts = match options(args) {
        Ok(o) => o.trace(traced_perform(prog)),
        Err(m) => {
            eprintln!("seecer: error: {m}");
            json_error(args.json, &[whole_file(plan, Severity::Error, m)]);
            return 3;
        }
    };
    let show = opts.progress.is_some();
    let cancel = CancelToken::new();
    // A bench option (issue 11): `SEECER_PROFILE_OPS=N` prints an instruction profile.
    let r = match engine::profile::from_env() {
        Some(top) => {
            let (r, text) = engine::profile::run(prog, opts, &cancel, top);
            eprint!("{text}");
            r
        }
        None => engine::run(prog, opts, &cancel),
    };
    if show && r.time.as_secs_f64() >= 1.0 {
        eprint!("\r\x1b[2K");
    }
    let presenter = seecer::wumpus::presenter_for(prog);
    if r.vacuous {
        let msg = "verified vacuously: every path was pruned by an assumption".to_string();
        eprintln!("{}", whole_file(plan, Severity::Warning, msg));
    }
    if args.json {
        println!("{}", seecer::report::to_json_with(prog, &r, presenter.as_ref()));
    } else {
        print!("{}", seecer::report::to_text_with(prog, &r, presenter.as_ref(), Some(plan)));
    }
    match r.verdict {
        Verdict::Verified => 0,
        Verdict::Violated => 1,
        Verdict::Unknown => 2,
    }
}

fn parse_sizes(s: &str) -> Option<Vec<u32>> {
    if let Some((a, b)) = s.split_once("..") {
        let (a, b): (u32, u32) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
        return (a <= b).then(|| (a..=b).collect());
    }
    s.split(',').map(|x| x.trim().parse().ok()).collect()
}

/// `seecer table --case household`: both household plans over objects 1-4 and retry bound
/// 1-3 (the kitchen fails as often as the plan retries), with every interleaving of `par`
/// explored (`--par all`: sleep sets and matching), with each reduction alone (`sleep`,
/// `matching`) and without one: verdict, paths, time, interleavings pruned, and the paths
/// and time of the others. A markdown table on stdout.
fn cmd_household_table(timeout: f64) -> u8 {
    if !(timeout.is_finite() && timeout > 0.0) {
        eprintln!("seecer: error: --timeout must be a positive number of seconds");
        return 3;
    }
    println!(
        "| plan | objects | retries | verdict | paths | time (s) | interleavings pruned | paths sleep | time sleep (s) | paths matching | time matching (s) | paths unreduced | time unreduced (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for plan in ["set-table", "set-table-faulty"] {
        for n in 1..=4u32 {
            for r in 1..=3u32 {
                let p = PlanArgs {
                    plan: format!("examples/household/{plan}.lisp"),
                    set: vec![format!("objects={n}"), format!("retries={r}"), format!("max-failures={r}")],
                    root: None,
                };
                let prog = match compile_plan(&p, u64::MAX, false) {
                    Ok(prog) => prog,
                    Err(c) => return c,
                };
                let cell = |mode| {
                    let opts = Options::default().max_steps(10_000_000).timeout(Some(timeout)).par(mode);
                    let r = engine::run(&prog, opts, &CancelToken::new());
                    let timed_out = matches!(r.reason, Some(engine::Incomplete::Timeout(_)));
                    let time = if timed_out { format!("> {timeout}") } else { format!("{:.3}", r.time.as_secs_f64()) };
                    (r, time)
                };
                let (a, ta) = cell(engine::sched::ParMode::All);
                let (sl, ts) = cell(engine::sched::ParMode::Sleep);
                let (m, tm) = cell(engine::sched::ParMode::Matching);
                let (u, tu) = cell(engine::sched::ParMode::Unreduced);
                println!(
                    "| {plan} | {n} | {r} | {} | {} | {ta} | {} | {} | {ts} | {} | {tm} | {} | {tu} |",
                    a.verdict.as_str(),
                    a.paths,
                    a.stats.interleavings_pruned,
                    sl.paths,
                    m.paths,
                    u.paths
                );
            }
        }
    }
    0
}

fn cmd_table(t: &TableArgs) -> u8 {
    use seecer::wumpus::Cell;
    let (plans, sizes, pits, timeout, format, svg, dir) =
        (&t.plans, t.sizes.as_str(), &t.pits, t.timeout, t.format.as_str(), t.svg.as_deref(), t.dir.as_str());
    let layers = match t.solver_layers.as_deref().map(seecer::solver::Layers::parse) {
        Some(Ok(l)) => l,
        Some(Err(e)) => {
            eprintln!("seecer: error: --solver-layers: {e}");
            return 3;
        }
        None => seecer::solver::Layers::default(),
    };
    let Some(sizes) = parse_sizes(sizes).filter(|s| !s.is_empty() && s.iter().all(|n| *n >= 1)) else {
        eprintln!("seecer: error: --sizes needs A..B or a list of sizes, got `{sizes}`");
        return 3;
    };
    if !(timeout.is_finite() && timeout > 0.0) {
        eprintln!("seecer: error: --timeout must be a positive number of seconds");
        return 3;
    }
    if t.ablation {
        return cmd_ablation(t, &sizes);
    }
    let total = plans.len() * sizes.len() * pits.len();
    let show = std::io::stderr().is_terminal();
    let mut cells = Vec::new();
    let mut done = 0;
    for plan in plans {
        for &k in pits {
            for &n in &sizes {
                if show {
                    let w = 30;
                    let filled = done * w / total.max(1);
                    eprint!(
                        "\r\x1b[2K[{}{}] {done}/{total} {plan} {n}×{n}, {k} pits",
                        "#".repeat(filled),
                        ".".repeat(w - filled)
                    );
                    let _ = std::io::stderr().flush();
                }
                let p = PlanArgs {
                    plan: format!("{dir}/{plan}.lisp"),
                    set: vec![format!("world-size={n}"), format!("pit-count={k}")],
                    root: None,
                };
                let prog = match compile_plan(&p, u64::MAX, false) {
                    Ok(prog) => prog,
                    Err(c) => return c,
                };
                let opts = Options::default()
                    .max_steps(10_000_000)
                    .timeout(Some(timeout))
                    .first(plan.ends_with("-faulty"))
                    .solver_layers(layers)
                    .merge(t.merge.as_deref().and_then(engine::MergeMode::parse).unwrap_or_else(engine::default_merge))
                    .jobs(t.jobs.unwrap_or_else(engine::default_jobs));
                let measured = engine::reset_peak();
                let r = engine::run(&prog, opts, &CancelToken::new());
                let peak_bytes = if measured { engine::peak_bytes() } else { None };
                let timed_out = matches!(r.reason, Some(engine::Incomplete::Timeout(_)));
                let baseline = match &t.baseline {
                    Some(_) if seecer::wumpus::assignments(n, k).is_some_and(|a| a <= t.baseline_bound) => {
                        match seecer::wumpus::run_sbcl(&t.prelude, &p.plan, n, k) {
                            Ok(b) => Some(b),
                            Err(e) => {
                                eprintln!("{}:1:1: error: the SBCL baseline failed: {e}", p.plan);
                                return 3;
                            }
                        }
                    }
                    _ => None,
                };
                cells.push(Cell {
                    plan: plan.clone(),
                    size: n,
                    pits: k,
                    time: (!timed_out).then_some(r.time.as_secs_f64()),
                    paths: r.paths,
                    merged: r.stats.merges,
                    verdict: r.verdict.as_str().to_string(),
                    peak_bytes,
                    baseline,
                });
                done += 1;
            }
        }
    }
    if show {
        eprint!("\r\x1b[2K");
    }
    match format {
        "csv" => print!("{}", seecer::wumpus::csv(&cells)),
        "json" => println!("{}", seecer::wumpus::json(&cells)),
        _ => print!("{}", seecer::wumpus::markdown(&cells, timeout)),
    }
    if let Some(path) = svg {
        if let Err(e) = std::fs::write(path, seecer::wumpus::svg(&cells)) {
            eprintln!("{}", whole_file(path, Severity::Error, format!("cannot write file: {e}")));
            return 3;
        }
    }
    // A safe plan that is not verified, or a faulty one that is, is a finding worth an exit code.
    let wrong = cells.iter().any(|c| {
        let faulty = c.plan.ends_with("-faulty");
        c.time.is_some() && ((faulty && c.verdict != "violated") || (!faulty && c.verdict != "verified"))
    });
    if wrong {
        1
    } else {
        0
    }
}

/// `seecer table --ablation`: every technique off and on, in one run, per cell.
fn cmd_ablation(t: &TableArgs, sizes: &[u32]) -> u8 {
    use seecer::engine::fast::FastPaths;
    use seecer::solver::Layers;
    let jobs = t.jobs.unwrap_or_else(engine::default_jobs).max(2);
    let all = FastPaths::all();
    let merge = engine::default_merge();
    let mut configs: Vec<(String, Layers, FastPaths, usize, engine::MergeMode)> =
        vec![("all layers and fast paths, --jobs 1".into(), Layers::all(), all, 1, merge)];
    for name in Layers::NAMES {
        let l = Layers::parse(&format!("all,-{name}")).unwrap_or_else(|_| Layers::all());
        configs.push((format!("without {name}"), l, all, 1, merge));
    }
    configs.push(("no layers".into(), Layers::none(), all, 1, merge));
    for name in FastPaths::NAMES {
        let f = FastPaths::parse(&format!("all,-{name}")).unwrap_or_else(|_| FastPaths::all());
        configs.push((format!("without fast path {name}"), Layers::all(), f, 1, merge));
    }
    configs.push(("no fast paths".into(), Layers::all(), FastPaths::none(), 1, merge));
    for m in [engine::MergeMode::Off, engine::MergeMode::Always, engine::MergeMode::Auto] {
        if m != merge {
            configs.push((format!("--merge {}", m.as_str()), Layers::all(), all, 1, m));
        }
    }
    configs.push((format!("all, --jobs {jobs}"), Layers::all(), all, jobs, merge));
    let mut plot: Vec<(String, Vec<(String, f64)>)> = Vec::new();
    println!("| cell | configuration | verdict | time | paths | merged | Z3 checks | without Z3 | time / all |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for plan in &t.plans {
        for &k in &t.pits {
            for &n in sizes {
                let p = PlanArgs {
                    plan: format!("{}/{plan}.lisp", t.dir),
                    set: vec![format!("world-size={n}"), format!("pit-count={k}")],
                    root: None,
                };
                let prog = match compile_plan(&p, u64::MAX, false) {
                    Ok(prog) => prog,
                    Err(c) => return c,
                };
                let mut base = None;
                let mut bars = Vec::new();
                for (label, layers, fast, j, m) in &configs {
                    let opts = Options::default()
                        .merge(*m)
                        .max_steps(10_000_000)
                        .timeout(Some(t.timeout))
                        .first(plan.ends_with("-faulty"))
                        .solver_layers(*layers)
                        .fast(*fast)
                        .jobs(*j);
                    let r = engine::run(&prog, opts, &CancelToken::new());
                    let secs = r.time.as_secs_f64();
                    let timed_out = matches!(r.reason, Some(engine::Incomplete::Timeout(_)));
                    let b = *base.get_or_insert(secs);
                    bars.push((label.clone(), secs / b.max(1e-9)));
                    let time = if timed_out { format!("TO ({}s)", t.timeout) } else { seecer::wumpus::fmt_time(secs) };
                    println!(
                        "| {plan} {n}×{n}, {k} pits | {label} | {} | {time} | {} | {} | {} | {} | {:.2} |",
                        r.verdict.as_str(),
                        r.paths,
                        r.stats.merges,
                        r.stats.solver.z3_checks,
                        r.stats.solver.without_z3(),
                        secs / b.max(1e-9)
                    );
                }
                plot.push((format!("{plan} {n}×{n}, {k}"), bars));
            }
        }
    }
    if let Some(path) = &t.svg {
        if let Err(e) = std::fs::write(path, seecer::wumpus::ablation_svg(&plot)) {
            eprintln!("{}", whole_file(path, Severity::Error, format!("cannot write file: {e}")));
            return 3;
        }
    }
    0
}
