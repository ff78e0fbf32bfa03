//! Floats against SBCL's binary values: random float expressions (literals of random binary32
//! and binary64 values, integers and ratios, `+ - * /`, `float`, `abs`, `min`/`max`, `floor`,
//! `mod`, `rational`, comparisons) whose `prin1` text (or error) SBCL printed, checked into
//! `tests/data/floats-sbcl.tsv`. Each expression becomes a plan asserting SBCL's text; seecer
//! must verify it or, where it does not model the value, say `unsupported` (never a wrong
//! answer), and give SBCL's error as its violation. With SBCL installed the data is checked
//! against SBCL itself; `SEECER_REGEN_FLOATS=1` rewrites it.

mod common;

use seecer::cancel::CancelToken;
use seecer::engine::{self, Options, Verdict};
use std::process::Command;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/floats-sbcl.tsv");

use common::rng::Rng;

/// A random normal binary32 or binary64 value as a literal SBCL reads back exactly (Rust's
/// shortest round-trip digits; `d` marks a double), with a modest exponent.
fn literal(r: &mut Rng) -> String {
    let double = r.below(2) == 0;
    let span = if r.below(4) == 0 { 60 } else { 12 };
    let e = r.below(2 * span + 1) as i32 - span as i32;
    let m = 1.0 + (r.next() >> 11) as f64 / (1u64 << 53) as f64;
    let neg = if r.below(4) == 0 { "-" } else { "" };
    if double {
        let x = m * 2f64.powi(e);
        format!("{neg}{}", format!("{x:e}").replace('e', "d"))
    } else {
        let x = (m * 2f64.powi(e)) as f32;
        let t = format!("{x:e}");
        // `1e5` reads as a single float; make sure it has a fraction part or exponent marker.
        format!("{neg}{t}")
    }
}

fn leaf(r: &mut Rng) -> String {
    match r.below(10) {
        0..=4 => literal(r),
        5 => r.pick(&["0.1", "0.2", "0.3", "0.1d0", "0.3d0", "1.1", "16777217.0", "3.4028235e38", "1.0", "2.5"]).into(),
        6 => r.pick(&["1", "3", "-7", "16777217", "9007199254740993", "100000000000"]).into(),
        7 => r.pick(&["1/3", "-2/7", "1/10", "5/2"]).into(),
        8 => r.pick(&["0.5", "-0.25d0", "2.0", "4d0", "1.0e10", "1.0e-10", "1d300", "1d-300"]).into(),
        _ => r.pick(&["1.17549435e-38", "2.2250738585072014d-308", "1.7976931348623157d308", "0.0", "0.0d0"]).into(),
    }
}

fn expr(r: &mut Rng, depth: u32) -> String {
    if depth == 0 || r.below(3) == 0 {
        return leaf(r);
    }
    let a = expr(r, depth - 1);
    let b = expr(r, depth - 1);
    match r.below(16) {
        0..=2 => format!("(+ {a} {b})"),
        3..=4 => format!("(- {a} {b})"),
        5..=7 => format!("(* {a} {b})"),
        8..=9 => format!("(/ {a} {b})"),
        10 => format!("(float {a})"),
        11 => format!("(float {a} 1d0)"),
        12 => format!("({} {a} {b})", r.pick(&["min", "max"])),
        13 => format!("({} {a})", r.pick(&["abs", "floor", "round", "truncate", "ceiling", "rational"])),
        14 => format!("({} {a} {b})", r.pick(&["floor", "mod", "rem", "truncate"])),
        _ => format!("({} {a} {b})", r.pick(&["=", "<", "eql", "equal"])),
    }
}

/// The expressions: fixed cases near the rounding boundaries, then random ones.
fn expressions() -> Vec<String> {
    let fixed = [
        "(= 0.1 0.1d0)",
        "(rational 0.1)",
        "(rational 0.1d0)",
        "(float 16777217)",
        "(float 16777219)",
        "16777217.0",
        "16777219.0",
        "(+ 0.1 0.2)",
        "(= (+ 0.1d0 0.2d0) 0.3d0)",
        "(+ 0.1d0 0.2d0)",
        "(* 1e30 1e30)",
        "(* 1d300 1d300)",
        "(+ 3.4028235e38 3.4028235e38)",
        "(* 3.4028235e38 1.0000001)",
        "(/ 1.0 3)",
        "(/ 1 3.0)",
        "(/ 2 3d0)",
        "(+ 1/3 0.5)",
        "(- 1d0 1/3)",
        "(* 3 0.1)",
        "(+ 16777216 1.0)",
        "(float 1/3 1d0)",
        "(float 0.1 1d0)",
        "(float 0.1d0 1.0)",
        "(float 1d300 1.0)",
        "(float (expt 2 200))",
        "(float (expt 2 200) 1d0)",
        "(floor 7.5 2)",
        "(floor 1.0 0.1)",
        "(mod 1.0 0.1)",
        "(mod -1.0 0.3)",
        "(floor 1e20 3)",
        "(round 2.5)",
        "(round -2.5)",
        "(round 7.5 3)",
        "(round 7.5 5)",
        "(ceiling 2.5)",
        "(truncate -2.5)",
        "(expt 1.1 2)",
        "(expt 1.1 5)",
        "(expt 2.0 10)",
        "(expt 0.5d0 3)",
        "(- 0.0)",
        "(* 0 -1.0)",
        "(- 0.0 0.0)",
        "(eql 0.0 0.0d0)",
        "(= 0.0 0.0d0)",
        "(< 1/3 0.33333334)",
        "(= 1/3 0.33333334)",
        "(= 16777217 16777217.0)",
        "(= 16777216 16777217.0)",
        "(/ 1.0 0.0)",
        "(/ 1 0.0)",
        "(* 1e-30 1e-30)",
        "(* 1e-20 1e-20)",
        "1.0e7",
        "1.6777216e7",
        "1.0d0",
        "1.0e-5",
        "0.001",
        "1234567.0",
        "12345678.0",
        "1.0e-4",
        "1.5d-300",
        "3.4028235e38",
        "1.17549435e-38",
        "1.7976931348623157d308",
        "2.2250738585072014d-308",
        "123456.7",
        "9.999999e-4",
        "0.0009999999",
        "9999999.0",
        "9999999.5",
        "1d7",
        "1d-3",
        "9.999999999999998d6",
    ];
    let mut out: Vec<String> = fixed.iter().map(|s| s.to_string()).collect();
    let mut r = Rng(0x0f10_a75b_1a2e);
    // Printing of random binary values, then random expressions.
    out.extend((0..300).map(|_| literal(&mut r)));
    out.extend((0..400).map(|_| expr(&mut r, 3)));
    out
}

/// SBCL's `prin1` text of each expression, or `ERROR TYPE` for the condition it signals.
fn sbcl(exprs: &[String]) -> Option<Vec<String>> {
    let dir = std::env::temp_dir().join(format!("seecer-floats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).ok()?;
    let input = dir.join("exprs.txt");
    std::fs::write(&input, exprs.join("\n") + "\n").ok()?;
    let script = dir.join("eval.lisp");
    let src = format!(
        "(with-open-file (in {:?})
           (loop for line = (read-line in nil) while line
                 do (format t \"~a~%\"
                      (handler-case (prin1-to-string (eval (read-from-string line)))
                        (error (e) (format nil \"ERROR ~a\" (type-of e)))))))",
        input.to_string_lossy()
    );
    std::fs::write(&script, src).ok()?;
    let o = Command::new("sbcl").arg("--script").arg(&script).output().ok()?;
    let text = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<String> = text.lines().map(String::from).collect();
    (o.status.success() && lines.len() == exprs.len()).then_some(lines)
}

fn data() -> Vec<(String, String)> {
    let text = std::fs::read_to_string(DATA).expect("tests/data/floats-sbcl.tsv (SEECER_REGEN_FLOATS=1 writes it)");
    text.lines().filter_map(|l| l.split_once('\t')).map(|(a, b)| (a.to_string(), b.to_string())).collect()
}

#[test]
fn the_data_is_what_sbcl_prints() {
    let exprs = expressions();
    if std::env::var_os("SEECER_REGEN_FLOATS").is_some() {
        let values = sbcl(&exprs).expect("SBCL runs");
        let text: String = exprs.iter().zip(&values).map(|(e, v)| format!("{e}\t{v}\n")).collect();
        std::fs::write(DATA, text).expect("writes the data");
    }
    let d = data();
    let stored: Vec<&String> = d.iter().map(|(e, _)| e).collect();
    assert_eq!(
        stored,
        exprs.iter().collect::<Vec<_>>(),
        "the data's expressions are not this test's (SEECER_REGEN_FLOATS=1)"
    );
    if Command::new("sbcl").arg("--version").output().is_err() {
        eprintln!("SBCL is not installed: the data is not checked against it");
        return;
    }
    let values = sbcl(&exprs).expect("SBCL runs");
    for ((e, want), got) in d.iter().zip(&values) {
        assert_eq!(want, got, "{e}: the data says {want}, SBCL {got}");
    }
}

/// What seecer says about `(assert (string= (format nil "~s" EXPR) SBCL's text))`, or about
/// the expression for an SBCL error.
fn seecer(e: &str, want: &str) -> Result<&'static str, String> {
    let plan = match want.strip_prefix("ERROR ") {
        Some(_) => format!("(print {e})\n"),
        None => format!("(assert (string= (format nil \"~s\" {e}) {want:?}) () \"value\")\n"),
    };
    let prog = match common::plan::compile_text("floats", &plan) {
        Ok(p) => p,
        Err(d) if d.contains("too large") => return Ok("reader-error"),
        Err(d) if d.contains("not in the verifiable subset") || d.contains("negative zero") => {
            return Ok("unsupported")
        }
        Err(d) => return Err(format!("does not compile: {d}")),
    };
    let r = engine::run(&prog, Options::default(), &CancelToken::new());
    let kinds: Vec<&str> = r.violations.iter().map(|v| v.kind.as_str()).collect();
    Ok(match (r.verdict, kinds.as_slice()) {
        (Verdict::Verified, []) => "verified",
        (_, ["unsupported"]) => "unsupported",
        (_, [k]) => k,
        _ => return Err(format!("{:?} {:?}", r.verdict, r.violations.iter().map(|v| &v.message).collect::<Vec<_>>())),
    })
}

#[test]
fn float_expressions_agree_with_sbcl() {
    let mut failures = Vec::new();
    let (mut verified, mut unsupported, mut errors) = (0, 0, 0);
    for (e, want) in data() {
        let expected: &[&str] = match want.as_str() {
            "ERROR FLOATING-POINT-OVERFLOW" => &["error", "reader-error"],
            "ERROR DIVISION-BY-ZERO" | "ERROR FLOATING-POINT-INVALID-OPERATION" => &["division-by-zero"],
            w if w.starts_with("ERROR SB-INT:SIMPLE-READER") || w.starts_with("ERROR READER") => &["reader-error"],
            w if w.starts_with("ERROR") => &["type-error"],
            _ => &["verified"],
        };
        match seecer(&e, &want) {
            Ok("unsupported") => unsupported += 1,
            Ok(k) if expected.contains(&k) => {
                if k == "verified" {
                    verified += 1
                } else {
                    errors += 1
                }
            }
            Ok(k) => failures.push(format!("{e}: SBCL {want}, seecer {k}")),
            Err(m) => failures.push(format!("{e}: SBCL {want}, seecer {m}")),
        }
    }
    assert!(failures.is_empty(), "{} disagree:\n{}", failures.len(), failures.join("\n"));
    // Not vacuous: most are modelled.
    assert!(verified >= 500 && errors >= 10, "verified {verified}, errors {errors}, unsupported {unsupported}");
    eprintln!("verified {verified}, errors {errors}, unsupported {unsupported}");
}
