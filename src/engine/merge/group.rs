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

use super::states;
use super::{MergeMode, MergePlan};
use crate::engine::observer::PathId;
use crate::engine::state::State;
use rustc_hash::FxHashMap;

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
    'next: for s in group {
        for o in out.iter_mut() {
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
        out.push(s);
    }
    out
}
