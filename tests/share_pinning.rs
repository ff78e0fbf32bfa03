//! Shared pinning (`term/handle.rs`, fast path `share-pin`): a term that a second thread uses
//! is pinned, one that stays on its thread is not, the setting is per thread, and the shared
//! pins have their own cap. In a process of its own (the caps are process-wide).

use seecer::term::{set_share_pinning, Sort, Term};

/// A term no other thread has touched, made on this thread.
fn fresh(tag: &str) -> Term {
    Term::add(&Term::var(tag, Sort::Int), &Term::int(987_654_321))
}

/// One test, in order: the cap's part would otherwise race with the first part's pins.
#[test]
fn shared_pinning() {
    a_term_another_thread_uses_is_pinned_and_others_are_not();
    shared_pins_are_capped_apart_from_the_constants();
}

fn a_term_another_thread_uses_is_pinned_and_others_are_not() {
    // Made here and used here: counted.
    let mine = fresh("share-mine");
    let built = Term::mul(&mine, &Term::var("share-y", Sort::Int));
    assert!(!mine.is_pinned_handle() && !mine.clone().is_pinned_handle());
    // Made here, built on by another thread: the operand's node is pinned, and a clone of this
    // thread's (counted) handle to it is a pinned handle.
    let operand = fresh("share-operand");
    let t = operand.clone();
    let id = std::thread::spawn(move || Term::mul(&t, &Term::var("share-z", Sort::Int)).id()).join().unwrap();
    assert!(!operand.is_pinned_handle(), "an existing handle stays as it is");
    assert!(operand.clone().is_pinned_handle(), "its clones are pinned");
    assert_eq!(operand.clone(), operand);
    // Made here, made again by another thread: the interner hands that thread a pinned handle.
    let again = fresh("share-again");
    let other = std::thread::spawn(|| {
        let t = fresh("share-again");
        (t.is_pinned_handle(), t.id())
    })
    .join()
    .unwrap();
    assert_eq!(other, (true, again.id()));
    // With the setting off on the other thread, nothing is pinned.
    let off = fresh("share-off");
    let t = off.clone();
    let (pinned, _) = std::thread::spawn(move || {
        set_share_pinning(false);
        let u = fresh("share-off");
        let v = Term::mul(&t, &Term::int(3));
        (u.is_pinned_handle() || t.clone().is_pinned_handle(), v.id())
    })
    .join()
    .unwrap();
    assert!(!pinned && !off.clone().is_pinned_handle());
    drop((built, id));
}

/// Past [`seecer::term::MAX_SHARED_PINNED`], a term another thread makes again stays
/// counted (the server runs for days), and pinning constants still works: their cap is apart.
fn shared_pins_are_capped_apart_from_the_constants() {
    let n = seecer::term::MAX_SHARED_PINNED as i64 + 10;
    let keep: Vec<Term> = (0..n).map(|k| Term::int(20_000_000_000i64 + k)).collect();
    let unpinned =
        std::thread::spawn(move || (0..n).filter(|k| !Term::int(20_000_000_000i64 + k).is_pinned_handle()).count())
            .join()
            .unwrap();
    assert!(unpinned >= 10, "{unpinned}");
    assert!(unpinned < n as usize, "some were pinned");
    assert!(fresh("share-constant").pin().is_pinned_handle(), "the constants' cap is not used up");
    drop(keep);
}
