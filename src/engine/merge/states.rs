//! The merge of two states that stand at the same join (same function, instruction, call
//! depth). The result's path condition is the common prefix of theirs conjoined with the
//! disjunction of the rest; each variable they differ in is `ite(rest of a, value in a,
//! value in b)`. The two rests are exclusive (they start with the two sides of a branch), so
//! under any model of the merged condition the merged state is exactly one of the two.

use super::{MergeMode, MergePlan};
use crate::engine::state::{Env, State};
use crate::engine::value::Value;
use crate::ipvl::{FuncId, Name};
use crate::solver::PathCond;
use crate::term::Term;
use std::sync::Arc;

/// Why two states were not merged (for the statistics and the tests).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Declined {
    /// They are not at the same place, or one is inside a concurrent form, or their call
    /// stacks differ.
    Position,
    /// They executed `sym`s a different number of times.
    Syms,
    /// A variable is bound in one and not the other, or to binding stacks of other depths.
    Shape,
    /// They differ in a value that has no `ite` form (a list, symbol or designator, values of
    /// two types) or that may reach an operation needing it concrete.
    Value,
    /// `--merge auto`: they differ in a variable that feeds a branch condition.
    Feeds,
}

/// The variable a merge was declined for: its name and whether it is a binding of the frame
/// (the function's, or at top level the globals) or of the other map. A pair declined for a
/// variable is declined again while that variable still stops it ([`declined_for`]).
pub type Witness = (Name, bool);

/// `a` and `b` as one state, or why not. `a`'s identity, model and step count (the larger
/// of both) are kept.
pub fn merge(a: &State, b: &State, mode: MergeMode, plan: &MergePlan) -> Result<State, Declined> {
    merge_why(a, b, mode, plan).map_err(|(d, _)| d)
}

/// [`merge`], also naming the variable that stopped it (for a decline of `Shape`, `Value` or
/// `Feeds`).
pub fn merge_why(
    a: &State,
    b: &State,
    mode: MergeMode,
    plan: &MergePlan,
) -> Result<State, (Declined, Option<Witness>)> {
    if mode == MergeMode::Off
        || a.func != b.func
        || a.ip != b.ip
        || a.depth != b.depth
        || a.sched.is_some()
        || b.sched.is_some()
        || !a.frames.same(&b.frames)
    {
        return Err((Declined::Position, None));
    }
    if a.sym_counts != b.sym_counts {
        return Err((Declined::Syms, None));
    }
    let (func, ip) = (a.func, a.ip);
    // `frame`: a binding of the function's frame (at top level, `globals` is the frame).
    let allow = |n: Name, frame: bool| allowed(plan, mode, func, n, frame);
    let in_frame = func.is_some();
    let frame_live = |n: Name| plan.live(func, ip, n, in_frame);
    let top_live = |n: Name| plan.live(func, ip, n, !in_frame);
    // Both maps are checked before anything is built: a decline costs no `ite`.
    let no = |(d, n): (Declined, Name), frame| (d, Some((n, frame)));
    check_env(&a.env, &b.env, &|n| allow(n, in_frame), &frame_live).map_err(|e| no(e, true))?;
    check_env(&a.globals, &b.globals, &|n| allow(n, !in_frame), &top_live).map_err(|e| no(e, false))?;
    let (prefix, ra, rb) = split(&a.pc, &b.pc);
    let ca = conj(&ra);
    let cb = conj(&rb);
    let env = merge_env(&a.env, &b.env, &ca, &|n| allow(n, in_frame), &frame_live).map_err(|e| no(e, true))?;
    let globals =
        merge_env(&a.globals, &b.globals, &ca, &|n| allow(n, !in_frame), &top_live).map_err(|e| no(e, false))?;
    let mut m = a.clone();
    m.env = env;
    m.globals = globals;
    m.pc = prefix.and(Term::or(&ca, &cb));
    m.steps = a.steps.max(b.steps);
    // A violation's trace is the one of the path its counterexample takes.
    m.trace = crate::engine::state::Trace::choice(&ca, &a.trace, &b.trace);
    // What both paths know holds on either.
    m.known = a.known.clone().intersection(b.known.clone());
    Ok(m)
}

/// The common prefix of two path conditions (by shared nodes) and the constraints after it
/// on each side, newest first.
pub fn split(a: &PathCond, b: &PathCond) -> (PathCond, Vec<Term>, Vec<Term>) {
    let (mut x, mut y) = (a.clone(), b.clone());
    let (mut rx, mut ry) = (Vec::new(), Vec::new());
    let pop = |p: &mut PathCond, r: &mut Vec<Term>| {
        let next = p.split_last().map(|(c, rest)| (c.clone(), rest.clone()));
        if let Some((c, rest)) = next {
            r.push(c);
            *p = rest;
        }
    };
    while x.len() > y.len() {
        pop(&mut x, &mut rx);
    }
    while y.len() > x.len() {
        pop(&mut y, &mut ry);
    }
    // Equal lengths: step both back until they share a node (at the latest, the empty one).
    while x.node_id() != y.node_id() && !x.is_empty() {
        pop(&mut x, &mut rx);
        pop(&mut y, &mut ry);
    }
    (x, rx, ry)
}

fn conj(cs: &[Term]) -> Term {
    cs.iter().fold(Term::bool(true), |acc, c| Term::and(&acc, c))
}

/// Values equal as the engine compares them for merging: scalars by term (terms are
/// hash-consed), symbols by name, lists and designators only by identity (a list's identity
/// is part of its value once lists have cells: two equal-looking lists are not merged).
fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Scalar(x), Value::Scalar(y)) => x == y,
        (Value::Float(x, f), Value::Float(y, g)) => x == y && f == g,
        (Value::Char(x), Value::Char(y)) => x == y,
        (Value::Symbol(x), Value::Symbol(y)) => x == y,
        (Value::List(x), Value::List(y)) => x.ptr_eq(y),
        (Value::Desig(x), Value::Desig(y)) => Arc::ptr_eq(x, y),
        _ => false,
    }
}

/// `ite(c, a, b)` for two scalars of one sort, two floats of one format, or two characters
/// (a character is its Int code term, so an ite of codes is one); no other values have an
/// `ite` form (a float and a rational are not merged: whether a number is a float is
/// concrete, never a term).
fn ite(c: &Term, a: &Value, b: &Value) -> Option<Value> {
    match (a, b) {
        (Value::Scalar(x), Value::Scalar(y)) if x.sort() == y.sort() => Some(Value::Scalar(Term::ite(c, x, y))),
        (Value::Float(x, f), Value::Float(y, g)) if f == g => Some(Value::Float(Term::ite(c, x, y), *f)),
        (Value::Char(x), Value::Char(y)) => Some(Value::Char(Term::ite(c, x, y))),
        _ => None,
    }
}

/// One variable map from `a`'s and `b`'s. A variable dead at the join (`live` false) keeps
/// `a`'s binding, or `b`'s if `a` has none: nothing reads it before it is assigned again.
fn merge_env(
    a: &Env,
    b: &Env,
    c: &Term,
    allow: &dyn Fn(Name) -> Result<(), Declined>,
    live: &dyn Fn(Name) -> bool,
) -> Result<Env, (Declined, Name)> {
    if a.same(b) {
        return Ok(a.clone());
    }
    let mut out = a.clone();
    for n in b.names() {
        if !a.has(n) {
            if live(n) {
                return Err((Declined::Shape, n));
            }
            let levels = b.levels(n).unwrap_or_default().into_iter().cloned().collect();
            out.set_levels(n, levels);
        }
    }
    for n in a.names() {
        let (Some(la), Some(lb)) = (a.levels(n), b.levels(n)) else {
            if live(n) {
                return Err((Declined::Shape, n));
            }
            continue;
        };
        if !live(n) {
            continue;
        }
        if la.len() != lb.len() {
            return Err((Declined::Shape, n));
        }
        if la.iter().zip(&lb).all(|(x, y)| same(x, y)) {
            continue;
        }
        allow(n).map_err(|d| (d, n))?;
        let mut levels = Vec::with_capacity(la.len());
        for (x, y) in la.iter().zip(&lb) {
            levels.push(if same(x, y) { (*x).clone() } else { ite(c, x, y).ok_or((Declined::Value, n))? });
        }
        out.set_levels(n, levels);
    }
    Ok(out)
}

/// The checks of [`merge_env`] without building anything: `Err` exactly when it would decline
/// (it visits the same variables, with the same tests, and stops at the first failure).
fn check_env(
    a: &Env,
    b: &Env,
    allow: &dyn Fn(Name) -> Result<(), Declined>,
    live: &dyn Fn(Name) -> bool,
) -> Result<(), (Declined, Name)> {
    if a.same(b) {
        return Ok(());
    }
    for n in b.names() {
        if !a.has(n) && live(n) {
            return Err((Declined::Shape, n));
        }
    }
    for n in a.names() {
        check_var(a, b, n, allow, live)?;
    }
    Ok(())
}

/// Whether variable `n` alone stops the merge of `a`'s and `b`'s maps (`n` bound in `a`).
fn check_var(
    a: &Env,
    b: &Env,
    n: Name,
    allow: &dyn Fn(Name) -> Result<(), Declined>,
    live: &dyn Fn(Name) -> bool,
) -> Result<(), (Declined, Name)> {
    let (Some(la), Some(lb)) = (a.levels(n), b.levels(n)) else {
        return if live(n) { Err((Declined::Shape, n)) } else { Ok(()) };
    };
    if !live(n) || la.len() == lb.len() && la.iter().zip(&lb).all(|(x, y)| same(x, y)) {
        return Ok(());
    }
    if la.len() != lb.len() {
        return Err((Declined::Shape, n));
    }
    allow(n).map_err(|d| (d, n))?;
    if la.iter().zip(&lb).any(|(x, y)| !same(x, y) && !has_ite(x, y)) {
        return Err((Declined::Value, n));
    }
    Ok(())
}

fn has_ite(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Scalar(x), Value::Scalar(y)) => x.sort() == y.sort(),
        (Value::Float(_, f), Value::Float(_, g)) => f == g,
        (Value::Char(_), Value::Char(_)) => true,
        _ => false,
    }
}

/// Whether the variable `w` that stopped an earlier merge of `a` and `b` still stops it, at
/// their current position: then [`merge`] would decline too (it declines when any one live
/// variable does), so the whole comparison can be skipped. `false` says nothing.
pub fn declined_for(a: &State, b: &State, mode: MergeMode, plan: &MergePlan, w: Witness) -> bool {
    if mode == MergeMode::Off || a.func != b.func || a.ip != b.ip || a.depth != b.depth {
        return false;
    }
    let (n, env_map) = w;
    let (func, ip) = (a.func, a.ip);
    let in_frame = func.is_some();
    // As in `merge_why`: `env` is checked with the frame flag `in_frame`, `globals` with
    // `!in_frame` (at top level the globals are the frame).
    let (ea, eb, flag) = if env_map { (&a.env, &b.env, in_frame) } else { (&a.globals, &b.globals, !in_frame) };
    let allow = |m: Name| allowed(plan, mode, func, m, flag);
    let live = |m: Name| plan.live(func, ip, m, flag);
    if !ea.has(n) {
        return eb.has(n) && live(n);
    }
    check_var(ea, eb, n, &allow, &live).is_err()
}

/// Whether variable `n` (a binding of the frame when `frame`) may differ in a merge: not when
/// it reaches a built-in needing a concrete value, nor, with `auto`, when it feeds a branch.
fn allowed(plan: &MergePlan, mode: MergeMode, func: Option<FuncId>, n: Name, frame: bool) -> Result<(), Declined> {
    if plan.needs_concrete(func, n, frame) {
        Err(Declined::Value)
    } else if mode == MergeMode::Auto && plan.feeds_branch(func, n, frame) {
        Err(Declined::Feeds)
    } else {
        Ok(())
    }
}

/// A key two states at one join share whenever they may merge: a hash of the live variables
/// that may not differ ([`allowed`] refuses them), each with its binding stack as [`same`]
/// compares it. Two states whose keys differ differ in such a variable (or one has it and the
/// other not), so [`merge`] declines them; equal keys say nothing. Values `same` compares by
/// identity (lists, designators) and characters count by kind only, which keeps the key
/// coarser than `same`, never finer. Combined by addition, so the maps' order does not matter.
pub fn decider_key(s: &State, mode: MergeMode, plan: &MergePlan) -> u64 {
    use std::hash::{Hash, Hasher};
    let (func, ip) = (s.func, s.ip);
    let in_frame = func.is_some();
    let mut key = 0u64;
    for (env, flag) in [(&s.env, in_frame), (&s.globals, !in_frame)] {
        for n in env.names() {
            if !plan.live(func, ip, n, flag) || allowed(plan, mode, func, n, flag).is_ok() {
                continue;
            }
            let Some(levels) = env.levels(n) else { continue };
            let mut h = rustc_hash::FxHasher::default();
            (n, flag, levels.len()).hash(&mut h);
            for v in levels {
                match v {
                    Value::Scalar(t) => (0u8, t).hash(&mut h),
                    Value::Float(t, f) => (1u8, t, f).hash(&mut h),
                    Value::Symbol(x) => (2u8, x).hash(&mut h),
                    Value::Char(_) => 3u8.hash(&mut h),
                    Value::List(_) => 4u8.hash(&mut h),
                    Value::Desig(_) => 5u8.hash(&mut h),
                }
            }
            key = key.wrapping_add(h.finish());
        }
    }
    key
}
