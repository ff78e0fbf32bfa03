//! Bindings and assignment: `let`/`let*`, `setq`/`setf` of variables and list places.

use super::*;
use crate::syntax::ast::{AstForm, Let};

/// A place whose subforms are evaluated (see [`Lower::place`]).
pub(super) enum Place {
    Var(Form),
    /// Element `index` (evaluated) of the list `list` (evaluated after the index, as SBCL
    /// does); `head` the accessor.
    Elem {
        index: Operand,
        head: String,
        list: Operand,
    },
}

impl Lower<'_> {
    /// Binds `lisp` to the value in `v` in the current scope (lexical or dynamic).
    pub(super) fn bind(&mut self, lisp: &str, v: Operand) {
        self.check_bindable(lisp);
        if self.g.specials.contains(lisp) {
            let g = self.global_name(lisp);
            // A tracked global is bound inside the binding, and as before after it.
            let flag = self.bound_flag(lisp);
            let depth = self.special_binding(lisp);
            for (n, v) in [(Some(g), v)].into_iter().chain([(flag, Operand::Bool(true))]).chain(depth) {
                let Some(n) = n else { continue };
                if self.body.in_fn {
                    let saved = self.tmp();
                    self.assign(saved, Expr::Operand(Operand::Var(n)));
                    self.assign(n, Expr::Operand(v));
                    self.body.cleanups.push(Cleanup::Restore { global: n, saved });
                } else {
                    // At top level a `let` binding of the global shadows it for callees too.
                    self.emit(InstrKind::Assign { dst: n, expr: Expr::Operand(v), is_let: true });
                    self.body.cleanups.push(Cleanup::Unlet(n));
                }
            }
            self.body.scopes.push((lisp.to_string(), Binding::Special));
        } else if self.needs_cell(lisp) {
            let b = self.alloc_cell(lisp, v);
            self.body.scopes.push((lisp.to_string(), b));
        } else {
            let n = self.local_var(lisp);
            self.assign(n, Expr::Operand(v));
            if !self.body.in_fn {
                self.body.cleanups.push(Cleanup::Unlet(n));
            }
            self.body.scopes.push((lisp.to_string(), Binding::Lexical(n)));
        }
    }

    /// Binding a constant (a `defconstant`, Common Lisp's `most-positive-fixnum`, …) is an
    /// error in SBCL: one at the form being compiled (`let` reports it at its binding).
    pub(super) fn check_bindable(&mut self, lisp: &str) {
        if self.g.constants.contains(lisp) {
            let msg = format!("cannot bind `{}`: it is a constant", lisp.to_lowercase());
            self.diag(Severity::Error, self.span, msg);
        }
    }

    pub(super) fn let_form(&mut self, f: &Form) -> R<Val> {
        let Some(l) = Let::cast(f.clone()) else { return self.err(f, "expected a `let`") };
        let star = l.is_star();
        let Some(bindings) = l.binding_list() else { return self.err(f, "`let` needs a binding list") };
        if !bindings.is_list() && bindings.as_symbol().is_none_or(|s| s.name != "NIL") {
            return self.err(&bindings, "expected a list of bindings");
        }
        let list = l.bindings();
        let body = l.body();
        self.scoped(|me| {
            let mut pending = Vec::new();
            for b in &list {
                if b.form.is_list() && b.form.items().len() > 2 {
                    return me.err(&b.form, "a `let` binding is `(variable value)`: this one has more forms");
                }
                let Some(var) = b.var.as_ref().and_then(|v| v.as_symbol()).filter(|s| !s.keyword) else {
                    return me.err(&b.form, "expected a variable name");
                };
                if let Some(m) = me.constant_binding(&var) {
                    return me.err(&b.form, m);
                }
                if let Err(m) = crate::compile::packages::plan_symbol(&var) {
                    return me.err(&b.form, m);
                }
                // SBCL: "The variable X occurs more than once in the LET." (a program-error).
                if !star
                    && list.iter().take_while(|o| !std::ptr::eq(*o, b)).any(|o| {
                        o.var
                            .as_ref()
                            .and_then(|v| v.as_symbol())
                            .is_some_and(|s| s.name == var.name && s.package == var.package)
                    })
                {
                    return me.err(
                        &b.form,
                        format!("the variable `{}` occurs more than once in the `let`", var.name.to_lowercase()),
                    );
                }
                let v = match &b.init {
                    Some(i) => me.expr(i)?,
                    None => Val::nil(),
                };
                if star {
                    me.bind(&var.name, v.op);
                } else {
                    // `let`: all initial values first, then the bindings.
                    let v = me.spill_var(v);
                    pending.push((var.name, v.op));
                }
            }
            for (name, op) in pending {
                me.bind(&name, op);
            }
            let mut body = &body[..];
            while body.first().is_some_and(|b| b.is_list() && head_name(b).as_deref() == Some("DECLARE")) {
                body = &body[1..];
            }
            // The result must survive the `unlet`s.
            let v = me.progn(body)?;
            Ok(me.spill_var(v))
        })
    }

    pub(super) fn setq(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        if !args.len().is_multiple_of(2) {
            return self.err(f, "`setq`/`setf` need place/value pairs");
        }
        let mut last = Val::nil();
        for pair in args.chunks(2) {
            // The place's subforms first, then the value (CLHS 5.1.1.1).
            let p = self.place(&pair[0])?;
            let v = self.expr(&pair[1])?;
            let v = self.spill_var(v);
            self.write_place(&p, v.op.clone())?;
            last = v;
        }
        Ok(last)
    }

    /// Evaluates the subforms of a place once, left to right (CLHS 5.1.1.1), so that its read
    /// and its write use the same values: a variable, or `(car l)`, `(first l)`, `(second l)`,
    /// `(third l)`, `(nth i l)` of any list form `l` (the write changes the cell itself, seen
    /// wherever the list is, `engine::cells`).
    pub(super) fn place(&mut self, place: &Form) -> R<Place> {
        if place.as_symbol().is_some() {
            return Ok(Place::Var(place.clone()));
        }
        if place.is_list() {
            let head = head_name(place).unwrap_or_default();
            let items = place.items();
            let (index, target) = match (head.as_str(), items.len()) {
                ("CAR" | "FIRST", 2) => (Operand::Int(0.into()), &items[1]),
                ("SECOND", 2) => (Operand::Int(1.into()), &items[1]),
                ("THIRD", 2) => (Operand::Int(2.into()), &items[1]),
                ("NTH", 3) => {
                    let i = self.expr(&items[1])?;
                    (self.spill_var(i).op, &items[2])
                }
                _ => return self.err(
                    place,
                    "only variables and `(car l)`, `(first l)`, `(second l)`, `(third l)`, `(nth i l)` can be assigned",
                ),
            };
            let list = self.expr(target)?;
            let list = self.spill_var(list).op;
            return Ok(Place::Elem { index, head, list });
        }
        self.err(place, "this place cannot be assigned")
    }

    /// The current value of an evaluated place, safe from later assignments.
    pub(super) fn read_place(&mut self, p: &Place) -> R<Val> {
        match p {
            Place::Var(v) => {
                let v = self.expr(v)?;
                Ok(self.spill_var(v))
            }
            Place::Elem { index, head, list, .. } => {
                let v = if matches!(head.as_str(), "CAR" | "FIRST") {
                    self.call_builtin("car", vec![list.clone()])
                } else {
                    self.call_builtin("nth", vec![index.clone(), list.clone()])
                };
                Ok(Val::of(v))
            }
        }
    }

    /// Assigns `v` to an evaluated place.
    pub(super) fn write_place(&mut self, p: &Place, v: Operand) -> R<()> {
        match p {
            Place::Var(f) => self.store(f, v),
            Place::Elem { index, head, list } => {
                // Lisp changes the cons it read, wherever it is: `set_nth` writes the cell in
                // every list of the state holding it, the variable's too (if the value form
                // assigned the variable meanwhile, its new list is untouched, as in Lisp).
                let shown = Operand::Str(Arc::from(head.to_lowercase().as_str()));
                self.call_builtin("set_nth", vec![index.clone(), list.clone(), v, shown]);
                Ok(())
            }
        }
    }

    /// Assigns `v` to a place (its subforms evaluated here).
    pub(super) fn store(&mut self, place: &Form, v: Operand) -> R<()> {
        if let Some(s) = place.as_symbol() {
            if s.keyword || s.name == "T" || s.name == "NIL" {
                return self.err(place, "cannot assign to a constant");
            }
            if self.g.constants.contains(&s.name) && self.lookup(&s.name).is_none() {
                return self.err(
                    place,
                    format!("cannot assign `{}`: it is a constant (`defconstant`)", s.name.to_lowercase()),
                );
            }
            let dst = match self.lookup(&s.name) {
                Some(Binding::Lexical(n)) => n,
                Some(Binding::Cell { r, store }) => {
                    self.write_cell(r, store, v);
                    return Ok(());
                }
                Some(Binding::Captured(_)) => {
                    return self.err(place, format!("assigning `{}`, a variable of an enclosing function, from a local function is not in the verifiable subset yet", s.name.to_lowercase()));
                }
                Some(Binding::Special) => self.global_name(&s.name),
                None if self.g.specials.contains(&s.name) => self.global_name(&s.name),
                None => {
                    // SBCL's package lock: `(setq list 5)` of an unbound symbol of Common Lisp.
                    if s.package.as_deref().is_none_or(|p| p == "CL" || p == "COMMON-LISP")
                        && crate::compile::packages::cl_external(&s.name)
                    {
                        return self.err(place, format!("cannot assign `{}`: it is a symbol of Common Lisp (the package `COMMON-LISP` is locked)", s.name.to_lowercase()));
                    }
                    self.write_undeclared(&s.name, v);
                    return Ok(());
                }
            };
            self.assign(dst, Expr::Operand(v));
            if !matches!(self.lookup(&s.name), Some(Binding::Lexical(_))) {
                if let Some(flag) = self.bound_flag(&s.name) {
                    self.assign(flag, Expr::Operand(Operand::Bool(true)));
                }
            }
            return Ok(());
        }
        let p = self.place(place)?;
        self.write_place(&p, v)
    }

    pub(super) fn var_operand(&mut self, lisp: &str) -> Operand {
        match self.lookup(lisp) {
            Some(Binding::Lexical(n) | Binding::Captured(n)) => Operand::Var(n),
            Some(Binding::Cell { r, store }) => self.read_cell(r, store),
            _ => Operand::Var(self.global_name(lisp)),
        }
    }

    pub(super) fn store_var(&mut self, lisp: &str, v: Operand) {
        let dst = match self.lookup(lisp) {
            Some(Binding::Lexical(n)) => n,
            Some(Binding::Cell { r, store }) => return self.write_cell(r, store, v),
            _ => self.global_name(lisp),
        };
        self.assign(dst, Expr::Operand(v));
    }

    /// Why the symbol `s` cannot be bound as a variable, if it cannot: `nil`, `t`, a keyword
    /// and a `defconstant`'s name are constants, and binding one (by `let`, a parameter of any
    /// kind, `dolist`, `loop for`, …) is a program-error in SBCL, at compile time.
    pub(super) fn constant_binding(&self, s: &crate::syntax::Symbol) -> Option<String> {
        if s.keyword {
            return Some(format!("cannot bind `:{}`: it is a constant (a keyword)", s.name.to_lowercase()));
        }
        let cl = s.package.as_deref().is_none_or(|p| ["CL", "COMMON-LISP"].contains(&p));
        (self.g.constants.contains(&s.name) || (cl && ["NIL", "T"].contains(&s.name.as_str())))
            .then(|| format!("cannot bind `{}`: it is a constant", s.name.to_lowercase()))
    }

    /// The variable that the form `v` binds: a symbol that is not a constant
    /// ([`Self::constant_binding`]), else an error at `v`.
    pub(super) fn binding_variable(&mut self, v: &Form) -> R<crate::syntax::Symbol> {
        let Some(s) = v.as_symbol() else {
            return self.err(v, "expected a variable name");
        };
        if let Err(m) = crate::compile::packages::plan_symbol(&s) {
            return self.err(v, m);
        }
        match self.constant_binding(&s) {
            Some(m) => self.err(v, m),
            None => Ok(s),
        }
    }
}
