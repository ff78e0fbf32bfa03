//! The household case study (`examples/household/`, docs/household.md): the safe plan is
//! verified and the faulty one violated over small kitchens, both agree with SBCL running
//! them in textual order, the faulty plan's counterexample replays in SBCL, and the
//! reduction of interleavings keeps the verdicts while exploring fewer paths.

mod common;

use seecer::cancel::CancelToken;
use seecer::compile::{parse_set, Compiler, Options};
use seecer::engine::{self, sched::ParMode, Verdict};
use std::path::Path;

const SAFE: &str = "examples/household/set-table.lisp";
const FAULTY: &str = "examples/household/set-table-faulty.lisp";

fn sets(objects: u32, retries: u32) -> Vec<String> {
    vec![format!("objects={objects}"), format!("retries={retries}"), format!("max-failures={retries}")]
}

fn run(plan: &str, sets: &[String], mode: ParMode) -> engine::RunResult {
    let set = sets.iter().map(|s| parse_set(s).unwrap()).collect();
    let out =
        seecer::loader::compile(&mut Compiler::new(), &seecer::loader::DiskSource, plan, &Options { root: None, set });
    let prog = out.program.unwrap_or_else(|| panic!("{plan}: {:?}", out.diagnostics));
    // One worker: with sleep sets the path count depends on how workers interleave (a sleeping
    // task whose step runs in another worker counts as conflicting), and the comparisons of
    // path counts below must not.
    let opts = engine::Options::default().par(mode).trace(Some("perform".into())).jobs(1);
    engine::run(&prog, opts, &CancelToken::new())
}

#[test]
fn safe_plan_is_verified_and_faulty_plan_violated() {
    for (n, r) in [(1, 1), (2, 1), (1, 2), (3, 1)] {
        let s = sets(n, r);
        let safe = run(SAFE, &s, ParMode::All);
        assert_eq!(safe.verdict, Verdict::Verified, "{s:?}: {:?}", safe.violations);
        let faulty = run(FAULTY, &s, ParMode::All);
        assert_eq!(faulty.verdict, Verdict::Violated, "{s:?}");
        assert!(
            faulty.violations.iter().all(|v| v.message == "every object is on the table"),
            "{:?}",
            faulty.violations.iter().map(|v| &v.message).collect::<Vec<_>>()
        );
        // The counterexample has a slipped grasp, and its trace ends at the picking-up.
        let v = &faulty.violations[0];
        assert!(v.counterexample.iter().any(|(k, c)| k.ends_with("-slips") && c.to_string() == "true"), "{v:?}");
    }
}

#[test]
fn household_plans_agree_with_sbcl_in_textual_order() {
    for plan in [SAFE, FAULTY] {
        let verdict = common::sbcl::differential(Path::new(plan), &sets(2, 1)).unwrap();
        assert_eq!(verdict, if plan == SAFE { Verdict::Verified } else { Verdict::Violated });
    }
}

#[test]
fn faulty_counterexample_replays_in_sbcl() {
    let s = sets(2, 1);
    let r = run(FAULTY, &s, ParMode::All);
    let set_refs: Vec<&str> = s.iter().map(|x| x.as_str()).collect();
    for v in &r.violations {
        let cex: Vec<String> =
            v.counterexample.iter().map(|(k, c)| format!("{k}={}", common::sbcl::lisp_value(c))).collect();
        let runs = common::sbcl::replay(FAULTY, &set_refs, &[cex.join(" ")]);
        assert!(
            matches!(&runs[0], common::sbcl::Run::Violation(k, m) if k == "assert" && m == "every object is on the table"),
            "{cex:?}: {runs:?}"
        );
    }
}

#[test]
fn reduction_keeps_verdicts_with_fewer_paths() {
    for (plan, n) in [(SAFE, 2), (FAULTY, 2), (SAFE, 1)] {
        let s = sets(n, 1);
        let full = run(plan, &s, ParMode::Unreduced);
        let locs = |r: &engine::RunResult| {
            let mut l: Vec<_> = r.violations.iter().map(|v| (v.kind, v.loc.line, v.message.clone())).collect();
            l.sort_by(|a, b| (a.1, &a.2).cmp(&(b.1, &b.2)));
            l
        };
        let mut paths = Vec::new();
        for mode in [ParMode::All, ParMode::Sleep, ParMode::Matching] {
            let reduced = run(plan, &s, mode);
            assert_eq!(reduced.verdict, full.verdict, "{plan} {mode:?}");
            assert_eq!(locs(&reduced), locs(&full), "{plan} {mode:?}");
            assert!(reduced.paths < full.paths, "{plan} {mode:?}: {} vs {}", reduced.paths, full.paths);
            assert!(reduced.stats.interleavings_pruned > 0, "{plan} {mode:?}");
            paths.push(reduced.paths);
        }
        // Sleep sets and matching together explore no more than either alone.
        assert!(paths[0] <= paths[1] && paths[0] <= paths[2], "{plan}: {paths:?}");
    }
}
