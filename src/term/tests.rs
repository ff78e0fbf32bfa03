use super::*;

fn i(v: i64) -> Term {
    Term::int(v)
}

#[test]
fn hash_consing_shares_nodes() {
    let x = Term::var("x", Sort::Int);
    let a = Term::add(&x, &i(1));
    let b = Term::add(&Term::var("x", Sort::Int), &i(1));
    assert_eq!(a, b);
    assert_eq!(a.id(), b.id());
    assert_ne!(Term::var("x", Sort::Int), Term::var("x", Sort::Bool));
}

#[test]
fn constant_folding_and_identities() {
    let x = Term::var("x", Sort::Int);
    assert_eq!(Term::add(&i(2), &i(3)), i(5));
    assert_eq!(Term::add(&x, &i(0)), x);
    assert_eq!(Term::mul(&x, &i(1)), x);
    assert_eq!(Term::mul(&x, &i(0)), i(0));
    assert_eq!(Term::add(&Term::add(&x, &i(2)), &i(3)), Term::add(&x, &i(5)));
    let c = Term::lt(&x, &i(3));
    assert_eq!(Term::not(&Term::not(&c)), c);
    assert_eq!(Term::and(&c, &Term::bool(true)), c);
    assert_eq!(Term::and(&c, &Term::not(&c)), Term::bool(false));
    assert_eq!(Term::floor_div(&i(-7), &i(2)), i(-4));
    assert_eq!(Term::floor_mod(&i(-7), &i(2)), i(1));
    assert_eq!(Term::floor_mod(&i(7), &i(-2)), i(-1));
    assert_eq!(Term::sub(&x, &x), i(0));
}

#[test]
fn eval_matches_folding() {
    let x = Term::var("x", Sort::Int);
    let y = Term::var("y", Sort::Int);
    let t = Term::floor_mod(&Term::add(&x, &y), &y);
    let mut m = Model::default();
    for (xv, yv) in [(-7i64, 2i64), (7, -2), (-7, -2), (5, 3)] {
        m.values.insert(Arc::from("x"), Const::Int(xv.into()));
        m.values.insert(Arc::from("y"), Const::Int(yv.into()));
        let folded = Term::floor_mod(&Term::add(&i(xv), &i(yv)), &i(yv));
        assert_eq!(eval(&t, &m), folded.as_const().cloned());
    }
    // Unmentioned variables default to zero.
    assert_eq!(eval(&Term::var("z", Sort::Int), &Model::default()), Some(Const::Int(0.into())));
}

#[test]
fn terms_are_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<Term>();
}
