//! Globals bound whenever a function runs (the `globals` fast path, session 7). The compiler
//! copies every global it reads into a temporary (`_t3 := g_agent_x; nx := _t3;`), a fifth
//! of what the Wumpus plans execute; copy propagation may read the global directly instead
//! only where reading it cannot fail, or an `undefined variable` check would move.
//!
//! A candidate is a name the top-level code mentions (only top-level code creates globals)
//! that no function body `unlet`s (the one instruction by which a function can unbind a
//! global: an assignment or `sym` in a function binds, a `let` binds in its own frame). Such
//! a global, once bound, stays bound while any function runs. It is bound in function `f`
//! if it is definitely bound at every call that can enter `f`: at `f`'s reachable calls in
//! the top-level code (a forward must-analysis: assignments, `let`s and `sym`s bind,
//! `unlet` may unbind, calls change nothing) and in every function calling `f` it is bound
//! in itself (a greatest fixed point over the call graph). By induction over the calls in
//! the order they happen, it is bound whenever `f` runs. The caller leaves out programs that
//! spawn concurrent branches (their reads of globals are the scheduler's footprints).

use super::flags::callee;
use super::{forward, Bits, FxHashSet, InstrKind, Name, Program};
use rustc_hash::FxHashMap;

/// The analysis' work bound over the call graph, in candidate words copied.
const MAX_WORK: usize = 50_000_000;

/// Per function (by index), the candidates bound whenever it runs; `None` if the analysis
/// did not settle in its bounds (then nothing may rely on it).
pub(super) fn globals(prog: &Program, top: &FxHashSet<Name>) -> Option<Vec<FxHashSet<Name>>> {
    let mut unbound_somewhere: FxHashSet<Name> = FxHashSet::default();
    for f in &prog.functions {
        for i in &f.body {
            if let InstrKind::Unlet(n) = &i.kind {
                unbound_somewhere.insert(*n);
            }
        }
    }
    let mut cands: Vec<Name> = top.iter().copied().filter(|n| !unbound_somewhere.contains(n)).collect();
    cands.sort_by_key(|n| n.0);
    let index: FxHashMap<Name, usize> = cands.iter().enumerate().map(|(k, n)| (*n, k)).collect();
    let words = cands.len().div_ceil(64).max(1);
    let set = |s: &mut Bits, n: Name, on: bool| {
        if let Some(&k) = index.get(&n) {
            if on {
                s[k / 64] |= 1 << (k % 64);
            } else {
                s[k / 64] &= !(1 << (k % 64));
            }
        }
    };
    let body = &prog.top;
    let transfer = |i: usize, s: &mut Bits| match &body[i].kind {
        InstrKind::Assign { dst, .. } | InstrKind::Sym(dst, _, _) => set(s, *dst, true),
        InstrKind::Unlet(n) => set(s, *n, false),
        _ => {}
    };
    let meet = super::intersect;
    let inn = forward(body, vec![0u64; words], words, &transfer, &meet)?;
    // Bound in `f`: every candidate at first (a function never called never runs), then
    // intersected with what holds at each call that can enter it.
    let nf = prog.functions.len();
    let mut bound: Vec<Bits> = vec![vec![u64::MAX; words]; nf];
    let mut work: Vec<usize> = Vec::new();
    for (i, ins) in body.iter().enumerate() {
        let Some(f) = callee(&ins.kind).filter(|f| *f < nf) else { continue };
        let Some(s) = &inn[i] else { continue };
        if meet(&mut bound[f], s) {
            work.push(f);
        }
    }
    let mut steps = 0usize;
    while let Some(g) = work.pop() {
        for ins in &prog.functions[g].body {
            let Some(f) = callee(&ins.kind) else { continue };
            steps += words;
            if steps > MAX_WORK {
                return None;
            }
            if f >= nf || f == g {
                continue;
            }
            let from = bound[g].clone();
            if meet(&mut bound[f], &from) {
                work.push(f);
            }
        }
    }
    Some(
        bound
            .iter()
            .map(|b| {
                cands.iter().enumerate().filter(|(k, _)| b[k / 64] >> (k % 64) & 1 == 1).map(|(_, n)| *n).collect()
            })
            .collect(),
    )
}
