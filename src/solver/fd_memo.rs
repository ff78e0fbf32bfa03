//! The fd layer's memo of blocks' tuples. Along a path and across sibling paths most of a
//! query's blocks have the same members, intervals and inside conjuncts as at the previous
//! query (a new constraint is about one pit, or between blocks), and enumerating them anew
//! was most of the layer's set-up (about 4 000 evaluations a query on Column-wise 6×6/5).
//! The key is exact — member variables, their intervals, the inside conjuncts' term ids in
//! the order they are evaluated — so a hit gives what the enumeration would: the same tuples,
//! the same conjuncts marked as having removed one (the core), the same undefinedness and the
//! same count of evaluations against the budget. Term ids are never reused, so an entry of
//! dead terms never matches.

use rustc_hash::FxHashMap;
use std::sync::Arc;

/// Above this many entries the memo starts over (an entry holds up to 1 024 tuples).
const MAX_ENTRIES: usize = 20_000;

/// A block's enumeration.
pub struct BlockTuples {
    /// One value per member, tuple after tuple.
    pub tuples: Vec<i64>,
    /// Positions (in the block's inside conjuncts) of the conjuncts that removed a tuple.
    pub used: Vec<usize>,
    /// Some conjunct was undefined on some tuple (the tuple was left out).
    pub incomplete: bool,
    /// Evaluations the enumeration cost.
    pub evals: u64,
}

#[derive(Default)]
pub struct BlockMemo {
    map: FxHashMap<Vec<i64>, Arc<BlockTuples>>,
}

impl BlockMemo {
    pub fn get(&self, key: &[i64]) -> Option<Arc<BlockTuples>> {
        self.map.get(key).cloned()
    }

    pub fn insert(&mut self, key: Vec<i64>, t: Arc<BlockTuples>) {
        if self.map.len() >= MAX_ENTRIES {
            self.map.clear();
        }
        self.map.insert(key, t);
    }
}
