//! Captured variables of lifted functions: `flet`/`labels` local functions and the branches
//! of `par`, `pursue` and `try-all`, each compiled to an IPVL function of its own that gets
//! the bindings of the enclosing scopes it needs as extra trailing arguments.
//!
//! A binding is identified by its IPVL name, unique in the top-level form; a lifted function
//! receives it under that same name. Which bindings a function needs is known only once the
//! whole form is compiled: those its own code mentions and, transitively, those the lifted
//! functions it calls need — which may be bindings that its own scope shadows (`h8` calls
//! `h5`, which reads an outer `v` that is rebound around `h8`), so they cannot be found by
//! Lisp name at the call. Hence every call of a lifted function is emitted with its regular
//! arguments only and recorded; [`Lower::resolve_captures`] (at `finish`) computes the needs,
//! a least fixpoint, and appends them to each lifted function's parameters and to the
//! arguments of every call. A call passes `Var(n)` for each needed binding `n`: in the
//! binder's frame `n` is live (the call is inside its scope, though perhaps shadowed), and a
//! lifted caller has `n` among its own candidates, so the fixpoint makes it need `n` too.
//! Cells (`cells.rs`) are passed as their reference `r`, so their identity is kept.

use super::*;

/// A lifted function of the form being compiled.
pub(super) struct Lifted {
    /// The IPVL function's name.
    fname: Name,
    /// The bindings visible where it is defined, outermost first, with the Lisp name each is
    /// visible under there (`None`: shadowed there; it may only be passed on).
    pub(super) visible: Vec<(Option<String>, Name)>,
    /// The bindings of `visible` its own code mentions.
    uses: FxHashSet<Name>,
    /// The lifted functions its own code calls.
    calls: Vec<usize>,
}

/// A call of the lifted function `callee` at instruction `at` of the function named `frame`
/// (`None`: the top-level code).
pub(super) struct LiftedCall {
    frame: Option<Name>,
    at: usize,
    callee: usize,
}

/// Every variable an instruction mentions (read, assigned or unbound).
fn mentions(k: &InstrKind, f: &mut impl FnMut(Name)) {
    let op = |o: &Operand, f: &mut dyn FnMut(Name)| {
        if let Operand::Var(n) = o {
            f(*n)
        }
    };
    match k {
        InstrKind::Assign { dst, expr, .. } => {
            f(*dst);
            match expr {
                Expr::Operand(a) | Expr::Unary(_, a) => op(a, f),
                Expr::Binary(_, a, b) => {
                    op(a, f);
                    op(b, f)
                }
                Expr::Call(c) => c.args.iter().for_each(|a| op(a, f)),
            }
        }
        InstrKind::Call(c) => c.args.iter().for_each(|a| op(a, f)),
        InstrKind::Unlet(n) => f(*n),
        InstrKind::Sym(n, _, name) => {
            f(*n);
            if let Some(a) = name {
                op(a, f)
            }
        }
        InstrKind::If { cond: a, .. } | InstrKind::Assume(a) | InstrKind::Assert(a, _) | InstrKind::Return(a) => {
            op(a, f)
        }
        InstrKind::Label(_) | InstrKind::Goto { .. } => {}
    }
}

impl Lower<'_> {
    /// Registers a lifted function `ipvl` defined here (before its body or any call of it is
    /// compiled): the bindings it may capture are every lexical binding visible here, shadowed
    /// ones too, and those the current lifted function may itself capture.
    pub(super) fn new_lifted(&mut self, ipvl: &str) -> usize {
        let mut visible: Vec<(Option<String>, Name)> = match self.body.lifted {
            Some(id) => self.lifted[id].visible.iter().map(|(_, n)| (None, *n)).collect(),
            None => Vec::new(),
        };
        let mut at: FxHashMap<Name, usize> = visible.iter().enumerate().map(|(i, (_, n))| (*n, i)).collect();
        for (_, b) in &self.body.scopes {
            if let Binding::Lexical(n) | Binding::Captured(n) | Binding::Cell { r: n, .. } = b {
                at.entry(*n).or_insert_with(|| {
                    visible.push((None, *n));
                    visible.len() - 1
                });
            }
        }
        // The innermost binding of each name is what a reference to it finds (as `lookup`).
        let mut seen: FxHashSet<&str> = FxHashSet::default();
        for (lisp, b) in self.body.scopes.iter().rev() {
            if !seen.insert(lisp.as_str()) {
                continue;
            }
            if let Binding::Lexical(n) | Binding::Captured(n) | Binding::Cell { r: n, .. } = b {
                if let Some(&i) = at.get(n) {
                    visible[i].0 = Some(lisp.clone());
                }
            }
        }
        let fname = self.name(ipvl);
        self.lifted.push(Lifted { fname, visible, uses: FxHashSet::default(), calls: Vec::new() });
        self.lifted.len() - 1
    }

    /// The captured bindings a lifted function's body sees by name, outermost first.
    pub(super) fn visible_by_name(&self, id: usize) -> Vec<(String, Name)> {
        self.lifted[id].visible.iter().filter_map(|(l, n)| l.clone().map(|l| (l, *n))).collect()
    }

    /// A call of the lifted function `id` with its regular arguments `ops`; the captured ones
    /// are appended by `resolve_captures`.
    pub(super) fn call_lifted(&mut self, ipvl: &str, lisp: &str, id: usize, ops: Vec<Operand>) -> Val {
        let at = self.body.code.len();
        self.body.calls.push((at, id));
        self.call_user(ipvl, lisp, ops)
    }

    /// At the end of a function body (its final `code`, whose first `prologue` instructions
    /// are the prologue): records its calls of lifted functions, and if it is lifted itself,
    /// which of its candidate bindings its code mentions.
    pub(super) fn end_frame(&mut self, fname: Name, code: &[Instr<FormSpan>], prologue: usize) {
        let calls = std::mem::take(&mut self.body.calls);
        if let Some(id) = self.body.lifted {
            let cands: FxHashSet<Name> = self.lifted[id].visible.iter().map(|(_, n)| *n).collect();
            let mut uses = FxHashSet::default();
            for i in code {
                mentions(&i.kind, &mut |n| {
                    if cands.contains(&n) {
                        uses.insert(n);
                    }
                });
            }
            let l = &mut self.lifted[id];
            l.uses = uses;
            l.calls = calls.iter().map(|c| c.1).collect();
        }
        for (at, callee) in calls {
            self.lifted_calls.push(LiftedCall { frame: Some(fname), at: prologue + at, callee });
        }
    }

    /// Computes what each lifted function captures and adds those bindings to its parameters
    /// and to every call of it (see the module comment); `top` is the top-level code. A call
    /// that cannot be completed is an internal error (unless the form failed already).
    pub(super) fn resolve_captures(&mut self, top: &mut [Instr<FormSpan>], failed: bool) {
        for (at, callee) in std::mem::take(&mut self.body.calls) {
            self.lifted_calls.push(LiftedCall { frame: None, at, callee });
        }
        if self.lifted.is_empty() {
            return;
        }
        let cands: Vec<FxHashSet<Name>> =
            self.lifted.iter().map(|l| l.visible.iter().map(|(_, n)| *n).collect()).collect();
        let mut needs: Vec<FxHashSet<Name>> = self.lifted.iter().map(|l| l.uses.clone()).collect();
        // Least fixpoint: a function needs what its callees need of its own candidates. Each
        // round but the last adds a binding, so the rounds are bounded by their total number.
        let bound = cands.iter().map(|c| c.len()).sum::<usize>() + 1;
        for _ in 0..bound {
            let mut changed = false;
            for id in 0..self.lifted.len() {
                for &c in &self.lifted[id].calls {
                    if c == id {
                        continue;
                    }
                    let add: Vec<Name> =
                        needs[c].iter().filter(|n| cands[id].contains(n) && !needs[id].contains(n)).copied().collect();
                    changed |= !add.is_empty();
                    needs[id].extend(add);
                }
            }
            if !changed {
                break;
            }
        }
        let ordered: Vec<Vec<Name>> = self
            .lifted
            .iter()
            .zip(&needs)
            .map(|(l, need)| l.visible.iter().map(|(_, n)| *n).filter(|n| need.contains(n)).collect())
            .collect();
        let index: FxHashMap<Name, usize> = self.functions.iter().enumerate().map(|(i, (f, _))| (f.name, i)).collect();
        for (l, caps) in self.lifted.iter().zip(&ordered) {
            if let Some(&i) = index.get(&l.fname) {
                self.functions[i].0.params.extend(caps.iter().copied());
            }
        }
        // What each calling function binds itself: its parameters (captured ones included
        // now) and the locals its prologue declares.
        let mut own: FxHashMap<usize, FxHashSet<Name>> = FxHashMap::default();
        let mut broken = false;
        for call in std::mem::take(&mut self.lifted_calls) {
            let caps = &ordered[call.callee];
            let code = match call.frame {
                None => &mut *top,
                Some(f) => match index.get(&f) {
                    Some(&i) => {
                        let (func, prologue) = &self.functions[i];
                        let own = own.entry(i).or_insert_with(|| {
                            let declared = func.body[..*prologue].iter().filter_map(|p| match &p.kind {
                                InstrKind::Assign { dst, .. } => Some(*dst),
                                _ => None,
                            });
                            func.params.iter().copied().chain(declared).collect()
                        });
                        broken |= caps.iter().any(|n| !own.contains(n));
                        &mut self.functions[i].0.body
                    }
                    // The caller failed to compile (an error was reported).
                    None => continue,
                },
            };
            match code.get_mut(call.at).map(|i| &mut i.kind) {
                Some(InstrKind::Assign { expr: Expr::Call(c), .. }) if c.func == self.lifted[call.callee].fname => {
                    c.args.extend(caps.iter().map(|n| Operand::Var(*n)));
                }
                _ => broken = true,
            }
        }
        if broken && !failed && !self.diags.iter().any(|d| d.severity == Severity::Error) {
            self.diag(
                Severity::Error,
                self.span,
                "internal: a captured variable of a local function is not in its caller's frame".into(),
            );
        }
    }
}
