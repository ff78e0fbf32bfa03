//! Names that only ever hold numbers (the `numbers` fast path, session 9, issue 11). The
//! compiler guards arithmetic with type checks: `(= *bx* x)` reads `check_number(g_bx, "=")`,
//! `(< nx 0)` in an `or` first tests `numberp(nx)` — a tenth of what the Wumpus plans execute,
//! on values that are always integers (`*agent-x*`, `*bx*`, `nx`).
//!
//! A name is *numeric* in function `f` if every value it can hold while `f` runs is a number
//! (`Value::is_number`). Values reach a name only through the program's own definitions: an
//! assignment or `let` (of an operand, an operator, a built-in's or a user function's
//! result) and `sym`; a call binds its callee's parameters; the engine itself writes only the
//! compiler's throw flags and the unwinding count (`interp/par.rs`, `sched.rs`); merging
//! makes an `ite` of two numbers, a number; a destructive list write replaces lists only. A
//! definition *yields a number* if it is a numeric constant, a copy of a numeric name, `-`,
//! `+ - * / div mod` (each a type error, ending the path, unless its operands are numbers,
//! and then a number), `check_number` (its argument, or a violation), or `sym` of an `int`
//! or `real`.
//!
//! - A name the top-level code never mentions is never a global (only top-level code creates
//!   globals): its values in `f`'s frames come from `f`'s definitions alone, so it is
//!   numeric in `f` unless it is a parameter or one of them may not yield a number.
//! - A name the top-level code mentions is numeric in `f` if every function's definition of
//!   it yields a number (`written`) and it holds a number or is unbound at every call that
//!   can enter `f` (`entry`): a forward analysis of the top-level code — where a call may
//!   change only what its callee and the callee's callees write, `written` names to numbers,
//!   and an `if` on a flag known to be `true` or `false` takes only that edge (a `defvar`'s
//!   `if _G_x goto bound` while `_G_x` is still the `false` it was declared with) — met at
//!   each call and along the call graph, as in `bound.rs`.
//!
//! The two parts assume each other (a copy `g := h` in `f` yields a number if `h` is numeric
//! in `f`); their greatest fixed point is computed. By induction over the steps of a run,
//! a name numeric in `f` holds a number whenever `f` reads it: at `f`'s entry by `entry`,
//! and every write while `f` runs (by `f` or its callees) stores a number.
//!
//! Then, in `f`, `d := check_number(x, "op")` of a numeric `x` is the copy `d := x` (both read
//! `x`, reporting the same `undefined variable` if it is unbound), and `d := numberp(x)` of a
//! numeric `x` that is certainly bound there is `d := true`: a global bound whenever `f` runs
//! (`bound.rs`), or a name only `f`'s frame holds (not mentioned by the top level, not a
//! parameter, never `let`, `unlet` or `sym`) assigned on every path from `f`'s entry.
//! Constant `and`, `or`, `not` and `if` are then folded (`fold`), and the other passes drop
//! what became dead or unreachable. Programs that spawn concurrent branches are left alone,
//! as by the other global passes.

use super::{forward, Bits, Expr, FxHashSet, Instr, InstrKind, Name, Operand, Program};
use crate::ipvl::{BinOp, SymType, UnOp};
use rustc_hash::FxHashMap;

/// The analysis' work bound, in definitions checked and state words copied; past it no
/// name is numeric.
const MAX_WORK: usize = 50_000_000;

/// Which names are numeric where. A name the top-level code never mentions is never a
/// global (only top-level code creates globals), so its values in a frame of function `f`
/// come only from `f`'s own definitions: such a name is one variable per function. A name
/// the top-level code mentions (a global, or a temporary the top level shares) is one
/// variable for the whole program, numeric in `f` if every function writes only numbers to
/// it and it holds a number (or is unbound) at every call that can enter `f`.
pub(super) struct Numeric<'a> {
    top: &'a FxHashSet<Name>,
    /// The top-level names' index (in name order).
    index: FxHashMap<Name, usize>,
    /// Per top-level name: every function's definition of it yields a number.
    written: Vec<bool>,
    /// Per function: the top-level names that hold a number (or are unbound) whenever it is
    /// entered.
    entry: Vec<Bits>,
    /// `(k, n)`: the non-top-level name `n` in function `k`'s frames is not numeric.
    local_not: FxHashSet<(usize, u32)>,
    /// The engine's own names (never numeric).
    engine: FxHashSet<Name>,
}

impl Numeric<'_> {
    /// Whether `n`, read in function `f`, holds only numbers.
    pub(super) fn is(&self, f: usize, n: Name) -> bool {
        if self.engine.contains(&n) {
            return false;
        }
        match self.index.get(&n) {
            Some(&i) => self.written[i] && self.entry.get(f).is_some_and(|e| e[i / 64] >> (i % 64) & 1 == 1),
            None => !self.top.contains(&n) && !self.local_not.contains(&(f, n.0)),
        }
    }

    pub(super) fn operand(&self, f: usize, o: &Operand) -> bool {
        match o {
            Operand::Var(x) => self.is(f, *x),
            Operand::Int(_) | Operand::Real(_) | Operand::Float(..) => true,
            Operand::Bool(_) | Operand::Str(_) => false,
        }
    }
}

/// What an expression yields: a number whenever it yields a value, if its operand does
/// (`Some(o)`), or in any case (`None` inside `Ok`); `Err`: maybe not a number.
fn yields<'e>(prog: &Program, e: &'e Expr) -> Result<Option<&'e Operand>, ()> {
    match e {
        Expr::Operand(o @ Operand::Var(_)) => Ok(Some(o)),
        Expr::Operand(Operand::Int(_) | Operand::Real(_) | Operand::Float(..)) => Ok(None),
        Expr::Unary(UnOp::Neg, _)
        | Expr::Binary(BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div | BinOp::IntDiv | BinOp::Mod, _, _) => {
            Ok(None)
        }
        Expr::Call(c) if c.target.is_none() && prog.name(c.func) == "check_number" => Ok(None),
        _ => Err(()),
    }
}

/// The numeric names of `prog` (see the module doc); `top`: the names its top-level code
/// mentions. `None` past the work bound.
pub(super) fn numeric<'a>(prog: &Program, top: &'a FxHashSet<Name>) -> Option<Numeric<'a>> {
    let mut engine = FxHashSet::default();
    for (i, s) in prog.names.iter().enumerate() {
        if matches!(&**s, "_throwing" | "_throw_tag" | "_throw_val" | "_unwinding") {
            engine.insert(Name(i as u32));
        }
    }
    let mut cands: Vec<Name> = top.iter().copied().filter(|n| !engine.contains(n)).collect();
    cands.sort_by_key(|n| n.0);
    let index: FxHashMap<Name, usize> = cands.iter().enumerate().map(|(k, n)| (*n, k)).collect();
    let words = cands.len().div_ceil(64).max(1);
    let nf = prog.functions.len();
    let mut num = Numeric {
        top,
        written: vec![true; cands.len()],
        entry: vec![vec![u64::MAX; words]; nf],
        index,
        local_not: FxHashSet::default(),
        engine,
    };
    let mut defs: Vec<(usize, Name, &Expr)> = Vec::new();
    for (k, f) in prog.functions.iter().enumerate() {
        for p in &f.params {
            num.clear(k, *p);
        }
        for i in &f.body {
            match &i.kind {
                InstrKind::Assign { dst, expr, .. } => defs.push((k, *dst, expr)),
                InstrKind::Sym(x, t, _) if !matches!(t, SymType::Int | SymType::Real) => num.clear(k, *x),
                _ => {}
            }
        }
    }
    let mut work = 0usize;
    // Both parts only shrink: each round clears a name or a function's entry bit, or ends.
    loop {
        // The functions' definitions, under what holds now.
        loop {
            let mut changed = false;
            for (k, d, e) in &defs {
                work += 1;
                if work > MAX_WORK {
                    return None;
                }
                let ok = match yields(prog, e) {
                    Ok(None) => true,
                    Ok(Some(o)) => num.operand(*k, o),
                    Err(()) => false,
                };
                if !ok && num.still(*k, *d) {
                    num.clear(*k, *d);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        let entry = entries(prog, &num, words, &mut work)?;
        if entry == num.entry {
            return Some(num);
        }
        num.entry = entry;
    }
}

impl Numeric<'_> {
    /// Whether a definition of `d` in function `k` still has to yield a number.
    fn still(&self, k: usize, d: Name) -> bool {
        match self.index.get(&d) {
            Some(&i) => self.written[i],
            None => !self.local_not.contains(&(k, d.0)),
        }
    }

    fn clear(&mut self, k: usize, d: Name) {
        match self.index.get(&d) {
            Some(&i) => self.written[i] = false,
            None => {
                self.local_not.insert((k, d.0));
            }
        }
    }
}

/// The top-level names each function may write, its callees' included (assignments,
/// `let`s, `sym`s and `unlet`s in their bodies: a function writes a variable no other way).
fn writes(prog: &Program, num: &Numeric, words: usize, work: &mut usize) -> Option<Vec<Bits>> {
    let nf = prog.functions.len();
    let mut w: Vec<Bits> = vec![vec![0u64; words]; nf];
    for (k, f) in prog.functions.iter().enumerate() {
        for i in &f.body {
            let d = match &i.kind {
                InstrKind::Assign { dst, .. } | InstrKind::Sym(dst, _, _) | InstrKind::Unlet(dst) => *dst,
                _ => continue,
            };
            if let Some(&j) = num.index.get(&d) {
                w[k][j / 64] |= 1 << (j % 64);
            }
        }
    }
    // A callee's writes are its callers' (a fixed point over the call graph).
    loop {
        let mut changed = false;
        for (k, f) in prog.functions.iter().enumerate() {
            for i in &f.body {
                let Some(g) = super::flags::callee(&i.kind).filter(|g| *g < nf && *g != k) else { continue };
                *work += words;
                if *work > MAX_WORK {
                    return None;
                }
                let from = w[g].clone();
                for (x, y) in w[k].iter_mut().zip(&from) {
                    let v = *x | *y;
                    changed |= v != *x;
                    *x = v;
                }
            }
        }
        if !changed {
            return Some(w);
        }
    }
}

/// A top-level state: per top-level name, whether it holds a number (or is unbound), and
/// whether it is known to hold `true` or `false` (the compiler's bound flags: a `defvar`'s
/// `if _G_x goto bound` is never taken while `_G_x` is the `false` it was declared with, so
/// the declaration's `g_x := false` does not reach past the `defvar`).
#[derive(Clone, PartialEq)]
struct Top {
    num: Bits,
    yes: Bits,
    no: Bits,
}

fn get(s: &Bits, i: usize) -> bool {
    s[i / 64] >> (i % 64) & 1 == 1
}

fn put(s: &mut Bits, i: usize, on: bool) {
    if on {
        s[i / 64] |= 1 << (i % 64);
    } else {
        s[i / 64] &= !(1 << (i % 64));
    }
}

/// The top-level states before each instruction (`None`: not reached), a forward analysis
/// whose `if` on a known flag takes only the edge the flag decides.
fn top_flow(prog: &Program, num: &Numeric, w: &[Bits], words: usize) -> Option<Vec<Option<Top>>> {
    let body = &prog.top;
    let n = body.len();
    if n.saturating_mul(3 * words) > super::MAX_DATAFLOW_WORDS {
        return None;
    }
    let transfer = |i: usize, s: &mut Top| {
        if let Some(f) = super::flags::callee(&body[i].kind) {
            // The callee may write its names: numbers only to those every function writes
            // numbers to; any value to the others.
            let wf = w.get(f)?;
            for (j, ok) in num.written.iter().enumerate() {
                if get(wf, j) {
                    put(&mut s.yes, j, false);
                    put(&mut s.no, j, false);
                    if !ok {
                        put(&mut s.num, j, false);
                    }
                }
            }
        }
        match &body[i].kind {
            InstrKind::Assign { dst, expr, .. } => {
                let Some(&d) = num.index.get(dst) else { return Some(()) };
                let (isnum, yes, no) = match expr {
                    Expr::Operand(Operand::Bool(b)) => (false, *b, !*b),
                    Expr::Operand(Operand::Var(x)) => match num.index.get(x) {
                        Some(&j) => (get(&s.num, j), get(&s.yes, j), get(&s.no, j)),
                        None => (false, false, false),
                    },
                    e => (yields(prog, e) == Ok(None), false, false),
                };
                put(&mut s.num, d, isnum);
                put(&mut s.yes, d, yes);
                put(&mut s.no, d, no);
            }
            InstrKind::Sym(x, _, _) | InstrKind::Unlet(x) => {
                if let Some(&d) = num.index.get(x) {
                    let isnum = matches!(&body[i].kind, InstrKind::Sym(_, SymType::Int | SymType::Real, _));
                    put(&mut s.num, d, isnum);
                    put(&mut s.yes, d, false);
                    put(&mut s.no, d, false);
                }
            }
            _ => {}
        }
        Some(())
    };
    let mut inn: Vec<Option<Top>> = vec![None; n];
    if n == 0 {
        return Some(inn);
    }
    inn[0] = Some(Top { num: vec![u64::MAX; words], yes: vec![0; words], no: vec![0; words] });
    let mut todo = vec![0usize];
    let mut on = vec![false; n];
    on[0] = true;
    let mut budget = (n as u64 + 1) * 64 + 100_000;
    while let Some(i) = todo.pop() {
        on[i] = false;
        budget = budget.checked_sub(1)?;
        let mut s = inn[i].clone()?;
        transfer(i, &mut s)?;
        let mut succ = super::successors(body, i);
        if let InstrKind::If { cond, .. } = &body[i].kind {
            let known = match cond {
                Operand::Bool(b) => Some(*b),
                Operand::Var(x) => num.index.get(x).and_then(|&j| {
                    if get(&s.yes, j) {
                        Some(true)
                    } else if get(&s.no, j) {
                        Some(false)
                    } else {
                        None
                    }
                }),
                _ => None,
            };
            // `successors` of an `if`: the jump first, then the next instruction.
            match known {
                Some(true) => succ[1] = None,
                Some(false) => succ[0] = None,
                None => {}
            }
        }
        for t in succ.into_iter().flatten() {
            let changed = match &mut inn[t] {
                Some(x) => {
                    let old = x.clone();
                    for k in 0..words {
                        x.num[k] &= s.num[k];
                        x.yes[k] &= s.yes[k];
                        x.no[k] &= s.no[k];
                    }
                    *x != old
                }
                slot @ None => {
                    *slot = Some(s.clone());
                    true
                }
            };
            if changed && !on[t] {
                on[t] = true;
                todo.push(t);
            }
        }
    }
    Some(inn)
}

/// Per function, the top-level names that hold a number or are unbound whenever it is
/// entered: the top-level states at its calls, met along the call graph (as `bound.rs`).
fn entries(prog: &Program, num: &Numeric, words: usize, work: &mut usize) -> Option<Vec<Bits>> {
    let body = &prog.top;
    let w = writes(prog, num, words, work)?;
    let flow = top_flow(prog, num, &w, words)?;
    let inn: Vec<Option<Bits>> = flow.into_iter().map(|s| s.map(|t| t.num)).collect();
    let meet = super::intersect;
    let nf = prog.functions.len();
    let mut entry: Vec<Bits> = vec![vec![u64::MAX; words]; nf];
    let mut todo: Vec<usize> = Vec::new();
    for (i, ins) in body.iter().enumerate() {
        let Some(f) = super::flags::callee(&ins.kind).filter(|f| *f < nf) else { continue };
        let Some(s) = &inn[i] else { continue };
        if meet(&mut entry[f], s) {
            todo.push(f);
        }
    }
    while let Some(g) = todo.pop() {
        for ins in &prog.functions[g].body {
            let Some(f) = super::flags::callee(&ins.kind) else { continue };
            *work += words;
            if *work > MAX_WORK {
                return None;
            }
            if f >= nf || f == g {
                continue;
            }
            let from = entry[g].clone();
            if meet(&mut entry[f], &from) {
                todo.push(f);
            }
        }
    }
    Some(entry)
}

/// The built-in call `name(args)` of instruction `k` (not a user function's), if any.
fn builtin_call<'k>(names: &[std::sync::Arc<str>], k: &'k InstrKind, name: &str) -> Option<&'k [Operand]> {
    match k {
        InstrKind::Assign { expr: Expr::Call(c), .. }
            if c.target.is_none() && names.get(c.func.0 as usize).is_some_and(|s| &**s == name) =>
        {
            Some(&c.args)
        }
        _ => None,
    }
}

/// Rewrites the type checks of numeric names in `body`, function `f`'s (`params`; `bound`:
/// the globals bound whenever it runs; `names`: the program's); true if any changed.
pub(super) fn rewrite(
    names: &[std::sync::Arc<str>],
    f: usize,
    body: &mut [Instr],
    params: &[Name],
    num: &Numeric,
    bound: &FxHashSet<Name>,
) -> bool {
    let top = num.top;
    // Private names tested by `numberp`: only this activation's frame holds them (the
    // top-level code never mentions them, so they are no globals; not parameters, never
    // `let`, `unlet` or `sym`), so one assigned on every path from the entry is bound.
    let mut rebound: FxHashSet<Name> = FxHashSet::default();
    for i in body.iter() {
        if let InstrKind::Assign { dst, is_let: true, .. } | InstrKind::Unlet(dst) | InstrKind::Sym(dst, _, _) = &i.kind
        {
            rebound.insert(*dst);
        }
    }
    let mut tested: FxHashMap<Name, usize> = FxHashMap::default();
    for i in body.iter() {
        if let Some([Operand::Var(x)]) = builtin_call(names, &i.kind, "numberp") {
            let private = !top.contains(x) && !params.contains(x) && !rebound.contains(x);
            if private && num.is(f, *x) && !tested.contains_key(x) {
                let k = tested.len();
                tested.insert(*x, k);
            }
        }
    }
    let words = tested.len().div_ceil(64).max(1);
    let assigned = if tested.is_empty() {
        None
    } else {
        let transfer = |i: usize, s: &mut Bits| {
            if let InstrKind::Assign { dst, .. } = &body[i].kind {
                if let Some(&k) = tested.get(dst) {
                    s[k / 64] |= 1 << (k % 64);
                }
            }
        };
        let meet = super::intersect;
        forward(body, vec![0u64; words], words, &transfer, &meet)
    };
    let mut changed = false;
    for i in 0..body.len() {
        let kind = &body[i].kind;
        let new = if let Some([x, Operand::Str(_)]) = builtin_call(names, kind, "check_number") {
            num.operand(f, x).then(|| Expr::Operand(x.clone()))
        } else if let Some([x]) = builtin_call(names, kind, "numberp") {
            let certain = match x {
                Operand::Var(n) => {
                    let bound_here = bound.contains(n)
                        || tested.get(n).is_some_and(|&k| {
                            let s = assigned.as_ref().and_then(|a| a[i].as_ref());
                            s.is_some_and(|s| s[k / 64] >> (k % 64) & 1 == 1)
                        });
                    bound_here && num.operand(f, x)
                }
                o => num.operand(f, o),
            };
            certain.then_some(Expr::Operand(Operand::Bool(true)))
        } else {
            None
        };
        if let (Some(e), InstrKind::Assign { expr, .. }) = (new, &mut body[i].kind) {
            *expr = e;
            changed = true;
        }
    }
    changed
}

/// Folds `and`, `or` and `not` of constant Booleans and `if` of a constant `true` (a
/// `goto`); true if any changed. Each gives what the interpreter computes for them.
pub(super) fn fold(body: &mut [Instr]) -> bool {
    let mut changed = false;
    for i in body.iter_mut() {
        match &mut i.kind {
            InstrKind::Assign { expr, .. } => {
                let v = match expr {
                    Expr::Binary(BinOp::And, Operand::Bool(a), Operand::Bool(b)) => *a && *b,
                    Expr::Binary(BinOp::Or, Operand::Bool(a), Operand::Bool(b)) => *a || *b,
                    Expr::Unary(UnOp::Not, Operand::Bool(a)) => !*a,
                    _ => continue,
                };
                *expr = Expr::Operand(Operand::Bool(v));
                changed = true;
            }
            InstrKind::If { cond: Operand::Bool(true), label, target } => {
                i.kind = InstrKind::Goto { label: *label, target: *target };
                changed = true;
            }
            _ => {}
        }
    }
    changed
}
