//! Process-wide unique numbers (term ids, cons-cell identities, summary versions) handed out
//! to each thread in blocks.
//!
//! Why: one atomic counter bumped by every thread is one cache line that two busy `--jobs`
//! workers pass back and forth at every new term. A thread takes [`BLOCK`] numbers at a time
//! and counts them out privately; numbers stay unique process-wide and increase within a
//! thread (a run on one thread gets exactly the numbers one counter would give it).

use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};
use std::thread::LocalKey;

/// Numbers a thread takes from the shared counter at a time.
pub const BLOCK: u64 = 4096;

/// The thread's block of one counter: the next number, the end of the block.
pub type Local = Cell<(u64, u64)>;

/// `n` consecutive numbers, the first returned: from the thread's block of `global` kept in
/// `local`, or a new block when it has fewer than `n` left.
pub fn take(global: &AtomicU64, local: &'static LocalKey<Local>, n: u64) -> u64 {
    local.with(|c| {
        let (mut next, mut end) = c.get();
        if end - next < n {
            let size = n.max(BLOCK);
            next = global.fetch_add(size, Ordering::Relaxed);
            end = next + size;
        }
        c.set((next + n, end));
        next
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    static G: AtomicU64 = AtomicU64::new(1);
    thread_local! { static L: Local = const { Cell::new((0, 0)) }; }

    /// Blocks never overlap: numbers from many threads are all different, and each thread's
    /// increase (a single thread's are what one counter would give).
    #[test]
    fn numbers_are_unique_across_threads_and_increase_within_one() {
        let take_many = || {
            let mut v = Vec::new();
            for i in 0..20_000u64 {
                let n = 1 + i % 7;
                let first = take(&G, &L, n);
                v.extend(first..first + n);
            }
            v
        };
        let hs: Vec<_> = (0..4).map(|_| std::thread::spawn(take_many)).collect();
        let all: Vec<Vec<u64>> = hs.into_iter().map(|h| h.join().unwrap()).collect();
        for v in &all {
            assert!(v.windows(2).all(|w| w[0] < w[1]), "a thread's numbers increase");
        }
        let mut flat: Vec<u64> = all.concat();
        let len = flat.len();
        flat.sort_unstable();
        flat.dedup();
        assert_eq!(flat.len(), len, "no number is handed out twice");
        let big = take(&G, &L, 3 * BLOCK);
        assert_eq!(take(&G, &L, 1), big + 3 * BLOCK, "a request past a block gets its own");
    }
}
