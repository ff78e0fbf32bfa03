//! Top-level definitions (`defun`, `defvar` and kin) and function bodies: the frame a
//! function's code runs in (its implicit block, its prologue of locals, its cleanups).

use super::*;
use crate::syntax::ast::{AstForm, DefGlobal, Defun, GlobalKind};

impl Lower<'_> {
    /// Compiles a top-level form (other than `load`, handled by the caller).
    pub fn top_form(&mut self, f: &Form) -> R<()> {
        self.span = self.rel(f);
        self.cells = cells::assigned_in_closures(f);
        let class = head_name(f).and_then(|h| forms::class(&h));
        match class {
            Some(forms::Class::DefineFunction) => match Defun::cast(f.clone()) {
                Some(d) => self.defun(&d),
                None => self.err(f, "expected a function definition"),
            },
            Some(forms::Class::DefineVariable) => {
                self.init_throw_state();
                match DefGlobal::cast(f.clone()) {
                    Some(d) => self.defvar(&d),
                    None => self.err(f, "expected a variable definition"),
                }
            }
            Some(forms::Class::IgnoredAtTop) => Ok(()),
            Some(forms::Class::DefineCondition) => self.define_condition(f),
            _ => {
                self.init_throw_state();
                self.expr(f)?;
                Ok(())
            }
        }
    }

    pub(super) fn defvar(&mut self, d: &DefGlobal) -> R<()> {
        let f = d.form();
        let Some(var) = d.name_symbol() else {
            return self.err(f, "expected a variable name");
        };
        let g = self.global_name(&var.name);
        let override_text = self.g.overrides.get(&var.name);
        // `defvar` assigns only an unbound variable (its value form is then not evaluated);
        // without a value (and no `--set`) it leaves the variable as it is.
        let flag = self.bound_flag(&var.name);
        let only_if_unbound = d.kind() == GlobalKind::Defvar;
        if only_if_unbound && d.value().is_none() && override_text.is_none() {
            return Ok(());
        }
        let skip = self.label("bound");
        if let (Some(flag), true) = (flag, only_if_unbound) {
            self.if_goto(Operand::Var(flag), skip);
        }
        let value = if let Some(text) = override_text {
            let p = crate::syntax::parse(text);
            match p.forms().first() {
                Some(vf) if p.errors.is_empty() => {
                    let vf = vf.clone();
                    // The override's text is not in the file: give its code the form's span.
                    let saved = (self.base, self.span);
                    self.base = 0;
                    let v = self.expr_in(&vf, Some(saved.1));
                    (self.base, self.span) = saved;
                    v?
                }
                _ => return self.err(f, format!("--set value `{text}` does not read as a Lisp value")),
            }
        } else {
            match d.value() {
                Some(init) => self.expr(&init)?,
                None => Val::nil(),
            }
        };
        self.assign(g, Expr::Operand(value.op));
        if let Some(flag) = flag {
            self.assign(flag, Expr::Operand(Operand::Bool(true)));
        }
        self.place_label(skip);
        Ok(())
    }

    /// Compiles `f` (text that is not in the file, such as a `--set` value) with every
    /// instruction attributed to `span`.
    pub(super) fn expr_in(&mut self, f: &Form, span: Option<(u32, u32)>) -> R<Val> {
        let start = self.body.code.len();
        let v = self.expr(f);
        if let Some(s) = span {
            for i in &mut self.body.code[start..] {
                i.loc.start = s.0;
                i.loc.end = s.1;
            }
        }
        v
    }

    pub(super) fn defun(&mut self, d: &Defun) -> R<()> {
        let f = d.form();
        let Some(name) = d.name_symbol() else {
            return self.err(f, "expected a function name");
        };
        let Some(params) = d.lambda_list() else {
            return self.err(f, "expected a parameter list");
        };
        let ll = match lambda_list(&params) {
            Ok(ll) => ll,
            Err((at, m)) => return self.err(&at, m),
        };
        if let Err((at, m)) = self.constant_parameters(&ll) {
            return self.err(&at, m);
        }
        let ipvl = names::function(&name.name);
        // The docstring (a string followed by more forms) is left out; declarations are skipped.
        let body = d.body();
        let loc = self.form_span();
        use crate::syntax::ast::DefunKind;
        self.plan_entry = d.kind() == DefunKind::DefTopLevelCramFunction;
        self.thread_entry = matches!(d.kind(), DefunKind::DefCramFunction | DefunKind::DefTopLevelCramFunction);
        let func = self.function_body(&ipvl, &ll, None, &body, &name.name, loc)?;
        self.defun = Some(self.functions.len());
        self.functions.push(func);
        Ok(())
    }

    /// Compiles a function body into an IPVL function. `lifted` is the lifted function (local
    /// function or branch, `lower/captures.rs`) it is the body of: its captured variables come
    /// after the regular parameters, once `finish` knows which they are.
    pub(super) fn function_body(
        &mut self,
        ipvl: &str,
        ll: &LambdaList,
        lifted: Option<usize>,
        body: &[Form],
        block: &str,
        loc: FormSpan,
    ) -> R<(Function<FormSpan>, usize)> {
        let cram_fn = std::mem::take(&mut self.thread_entry);
        let branch = block == super::par::BRANCH_BLOCK || cram_fn;
        let saved_body =
            std::mem::replace(&mut self.body, Body { in_fn: true, branch, cram_fn, lifted, ..Body::default() });
        let saved_fn = std::mem::replace(&mut self.fn_name, ipvl.to_string());
        let captured = lifted.map(|id| self.visible_by_name(id)).unwrap_or_default();
        let r = self.function_body_inner(ipvl, ll, &captured, body, block, loc);
        self.body = saved_body;
        self.fn_name = saved_fn;
        r
    }

    pub(super) fn function_body_inner(
        &mut self,
        ipvl: &str,
        ll: &LambdaList,
        captured: &[(String, Name)],
        body: &[Form],
        block: &str,
        loc: FormSpan,
    ) -> R<(Function<FormSpan>, usize)> {
        let plan = std::mem::take(&mut self.plan_entry);
        if self.body.cram_fn {
            // Before the parameters' bindings, which are the thread's own.
            self.cram_fn_entry(block, plan);
        }
        let params = self.bind_params(ll, captured)?;
        if plan {
            // A `def-top-level-cram-function` runs its body as a plan (as `top-level`).
            self.enter_plan();
        }
        // The function is an implicit block named after it (the parameters' bindings are
        // undone once, below, on every way out). A CRAM function's own block is outside
        // its thread (`lower/par.rs`).
        let thread = self.body.cram_fn;
        let v =
            self.block(block, body, |me| if thread { me.in_thread(|me| me.progn(body)) } else { me.progn(body) })?;
        self.run_cleanups(0);
        self.emit(InstrKind::Return(v.op));
        // Prologue: declare every local in this frame (so that no assignment falls back to a
        // top-level binding of the same name).
        let mut code = Vec::new();
        let mut seen = FxHashSet::default();
        for n in std::mem::take(&mut self.body.locals) {
            if seen.insert(n) && !params.contains(&n) {
                code.push(Instr {
                    kind: InstrKind::Assign { dst: n, expr: Expr::Operand(Operand::Bool(false)), is_let: true },
                    loc,
                });
            }
        }
        let prologue = code.len();
        code.append(&mut self.body.code);
        if resolve_labels(&mut code).is_err() {
            self.diag(Severity::Error, self.span, "internal: unresolved label".into());
            return Err(());
        }
        let fname = self.name(ipvl);
        self.source(fname, block);
        self.end_frame(fname, &code, prologue);
        let display = Some(Arc::from(block.to_lowercase().as_str()));
        Ok((Function { name: fname, display, params, body: code, loc }, prologue))
    }

    pub(super) fn run_cleanups(&mut self, depth: usize) {
        while self.body.cleanups.len() > depth {
            match self.body.cleanups.pop() {
                Some(c) => self.emit_cleanup(&c),
                None => break,
            }
        }
    }

    pub(super) fn emit_cleanup(&mut self, c: &Cleanup) {
        match c {
            Cleanup::Unlet(n) => self.emit(InstrKind::Unlet(*n)),
            Cleanup::Restore { global, saved } => self.assign(*global, Expr::Operand(Operand::Var(*saved))),
            // Never reached: an `unwind-protect` pops its own entry, and exits through one
            // go to its cleanup block (`Lower::leave_to_block`); propagation stops at its
            // handler, which is above it.
            Cleanup::Forms { .. } => {}
        }
    }

    // ----- expressions -----
}
