//! Running plans under real Common Lisp (SBCL) with `lisp/seecer-prelude.lisp`: the oracle of
//! the compiler's differential tests.
#![allow(dead_code)]

use seecer::cancel::CancelToken;
use seecer::compile::{Compiler, Options};
use seecer::engine::{self, Verdict};
use std::collections::BTreeSet;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

/// How one SBCL run ended.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Run {
    Ok,
    Pruned,
    /// kind and message
    Violation(String, String),
}

fn parse_line(l: &str) -> Run {
    if l == "OK" {
        return Run::Ok;
    }
    if l == "PRUNED" {
        return Run::Pruned;
    }
    let mut parts = l.splitn(3, '\t');
    let _ = parts.next();
    let kind = parts.next().unwrap_or("").to_string();
    let msg = parts.next().unwrap_or("").to_string();
    Run::Violation(kind, msg)
}

fn sbcl(args: &[&str], stdin: Option<&str>) -> Vec<Run> {
    let prelude = concat!(env!("CARGO_MANIFEST_DIR"), "/lisp/seecer-prelude.lisp");
    let mut cmd = Command::new("sbcl");
    cmd.arg("--script").arg(prelude).args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
    cmd.stdin(if stdin.is_some() { Stdio::piped() } else { Stdio::null() });
    let mut child = cmd.spawn().expect("SBCL is installed (apt-get install sbcl; .ci/run does it)");
    if let Some(input) = stdin {
        let mut si = child.stdin.take().unwrap();
        si.write_all(input.as_bytes()).unwrap();
    }
    let out = child.wait_with_output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "sbcl {:?} failed:\n{}\n{}", args, text, String::from_utf8_lossy(&out.stderr));
    text.lines().filter(|l| !l.is_empty()).map(parse_line).collect()
}

/// Every run of `plan` over all assignments of its syms.
pub fn enumerate(plan: &str, sets: &[&str]) -> Vec<Run> {
    let mut args = vec!["enumerate", plan];
    args.extend_from_slice(sets);
    sbcl(&args, None)
}

/// One run per assignment (`name=value …` per line).
pub fn replay(plan: &str, sets: &[&str], assignments: &[String]) -> Vec<Run> {
    if assignments.is_empty() {
        return Vec::new();
    }
    let mut args = vec!["replay", plan];
    args.extend_from_slice(sets);
    sbcl(&args, Some(&(assignments.join("\n") + "\n")))
}

/// The violations of a set of runs, as (kind, message) with messages kept for `assert` and
/// `error` only (seecer and SBCL word the generic ones differently).
pub fn violations(runs: &[Run]) -> BTreeSet<(String, String)> {
    runs.iter()
        .filter_map(|r| match r {
            Run::Violation(k, m) => Some(key(k, m)),
            _ => None,
        })
        .collect()
}

pub fn key(kind: &str, msg: &str) -> (String, String) {
    let m = if matches!(kind, "assert" | "error" | "unhandled-failure") { msg.to_string() } else { String::new() };
    (kind.to_string(), m)
}

/// A counterexample value as Lisp text.
pub fn lisp_value(v: &seecer::term::Const) -> String {
    use seecer::term::Const;
    match v {
        Const::Bool(true) => "t".into(),
        Const::Bool(false) => "nil".into(),
        Const::Int(i) => i.to_string(),
        Const::Real(r) => format!("{}/{}", r.numer(), r.denom()),
        Const::Str(s) => format!("{s:?}"),
    }
}

/// Runs `path` (with `--set` overrides `sets`) under seecer and under SBCL on every assignment
/// of its syms: the verdicts and the sets of violations must agree, and every counterexample
/// must reproduce its violation in SBCL. Returns seecer's verdict.
pub fn differential(path: &Path, sets: &[String]) -> Result<Verdict, String> {
    let plan = path.to_string_lossy().to_string();
    let set_refs: Vec<&str> = sets.iter().map(|s| s.as_str()).collect();

    let mut set = Vec::new();
    for s in sets {
        set.push(seecer::compile::parse_set(s).map_err(|e| format!("{plan}: --set {s}: {e}"))?);
    }
    let opts = Options { root: None, set };
    let out = seecer::loader::compile(&mut Compiler::new(), &seecer::loader::DiskSource, &plan, &opts);
    let Some(prog) = out.program else {
        return Err(format!("{plan}: does not compile: {:?}", out.diagnostics));
    };
    let runs = enumerate(&plan, &set_refs);
    if runs.iter().all(|r| *r == Run::Pruned) {
        return Err(format!("{plan}: every SBCL run was pruned"));
    }
    let want = violations(&runs);
    // Every state-merging mode must agree with SBCL (and so with each other); their
    // counterexamples are replayed in one SBCL run.
    let mut all: Vec<(engine::MergeMode, engine::Violation)> = Vec::new();
    let mut verdict = Verdict::Unknown;
    let text = std::fs::read_to_string(path).unwrap_or_default();
    for mode in [engine::MergeMode::Off, engine::MergeMode::Always, engine::MergeMode::Auto] {
        if mode == engine::MergeMode::Always && super::plan::skips_merge_always(&text) {
            continue;
        }
        // SBCL runs `par`, `pursue` and `try-all` branches in textual order: compare that schedule.
        let opts = engine::Options::default().par(engine::sched::ParMode::One).merge(mode);
        let r = engine::run(&prog, opts, &CancelToken::new());
        let m = mode.as_str();
        if r.reason.is_some() {
            return Err(format!("{plan}: --merge {m}: incomplete: {:?}", r.reason));
        }
        let got: BTreeSet<(String, String)> = r.violations.iter().map(|v| key(v.kind.as_str(), &v.message)).collect();
        if got != want {
            return Err(format!("{plan}: --merge {m}: violations differ\n  seecer: {got:?}\n  sbcl:   {want:?}"));
        }
        if (r.verdict == Verdict::Violated) == want.is_empty() {
            return Err(format!("{plan}: --merge {m}: verdict {:?} but SBCL found {want:?}", r.verdict));
        }
        verdict = r.verdict;
        all.extend(r.violations.into_iter().map(|v| (mode, v)));
    }
    let cexs: Vec<String> = all
        .iter()
        .map(|(_, v)| {
            v.counterexample.iter().map(|(k, c)| format!("{k}={}", lisp_value(c))).collect::<Vec<_>>().join(" ")
        })
        .collect();
    let replays = if cexs.is_empty() { Vec::new() } else { replay(&plan, &set_refs, &cexs) };
    for ((mode, v), rr) in all.iter().zip(&replays) {
        let expect = key(v.kind.as_str(), &v.message);
        match rr {
            Run::Violation(k, m) if key(k, m) == expect => {}
            other => {
                return Err(format!(
                    "{plan}: --merge {}: counterexample {:?} of `{}` at {}:{} gives {other:?} in SBCL",
                    mode.as_str(),
                    v.counterexample,
                    v.message,
                    v.loc.line,
                    v.loc.col
                ))
            }
        }
    }
    Ok(verdict)
}
