//! The summary and the domain layer on it, against independent oracles: random path
//! conditions over one to four bounded Int variables and a Boolean (every comparison form,
//! the constant on either side, negations, disjunctions, sums, constants outside `i64`, and in
//! some runs a variable without bounds), each query's answer compared with brute-force
//! enumeration of every assignment and with plain Z3; every model checked by evaluation; the
//! summary's intervals and relations checked to keep every solution.

use super::summary::{RelKey, Summary};
use super::{Domain, PathCond, SatResult, Solver, Z3Solver};
use crate::cancel::CancelToken;
use crate::term::{eval_bool, Const, Model, Sort, Term};
use num::BigInt;
use std::sync::Arc;

use crate::test_rng::Rng;

/// The box brute force enumerates: every Int variable's base bounds lie inside it.
pub(super) const LO: i64 = -1;
pub(super) const HI: i64 = 4;

pub(super) fn constant(r: &mut Rng) -> Term {
    match r.below(8) {
        0 => Term::int(BigInt::from(1) << 70usize),
        1 => Term::int(-(BigInt::from(1) << 70usize)),
        _ => Term::int(r.below(8) as i64 - 2),
    }
}

/// An atom: every comparison form with the constant on either side, or between variables.
pub(super) fn atom(r: &mut Rng, ints: &[Term], b: &Term) -> Term {
    let x = r.pick(ints).clone();
    let y = r.pick(ints).clone();
    let k = constant(r);
    let a = match r.below(14) {
        0 => Term::lt(&x, &k),
        1 => Term::lt(&k, &x),
        2 => Term::le(&x, &k),
        3 => Term::le(&k, &x),
        4 => Term::eq(&x, &k),
        5 => Term::eq(&k, &x),
        6 => Term::lt(&x, &y),
        7 => Term::eq(&x, &y),
        8 => Term::eq(&Term::add(&x, &y), &k),
        9 => Term::le(&Term::sub(&x, &y), &k),
        10 => b.clone(),
        11 => Term::eq(b, &Term::lt(&x, &k)),
        12 => Term::eq(&Term::floor_mod(&x, &Term::int(3)), &Term::int(1)),
        _ => Term::and(&Term::eq(&x, &k), &Term::eq(&y, &constant(r))),
    };
    if r.below(3) == 0 {
        Term::not(&a)
    } else {
        a
    }
}

pub(super) fn formula(r: &mut Rng, ints: &[Term], b: &Term, depth: u32) -> Term {
    if depth == 0 || r.below(2) == 0 {
        return atom(r, ints, b);
    }
    let a = formula(r, ints, b, depth - 1);
    let c = formula(r, ints, b, depth - 1);
    match r.below(3) {
        0 => Term::and(&a, &c),
        1 => Term::or(&a, &c),
        _ => Term::not(&Term::or(&a, &c)),
    }
}

pub(super) fn holds(pc: &PathCond, q: &Term, m: &Model) -> bool {
    pc.iter().all(|c| eval_bool(c, m) == Some(true)) && eval_bool(q, m) == Some(true)
}

pub(super) fn model(vars: &[Term], vals: &[i64]) -> Model {
    let mut m = Model::default();
    for (v, &x) in vars.iter().zip(vals) {
        let name = match v.kind() {
            crate::term::Kind::Var(n) => n.clone(),
            _ => unreachable!(),
        };
        let c = if v.sort() == Sort::Bool { Const::Bool(x != 0) } else { Const::Int(BigInt::from(x)) };
        m.values.insert(name, c);
    }
    m
}

/// Every assignment of `vars` (Ints in the box, the Boolean 0/1) satisfying `pc ∧ q`.
pub(super) fn solutions(vars: &[Term], pc: &PathCond, q: &Term) -> Vec<Vec<i64>> {
    let mut out = Vec::new();
    let mut t: Vec<i64> = vars.iter().map(|v| if v.sort() == Sort::Bool { 0 } else { LO }).collect();
    loop {
        if holds(pc, q, &model(vars, &t)) {
            out.push(t.clone());
        }
        let mut k = 0;
        loop {
            if k == t.len() {
                return out;
            }
            let hi = if vars[k].sort() == Sort::Bool { 1 } else { HI };
            if t[k] < hi {
                t[k] += 1;
                break;
            }
            t[k] = if vars[k].sort() == Sort::Bool { 0 } else { LO };
            k += 1;
        }
    }
}

/// The summary keeps every solution: each lies in every variable's interval and in every
/// relation over some of the variables.
fn summary_keeps(s: &Summary, vars: &[Term], sols: &[Vec<i64>]) {
    for sol in sols {
        for (i, v) in vars.iter().enumerate() {
            if let Some((l, h)) = s.interval(v) {
                assert!(l <= sol[i] && sol[i] <= h, "{v} = {} outside [{l}, {h}]", sol[i]);
            }
        }
        for mask in 1u32..(1 << vars.len()) {
            let pos: Vec<usize> = (0..vars.len()).filter(|i| mask >> i & 1 == 1).collect();
            let mut sub: Vec<&Term> = pos.iter().map(|&i| &vars[i]).collect();
            sub.sort_by_key(|v| v.id());
            let Some(r) = RelKey::of(sub.iter().copied()).and_then(|k| s.rel(&k)) else { continue };
            let vals: Vec<i64> = r.vars.iter().map(|w| sol[vars.iter().position(|v| v == w).unwrap()]).collect();
            assert_ne!(r.allows(&vals), Some(false), "a relation over {:?} drops the solution {sol:?}", r.vars);
        }
    }
}

/// The constraints connected to `vs`, by the fixpoint over the whole condition (the
/// independence layer's old walk).
fn connected(pc: &PathCond, vs: &[Term]) -> usize {
    let cs: Vec<(Term, Vec<u64>)> =
        pc.iter().map(|c| (c.clone(), super::vars::collect(c).iter().map(Term::id).collect())).collect();
    let mut rel: Vec<u64> = vs.iter().map(Term::id).collect();
    let mut inc = vec![false; cs.len()];
    loop {
        let mut changed = false;
        for (i, (_, v)) in cs.iter().enumerate() {
            if !inc[i] && v.iter().any(|x| rel.contains(x)) {
                inc[i] = true;
                changed = true;
                rel.extend(v.iter().copied());
            }
        }
        if !changed {
            return inc.iter().filter(|b| **b).count();
        }
    }
}

#[test]
fn domain_answers_agree_with_enumeration_and_z3() {
    let cancel = CancelToken::new();
    let all_ints: Vec<Term> = (0..4).map(|i| Term::var(&format!("st-x{i}"), Sort::Int)).collect();
    let free = Term::var("st-free", Sort::Int);
    let b = Term::var("st-b", Sort::Bool);
    let mut domain = Domain::new(Z3Solver::new(&cancel));
    let mut z3 = Z3Solver::new(&cancel);
    let mut r = Rng(0xd0_3a1e);
    let (mut sat, mut unsat, mut queries) = (0u64, 0u64, 0u64);
    for run in 0..120 {
        let n = 1 + run % 4;
        let ints: Vec<Term> = all_ints[..n].to_vec();
        let with_free = run % 5 == 4;
        let mut vars = ints.clone();
        vars.push(b.clone());
        let mut atom_ints = ints.clone();
        if with_free {
            atom_ints.push(free.clone());
        }
        // Bounds inside the box, in every form a bound can take.
        let mut pc = PathCond::new();
        for x in &ints {
            let lo = LO + r.below(2) as i64;
            let hi = HI - r.below(2) as i64;
            let (l, h) = (Term::int(lo), Term::int(hi));
            let bounds = match r.below(4) {
                0 => vec![Term::le(&l, x), Term::le(x, &h)],
                1 => vec![Term::not(&Term::lt(x, &l)), Term::lt(x, &Term::int(hi + 1))],
                2 => vec![Term::and(&Term::lt(&Term::int(lo - 1), x), &Term::not(&Term::lt(&h, x)))],
                _ => vec![Term::le(x, &h), Term::not(&Term::le(x, &Term::int(lo - 1)))],
            };
            for c in bounds {
                pc = pc.and(c);
            }
        }
        let mut hint = Arc::new(model(
            &vars,
            &vars.iter().map(|v| if v.sort() == Sort::Bool { 0 } else { 1 }).collect::<Vec<_>>(),
        ));
        for _ in 0..12 {
            let q = formula(&mut r, &atom_ints, &b, 2);
            queries += 1;
            let qv = super::vars::collect(&q);
            assert_eq!(pc.summary().component_size(qv.iter()), connected(&pc, &qv), "components of {q}");
            let got = domain.check(&pc, &q, Some(&hint));
            let want = z3.check(&pc, &q, Some(&hint));
            match (&got, &want) {
                (SatResult::Sat(m), SatResult::Sat(_)) => assert!(holds(&pc, &q, m), "model for {q}"),
                (SatResult::Unsat, SatResult::Unsat) => {}
                _ => panic!("{q} under {:?}: domain {got:?}, Z3 {want:?}", pc.to_vec()),
            }
            if !with_free {
                let sols = solutions(&vars, &pc, &q);
                assert_eq!(sols.is_empty(), matches!(got, SatResult::Unsat), "{q} under {:?}", pc.to_vec());
                summary_keeps(&pc.summary(), &vars, &solutions(&vars, &pc, &Term::bool(true)));
            }
            // Go on under the query or its negation, whichever is feasible (with a model).
            let next = if matches!(want, SatResult::Sat(_)) { q } else { Term::not(&q) };
            match z3.check(&pc, &next, Some(&hint)) {
                SatResult::Sat(m) => {
                    pc = pc.and(next);
                    hint = m;
                }
                _ => break,
            }
        }
    }
    let st = domain.stats();
    sat += st.domain_sat;
    unsat += st.domain_unsat;
    // The layer answered a good share itself, both ways (the test would notice it never does).
    eprintln!("domain sat {sat}, unsat {unsat} of {queries}");
    assert!(sat * 5 > queries && unsat * 10 > queries, "domain sat {sat}, unsat {unsat} of {queries}");
}

/// A path condition of 100 000 constraints is summarised without recursion, its summary is
/// made once per node, and the whole thing drops without recursion.
#[test]
fn long_path_conditions_summarise_and_drop_iteratively() {
    let x = Term::var("st-long", Sort::Int);
    let mut pc = PathCond::new().and(Term::le(&Term::int(0), &x)).and(Term::le(&x, &Term::int(1_000_000)));
    for i in 0..100_000 {
        pc = pc.and(Term::not(&Term::eq(&x, &Term::int(i))));
    }
    let s = pc.summary();
    assert_eq!(s.interval(&x), Some((0, 1_000_000)));
    assert_eq!(s.var(x.id()).map(|i| i.cons.iter().count()), Some(100_002));
    assert!(Arc::ptr_eq(&s, &pc.summary()));
    drop(s);
    drop(pc);
}
