//! Remainders of symbolic floats against SBCL (review7 F1: `(mod r 1)` of a symbolic float was
//! taken as exact, and `(assert (< (mod r 1) 1))` "verified" where SBCL rounds `1 + r` up to
//! 1.0). Each plan takes `r = n / 2^30` over a range of `n`, computes a remainder form and
//! asserts a property; SBCL runs it for every `n`. seecer must never say "verified" where SBCL
//! finds a violation, and every violation it reports other than `unsupported` must be SBCL's.

mod common;

use common::sbcl::{enumerate, violations, Run};
use seecer::cancel::CancelToken;
use seecer::engine::{self, Options, Verdict};

const FORMS: &[&str] = &[
    "(mod r 1)",
    "(nth-value 1 (floor r))",
    "(nth-value 1 (floor r 1))",
    "(nth-value 1 (ceiling r))",
    "(nth-value 1 (round r))",
    "(nth-value 1 (truncate r))",
    "(rem r 1)",
    "(- (mod r 1))",
];

const ASSERTS: &[&str] = &["(< v 1)", "(> v -1)", "(= v (- r (floor r)))", "(= v (- r (truncate r)))"];

#[test]
fn symbolic_float_remainders_are_sbcls_or_unsupported() {
    let dir = std::env::temp_dir().join(format!("seecer-float-symbolic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (mut failures, mut exact, mut guarded) = (Vec::new(), 0, 0);
    for (i, (float, scale)) in [("(float n)", "1073741824.0"), ("(float n 1d0)", "1073741824d0")].iter().enumerate() {
        for (j, form) in FORMS.iter().enumerate() {
            for (k, check) in ASSERTS.iter().enumerate() {
                let text = format!(
                    "(let* ((n (sym-int 'n -40 40)) (r (/ {float} {scale})))\n  (let ((v {form}))\n    (assert {check} () \"remainder\")))\n"
                );
                let path = dir.join(format!("p{i}-{j}-{k}.lisp"));
                std::fs::write(&path, &text).unwrap();
                let prog = common::plan::compile_text("remainder", &text).unwrap_or_else(|d| panic!("{text}: {d}"));
                let r = engine::run(&prog, Options::default(), &CancelToken::new());
                let runs = enumerate(&path.to_string_lossy(), &[]);
                assert!(runs.iter().any(|r| *r != Run::Pruned), "{text}: SBCL ran nothing");
                let sbcl = violations(&runs);
                let unsupported = r.violations.iter().any(|v| v.kind.as_str() == "unsupported");
                let ours: std::collections::BTreeSet<_> = r
                    .violations
                    .iter()
                    .filter(|v| v.kind.as_str() != "unsupported")
                    .map(|v| common::sbcl::key(v.kind.as_str(), &v.message))
                    .collect();
                if r.verdict == Verdict::Verified && !sbcl.is_empty() {
                    failures.push(format!("{text}seecer verified, SBCL {sbcl:?}"));
                } else if !ours.is_subset(&sbcl) {
                    failures.push(format!("{text}seecer {ours:?}, SBCL {sbcl:?}"));
                } else if !unsupported && ours != sbcl {
                    failures.push(format!("{text}seecer {ours:?} (nothing unsupported), SBCL {sbcl:?}"));
                }
                exact += usize::from(!unsupported);
                guarded += usize::from(unsupported && !sbcl.is_empty());
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(failures.is_empty(), "{} disagree:\n{}", failures.len(), failures.join("\n"));
    // Not vacuous: some forms are modelled exactly, and some of SBCL's roundings are caught.
    assert!(exact >= 10 && guarded >= 4, "exact {exact}, guarded {guarded}");
}
