//! Shared cells for lexical variables that a local function (`flet`/`labels`) or a branch
//! of `par`/`pursue`/`try-all` assigns. Local functions and branches are lifted into IPVL
//! functions that receive the lexicals around them as arguments, so an assignment there
//! would change a copy; Lisp's closures share the binding instead. Such a variable lives in a
//! *cell*: element `r` of a global list `_C…` (one per binding site, bound to the empty list
//! at the start of the program), where `r` is allocated when the binding is made (the list's
//! length, then the initial value appended), so every activation (recursion, re-entry, a loop
//! iteration) gets its own cell. The binder and every lifted function hold `r` (passed by
//! value like any captured variable) and read and write the element through it; branches run
//! as interleaved tasks share the global, so each sees the others' writes.
//!
//! Which variables: every name that appears in a place of an assignment (`setq`, `setf`,
//! `incf`, `decf`, `push`, `pop`) inside a local function or a branch anywhere in the
//! top-level form. By name, ignoring shadowing: a variable made a cell needlessly behaves
//! the same, only its accesses cost more. Cells are never freed (they cannot escape: the
//! subset has no function objects), so a path allocates at most one per binding it runs.

use super::*;

/// Heads that assign a place, and which of their arguments are places.
fn places(head: &str, n_args: usize) -> Vec<usize> {
    match head {
        "SETQ" | "SETF" => (0..n_args).step_by(2).collect(),
        "INCF" | "DECF" | "POP" => vec![0],
        "PUSH" => vec![1],
        _ => Vec::new(),
    }
}

/// The names assigned inside a local function or a concurrent branch anywhere in `f`.
pub(super) fn assigned_in_closures(f: &Form) -> FxHashSet<String> {
    let mut out = FxHashSet::default();
    walk(f, false, &mut out);
    out
}

/// `inside`: whether `f` is in the body of a local function or a branch. The recursion is
/// as deep as the form, which the reader bounds (`syntax::MAX_NESTING`).
fn walk(f: &Form, inside: bool, out: &mut FxHashSet<String>) {
    let items = f.items();
    if !f.is_list() {
        for i in &items {
            walk(i, inside, out);
        }
        return;
    }
    let head = head_name(f).unwrap_or_default();
    let args = items.get(1..).unwrap_or_default();
    if inside {
        for k in places(&head, args.len()) {
            if let Some(p) = args.get(k) {
                symbols(p, out);
            }
        }
    }
    match head.as_str() {
        "FLET" | "LABELS" => {
            if let Some((defs, body)) = args.split_first() {
                // Each definition's lambda list (defaults) and body run in the local function.
                for d in defs.items() {
                    for part in d.items().iter().skip(1) {
                        walk(part, true, out);
                    }
                }
                for b in body {
                    walk(b, inside, out);
                }
            }
        }
        "PAR" | "PURSUE" | "TRY-ALL" => {
            for b in args {
                walk(b, true, out);
            }
        }
        _ => {
            for i in &items {
                walk(i, inside, out);
            }
        }
    }
}

/// Every symbol in a place (the variable, or the list variable and index of `(nth i x)`).
fn symbols(p: &Form, out: &mut FxHashSet<String>) {
    if let Some(s) = p.as_symbol() {
        out.insert(s.name);
        return;
    }
    for i in p.items() {
        symbols(&i, out);
    }
}

impl Lower<'_> {
    /// Whether a lexical binding of `lisp` must be a cell (see the module comment).
    pub(super) fn needs_cell(&self, lisp: &str) -> bool {
        self.cells.contains(lisp)
    }

    /// Allocates a cell holding `v` for a new binding of `lisp` and returns the binding; the
    /// reference is a lexical of the current body (unbound at the end of a top-level scope).
    pub(super) fn alloc_cell(&mut self, lisp: &str, v: Operand) -> Binding {
        self.counter += 1;
        let store = self.name(&format!("_C{}_{}", self.counter, self.cell_prefix));
        if !self.nil_globals.contains(&store) {
            self.nil_globals.push(store);
        }
        let r = self.local_var(lisp);
        let length = self.name("length");
        self.assign(r, Expr::Call(Call { func: length, target: None, args: vec![Operand::Var(store)] }));
        let one = self.call_builtin("list", vec![v]);
        let append = self.name("append");
        self.assign(store, Expr::Call(Call { func: append, target: None, args: vec![Operand::Var(store), one] }));
        if !self.body.in_fn {
            self.body.cleanups.push(Cleanup::Unlet(r));
        }
        self.cell_of.insert(r, store);
        Binding::Cell { r, store }
    }

    /// The binding of a captured variable whose value arrives in parameter `p`: a cell if
    /// the enclosing body passed a cell's reference.
    pub(super) fn captured_binding(&self, p: Name) -> Binding {
        match self.cell_of.get(&p) {
            Some(&store) => Binding::Cell { r: p, store },
            None => Binding::Captured(p),
        }
    }

    /// The value in a cell, in a temporary.
    pub(super) fn read_cell(&mut self, r: Name, store: Name) -> Operand {
        self.call_builtin("nth", vec![Operand::Var(r), Operand::Var(store)])
    }

    /// Assigns `v` to a cell: `set_nth` writes the store's cons cell in place (it returns the
    /// value written, which is dropped).
    pub(super) fn write_cell(&mut self, r: Name, store: Name, v: Operand) {
        let shown = Operand::Str(Arc::from("nth"));
        self.call_builtin("set_nth", vec![Operand::Var(r), Operand::Var(store), v, shown]);
    }
}
