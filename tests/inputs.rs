//! Bad and hostile input end to end: `load` confinement (symlinks, special files, size cap),
//! deeply nested input, one diagnostic per reader problem, and `--set` validation.

use seecer::compile::{Compiler, FileSet, Options};
use seecer::syntax::MAX_NESTING;

/// Compiles `text` as `plan.lisp` on a thread with `stack` bytes of stack.
fn compile_on(stack: usize, text: String) -> Vec<String> {
    std::thread::Builder::new()
        .stack_size(stack)
        .spawn(move || {
            let mut fs = FileSet::new();
            fs.insert("plan.lisp", &text);
            let out = Compiler::new().compile(&fs, "plan.lisp", &Options::default());
            out.errors().map(|d| d.to_string()).collect()
        })
        .unwrap()
        .join()
        .expect("no stack overflow")
}

/// Nesting up to the reader's limit compiles (the compiler's walk and quasiquote recurse once
/// per level) on a 4 MiB stack, half a main thread's; one level more is one reader error.
#[test]
fn nesting_at_the_limit_compiles_on_a_small_stack() {
    let d = MAX_NESTING - 2;
    let nest = |d: usize, open: &str, inner: &str, close: &str| format!("{}{inner}{}", open.repeat(d), close.repeat(d));
    for text in [
        format!("(defvar *x* 0)\n{}", nest(d, "(progn ", "(setq *x* 1)", ")")),
        nest(d, "(+ 1 ", "1", ")"),
        nest(d, "(if t ", "1", " 2)"),
        nest(d, "(let ((y 1)) ", "y", ")"),
        format!("(print '{})", nest(d, "(", "a", ")")),
        format!("(print `{})", nest(d, "(", "a", ")")),
        // Four levels a step: list, unquote, list, backquote.
        format!("(print `{})", nest(d / 4, "(x ,(car `", "(1)", "))")),
    ] {
        let errs = compile_on(4 << 20, text.clone());
        assert!(errs.is_empty(), "{}: {errs:?}", &text[..20]);
    }
    let too_deep = [
        nest(MAX_NESTING + 1, "(progn ", "1", ")"),
        format!("(print `{})", nest(d / 2, "(x ,(car `", "(1)", "))")),
        nest(MAX_NESTING + 1, "'", "x", ""),
    ];
    for text in too_deep {
        let errs = compile_on(4 << 20, text.clone());
        assert_eq!(errs.len(), 1, "{errs:?}");
        assert!(errs[0].ends_with(&format!("error: nesting deeper than {MAX_NESTING}")), "{errs:?}");
    }
}

// ----- the CLI -----

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs seecer; a run that does not end within 20 s is killed and fails the test (a FIFO
/// opened for reading would hang).
fn seecer(args: &[&str]) -> (Output, Duration) {
    let t = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs seecer");
    while child.try_wait().expect("waits").is_none() {
        if t.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            panic!("seecer {args:?} hangs");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    (child.wait_with_output().expect("output"), t.elapsed())
}

/// The error lines of a run that must fail with exit 3.
fn fails(args: &[&str]) -> Vec<String> {
    let (out, _) = seecer(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(3), "{args:?}: {err}");
    err.lines().filter(|l| l.contains("error:")).map(String::from).collect()
}

/// A fresh directory for one test.
fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("seecer-inputs-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(p: &Path, text: &str) -> String {
    std::fs::write(p, text).unwrap();
    p.to_string_lossy().into_owned()
}

fn one_error(lines: &[String], at: &str, message: &str) {
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(lines[0].starts_with(at) && lines[0].contains(message), "want `{at}…{message}`, got {lines:?}");
}

#[test]
fn symlinks_out_of_the_root_are_outside_it() {
    let d = tmp("links");
    let root = d.join("root");
    std::fs::create_dir_all(root.join("inner")).unwrap();
    std::fs::create_dir_all(d.join("outside")).unwrap();
    write(&d.join("outside/secret.lisp"), "(defun secret () 1)\n");
    write(&root.join("inner/ok.lisp"), "(defun ok () 1)\n");
    let link = |target: &Path, name: &str| std::os::unix::fs::symlink(target, root.join(name)).unwrap();
    link(&d.join("outside/secret.lisp"), "to-outside.lisp");
    link(Path::new("../outside/secret.lisp"), "relative-out.lisp");
    link(Path::new("/etc/passwd"), "passwd.lisp");
    link(&d.join("outside"), "outdir");
    link(Path::new("inner/ok.lisp"), "to-inside.lisp");
    link(Path::new("missing.lisp"), "dangling.lisp");
    let plan = root.join("plan.lisp");
    for target in
        ["../outside/secret.lisp", "to-outside.lisp", "relative-out.lisp", "passwd.lisp", "outdir/secret.lisp"]
    {
        let p = write(&plan, &format!("(defun f () 1)\n  (load \"{target}\")\n"));
        let e = fails(&["compile", &p]);
        one_error(&e, &format!("{p}:2:3: error: "), &format!("`{target}` is outside the project root"));
    }
    // A link that stays inside the root is followed.
    let p = write(&plan, "(load \"to-inside.lisp\")\n(assert (= (ok) 1))\n");
    let (out, _) = seecer(&["verify", &p]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    // With the root widened, the outside file is allowed.
    let p = write(&plan, "(load \"to-outside.lisp\")\n(assert (= (secret) 1))\n");
    let (out, _) = seecer(&["verify", &p, "--root", &d.to_string_lossy()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let p = write(&plan, "(load \"dangling.lisp\")\n");
    one_error(&fails(&["compile", &p]), &format!("{p}:1:1: error: "), "no such file");
}

#[test]
fn only_regular_files_are_read() {
    let d = tmp("special");
    let fifo = d.join("fifo.lisp");
    let ok = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs");
    assert!(ok.success());
    std::fs::create_dir_all(d.join("dir.lisp")).unwrap();
    let plan = d.join("plan.lisp");
    for (target, what) in [("fifo.lisp", "a FIFO"), ("dir.lisp", "a directory")] {
        let p = write(&plan, &format!("(load \"{target}\")\n"));
        let e = fails(&["compile", &p]);
        one_error(&e, &format!("{p}:1:1: error: "), &format!("not a regular file ({what})"));
    }
    // A device, with the root opened up to reach it.
    let p = write(&plan, "(load \"/dev/zero\")\n");
    let e = fails(&["compile", &p, "--root", "/"]);
    one_error(&e, &format!("{p}:1:1: error: "), "not a regular file (a device)");
    // The plan (and an IPVL file) named on the command line.
    let f = fifo.to_string_lossy().into_owned();
    for cmd in ["compile", "verify", "run"] {
        one_error(&fails(&[cmd, &f]), &format!("{f}:1:1: error: "), "not a regular file (a FIFO)");
        one_error(&fails(&[cmd, "/dev/zero"]), "/dev/zero:1:1: error: ", "not a regular file (a device)");
    }
}

#[test]
fn files_over_64_mib_are_too_large() {
    let d = tmp("large");
    let big = d.join("big.lisp");
    std::fs::File::create(&big).unwrap().set_len(65 << 20).unwrap(); // sparse
    let plan = d.join("plan.lisp");
    let p = write(&plan, "(defvar *x* 1)\n(load \"big.lisp\")\n");
    one_error(
        &fails(&["compile", &p]),
        &format!("{p}:2:1: error: "),
        "file too large (68157440 bytes; the limit is 64 MiB)",
    );
    let b = big.to_string_lossy().into_owned();
    one_error(&fails(&["verify", &b]), &format!("{b}:1:1: error: "), "file too large");
    one_error(&fails(&["run", &b]), &format!("{b}:1:1: error: "), "file too large");
    // Exactly 64 MiB is still read.
    std::fs::write(&big, " ".repeat(64 << 20)).unwrap();
    let (out, _) = seecer(&["compile", &p]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn deep_nesting_is_one_error_quickly() {
    let d = tmp("deep");
    let n = 100_000;
    let cases = [
        ("open.lisp", "(".repeat(n)),
        ("closed.lisp", format!("{}{}", "(".repeat(n), ")".repeat(n))),
        ("quotes.lisp", format!("(print {}x)", "'".repeat(n))),
        ("backquotes.lisp", format!("(print {}1{})", "`(a ,".repeat(n / 2), ")".repeat(n / 2))),
    ];
    for (name, text) in cases {
        let p = write(&d.join(name), &text);
        let (out, took) = seecer(&["compile", &p]);
        assert_eq!(out.status.code(), Some(3));
        let err = String::from_utf8_lossy(&out.stderr);
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{name}: {lines:?}");
        assert!(lines[0].ends_with(&format!("error: nesting deeper than {MAX_NESTING}")), "{lines:?}");
        assert!(took < Duration::from_secs(5), "{name}: {took:?}");
    }
    // IPVL is flat: a deeply parenthesised operand is one parse error.
    let p = write(&d.join("deep.ipvl"), &format!("x := {}1{};\n", "(".repeat(n), ")".repeat(n)));
    let (out, took) = seecer(&["run", &p]);
    assert_eq!(out.status.code(), Some(3));
    assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
    assert!(took < Duration::from_secs(5), "{took:?}");
}

#[test]
fn each_reader_problem_is_one_diagnostic() {
    let d = tmp("reader");
    let cases = [
        ("(defun f () (+ 1 2)\n", "1:1", "unclosed `(`"),
        ("(defun f () 1)\n(list 1))\n", "2:9", "unmatched `)`"),
        ("(defun f () 1)\n(list \"abc)\n", "2:7", "unterminated string"),
        ("(defun f () 1)\n(list #z)\n", "2:7", "unsupported `#` reader syntax"),
        ("(defun f () 1)\n(list #<x>)\n", "2:7", "unsupported `#` reader syntax"),
        ("(defun f () 1)\n(list 1/0)\n", "2:7", "division by zero in the ratio `1/0`"),
        ("(defun f () 1)\n(list ')\n", "2:7", "expected a form after this"),
        ("(defun f () 1)\n(list #| open\n", "2:7", "unterminated `#|` comment"),
        ("(defun f (x)\n  (let ((y x))\n(list 1)\n", "1:1", "unclosed `(`"),
    ];
    for (text, at, msg) in cases {
        let p = write(&d.join("plan.lisp"), text);
        let (out, _) = seecer(&["compile", &p]);
        assert_eq!(out.status.code(), Some(3), "{text}");
        let err = String::from_utf8_lossy(&out.stderr);
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{text:?}: {lines:?}");
        assert!(lines[0].starts_with(&format!("{p}:{at}: error: {msg}")), "{text:?}: {lines:?}");
    }
}

#[test]
fn set_values_are_checked() {
    let d = tmp("set");
    let p = write(&d.join("plan.lisp"), "(defparameter *scale* 1)\n(assert (= *scale* 1))\n");
    for (arg, msg) in [
        ("scale=1 2", "the value is 2 forms, not one"),
        ("scale=1/0", "the value does not read: division by zero in the ratio `1/0`"),
        ("2=3", "the name `2` is not a symbol"),
        ("=3", "the name before `=` is empty"),
        ("x=", "the value after `=` is empty"),
        ("scale=(", "the value does not read: unclosed `(`"),
        ("scale=\"ab", "the value does not read: unterminated string"),
        ("scale", "expected NAME=VALUE"),
    ] {
        let e = fails(&["verify", &p, "--set", arg]);
        assert_eq!(e.len(), 1, "{arg}: {e:?}");
        assert!(e[0].starts_with(&format!("seecer: error: --set `{arg}`: {msg}")), "{arg}: {e:?}");
    }
    let (out, _) = seecer(&["verify", &p, "--set", "scale=2"]);
    assert_eq!(out.status.code(), Some(1));
    let (out, _) = seecer(&["verify", &p, "--set", " scale = (- 3 2) "]);
    assert_eq!(out.status.code(), Some(0));
}

/// A query Z3 cannot decide (nonlinear integer arithmetic: hunt7 006's plan ran for 400 s
/// with growing memory; the interval layer decides that one now, so here the bound on `n·n`
/// comes from an assumption the intervals do not see) ends as `unknown` with the reason once
/// one query has taken `SEECER_QUERY_TIMEOUT_MS` (30 s by default; 1 s here) or Z3 gives up on
/// it, instead of never.
#[test]
fn an_undecidable_query_ends_unknown() {
    let d = tmp("nonlinear");
    let plan = write(
        &d.join("plan.lisp"),
        "(let ((n (sym-int 'n 0 100000)))\n  (assume (<= (* n n) 16000000))\n  (assert (numberp (+ (* n 2.0) (* n n)))))\n",
    );
    let t = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["verify", &plan])
        .env("SEECER_QUERY_TIMEOUT_MS", "1000")
        .output()
        .expect("runs seecer");
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(2), "{text}{}", String::from_utf8_lossy(&out.stderr));
    // Z3 either runs out of its 1 s on a query or, on a faster machine, gives up on its own
    // ("incomplete (theory arithmetic)", seen in CI): both are `unknown` with the solver's reason.
    assert!(
        text.contains("no answer to one query within 1000 ms") || text.contains("reason: solver: Z3 answered unknown"),
        "{text}"
    );
    assert!(t.elapsed() < Duration::from_secs(60), "{:?}", t.elapsed());
}
