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

/// A pinned handle is the same term as its ordinary handles (ids, equality, hash), the node
/// outlives every ordinary handle, the interner hands out pinned handles for it afterwards, and
/// a deep term over pinned leaves drops without touching them.
#[test]
fn pinned_handles_are_the_same_terms_and_outlive_their_counts() {
    let x = Term::var("pin-test-x", Sort::Int);
    let big = Term::add(&x, &Term::int(1_000_000_007i64));
    let id = big.id();
    let p = big.pin();
    assert!(p.is_pinned_handle() && !big.is_pinned_handle());
    assert_eq!(p, big);
    assert_eq!(p.pin(), p);
    drop(big);
    drop(x);
    let again = Term::add(&Term::var("pin-test-x", Sort::Int), &Term::int(1_000_000_007i64));
    assert_eq!(again.id(), id, "the pinned node stays interned");
    assert!(again.is_pinned_handle(), "the interner returns the pinned handle");
    let q = p.clone();
    drop(p);
    assert_eq!(q.to_string(), again.to_string());
    let mut chain = q.clone();
    for k in 0..100_000 {
        chain = Term::add(&Term::mul(&chain, &Term::var("pin-test-y", Sort::Int)), &Term::int(k));
    }
    drop(chain);
    assert_eq!(q.id(), id);
    assert!(Term::bool(true).is_pinned_handle() && Term::int(7).is_pinned_handle());
}

/// Threads cloning and dropping the same pinned and unpinned terms leave them intact.
#[test]
fn pinned_and_counted_handles_across_threads() {
    let shared = Term::add(&Term::var("pin-test-z", Sort::Int), &Term::int(99_999));
    let pinned = Term::mul(&Term::var("pin-test-z", Sort::Int), &Term::int(77_777)).pin();
    let threads: Vec<_> = (0..4)
        .map(|_| {
            let (s, p) = (shared.clone(), pinned.clone());
            std::thread::spawn(move || {
                let mut keep = Vec::new();
                for k in 0..20_000 {
                    keep.push((s.clone(), p.clone()));
                    if k % 3 == 0 {
                        keep.clear();
                    }
                }
                (s.id(), p.id())
            })
        })
        .collect();
    for t in threads {
        assert_eq!(t.join().ok(), Some((shared.id(), pinned.id())));
    }
    assert_eq!(shared.to_string(), "(+ pin-test-z 99999)");
}
