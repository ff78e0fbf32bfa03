//! `seecer table --baseline sbcl`: the brute force runs every assignment of the world, counts
//! the same valid worlds as the differential harness's `enumerate` mode, finds violations
//! exactly in the faulty plans, and reports peak memory per cell.

use std::process::Command;

fn table(plans: &str, size: &str, pits: &str) -> serde_json::Value {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["table", "--plans", plans, "--sizes", size, "--pits", pits, "--baseline", "sbcl", "--format", "json"])
        .args(["--timeout", "60"])
        .current_dir(root)
        .output()
        .expect("seecer runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON")
}

/// Valid worlds by the slow, independent path: one SBCL run per assignment, one line each.
fn enumerate_worlds(plan: &str, size: u32, pits: u32) -> (u64, u64) {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new("sbcl")
        .args(["--script", "lisp/seecer-prelude.lisp", "enumerate", &format!("examples/wumpus/{plan}.lisp")])
        .args([format!("world-size={size}"), format!("pit-count={pits}")])
        .current_dir(root)
        .output()
        .expect("sbcl runs");
    let text = String::from_utf8_lossy(&out.stdout);
    let ok = text.lines().filter(|l| *l == "OK").count() as u64;
    let bad = text.lines().filter(|l| l.starts_with("VIOLATION")).count() as u64;
    (ok + bad, bad)
}

#[test]
fn the_brute_force_baseline_counts_the_worlds_and_finds_the_faults() {
    let cells = table("column-wise,column-wise-faulty", "3", "1");
    let cells = cells.as_array().expect("cells");
    assert_eq!(cells.len(), 2);
    for c in cells {
        let plan = c["plan"].as_str().unwrap();
        let b = &c["sbcl"];
        assert_eq!(b["runs"].as_u64(), Some(3u64.pow(6)), "{c}");
        let (worlds, bad) = enumerate_worlds(plan, 3, 1);
        assert_eq!(b["worlds"].as_u64(), Some(worlds), "{c}");
        assert_eq!(b["violations"].as_u64(), Some(bad), "{c}");
        assert_eq!(bad > 0, plan.ends_with("-faulty"), "{c}");
        assert!(b["time_s"].as_f64().unwrap() > 0.0);
        assert!(c["peak_bytes"].as_u64().unwrap_or(1) > 0);
    }
}

#[test]
fn cells_above_the_bound_skip_the_baseline() {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["table", "--plans", "column-wise", "--sizes", "3", "--pits", "0", "--baseline", "sbcl"])
        .args(["--baseline-bound", "10", "--format", "json"])
        .current_dir(root)
        .output()
        .expect("seecer runs");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert!(v[0]["sbcl"].is_null(), "{v}");
}

#[test]
fn ablation_runs_every_configuration_with_the_same_verdict() {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["table", "--plans", "column-wise,slalom-faulty", "--sizes", "3", "--pits", "1", "--ablation"])
        .args(["--timeout", "60", "--jobs", "2"])
        .current_dir(root)
        .output()
        .expect("seecer runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let s = String::from_utf8_lossy(&out.stdout);
    for plan in ["column-wise 3×3, 1 pits", "slalom-faulty 3×3, 1 pits"] {
        let rows: Vec<&str> = s.lines().filter(|l| l.contains(plan)).collect();
        // Every layer on, each of the 12 off, none; each of the 11 fast paths off, none; the two
        // merge modes besides the default; --jobs.
        assert_eq!(rows.len(), 29, "{s}");
        let want = if plan.starts_with("slalom-faulty") { "| violated |" } else { "| verified |" };
        assert!(rows.iter().all(|r| r.contains(want)), "{s}");
        for label in [
            "without domain",
            "without independence",
            "without query-cache",
            "without cex-cache",
            "without lia",
            "without decide",
            "without fd",
            "without cex-fast",
            "without fd-setup",
            "without lazy-z3",
            "without intervals",
            "without fast path concrete",
            "without fast path resolved",
            "without fast path optimize",
            "without fast path frames",
            "without fast path spans",
            "without fast path globals",
            "without fast path builtins",
            "without fast path inline",
            "without fast path numbers",
            "without fast path lazy-jobs",
            "without fast path share-pin",
            "no fast paths",
            "--merge off",
            "--merge always",
        ] {
            assert!(rows.iter().any(|r| r.contains(label)), "{label} missing:\n{s}");
        }
        assert!(rows.iter().any(|r| r.contains("no layers")) && rows.iter().any(|r| r.contains("--jobs 2")), "{s}");
    }
}
