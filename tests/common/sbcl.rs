//! Running plans under real Common Lisp (SBCL) with `lisp/seecer-prelude.lisp`: the oracle of
//! the compiler's differential tests.
#![allow(dead_code)]

use std::collections::BTreeSet;
use std::io::Write;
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
    let m = if kind == "assert" || kind == "error" { msg.to_string() } else { String::new() };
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
