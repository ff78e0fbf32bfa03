//! `par`, `pursue` and `try-all`: each branch is lifted into a function (the lexical
//! variables in scope are passed by value, as to a local function, so a branch cannot assign
//! them), then `par_spawn(kind, k)`, one call per branch and `par_join()` hand them to the
//! engine's scheduler (`engine/sched.rs`), which runs the calls as tasks interleaved at each
//! `perform` and resumes after the join with `(nil value nil)`, `(t tag value)` (a branch's
//! throw, re-raised here: a failure propagates) or, for `try-all`, `(:all failures)` (all
//! failed: a `composite-failure`).

use super::*;

pub(super) const BRANCH_BLOCK: &str = "\u{1}BRANCH";
/// How many special bindings are in effect (in programs with concurrent forms).
const SPECIALS: &str = "_specials";
/// Whether branches of a concurrent form are running.
const IN_BRANCHES: &str = "_inbranches";
/// How many `unwind-protect`s of the running task are in effect (in programs with concurrent
/// forms; the scheduler keeps it per task, by this name).
pub(crate) const UNWINDING: &str = "_unwinding";
/// In programs with failure handlers: how many special bindings and `unwind-protect`s are in
/// effect, and that count at the last signal (`with-failure-handling` runs its clauses after
/// unwinding; CRAM before, which differs only if one of them lies in between).
pub(crate) const BETWEEN: &str = "_between";
pub(crate) const BETWEEN_AT_SIGNAL: &str = "_between_sig";

impl Lower<'_> {
    /// At the start of every top-level form: no special binding, no branch running.
    pub(super) fn init_par_state(&mut self) {
        if self.g.handles {
            for v in [BETWEEN, BETWEEN_AT_SIGNAL] {
                let n = self.name(v);
                self.assign(n, Expr::Operand(Operand::Int(0.into())));
            }
        }
        if self.g.par {
            let n = self.name(SPECIALS);
            self.assign(n, Expr::Operand(Operand::Int(0.into())));
            let b = self.name(IN_BRANCHES);
            self.assign(b, Expr::Operand(Operand::Bool(false)));
            let u = self.name(UNWINDING);
            self.assign(u, Expr::Operand(Operand::Int(0.into())));
        }
    }

    /// Before a binding of the special `lisp`: in a program with concurrent forms, a binding
    /// made while branches run is `unsupported` (CRAM's branches are threads: a thread's
    /// binding is its own, which seecer's shared globals do not model). Returns the counter
    /// of special bindings and its new value, to be bound with the special.
    pub(super) fn special_binding(&mut self, lisp: &str) -> Vec<(Option<Name>, Operand)> {
        let mut out = Vec::new();
        if self.g.handles {
            let n = self.name(BETWEEN);
            let more = self.binop(BinOp::Add, Operand::Var(n), Operand::Int(1.into()));
            out.push((Some(n), more));
        }
        if !self.g.par {
            return out;
        }
        let b = self.name(IN_BRANCHES);
        let ok = self.label("notinbranch");
        let not = self.binop_unary_not(Operand::Var(b));
        self.if_goto(not, ok);
        let msg = format!(
            "binding the special variable `{}` in a branch of `par`, `pursue` or `try-all`: CRAM's branches are threads, whose bindings are their own",
            lisp.to_lowercase()
        );
        self.call_builtin("unsupported", vec![Operand::Str(Arc::from(msg.as_str()))]);
        self.place_label(ok);
        let n = self.name(SPECIALS);
        let more = self.binop(BinOp::Add, Operand::Var(n), Operand::Int(1.into()));
        out.push((Some(n), more));
        out
    }

    /// Binds the flag that branches are running, until the current scope ends.
    fn bind_in_branches(&mut self) {
        let b = self.name(IN_BRANCHES);
        self.bind_true(b);
    }

    /// Sets the global flag `b` until the current scope ends (restored on every exit).
    fn bind_true(&mut self, b: Name) {
        if self.body.in_fn {
            let saved = self.tmp();
            self.assign(saved, Expr::Operand(Operand::Var(b)));
            self.assign(b, Expr::Operand(Operand::Bool(true)));
            self.body.cleanups.push(Cleanup::Restore { global: b, saved });
        } else {
            self.emit(InstrKind::Assign { dst: b, expr: Expr::Operand(Operand::Bool(true)), is_let: true });
            self.body.cleanups.push(Cleanup::Unlet(b));
        }
    }
}

/// Whether a plan runs: CRAM's `top-level` (and a `def-top-level-cram-function`) runs its
/// body as a plan; `par`, `pursue` and `try-all` outside one signal the `simple-error` "'PAR'
/// form not inside a plan." (observed with the real CRAM, `/work/shared/tools/cram-oracle`).
const IN_PLAN: &str = "_inplan";

impl Lower<'_> {
    /// The flag that a plan runs (bound to `nil` at the start of the program).
    fn in_plan_flag(&mut self) -> Name {
        let n = self.name(IN_PLAN);
        if !self.nil_globals.contains(&n) {
            self.nil_globals.push(n);
        }
        n
    }

    /// Signals the Lisp error `msg` (a `simple-error`, which a handler of it may take).
    fn signal_error(&mut self, msg: &str) {
        let vals = vec![Val::of(Operand::Str(Arc::from(msg)))];
        if self.g.handles {
            self.error_with_handlers(vals);
        } else {
            self.call_builtin("error", vals.into_iter().map(|v| v.op).collect());
        }
    }

    /// Entering a plan (`top-level`, a `def-top-level-cram-function`'s body): the flag is set
    /// until the current scope ends. CRAM also signals "top-level calls cannot be nested." for
    /// a top-level inside another; seecer does not (the paper's Wumpus plans call a
    /// `def-top-level-cram-function` inside `top-level`), see docs/cpl.md.
    pub(super) fn enter_plan(&mut self) {
        let n = self.in_plan_flag();
        self.bind_true(n);
    }

    /// `(top-level body…)`: the body as a plan, which CRAM runs in a thread of its own (the
    /// root task's): see [`Lower::in_thread`].
    pub(super) fn top_level(&mut self, body: &[Form]) -> R<Val> {
        self.no_special_bound("`top-level`", "its body");
        self.scoped(|me| {
            me.enter_plan();
            me.in_thread(|me| me.progn(body))
        })
    }

    /// Compiles `body` as code CRAM runs in another thread, waiting for it (`top-level`'s
    /// body, a CRAM function's inside its own block): a block outside is out of its reach (a `return-from` to one is an error,
    /// `Body::block_barrier`), and a throw no catch inside takes is the uncaught-throw error
    /// at its edge, but for failures, which go on outward (`control_flow.rs`).
    pub(super) fn in_thread(&mut self, body: impl FnOnce(&mut Self) -> R<Val>) -> R<Val> {
        let saved = std::mem::replace(&mut self.body.block_barrier, self.body.blocks.len());
        if self.g.throws {
            self.push_thread_edge();
        }
        let v = body(self);
        if self.g.throws {
            self.pop_thread_edge();
        }
        self.body.block_barrier = saved;
        Ok(self.spill_var(v?))
    }

    /// At the entry of a `def-cram-function`'s or `def-top-level-cram-function`'s body
    /// `name`, before its parameters are bound. CRAM runs it as a task in a thread of its
    /// own: a special bound by the caller is invisible there (`unsupported`, as for `par`);
    /// a `def-cram-function` called while no plan runs is CRAM's `type-error` (observed: "The
    /// value NIL is not of type CRAM-LANGUAGE-IMPLEMENTATION:TASK-TREE-NODE"), reported as a
    /// `type-error` violation no handler takes (CRAM's handlers could: a false alarm at
    /// worst). Throws leaving the body are a branch's (`Body::branch`).
    pub(super) fn cram_fn_entry(&mut self, name: &str, top_level: bool) {
        let lisp = name.to_lowercase();
        if !top_level {
            let n = self.in_plan_flag();
            let ok = self.label("inplan");
            self.if_goto(Operand::Var(n), ok);
            let msg = format!(
                "`{lisp}`, a `def-cram-function`, is called while no plan runs: CRAM signals a type error (the value NIL is not of type TASK-TREE-NODE)"
            );
            self.call_builtin("type_error", vec![Operand::Str(Arc::from(msg.as_str()))]);
            self.place_label(ok);
        }
        self.no_special_bound(&format!("a call of `{lisp}`"), "a CRAM function's body");
    }

    /// A `return-from`/`return` (`name`, the block's) from inside a CRAM thread to a block
    /// outside it: CRAM's thread gets SBCL's control error "Attempt to RETURN-FROM a block
    /// or GO to a tag that no longer exists" and its task fails, which the caller sees as
    /// a `simple-error` (observed: a `handler-case` around the `top-level` took a
    /// `SIMPLE-ERROR`).
    pub(super) fn return_out_of_thread(&mut self, name: &str) {
        let what =
            if name == "NIL" { "`return`".to_string() } else { format!("`return-from {}`", name.to_lowercase()) };
        self.signal_error(&format!(
            "{what} leaves a CRAM thread (the body of `top-level` or of a `def-cram-function`): its block no longer exists there"
        ));
    }

    /// `what` reached while a special is bound (in programs with concurrent forms or CRAM
    /// threads): `unsupported`, since `where_` runs in a CRAM thread, which sees the
    /// special's global value, and seecer's threads share the bindings.
    fn no_special_bound(&mut self, what: &str, where_: &str) {
        if !self.g.par {
            return;
        }
        let n = self.name(SPECIALS);
        let none = self.binop(BinOp::Le, Operand::Var(n), Operand::Int(0.into()));
        let ok = self.label("nospecials");
        self.if_goto(none, ok);
        let msg = format!(
            "{what} inside a binding of a special variable: CRAM runs {where_} in another thread, which sees its global value"
        );
        self.call_builtin("unsupported", vec![Operand::Str(Arc::from(msg.as_str()))]);
        self.place_label(ok);
    }

    /// A concurrent form outside a plan is CRAM's error.
    fn require_plan(&mut self, name: &str) {
        let n = self.in_plan_flag();
        let ok = self.label("inplan");
        self.if_goto(Operand::Var(n), ok);
        self.signal_error(&format!("'{name}' form not inside a plan."));
        self.place_label(ok);
    }
}

impl Lower<'_> {
    pub(super) fn concurrent(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        let kind: i64 = match name {
            "PAR" => 0,
            "PURSUE" => 1,
            _ => 2,
        };
        self.require_plan(name);
        if args.is_empty() {
            return Ok(Val::nil());
        }
        let mut branches = Vec::new();
        let mut ok = true;
        for b in args {
            self.counter += 1;
            let ipvl = format!("{}_B_{}", self.fn_name, self.counter); // `_B_` is in no mangled name (`names`)
            let r = self.rel(b);
            let loc = FormSpan { start: r.0, end: r.1 };
            let ll = LambdaList::default();
            // Its captured variables are added at `finish` (`lower/captures.rs`).
            let id = self.new_lifted(&ipvl);
            match self.function_body(&ipvl, &ll, Some(id), std::slice::from_ref(b), BRANCH_BLOCK, loc) {
                Ok(func) => {
                    self.functions.push(func);
                    branches.push((ipvl, id));
                }
                Err(()) => ok = false,
            }
        }
        if !ok {
            return Err(());
        }
        let spawn_and_join = |me: &mut Self| {
            let k = Operand::Int(branches.len().into());
            let _ = me.call_builtin("par_spawn", vec![Operand::Int(kind.into()), k]);
            // Exactly one instruction per branch: the scheduler starts task `i` at the `i`-th.
            for (ipvl, id) in &branches {
                let t = me.tmp();
                let func = me.name(ipvl);
                me.source(func, &format!("{} branch", name.to_lowercase()));
                me.body.calls.push((me.body.code.len(), *id));
                me.assign(t, Expr::Call(Call { func, target: None, args: vec![] }));
            }
            me.call_builtin("par_join", vec![])
        };
        // CRAM's branches are new threads: they see the global values of specials, not the
        // bindings around the form. seecer's branches share the globals: `unsupported`.
        let n = self.name(SPECIALS);
        let none = self.binop(BinOp::Le, Operand::Var(n), Operand::Int(0.into()));
        let ok = self.label("nospecials");
        self.if_goto(none, ok);
        let msg = format!(
            "`{}` inside a binding of a special variable: CRAM's branches are threads, which see its global value",
            name.to_lowercase()
        );
        self.call_builtin("unsupported", vec![Operand::Str(Arc::from(msg.as_str()))]);
        self.place_label(ok);
        let r = self
            .scoped(|me| {
                me.bind_in_branches();
                if kind == 2 {
                    // try-all takes its branches' plan failures (it waits for a success).
                    me.push_try_all_handler();
                }
                let r = spawn_and_join(me);
                Ok(me.spill_var(Val::of(r)))
            })?
            .op;
        let _ = f;
        let status = self.call_builtin("car", vec![r.clone()]);
        let value = self.call_builtin("nth", vec![Operand::Int(1.into()), r.clone()]);
        let done = self.label("joined");
        let thrown = self.label("branchthrew");
        let all = self.label("allfailed");
        let all_sym = self.symbol_value(":ALL");
        let is_all = self.call_builtin("eql", vec![status.clone(), all_sym]);
        self.if_goto(is_all, all);
        let st = self.truth(Val::of(status));
        self.if_goto(st, thrown);
        self.goto(done);
        self.place_label(thrown);
        let tv = self.call_builtin("nth", vec![Operand::Int(2.into()), r]);
        self.throw_to(value.clone(), tv);
        self.place_label(all);
        self.composite_failure(value.clone());
        self.place_label(done);
        Ok(Val::of(value))
    }
}
