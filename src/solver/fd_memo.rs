//! The fd layer's memo of blocks' tuples. Along a path and across sibling paths a query's
//! blocks are filtered by the conjuncts of the previous query's path and a few more (each
//! visited room adds "no pit here" to every pit's block), and enumerating them anew was most
//! of the layer's set-up (about 4 000 evaluations a query on Column-wise 6×6/5). So the
//! tuples left after a block's path conjuncts (oldest first) are kept per block — member
//! variables and their intervals — and a longer path starts from the entry whose conjuncts
//! are the longest prefix of its own: filtering in order, a tuple a prefix removed was
//! removed by the same first false conjunct, so the result (tuples, the conjuncts that
//! removed one for the core, undefinedness, and the count of evaluations a full enumeration
//! would spend, which the budget counts) is the full enumeration's. Term ids are never
//! reused, so an entry of dead terms never matches.

use super::fd::Conjunct;
use rustc_hash::FxHashMap;
use std::collections::VecDeque;
use std::sync::Arc;

/// Above this many entries the memo starts over (an entry holds up to 1 024 tuples).
const MAX_ENTRIES: usize = 20_000;
/// Entries kept per block (newest first): the current path's and its recent siblings'.
const PER_BLOCK: usize = 8;

/// A block's tuples after some conjuncts.
pub struct BlockTuples {
    /// One value per member, tuple after tuple.
    pub tuples: Vec<i64>,
    /// Positions (in the block's inside conjuncts) of the conjuncts that removed a tuple.
    pub used: Vec<usize>,
    /// Some conjunct was undefined on some tuple (the tuple was left out).
    pub incomplete: bool,
    /// Evaluations an enumeration from scratch costs.
    pub evals: u64,
}

/// A block's entries, newest first: the conjuncts' ids (oldest first) and the tuples after them.
type Entries = VecDeque<(Vec<u64>, Arc<BlockTuples>)>;

#[derive(Default)]
pub struct BlockMemo {
    /// Members and intervals → (the conjuncts' ids, oldest first; the tuples after them).
    map: FxHashMap<Vec<i64>, Entries>,
    entries: usize,
}

impl BlockMemo {
    /// The entry for block `key` whose conjuncts are the longest prefix of `ids`, with its length.
    pub fn longest_prefix(&self, key: &[i64], ids: &[u64]) -> Option<(usize, Arc<BlockTuples>)> {
        let es = self.map.get(key)?;
        es.iter()
            .filter(|(e, _)| e.len() <= ids.len() && ids[..e.len()] == e[..])
            .max_by_key(|(e, _)| e.len())
            .map(|(e, bt)| (e.len(), bt.clone()))
    }

    pub fn insert(&mut self, key: Vec<i64>, ids: Vec<u64>, t: Arc<BlockTuples>) {
        if self.entries >= MAX_ENTRIES {
            self.map.clear();
            self.entries = 0;
        }
        let es = self.map.entry(key).or_default();
        es.push_front((ids, t));
        self.entries += 1;
        if es.len() > PER_BLOCK {
            es.truncate(PER_BLOCK);
            self.entries -= 1;
        }
    }
}

/// Buffers for [`filter_block`].
pub struct Scratch {
    pub cur: Vec<i64>,
    pub buf: Vec<i64>,
    pub regs: Vec<i64>,
    pub tuples: Vec<i64>,
}

/// The tuples of `base` (else of the members' intervals, odometer order; at most `MAX_BLOCK`)
/// on which the conjuncts `ks[range]` hold, with the positions in `ks` of the conjuncts that
/// removed one (the first false on each removed tuple) added to `base`'s. When `base` is the
/// result for `ks[..range.start]`, this is the result of filtering every tuple by `ks[..range.end]`
/// in order, its count of evaluations included (one per tuple, one per conjunct evaluated on
/// it); `None` past `budget` of them.
pub(super) fn filter_block(
    members: &[usize],
    ranges: &[(i64, u64)],
    ks: &[(usize, &Conjunct, Vec<usize>)],
    base: Option<&BlockTuples>,
    range: std::ops::Range<usize>,
    budget: u64,
    sc: &mut Scratch,
) -> Option<BlockTuples> {
    let w = members.len().max(1);
    sc.tuples.clear();
    let mut out = match base {
        Some(b) => {
            sc.tuples.extend_from_slice(&b.tuples);
            BlockTuples { tuples: Vec::new(), used: b.used.clone(), incomplete: b.incomplete, evals: b.evals }
        }
        None => {
            let mut t: Vec<u64> = vec![0; members.len()];
            'tuples: loop {
                sc.tuples.extend(members.iter().enumerate().map(|(j, &i)| ranges[i].0 + t[j] as i64));
                let mut j = 0;
                loop {
                    if j == members.len() {
                        break 'tuples;
                    }
                    t[j] += 1;
                    if t[j] < ranges[members[j]].1 {
                        break;
                    }
                    t[j] = 0;
                    j += 1;
                }
            }
            BlockTuples { tuples: Vec::new(), used: Vec::new(), incomplete: false, evals: (sc.tuples.len() / w) as u64 }
        }
    };
    if out.evals > budget {
        return None;
    }
    let mut used = vec![false; ks.len()];
    let all = std::mem::take(&mut sc.tuples);
    for tuple in all.chunks(w) {
        for (&i, &x) in members.iter().zip(tuple) {
            sc.cur[i] = x;
        }
        let mut keep = true;
        for j in range.clone() {
            let (_, k, s) = &ks[j];
            out.evals += 1;
            sc.buf.clear();
            sc.buf.extend(s.iter().map(|&i| sc.cur[i]));
            match k.eval.eval(&sc.buf, &mut sc.regs) {
                Some(true) => {}
                Some(false) => (keep, used[j]) = (false, true),
                None => (keep, out.incomplete) = (false, true),
            }
            if !keep {
                break;
            }
        }
        if out.evals > budget {
            return None;
        }
        if keep {
            out.tuples.extend_from_slice(tuple);
        }
    }
    sc.tuples = all;
    out.used.extend(range.filter(|&j| used[j]));
    Some(out)
}
