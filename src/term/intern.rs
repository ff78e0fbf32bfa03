//! The global hash-consing table, sharded so that threads building terms side by side (two
//! verifications, an editor and a CLI run) rarely meet on a lock: 64 shards chosen by the
//! node's hash, each behind its own mutex; ids come from one atomic counter. Entries are weak,
//! so terms no path refers to any more are freed; a shard sweeps its dead entries when it has
//! doubled since its last sweep. Each shard has its own cache lines (two threads locking
//! neighbouring shards would otherwise pass one line back and forth), and each thread takes
//! ids in blocks (`ids.rs`).

use super::{Kind, Node, Sort, Term};
use parking_lot::Mutex;
use rustc_hash::{FxHashMap, FxHasher};
use std::hash::{Hash, Hasher};
use std::sync::atomic::AtomicU64;
use std::sync::{Arc, Weak};

const SHARDS: usize = 64;

/// Nodes by hash. Almost every hash has one node, so a bucket is a single weak pointer until
/// a collision makes it a list (no allocation per entry beyond the map's own).
enum Bucket {
    One(Weak<Node>),
    Many(Vec<Weak<Node>>),
}

#[derive(Default)]
struct Shard {
    buckets: FxHashMap<u64, Bucket>,
    sweep_at: usize,
}

/// A shard alone on its cache lines (128 bytes: the adjacent-line prefetcher pairs lines).
#[repr(align(128))]
struct Padded(Mutex<Option<Shard>>);

static SHARD_TABLE: [Padded; SHARDS] = [const { Padded(Mutex::new(None)) }; SHARDS];
static NEXT_ID: AtomicU64 = AtomicU64::new(0);
thread_local! { static IDS: super::ids::Local = const { std::cell::Cell::new((0, 0)) }; }

fn find(w: &Weak<Node>, sort: Sort, kind: &Kind) -> Option<Arc<Node>> {
    let n = w.upgrade()?;
    (n.sort == sort && n.kind == *kind).then_some(n)
}

pub(super) fn mk(sort: Sort, kind: Kind) -> Term {
    // Operands made by another thread are used by this one too: pinned (`handle::share`).
    let tag = super::handle::thread_tag();
    if let Kind::App(_, args) = &kind {
        for a in args.iter() {
            super::handle::share_ref(a, tag);
        }
    }
    let mut h = FxHasher::default();
    sort.hash(&mut h);
    kind.hash(&mut h);
    let hash = h.finish();
    // The high bits pick the shard (the map uses the low ones).
    let mut guard = SHARD_TABLE[(hash >> 58) as usize % SHARDS].0.lock();
    let shard = guard.get_or_insert_with(|| Shard { buckets: FxHashMap::default(), sweep_at: 1024 });
    let node = match shard.buckets.get_mut(&hash) {
        Some(Bucket::One(w)) => {
            if let Some(n) = find(w, sort, &kind) {
                return super::handle::share(Term::from_arc(n), tag);
            }
            let node = new_node(sort, kind);
            if w.strong_count() == 0 {
                *w = Arc::downgrade(&node);
            } else {
                let old = w.clone();
                shard.buckets.insert(hash, Bucket::Many(vec![old, Arc::downgrade(&node)]));
            }
            node
        }
        Some(Bucket::Many(v)) => {
            if let Some(n) = v.iter().find_map(|w| find(w, sort, &kind)) {
                return super::handle::share(Term::from_arc(n), tag);
            }
            let node = new_node(sort, kind);
            v.retain(|w| w.strong_count() > 0);
            v.push(Arc::downgrade(&node));
            node
        }
        None => {
            let node = new_node(sort, kind);
            shard.buckets.insert(hash, Bucket::One(Arc::downgrade(&node)));
            node
        }
    };
    if shard.buckets.len() >= shard.sweep_at {
        shard.buckets.retain(|_, b| match b {
            Bucket::One(w) => w.strong_count() > 0,
            Bucket::Many(v) => {
                v.retain(|w| w.strong_count() > 0);
                !v.is_empty()
            }
        });
        shard.sweep_at = (shard.buckets.len() * 2).max(1024);
    }
    Term::from_arc(node)
}

fn new_node(sort: Sort, kind: Kind) -> Arc<Node> {
    let id = super::ids::take(&NEXT_ID, &IDS, 1);
    Arc::new(Node { id, sort, kind, pinned: Default::default(), owner: super::handle::thread_tag() })
}

#[cfg(test)]
mod tests {
    use super::super::{Sort, Term};

    #[test]
    fn threads_building_the_same_terms_get_the_same_nodes() {
        let build =
            || (0..20_000).map(|i| Term::add(&Term::var("x", Sort::Int), &Term::int(i)).id()).collect::<Vec<u64>>();
        let keep: Vec<Term> = (0..20_000).map(|i| Term::add(&Term::var("x", Sort::Int), &Term::int(i))).collect();
        let a = std::thread::spawn(build);
        let b = std::thread::spawn(build);
        let (a, b) = (a.join().unwrap(), b.join().unwrap());
        assert_eq!(a, b);
        assert_eq!(a, keep.iter().map(Term::id).collect::<Vec<_>>());
    }
}
