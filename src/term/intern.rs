//! The global hash-consing table. Entries are weak, so terms no path refers to any more are
//! freed; dead entries are swept when the table has doubled since the last sweep.

use super::{Kind, Node, Sort, Term};
use parking_lot::Mutex;
use rustc_hash::{FxHashMap, FxHasher};
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Weak};

struct Table {
    buckets: FxHashMap<u64, Vec<Weak<Node>>>,
    entries: usize,
    sweep_at: usize,
    next_id: u64,
}

static TABLE: Mutex<Option<Table>> = Mutex::new(None);

pub(super) fn mk(sort: Sort, kind: Kind) -> Term {
    let mut h = FxHasher::default();
    sort.hash(&mut h);
    kind.hash(&mut h);
    let hash = h.finish();

    let mut guard = TABLE.lock();
    let table =
        guard.get_or_insert_with(|| Table { buckets: FxHashMap::default(), entries: 0, sweep_at: 4096, next_id: 0 });
    let bucket = table.buckets.entry(hash).or_default();
    for w in bucket.iter() {
        if let Some(n) = w.upgrade() {
            if n.sort == sort && n.kind == kind {
                return Term(n);
            }
        }
    }
    let node = Arc::new(Node { id: table.next_id, sort, kind });
    table.next_id += 1;
    bucket.retain(|w| w.strong_count() > 0);
    bucket.push(Arc::downgrade(&node));
    table.entries += 1;
    if table.entries >= table.sweep_at {
        table.buckets.retain(|_, b| {
            b.retain(|w| w.strong_count() > 0);
            !b.is_empty()
        });
        table.entries = table.buckets.values().map(Vec::len).sum();
        table.sweep_at = (table.entries * 2).max(4096);
    }
    Term(node)
}
