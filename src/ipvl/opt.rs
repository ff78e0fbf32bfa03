//! A peephole optimisation of IPVL (issue 11: fewer instructions a path), run by the engine
//! before exploring when `--fast-paths` includes `optimize`. It removes instructions
//! without changing what a run observes:
//!
//! - copy propagation and dead-assignment elimination, only for a function's *private*
//!   names: names the top-level code never mentions, not the function's parameters, never
//!   `let`-bound, `unlet` or drawn by `sym` in its body. Only top-level code creates
//!   globals (`State::assign`/`bind`; the engine's own writes, `par`'s throw flag, only set
//!   globals that exist), and a callee never sees its caller's frame, so such a name is a
//!   variable of each activation's frame that no other code reads or writes (the
//!   compiler's function temporaries `_t…` are, `compile::lower`'s `tmp`). A copy's
//!   source is a constant, a private name or a parameter never `let`/`unlet` (frame
//!   variables no call and no other task can change); an assignment is removed only when
//!   its value is a constant or such a name that is definitely bound there (so no
//!   `undefined variable` and no global read, which `par`'s footprints record, goes away);
//! - jump threading (a jump to a `goto`), unreachable instructions, jumps to the next
//!   instruction and labels nothing jumps to, in every body.
//!
//! Coverage (the server's hover, `engine::observer`) records per source span the path
//! condition when a path first reaches it. An instruction is removed only if the one that
//! runs right after it (with the same path condition: removed instructions never fork) has
//! its span, and a jump skips only instructions of its own span or its landing's; so every
//! path reaches the same spans under the same conditions. With `fold_spans`
//! ([`optimize_with`]) an instruction of another span goes too when every path into the
//! next instruction comes through it; the next one then stands for its span
//! ([`Program::covers`], which the engine reports to observers before that instruction). Calls, branches, `sym`, `assume`,
//! `assert` and `return` are never removed, so violations, traces, stacks and forks stay.
//! A body that calls `par_spawn` (whose branch calls run as tasks, by relative position)
//! gets only the jump clean-ups, which keep relative order.

use super::{Covers, Expr, Instr, InstrKind, Loc, Name, Operand, Program};
use rustc_hash::{FxHashMap, FxHashSet};

/// Rounds of the whole pass per body (each removes what the last one exposed).
const MAX_ROUNDS: usize = 16;
/// Jumps followed when threading one jump.
const MAX_HOPS: usize = 64;

/// `prog` with its bodies optimised (see the module doc), spans folded
/// ([`optimize_with`]).
pub fn optimize(prog: &Program) -> Program {
    optimize_with(prog, true)
}

/// `prog` with its bodies optimised. With `fold_spans` (the `spans` fast path) an
/// instruction of another span than the next one may go too, when every path into the next
/// one came through it: the next one then stands for its span ([`Program::covers`], which
/// observers see), so coverage stays the unoptimised program's.
pub fn optimize_with(prog: &Program, fold_spans: bool) -> Program {
    optimize_full(prog, fold_spans, false)
}

/// [`optimize_with`], and with `globals` (the `globals` fast path) a global bound whenever a
/// function runs, that no function unbinds and this one does not rebind (`bound.rs`), is a
/// copy source in that function as a never-rebound parameter is, except that calls end its
/// copies (any call may assign it, or rewrite a list it holds): reading it cannot fail, so no
/// `undefined variable` check moves or goes.
pub fn optimize_full(prog: &Program, fold_spans: bool, globals: bool) -> Program {
    optimize_inline(prog, fold_spans, globals, false, None)
}

/// [`optimize_full`], and with `inline` (the `inline` fast path; it needs `fold_spans` and
/// `globals`) calls of getters replaced by the copy they amount to (`inline.rs`), except of
/// the function named `keep` (the traced one, whose calls the trace records).
pub fn optimize_inline(prog: &Program, fold_spans: bool, globals: bool, inline: bool, keep: Option<&str>) -> Program {
    optimize_numbers(prog, fold_spans, globals, inline, false, keep)
}

/// [`optimize_inline`], and with `numbers` (the `numbers` fast path; it needs `globals`) the
/// type checks of names that only ever hold numbers rewritten, and the constants that gives
/// folded (`numbers.rs`).
pub fn optimize_numbers(
    prog: &Program,
    fold_spans: bool,
    globals: bool,
    inline: bool,
    numbers: bool,
    keep: Option<&str>,
) -> Program {
    let mut out = prog.clone();
    let spawns =
        std::iter::once(&prog.top).chain(prog.functions.iter().map(|f| &f.body)).any(|b| calls(b, prog, "par_spawn"));
    if !spawns {
        flags::settle(&mut out);
    }
    let top = top_names(prog);
    let bound = if globals && !spawns { bound::globals(&out, &top) } else { None };
    // The spans each instruction already stands for (a program optimised before).
    let covered = |b: usize, body: &[Instr]| -> Vec<Vec<Loc>> {
        (0..body.len()).map(|i| prog.covers.get(b).map_or(&[][..], |c| c.at(i)).to_vec()).collect()
    };
    let private_of = |k: usize, f: &super::Function| {
        if calls(&f.body, prog, "par_spawn") {
            Private::default()
        } else {
            Private::of(&f.body, &f.params, &top, bound.as_ref().and_then(|b| b.get(k)))
        }
    };
    // Of the bodies as they come (what they may ever bind).
    let keeps = if inline && fold_spans { keeping_builtins(prog) } else { FxHashSet::default() };
    let mut privates: Vec<Private> =
        out.functions.iter().enumerate().map(|(k, f)| Private { keeps: keeps.clone(), ..private_of(k, f) }).collect();
    let mut extras: Vec<Vec<Vec<Loc>>> = Vec::with_capacity(prog.functions.len());
    for (k, f) in out.functions.iter_mut().enumerate() {
        let mut extra = covered(k + 1, &f.body);
        optimize_body(&mut f.body, &mut extra, &privates[k], fold_spans);
        extras.push(extra);
    }
    let mut top_extra = covered(0, &out.top);
    if let (true, true, Some(b)) = (inline, fold_spans, &bound) {
        let getters = inline::getters(&out, b, &extras, keep);
        for (k, f) in out.functions.iter_mut().enumerate() {
            if inline::inline_calls(&mut f.body, &mut extras[k], &getters) {
                // Copies the call kept apart may now propagate.
                optimize_body(&mut f.body, &mut extras[k], &privates[k], fold_spans);
            }
        }
        inline::inline_calls(&mut out.top, &mut top_extra, &getters);
    }
    if let (true, Some(b)) = (numbers, &bound) {
        // On the program as optimised so far: its unreachable reads of unbound names are gone.
        let num = numbers::numeric(&out, &top);
        let num = num.as_ref();
        let empty = FxHashSet::default();
        for (k, f) in out.functions.iter_mut().enumerate() {
            let bound_k = b.get(k).unwrap_or(&empty);
            if num.is_some_and(|num| numbers::rewrite(&out.names, k, &mut f.body, &f.params, num, bound_k)) {
                privates[k].numbers = true;
                optimize_body(&mut f.body, &mut extras[k], &privates[k], fold_spans);
            }
        }
    }
    let mut covers = vec![Covers::default(); prog.functions.len() + 1];
    for (k, extra) in extras.iter().enumerate() {
        covers[k + 1] = Covers::of(extra);
    }
    optimize_body(&mut out.top, &mut top_extra, &Private::default(), fold_spans);
    covers[0] = Covers::of(&top_extra);
    out.covers = if covers.iter().all(Covers::is_empty) { Vec::new() } else { covers };
    out
}

fn calls(body: &[Instr], prog: &Program, name: &str) -> bool {
    body.iter().any(|i| match &i.kind {
        InstrKind::Call(c) | InstrKind::Assign { expr: Expr::Call(c), .. } => prog.name(c.func) == name,
        _ => false,
    })
}

/// Every name the top-level code mentions: the only names that can be globals (only
/// top-level code creates a global, `State::assign`/`bind`).
fn top_names(prog: &Program) -> FxHashSet<Name> {
    let mut m = FxHashSet::default();
    for i in &prog.top {
        names_of(&i.kind, &mut |n| {
            m.insert(n);
        });
    }
    m
}

/// Every variable name instruction `k` mentions (read, written, bound or drawn).
fn names_of(k: &InstrKind, f: &mut dyn FnMut(Name)) {
    if let Some(d) = def(k) {
        f(d);
    }
    if let InstrKind::Unlet(n) = k {
        f(*n);
    }
    uses(k, f);
}

/// The name instruction `k` writes.
fn def(k: &InstrKind) -> Option<Name> {
    match k {
        InstrKind::Assign { dst, .. } => Some(*dst),
        InstrKind::Sym(n, _, _) => Some(*n),
        _ => None,
    }
}

fn uses(k: &InstrKind, f: &mut dyn FnMut(Name)) {
    let mut op = |o: &Operand| {
        if let Operand::Var(n) = o {
            f(*n)
        }
    };
    match k {
        InstrKind::Label(_) | InstrKind::Goto { .. } | InstrKind::Unlet(_) => {}
        InstrKind::Assign { expr, .. } => match expr {
            Expr::Operand(o) | Expr::Unary(_, o) => op(o),
            Expr::Binary(_, a, b) => {
                op(a);
                op(b);
            }
            Expr::Call(c) => c.args.iter().for_each(op),
        },
        InstrKind::Sym(_, _, o) => o.iter().for_each(op),
        InstrKind::If { cond, .. } => op(cond),
        InstrKind::Assume(o) | InstrKind::Assert(o, _) | InstrKind::Return(o) => op(o),
        InstrKind::Call(c) => c.args.iter().for_each(op),
    }
}

/// A body's private names (by dense index) and the names a copy may read (private names,
/// parameters never rebound, and with the `globals` fast path globals bound whenever the
/// function runs that it never rebinds: `globals`, whose copies end at calls).
#[derive(Default)]
struct Private {
    index: FxHashMap<Name, usize>,
    stable: FxHashMap<Name, ()>,
    globals: FxHashSet<Name>,
    /// Built-ins (by IPVL name) whose calls keep the copies of `globals`: every built-in but
    /// `set_nth` (which rewrites lists wherever the state holds them, globals too) and the
    /// scheduler's; none without the `inline` fast path. No other built-in writes a global.
    keeps: FxHashSet<Name>,
    /// Constant Booleans and `if`s are folded (`numbers::fold`, the `numbers` fast path).
    numbers: bool,
}

/// The IPVL names of the built-ins that never write a global (`Private::keeps`).
fn keeping_builtins(prog: &Program) -> FxHashSet<Name> {
    let keeps = |n: &str| super::builtins::BUILTINS.contains(&n) && !matches!(n, "set_nth" | "par_spawn" | "par_join");
    (0..prog.names.len()).map(|i| Name(i as u32)).filter(|n| keeps(prog.name(*n))).collect()
}

impl Private {
    fn of(body: &[Instr], params: &[Name], top: &FxHashSet<Name>, bound: Option<&FxHashSet<Name>>) -> Private {
        let mut rebound: FxHashMap<Name, ()> = FxHashMap::default();
        for i in body {
            match &i.kind {
                InstrKind::Assign { dst, is_let: true, .. } | InstrKind::Unlet(dst) | InstrKind::Sym(dst, _, _) => {
                    rebound.insert(*dst, ());
                }
                _ => {}
            }
        }
        let mut p = Private::default();
        for i in body {
            names_of(&i.kind, &mut |n| {
                if !top.contains(&n) && !params.contains(&n) && !rebound.contains_key(&n) && !p.index.contains_key(&n) {
                    let k = p.index.len();
                    p.index.insert(n, k);
                    p.stable.insert(n, ());
                }
            });
        }
        for n in params {
            if !rebound.contains_key(n) {
                p.stable.insert(*n, ());
            }
        }
        for n in bound.into_iter().flatten() {
            if !params.contains(n) && !rebound.contains_key(n) && !p.index.contains_key(n) {
                p.stable.insert(*n, ());
                p.globals.insert(*n);
            }
        }
        p
    }

    fn get(&self, n: Name) -> Option<usize> {
        self.index.get(&n).copied()
    }

    /// A value a copy may stand for: a constant or a name no other code changes.
    fn copyable(&self, o: &Operand) -> bool {
        match o {
            Operand::Var(n) => self.stable.contains_key(n),
            _ => true,
        }
    }
}

/// A body being optimised: its instructions and, per instruction, the spans it stands for
/// besides its own (kept in step by [`compact`]).
struct Body<'a> {
    instrs: &'a mut Vec<Instr>,
    extra: &'a mut Vec<Vec<Loc>>,
    /// Whether an instruction of another span than its successor may go (`optimize_with`).
    fold: bool,
}

fn optimize_body(body: &mut Vec<Instr>, extra: &mut Vec<Vec<Loc>>, p: &Private, fold: bool) {
    let mut b = Body { instrs: body, extra, fold };
    for _ in 0..MAX_ROUNDS {
        let mut changed = false;
        if p.numbers {
            changed |= numbers::fold(b.instrs);
        }
        if !p.index.is_empty() {
            changed |= propagate_copies(b.instrs, p);
            changed |= remove_dead(&mut b, p);
        }
        changed |= thread_jumps(b.instrs, b.extra);
        changed |= remove_unused(&mut b);
        if !changed {
            break;
        }
    }
}

/// How many edges lead into each instruction (the body's entry counts for instruction 0).
fn predecessors(body: &[Instr]) -> Vec<u32> {
    let mut preds = vec![0u32; body.len()];
    if let Some(p) = preds.first_mut() {
        *p = 1;
    }
    for i in 0..body.len() {
        for t in successors(body, i).into_iter().flatten() {
            preds[t] = preds[t].saturating_add(1);
        }
    }
    preds
}

impl Body<'_> {
    /// Whether instruction `i`, whose only successor is `next`, may go as far as coverage
    /// goes: its span is `next`'s and it stands for no other (`gets`: an instruction before
    /// it goes in this pass and hands it its spans), or every path into `next` comes through
    /// `i` (then `next` stands for its spans, [`compact`]). Marks `gets` for `next` in the
    /// second case.
    fn foldable(&self, preds: &[u32], gets: &mut [bool], i: usize, next: usize) -> bool {
        if !gets[i] && self.extra[i].is_empty() && same_span(&self.instrs[i], &self.instrs[next]) {
            return true;
        }
        if self.fold && next == i + 1 && preds[next] == 1 {
            gets[next] = true;
            return true;
        }
        false
    }
}

/// The instructions that may run right after `i`.
fn successors(body: &[Instr], i: usize) -> [Option<usize>; 2] {
    let n = body.len();
    let next = (i + 1 < n).then_some(i + 1);
    match &body[i].kind {
        InstrKind::Goto { target, .. } => [Some(*target), None],
        InstrKind::If { target, .. } => [Some(*target), next],
        InstrKind::Return(_) => [None, None],
        _ => [next, None],
    }
}

fn same_span(a: &Instr, b: &Instr) -> bool {
    (a.loc.file, a.loc.start, a.loc.end) == (b.loc.file, b.loc.start, b.loc.end)
}

/// The most words the states of one data-flow problem may take (one state per instruction):
/// 2^23 words, 64 MiB. A body of N instructions over N names (10 000 `defvar`s) would
/// otherwise take N² words; past the bound the fast path is not applied, which is always sound.
pub(crate) const MAX_DATAFLOW_WORDS: usize = 1 << 23;

/// Runs a forward data-flow problem to its fixed point: `entry` at instruction 0, `None`
/// for instructions not reached yet, `transfer` in place, `meet` into the first argument
/// (true if it changed). `None` if it did not settle within the bound, or if one state per
/// instruction of `words` words each exceeds [`MAX_DATAFLOW_WORDS`] (then nothing is
/// rewritten).
fn forward<S: Clone>(
    body: &[Instr],
    entry: S,
    words: usize,
    transfer: &dyn Fn(usize, &mut S),
    meet: &dyn Fn(&mut S, &S) -> bool,
) -> Option<Vec<Option<S>>> {
    let n = body.len();
    if n.saturating_mul(words.max(1)) > MAX_DATAFLOW_WORDS {
        return None;
    }
    let mut inn: Vec<Option<S>> = vec![None; n];
    if n == 0 {
        return Some(inn);
    }
    inn[0] = Some(entry);
    let mut work: Vec<usize> = vec![0];
    let mut on: Vec<bool> = vec![false; n];
    on[0] = true;
    // Each state only descends a lattice of height at most 3 per name; the bound is loose.
    let mut budget = (n as u64 + 1) * 64 + 100_000;
    while let Some(i) = work.pop() {
        on[i] = false;
        budget = budget.checked_sub(1)?;
        let mut s = inn[i].clone()?;
        transfer(i, &mut s);
        for t in successors(body, i).into_iter().flatten() {
            let changed = match &mut inn[t] {
                Some(x) => meet(x, &s),
                slot @ None => {
                    *slot = Some(s.clone());
                    true
                }
            };
            if changed && !on[t] {
                on[t] = true;
                work.push(t);
            }
        }
    }
    Some(inn)
}

/// Available copies: per private name, `UNKNOWN` or `2 + k` (it holds source `k`).
const UNKNOWN: u32 = 1;

fn propagate_copies(body: &mut [Instr], p: &Private) -> bool {
    let mut sources: Vec<Operand> = Vec::new();
    let mut copy_of: Vec<Option<(usize, u32)>> = vec![None; body.len()];
    for (i, ins) in body.iter().enumerate() {
        if let InstrKind::Assign { dst, expr: Expr::Operand(o), is_let: false } = &ins.kind {
            if let Some(t) = p.get(*dst) {
                if p.copyable(o) && *o != Operand::Var(*dst) {
                    let k = sources.iter().position(|s| s == o).unwrap_or_else(|| {
                        sources.push(o.clone());
                        sources.len() - 1
                    });
                    copy_of[i] = Some((t, 2 + k as u32));
                }
            }
        }
    }
    let src_name: Vec<Option<Name>> =
        sources.iter().map(|s| if let Operand::Var(n) = s { Some(*n) } else { None }).collect();
    let src_global: Vec<bool> = src_name.iter().map(|n| n.is_some_and(|n| p.globals.contains(&n))).collect();
    let transfer = |i: usize, s: &mut Vec<u32>| {
        // A call may change a global (assign it, or rewrite a list it holds): its copies end,
        // except at a built-in that never writes one (with `inline`, `Private::keeps`).
        if let InstrKind::Call(c) | InstrKind::Assign { expr: Expr::Call(c), .. } = &body[i].kind {
            if c.target.is_some() || !p.keeps.contains(&c.func) {
                for v in s.iter_mut() {
                    if *v >= 2 && src_global[(*v - 2) as usize] {
                        *v = UNKNOWN;
                    }
                }
            }
        }
        let written = match &body[i].kind {
            InstrKind::Unlet(n) => Some(*n),
            k => def(k),
        };
        if let Some(w) = written {
            if let Some(t) = p.get(w) {
                s[t] = UNKNOWN;
            }
            for v in s.iter_mut() {
                if *v >= 2 && src_name[(*v - 2) as usize] == Some(w) {
                    *v = UNKNOWN;
                }
            }
        }
        if let Some((t, v)) = copy_of[i] {
            s[t] = v;
        }
    };
    let meet = |a: &mut Vec<u32>, b: &Vec<u32>| {
        let mut changed = false;
        for (x, y) in a.iter_mut().zip(b) {
            if *x != *y && *x != UNKNOWN {
                *x = UNKNOWN;
                changed = true;
            }
        }
        changed
    };
    let Some(inn) = forward(body, vec![UNKNOWN; p.index.len()], p.index.len().div_ceil(2), &transfer, &meet) else {
        return false;
    };
    let mut changed = false;
    for (i, ins) in body.iter_mut().enumerate() {
        let Some(s) = &inn[i] else { continue };
        let mut sub = |o: &mut Operand| {
            if let Operand::Var(n) = o {
                if let Some(t) = p.get(*n) {
                    if s[t] >= 2 {
                        *o = sources[(s[t] - 2) as usize].clone();
                        changed = true;
                    }
                }
            }
        };
        match &mut ins.kind {
            InstrKind::Assign { expr, .. } => match expr {
                Expr::Operand(o) | Expr::Unary(_, o) => sub(o),
                Expr::Binary(_, a, b) => {
                    sub(a);
                    sub(b);
                }
                Expr::Call(c) => c.args.iter_mut().for_each(sub),
            },
            InstrKind::If { cond, .. } => sub(cond),
            InstrKind::Assume(o) | InstrKind::Return(o) | InstrKind::Assert(o, Some(_)) => sub(o),
            InstrKind::Call(c) => c.args.iter_mut().for_each(sub),
            // An assertion without a message shows its operand; a `sym`'s name operand
            // decides whether the name is known statically (`Program::syms`).
            InstrKind::Assert(_, None) | InstrKind::Sym(..) => {}
            InstrKind::Label(_) | InstrKind::Goto { .. } | InstrKind::Unlet(_) => {}
        }
    }
    changed
}

/// Bit sets over a body's private names.
type Bits = Vec<u64>;

/// `a := a ∩ b`, and whether `a` changed: the meet of the must-analyses over bit sets
/// (`bound.rs`, `numbers.rs`).
fn intersect(a: &mut Bits, b: &Bits) -> bool {
    let mut changed = false;
    for (x, y) in a.iter_mut().zip(b) {
        let v = *x & *y;
        changed |= v != *x;
        *x = v;
    }
    changed
}

fn bit(s: &Bits, k: usize) -> bool {
    s[k / 64] >> (k % 64) & 1 == 1
}

fn set_bit(s: &mut Bits, k: usize, on: bool) {
    if on {
        s[k / 64] |= 1 << (k % 64);
    } else {
        s[k / 64] &= !(1 << (k % 64));
    }
}

/// Removes assignments to private names nothing reads afterwards, when evaluating their
/// value cannot fail or read a global, and the next instruction has their span.
fn remove_dead(bd: &mut Body, p: &Private) -> bool {
    let body: &[Instr] = &bd.instrs[..];
    let n = body.len();
    let preds = predecessors(body);
    let words = p.index.len().div_ceil(64).max(1);
    // Definitely bound private names before each instruction (must: intersection).
    let bound_transfer = |i: usize, s: &mut Bits| {
        if let Some(t) = def(&body[i].kind).and_then(|d| p.get(d)) {
            set_bit(s, t, true);
        }
    };
    let bound_meet = |a: &mut Bits, b: &Bits| {
        let mut changed = false;
        for (x, y) in a.iter_mut().zip(b) {
            let v = *x & *y;
            changed |= v != *x;
            *x = v;
        }
        changed
    };
    let Some(bound) = forward(body, vec![0u64; words], words, &bound_transfer, &bound_meet) else {
        return false;
    };
    // Live private names after each instruction (may: union), by backward passes.
    let mut live_in: Vec<Bits> = vec![vec![0u64; words]; n];
    let mut settled = false;
    for _ in 0..n + 2 {
        let mut changed = false;
        for i in (0..n).rev() {
            let mut s = live_out(body, &live_in, i, words);
            if let Some(t) = def(&body[i].kind).and_then(|d| p.get(d)) {
                set_bit(&mut s, t, false);
            }
            uses(&body[i].kind, &mut |u| {
                if let Some(t) = p.get(u) {
                    set_bit(&mut s, t, true);
                }
            });
            if s != live_in[i] {
                live_in[i] = s;
                changed = true;
            }
        }
        if !changed {
            settled = true;
            break;
        }
    }
    if !settled {
        return false;
    }
    let mut remove = vec![Removal::Keep; n];
    let mut gets = vec![false; n];
    for i in 0..n {
        let InstrKind::Assign { dst, expr: Expr::Operand(o), is_let: false } = &body[i].kind else { continue };
        let Some(t) = p.get(*dst) else { continue };
        let Some(b) = &bound[i] else { continue };
        if bit(&live_out(body, &live_in, i, words), t) {
            continue;
        }
        let safe = match o {
            // A private name definitely bound here, or a parameter never rebound.
            Operand::Var(v) => match p.get(*v) {
                Some(k) => bit(b, k),
                None => p.stable.contains_key(v),
            },
            _ => true,
        };
        let [Some(next), None] = successors(body, i) else { continue };
        if safe && bd.foldable(&preds, &mut gets, i, next) {
            remove[i] = Removal::Fold;
        }
    }
    compact(bd, &remove)
}

fn live_out(body: &[Instr], live_in: &[Bits], i: usize, words: usize) -> Bits {
    let mut s = vec![0u64; words];
    for t in successors(body, i).into_iter().flatten() {
        for (o, x) in s.iter_mut().zip(&live_in[t]) {
            *o |= x;
        }
    }
    s
}

/// Points each jump whose target is a run of labels ending in a `goto` at that `goto`'s
/// target, when every skipped instruction has the jump's span or its new landing's and
/// stands for no other.
fn thread_jumps(body: &mut [Instr], extra: &[Vec<Loc>]) -> bool {
    let mut changed = false;
    for j in 0..body.len() {
        let (InstrKind::If { target, .. } | InstrKind::Goto { target, .. }) = body[j].kind else { continue };
        let mut at = target;
        let mut skipped: Vec<usize> = Vec::new();
        let mut land: Option<(Name, usize)> = None;
        for _ in 0..MAX_HOPS {
            let mut k = at;
            let mut run = Vec::new();
            while k < body.len() && matches!(body[k].kind, InstrKind::Label(_)) {
                run.push(k);
                k += 1;
            }
            let Some(InstrKind::Goto { label, target: t }) = body.get(k).map(|i| &i.kind) else { break };
            if *t == at || *t == target || *t == j {
                break;
            }
            run.push(k);
            skipped.extend(run);
            land = Some((*label, *t));
            at = *t;
        }
        let Some((label, t)) = land else { continue };
        // A skipped instruction that stands for other spans (`compact`) would lose them.
        let ok = skipped
            .iter()
            .all(|&s| extra[s].is_empty() && (same_span(&body[s], &body[j]) || same_span(&body[s], &body[t])));
        if ok && t != target {
            match &mut body[j].kind {
                InstrKind::If { label: l, target: tg, .. } | InstrKind::Goto { label: l, target: tg } => {
                    *l = label;
                    *tg = t;
                }
                _ => {}
            }
            changed = true;
        }
    }
    changed
}

/// Removes unreachable instructions but `sym`s, and (when the next instruction has their span) jumps
/// to the next instruction and labels nothing jumps to.
fn remove_unused(b: &mut Body) -> bool {
    let body: &[Instr] = &b.instrs[..];
    let n = body.len();
    let preds = predecessors(body);
    let mut reached = vec![false; n];
    let mut work = vec![0usize];
    while let Some(i) = work.pop() {
        if i >= n || reached[i] {
            continue;
        }
        reached[i] = true;
        work.extend(successors(body, i).into_iter().flatten());
    }
    // An unreachable `sym` stays: counterexamples list every statically named sym
    // (`Program::syms`, with its default value if never drawn).
    let mut remove: Vec<Removal> = reached
        .iter()
        .zip(body.iter())
        .map(|(r, i)| if !r && !matches!(i.kind, InstrKind::Sym(..)) { Removal::Drop } else { Removal::Keep })
        .collect();
    let mut gets = vec![false; n];
    for i in 0..n {
        // Labels and jumps to the next instruction.
        let removable = match body[i].kind {
            InstrKind::Label(_) => true,
            InstrKind::Goto { target, .. } => target == i + 1,
            _ => false,
        };
        if !removable || remove[i] != Removal::Keep || i + 1 >= n || !b.foldable(&preds, &mut gets, i, i + 1) {
            continue;
        }
        // Jumps to a label go to the instruction after it instead (`compact`): a label is a
        // no-op, and that instruction has (or stands for) its span.
        remove[i] = Removal::Fold;
    }
    compact(b, &remove)
}

/// What [`compact`] does with an instruction.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Removal {
    Keep,
    /// Goes; a path that ran it runs the next instruction kept instead, which stands for its
    /// span from now on.
    Fold,
    /// Goes and is never run (unreachable).
    Drop,
}

/// Drops the instructions marked in `remove` and renumbers the jumps. A kept jump's target
/// is reached, so it is removed only if it is a label or a jump to the next instruction
/// (`remove_unused`), each of the span of the instruction after it: the jump goes to the
/// next instruction kept, which a path would have run next with the same path condition.
///
/// A folded instruction's spans (those it stood for, then its own) go to the next
/// instruction kept, in front of that one's: a folded instruction's successor is the next
/// one (`Body::foldable`), so every path that ran it runs that instruction next, with the
/// same path condition (folded instructions never fork or constrain).
fn compact(b: &mut Body, remove: &[Removal]) -> bool {
    let body = &mut *b.instrs;
    if remove.iter().all(|r| *r == Removal::Keep) {
        return false;
    }
    let mut new_index = vec![usize::MAX; body.len() + 1];
    let mut k = 0;
    for (i, r) in remove.iter().enumerate() {
        new_index[i] = k;
        if *r == Removal::Keep {
            k += 1;
        }
    }
    new_index[body.len()] = k;
    let old = std::mem::take(body);
    let old_extra = std::mem::take(b.extra);
    let mut pending: Vec<Loc> = Vec::new();
    for ((i, mut ins), mut extra) in old.into_iter().enumerate().zip(old_extra) {
        match remove[i] {
            Removal::Drop => {
                pending.clear();
                continue;
            }
            Removal::Fold => {
                pending.append(&mut extra);
                if pending.last().is_none_or(|l| !same_loc_span(l, &ins.loc)) {
                    pending.push(ins.loc);
                }
                continue;
            }
            Removal::Keep => {}
        }
        if let InstrKind::If { target, .. } | InstrKind::Goto { target, .. } = &mut ins.kind {
            *target = new_index[*target];
        }
        pending.append(&mut extra);
        // The instruction's own span is reached at it anyway.
        while pending.last().is_some_and(|l| same_loc_span(l, &ins.loc)) {
            pending.pop();
        }
        b.extra.push(std::mem::take(&mut pending));
        body.push(ins);
    }
    true
}

fn same_loc_span(a: &Loc, b: &Loc) -> bool {
    (a.file, a.start, a.end) == (b.file, b.start, b.end)
}

mod bound;
mod flags;
mod inline;
mod numbers;
#[cfg(test)]
mod tests;
