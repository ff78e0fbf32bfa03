//! The extended `loop` against SBCL: random loops (every clause kind, in random orders, with a
//! symbolic bound `k`) whose value and side-effect log SBCL prints for each `k`; the plan
//! asserting exactly those must verify, and `common::sbcl::differential` checks it (and its
//! merging modes) against SBCL over every `k` once more. Also the clause errors SBCL's `loop`
//! signals, with their positions.

mod common;

use seecer::engine::Verdict;
use std::process::Command;

use common::rng::Rng;

fn expr(r: &mut Rng, vars: &[String]) -> String {
    let mut all: Vec<&str> = vars.iter().map(|s| s.as_str()).collect();
    all.push("k");
    let v = r.pick(&all).to_string();
    match r.below(7) {
        0 | 1 => v,
        2 => r.below(4).to_string(),
        3 => format!("(+ {v} {})", r.below(3)),
        4 => format!("(* {v} {})", r.pick(&all)),
        _ => format!("(note {v})"),
    }
}

fn test_form(r: &mut Rng, vars: &[String]) -> String {
    let mut all: Vec<&str> = vars.iter().map(|s| s.as_str()).collect();
    all.push("k");
    let v = r.pick(&all).to_string();
    let n = r.below(4);
    match r.below(4) {
        0 => format!("(< {v} {n})"),
        1 => format!("(> {v} {n})"),
        2 => format!("(evenp (+ {v} {n}))"),
        _ => format!("(= {v} {n})"),
    }
}

/// One random extended `loop`; it always ends (a bounded `for` or a `repeat`).
fn random_loop(r: &mut Rng) -> String {
    let mut vars: Vec<String> = Vec::new();
    let mut parts: Vec<String> = Vec::new();
    let mut bounded = false;
    if r.chance(15) {
        parts.push("named lp".into());
    }
    for i in 0..1 + r.below(3) {
        let name = format!("v{i}");
        if !vars.is_empty() && r.chance(15) {
            parts.push(format!("{} {}", r.pick(&["while", "until"]), test_form(r, &vars)));
        }
        match r.below(20) {
            0..=6 => {
                let a = r.pick(&["from 0", "from 1", "from k", "", "upfrom 1"]);
                let mut b = r.pick(&["below 3", "below k", "below (+ k 1)", "to 2", "to k", "upto 3", ""]);
                if a.is_empty() && b.is_empty() {
                    b = "below 3";
                }
                bounded |= !b.is_empty();
                let by = if r.chance(30) { "by 2" } else { "" };
                let mut ps: Vec<&str> = [a, b, by].into_iter().filter(|p| !p.is_empty()).collect();
                if ps.len() > 1 && r.chance(30) {
                    ps.reverse();
                }
                parts.push(format!("for {name} {}", ps.join(" ")));
            }
            7 | 8 => {
                bounded = true;
                parts.push(format!("for {name} downfrom {} to {}", r.pick(&["3", "k"]), r.pick(&["0", "1"])));
            }
            9..=12 => {
                bounded = true;
                let l = r.pick(&["'(1 2 3)", "(list k 1 2 k)", "(note (list 5 6))", "nil"]);
                let by = if r.chance(25) { " by #'cddr" } else { "" };
                parts.push(format!("for {name} in {l}{by}"));
            }
            13 | 14 => {
                bounded = true;
                parts.push(format!("for {name} on {}", r.pick(&["'(1 2 3)", "(list k 2)"])));
            }
            _ => {
                let init = expr(r, &vars);
                let mut with_self = vars.clone();
                with_self.push(name.clone());
                let then = if r.chance(70) { format!(" then {}", expr(r, &with_self)) } else { String::new() };
                parts.push(format!("for {name} = {init}{then}"));
            }
        }
        vars.push(name);
    }
    if !bounded || r.chance(30) {
        parts.push(format!("repeat {}", r.pick(&["2", "k", "4"])));
    }
    if r.chance(20) {
        let at = r.below(parts.len() + 1);
        parts.insert(at, format!("with w = {}", expr(r, &[])));
    }
    if r.chance(20) {
        parts.push("initially (note :init)".into());
    }
    // Body clauses; the anonymous collector keeps one class (SBCL's rule).
    let mut anon: Option<usize> = None;
    let mut intos: Vec<String> = Vec::new();
    let acc = |r: &mut Rng, vars: &[String], anon: &mut Option<usize>, intos: &mut Vec<String>| -> String {
        let kind = r.pick(&["collect", "sum", "count", "maximize", "minimize", "append"]);
        let e = match kind {
            "append" => format!("(list {})", expr(r, vars)),
            "count" => test_form(r, vars),
            _ => expr(r, vars),
        };
        let class = match kind {
            "collect" | "append" => 0,
            "sum" | "count" => 1,
            _ => 2,
        };
        let into = |name: String, intos: &mut Vec<String>| {
            if !intos.contains(&name) {
                intos.push(name.clone());
            }
            format!("{kind} {e} into {name}")
        };
        if r.chance(40) {
            return into(format!("a{class}"), intos);
        }
        match anon {
            None => *anon = Some(class),
            Some(c) if *c != class => return into(format!("b{class}"), intos),
            _ => {}
        }
        format!("{kind} {e}")
    };
    let mut body: Vec<String> = Vec::new();
    for _ in 0..1 + r.below(3) {
        let c = match r.below(16) {
            0..=5 => acc(r, &vars, &mut anon, &mut intos),
            6 | 7 => format!("do (note {})", expr(r, &vars)),
            8..=11 => {
                let mut t = format!("when {} {}", test_form(r, &vars), acc(r, &vars, &mut anon, &mut intos));
                if r.chance(30) {
                    t += &format!(" and do (note {})", expr(r, &vars));
                }
                if r.chance(50) {
                    t += &format!(" else {}", acc(r, &vars, &mut anon, &mut intos));
                }
                if r.chance(50) {
                    t += " end";
                }
                t
            }
            12 => format!("while {}", test_form(r, &vars)),
            13 => format!("until {}", test_form(r, &vars)),
            14 => format!("when {} collect it", test_form(r, &vars)),
            _ => format!("if {} return {}", test_form(r, &vars), expr(r, &vars)),
        };
        body.push(c);
    }
    if anon.is_none() && r.chance(25) {
        let agg = format!("{} {}", r.pick(&["always", "never", "thereis"]), test_form(r, &vars));
        // `always`/`never`/`thereis` are body clauses wherever they are written: before a
        // trailing `repeat` (allowed after body code), that `repeat` still tests first.
        match parts.last() {
            Some(p) if p.starts_with("repeat") && r.chance(50) => {
                let at = parts.len() - 1;
                parts.insert(at, agg)
            }
            _ => body.push(agg),
        }
    }
    let fin = if !intos.is_empty() && r.chance(70) {
        format!(" finally (return (list {}))", intos.join(" "))
    } else if r.chance(30) {
        " finally (note :fin)".to_string()
    } else {
        String::new()
    };
    format!("(loop {} {}{fin})", parts.join(" "), body.join(" "))
}

const K: usize = 3;
const PRELUDE: &str = "(defvar *log* nil)\n(defun note (x) (push x *log*) x)\n";

/// SBCL's value and log of each program for k = 0..=K (`None`: an error in some k).
fn sbcl_values(progs: &[String]) -> Vec<Option<Vec<String>>> {
    let mut out: Vec<Option<Vec<String>>> = vec![Some(Vec::new()); progs.len()];
    let dir = std::env::temp_dir().join(format!("seecer-loops-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for k in 0..=K {
        let mut src = format!("{PRELUDE}(defvar k {k})\n(let ((*print-case* :downcase) (*print-pretty* nil))\n");
        for (i, p) in progs.iter().enumerate() {
            src += &format!(
                "(format t \"~&P{i} ~s~%\" (handler-case (progn (setf *log* nil) (let ((r {p})) (list r (reverse *log*)))) (error () :error)))\n"
            );
        }
        src += ")\n";
        let f = dir.join(format!("values-{k}.lisp"));
        std::fs::write(&f, src).unwrap();
        let o = Command::new("sbcl").arg("--script").arg(&f).output().expect("SBCL is installed (.ci/run installs it)");
        let text = String::from_utf8_lossy(&o.stdout);
        for (i, slot) in out.iter_mut().enumerate() {
            let line = text.lines().find_map(|l| l.strip_prefix(&format!("P{i} ")));
            match (line, slot.as_mut()) {
                (Some(v), Some(vs)) if v != ":error" => vs.push(v.to_string()),
                _ => *slot = None,
            }
        }
    }
    out
}

#[test]
fn random_loops_agree_with_sbcl() {
    let mut r = Rng(0x005e_ece4_100b);
    let progs: Vec<String> = (0..60).map(|_| random_loop(&mut r)).collect();
    let values = sbcl_values(&progs);
    let dir = std::env::temp_dir().join(format!("seecer-loops-{}", std::process::id()));
    let mut checked = 0;
    let mut failures = Vec::new();
    for (i, (p, v)) in progs.iter().zip(&values).enumerate() {
        // Loops SBCL signals an error in (a type error of the generated arithmetic) are left out.
        let Some(v) = v else { continue };
        let cases: Vec<String> = v.iter().enumerate().map(|(k, x)| format!("({k} (quote {x}))")).collect();
        let plan = format!(
            "{PRELUDE}(let ((k (sym-int (quote k) 0 {K})))\n  (setf *log* nil)\n  (let ((r {p}))\n    (assert (equal (list r (reverse *log*)) (case k {})))))\n",
            cases.join(" ")
        );
        let path = dir.join(format!("loop-{i}.lisp"));
        std::fs::write(&path, &plan).unwrap();
        match common::sbcl::differential(&path, &[]) {
            Ok(Verdict::Verified) => checked += 1,
            Ok(other) => failures.push(format!("{p}\n  seecer: {other:?} (SBCL: verified)\n{plan}")),
            Err(e) => failures.push(format!("{p}\n  {e}")),
        }
    }
    assert!(failures.is_empty(), "{} of {checked} disagree:\n{}", failures.len(), failures.join("\n\n"));
    assert!(checked >= 40, "only {checked} of {} random loops ran under SBCL without an error", progs.len());
}

#[test]
fn loop_clause_errors_have_messages_and_spans() {
    let cases: &[(&str, &str, u32, u32)] = &[
        ("(loop always t for x in l)", "iteration in `loop` follows body code", 1, 16),
        ("(loop for x across v do (f x))", "`for … across` is not in the verifiable subset yet", 1, 13),
        (
            "(loop for i from 1 to 3 nconc i)",
            "the `loop` clause `nconc` (destructive) is not in the verifiable subset yet",
            1,
            25,
        ),
        ("(loop for i below 3 collect i for j below 2)", "iteration in `loop` follows body code", 1, 31),
        ("(loop for i below 3 for i below 2)", "the variable `i` is bound twice by this `loop`", 1, 25),
        ("(loop for i below 3 always t collect i)", "cannot be combined with an anonymous collection", 1, 28),
        ("(loop for i below 3 collect i into x sum i into x)", "incompatible accumulations", 1, 38),
        ("(loop for i fixnum below 3)", "typed `loop` variables are not in the verifiable subset yet", 1, 13),
        ("(loop for (a b) in l)", "destructuring in `loop` is not in the verifiable subset yet", 1, 11),
        ("(loop for i downto 0)", "a downward `for` needs a `from`", 1, 13),
        ("(loop for i from 0 below 3 above 1)", "a second `above` phrase in one `for` clause", 1, 28),
        ("(loop for i upfrom 0 downto 3)", "conflicting stepping directions", 1, 13),
        ("(loop for x in l by #'car)", "a `loop` step function other than", 1, 21),
        ("(loop when)", "expected a test form", 1, 7),
        ("(loop when t while x)", "`while` cannot follow a `loop` conditional", 1, 14),
        ("(loop named 1)", "a `loop` name must be a symbol", 1, 13),
        ("(loop for i below 3 else x)", "`else` is misplaced at the top level of `loop`", 1, 21),
        ("(loop 1 2)", "a `loop` keyword was expected here", 1, 7),
        ("(loop for x = 1 and y = 2)", "`for … and …` (parallel stepping)", 1, 17),
        ("(loop do 1)", "a compound form was expected here", 1, 7),
        ("(loop for i below 3 finally)", "a compound form was expected here", 1, 21),
        ("(loop for i below 3 collect i into 1)", "the `into` variable must be a symbol", 1, 36),
        ("(loop for)", "expected a variable after `for`", 1, 7),
        ("(loop for i)", "expected `from`, `to`, `below`, `in`, `on` or `=` after the variable", 1, 7),
        ("(loop for i in)", "expected a list", 1, 13),
        ("(loop for i from)", "expected a start value", 1, 13),
        ("(loop for i from 1 to)", "expected an end value", 1, 20),
        ("(loop for i from 1 by)", "expected a step", 1, 20),
        ("(loop repeat)", "expected a count", 1, 7),
        ("(loop while)", "expected a condition", 1, 7),
    ];
    let failures = common::plan::error_table(cases);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
