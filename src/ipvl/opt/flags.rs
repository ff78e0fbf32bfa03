//! Settled flags (issue 11): a global that is `true` whenever any function runs, tested by
//! `if` in function bodies. The compiler's bound flags are such globals: a special variable
//! that may be unbound is read as `if _G_x goto ok; _t := _U_x; ok: _t := g_x;` (the read of
//! the never-bound `_U_x` reports `undefined variable`), and a `defvar` at top level sets
//! `_G_x := true` before the plan calls anything. Once it is known to be true at every call,
//! the test in a function is a `goto` and the error branch unreachable (the other passes
//! then drop it).
//!
//! A candidate `F` is a name that function bodies write only as `F := true` (no other
//! assignment, `let`, `unlet` or `sym` of it; no parameter is named `F`: `setq` of a special
//! variable sets its flag again). It is settled in function `f` if it is definitely `true`
//! at every call that can enter `f`: at `f`'s reachable calls in the top-level code (a
//! forward must-analysis of each candidate's constant Boolean value over the top-level body,
//! with `if F goto` refining its two edges: a condition is a Boolean, the jump is taken iff
//! it is `true`), and in every function calling `f` it is settled in itself (a greatest
//! fixed point over the call graph). By induction over the calls in the order they happen,
//! `F` is `true` whenever `f` is entered, and stays so while `f` runs (functions only set it
//! to `true`; the top-level code waits): every `if F goto l` in `f` jumps.
//! Programs that spawn concurrent branches are left alone (branch tasks are scheduled, and
//! their reads of globals are part of the scheduler's footprints).

use super::{Expr, InstrKind, Name, Operand, Program};
use rustc_hash::FxHashMap;

/// A candidate's value before an instruction: unknown, or a known Boolean.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum V {
    Unknown,
    Known(bool),
}

/// The analysis' work bound, in candidate values copied: an instruction's state changes at
/// most once per candidate after its first visit, so this is loose for real programs.
const MAX_WORK: usize = 50_000_000;

/// Rewrites `if F goto l` in function bodies to `goto l` for every settled `F`; true if any
/// changed.
pub(super) fn settle(prog: &mut Program) -> bool {
    let candidates = candidates(prog);
    if candidates.is_empty() {
        return false;
    }
    let Some(unsettled) = unsettled(prog, &candidates) else { return false };
    let mut changed = false;
    for (f, open) in prog.functions.iter_mut().zip(&unsettled) {
        for i in f.body.iter_mut() {
            if let InstrKind::If { cond: Operand::Var(n), label, target } = &i.kind {
                if candidates.get(n).is_some_and(|k| !open[*k]) {
                    i.kind = InstrKind::Goto { label: *label, target: *target };
                    changed = true;
                }
            }
        }
    }
    changed
}

/// The names tested by an `if` in some function body that functions write only as `true`,
/// each with its index in the analysis state.
fn candidates(prog: &Program) -> FxHashMap<Name, usize> {
    let mut tested: Vec<Name> = Vec::new();
    let mut written: rustc_hash::FxHashSet<Name> = Default::default();
    for f in &prog.functions {
        written.extend(f.params.iter().copied());
        for i in &f.body {
            match &i.kind {
                InstrKind::If { cond: Operand::Var(n), .. } => tested.push(*n),
                // Setting a flag again (`setq` of a special variable) keeps it true.
                InstrKind::Assign { expr: Expr::Operand(Operand::Bool(true)), is_let: false, .. } => {}
                InstrKind::Assign { dst, .. } | InstrKind::Unlet(dst) | InstrKind::Sym(dst, _, _) => {
                    written.insert(*dst);
                }
                _ => {}
            }
        }
    }
    let mut out = FxHashMap::default();
    for n in tested {
        if !written.contains(&n) && !out.contains_key(&n) {
            let k = out.len();
            out.insert(n, k);
        }
    }
    out
}

/// Per function and candidate, whether the candidate may be other than `true` in it; `None`
/// if the analysis did not settle in its bound.
fn unsettled(prog: &Program, cand: &FxHashMap<Name, usize>) -> Option<Vec<Vec<bool>>> {
    let body = &prog.top;
    let n = body.len();
    let mut inn: Vec<Option<Vec<V>>> = vec![None; n];
    if n == 0 {
        // No top-level code: no function ever runs.
        return Some(vec![vec![false; cand.len()]; prog.functions.len()]);
    }
    inn[0] = Some(vec![V::Unknown; cand.len()]);
    let mut work = vec![0usize];
    let mut budget = MAX_WORK / cand.len().max(1);
    let flow = |t: usize, s: Vec<V>, inn: &mut Vec<Option<Vec<V>>>, work: &mut Vec<usize>| {
        if t >= n {
            return;
        }
        let changed = match &mut inn[t] {
            None => {
                inn[t] = Some(s);
                true
            }
            Some(x) => {
                let mut c = false;
                for (a, b) in x.iter_mut().zip(&s) {
                    if *a != *b && *a != V::Unknown {
                        *a = V::Unknown;
                        c = true;
                    }
                }
                c
            }
        };
        if changed {
            work.push(t);
        }
    };
    while let Some(i) = work.pop() {
        budget = budget.checked_sub(1)?;
        let Some(mut s) = inn[i].clone() else { continue };
        match &body[i].kind {
            // First: a call may also assign its result (the next arm's case) to a candidate.
            InstrKind::Call(c) | InstrKind::Assign { expr: Expr::Call(c), .. } if c.target.is_some() => {
                // The function may set a candidate (to `true`, the only value functions write).
                for v in s.iter_mut() {
                    if *v != V::Known(true) {
                        *v = V::Unknown;
                    }
                }
                if let InstrKind::Assign { dst, .. } = &body[i].kind {
                    if let Some(&k) = cand.get(dst) {
                        s[k] = V::Unknown;
                    }
                }
                flow(i + 1, s, &mut inn, &mut work);
            }
            InstrKind::Assign { dst, expr, .. } => {
                if let Some(&k) = cand.get(dst) {
                    s[k] = match expr {
                        Expr::Operand(Operand::Bool(b)) => V::Known(*b),
                        _ => V::Unknown,
                    };
                }
                flow(i + 1, s, &mut inn, &mut work);
            }
            InstrKind::Unlet(d) | InstrKind::Sym(d, _, _) => {
                if let Some(&k) = cand.get(d) {
                    s[k] = V::Unknown;
                }
                flow(i + 1, s, &mut inn, &mut work);
            }
            InstrKind::If { cond, target, .. } => {
                // The edge a known value rules out is not taken (a defvar's test, once its
                // flag is set, falls through never).
                let known = match cond {
                    Operand::Var(c) => cand.get(c).map(|&k| (k, s[k])),
                    _ => None,
                };
                let mut taken = s.clone();
                if let Some((k, _)) = known {
                    taken[k] = V::Known(true);
                    s[k] = V::Known(false);
                }
                if !matches!(known, Some((_, V::Known(false)))) {
                    flow(*target, taken, &mut inn, &mut work);
                }
                if !matches!(known, Some((_, V::Known(true)))) {
                    flow(i + 1, s, &mut inn, &mut work);
                }
            }
            InstrKind::Goto { target, .. } => flow(*target, s, &mut inn, &mut work),
            InstrKind::Return(_) => {}
            _ => flow(i + 1, s, &mut inn, &mut work),
        }
    }
    // Not settled in function `f` (`unsettled[f][k]`): candidate `k` may be other than `true`
    // at a call of `f` in the top-level code (reachable there), or at any call of `f` in a
    // function where it is not settled. (A call of a built-in or of an unknown function runs
    // no function body.) Functions only set candidates to `true`, so a candidate true when a
    // function is entered stays true until it returns, in it and in what it calls.
    let nf = prog.functions.len();
    let mut unsettled: Vec<Vec<bool>> = vec![vec![false; cand.len()]; nf];
    let mut work: Vec<usize> = Vec::new();
    for (i, ins) in body.iter().enumerate() {
        let Some(f) = callee(&ins.kind).filter(|f| *f < nf) else { continue };
        let Some(s) = &inn[i] else { continue };
        for (k, v) in s.iter().enumerate() {
            if *v != V::Known(true) && !unsettled[f][k] {
                unsettled[f][k] = true;
                work.push(f);
            }
        }
    }
    let mut steps = 0usize;
    while let Some(g) = work.pop() {
        for ins in &prog.functions[g].body {
            let Some(f) = callee(&ins.kind) else { continue };
            steps += cand.len();
            if steps > MAX_WORK {
                return None;
            }
            if f >= nf || f == g {
                continue;
            }
            let from = unsettled[g].clone();
            let mut grew = false;
            for (to, open) in unsettled[f].iter_mut().zip(from) {
                if open && !*to {
                    *to = true;
                    grew = true;
                }
            }
            if grew {
                work.push(f);
            }
        }
    }
    Some(unsettled)
}

/// The function an instruction calls, if it calls one (by index; `None` for built-ins).
pub(super) fn callee(k: &InstrKind) -> Option<usize> {
    match k {
        InstrKind::Call(c) | InstrKind::Assign { expr: Expr::Call(c), .. } => c.target,
        _ => None,
    }
}
