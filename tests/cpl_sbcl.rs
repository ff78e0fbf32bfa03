//! Differential test of the CPL compiler against real Common Lisp: every plan in `tests/cpl/`
//! runs under SBCL (with `lisp/seecer-prelude.lisp`) for every assignment of its syms;
//! `seecer verify` must agree on the verdict and on the set of violations, and every
//! counterexample seecer reports must, replayed in SBCL, produce the same violation.

mod common;

use common::sbcl::{enumerate, key, lisp_value, replay, violations, Run};
use seecer::cancel::CancelToken;
use seecer::compile::{Compiler, FileSet, Options};
use seecer::engine::{self, Verdict};
use std::collections::BTreeSet;
use std::path::Path;

/// `;; set: NAME=VALUE …` on a plan's first line gives --set overrides for both sides.
fn sets_of(text: &str) -> Vec<String> {
    text.lines()
        .next()
        .and_then(|l| l.strip_prefix(";; set:"))
        .map(|s| s.split_whitespace().map(String::from).collect())
        .unwrap_or_default()
}

fn check(path: &Path) -> Result<(), String> {
    let plan = path.to_string_lossy().to_string();
    let text = std::fs::read_to_string(path).unwrap();
    let sets = sets_of(&text);
    let set_refs: Vec<&str> = sets.iter().map(|s| s.as_str()).collect();

    let mut files = FileSet::new();
    files.insert(&plan, &text);
    let opts = Options {
        root: None,
        set: sets.iter().filter_map(|s| s.split_once('=')).map(|(a, b)| (a.to_string(), b.to_string())).collect(),
    };
    let mut compiler = Compiler::new();
    let mut out = compiler.compile(&files, &plan, &opts);
    // Read what `load` asks for, as the CLI does.
    while out.missing.iter().any(|m| files.get(m).is_none() && Path::new(m).exists()) {
        for m in out.missing.clone() {
            if let Ok(t) = std::fs::read_to_string(&m) {
                files.insert(&m, &t);
            }
        }
        out = compiler.compile(&files, &plan, &opts);
    }
    let Some(prog) = out.program else {
        return Err(format!("{plan}: does not compile: {:?}", out.diagnostics));
    };
    let r = engine::run(&prog, engine::Options::default(), &CancelToken::new());
    if r.reason.is_some() {
        return Err(format!("{plan}: incomplete: {:?}", r.reason));
    }
    let expect = if text.contains("; expect: violated") { Verdict::Violated } else { Verdict::Verified };
    if r.verdict != expect {
        return Err(format!("{plan}: expected {expect:?}, seecer says {:?}: {:?}", r.verdict, r.violations));
    }
    let got: BTreeSet<(String, String)> = r.violations.iter().map(|v| key(v.kind.as_str(), &v.message)).collect();

    let runs = enumerate(&plan, &set_refs);
    if runs.iter().all(|r| *r == Run::Pruned) {
        return Err(format!("{plan}: every SBCL run was pruned"));
    }
    let want = violations(&runs);
    if got != want {
        return Err(format!("{plan}: violations differ\n  seecer: {got:?}\n  sbcl:   {want:?}"));
    }
    if (r.verdict == Verdict::Violated) == want.is_empty() {
        return Err(format!("{plan}: verdict {:?} but SBCL found {want:?}", r.verdict));
    }
    let cexs: Vec<String> = r
        .violations
        .iter()
        .map(|v| v.counterexample.iter().map(|(k, c)| format!("{k}={}", lisp_value(c))).collect::<Vec<_>>().join(" "))
        .collect();
    let replays = replay(&plan, &set_refs, &cexs);
    for (v, rr) in r.violations.iter().zip(&replays) {
        let expect = key(v.kind.as_str(), &v.message);
        match rr {
            Run::Violation(k, m) if key(k, m) == expect => {}
            other => {
                return Err(format!(
                    "{plan}: counterexample {:?} of `{}` at {}:{} gives {other:?} in SBCL",
                    v.counterexample, v.message, v.loc.line, v.loc.col
                ))
            }
        }
    }
    Ok(())
}

/// The documented examples must agree with SBCL too.
#[test]
fn cpl_examples_agree_with_sbcl() {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cpl"));
    let mut failures = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|e| e == "lisp") {
            if let Err(m) = check(&p) {
                failures.push(m);
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn cpl_plans_agree_with_sbcl() {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/cpl"));
    let mut plans: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.extension().is_some_and(|e| e == "lisp") && !p.file_name().unwrap().to_string_lossy().starts_with('_')
        })
        .collect();
    plans.sort();
    assert!(plans.len() >= 60, "only {} plans", plans.len());
    // Two workers: SBCL start-up dominates.
    let half = plans.len() / 2;
    let (a, b) = plans.split_at(half);
    let run = |ps: Vec<std::path::PathBuf>| {
        std::thread::Builder::new()
            .stack_size(256 << 20)
            .spawn(move || ps.iter().filter_map(|p| check(p).err()).collect::<Vec<_>>())
            .unwrap()
    };
    let (ha, hb) = (run(a.to_vec()), run(b.to_vec()));
    let mut failures = ha.join().unwrap();
    failures.extend(hb.join().unwrap());
    let mut violated = 0;
    for p in &plans {
        let t = std::fs::read_to_string(p).unwrap();
        violated += usize::from(t.contains("; expect: violated"));
    }
    assert!(failures.is_empty(), "{} of {} plans disagree:\n{}", failures.len(), plans.len(), failures.join("\n"));
    assert!(violated >= 20, "too few plans are expected to be violated: {violated}");
}
