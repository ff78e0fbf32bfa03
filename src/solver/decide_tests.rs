//! The decide layer against independent oracles: random path conditions over one to four
//! bounded Int variables and a Boolean (the summary tests' generator), each query asked on
//! the path and on sibling paths that differ only in a constraint on another variable (so
//! that the memo is reused), and earlier queries asked again after the path grew (so that a
//! stale memo entry would show). Every answer is compared with brute-force enumeration of
//! every assignment and with plain Z3, every model checked by evaluation, and the domain layer
//! below it must never find an answer the decide layer missed.

use super::summary_tests::{formula, holds, model, solutions, HI, LO};
use super::{Decide, Domain, PathCond, SatResult, Solver, Z3Solver};
use crate::cancel::CancelToken;
use crate::term::{Sort, Term};
use crate::test_rng::Rng;
use std::sync::Arc;

#[test]
fn decide_answers_agree_with_enumeration_z3_and_the_domain_layer() {
    let cancel = CancelToken::new();
    let all_ints: Vec<Term> = (0..4).map(|i| Term::var(&format!("dt-x{i}"), Sort::Int)).collect();
    let other = Term::var("dt-other", Sort::Int);
    let free = Term::var("dt-free", Sort::Int);
    let b = Term::var("dt-b", Sort::Bool);
    let mut decide = Decide::new(Domain::new(Z3Solver::new(&cancel)));
    let mut z3 = Z3Solver::new(&cancel);
    let mut r = Rng(0xdec1de);
    let mut queries = 0u64;
    for run in 0..100 {
        let n = 1 + run % 4;
        let ints: Vec<Term> = all_ints[..n].to_vec();
        let with_free = run % 5 == 4;
        // Brute force enumerates the query's variables, the Boolean and the sibling variable.
        let mut vars = ints.clone();
        vars.push(b.clone());
        vars.push(other.clone());
        let mut atom_ints = ints.clone();
        if with_free {
            atom_ints.push(free.clone());
        }
        let mut pc = PathCond::new();
        for x in ints.iter().chain([&other]) {
            pc = pc.and(Term::le(&Term::int(LO + r.below(2) as i64), x));
            pc = pc.and(Term::le(x, &Term::int(HI - r.below(2) as i64)));
        }
        let start: Vec<i64> = vars.iter().map(|v| if v.sort() == Sort::Bool { 0 } else { 1 }).collect();
        let mut hint = Arc::new(model(&vars, &start));
        let mut asked: Vec<Term> = Vec::new();
        for _ in 0..14 {
            let fresh = formula(&mut r, &atom_ints, &b, 2);
            // Now and then an earlier query again, on a path that has grown since.
            let q = match asked.len() {
                0 => fresh,
                k if r.below(3) == 0 => asked[r.below(k as u64) as usize].clone(),
                _ => fresh,
            };
            asked.push(q.clone());
            // The path, and two siblings that differ only in the value of `other`.
            let mut pcs = vec![(pc.clone(), hint.clone())];
            for _ in 0..2 {
                let k = Term::int(r.below(6) as i64 - 1);
                let c = if r.below(2) == 0 { Term::eq(&other, &k) } else { Term::not(&Term::eq(&other, &k)) };
                if let SatResult::Sat(m) = z3.check(&pc, &c, Some(&hint)) {
                    pcs.push((pc.and(c), m));
                }
            }
            for (p, h) in &pcs {
                queries += 1;
                let got = decide.check(p, &q, Some(h));
                let want = z3.check(p, &q, Some(h));
                match (&got, &want) {
                    (SatResult::Sat(m), SatResult::Sat(_)) => assert!(holds(p, &q, m), "model for {q}"),
                    (SatResult::Unsat, SatResult::Unsat) => {}
                    _ => panic!("{q} under {:?}: decide {got:?}, Z3 {want:?}", p.to_vec()),
                }
                // (Four variables, the Boolean and the sibling's: too many assignments to enumerate
                // on every query; Z3 still checks those.)
                if !with_free && n < 4 {
                    let sols = solutions(&vars, p, &q);
                    assert_eq!(sols.is_empty(), matches!(got, SatResult::Unsat), "{q} under {:?}", p.to_vec());
                }
            }
            // Go on under the query or its negation, whichever is feasible (with a model).
            let next = if matches!(z3.check(&pc, &q, Some(&hint)), SatResult::Sat(_)) { q } else { Term::not(&q) };
            match z3.check(&pc, &next, Some(&hint)) {
                SatResult::Sat(m) => {
                    pc = pc.and(next);
                    hint = m;
                }
                _ => break,
            }
        }
    }
    let st = decide.stats();
    eprintln!(
        "decide sat {}, unsat {}, memo hits {}, domain {} / {}, of {queries}",
        st.decide_sat, st.decide_unsat, st.decide_memo_hits, st.domain_sat, st.domain_unsat
    );
    // It answered a good share both ways, reused scans, and left the domain layer nothing.
    assert!(st.decide_sat * 5 > queries && st.decide_unsat * 10 > queries, "{st:?} of {queries}");
    assert!(st.decide_memo_hits * 5 > queries, "{st:?} of {queries}");
    assert_eq!((st.domain_sat, st.domain_unsat), (0, 0), "{st:?}");
}
