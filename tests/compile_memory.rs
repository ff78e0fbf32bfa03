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

/// Many globals (editor7 F6): the optimiser's data-flow states and merging's liveness took one
/// bit set over every name per instruction, N² bits for N `defvar`s (20 000: 2.5 GB, 50 000:
/// 15.5 GB past `--max-memory`). They are bounded now (past the bound the fast path or the
/// liveness is skipped), so memory grows linearly: 20 000 `defvar`s verify within 400 MiB.
#[test]
fn many_globals_verify_in_linear_memory() {
    let dir = std::env::temp_dir().join(format!("seecer-compile-memory-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("globals-20000.lisp");
    let mut text: String = (0..20_000).map(|i| format!("(defvar *v{i}* {i})\n")).collect();
    text.push_str("(assert (= *v1* 1))\n(assert (= *v19999* 19999))\n");
    std::fs::write(&p, text).unwrap();
    for jobs in ["1", "2"] {
        let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
            .args(["verify", &p.to_string_lossy(), "--max-memory", "400", "--jobs", jobs])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "--jobs {jobs}: {err}{}", String::from_utf8_lossy(&out.stdout));
    }
}
