//! Characters where seecer's answer is not SBCL's run (so `tests/cpl/775-…` to `778-…`, which
//! the SBCL differential checks, cannot hold them): what is `unsupported` (SBCL's Unicode
//! tables, symbolic strings) stays so on exactly the paths where it must, and the errors are
//! the kinds the engine reports.

mod common;

use std::process::Command;

/// `seecer verify --json` of `plan`: the verdict and each violation's (kind, message).
fn verify(plan: &str) -> (String, Vec<(String, String)>) {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!("seecer-chars-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("p{}.lisp", NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)));
    std::fs::write(&path, plan).unwrap();
    let o =
        Command::new(env!("CARGO_BIN_EXE_seecer")).args(["verify", path.to_str().unwrap(), "--json"]).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{plan}: {e}"));
    let kinds = v["violations"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|x| {
                    (x["kind"].as_str().unwrap_or("").to_string(), x["message"].as_str().unwrap_or("").to_string())
                })
                .collect()
        })
        .unwrap_or_default();
    (v["verdict"].as_str().unwrap_or("").to_string(), kinds)
}

#[test]
fn outside_ascii_is_unsupported_only_where_it_may_be() {
    // Codes 0 … 200: the ASCII paths are answered (the assertion fails for a non-letter), the
    // others are `unsupported`, never a guess.
    let (verdict, v) = verify("(let ((n (sym-int 'n 0 200))) (assert (alpha-char-p (code-char n))))");
    assert_eq!(verdict, "violated");
    let kinds: Vec<&str> = v.iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(kinds.len(), 2, "{v:?}");
    assert!(kinds.contains(&"assert") && kinds.contains(&"unsupported"), "{v:?}");
    // Within ASCII nothing is unsupported.
    let (verdict, v) =
        verify("(let ((n (sym-int 'n 0 127))) (assert (eq (alpha-char-p (code-char n)) (both-case-p (code-char n)))))");
    assert_eq!((verdict.as_str(), v.len()), ("verified", 0), "{v:?}");
}

#[test]
fn unicode_tables_and_symbolic_strings_are_unsupported() {
    for plan in [
        "(char-upcase #\\é)",
        "(upper-case-p (code-char 955))",
        "(format nil \"~s\" #\\é)",
        "(format nil \"~:c\" #\\λ)",
        "(let ((n (sym-int 'n 0 9))) (char (format nil \"~a\" n) 0))",
        "(let ((n (sym-int 'n 0 300))) (format nil \"~a\" (code-char n)))",
    ] {
        let (verdict, v) = verify(plan);
        assert_eq!(verdict, "violated", "{plan}");
        assert!(v.iter().all(|(k, _)| k == "unsupported"), "{plan}: {v:?}");
        assert!(!v.is_empty(), "{plan}");
    }
}

#[test]
fn errors_are_reported_with_their_kinds() {
    for (plan, kind, words) in [
        ("(char \"abc\" 3)", "error", "invalid index 3"),
        ("(let ((i (sym-int 'i 0 3))) (char \"abc\" i))", "error", "invalid index"),
        ("(code-char 1114112)", "type-error", "code-char"),
        ("(char-code \"a\")", "type-error", "needs a character, got string"),
        ("(char< #\\a 1)", "type-error", "needs a character"),
        ("(char 'abc 0)", "type-error", "needs a string"),
        ("(format nil \"~c\" \"a\")", "error", "format error"),
        ("(assert (stringp #\\a))", "assert", "stringp"),
    ] {
        let (verdict, v) = verify(plan);
        assert_eq!(verdict, "violated", "{plan}");
        assert_eq!(v.len(), 1, "{plan}: {v:?}");
        assert_eq!(v[0].0, kind, "{plan}: {v:?}");
        assert!(v[0].1.contains(words), "{plan}: {v:?}");
    }
}

#[test]
fn a_symbolic_ascii_character_prints_and_converts() {
    // `string` of a character with a symbolic code: an `ite` over the ASCII codes.
    let (verdict, v) = verify(
        "(let* ((n (sym-int 'n 0 127)) (s (string (code-char n))))
           (assert (= (length s) 1))
           (assert (char= (char s 0) (code-char n))))",
    );
    // `char` of the symbolic string is unsupported; `length` is exact.
    assert_eq!(verdict, "violated");
    assert!(v.iter().all(|(k, m)| k == "unsupported" && m.contains("symbolic string")), "{v:?}");
    let (verdict, v) = verify(
        "(let* ((n (sym-int 'n 0 127)) (s (string (code-char n))))
           (assert (= (length s) 1))
           (assert (string= s (string-upcase (string-downcase s))) () \"not for letters\"))",
    );
    assert_eq!(verdict, "violated");
    assert_eq!(v.len(), 1, "{v:?}");
    assert_eq!(v[0].0, "assert", "{v:?}");
}

/// `string-upcase`/`-downcase`/`-capitalize` and `~(` of a string with a non-ASCII character
/// are `unsupported` (SBCL's case pairs and `alphanumericp` are not Unicode's: hunt6 006,
/// 007), and so is printing a list with a newline in an element (SBCL's pretty printer breaks
/// the line after it: hunt6 009); ASCII strings and newline-free lists are still answered.
#[test]
fn case_conversion_outside_ascii_and_lists_with_newlines_are_unsupported() {
    for plan in [
        "(string-upcase \"µm\")",
        "(string-downcase \"Ω\")",
        "(string-capitalize \"xy²ab\")",
        "(format nil \"~:@(~a~)\" \"ſ\")",
        "(format nil \"~a\" (list (format nil \"a~%b\") 1))",
        "(format nil \"~s\" (list \"q\nx\" 2))",
    ] {
        let (verdict, v) = verify(&format!("(let ((n (sym-int 'n 0 1))) (assert (or (= n 0) (stringp {plan}))))"));
        assert_eq!(verdict, "violated", "{plan}: {v:?}");
        assert!(v.iter().all(|(k, _)| k == "unsupported") && !v.is_empty(), "{plan}: {v:?}");
    }
    for plan in [
        "(string= (string-upcase \"abc-d1\") \"ABC-D1\")",
        "(string= (string-capitalize \"hello WORLD a1b\") \"Hello World A1b\")",
        "(string= (format nil \"~a\" (list 1 \"ab\" n)) (format nil \"(1 ab ~a)\" n))",
    ] {
        let (verdict, v) = verify(&format!("(let ((n (sym-int 'n 0 1))) (assert {plan}))"));
        assert_eq!((verdict.as_str(), v.len()), ("verified", 0), "{plan}: {v:?}");
    }
}

/// `seecer verify --json PATH ARGS…`: the verdict, the violations as (kind, line, column,
/// message), sorted, and the states explored (`stats.states`).
/// A violation as compared here: kind, line, column, message.
type Violation = (String, u64, u64, String);

fn verify_path(path: &std::path::Path, args: &[&str]) -> (String, Vec<Violation>, u64) {
    let o = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .arg("verify")
        .arg(path)
        .args(["--json", "--jobs", "1"])
        .args(args)
        .args(common::plan::sets_of(&std::fs::read_to_string(path).unwrap()).iter().flat_map(|s| ["--set", s.as_str()]))
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut vs: Vec<_> = v["violations"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|x| {
                    (
                        x["kind"].as_str().unwrap_or("").to_string(),
                        x["line"].as_u64().unwrap_or(0),
                        x["column"].as_u64().unwrap_or(0),
                        x["message"].as_str().unwrap_or("").to_string(),
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    vs.sort();
    (v["verdict"].as_str().unwrap_or("").to_string(), vs, v["stats"]["states"].as_u64().unwrap_or(0))
}

/// review7 2: a variable holding a character no longer stops merging — ten calls that branch
/// and set a global to the same character on both sides explore 11 states, not 1024 — and
/// over every character plan of `tests/cpl/` merging changes no verdict or violation.
#[test]
fn characters_merge_and_merging_keeps_every_answer() {
    let dir = std::env::temp_dir().join(format!("seecer-chars-merge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plan = dir.join("f2.lisp");
    std::fs::write(
        &plan,
        "(defvar *c* #\\a)\n\
         (defun step1 (x) (if (sym-bool 'b) (progn (setq *c* #\\a) (+ x 1)) (progn (setq *c* (code-char 97)) (+ x 2))))\n\
         (let ((x 0))\n\
         \x20 (dotimes (i 10) (setq x (step1 x)))\n\
         \x20 (assert (char= *c* #\\a))\n\
         \x20 (assert (<= x 20)))\n",
    )
    .unwrap();
    let (v_off, _, off) = verify_path(&plan, &["--merge", "off"]);
    let (v_auto, _, auto) = verify_path(&plan, &["--merge", "auto"]);
    assert_eq!((v_off.as_str(), v_auto.as_str()), ("verified", "verified"));
    assert_eq!(off, 1024);
    assert!(auto <= 11, "{auto} states explored with --merge auto");
    // Two different characters on the two sides: an ite of codes, read by `char=` and `char<`.
    std::fs::write(
        &plan,
        "(defvar *c* #\\a)\n\
         (defun step1 (x) (if (sym-bool 'b) (progn (setq *c* #\\a) (+ x 1)) (progn (setq *c* #\\b) (+ x 2))))\n\
         (let ((x 0))\n\
         \x20 (dotimes (i 10) (setq x (step1 x)))\n\
         \x20 (assert (char< *c* #\\c))\n\
         \x20 (assert (char= *c* #\\a) () \"the last side set b\"))\n",
    )
    .unwrap();
    let (v_off, viol_off, _) = verify_path(&plan, &["--merge", "off"]);
    let (v_always, viol_always, always) = verify_path(&plan, &["--merge", "always"]);
    assert_eq!((v_off.as_str(), v_always.as_str()), ("violated", "violated"));
    assert_eq!(viol_off, viol_always);
    assert!(always <= 11, "{always} states explored with --merge always");
    let cpl = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/cpl"));
    let mut plans: Vec<_> = std::fs::read_dir(cpl)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "lisp"))
        .filter(|p| std::fs::read_to_string(p).is_ok_and(|t| t.contains("#\\") || t.contains("char")))
        .collect();
    plans.sort();
    assert!(plans.len() >= 10, "only {} character plans", plans.len());
    let mut failures = Vec::new();
    for p in &plans {
        let text = std::fs::read_to_string(p).unwrap();
        let (v, viol, _) = verify_path(p, &["--merge", "off"]);
        let mut modes = vec!["auto"];
        if !common::plan::skips_merge_always(&text) {
            modes.push("always");
        }
        // A message that shows a merged value shows its `ite` (`got (if (= n 0) -1 1114112)`
        // where the unmerged path says `got -1`): compare such messages up to the value.
        let shape = |vs: &[Violation]| -> Vec<Violation> {
            vs.iter()
                .map(|(k, l, c, m)| {
                    let m =
                        if vs.iter().any(|x| x.3.contains("(if ")) { m.split(", got ").next().unwrap_or(m) } else { m };
                    (k.clone(), *l, *c, m.to_string())
                })
                .collect()
        };
        for m in modes {
            let (w, wiol, _) = verify_path(p, &["--merge", m]);
            if (&v, shape(&viol)) != (&w, shape(&wiol)) {
                failures.push(format!("{} --merge {m}: {w} {wiol:?}, off: {v} {viol:?}", p.display()));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
