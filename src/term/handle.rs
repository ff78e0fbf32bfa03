//! A [`Term`]'s pointer: a reference-counted node, or a *pinned* one whose count is never
//! touched again.
//!
//! Why: terms are shared by every thread that explores paths (`--jobs N`, the server's runs),
//! and the hottest ones (`true`, `false`, the small integers, a program's constants) are cloned
//! and dropped at almost every instruction. With `Arc` each of those is an atomic
//! read-modify-write of one cache line, which two cores then pass back and forth: on an idle
//! 2-core machine Slalom 10×10 took 3.6 s of CPU with `--jobs 2` against 1.7 s with `--jobs 1`,
//! `lock incq` on the small-integer table being the hottest instructions. A pinned node is kept
//! alive for the rest of the process (one strong count is leaked), so a handle to it needs no
//! count: clone is a copy, drop does nothing. The tag is the pointer's low bit (a node is
//! 8-aligned).
//!
//! Invariants: an unpinned handle owns one strong count of an `Arc<Node>`; a pinned handle owns
//! none and points at a node whose `pinned` flag is set and whose leaked count keeps it alive.
//! At most [`MAX_PINNED`] nodes are ever pinned (the server runs for days: past the cap, `pin`
//! returns an ordinary handle and costs only speed).
//!
//! *Shared pinning* (fast path `share-pin`, session 8): a node that a second thread uses — the
//! interner hands it to a thread other than the one that made it, or a thread builds a term on
//! it — is pinned too, up to its own cap [`MAX_SHARED_PINNED`]. Those are the nodes two
//! `--jobs` workers both clone (the world's variables, the conditions every path builds): their
//! counts were the cache lines the two cores fought over. A clone of a counted handle to a
//! pinned node is a pinned handle, so the counts die out as the states are copied.

use super::Node;
use std::cell::Cell;
use std::mem::ManuallyDrop;
use std::ptr::NonNull;
use std::sync::atomic::{AtomicU32, AtomicUsize, Ordering};
use std::sync::Arc;

const PINNED: usize = 1;

/// Most nodes pinned in a process (≈ 100 bytes each: at most ≈ 25 MiB kept for good).
pub const MAX_PINNED: usize = 1 << 18;
static PINNED_NODES: AtomicUsize = AtomicUsize::new(0);

/// Most nodes pinned because a second thread used them (apart from [`MAX_PINNED`]'s, so that
/// they cannot use up the constants' share).
pub const MAX_SHARED_PINNED: usize = 1 << 17;
static SHARED_PINNED: AtomicUsize = AtomicUsize::new(0);

static NEXT_TAG: AtomicU32 = AtomicU32::new(1);
thread_local! {
    /// This thread's number, recorded in the nodes it makes.
    static TAG: u32 = NEXT_TAG.fetch_add(1, Ordering::Relaxed);
    static SHARE_PIN: Cell<bool> = const { Cell::new(true) };
}

/// The number of the calling thread (the `owner` of the nodes it makes; never 0).
pub(super) fn thread_tag() -> u32 {
    TAG.with(|t| *t)
}

/// Turns shared pinning on or off for this thread (the engine sets it from `share-pin` on every
/// thread that runs paths); returns the previous setting.
pub fn set_share_pinning(on: bool) -> bool {
    SHARE_PIN.with(|c| c.replace(on))
}

/// Whether shared pinning is on for this thread.
pub fn share_pinning() -> bool {
    SHARE_PIN.with(Cell::get)
}

/// Whether `t` should be pinned as shared: shared pinning is on and its node, not pinned yet,
/// was made by another thread than the caller (`tag`).
#[inline]
fn foreign(t: &Term, tag: u32) -> bool {
    !t.is_pinned() && t.node().owner != tag && !t.node().pinned.load(Ordering::Relaxed) && SHARE_PIN.with(Cell::get)
}

/// `t`, pinned if it is [`foreign`].
#[inline]
pub(super) fn share(t: Term, tag: u32) -> Term {
    if foreign(&t, tag) {
        return t.pin_within(&SHARED_PINNED, MAX_SHARED_PINNED);
    }
    t
}

/// Pins `t`'s node if it is [`foreign`] (the handle itself stays as it is).
#[inline]
pub(super) fn share_ref(t: &Term, tag: u32) {
    if foreign(t, tag) {
        drop(t.pin_within(&SHARED_PINNED, MAX_SHARED_PINNED));
    }
}

/// A hash-consed, immutable term. Cloning is a reference-count increment, or a copy when the
/// term is pinned ([`Term::pin`]).
pub struct Term(NonNull<Node>);

// SAFETY: a handle is an `Arc<Node>` (or a share of a leaked one), and `Node` is Send + Sync.
unsafe impl Send for Term {}
unsafe impl Sync for Term {}

impl Term {
    /// The handle owning `a`'s count; a pinned node gets a pinned handle (and `a` is released).
    pub(super) fn from_arc(a: Arc<Node>) -> Term {
        if a.pinned.load(Ordering::Relaxed) {
            let p = Arc::as_ptr(&a) as usize | PINNED;
            drop(a);
            // SAFETY: `p` is the address of a live, leaked node, tagged; never null.
            return Term(unsafe { NonNull::new_unchecked(p as *mut Node) });
        }
        // SAFETY: `Arc::into_raw` never returns null.
        Term(unsafe { NonNull::new_unchecked(Arc::into_raw(a) as *mut Node) })
    }

    #[inline]
    fn is_pinned(&self) -> bool {
        self.0.as_ptr() as usize & PINNED != 0
    }

    #[inline]
    fn raw(&self) -> *const Node {
        (self.0.as_ptr() as usize & !PINNED) as *const Node
    }

    #[inline]
    pub(super) fn node(&self) -> &Node {
        // SAFETY: the node is alive while this handle is (its count, or the leaked one).
        unsafe { &*self.raw() }
    }

    /// The `Arc` behind an unpinned handle (for the iterative drop of deep terms); `None` for
    /// a pinned one, which is never freed.
    pub(super) fn into_arc(self) -> Option<Arc<Node>> {
        let t = ManuallyDrop::new(self);
        if t.is_pinned() {
            return None;
        }
        // SAFETY: an unpinned handle owns one strong count of this `Arc`; `t` is not dropped.
        Some(unsafe { Arc::from_raw(t.raw()) })
    }

    /// This term, pinned: kept for the rest of the process, its handles copied without touching
    /// a shared count. For terms that many threads clone all the time (constants); past
    /// [`MAX_PINNED`] nodes, an ordinary handle.
    pub fn pin(&self) -> Term {
        self.pin_within(&PINNED_NODES, MAX_PINNED)
    }

    /// [`Term::pin`], counting a newly pinned node in `count`, at most `cap` of them.
    fn pin_within(&self, count: &AtomicUsize, cap: usize) -> Term {
        if self.is_pinned() {
            return Term(self.0);
        }
        let n = self.node();
        if !n.pinned.load(Ordering::Acquire) {
            if count.fetch_add(1, Ordering::Relaxed) >= cap {
                count.fetch_sub(1, Ordering::Relaxed);
                return self.clone();
            }
            // SAFETY: `self` holds a count, so the node is alive; the count added here is never
            // given back, which keeps the node alive for every pinned handle. Two threads
            // pinning at once leak two counts (harmless) and count the node twice (only the cap).
            unsafe { Arc::increment_strong_count(self.raw()) };
            n.pinned.store(true, Ordering::Release);
        }
        // SAFETY: tagged address of a live node, never null.
        Term(unsafe { NonNull::new_unchecked((self.raw() as usize | PINNED) as *mut Node) })
    }

    /// Whether this handle is pinned (for tests and statistics).
    pub fn is_pinned_handle(&self) -> bool {
        self.is_pinned()
    }
}

impl Clone for Term {
    #[inline]
    fn clone(&self) -> Term {
        if !self.is_pinned() {
            if self.node().pinned.load(Ordering::Acquire) {
                // Pinned since this handle was made: the copy needs no count (the Acquire
                // orders the pinning thread's leaked count before it).
                // SAFETY: tagged address of a live, pinned node, never null.
                return Term(unsafe { NonNull::new_unchecked((self.raw() as usize | PINNED) as *mut Node) });
            }
            // SAFETY: `self` owns a count, so the node is alive; the new handle owns the new one.
            unsafe { Arc::increment_strong_count(self.raw()) };
        }
        Term(self.0)
    }
}

impl Drop for Term {
    #[inline]
    fn drop(&mut self) {
        if !self.is_pinned() {
            // SAFETY: an unpinned handle owns one strong count, given back exactly once here.
            unsafe { drop(Arc::from_raw(self.raw())) };
        }
    }
}
