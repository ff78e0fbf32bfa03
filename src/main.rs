//! The `seecer` command line: reads files, runs the library, prints, sets the exit code
//! (0 verified, 1 violated, 2 unknown, 3 bad input or usage).

use clap::{Parser, Subcommand};
use seecer::cancel::CancelToken;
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
    #[arg(long, value_name = "N", default_value_t = 1_000_000)]
    max_steps: u64,
    /// Stop after this many seconds (verdict unknown).
    #[arg(long, value_name = "S")]
    timeout: Option<f64>,
    /// Search strategy.
    #[arg(long, value_parser = ["dfs", "bfs"], default_value = "dfs")]
    strategy: String,
}

#[derive(Subcommand)]
enum Cmd {
    /// Verify an IPVL program.
    Run {
        file: String,
        #[command(flatten)]
        args: RunArgs,
    },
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
    // Deep term DAGs (long loops) are walked recursively: give the work a large stack.
    let worker = std::thread::Builder::new().stack_size(1 << 30).spawn(move || match cli.cmd {
        Cmd::Run { file, args } => cmd_run(&file, &args),
    });
    match worker.map(|h| h.join()) {
        Ok(Ok(code)) => ExitCode::from(code),
        _ => {
            eprintln!("seecer: internal error");
            ExitCode::from(4)
        }
    }
}

fn read(file: &str) -> Result<String, u8> {
    std::fs::read_to_string(file).map_err(|e| {
        eprintln!("{file}:1:1: error: cannot read file: {e}");
        3
    })
}

fn options(args: &RunArgs) -> Result<Options, String> {
    if let Some(t) = args.timeout {
        if !(t.is_finite() && t > 0.0) {
            return Err(format!("--timeout must be a positive number of seconds, got {t}"));
        }
    }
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
    Ok(Options {
        max_paths: args.max_paths,
        max_steps: args.max_steps,
        timeout: args.timeout,
        first: args.first,
        strategy: if args.strategy == "bfs" { Strategy::Bfs } else { Strategy::Dfs },
        progress,
    })
}

fn cmd_run(file: &str, args: &RunArgs) -> u8 {
    let text = match read(file) {
        Ok(t) => t,
        Err(c) => return c,
    };
    let prog = match seecer::ipvl::parse(file, &text) {
        Ok(p) => p,
        Err(d) => {
            eprintln!("{d}");
            return 3;
        }
    };
    let opts = match options(args) {
        Ok(o) => o,
        Err(m) => {
            eprintln!("seecer: error: {m}");
            return 3;
        }
    };
    let show = opts.progress.is_some();
    let cancel = CancelToken::new();
    let r = engine::run(&prog, opts, &cancel);
    if show && r.time.as_secs_f64() >= 1.0 {
        eprint!("\r\x1b[2K");
    }
    if args.json {
        println!("{}", seecer::report::to_json(&prog, &r));
    } else {
        print!("{}", seecer::report::to_text(&prog, &r));
    }
    match r.verdict {
        Verdict::Verified => 0,
        Verdict::Violated => 1,
        Verdict::Unknown => 2,
    }
}
