//! The independent tester's suite (`tests/tester/`): 250 plans written without reading
//! seecer's code, each run under SBCL (every assignment of its syms) and by `seecer verify`,
//! with every counterexample replayed in SBCL (`tests/tester/run.py`). A plan on which the two
//! disagree fails this test unless it is listed in `KNOWN_OPEN` — each entry an open,
//! documented gap — and a listed plan that now agrees fails it too, so the list only shrinks.

use std::collections::BTreeSet;
use std::process::Command;

/// Plans that still disagree with SBCL, and why.
const KNOWN_OPEN: &[(&str, &str)] = &[];

#[test]
fn tester_plans_agree_with_sbcl() {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new("python3")
        .arg(format!("{root}/tests/tester/run.py"))
        .args(["--seecer", env!("CARGO_BIN_EXE_seecer")])
        .current_dir(root)
        .output()
        .expect("python3 runs tests/tester/run.py");
    let text = String::from_utf8_lossy(&out.stdout);
    let summary = text.lines().rfind(|l| l.starts_with("summary:")).unwrap_or("");
    assert!(summary.contains("250 plans") || summary.contains(" plans;"), "no summary:\n{text}");
    let disagree: BTreeSet<&str> = text
        .lines()
        .filter_map(|l| {
            let mut parts = l.split_whitespace();
            let name = parts.next()?;
            (name.ends_with(".lisp") && parts.next() == Some("DISAGREE")).then_some(name)
        })
        .collect();
    let known: BTreeSet<&str> = KNOWN_OPEN.iter().map(|(p, _)| *p).collect();
    let new: Vec<_> = disagree.difference(&known).collect();
    let fixed: Vec<_> = known.difference(&disagree).collect();
    assert!(new.is_empty(), "plans that disagree with SBCL: {new:?}\n\n{text}");
    assert!(fixed.is_empty(), "plans listed in KNOWN_OPEN that now agree (remove them): {fixed:?}");
    println!("{summary}");
}
