//! The programs the whole-corpus comparisons run (`jobs.rs`, `fast_paths.rs`): every plan of
//! `tests/cpl/` and `examples/cpl/` (with its `;; set:` overrides), every IPVL example, and
//! the Wumpus plans on small worlds; and the signature they compare (verdict, paths,
//! violations by kind, place and message, incomplete).
#![allow(dead_code)]

use seecer::compile::{Compiler, Options as CompileOptions};
use seecer::engine::RunResult;
use seecer::ipvl::Program;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The plan at `path` compiled from disk with these `--set` overrides.
pub fn compile(path: &Path, sets: &[String]) -> Option<Program> {
    let set = sets.iter().filter_map(|s| seecer::compile::parse_set(s).ok()).collect();
    let opts = CompileOptions { root: None, set };
    let p = path.to_string_lossy();
    seecer::loader::compile(&mut Compiler::new(), &seecer::loader::DiskSource, &p, &opts).program
}

/// Verdict, paths, violations (kind, line, column, message), incomplete.
pub type Signature = (String, u64, BTreeSet<(String, u32, u32, String)>, bool);

pub fn signature(r: &RunResult) -> Signature {
    let v = r.violations.iter().map(|v| (v.kind.as_str().to_string(), v.loc.line, v.loc.col, v.message.clone()));
    (r.verdict.as_str().to_string(), r.paths, v.collect(), r.reason.is_some())
}

fn lisp_files(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "lisp"))
        .collect();
    v.sort();
    v
}

/// Every CPL plan that compiles, by path (at least 60).
pub fn cpl_plans() -> Vec<(String, Program)> {
    let mut out = Vec::new();
    for p in lisp_files("tests/cpl").into_iter().chain(lisp_files("examples/cpl")) {
        let text = std::fs::read_to_string(&p).unwrap();
        if let Some(prog) = compile(&p, &super::plan::sets_of(&text)) {
            out.push((p.display().to_string(), prog));
        }
    }
    assert!(out.len() >= 60, "only {} plans compiled", out.len());
    out
}

/// Every IPVL example that parses (at least 3).
pub fn ipvl_examples() -> Vec<(String, Program)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/ipvl");
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|e| e != "ipvl") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        if let Ok(prog) = seecer::ipvl::parse(&p.to_string_lossy(), &text) {
            out.push((p.display().to_string(), prog));
        }
    }
    assert!(out.len() >= 3, "only {} IPVL examples", out.len());
    out
}

/// The four Wumpus plans on 3×3 and 4×4 worlds with 1 pit and on 4×4 with 5.
pub fn wumpus_cells() -> Vec<(String, Program)> {
    let mut out = Vec::new();
    for plan in ["slalom", "column-wise", "slalom-faulty", "column-wise-faulty"] {
        for (size, pits) in [(3, 1), (4, 1), (4, 5)] {
            let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("examples/wumpus/{plan}.lisp"));
            let sets = vec![format!("world-size={size}"), format!("pit-count={pits}")];
            let prog = compile(&p, &sets).expect("the Wumpus plans compile");
            out.push((format!("{plan} {size}×{size} {pits} pits"), prog));
        }
    }
    out
}
