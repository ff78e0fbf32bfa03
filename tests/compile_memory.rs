//! `--max-memory` bounds compiling too (`src/compile_memory.rs`): a plan too wide for the
//! bound ends with exit 2 (unknown) and a message naming the bound, in `seecer compile` and
//! `seecer verify`, instead of growing until the machine runs out.

use std::process::Command;

fn wide_plan(n: usize) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("seecer-compile-memory-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(format!("wide-{n}.lisp"));
    std::fs::write(&p, format!("(assert (= (+ {}) {n}))\n", vec!["1"; n].join(" "))).unwrap();
    p
}

#[test]
fn compiling_past_max_memory_is_unknown() {
    let p = wide_plan(400_000);
    for cmd in ["compile", "verify"] {
        let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
            .args([cmd, &p.to_string_lossy(), "--max-memory", "40"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{cmd}: {err}");
        assert!(err.contains("max-memory") && err.contains("40 MiB") && err.contains("compiling"), "{cmd}: {err}");
    }
    // Within the bound the same plan compiles and verifies.
    let small = wide_plan(2_000);
    let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["verify", &small.to_string_lossy(), "--max-memory", "1000"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}
