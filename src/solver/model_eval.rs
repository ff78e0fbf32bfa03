//! A term's truth under a model, as [`eval_bool`] gives it, by compiled code where it can be:
//! the counterexample cache checks stored models on every constraint of a query, and the
//! general evaluator (a fresh memo table and a `Const` per node) cost about 48 000
//! instructions per constraint on the Wumpus World's percept disjunctions. Each term is
//! compiled once ([`TupleEval`], cached by id) over its variables, whose values are read from
//! the model; a term that does not compile, a value outside `i64` or a run that overflows or
//! divides by zero is answered by [`eval_bool`] itself, so the answer is always its.

use super::summary::{value_in, TupleEval};
use super::vars::{collect, VarSet};
use crate::term::{eval_bool, Model, Term};
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// Above this many compiled terms the cache starts over (it keeps the terms alive).
const MAX_CACHED: usize = 100_000;

/// A compiled term and its variables.
struct Entry {
    /// `None`: the term does not compile; ask the general evaluator.
    eval: Option<TupleEval>,
    vars: VarSet,
}

#[derive(Default)]
pub struct ModelEval {
    /// Term id → its entry; the term is kept inside the evaluator, so the id stays its own.
    cache: FxHashMap<u64, (Term, Arc<Entry>)>,
    vals: Vec<i64>,
    regs: Vec<i64>,
}

impl ModelEval {
    fn entry(&mut self, t: &Term) -> Arc<Entry> {
        if let Some((_, e)) = self.cache.get(&t.id()) {
            return e.clone();
        }
        let vars = collect(t);
        let eval = Some(TupleEval::new(t, &vars)).filter(TupleEval::is_compiled);
        let e = Arc::new(Entry { eval, vars });
        if self.cache.len() >= MAX_CACHED {
            self.cache.clear();
        }
        self.cache.insert(t.id(), (t.clone(), e.clone()));
        e
    }

    /// `eval_bool(t, m)`.
    pub fn eval(&mut self, t: &Term, m: &Model) -> Option<bool> {
        if t.as_bool().is_some() {
            return t.as_bool();
        }
        let e = self.entry(t);
        let Some(ev) = &e.eval else { return eval_bool(t, m) };
        self.vals.clear();
        for v in e.vars.iter() {
            match value_in(m, v) {
                Some(x) => self.vals.push(x),
                None => return eval_bool(t, m),
            }
        }
        ev.eval_with(&self.vals, &mut self.regs, m)
    }
}

#[cfg(test)]
mod tests {
    use super::ModelEval;
    use crate::term::{eval_bool, Const, Model, Sort, Term};
    use crate::test_rng::Rng;
    use num::BigInt;

    /// Random terms over two integers and a Boolean, with divisions that may divide by zero
    /// and constants that overflow `i64` when multiplied, against the general evaluator on
    /// random models (some with values outside `i64`, some missing a variable).
    #[test]
    fn agrees_with_the_general_evaluator() {
        let mut r = Rng(0xfd1c);
        let x = Term::var("x", Sort::Int);
        let y = Term::var("y", Sort::Int);
        let b = Term::var("b", Sort::Bool);
        let mut me = ModelEval::default();
        let mut checked = 0;
        for _ in 0..400 {
            let int = |r: &mut Rng, d: u32| random_int(r, &x, &y, d);
            let (a, c) = (int(&mut r, 3), int(&mut r, 3));
            let atom = match r.below(3) {
                0 => Term::le(&a, &c),
                1 => Term::eq(&a, &c),
                _ => Term::lt(&a, &c),
            };
            let t = match r.below(4) {
                0 => Term::or(&atom, &b),
                1 => Term::not(&Term::and(&atom, &Term::not(&b))),
                2 => Term::ite(&b, &atom, &Term::not(&atom)),
                _ => atom,
            };
            for _ in 0..8 {
                let mut m = Model::default();
                for (name, sort) in [("x", Sort::Int), ("y", Sort::Int), ("b", Sort::Bool)] {
                    let c = match (sort, r.below(6)) {
                        (_, 0) => continue,
                        (Sort::Bool, k) => Const::Bool(k % 2 == 0),
                        (_, 1) => Const::Int(BigInt::from(i64::MAX) * 4),
                        (_, k) => Const::Int(BigInt::from(k as i64 - 3)),
                    };
                    m.values.insert(name.into(), c);
                }
                assert_eq!(me.eval(&t, &m), eval_bool(&t, &m), "{t} under {m:?}");
                checked += 1;
            }
        }
        assert_eq!(checked, 3200);
    }

    fn random_int(r: &mut Rng, x: &Term, y: &Term, depth: u32) -> Term {
        if depth == 0 || r.below(3) == 0 {
            return match r.below(4) {
                0 => x.clone(),
                1 => y.clone(),
                2 => Term::int(i64::MAX / 2),
                _ => Term::int(r.below(7) as i64 - 3),
            };
        }
        let a = random_int(r, x, y, depth - 1);
        let c = random_int(r, x, y, depth - 1);
        match r.below(4) {
            0 => Term::add(&a, &c),
            1 => Term::mul(&a, &c),
            2 => Term::div(&a, &c),
            _ => Term::sub(&a, &c),
        }
    }
}
