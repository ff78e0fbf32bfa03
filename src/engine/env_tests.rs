//! The slot maps against their specification: a `let` shadows and `unlet` restores, a fork
//! shares until one side writes, and equal contents compare and hash equally whatever the
//! layout or the order they were built in.

use super::*;
use crate::engine::state::State;
use crate::term::Term;

fn int(i: i64) -> Value {
    Value::Scalar(Term::int(i))
}

fn get_int(e: &Env, n: u32) -> Option<i64> {
    e.get(Name(n)).and_then(|v| v.scalar()).and_then(|t| t.as_int()).and_then(|i| i64::try_from(i.clone()).ok())
}

fn layout(names: &[u32]) -> Arc<Layout> {
    let f: Function = Function {
        name: Name(0),
        display: None,
        params: names.iter().map(|n| Name(*n)).collect(),
        body: Vec::new(),
        loc: crate::ipvl::Loc::start_of(0),
    };
    Arc::new(Layout::of(&f))
}

fn hash(e: &Env) -> u64 {
    use std::hash::Hasher;
    let mut h = rustc_hash::FxHasher::default();
    e.hash_into(&mut h, &mut Default::default());
    h.finish()
}

/// Every map shape: the globals' (no layout), a compact frame, a frame whose names are
/// spread over two runs, one with more runs than `MAX_RUNS` (the rest searched), and one
/// whose names are outside its layout.
fn shapes() -> Vec<Env> {
    vec![
        Env::default(),
        Env::with_layout(layout(&[3, 5, 40, 70])),
        Env::with_layout(layout(&[3, 5, 40, 70, 100_000])),
        Env::with_layout(layout(&(0..12).map(|k| 3 + 1000 * k).collect::<Vec<_>>())),
        Env::with_layout(layout(&[1000])),
    ]
}

#[test]
fn shadowing_stacks() {
    for mut e in shapes() {
        assert!(!e.pop(Name(5)), "unbound");
        e.set(Name(5), int(1));
        e.push(Name(5), int(2));
        e.push(Name(5), int(3));
        assert_eq!(get_int(&e, 5), Some(3));
        e.set(Name(5), int(4));
        let levels: Vec<_> = e.levels(Name(5)).unwrap().into_iter().cloned().collect();
        assert_eq!(levels.len(), 3);
        assert!(e.pop(Name(5)));
        assert_eq!(get_int(&e, 5), Some(2));
        assert!(e.pop(Name(5)));
        assert_eq!(get_int(&e, 5), Some(1));
        assert!(e.pop(Name(5)));
        assert_eq!(get_int(&e, 5), None);
        assert!(!e.has(Name(5)) && e.is_empty());
        assert!(!e.pop(Name(5)));
        // A `let` of an unbound name binds it; its `unlet` unbinds it.
        e.push(Name(70), int(9));
        assert_eq!(get_int(&e, 70), Some(9));
        assert!(e.pop(Name(70)) && !e.has(Name(70)));
    }
}

#[test]
fn copy_on_write_after_fork() {
    for mut a in shapes() {
        for n in [3, 5, 40, 70, 1000, 31, 32, 33] {
            a.set(Name(n), int(n as i64));
        }
        a.push(Name(40), int(-40));
        let mut b = a.clone();
        // Only the globals' chunks are shared (a frame's local slots are copied).
        assert_eq!(a.same(&b), a.local.is_empty());
        assert_eq!(hash(&a), hash(&b));
        b.set(Name(3), int(33));
        b.set(Name(32), int(320));
        b.set(Name(2000), int(1));
        assert!(b.pop(Name(40)));
        assert_eq!((get_int(&a, 3), get_int(&b, 3)), (Some(3), Some(33)));
        assert_eq!((get_int(&a, 32), get_int(&b, 32)), (Some(32), Some(320)));
        assert_eq!((get_int(&a, 40), get_int(&b, 40)), (Some(-40), Some(40)));
        assert_eq!((get_int(&a, 2000), get_int(&b, 2000)), (None, Some(1)));
        assert!(!a.same(&b));
        assert!(!a.same_binding(&b, Name(3)) && a.same_binding(&b, Name(5)) && !a.same_binding(&b, Name(40)));
        // A write of the same value back is not a change (the footprint rule).
        b.set(Name(3), int(3));
        assert!(a.same_binding(&b, Name(3)));
        assert_eq!(a.len(), 8);
        assert_eq!(b.len(), 9);
    }
}

#[test]
fn equal_contents_hash_equally() {
    let build = |mut e: Env, order: &[u32]| {
        for &n in order {
            e.set(Name(n), int(n as i64 * 7));
            e.push(Name(n), int(1));
            e.set(Name(n + 500), int(2));
        }
        for &n in order.iter().rev() {
            e.pop(Name(n + 500));
        }
        e.push(Name(5), int(3));
        e
    };
    let order = [70, 3, 5, 40, 33];
    let mut rev = order;
    rev.reverse();
    let hashes: Vec<u64> =
        shapes().into_iter().flat_map(|e| [build(e.clone(), &order), build(e, &rev)]).map(|e| hash(&e)).collect();
    assert!(hashes.iter().all(|h| *h == hashes[0]), "{hashes:?}");
    let mut other = build(Env::default(), &order);
    other.set(Name(33), int(0));
    assert_ne!(hash(&other), hashes[0]);
    let mut shallower = build(Env::default(), &order);
    shallower.pop(Name(5));
    assert_ne!(hash(&shallower), hashes[0]);
}

#[test]
fn rewrite_keeps_unchanged_maps_shared() {
    for mut a in shapes() {
        a.set(Name(3), int(1));
        a.push(Name(3), int(2));
        a.set(Name(40), int(5));
        let b = a.clone();
        assert!(!a.rewrite(&mut |_| None));
        assert_eq!(a.same(&b), a.local.is_empty());
        assert_eq!(hash(&a), hash(&b));
        let two = int(2);
        assert!(a.rewrite(&mut |v| super::super::por::same_value(v, &two).then(|| int(20))));
        assert_eq!(get_int(&a, 3), Some(20));
        assert_eq!(get_int(&b, 3), Some(2));
        assert!(a.pop(Name(3)));
        assert_eq!(get_int(&a, 3), Some(1));
    }
}

/// `State::assign`'s rule across frames: a function's assignment to a name that is neither
/// bound in its frame nor a global binds it in the frame; once top level binds the name, a
/// function's assignment writes the global.
#[test]
fn globals_created_at_top_level_later() {
    let mut st = State::initial();
    let x = Name(7);
    st.func = Some(0);
    st.env = Env::with_layout(layout(&[1]));
    st.assign(x, int(1));
    assert!(!st.is_global(x) && st.globals.get(x).is_none());
    // Back at top level (the frame dropped): the name is unbound there.
    st.func = None;
    st.env = Env::default();
    assert!(st.lookup(x).is_none());
    st.assign(x, int(2));
    assert_eq!(get_int(&st.globals, 7), Some(2));
    // A new call: the assignment now writes the global, a `let` shadows it in the frame.
    st.func = Some(0);
    st.env = Env::with_layout(layout(&[1]));
    st.assign(x, int(3));
    assert_eq!(get_int(&st.globals, 7), Some(3));
    assert!(st.is_global(x));
    st.bind(x, int(4));
    assert!(!st.is_global(x));
    assert_eq!(st.lookup(x).and_then(|v| v.scalar()).and_then(|t| t.as_int()), Some(&4.into()));
    assert_eq!(get_int(&st.globals, 7), Some(3));
    assert!(st.unbind(x));
    assert!(st.is_global(x));
    assert_eq!(get_int(&st.globals, 7), Some(3));
}

/// `Layout::local` against its definition (slot `i` is the `i`-th smallest local name; any
/// other name has none) over runs, gaps at and past `RUN_GAP`, and more runs than `MAX_RUNS`.
#[test]
fn layout_finds_every_local_and_nothing_else() {
    let sets: Vec<Vec<u32>> = vec![
        vec![],
        vec![0],
        vec![7, 8, 9],
        vec![1, 1 + RUN_GAP, 1 + 2 * RUN_GAP + 1, 500, 501, 90_000],
        (0..40).map(|k| k * k * 37 % 5000).collect(),
        (0..30).map(|k| 2 + k * (RUN_GAP + 1)).collect(),
    ];
    for set in sets {
        let l = layout(&set);
        let mut sorted = set.clone();
        sorted.sort();
        sorted.dedup();
        let max = sorted.last().copied().unwrap_or(0) + 2 * RUN_GAP;
        for n in 0..=max {
            let want = sorted.iter().position(|&m| m == n);
            assert_eq!(l.local(Name(n)), want, "name {n} in {sorted:?}");
        }
        assert_eq!(l.local(Name(u32::MAX)), None);
    }
}
