//! Every combination of solver layers against plain Z3 on random path conditions over a few
//! bounded integer and Boolean variables: the same sat/unsat answer on every query, and every
//! model it returns satisfies the path condition and the query (checked by evaluation).

use seecer::cancel::CancelToken;
use seecer::solver::{stack, Layers, PathCond, SatResult, Solver, Z3Solver};
use seecer::term::{eval_bool, Model, Sort, Term};
use std::sync::Arc;

/// A small deterministic PRNG (xorshift), so failures replay.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

const INTS: usize = 6;

fn atom(r: &mut Rng, vars: &[Term], b: &Term) -> Term {
    let x = &vars[r.below(vars.len() as u64) as usize];
    let y = &vars[r.below(vars.len() as u64) as usize];
    let k = Term::int(r.below(6) as i64 - 1);
    match r.below(7) {
        0 => Term::eq(x, &k),
        1 => Term::lt(x, &k),
        2 => Term::le(&k, x),
        3 => Term::eq(x, y),
        4 => Term::lt(&Term::add(x, &k), y),
        5 => b.clone(),
        _ => Term::eq(&Term::add(x, y), &k),
    }
}

fn formula(r: &mut Rng, vars: &[Term], b: &Term, depth: u32) -> Term {
    if depth == 0 || r.below(3) == 0 {
        return atom(r, vars, b);
    }
    let a = formula(r, vars, b, depth - 1);
    let c = formula(r, vars, b, depth - 1);
    match r.below(3) {
        0 => Term::and(&a, &c),
        1 => Term::or(&a, &c),
        _ => Term::not(&Term::and(&a, &c)),
    }
}

fn holds(pc: &PathCond, q: &Term, m: &Model) -> bool {
    pc.iter().all(|c| eval_bool(c, m) == Some(true)) && eval_bool(q, m) == Some(true)
}

/// Every combination of the eight layers that decide what is asked of whom; the two that only
/// make a layer cheaper (`cex-fast`, `fd-setup`) vary with the bits (on in about half of the
/// combinations with their layer on, both on in `all`), and `all` without each is added.
fn combos() -> Vec<Layers> {
    let mut v = vec![
        Layers { cex_fast: false, ..Layers::all() },
        Layers { fd_setup: false, ..Layers::all() },
        Layers { lazy_z3: false, ..Layers::all() },
        Layers { intervals: false, ..Layers::all() },
    ];
    for bits in 0..256u32 {
        v.push(Layers {
            domain: bits & 1 != 0,
            independence: bits & 2 != 0,
            query_cache: bits & 4 != 0,
            cex_cache: bits & 8 != 0,
            cores: bits & 16 != 0,
            lia: bits & 32 != 0,
            decide: bits & 64 != 0,
            fd: bits & 128 != 0,
            cex_fast: bits.count_ones() % 2 == 0,
            fd_setup: bits % 3 != 1,
            lazy_z3: bits % 5 != 2,
            intervals: bits % 7 != 2,
        });
    }
    v
}

#[test]
fn every_layer_combination_agrees_with_z3() {
    let cancel = CancelToken::new();
    let vars: Vec<Term> = (0..INTS).map(|i| Term::var(&format!("v{i}"), Sort::Int)).collect();
    let b = Term::var("flag", Sort::Bool);
    let mut stacks: Vec<(Layers, Box<dyn Solver>)> =
        combos().into_iter().map(|l| (l, Box::new(stack(l, &cancel)) as Box<dyn Solver>)).collect();
    let mut oracle = Z3Solver::new(&cancel);
    let mut r = Rng(0x5eece7);
    let mut checked = 0;
    let (mut sats, mut unsats) = (0, 0);
    for _run in 0..60 {
        // Bounds first (as `sym-int` gives them), then random constraints that stay feasible.
        let mut pc = PathCond::new();
        let mut model = Arc::new(Model::default());
        let bounded = 1 + r.below(INTS as u64) as usize;
        for v in vars.iter().take(bounded) {
            for c in [Term::le(&Term::int(0), v), Term::le(v, &Term::int(3))] {
                if let SatResult::Sat(m) = oracle.check(&pc, &c, Some(&model)) {
                    pc = pc.and(c);
                    model = m;
                }
            }
        }
        for _step in 0..25 {
            let q = formula(&mut r, &vars, &b, 3);
            let want = oracle.check(&pc, &q, Some(&model));
            for (l, s) in stacks.iter_mut() {
                let got = s.check(&pc, &q, Some(&model));
                match (&want, &got) {
                    (SatResult::Sat(_), SatResult::Sat(m)) => {
                        assert!(holds(&pc, &q, m), "{l:?}: model does not satisfy pc ∧ {q}")
                    }
                    (SatResult::Unsat, SatResult::Unsat) => {}
                    _ => panic!("{l:?}: {q} under {:?}: Z3 {want:?}, layers {got:?}", pc.to_vec()),
                }
                checked += 1;
            }
            // Extend the path with the query when it is feasible, else with its negation.
            match want {
                SatResult::Sat(m) => {
                    sats += 1;
                    pc = pc.and(q);
                    model = m;
                }
                _ => {
                    unsats += 1;
                    let nq = Term::not(&q);
                    if let SatResult::Sat(m) = oracle.check(&pc, &nq, Some(&model)) {
                        pc = pc.and(nq);
                        model = m;
                    }
                }
            }
        }
    }
    assert!(sats > 100 && unsats > 100, "a mix of answers: {sats} sat, {unsats} unsat");
    assert!(checked > 40_000);
    // The layers did answer: with every layer on, most queries never reached Z3.
    let all = stacks.iter().find(|(l, _)| *l == Layers::all()).map(|(_, s)| s.stats()).unwrap();
    assert!(all.without_z3() > 0, "{all:?}");
}

#[test]
fn layer_lists_parse() {
    assert_eq!(Layers::parse("all").unwrap(), Layers::all());
    assert_eq!(Layers::parse("none").unwrap(), Layers::none());
    let l = Layers::parse("all,-cex-cache").unwrap();
    assert!(!l.cex_cache && l.domain && l.independence && l.query_cache && l.cores);
    assert_eq!(Layers::parse("domain").unwrap().describe(), "domain");
    assert!(Layers::parse("bogus").unwrap_err().contains("unknown solver layer `bogus`"));
}

/// The finite-domain path stays on for linear integer queries, gives the general solver's
/// answers, and leaves for good at the first term outside linear integer arithmetic (here a
/// real, then a product of two syms), still answering correctly.
#[test]
fn the_lia_path_falls_back_to_the_general_solver() {
    use seecer::term::Const;
    let cancel = CancelToken::new();
    let x = Term::var("x", Sort::Int);
    let y = Term::var("y", Sort::Int);
    let pc = PathCond::new().and(Term::le(&Term::int(0), &x)).and(Term::le(&x, &Term::int(3)));
    for outside in [
        Term::lt(&seecer::term::to_real(&x), &Term::real(num::BigRational::new(5.into(), 2.into()))),
        Term::eq(&Term::mul(&x, &y), &Term::int(6)),
    ] {
        let mut s = Z3Solver::with_options(&cancel, true, true);
        let mut oracle = Z3Solver::new(&cancel);
        let linear = Term::eq(&Term::add(&x, &y), &Term::int(5));
        for q in [linear.clone(), Term::lt(&Term::int(3), &x)] {
            let (a, b) = (s.check(&pc, &q, None), oracle.check(&pc, &q, None));
            assert_eq!(matches!(a, SatResult::Sat(_)), matches!(b, SatResult::Sat(_)), "{q}");
            if let SatResult::Sat(m) = a {
                assert!(holds(&pc, &q, &m));
            }
        }
        assert!(s.on_lia_path(), "linear queries keep the path");
        let q = Term::and(&outside, &linear);
        match (s.check(&pc, &q, None), oracle.check(&pc, &q, None)) {
            (SatResult::Sat(m), SatResult::Sat(_)) => {
                assert!(holds(&pc, &q, &m));
                assert!(matches!(m.values.get("x"), Some(Const::Int(_))));
            }
            (SatResult::Unsat, SatResult::Unsat) => {}
            (a, b) => panic!("{q}: lia path {a:?}, general {b:?}"),
        }
        assert!(!s.on_lia_path(), "{outside} is not linear integer arithmetic");
        // Afterwards the same solver still answers a linear query under the path condition.
        assert!(matches!(s.check(&pc, &Term::lt(&Term::int(3), &x), None), SatResult::Unsat));
    }
}
