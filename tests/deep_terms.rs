//! Terms far deeper than any native stack (issue 8.6–8.7): built, evaluated, translated to
//! Z3, printed and dropped on threads with ordinary stacks; printing a DAG whose tree is
//! exponentially large is bounded in size and time.

use seecer::cancel::CancelToken;
use seecer::solver::{PathCond, SatResult, Solver, Z3Solver};
use seecer::term::{eval, Const, Model, Sort, Term};
use std::sync::Arc;
use std::time::{Duration, Instant};

const DEPTH: usize = 1_000_000;

/// `x := x + s` `n` times, from `x = 0`: `s + s + … + s`, a chain `n` deep.
fn long_sum(s: &Term, n: usize) -> Term {
    let mut x = Term::int(0);
    for _ in 0..n {
        x = Term::add(&x, s);
    }
    x
}

fn on_thread<T: Send + 'static>(stack: usize, f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new().stack_size(stack).spawn(f).unwrap().join().expect("no stack overflow")
}

#[test]
fn a_million_deep_term_evaluates_prints_and_drops_on_a_small_stack() {
    // 2 MiB: Rust's default for spawned threads.
    on_thread(2 << 20, || {
        let s = Term::var("s", Sort::Int);
        let x = long_sum(&s, DEPTH);
        // `s` and 999 999 additions (0 + s folds to s).
        assert_eq!(seecer::term::dag_size(&x), DEPTH);
        let mut m = Model::default();
        m.values.insert(Arc::from("s"), Const::Int(3.into()));
        assert_eq!(eval(&x, &m), Some(Const::Int((3 * DEPTH as i64).into())));
        let cond = Term::lt(&x, &Term::int(7));
        assert_eq!(seecer::term::eval_bool(&cond, &m), Some(false));
        let start = Instant::now();
        let text = cond.to_lisp(2000);
        assert!(text.chars().count() <= 2001 && text.ends_with('…'), "{text}");
        assert!(text.starts_with("(< (+ (+ (+ "), "{text}");
        let shown = format!("{cond}");
        assert!(shown.len() <= seecer::term::print::DEFAULT_MAX_CHARS + 4);
        drop((x, cond));
        assert!(start.elapsed() < Duration::from_secs(20));
    });
}

/// Z3 itself needs a few KB per node of a sum this deep (4 GB for a million), so the solver
/// test uses 100 000: still far past what a recursive translation survives on this stack.
const Z3_DEPTH: usize = 100_000;

#[test]
fn a_deep_term_goes_through_z3() {
    // The CLI's worker stack (16 MiB); the translation itself is iterative.
    on_thread(16 << 20, || {
        let s = Term::var("s", Sort::Int);
        let x = long_sum(&s, Z3_DEPTH);
        // x = 100 000 · s, so x = 5 has no integer solution and x = 200 000 has s = 2.
        let cancel = CancelToken::new();
        let mut z3 = Z3Solver::new(&cancel);
        let pc = PathCond::new();
        assert!(matches!(z3.check(&pc, &Term::eq(&x, &Term::int(5)), None), SatResult::Unsat));
        match z3.check(&pc, &Term::eq(&x, &Term::int(2 * Z3_DEPTH as i64)), None) {
            SatResult::Sat(m) => assert_eq!(m.get("s"), Some(&Const::Int(2.into()))),
            r => panic!("{r:?}"),
        }
    });
}

#[test]
fn printing_an_exponential_dag_shares_and_is_bounded() {
    on_thread(2 << 20, || {
        let a = Term::var("wumpus-x", Sort::Int);
        let start = Instant::now();
        // t_{k+1} = t_k + t_k: depth 10 000, a tree of 2^10000 leaves.
        let mut t = a.clone();
        for _ in 0..10_000 {
            t = Term::add(&t, &t);
        }
        let c = Term::lt(&t, &Term::int(1));
        let text = c.to_lisp(3000);
        assert!(text.len() <= 3000 + '…'.len_utf8());
        assert!(text.starts_with("(let* ((%1 (+ wumpus-x wumpus-x)) (%2 (+ %1 %1)) (%3 (+ %2 %2))"), "{text}");
        assert!(text.ends_with('…'));
        // Unbounded: one binding per shared node, linear in the DAG.
        let full = c.to_lisp(usize::MAX);
        assert!(full.ends_with("(< (+ %9999 %9999) 1))"), "{}", &full[full.len() - 40..]);
        assert!(full.len() < 400_000);
        drop((t, c));
        assert!(start.elapsed() < Duration::from_secs(10), "{:?}", start.elapsed());
    });
}

#[test]
fn lisp_syntax_over_sym_names() {
    let wx = Term::var("wumpus-x", Sort::Int);
    let gy = Term::var("gold-y", Sort::Int);
    let c = Term::and(&Term::eq(&wx, &Term::int(1)), &Term::not(&Term::eq(&gy, &Term::int(0))));
    let text = c.to_lisp(1000);
    // `and` orders its arguments by term id; either order is the same condition.
    assert!(
        text == "(and (= wumpus-x 1) (not (= gold-y 0)))" || text == "(and (not (= gold-y 0)) (= wumpus-x 1))",
        "{text}"
    );
    let b = Term::var("b", Sort::Bool);
    let d = Term::and(&Term::and(&b, &Term::lt(&wx, &gy)), &Term::le(&gy, &Term::int(3)));
    assert_eq!(d.to_lisp(1000).matches("(and").count(), 1, "nested ands are flattened: {}", d.to_lisp(1000));
    let str_eq = Term::eq(&Term::var("name", Sort::Str), &Term::string("a \"q\""));
    assert!(str_eq.to_lisp(100).contains("string="));
    assert!(str_eq.to_lisp(100).contains(r#""a \"q\"""#), "{}", str_eq.to_lisp(100));
    assert_eq!(Term::bool(true).to_lisp(10), "t");
    assert_eq!(Term::bool(false).to_lisp(10), "nil");
    assert_eq!(Term::ite(&b, &wx, &gy).to_lisp(100), "(if b wumpus-x gold-y)");
}

#[test]
fn let_bindings_come_after_what_they_use() {
    // `a = c + 1` and `c = x * y` both shared, `a` reached first: `c` is still bound first.
    let x = Term::var("x", Sort::Int);
    let y = Term::var("y", Sort::Int);
    let c = Term::mul(&x, &y);
    let a = Term::add(&c, &Term::int(1));
    let r = Term::and(&Term::lt(&Term::mul(&a, &c), &Term::int(0)), &Term::lt(&a, &Term::int(5)));
    let text = r.to_lisp(1000);
    assert!(text.starts_with("(let* ((%1 (* x y)) (%2 (+ %1 1))) (and "), "{text}");
    assert!(text.contains("(< (* %2 %1) 0)") && text.contains("(< %2 5)"), "{text}");
}

/// The CLI end to end on a term a million additions deep (`x := x + s` in a loop): its worker
/// thread has an ordinary 16 MiB stack, and the run evaluates the term, reports the violation
/// with its condition, and drops everything.
#[test]
fn the_cli_verifies_a_million_step_accumulation() {
    let text = "sym s int;\nx := 0;\ni := 0;\nl:\nc := i >= 1000000;\nif c goto done;\nx := x + s;\ni := i + 1;\ngoto l;\ndone:\nok := x > 0;\nassert ok;\n";
    let dir = std::env::temp_dir().join(format!("seecer-deep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("loop.ipvl");
    std::fs::write(&f, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["run", &f.to_string_lossy(), "--first", "--max-steps", "20000000", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["verdict"], "violated");
    assert_eq!(j["violations"][0]["counterexample"]["s"], 0);
    let cond = j["violations"][0]["condition"].as_str().unwrap();
    assert!(cond.starts_with("(not (< 0 (+ (+ (+ ") && cond.ends_with('…'), "{cond}");
    assert!(cond.len() < 5000);
}

/// A list nested 300 000 deep (`(setq l (list l))` in a loop) is compared with `equal` and
/// dropped without a recursion as deep (the CLI's worker has a 16 MiB stack).
#[test]
fn the_cli_drops_a_deeply_nested_list() {
    let dir = std::env::temp_dir().join(format!("seecer-deep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("nested.lisp");
    std::fs::write(&f, "(defparameter *l* nil)\n(dotimes (i 300000) (setq *l* (list *l*)))\n(assert (consp *l*))\n(assert (equal *l* (list (car *l*))))\n")
        .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_seecer"))
        .args(["verify", &f.to_string_lossy(), "--max-steps", "100000000", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}

/// A term squared again and again (`(setq x (* x x))` forty times) has a value of 2^40 bits
/// under any model with `|x| > 1`: evaluation gives up past its product bound instead of
/// taking memory without end, quickly, and small products still evaluate.
#[test]
fn repeated_squaring_has_no_value_past_the_bound() {
    let x = Term::var("x", Sort::Int);
    let mut t = x.clone();
    for _ in 0..40 {
        t = Term::mul(&t, &t);
    }
    let mut m = Model::default();
    m.values.insert(Arc::from("x"), Const::Int(2.into()));
    let start = Instant::now();
    assert_eq!(eval(&Term::lt(&Term::int(1), &t), &m), None);
    assert!(start.elapsed() < Duration::from_secs(10), "{:?}", start.elapsed());
    let mut small = x.clone();
    for _ in 0..10 {
        small = Term::mul(&small, &small);
    }
    assert_eq!(eval(&Term::lt(&Term::int(1), &small), &m), Some(Const::Bool(true)));
}
