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

use super::Node;
use std::mem::ManuallyDrop;
use std::ptr::NonNull;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

const PINNED: usize = 1;

/// Most nodes pinned in a process (≈ 100 bytes each: at most ≈ 25 MiB kept for good).
pub const MAX_PINNED: usize = 1 << 18;
static PINNED_NODES: AtomicUsize = AtomicUsize::new(0);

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
        if self.is_pinned() {
            return Term(self.0);
        }
        let n = self.node();
        if !n.pinned.load(Ordering::Acquire) {
            if PINNED_NODES.fetch_add(1, Ordering::Relaxed) >= MAX_PINNED {
                PINNED_NODES.fetch_sub(1, Ordering::Relaxed);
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
