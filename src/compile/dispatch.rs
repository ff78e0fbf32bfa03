//! Which definition a call of a `defun`'d function reaches. In Lisp a call uses the
//! definition in force when it runs: a call before any `defun` of the name is an
//! `undefined-function` error, and a later `defun` replaces the earlier one only from the point
//! it runs. Each `defun` is its own IPVL function; a call is resolved statically when the
//! definition it reaches is known from where it is (top-level code runs at one point of the
//! program; a function defined once before the function calling it is always the one in force),
//! and otherwise dispatches at run time on a per-name global `_D_…` holding the number of the
//! definition in force (0: none yet), which each `defun` sets where it runs.

use crate::ipvl::{BinOp, Call, Expr, FuncId, Instr, InstrKind, Name, Operand, Program};
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// Interns names into a program.
#[derive(Default)]
pub(super) struct Interner(FxHashMap<Arc<str>, Name>);

impl Interner {
    pub(super) fn intern(&mut self, prog: &mut Program, s: &str) -> Name {
        if let Some(n) = self.0.get(s) {
            return *n;
        }
        let n = Name(prog.names.len() as u32);
        let a: Arc<str> = Arc::from(s);
        prog.names.push(a.clone());
        self.0.insert(a, n);
        n
    }
    pub(super) fn has(&self, s: &str) -> bool {
        self.0.contains_key(s)
    }
    /// `base`, or `base__2`, `base__3`, … : the first name not yet in the program.
    pub(super) fn unused(&mut self, prog: &mut Program, base: &str) -> Name {
        let mut k = 2;
        while self.has(&format!("{base}__{k}")) {
            k += 1;
        }
        self.intern(prog, &format!("{base}__{k}"))
    }
}

/// Where the functions and top-level code of an assembled program came from.
#[derive(Default)]
pub(super) struct Origins {
    /// The function names a plan's `defun`s define (as their calls name them) → each
    /// definition's fragment index and function, in program order.
    pub defs: FxHashMap<Name, Vec<(usize, FuncId)>>,
    /// Lifted local functions (names unique in the program) → function.
    pub locals: FxHashMap<Name, FuncId>,
    /// Per function: its fragment, and whether that fragment is a `defun` (whose functions may
    /// run at any later time) rather than top-level code (whose functions run only while it
    /// runs).
    pub function_frag: Vec<(usize, bool)>,
    /// Per fragment: the index of its first top-level instruction.
    pub top_start: Vec<usize>,
}

/// How one call site reaches a defined name.
enum Reach {
    Static(FuncId),
    Undefined,
    /// Any of these definitions (numbered from 1 in `defs`), or none yet.
    Dynamic,
}

impl Origins {
    fn reach_at(&self, defs: &[(usize, FuncId)], k: usize) -> Reach {
        match defs.iter().rev().find(|d| d.0 < k) {
            Some(d) => Reach::Static(d.1),
            None => Reach::Undefined,
        }
    }

    /// A call from a function of the `defun` fragment `k`: it runs after that `defun` ran.
    fn reach_after(&self, defs: &[(usize, FuncId)], k: usize) -> Reach {
        let later = defs.iter().any(|d| d.0 > k);
        match defs.iter().rev().find(|d| d.0 <= k) {
            Some(d) if !later => Reach::Static(d.1),
            _ => Reach::Dynamic,
        }
    }
}

/// Resolves every call of `prog` (targets were unset) and adds the run-time dispatch where a
/// call's definition depends on when it runs. Returns the top-level calls that run before any
/// definition of their function (with its source name), for a warning.
pub(super) fn resolve(prog: &mut Program, o: &Origins, names: &mut Interner) -> Vec<(crate::ipvl::Loc, String)> {
    let mut early = Vec::new();
    let mut dispatched: FxHashMap<Name, Name> = FxHashMap::default(); // defined name → `_D_…`
                                                                      // Top-level code.
    let mut top = std::mem::take(&mut prog.top);
    let mut frag = 0;
    for (j, ins) in top.iter_mut().enumerate() {
        while frag + 1 < o.top_start.len() && o.top_start[frag + 1] <= j {
            frag += 1;
        }
        let loc = ins.loc;
        if let Some(c) = call_of(ins) {
            let defined = o.defs.contains_key(&c.func);
            let name = prog.source_name(c.func).to_string();
            resolve_static(prog, o, names, c, |defs| o.reach_at(defs, frag));
            if defined && c.target.is_none() {
                early.push((loc, name));
            }
        }
    }
    prog.top = top;
    // Function bodies.
    for fi in 0..prog.functions.len() {
        let (k, after) = o.function_frag[fi];
        let mut body = std::mem::take(&mut prog.functions[fi].body);
        let mut replace: Vec<(usize, Vec<Instr>)> = Vec::new();
        for (j, ins) in body.iter_mut().enumerate() {
            let loc = ins.loc;
            let Some(c) = call_of(ins) else { continue };
            let dynamic =
                resolve_static(
                    prog,
                    o,
                    names,
                    c,
                    |defs| {
                        if after {
                            o.reach_after(defs, k)
                        } else {
                            o.reach_at(defs, k)
                        }
                    },
                );
            if dynamic {
                let defs = &o.defs[&c.func];
                let flag = *dispatched
                    .entry(c.func)
                    .or_insert_with(|| names.intern(prog, &format!("_D_{}", prog.names[c.func.0 as usize])));
                replace.push((j, dispatch(prog, names, ins, flag, defs, loc)));
            }
        }
        splice(&mut body, replace);
        prog.functions[fi].body = body;
    }
    // Each dispatched name's number of the definition in force: 0 at the start, then set
    // where each `defun` runs.
    let mut inserts: Vec<(usize, Vec<Instr>)> = Vec::new();
    let loc0 = crate::ipvl::Loc::start_of(0);
    let set = |flag: Name, i: usize, loc| Instr {
        kind: InstrKind::Assign { dst: flag, expr: Expr::Operand(Operand::Int(i.into())), is_let: false },
        loc,
    };
    let mut flags: Vec<(&Name, &Name)> = dispatched.iter().collect();
    flags.sort();
    for (name, flag) in flags {
        inserts.push((0, vec![set(*flag, 0, loc0)]));
        for (i, (k, id)) in o.defs[name].iter().enumerate() {
            let loc = prog.functions[*id].loc;
            inserts.push((o.top_start[*k], vec![set(*flag, i + 1, loc)]));
        }
    }
    inserts.sort_by_key(|x| x.0);
    insert_before(&mut prog.top, inserts);
    early
}

/// The call an instruction makes, if any.
fn call_of(ins: &mut Instr) -> Option<&mut Call> {
    match &mut ins.kind {
        InstrKind::Call(c) | InstrKind::Assign { expr: Expr::Call(c), .. } => Some(c),
        _ => None,
    }
}

/// Resolves `c` if its target is known statically; true if it needs a run-time dispatch.
fn resolve_static(
    prog: &mut Program,
    o: &Origins,
    names: &mut Interner,
    c: &mut Call,
    reach: impl Fn(&[(usize, FuncId)]) -> Reach,
) -> bool {
    if let Some(&id) = o.locals.get(&c.func) {
        c.target = Some(id);
        return false;
    }
    let Some(defs) = o.defs.get(&c.func) else {
        c.target = None; // a built-in, or an unknown function
        return false;
    };
    match reach(defs) {
        Reach::Static(id) => {
            c.target = Some(id);
            c.func = prog.functions[id].name;
        }
        Reach::Undefined => c.func = undefined(prog, names, c.func),
        Reach::Dynamic => return true,
    }
    false
}

/// The name of no function, standing for the defined name `n` where no definition is in force.
fn undefined(prog: &mut Program, names: &mut Interner, n: Name) -> Name {
    let u = names.intern(prog, &format!("{}_UNDEF", prog.names[n.0 as usize]));
    if let Some(s) = prog.source_names.get(&n).cloned() {
        prog.source_names.insert(u, s);
    }
    u
}

/// The code replacing the call `ins` of a name with definitions `defs`: branches on `flag` to a
/// call of each definition, or to a call of no function if none is in force yet.
fn dispatch(
    prog: &mut Program,
    names: &mut Interner,
    ins: &Instr,
    flag: Name,
    defs: &[(usize, FuncId)],
    loc: crate::ipvl::Loc,
) -> Vec<Instr> {
    let at = |kind| Instr { kind, loc };
    let cond = names.intern(prog, "_t_dispatch");
    let base = names.unused(prog, "_dispatch");
    let label = |names: &mut Interner, prog: &mut Program, i: usize| {
        names.intern(prog, &format!("{}_{i}", prog.names[base.0 as usize]))
    };
    let end = label(names, prog, 0);
    let with_call = |c: Call| -> InstrKind {
        match &ins.kind {
            InstrKind::Assign { dst, is_let, .. } => {
                InstrKind::Assign { dst: *dst, expr: Expr::Call(c), is_let: *is_let }
            }
            _ => InstrKind::Call(c),
        }
    };
    let call = match &ins.kind {
        InstrKind::Call(c) | InstrKind::Assign { expr: Expr::Call(c), .. } => c.clone(),
        _ => return vec![ins.clone()],
    };
    let mut code = Vec::new();
    let mut labels = Vec::new();
    for i in 1..=defs.len() {
        let l = label(names, prog, i);
        labels.push(l);
        let test = Expr::Binary(BinOp::Eq, Operand::Var(flag), Operand::Int(i.into()));
        code.push(at(InstrKind::Assign { dst: cond, expr: test, is_let: false }));
        code.push(at(InstrKind::If { cond: Operand::Var(cond), label: l, target: 0 }));
    }
    let none = Call { func: undefined(prog, names, call.func), target: None, args: call.args.clone() };
    code.push(at(with_call(none)));
    code.push(at(InstrKind::Goto { label: end, target: 0 }));
    for (i, (_, id)) in defs.iter().enumerate() {
        code.push(at(InstrKind::Label(labels[i])));
        let c = Call { func: prog.functions[*id].name, target: Some(*id), args: call.args.clone() };
        code.push(at(with_call(c)));
        code.push(at(InstrKind::Goto { label: end, target: 0 }));
    }
    code.push(at(InstrKind::Label(end)));
    code
}

/// Replaces instructions of `body` by sequences (sorted by index), fixing every jump target;
/// a jump to a replaced instruction goes to the start of its sequence, and jumps inside a
/// sequence go to its own labels.
fn splice(body: &mut Vec<Instr>, replace: Vec<(usize, Vec<Instr>)>) {
    if replace.is_empty() {
        return;
    }
    rebuild(body, replace, true);
}

/// Inserts sequences before instructions of `body` (sorted by index; an index equal to the
/// length appends); jumps keep going to the instruction they went to.
fn insert_before(body: &mut Vec<Instr>, inserts: Vec<(usize, Vec<Instr>)>) {
    if inserts.is_empty() {
        return;
    }
    rebuild(body, inserts, false);
}

fn rebuild(body: &mut Vec<Instr>, edits: Vec<(usize, Vec<Instr>)>, replace: bool) {
    let old = std::mem::take(body);
    let mut new_index = vec![0usize; old.len() + 1];
    let mut out: Vec<Instr> = Vec::with_capacity(old.len() + edits.iter().map(|e| e.1.len()).sum::<usize>());
    let mut edits = edits.into_iter().peekable();
    // (start, end) of each inserted sequence, whose jumps are local.
    let mut seqs: Vec<(usize, usize)> = Vec::new();
    for (j, ins) in old.into_iter().map(Some).chain(std::iter::once(None)).enumerate() {
        let mut replaced = false;
        let mut first = None;
        while let Some((_, seq)) = edits.next_if(|e| e.0 == j) {
            first.get_or_insert(out.len());
            let start = out.len();
            out.extend(seq);
            seqs.push((start, out.len()));
            replaced = replace;
        }
        new_index[j] = if replace { first.unwrap_or(out.len()) } else { out.len() };
        match ins {
            Some(i) if !replaced => out.push(i),
            _ => {}
        }
    }
    for (k, ins) in out.iter_mut().enumerate() {
        let local = seqs.iter().any(|&(s, e)| (s..e).contains(&k));
        if let InstrKind::If { target, .. } | InstrKind::Goto { target, .. } = &mut ins.kind {
            if !local {
                *target = new_index[(*target).min(new_index.len() - 1)];
            }
        }
    }
    // Jumps inside the sequences go to their labels.
    for &(s, e) in &seqs {
        let at: FxHashMap<Name, usize> = (s..e)
            .filter_map(|k| match out[k].kind {
                InstrKind::Label(l) => Some((l, k)),
                _ => None,
            })
            .collect();
        for ins in &mut out[s..e] {
            if let InstrKind::If { label, target, .. } | InstrKind::Goto { label, target } = &mut ins.kind {
                if let Some(&k) = at.get(label) {
                    *target = k;
                }
            }
        }
    }
    *body = out;
}
