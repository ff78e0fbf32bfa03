//! The string term operators (`str.++`, `str.len`, `str.<`, `str.prefixof`, Lisp decimal
//! printing): concrete evaluation and the Z3 translation must agree on every point of small
//! domains, and string constants must reach Z3 and come back character for character.

use seecer::cancel::CancelToken;
use seecer::solver::{PathCond, SatResult, Solver, Z3Solver};
use seecer::term::{eval, Const, Model, Sort, Term};
use std::sync::Arc;

fn s(x: &str) -> Term {
    Term::string(x)
}

/// For every model in `models`, Z3 must agree that `t` has exactly the value `eval` gives.
fn agrees(solver: &mut Z3Solver, t: &Term, vars: &[(&str, Sort)], models: &[Vec<Const>]) {
    for vals in models {
        let mut m = Model::default();
        let mut pc = PathCond::new();
        for ((name, sort), v) in vars.iter().zip(vals) {
            m.values.insert(Arc::from(*name), v.clone());
            pc = pc.and(Term::eq(&Term::var(name, *sort), &Term::constant(v.clone())));
        }
        let want = eval(t, &m).expect("defined");
        let differs = Term::not(&Term::eq(t, &Term::constant(want.clone())));
        match solver.check(&pc, &differs, None) {
            SatResult::Unsat => {}
            other => panic!("{t} at {vals:?}: eval gives {want}, Z3 says another value is possible: {other:?}"),
        }
    }
}

fn ints(lo: i64, hi: i64) -> Vec<Vec<Const>> {
    (lo..=hi).map(|i| vec![Const::Int(i.into())]).collect()
}

#[test]
fn decimal_printing_agrees_with_z3() {
    let mut z = Z3Solver::new(&CancelToken::new());
    let n = Term::var("n", Sort::Int);
    let dec = Term::int_to_dec(&n);
    agrees(&mut z, &dec, &[("n", Sort::Int)], &ints(-120, 120));
    let framed = Term::str_concat(&[s("<"), dec.clone(), s(">")]);
    agrees(&mut z, &framed, &[("n", Sort::Int)], &ints(-15, 15));
    agrees(&mut z, &Term::str_len(&framed), &[("n", Sort::Int)], &ints(-15, 15));
    // The digit count by magnitude, at the boundaries and past the unrolled range.
    let big: Vec<Vec<Const>> = ["999999999999999999", "1000000000000000000", "-1000000000000000000", "-99", "100"]
        .iter()
        .map(|v| vec![Const::Int(v.parse().unwrap())])
        .collect();
    agrees(&mut z, &Term::str_len(&dec), &[("n", Sort::Int)], &big);
    // Equalities with constants are rewritten (prefix and suffix matched off, `dec(n) = "7"`
    // to `n = 7`); the rewrite must mean the same on every point.
    for c in ["<7>", "<-3>", "<07>", "<>", "7>", "<+1>", "x"] {
        let e = Term::eq(&framed, &s(c));
        agrees(&mut z, &e, &[("n", Sort::Int)], &ints(-9, 9));
    }
    assert_eq!(Term::eq(&framed, &s("<7>")), Term::eq(&n, &Term::int(7)));
    assert_eq!(Term::eq(&framed, &s("<07>")), Term::bool(false));
    // Constants fold; negative numbers keep their sign.
    assert_eq!(Term::int_to_dec(&Term::int(-42)), s("-42"));
    assert_eq!(Term::str_concat(&[s("a"), s(""), s("b")]), s("ab"));
    assert_eq!(Term::str_len(&s("héllo")), Term::int(5));
}

#[test]
fn comparisons_agree_with_z3() {
    let mut z = Z3Solver::new(&CancelToken::new());
    let n = Term::var("n", Sort::Int);
    let m = Term::var("m", Sort::Int);
    let (a, b) = (Term::int_to_dec(&n), Term::int_to_dec(&m));
    let vars = [("n", Sort::Int), ("m", Sort::Int)];
    let mut models = Vec::new();
    for i in -11..=11i64 {
        for j in [-10i64, -2, 0, 1, 2, 10, 11, 100] {
            models.push(vec![Const::Int(i.into()), Const::Int(j.into())]);
        }
    }
    agrees(&mut z, &Term::str_lt(&a, &b), &vars, &models);
    agrees(&mut z, &Term::str_prefix(&a, &b), &vars, &models);
    agrees(&mut z, &Term::eq(&a, &b), &vars, &models);
    agrees(&mut z, &Term::str_prefix(&s("1"), &a), &vars, &models);
    agrees(&mut z, &Term::str_lt(&s("10"), &a), &vars, &models);
    assert_eq!(Term::str_lt(&s("a"), &s("b")), Term::bool(true));
    assert_eq!(Term::str_lt(&s("ab"), &s("a")), Term::bool(false));
    assert_eq!(Term::str_prefix(&s(""), &a), Term::bool(true));
    // Booleans printed as T / NIL.
    let c = Term::var("c", Sort::Bool);
    let tn = Term::str_concat(&[Term::ite(&c, &s("T"), &s("NIL")), s("!")]);
    agrees(&mut z, &tn, &[("c", Sort::Bool)], &[vec![Const::Bool(true)], vec![Const::Bool(false)]]);
}

#[test]
fn string_constants_round_trip_through_z3() {
    let mut z = Z3Solver::new(&CancelToken::new());
    let v = Term::var("sv", Sort::Str);
    for text in ["plain", "new\nline", "back\\slash \\u{41}", "quote \" tab\t", "é ü ∀", "nul\0x", ""] {
        let q = Term::eq(&v, &s(text));
        let SatResult::Sat(m) = z.check(&PathCond::new(), &q, None) else { panic!("{text:?} unsat") };
        assert_eq!(m.get("sv"), Some(&Const::Str(Arc::from(text))), "{text:?}");
        // Length as Z3 counts it is the number of characters.
        let len = Term::eq(&Term::str_len(&v), &Term::int(text.chars().count()));
        let pc = PathCond::new().and(q);
        assert!(matches!(z.check(&pc, &Term::not(&len), None), SatResult::Unsat), "{text:?}");
    }
}

/// A string Z3 cannot represent (a character past U+2FFFF) and an operator over sorts Z3 has
/// no meaning for are never answered `Unsat` (a stand-in `false` would hide violations).
#[test]
fn untranslatable_terms_are_unknown_not_unsat() {
    let mut z = Z3Solver::new(&CancelToken::new());
    let x = Term::var("x", Sort::Str);
    let wide = Term::eq(&x, &s("\u{E0041}"));
    assert!(matches!(z.check(&PathCond::new(), &wide, None), SatResult::Unknown(_)));
    // The same solver still answers ordinary queries afterwards.
    assert!(matches!(z.check(&PathCond::new(), &Term::eq(&x, &s("a")), None), SatResult::Sat(_)));
    // A constraint on the path that cannot be translated poisons the query too.
    let pc = PathCond::new().and(wide);
    assert!(matches!(z.check(&pc, &Term::eq(&x, &s("a")), None), SatResult::Unknown(_)));
}
