//! Merging a group of states that met at a join, without working out the same decline twice.
//!
//! Why: a `case` or `cond` of K clauses forks K times, and every fork's join is the form's end.
//! States that do not merge at the innermost join go on to the next one, where each used to be
//! compared with every other again, the whole of both states each time: K³/6 comparisons
//! (hunt6 001: 200 clauses, 1.35 M declined merges, 51 s against 0.15 s with `--merge off`).
//! Now each declined pair remembers the variable that stopped it ([`states::Witness`]); the next
//! comparison of the pair tests that variable first ([`states::declined_for`]), and if it still
//! stops the merge the pair is declined without looking further. That test is one of the
//! checks `merge` makes (it declines when any live variable does), so what merges, and every
//! verdict, is exactly as before; only the work of a repeated decline changes.
//!
//! The memo still leaves K² pair tests at each of K joins (hunt8 002: a 401-clause `cond`, 29 s
//! against 0.2 s unmerged). In a large group, a pair is tested only when both states hash alike
//! on the variables that may not differ ([`states::decider_key`]); different keys decline for
//! sure, and are counted as quick declines.

use super::states;
use super::{MergeMode, MergePlan};
use crate::engine::observer::PathId;
use crate::engine::state::State;
use rustc_hash::FxHashMap;

/// Groups of this many states or more compare only pairs with equal decider keys.
const KEYED_FROM: usize = 16;

/// Pairs remembered before the memory is dropped (it only saves work).
const MAX_ENTRIES: usize = 1 << 16;

/// The variable that stopped the last merge of each pair of states (by path id).
#[derive(Default)]
pub struct Declines {
    witness: FxHashMap<(PathId, PathId), states::Witness>,
}

/// What merging a group did (for the run's statistics).
#[derive(Default)]
pub struct GroupStats {
    pub merges: u64,
    /// Pairs not merged (`merges_declined`), counting the quick declines too.
    pub declined: u64,
    /// Of those, the ones decided by the remembered variable alone (`merges_skipped`).
    pub quick: u64,
}

/// Merges what it can of `group`: each state into the first earlier result that accepts it.
/// Returns the states that go on; `merged_away` is told each state merged into another.
pub fn merge_group(
    group: Vec<State>,
    mode: MergeMode,
    plan: &MergePlan,
    memo: &mut Declines,
    stats: &mut GroupStats,
    mut merged_away: impl FnMut(PathId),
) -> Vec<State> {
    if memo.witness.len() > MAX_ENTRIES {
        memo.witness.clear();
    }
    let mut out: Vec<State> = Vec::with_capacity(group.len());
    // A large group (a `cond` of K tests, hunt8 002: each join holds the states of every
    // clause so far) compares a pair only when their decider keys agree: the other pairs
    // decline for sure, so what merges is the same, without K² comparisons at each of K joins.
    let keyed = group.len() >= KEYED_FROM;
    let mut keys: Vec<u64> = Vec::new();
    'next: for s in group {
        let sk = if keyed { states::decider_key(&s, mode, plan) } else { 0 };
        for (i, o) in out.iter_mut().enumerate() {
            if keyed && keys[i] != sk {
                stats.declined += 1;
                stats.quick += 1;
                continue;
            }
            let key = (o.id, s.id);
            if let Some(&w) = memo.witness.get(&key) {
                if states::declined_for(o, &s, mode, plan, w) {
                    stats.declined += 1;
                    stats.quick += 1;
                    continue;
                }
            }
            match states::merge_why(o, &s, mode, plan) {
                Ok(m) => {
                    *o = m;
                    if keyed {
                        keys[i] = states::decider_key(o, mode, plan);
                    }
                    stats.merges += 1;
                    merged_away(s.id);
                    continue 'next;
                }
                Err((_, w)) => {
                    stats.declined += 1;
                    match w {
                        Some(w) => memo.witness.insert(key, w),
                        None => memo.witness.remove(&key),
                    };
                }
            }
        }
        keys.push(sk);
        out.push(s);
    }
    out
}
