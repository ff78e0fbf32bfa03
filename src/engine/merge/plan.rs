//! What merging needs to know about a program, computed once per run before exploring:
//! each branch's join (its immediate post-dominator) and the variables that feed branch
//! conditions.

use crate::ipvl::{postdom, Expr, FuncId, InstrKind, Name, Operand, Program};
use rustc_hash::{FxHashMap, FxHashSet};

pub struct MergePlan {
    /// Per body (index 0 the top level, `f + 1` function `f`): each instruction's immediate
    /// post-dominator (only branches' are asked for).
    ipdom: Vec<Vec<Option<usize>>>,
    /// Names whose value may flow into an `if` condition, anywhere in the program (names are
    /// program-wide indices, so locals of one name in two functions count together: an
    /// over-approximation, which only makes `auto` decline more).
    feeds: FxHashSet<Key>,
    /// Names whose value may flow into a built-in's argument or a `sym` name: built-ins may
    /// need concrete values (a list index, a `format` argument), so these never become
    /// `ite` terms in any mode; a merge would otherwise turn a concrete operation into an
    /// `unsupported` one that no unmerged path has.
    concrete: FxHashSet<Key>,
    scope: Scope,
    /// At each join (by body and instruction), the names live there: read on some path from
    /// it before being assigned. A variable dead at the join may differ (or be bound on one
    /// side only): no later instruction of this activation sees its value.
    live: rustc_hash::FxHashMap<(usize, usize), Vec<u64>>,
    /// Names read anywhere in a function body: a top-level binding such a name may be read
    /// by a call after the join, so it is never dead at a top-level join.
    read_in_functions: FxHashSet<Name>,
}

impl MergePlan {
    pub fn new(prog: &Program) -> MergePlan {
        let mut ipdom = vec![postdom::immediate_post_dominators(&prog.top)];
        ipdom.extend(prog.functions.iter().map(|f| postdom::immediate_post_dominators(&f.body)));
        let flows = Flows::new(prog);
        let mut live = rustc_hash::FxHashMap::default();
        let bodies = std::iter::once(&prog.top).chain(prog.functions.iter().map(|f| &f.body));
        for (b, body) in bodies.enumerate() {
            let joins: FxHashSet<usize> = body
                .iter()
                .enumerate()
                .filter(|(_, i)| matches!(i.kind, InstrKind::If { .. }))
                .filter_map(|(i, _)| ipdom[b][i])
                .collect();
            if !joins.is_empty() {
                for (ip, set) in liveness(body, prog.names.len(), &joins) {
                    live.insert((b, ip), set);
                }
            }
        }
        let mut read_in_functions = FxHashSet::default();
        for f in &prog.functions {
            for i in &f.body {
                uses(&i.kind, &mut |n| {
                    read_in_functions.insert(n);
                });
            }
        }
        MergePlan {
            ipdom,
            feeds: flows.closure(flows.branch_seeds.clone()),
            concrete: flows.closure(flows.concrete_seeds.clone()),
            scope: flows.scope,
            live,
            read_in_functions,
        }
    }

    /// Where the halves of a fork at instruction `ip` of `func` meet again, if anywhere in
    /// the same activation.
    pub fn join_of(&self, func: Option<FuncId>, ip: usize) -> Option<usize> {
        let body = func.map_or(0, |f| f + 1);
        *self.ipdom.get(body)?.get(ip)?
    }

    /// Whether `n`'s value may decide a branch (Kuznetsov et al.'s query count estimate,
    /// reduced to "is it used in a branch condition at all, through any chain of
    /// assignments, calls and returns").
    /// `frame`: the binding is in `func`'s frame (else the top-level one).
    pub fn feeds_branch(&self, func: Option<FuncId>, n: Name, frame: bool) -> bool {
        self.feeds.contains(&self.key(func, n, frame))
    }

    fn key(&self, func: Option<FuncId>, n: Name, frame: bool) -> Key {
        self.scope.key(if frame { func } else { None }, n)
    }

    /// Whether the value of `n` at the join at `ip` of `func` may be read later in this
    /// activation (or, for a top-level binding, by any function). `frame` says whether `n`
    /// is bound in the function's frame (else in the top-level map).
    pub fn live(&self, func: Option<FuncId>, ip: usize, n: Name, frame: bool) -> bool {
        if func.is_some() && !frame {
            // A top-level binding seen from a function: read after the return, perhaps.
            return true;
        }
        if func.is_none() && self.read_in_functions.contains(&n) {
            return true;
        }
        let body = func.map_or(0, |f| f + 1);
        match self.live.get(&(body, ip)) {
            Some(set) => set.get(n.0 as usize / 64).is_none_or(|w| w >> (n.0 % 64) & 1 == 1),
            None => true,
        }
    }

    /// Whether `n`'s value may reach an operation that needs it concrete (see `concrete`).
    pub fn needs_concrete(&self, func: Option<FuncId>, n: Name, frame: bool) -> bool {
        self.concrete.contains(&self.key(func, n, frame))
    }
}

/// Built-ins that treat a symbolic scalar as they treat a concrete one (their result is a
/// term over it, or depends only on its sort): an `ite` argument changes nothing for them.
const SYMBOLIC_BUILTINS: &[&str] = &["truthy", "null", "listp", "numberp", "symbolp", "stringp", "check_number"];

/// Whether built-in `name` treats a symbolic argument at position `i` as a concrete one: the
/// [`SYMBOLIC_BUILTINS`], and the character built-ins, which compute on the code term
/// (`engine::chars`: comparisons, `char-code`, `code-char`, case and class tests; the names of
/// the comparison or test are literals, not variables). `digit-char-p`'s radix (position 2)
/// must be concrete (review7 2: a character held in a variable stopped every merge).
fn symbolic_arg(name: &str, i: usize) -> bool {
    match name {
        "char_code" | "code_char" | "characterp" | "char_case" | "char_cmp" => true,
        "char_test" | "digit_weight" => i == 1,
        _ => SYMBOLIC_BUILTINS.contains(&name),
    }
}

fn operand_var(o: &Operand) -> Option<Name> {
    match o {
        Operand::Var(n) => Some(*n),
        _ => None,
    }
}

/// The value flow of a program, flow-insensitively: "`x := e` makes `e`'s variables flow into
/// `x`" (a call's arguments into its result, a user function's returned operands into the
/// result, arguments into parameters), and where values are used: `if` conditions, built-in
/// arguments and `sym` names.
struct Flows {
    /// into[x]: the variables whose values flow into x.
    into: FxHashMap<Key, Vec<Key>>,
    branch_seeds: Vec<Key>,
    concrete_seeds: Vec<Key>,
    scope: Scope,
}

impl Flows {
    /// The names from which a value flows into one of `seeds`. Each name enters the worklist
    /// once: linear in the edges.
    fn closure(&self, mut seeds: Vec<Key>) -> FxHashSet<Key> {
        let mut seen: FxHashSet<Key> = FxHashSet::default();
        while let Some(x) = seeds.pop() {
            if seen.insert(x) {
                if let Some(srcs) = self.into.get(&x) {
                    seeds.extend(srcs.iter().copied().filter(|s| !seen.contains(s)));
                }
            }
        }
        seen
    }

    fn new(prog: &Program) -> Flows {
        let scope = Scope::new(prog);
        let mut into: FxHashMap<Key, Vec<Key>> = FxHashMap::default();
        let mut seeds: Vec<Key> = Vec::new();
        let mut concrete: Vec<Key> = Vec::new();
        let returns: Vec<Vec<Key>> = prog
            .functions
            .iter()
            .enumerate()
            .map(|(f, func)| {
                func.body
                    .iter()
                    .filter_map(|i| match &i.kind {
                        InstrKind::Return(o) => operand_var(o).map(|n| scope.key(Some(f), n)),
                        _ => None,
                    })
                    .collect()
            })
            .collect();
        let bodies = std::iter::once((None, &prog.top))
            .chain(prog.functions.iter().enumerate().map(|(f, x)| (Some(f), &x.body)));
        for (func, body) in bodies {
            let k = |n: Name| scope.key(func, n);
            for instr in body {
                let mut add = |dst: Key, src: Name| into.entry(dst).or_default().push(k(src));
                let call = match &instr.kind {
                    InstrKind::If { cond, .. } => {
                        seeds.extend(operand_var(cond).map(k));
                        None
                    }
                    InstrKind::Assign { dst, expr, .. } => match expr {
                        Expr::Operand(o) | Expr::Unary(_, o) => {
                            if let Some(s) = operand_var(o) {
                                add(k(*dst), s);
                            }
                            None
                        }
                        Expr::Binary(_, a, b) => {
                            for s in [a, b].into_iter().filter_map(operand_var) {
                                add(k(*dst), s);
                            }
                            None
                        }
                        Expr::Call(c) => Some((Some(k(*dst)), c)),
                    },
                    InstrKind::Call(c) => Some((None, c)),
                    InstrKind::Sym(_, _, Some(o)) => {
                        concrete.extend(operand_var(o).map(k));
                        None
                    }
                    _ => None,
                };
                let Some((dst, c)) = call else { continue };
                match c.target.and_then(|f| prog.functions.get(f).map(|func| (f, func))) {
                    Some((f, callee)) => {
                        for (p, a) in callee.params.iter().zip(&c.args) {
                            if let Some(s) = operand_var(a) {
                                add(scope.key(Some(f), *p), s);
                            }
                        }
                        if let Some(d) = dst {
                            into.entry(d).or_default().extend(returns[f].iter().copied());
                        }
                    }
                    // A built-in: its result depends on its arguments, which it may need
                    // concrete unless it is one that works on any scalar term alike.
                    None => {
                        let name = prog.name(c.func);
                        for (i, s) in c.args.iter().enumerate().filter_map(|(i, a)| Some((i, operand_var(a)?))) {
                            if !symbolic_arg(name, i) {
                                concrete.push(k(s));
                            }
                            if let Some(d) = dst {
                                add(d, s);
                            }
                        }
                    }
                }
            }
        }
        Flows { into, branch_seeds: seeds, concrete_seeds: concrete, scope }
    }
}

/// A variable of the analysis: a name in a function's frame (scope `f + 1`) or at the top
/// level (scope 0), as `scope << 32 | name`.
type Key = u64;

/// Which names are local to a function: its parameters, and every name the top-level code
/// never mentions (only top-level code binds top-level variables, so a function's assignment
/// to such a name always binds it in the frame). Any other name may be the top-level binding
/// and counts as one variable for the whole program.
struct Scope {
    params: Vec<FxHashSet<Name>>,
    top: FxHashSet<Name>,
}

impl Scope {
    fn new(prog: &Program) -> Scope {
        let mut top = FxHashSet::default();
        for i in &prog.top {
            uses(&i.kind, &mut |n| {
                top.insert(n);
            });
            if let Some(n) = kill(&i.kind) {
                top.insert(n);
            }
            if let InstrKind::Assign { dst, .. } = &i.kind {
                top.insert(*dst);
            }
        }
        Scope { params: prog.functions.iter().map(|f| f.params.iter().copied().collect()).collect(), top }
    }

    fn key(&self, func: Option<FuncId>, n: Name) -> Key {
        match func {
            Some(f) if self.params.get(f).is_some_and(|p| p.contains(&n)) || !self.top.contains(&n) => {
                ((f as u64 + 1) << 32) | u64::from(n.0)
            }
            _ => u64::from(n.0),
        }
    }
}

/// Calls `f` with every name instruction `k` reads. `let x := …` counts as a read of `x`
/// (it pushes over the binding, which comes back at the `unlet`), and so does `unlet x`.
fn uses(k: &InstrKind, f: &mut dyn FnMut(Name)) {
    let op = |o: &Operand, f: &mut dyn FnMut(Name)| {
        if let Some(n) = operand_var(o) {
            f(n)
        }
    };
    match k {
        InstrKind::Label(_) | InstrKind::Goto { .. } => {}
        InstrKind::Assign { dst, expr, is_let } => {
            if *is_let {
                f(*dst);
            }
            match expr {
                Expr::Operand(o) | Expr::Unary(_, o) => op(o, f),
                Expr::Binary(_, a, b) => {
                    op(a, f);
                    op(b, f);
                }
                Expr::Call(c) => c.args.iter().for_each(|a| op(a, f)),
            }
        }
        InstrKind::Unlet(n) => f(*n),
        InstrKind::Sym(_, _, o) => {
            if let Some(o) = o {
                op(o, f)
            }
        }
        InstrKind::If { cond, .. } => op(cond, f),
        InstrKind::Assume(o) | InstrKind::Assert(o, _) | InstrKind::Return(o) => op(o, f),
        InstrKind::Call(c) => c.args.iter().for_each(|a| op(a, f)),
    }
}

/// The name instruction `k` overwrites (a plain assignment, a call's result, a `sym`).
fn kill(k: &InstrKind) -> Option<Name> {
    match k {
        InstrKind::Assign { dst, is_let: false, .. } => Some(*dst),
        InstrKind::Sym(n, _, _) => Some(*n),
        _ => None,
    }
}

/// Backward liveness over one body (bit sets of names), kept only at `at`. Each pass walks
/// the body backwards; a pass that changes nothing ends it, and the passes are bounded by
/// the body's length plus two (each pass that changes something settles at least one more
/// instruction along the longest loop-free chain).
/// Empty (every name live: merges only decline more) where one bit set per instruction would
/// exceed the optimiser's data-flow bound: N instructions over N names is N² bits.
fn liveness(body: &[crate::ipvl::Instr], names: usize, at: &FxHashSet<usize>) -> Vec<(usize, Vec<u64>)> {
    let words = names.div_ceil(64).max(1);
    let n = body.len();
    if (n + 1).saturating_mul(words) > crate::ipvl::opt::MAX_DATAFLOW_WORDS {
        return Vec::new();
    }
    let mut live_in: Vec<Vec<u64>> = vec![vec![0; words]; n + 1];
    for _ in 0..n + 2 {
        let mut changed = false;
        for i in (0..n).rev() {
            let mut out = vec![0u64; words];
            let succ: [Option<usize>; 2] = match &body[i].kind {
                InstrKind::Goto { target, .. } => [Some(*target), None],
                InstrKind::If { target, .. } => [Some(*target), Some(i + 1)],
                InstrKind::Return(_) => [None, None],
                _ => [Some(i + 1), None],
            };
            for s in succ.into_iter().flatten() {
                for (o, x) in out.iter_mut().zip(&live_in[s.min(n)]) {
                    *o |= x;
                }
            }
            if let Some(k) = kill(&body[i].kind) {
                out[k.0 as usize / 64] &= !(1u64 << (k.0 % 64));
            }
            uses(&body[i].kind, &mut |u| out[u.0 as usize / 64] |= 1u64 << (u.0 % 64));
            if out != live_in[i] {
                live_in[i] = out;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let mut keep: Vec<usize> = at.iter().copied().collect();
    keep.sort_unstable();
    keep.into_iter().map(|i| (i, std::mem::take(&mut live_in[i]))).collect()
}
