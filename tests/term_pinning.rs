//! The pinning cap of `term/handle.rs`, in a process of its own: exhausting the cap would
//! make other tests' pins ordinary handles.

use seecer::term::Term;

/// Past the cap, `pin` gives ordinary handles (the server runs for days): pinning more fresh
/// nodes than the cap leaves some unpinned, and they are still the same terms.
#[test]
fn pinning_is_capped() {
    let mut unpinned = 0;
    for k in 0..(seecer::term::MAX_PINNED as i64 + 10) {
        let t = Term::int(10_000_000_000i64 + k);
        let p = t.pin();
        assert_eq!(p, t);
        unpinned += usize::from(!p.is_pinned_handle());
    }
    assert!(unpinned >= 10, "{unpinned}");
}
