//! The finite-domain search against independent oracles: random path conditions over pairs of
//! bounded coordinates (the Wumpus World's shapes: a pit not at the entrance, pits in
//! different rooms, "a pit next to this room" disjunctions and their negations) plus random
//! arithmetic, a Boolean and divisions that may divide by zero. Each query is answered by the
//! layer alone (its inner solver refuses), by plain Z3 and, where the space is small, by
//! brute-force enumeration with the general evaluator: a `Sat` model must satisfy the path
//! condition and the query, an `Unsat` must be Z3's and brute force's answer.

use super::{Fd, PathCond, SatResult, Solver, SolverStats, Z3Solver};
use crate::cancel::CancelToken;
use crate::term::{eval_bool, Const, Model, Sort, Term};
use num::BigInt;
use std::sync::Arc;

use crate::test_rng::Rng;

/// An inner solver that answers nothing: every answer of `Fd` over it is the layer's own.
struct Refuse;

impl Solver for Refuse {
    fn check(&mut self, _: &PathCond, _: &Term, _: Option<&Arc<Model>>) -> SatResult {
        SatResult::Unknown("refused".into())
    }
    fn stats(&self) -> SolverStats {
        SolverStats::default()
    }
}

fn holds(pc: &PathCond, q: &Term, m: &Model) -> bool {
    pc.iter().all(|c| eval_bool(c, m) == Some(true)) && eval_bool(q, m) == Some(true)
}

fn k(i: i64) -> Term {
    Term::int(i)
}

/// "A pit (one of `pits`) is next to room (a, b)".
fn adjacent(pits: &[(Term, Term)], a: i64, b: i64) -> Term {
    let mut d = Term::bool(false);
    for (x, y) in pits {
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let at = Term::and(&Term::eq(x, &k(a + dx)), &Term::eq(y, &k(b + dy)));
            d = Term::or(&d, &at);
        }
    }
    d
}

/// One random constraint of the shapes above.
fn constraint(r: &mut Rng, pits: &[(Term, Term)], flag: &Term, n: i64) -> Term {
    let (x, y) = r.pick(pits).clone();
    let (u, v) = r.pick(pits).clone();
    let c = k(r.below(n as u64) as i64);
    match r.below(12) {
        0 | 1 => adjacent(pits, r.below(n as u64) as i64, r.below(n as u64) as i64),
        2 | 3 => Term::not(&adjacent(pits, r.below(n as u64) as i64, r.below(n as u64) as i64)),
        4 => Term::not(&Term::and(&Term::eq(&x, &u), &Term::eq(&y, &v))),
        5 => Term::lt(&Term::add(&x, &Term::mul(&k(2), &v)), &k(r.below(2 * n as u64) as i64)),
        6 => Term::eq(&Term::floor_mod(&Term::add(&x, &v), &k(2)), &k(r.below(2) as i64)),
        7 => Term::le(&Term::sub(&x, &u), &c),
        8 => Term::or(flag, &Term::eq(&y, &c)),
        9 => Term::eq(&Term::floor_div(&x, &Term::add(&v, &k(1))), &k(r.below(2) as i64)),
        // May divide by zero: the layer must then leave the answer to Z3 (or find a witness
        // whose evaluation never divides by zero).
        10 => Term::eq(&Term::floor_div(&u, &y), &k(1)),
        _ => Term::ite(flag, &Term::lt(&x, &y), &Term::eq(&Term::mul(&u, &v), &c)),
    }
}

/// Every assignment of the variables in `[0, n)` (Booleans 0/1): is one a model?
fn brute(pc: &PathCond, q: &Term, vars: &[Term], n: i64) -> bool {
    let mut t = vec![0i64; vars.len()];
    loop {
        let mut m = Model::default();
        for (v, &x) in vars.iter().zip(&t) {
            let c = if v.sort() == Sort::Bool { Const::Bool(x != 0) } else { Const::Int(BigInt::from(x)) };
            if let crate::term::Kind::Var(name) = v.kind() {
                m.values.insert(name.clone(), c);
            }
        }
        if holds(pc, q, &m) {
            return true;
        }
        let mut i = 0;
        loop {
            if i == t.len() {
                return false;
            }
            t[i] += 1;
            let w = if vars[i].sort() == Sort::Bool { 2 } else { n };
            if t[i] < w {
                break;
            }
            t[i] = 0;
            i += 1;
        }
    }
}

/// Runs `runs` random paths with `npits` pits in an `n`×`n` world (brute force when the space
/// is at most `brute_max`); returns (layer answers, queries).
fn random_paths(seed: u64, runs: usize, npits: usize, n: i64, brute_max: u64) -> (u64, u64) {
    let cancel = CancelToken::new();
    let mut oracle = Z3Solver::new(&cancel);
    let mut fd = Fd::new(Refuse, true);
    // The same layer evaluating the path's bounds on every tuple: the same answers.
    let mut fd_all = Fd::new(Refuse, false);
    let mut r = Rng(seed);
    let (mut answered, mut total) = (0, 0);
    for run in 0..runs {
        let pits: Vec<(Term, Term)> = (0..npits)
            .map(|i| {
                (Term::var(&format!("fd{run}-p{i}-x"), Sort::Int), Term::var(&format!("fd{run}-p{i}-y"), Sort::Int))
            })
            .collect();
        let flag = Term::var(&format!("fd{run}-flag"), Sort::Bool);
        let mut vars: Vec<Term> = pits.iter().flat_map(|(x, y)| [x.clone(), y.clone()]).collect();
        vars.push(flag.clone());
        let mut pc = PathCond::new();
        for v in &vars[..vars.len() - 1] {
            pc = pc.and(Term::le(&k(0), v)).and(Term::le(v, &k(n - 1)));
        }
        for (x, y) in &pits {
            pc = pc.and(Term::not(&Term::and(&Term::eq(x, &k(0)), &Term::eq(y, &k(0)))));
        }
        let mut model = match oracle.check(&pc, &Term::bool(true), None) {
            SatResult::Sat(m) => m,
            other => panic!("the bounds are satisfiable: {other:?}"),
        };
        let space = (n as u64).saturating_pow(2 * npits as u32) * 2;
        let mut zero_div = false;
        for _ in 0..12 {
            let q = constraint(&mut r, &pits, &flag, n);
            let want = oracle.check(&pc, &q, Some(&model));
            let got = fd.check(&pc, &q, Some(&model));
            let core = fd.take_core();
            match (&got, fd_all.check(&pc, &q, Some(&model))) {
                (SatResult::Sat(a), SatResult::Sat(b)) => assert_eq!(a, &b, "{q}: another model with fd-setup"),
                (SatResult::Unsat, SatResult::Unsat) => assert_eq!(core, fd_all.take_core(), "{q}: another core"),
                (SatResult::Unknown(_), SatResult::Unknown(_)) => {}
                (a, b) => panic!("{q}: fd-setup on {a:?}, off {b:?}"),
            }
            total += 1;
            let truth = (space <= brute_max).then(|| brute(&pc, &q, &vars, n));
            match (&got, &want) {
                (SatResult::Sat(m), SatResult::Sat(_)) => {
                    assert!(holds(&pc, &q, m), "model of {q} fails under {:?}", pc.to_vec());
                    answered += 1;
                }
                (SatResult::Unsat, SatResult::Unsat) => {
                    assert_ne!(truth, Some(true), "brute force finds a model of {q}");
                    answered += 1;
                }
                (SatResult::Unknown(_), _) => {}
                _ => panic!("{q} under {:?}: Z3 {want:?}, fd {got:?}", pc.to_vec()),
            }
            // The oracles agree with each other where division by zero is out of the way (Z3
            // gives `x div 0` some value; the general evaluator, none).
            let by_var = |t: &Term| format!("{t}").contains("(floor ") && !format!("{t}").contains("(+ ");
            zero_div |= by_var(&q);
            if let (Some(t), SatResult::Sat(_) | SatResult::Unsat, false) = (truth, &want, zero_div) {
                assert_eq!(t, matches!(want, SatResult::Sat(_)), "brute force and Z3 on {q}");
            }
            // Extend the path with the query or its negation, whichever is feasible.
            let next = if matches!(want, SatResult::Sat(_)) { q } else { Term::not(&q) };
            if let SatResult::Sat(m) = oracle.check(&pc, &next, Some(&model)) {
                pc = pc.and(next);
                model = m;
            }
        }
    }
    (answered, total)
}

#[test]
fn small_worlds_agree_with_z3_and_brute_force() {
    // Divisions by zero (undefined: passed on) and budgets keep it below every query.
    let (answered, total) = random_paths(0x0fd5_01e7, 40, 2, 3, 1 << 16);
    assert!(answered * 10 >= total * 7, "the layer answered only {answered} of {total}");
    let (answered, total) = random_paths(0x0fd5_01e8, 25, 3, 3, 1 << 16);
    assert!(answered * 10 >= total * 7, "the layer answered only {answered} of {total}");
}

/// Five pits in a 5×5 world (fourteen variables with the Wumpus's: too many to enumerate),
/// against Z3 alone.
#[test]
fn wumpus_sized_queries_agree_with_z3() {
    let (answered, total) = random_paths(0x0fd5_01e9, 20, 5, 5, 0);
    assert!(answered * 10 >= total * 8, "the layer answered only {answered} of {total}");
}

/// Ten pigeons in nine holes: unsatisfiable, but past any reasonable budget for plain
/// backtracking, so the layer must pass it on rather than answer.
#[test]
fn a_search_over_budget_goes_to_the_inner_solver() {
    let vs: Vec<Term> = (0..10).map(|i| Term::var(&format!("fd-pigeon{i}"), Sort::Int)).collect();
    let mut pc = PathCond::new();
    for v in &vs {
        pc = pc.and(Term::le(&k(0), v)).and(Term::le(v, &k(8)));
    }
    let mut q = Term::bool(true);
    for i in 0..vs.len() {
        for j in i + 1..vs.len() {
            q = Term::and(&q, &Term::not(&Term::eq(&vs[i], &vs[j])));
        }
    }
    let mut fd = Fd::new(Refuse, true);
    assert!(matches!(fd.check(&pc, &q, None), SatResult::Unknown(_)));
    assert_eq!(fd.stats().fd_passed, 1);
    // Nine pigeons fit: the layer finds the witness itself.
    let q9 = (0..9)
        .flat_map(|i| (i + 1..9).map(move |j| (i, j)))
        .fold(Term::bool(true), |q, (i, j)| Term::and(&q, &Term::not(&Term::eq(&vs[i], &vs[j]))));
    match fd.check(&pc, &q9, None) {
        SatResult::Sat(m) => assert!(holds(&pc, &q9, &m)),
        other => panic!("nine pigeons in nine holes: {other:?}"),
    }
}

/// Outside its scope (an unbounded variable, a real) the layer passes the query on.
#[test]
fn unbounded_or_real_variables_go_to_the_inner_solver() {
    let x = Term::var("fd-free", Sort::Int);
    let y = Term::var("fd-bounded", Sort::Int);
    let pc = PathCond::new().and(Term::le(&k(0), &y)).and(Term::le(&y, &k(3)));
    let mut fd = Fd::new(Refuse, true);
    assert!(matches!(fd.check(&pc, &Term::lt(&x, &y), None), SatResult::Unknown(_)));
    let r = Term::var("fd-real", Sort::Real);
    let q = Term::lt(&crate::term::to_real(&y), &r);
    assert!(matches!(fd.check(&pc, &q, None), SatResult::Unknown(_)));
    assert!(matches!(fd.check(&pc, &Term::lt(&k(3), &y), None), SatResult::Unsat));
}

/// The set-up counts against the budget: a block of 1 024 tuples filtered by a hundred
/// conjuncts (not bounds, so evaluated on each tuple) is over it before the search starts, and
/// the query goes to the inner solver instead of costing what the input makes it cost.
#[test]
fn the_set_up_counts_against_the_budget() {
    let x = Term::var("fd-wide-x", Sort::Int);
    let y = Term::var("fd-wide-y", Sort::Int);
    let mut pc = PathCond::new();
    for v in [&x, &y] {
        pc = pc.and(Term::le(&k(0), v)).and(Term::le(v, &k(31)));
    }
    for i in 0..100 {
        pc = pc.and(Term::not(&Term::eq(&Term::add(&x, &y), &k(100 + i))));
    }
    let q = Term::not(&Term::eq(&x, &y));
    let mut fd = Fd::new(Refuse, true);
    assert!(matches!(fd.check(&pc, &q, None), SatResult::Unknown(_)));
    assert_eq!(fd.stats().fd_passed, 1);
    // A few such conjuncts fit the budget, and the layer answers.
    let mut small = PathCond::new();
    for v in [&x, &y] {
        small = small.and(Term::le(&k(0), v)).and(Term::le(v, &k(31)));
    }
    for i in 0..5 {
        small = small.and(Term::not(&Term::eq(&Term::add(&x, &y), &k(100 + i))));
    }
    match fd.check(&small, &q, None) {
        SatResult::Sat(m) => assert!(holds(&small, &q, &m)),
        other => panic!("a small block: {other:?}"),
    }
}
