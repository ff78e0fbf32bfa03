//! Differential test of the CPL compiler against real Common Lisp: every plan in `tests/cpl/`
//! runs under SBCL (with `lisp/seecer-prelude.lisp`) for every assignment of its syms;
//! `seecer verify` must agree on the verdict and on the set of violations, and every
//! counterexample seecer reports must, replayed in SBCL, produce the same violation.

mod common;

use common::sbcl::differential;
use seecer::engine::Verdict;
use std::path::Path;

use common::plan::sets_of;

fn check(path: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(path).unwrap();
    let verdict = differential(path, &sets_of(&text))?;
    let expect = if text.contains("; expect: violated") { Verdict::Violated } else { Verdict::Verified };
    if verdict != expect {
        return Err(format!("{}: expected {expect:?}, seecer says {verdict:?}", path.display()));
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
