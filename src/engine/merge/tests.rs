//! Unit tests of the merge of two states and of the waiting area's counting.

use super::states::{merge, split, Declined};
use super::*;
use crate::engine::value::Value;
use crate::ipvl::Name;
use crate::solver::PathCond;
use crate::term::{eval_bool, Model, Sort, Term};

fn plan() -> MergePlan {
    // `y` feeds a branch; `z` is a built-in's argument; `w` is used by neither.
    let src = "sym x int;\nc := y < 3;\nif c goto l;\nl:\nq := list(z);\nw := 1;\n";
    MergePlan::new(&crate::ipvl::parse("t.ipvl", src).unwrap())
}

fn name(p: &crate::ipvl::Program, s: &str) -> Name {
    Name(p.names.iter().position(|n| &**n == s).unwrap() as u32)
}

/// Two halves of a fork on `x < 0` from a common state.
fn halves() -> (State, State, Term) {
    let x = Term::var("x", Sort::Int);
    let c = Term::lt(&x, &Term::int(0));
    let mut base = State::initial();
    base.pc = PathCond::new().and(Term::lt(&Term::int(-10), &x));
    let mut a = base.clone();
    let mut b = base;
    a.pc = a.pc.and(c.clone());
    b.pc = b.pc.and(Term::not(&c));
    (a, b, c)
}

#[test]
fn split_finds_the_common_prefix() {
    let (a, b, c) = halves();
    let (prefix, ra, rb) = split(&a.pc, &b.pc);
    assert_eq!(prefix.len(), 1);
    assert_eq!(ra, vec![c.clone()]);
    assert_eq!(rb, vec![Term::not(&c)]);
    let longer = a.pc.and(Term::lt(&Term::var("x", Sort::Int), &Term::int(-3)));
    let (prefix, ra, rb) = split(&longer, &b.pc);
    assert_eq!((prefix.len(), ra.len(), rb.len()), (1, 2, 1));
}

#[test]
fn equal_states_merge_with_the_disjunction_in_every_mode() {
    let p = plan();
    for mode in [MergeMode::Always, MergeMode::Auto] {
        let (a, b, _) = halves();
        let m = merge(&a, &b, mode, &p).unwrap();
        // `c ∨ ¬c` folds away: the merged condition is the common prefix.
        assert_eq!(m.pc.len(), 1);
    }
    let (a, b, _) = halves();
    assert_eq!(merge(&a, &b, MergeMode::Off, &p).err(), Some(Declined::Position));
}

#[test]
fn differing_scalars_become_ite_and_each_model_sees_its_side() {
    let src = "sym x int;\nc := y < 3;\nif c goto l;\nl:\nq := list(z);\nw := 1;\n";
    let prog = crate::ipvl::parse("t.ipvl", src).unwrap();
    let p = MergePlan::new(&prog);
    let (y, z, w) = (name(&prog, "y"), name(&prog, "z"), name(&prog, "w"));
    let (mut a, mut b, _) = halves();
    a.globals.set(w, Value::Scalar(Term::int(1)));
    b.globals.set(w, Value::Scalar(Term::int(2)));
    let m = merge(&a, &b, MergeMode::Auto, &p).unwrap();
    let v = m.globals.get(w).and_then(|v| v.scalar().cloned()).unwrap();
    for (x, want) in [(-5, 1), (4, 2)] {
        let mut model = Model::default();
        model.values.insert("x".into(), crate::term::Const::Int(x.into()));
        assert_eq!(eval_bool(&Term::eq(&v, &Term::int(want)), &model), Some(true));
        assert_eq!(eval_bool(&m.pc.conjunction(), &model), Some(true));
    }
    // A variable feeding a branch: `auto` declines, `always` merges.
    a.globals.set(y, Value::Scalar(Term::int(1)));
    b.globals.set(y, Value::Scalar(Term::int(2)));
    assert_eq!(merge(&a, &b, MergeMode::Auto, &p).err(), Some(Declined::Feeds));
    assert!(merge(&a, &b, MergeMode::Always, &p).is_ok());
    // A built-in's argument never becomes an `ite`.
    let (mut a, mut b, _) = halves();
    a.globals.set(z, Value::Scalar(Term::int(1)));
    b.globals.set(z, Value::Scalar(Term::int(2)));
    assert_eq!(merge(&a, &b, MergeMode::Always, &p).err(), Some(Declined::Value));
}

/// review7 2: two states differing only in their path condition while holding one equal
/// character merge (in every mode but `off`); two different characters become a character of
/// an `ite` of codes, also when the variable is the argument of a character built-in.
#[test]
fn characters_merge_equal_and_differing() {
    let src = "sym x int;\nc := y < 3;\nif c goto l;\nl:\nk := char_code(z);\nq := char_cmp(\"char=\", z, w);\n";
    let prog = crate::ipvl::parse("t.ipvl", src).unwrap();
    let p = MergePlan::new(&prog);
    let (y, z) = (name(&prog, "y"), name(&prog, "z"));
    for mode in [MergeMode::Always, MergeMode::Auto] {
        let (mut a, mut b, _) = halves();
        for n in [y, z] {
            a.globals.set(n, Value::Char(Term::int(97)));
            b.globals.set(n, Value::Char(Term::int(97)));
        }
        let m = merge(&a, &b, mode, &p).unwrap();
        assert_eq!(m.pc.len(), 1, "{mode:?}");
        assert!(matches!(m.globals.get(y), Some(Value::Char(t)) if t == &Term::int(97)));
    }
    let (mut a, mut b, _) = halves();
    a.globals.set(z, Value::Char(Term::int(97)));
    b.globals.set(z, Value::Char(Term::int(98)));
    let m = merge(&a, &b, MergeMode::Auto, &p).unwrap();
    let Some(Value::Char(t)) = m.globals.get(z) else { panic!("not a character: {:?}", m.globals.get(z)) };
    for (x, want) in [(-5, 97), (4, 98)] {
        let mut model = Model::default();
        model.values.insert("x".into(), crate::term::Const::Int(x.into()));
        assert_eq!(eval_bool(&Term::eq(t, &Term::int(want)), &model), Some(true));
    }
    // A character and a one-character string, or a character and its code: never merged.
    for other in [Value::Scalar(Term::int(97)), Value::Scalar(Term::string("a"))] {
        let (mut a, mut b, _) = halves();
        a.globals.set(z, Value::Char(Term::int(97)));
        b.globals.set(z, other);
        assert_eq!(merge(&a, &b, MergeMode::Always, &p).err(), Some(Declined::Value));
    }
}

#[test]
fn values_without_an_ite_form_or_other_shapes_decline() {
    let p = plan();
    let w = Name(1_000);
    let (mut a, mut b, _) = halves();
    a.globals.set(w, Value::Scalar(Term::int(1)));
    b.globals.set(w, Value::Scalar(Term::bool(true)));
    assert_eq!(merge(&a, &b, MergeMode::Always, &p).err(), Some(Declined::Value));
    let (mut a, mut b, _) = halves();
    a.globals.set(w, Value::list(vec![Value::nil()]));
    b.globals.set(w, Value::list(vec![Value::nil()]));
    assert_eq!(merge(&a, &b, MergeMode::Always, &p).err(), Some(Declined::Value));
    // A float and a rational of one value, or floats of two formats: never one `ite` (whether
    // a number is a float is concrete); floats of one format merge into a float.
    use crate::ipvl::FloatFormat::{Double, Single};
    let one = Term::real(num::BigRational::from_integer(1.into()));
    let two = Term::real(num::BigRational::from_integer(2.into()));
    for (x, y) in [
        (Value::Scalar(one.clone()), Value::Float(one.clone(), Single)),
        (Value::Float(one.clone(), Single), Value::Float(one.clone(), Double)),
        (Value::Float(one.clone(), Double), Value::Scalar(two.clone())),
    ] {
        let (mut a, mut b, _) = halves();
        a.globals.set(w, x);
        b.globals.set(w, y);
        assert_eq!(merge(&a, &b, MergeMode::Always, &p).err(), Some(Declined::Value));
    }
    let (mut a, mut b, _) = halves();
    a.globals.set(w, Value::Float(one, Double));
    b.globals.set(w, Value::Float(two, Double));
    let m = merge(&a, &b, MergeMode::Always, &p).unwrap();
    assert!(matches!(m.globals.get(w), Some(Value::Float(t, Double)) if !t.is_const()));
    let (mut a, b, _) = halves();
    a.globals.set(w, Value::nil());
    assert_eq!(merge(&a, &b, MergeMode::Always, &p).err(), Some(Declined::Shape));
    let (mut a, b, _) = halves();
    a.ip = 3;
    assert_eq!(merge(&a, &b, MergeMode::Always, &p).err(), Some(Declined::Position));
}

#[test]
fn joins_release_when_every_live_state_arrived_or_ended() {
    let mut joins = Joins::default();
    let mut a = State::initial();
    a.joins = a.joins.push(JoinPoint { id: 0, func: None, ip: 5, depth: 0 });
    let mut b = a.clone();
    joins.forked(&mut a, &mut b);
    let id = a.joins.top().unwrap().id;
    assert_ne!(id, 0);
    // `b` forks again at an inner join.
    b.joins = b.joins.push(JoinPoint { id: 0, func: None, ip: 4, depth: 0 });
    let mut c = b.clone();
    joins.forked(&mut b, &mut c);
    assert!(joins.arrived(a).is_none());
    assert_eq!(joins.held(), 1);
    // `c` ends: the inner join has only `b` left, which arrives and goes on alone.
    assert!(joins.ended(&c).is_empty());
    let g = joins.arrived(b).unwrap();
    assert_eq!(g.len(), 1);
    assert_eq!(g[0].joins.top().map(|j| j.id), Some(id));
    // It reaches the outer join: both are released, with the join popped.
    let g = joins.arrived(g.into_iter().next().unwrap()).unwrap();
    assert_eq!(g.len(), 2);
    assert!(g.iter().all(|s| s.joins.top().is_none()));
    assert_eq!(joins.held(), 0);
}

/// The quick decline of `merge/group.rs` is exact: over random pairs of states (values of
/// every kind in `y` (feeds a branch), `z` (a built-in's argument), `w` (free) and an unknown
/// name, bound or not, at either of two positions), whenever `declined_for` says a remembered
/// variable still stops the merge, `merge` declines; and the variable `merge_why` names is one
/// `declined_for` confirms at once.
#[test]
fn quick_declines_agree_with_the_full_merge() {
    let src = "sym x int;\nc := y < 3;\nif c goto l;\nl:\nq := list(z);\nw := 1;\n";
    let prog = crate::ipvl::parse("t.ipvl", src).unwrap();
    let p = MergePlan::new(&prog);
    let names = [name(&prog, "y"), name(&prog, "z"), name(&prog, "w"), Name(1_000)];
    let mut rng = crate::test_rng::Rng(0x9e37_79b9_7f4a_7c15);
    let value = |r: &mut crate::test_rng::Rng| -> Option<Value> {
        match r.below(7) {
            0 => None,
            1 => Some(Value::Scalar(Term::int(r.below(3) as i64))),
            2 => Some(Value::Scalar(Term::bool(r.below(2) == 0))),
            3 => Some(Value::nil()),
            4 => Some(Value::list(vec![Value::nil()])),
            5 => Some(Value::Scalar(Term::var("x", Sort::Int))),
            _ => Some(Value::Float(
                Term::real(num::BigRational::from_integer(1.into())),
                crate::ipvl::FloatFormat::Single,
            )),
        }
    };
    let (mut quick, mut declined, mut separated) = (0, 0, 0);
    for _ in 0..4_000 {
        let (mut a, mut b, _) = halves();
        for n in names {
            for s in [&mut a, &mut b] {
                if let Some(v) = value(&mut rng) {
                    s.globals.set(n, v);
                }
            }
        }
        if rng.below(2) == 0 {
            a.ip = rng.below(6) as usize;
            b.ip = a.ip;
        }
        for mode in [MergeMode::Always, MergeMode::Auto] {
            let full = super::states::merge_why(&a, &b, mode, &p);
            if let Err((_, Some(w))) = &full {
                declined += 1;
                assert!(super::states::declined_for(&a, &b, mode, &p, *w), "{w:?}");
            }
            if super::states::decider_key(&a, mode, &p) != super::states::decider_key(&b, mode, &p) {
                separated += 1;
                assert!(full.is_err(), "decider keys differ for a pair that merges");
            }
            for n in names {
                for env_map in [true, false] {
                    if super::states::declined_for(&a, &b, mode, &p, (n, env_map)) {
                        quick += 1;
                        assert!(full.is_err(), "{n:?} {env_map}: quick decline of a pair that merges");
                    }
                }
            }
        }
    }
    assert!(quick > 1_000 && declined > 1_000 && separated > 500, "{quick} {declined} {separated}");
}

/// `merge_group` with the remembered declines (and, from 16 states, the decider keys) merges
/// exactly what it merges without them, and what first-fit pairwise merging does, on groups
/// that meet at a join again and again (the K-clause `case`).
#[test]
fn remembered_declines_change_no_merge() {
    let src = "sym x int;\nc := y < 3;\nif c goto l;\nl:\nq := list(z);\nw := 1;\n";
    let prog = crate::ipvl::parse("t.ipvl", src).unwrap();
    let p = MergePlan::new(&prog);
    let names = [name(&prog, "y"), name(&prog, "z"), name(&prog, "w")];
    let mut rng = crate::test_rng::Rng(0x2545_f491_4f6c_dd1d);
    let (mut quick, mut keyed_rounds) = (0, 0);
    for mode in [MergeMode::Always, MergeMode::Auto] {
        let mut memo = super::Declines::default();
        let mut group: Vec<State> = Vec::new();
        for round in 0..60u64 {
            let (mut a, _, _) = halves();
            a.id = 100 + round;
            for n in names {
                a.globals.set(n, Value::Scalar(Term::int(rng.below(6) as i64)));
            }
            group.push(a);
            keyed_rounds += usize::from(group.len() >= 16);
            let mut fresh = super::Declines::default();
            let (mut s1, mut s2) = (super::group::GroupStats::default(), super::group::GroupStats::default());
            let plain = super::merge_group(group.clone(), mode, &p, &mut fresh, &mut s1, |_| {});
            let with = super::merge_group(group.clone(), mode, &p, &mut memo, &mut s2, |_| {});
            let ids = |v: &[State]| v.iter().map(|s| s.id).collect::<Vec<_>>();
            assert_eq!(ids(&plain), ids(&with));
            // And as first-fit merging pair by pair, with no memo and no decider keys.
            let mut naive: Vec<State> = Vec::new();
            'next: for s in group.clone() {
                for o in naive.iter_mut() {
                    if let Ok(m) = super::states::merge(o, &s, mode, &p) {
                        *o = m;
                        continue 'next;
                    }
                }
                naive.push(s);
            }
            assert_eq!(ids(&naive), ids(&with));
            assert_eq!((s1.merges, s1.declined), (s2.merges, s2.declined));
            let vals = |s: &State| names.map(|n| format!("{:?}", s.globals.get(n)));
            assert!(plain.iter().zip(&with).all(|(x, y)| vals(x) == vals(y)));
            quick += s2.quick;
            group = with;
        }
    }
    assert!(quick > 100 && keyed_rounds > 5, "{quick} {keyed_rounds}");
}
