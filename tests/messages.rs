//! Messages speak Lisp: what `seecer verify` prints (compile diagnostics, violations, call
//! stacks, the JSON report) names variables and functions as the plan spells them, never by
//! the IPVL names the compiler gives them (`g_the_world`, `step_one`, `l_g_x`, `_t3`, …).

use seecer::compile::{Compiler, FileSet, Options};
use std::process::Command;

/// One plan per kind of message, with names that mangle (`-`, `*`, a local `g-x`).
const PLANS: &[(&str, &str)] = &[
    (
        "(defvar *the-world* (sym-int \"w\"))\n(defun step-one (x-pos) (/ 10 x-pos))\n(step-one *the-world*)\n",
        "division-by-zero",
    ),
    ("(defun use-late () (late-fn 1))\n(use-late)\n(defun late-fn (a-b) a-b)\n", "unknown-function"),
    ("(defun get-it () *not-yet*)\n(get-it)\n(defvar *not-yet* 1)\n", "undefined-variable"),
    ("(defun two-args (a-1 b-2) (+ a-1 b-2))\n(two-args 1)\n", "arity"),
    ("(flet ((local-fn (q-x) (car q-x)))\n  (local-fn 5))\n", "type-error"),
    ("(defvar *s-x* \"str\")\n(defun add-it (n-m) (+ n-m *s-x*))\n(add-it 1)\n", "type-error"),
    ("(let ((g-x (sym-int \"gx\")))\n  (assert (< g-x 3)))\n", "assert"),
    (
        "(defvar *flag-a* (sym-bool \"f\"))\n(defun maybe-def () (if *flag-a* (helper-fn) 0))\n(maybe-def)\n",
        "unknown-function",
    ),
    ("(defvar *cnt* 0)\n(defun bump-it () (setq *cnt* (+ *cnt* 1)) (error \"count ~a\" *cnt*))\n(bump-it)\n", "error"),
    ("(defun re-def (a) a)\n(re-def 1)\n(defun re-def (a) (car a))\n(re-def 2)\n", "type-error"),
    (
        "(defun f-1 (x) (when (> x 0) (setq *undeclared-v* x)) *undeclared-v*)\n(f-1 (sym-int \"k\"))\n",
        "undefined-variable",
    ),
    ("(defun arg-count (&key the-key) the-key)\n(arg-count :other-key 1)\n", "arity"),
];

/// Whether `text` contains `name` as a whole IPVL word.
fn has_word(text: &str, name: &str) -> bool {
    let word = |c: char| c.is_ascii_alphanumeric() || c == '_';
    text.match_indices(name).any(|(i, _)| {
        !text[..i].chars().next_back().is_some_and(word) && !text[i + name.len()..].chars().next().is_some_and(word)
    })
}

#[test]
fn verify_output_names_no_ipvl_identifier() {
    let dir = std::env::temp_dir().join(format!("seecer-messages-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut failures = Vec::new();
    for (k, (plan, kind)) in PLANS.iter().enumerate() {
        // The IPVL names that are not the plan's own spelling: every name with an `_`
        // (the plans spell none so), all of which mangling or the compiler made.
        let mut fs = FileSet::new();
        fs.insert("plan.lisp", plan);
        let out = Compiler::new().compile(&fs, "plan.lisp", &Options::default());
        let prog = out.program.unwrap_or_else(|| panic!("{plan}: {:?}", out.diagnostics));
        let ipvl: Vec<&str> = prog.names.iter().map(|n| &**n).filter(|n| n.contains('_')).collect();
        assert!(ipvl.len() >= 2, "{plan}: {ipvl:?}");

        let path = dir.join(format!("p{k}.lisp"));
        std::fs::write(&path, plan).unwrap();
        for json in [false, true] {
            let mut args = vec!["verify", path.to_str().unwrap()];
            if json {
                args.push("--json");
            }
            let o = Command::new(env!("CARGO_BIN_EXE_seecer")).args(&args).output().unwrap();
            let text = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
            assert_eq!(o.status.code(), Some(1), "{plan}: {text}");
            assert!(text.contains(kind), "{plan}: no {kind} in {text}");
            for n in &ipvl {
                if has_word(&text, n) {
                    failures.push(format!("{plan}: `{n}` in {text}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n---\n"));
}

#[test]
fn the_word_check_finds_whole_words_only() {
    assert!(has_word("undefined variable `g_x`", "g_x"));
    assert!(!has_word("undefined variable `g_xy`", "g_x"));
    assert!(!has_word("l_g_x", "g_x"));
}
