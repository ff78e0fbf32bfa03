//! CRAM failure handling: `fail`, `with-failure-handling` (with `retry` and `return`),
//! `with-retry-counters`/`do-retry`, `try-in-order`, `define-condition` readers, and `error`
//! when a handler could catch it.
//!
//! A condition is a designator-like object whose first property is `:%TYPE` (its type), then
//! `:%ANCESTORS` (the type and every supertype, known at compile time from `conditions.rs`),
//! `:%MESSAGE` (what `princ` prints) and its slots. The active handlers' clause types are a
//! list in the dynamically bound IPVL global `_fh`. A signal asks, where it happens, whether
//! any active handler's type is among the condition's ancestors (`fh_active`): if none is,
//! the failure is unhandled there (an `unhandled-failure` violation with the signaller's
//! stack, or for a Lisp error the usual `error` violation); otherwise it is thrown, with the
//! catch/throw machinery of `control_flow.rs`, to the innermost handler.
//!
//! A `with-failure-handling` landing tries its clauses in order, as the handlers of one
//! `handler-bind` cluster: a clause whose type matches runs with the clause variable bound
//! to the condition; `(return x)` leaves the form, `(retry)` re-runs the body, and falling
//! through tries the next clause and then re-signals to the outer handlers. Deviation from
//! CRAM (which runs a clause inside `handler-bind`, before unwinding): the clause runs after
//! the stack between the signal and the handler was unwound, so the cleanup forms of an
//! `unwind-protect` in between run before the clause instead of after it, and special
//! bindings made in between are no longer visible to it.

use super::*;
use crate::compile::conditions;

/// The handler list (clause types of every active handler, innermost first).
const FH: &str = "_fh";
/// The throw tag of failures: a symbol no plan can spell.
const FAIL_TAG: &str = "\u{1}FAILURE";
/// The block `(retry)` leaves, whose end loops back to the body of its `with-failure-handling`.
const RETRY_BLOCK: &str = "\u{1}RETRY";
/// `try-in-order`'s block: `nil`, as CRAM's expansion `(block nil … (return form) …)`, so a
/// `return` in one of its forms leaves the `try-in-order`.
const TRY_BLOCK: &str = "NIL";
/// The value of a condition slot that was given no value (its reader signals an error).
const UNBOUND: &str = ":%UNBOUND";

/// Retry counters live in the lexical scope under this prefix, out of the plan's reach.
const COUNTER: &str = "\u{1}COUNTER-";

/// One clause `(TYPE (VAR) BODY…)` of a `with-failure-handling`.
struct Clause {
    types: Vec<String>,
    var: String,
    body: Vec<Form>,
}

impl Lower<'_> {
    /// At the start of every top-level form of a program with handlers: none is active.
    pub(super) fn init_failure_state(&mut self) {
        if self.g.handles {
            let fh = self.name(FH);
            self.assign(fh, Expr::Operand(Operand::Bool(false)));
        }
        self.init_par_state();
    }

    /// `define-condition` at top level: the pre-pass has read it; here it is checked.
    pub(super) fn define_condition(&mut self, f: &Form) -> R<()> {
        let d = match conditions::parse(f) {
            Ok(d) => d,
            Err((g, m)) => return self.err(&g, m),
        };
        if conditions::ancestors(&conditions::Conditions::default(), &d.name).is_some() {
            return self
                .err(f, format!("`{}` is a built-in condition type: it cannot be redefined", d.name.to_lowercase()));
        }
        for p in &d.parents {
            if conditions::ancestors(&self.g.conditions, p).is_none() {
                return self.err(f, format!("unknown parent condition type `{}`", p.to_lowercase()));
            }
        }
        if !conditions::is_plan_failure(&self.g.conditions, &d.name) {
            return self.err(
                f,
                "a condition type needs `cpl:plan-failure` (or a type derived from it) as a parent: `fail` of other conditions is not in the verifiable subset yet",
            );
        }
        Ok(())
    }

    fn symbols_list(&mut self, names: &[String]) -> Operand {
        let ops: Vec<Operand> = names.iter().map(|n| self.symbol_value(n)).collect();
        if ops.is_empty() {
            return Operand::Bool(false);
        }
        self.call_builtin("list", ops)
    }

    pub(crate) fn fail_tag(&mut self) -> Operand {
        self.call_builtin("symbol", vec![Operand::Str(Arc::from(FAIL_TAG))])
    }

    /// A condition object of type `ty` with the given slot values and `message`, its report.
    /// A type without a report (SBCL's default prints `Condition PKG::TYPE was signalled.`,
    /// naming the plan's package, which seecer does not model) has no message: printing it
    /// is `unsupported`, and its unhandled-failure message is the type alone.
    fn make_condition(&mut self, ty: &str, message: Option<Operand>, slots: Vec<(String, Operand)>) -> Operand {
        let anc = conditions::ancestors(&self.g.conditions, ty).unwrap_or_else(|| vec![ty.to_string()]);
        let kind = self.symbol_value(ty);
        let mut ops = vec![kind.clone(), self.symbol_value(":%TYPE"), kind];
        let k = self.symbol_value(":%ANCESTORS");
        let a = self.symbols_list(&anc);
        ops.extend([k, a]);
        let unhandled = match &message {
            Some(Operand::Str(m)) => Operand::Str(Arc::from(format!("unhandled failure {ty}: {m}").as_str())),
            // Formatted when reported (printing the message may be a format error).
            Some(_) => Operand::Str(Arc::from(format!("unhandled failure {ty}: ").as_str())),
            None => Operand::Str(Arc::from(format!("unhandled failure {ty}").as_str())),
        };
        let k = self.symbol_value(":%UNHANDLED");
        ops.extend([k, unhandled]);
        if let Some(message) = message {
            if !matches!(message, Operand::Str(_)) {
                let k = self.symbol_value(":%LAZY");
                ops.extend([k, Operand::Bool(true)]);
            }
            let k = self.symbol_value(":%MESSAGE");
            ops.extend([k, message]);
        }
        if self.g.handles {
            // Where it is signalled: if every handler declines it, it is reported there.
            let k = self.symbol_value(":%SITE");
            let site = self.call_builtin("signal_site", vec![]);
            ops.extend([k, site]);
        }
        for (s, v) in slots {
            let k = self.symbol_value(&format!(":{s}"));
            ops.extend([k, v]);
        }
        self.call_builtin("designator", ops)
    }

    /// Binds the handler list to the clause types `types` in front of the active ones, until
    /// the current scope ends (restored on every exit, as a special variable's binding).
    fn push_handlers(&mut self, types: &[String]) {
        let fh = self.name(FH);
        let l = self.symbols_list(types);
        let new = self.call_builtin("append", vec![l, Operand::Var(fh)]);
        if self.body.in_fn {
            let saved = self.tmp();
            self.assign(saved, Expr::Operand(Operand::Var(fh)));
            self.assign(fh, Expr::Operand(new));
            self.body.cleanups.push(Cleanup::Restore { global: fh, saved });
        } else {
            self.emit(InstrKind::Assign { dst: fh, expr: Expr::Operand(new), is_let: true });
            self.body.cleanups.push(Cleanup::Unlet(fh));
        }
    }

    /// Reports condition `c` as not handled: a Lisp error as an `error` violation, a plan
    /// failure as `unhandled-failure`; with `at_site`, where it was signalled (its `:%SITE`,
    /// with that stack), else here. Ends the path.
    fn report_unhandled(&mut self, c: Operand, at_site: bool) {
        let site = if at_site {
            let k = self.symbol_value(":%SITE");
            Some(self.call_builtin("desig_prop", vec![c.clone(), k]))
        } else {
            None
        };
        let report = |me: &mut Self, kind: &str, text: Operand| {
            let fmt = Operand::Str(Arc::from("~a"));
            match &site {
                Some(site) => {
                    let kind = Operand::Str(Arc::from(kind));
                    me.call_builtin("violation_at", vec![site.clone(), kind, fmt, text])
                }
                None => me.call_builtin(if kind == "error" { "error" } else { "unhandled_failure" }, vec![fmt, text]),
            }
        };
        let k = self.symbol_value(":%TYPE");
        let ty = self.call_builtin("desig_prop", vec![c.clone(), k]);
        let k = self.symbol_value(":%UNHANDLED");
        let text = self.call_builtin("desig_prop", vec![c.clone(), k]);
        let k = self.symbol_value(":%MESSAGE");
        let msg = self.call_builtin("desig_prop", vec![c.clone(), k]);
        // A computed message is printed now, after the prefix (see `make_condition`).
        let k = self.symbol_value(":%LAZY");
        let lazy = self.call_builtin("desig_prop", vec![c, k]);
        let text = self.spill_var(Val::of(text)).op;
        let eager = self.label("eagertext");
        let not = self.binop_unary_not(lazy);
        self.if_goto(not, eager);
        let both = self.call_builtin("format", vec![Operand::Str(Arc::from("~a~a")), text.clone(), msg.clone()]);
        if let Operand::Var(t) = text {
            self.assign(t, Expr::Operand(both));
        }
        self.place_label(eager);
        let se = self.symbol_value("SIMPLE-ERROR");
        let is_error = self.call_builtin("eql", vec![ty.clone(), se]);
        let lisp_error = self.label("lisperror");
        let done = self.label("unhandled");
        self.if_goto(is_error, lisp_error);
        let _ = report(self, "unhandled-failure", text);
        self.goto(done);
        self.place_label(lisp_error);
        let _ = report(self, "error", msg);
        self.place_label(done);
    }

    /// Signals condition `c`: thrown to the handlers if one of them takes its type, else
    /// reported here.
    fn signal_condition(&mut self, c: Operand) {
        self.signal_condition_from(c, false)
    }

    /// [`Self::signal_condition`]; `resignal`: a handler declined `c`, so if no outer one
    /// takes it, it is reported where it was first signalled.
    fn signal_condition_from(&mut self, c: Operand, resignal: bool) {
        if !self.g.handles {
            self.report_unhandled(c, false);
            return;
        }
        let c = self.spill_var(Val::of(c)).op;
        let fh = self.name(FH);
        let k = self.symbol_value(":%ANCESTORS");
        let anc = self.call_builtin("desig_prop", vec![c.clone(), k]);
        let handled = self.call_builtin("fh_active", vec![Operand::Var(fh), anc]);
        let throw = self.label("failthrow");
        self.if_goto(handled, throw);
        self.report_unhandled(c.clone(), resignal);
        self.place_label(throw);
        let tag = self.fail_tag();
        self.throw_to(tag, c);
    }

    /// At a handler's landing: a throw that is no failure passes on; a failure ends the throw
    /// and its condition is returned.
    fn take_failure(&mut self) -> Operand {
        let own = self.fail_tag();
        let tn = self.name("_throw_tag");
        let hit = self.call_builtin("eql", vec![own, Operand::Var(tn)]);
        let take = self.label("failcaught");
        self.if_goto(hit, take);
        self.propagate();
        self.place_label(take);
        let (vn, fl) = (self.name("_throw_val"), self.name("_throwing"));
        let c = self.tmp();
        self.assign(fl, Expr::Operand(Operand::Bool(false)));
        self.assign(c, Expr::Operand(Operand::Var(vn)));
        Operand::Var(c)
    }

    /// Leaves for the end of the innermost block named `name` with value `v`.
    fn leave_block(&mut self, name: &str, v: Operand) -> bool {
        let Some(bi) = self.body.blocks.iter().rposition(|b| b.name == name) else { return false };
        let result = self.body.blocks[bi].result;
        self.assign(result, Expr::Operand(v));
        let top = self.body.cleanups.len();
        self.leave_to_block(bi, top);
        true
    }

    /// `(fail)`, `(fail "control" args…)`, `(fail 'type :initarg value …)`.
    pub(super) fn fail_form(&mut self, f: &Form, _: &str, args: &[Form]) -> R<Val> {
        let quoted = args.first().and_then(quoted_symbol);
        let c = match (args.first(), quoted) {
            (None, _) => {
                let msg = Operand::Str(Arc::from("Plan failure."));
                self.make_condition("SIMPLE-PLAN-FAILURE", Some(msg), Vec::new())
            }
            (Some(_), Some(ty)) => self.fail_typed(f, &ty, &args[1..])?,
            (Some(first), None) if matches!(first.kind(), FormKind::Str(_)) => {
                let vals = self.args(args)?;
                let msg = self.call_builtin("format_later", vals.into_iter().map(|v| v.op).collect());
                self.make_condition("SIMPLE-PLAN-FAILURE", Some(msg), Vec::new())
            }
            (Some(first), None) => {
                return self.err(
                    first,
                    "`fail` takes a literal control string or a quoted condition type, e.g. `(fail \"lost ~a\" x)` or `(fail 'object-dropped)`",
                )
            }
        };
        self.note_signal();
        self.signal_condition(c);
        Ok(Val::nil())
    }

    /// At a signal: records how many special bindings and `unwind-protect`s are in effect.
    fn note_signal(&mut self) {
        if self.g.handles {
            let (n, at) = (self.name(super::par::BETWEEN), self.name(super::par::BETWEEN_AT_SIGNAL));
            self.assign(at, Expr::Operand(Operand::Var(n)));
        }
    }

    fn fail_typed(&mut self, f: &Form, ty: &str, initargs: &[Form]) -> R<Operand> {
        let defs = &self.g.conditions;
        if ty != "PLAN-FAILURE" && !defs.contains_key(ty) {
            let what = if conditions::ancestors(defs, ty).is_some() {
                format!("`fail` of the built-in type `{}` is not in the verifiable subset yet; define one with `define-condition`", ty.to_lowercase())
            } else {
                format!("unknown condition type `{}`: define it with `define-condition`", ty.to_lowercase())
            };
            return self.err(f, what);
        }
        // The slots of the type and of its plan-defined ancestors, most specific first.
        let anc = conditions::ancestors(defs, ty).unwrap_or_default();
        let slots: Vec<conditions::Slot> =
            anc.iter().filter_map(|a| defs.get(a)).flat_map(|d| d.slots.iter().cloned()).collect();
        // A subtype inherits the nearest ancestor's `:report` (CL class precedence).
        let report = anc.iter().filter_map(|a| defs.get(a)).find_map(|d| d.report.clone());
        if !initargs.len().is_multiple_of(2) {
            return self.err(f, "`fail` with a condition type takes `:initarg value` pairs");
        }
        let mut given: Vec<(String, Operand)> = Vec::new();
        for pair in initargs.chunks(2) {
            let Some(k) = pair[0].as_symbol().filter(|k| k.keyword) else {
                return self.err(&pair[0], "expected a literal keyword (an `:initarg` of the condition's slots)");
            };
            let Some(slot) = slots.iter().find(|s| s.initarg.as_deref() == Some(&k.name)) else {
                return self.err(
                    &pair[0],
                    format!("`{}` has no slot with `:initarg :{}`", ty.to_lowercase(), k.name.to_lowercase()),
                );
            };
            let v = self.expr(&pair[1])?;
            let v = self.spill_var(v);
            if !given.iter().any(|(s, _)| *s == slot.name) {
                given.push((slot.name.clone(), v.op));
            }
        }
        let mut values = Vec::new();
        for s in &slots {
            if values.iter().any(|(n, _): &(String, Operand)| *n == s.name) {
                continue;
            }
            if let Some((_, v)) = given.iter().find(|(n, _)| *n == s.name) {
                values.push((s.name.clone(), v.clone()));
            } else if let Some(text) = &s.initform {
                let p = crate::syntax::parse(text);
                if let Some(form) = p.forms().first().cloned() {
                    let saved = (self.base, self.span);
                    self.base = 0;
                    let v = self.expr_in(&form, Some(saved.1));
                    (self.base, self.span) = saved;
                    values.push((s.name.clone(), v?.op));
                }
            } else {
                // No initarg given and no initform: the slot is unbound; its reader is an error.
                values.push((s.name.clone(), self.symbol_value(UNBOUND)));
            }
        }
        let msg = report.map(|r| Operand::Str(Arc::from(r.as_str())));
        Ok(self.make_condition(ty, msg, values))
    }

    /// A Lisp error with the message `control` (no arguments): as `(error control)`.
    fn lisp_error(&mut self, control: Operand) {
        if self.g.handles {
            self.error_with_handlers(vec![Val::of(control)]);
        } else {
            let _ = self.call_builtin("error", vec![control]);
        }
    }

    /// A Lisp error `(error control args…)`: thrown to a handler that takes it, if any.
    pub(crate) fn lisp_error_args(&mut self, ops: Vec<Operand>) {
        if self.g.handles {
            self.error_with_handlers(ops.into_iter().map(Val::of).collect());
        } else {
            let _ = self.call_builtin("error", ops);
        }
    }

    /// `(error "control" args…)` in a program with handlers: thrown as a `simple-error` when
    /// a handler for it is active, else the usual `error` violation.
    pub(super) fn error_with_handlers(&mut self, vals: Vec<Val>) {
        let ops: Vec<Operand> = vals.into_iter().map(|v| v.op).collect();
        let fh = self.name(FH);
        let anc = conditions::ancestors(&self.g.conditions, "SIMPLE-ERROR").unwrap_or_default();
        let anc = self.symbols_list(&anc);
        let handled = self.call_builtin("fh_active", vec![Operand::Var(fh), anc]);
        let throw = self.label("errorthrow");
        self.if_goto(handled, throw);
        let _ = self.call_builtin("error", ops.clone());
        self.place_label(throw);
        self.note_signal();
        let msg = self.call_builtin("format_later", ops);
        let c = self.make_condition("SIMPLE-ERROR", Some(msg), Vec::new());
        let tag = self.fail_tag();
        self.throw_to(tag, c);
    }

    /// After a handler declined condition `c`: on to the outer handlers, or unhandled here.
    fn resignal(&mut self, c: Operand) {
        self.signal_condition_from(c, true);
    }

    fn failure_clauses(&mut self, list: &Form) -> R<Vec<Clause>> {
        if list.as_symbol().is_some_and(|s| s.name == "NIL") {
            return Ok(Vec::new());
        }
        if !list.is_list() {
            return self.err(list, "expected a list of clauses `(type (var) body…)`");
        }
        let mut out = Vec::new();
        for c in list.items() {
            let it = c.items();
            if !c.is_list() || it.len() < 2 {
                return self.err(&c, "a failure clause is `(type (var) body…)`");
            }
            let head = &it[0];
            let mut types = Vec::new();
            let names: Vec<Form> = if head.is_list() && head_name(head).as_deref() == Some("OR") {
                head.items()[1..].to_vec()
            } else {
                vec![head.clone()]
            };
            for t in names {
                let Some(s) = t.as_symbol().filter(|s| !s.keyword) else {
                    return self.err(&t, "a clause's condition type must be a symbol or `(or type…)`");
                };
                if conditions::ancestors(&self.g.conditions, &s.name).is_none() {
                    return self.err(&t, format!("unknown condition type `{}`", s.name.to_lowercase()));
                }
                types.push(s.name);
            }
            // CRAM calls the clause's function with the condition: its lambda list is `(var)`.
            let ll = &it[1];
            let vs = ll.items();
            let var = match (ll.is_list(), vs.as_slice()) {
                (true, [v]) => self.binding_variable(v)?.name,
                _ => return self.err(ll, "a clause's lambda list is `(var)`: CRAM calls it with the condition"),
            };
            // `(or a b)` is one clause per type, as CRAM expands it (a condition of both types
            // meets the body twice if it falls through).
            for t in types {
                out.push(Clause { types: vec![t], var: var.clone(), body: it[2..].to_vec() });
            }
        }
        Ok(out)
    }

    /// `(with-failure-handling (clauses…) body…)`.
    pub(super) fn with_failure_handling(&mut self, f: &Form, _: &str, args: &[Form]) -> R<Val> {
        let Some((cl, body)) = args.split_first() else {
            return self.err(f, "`with-failure-handling` needs a list of clauses");
        };
        let clauses = self.failure_clauses(cl)?;
        let mut all: Vec<String> = Vec::new();
        for c in &clauses {
            for t in &c.types {
                if !all.contains(t) {
                    all.push(t.clone());
                }
            }
        }
        self.block("NIL", args, |me| {
            let start = me.label("wfhstart");
            me.place_label(start);
            let entry = me.tmp();
            let between = me.name(super::par::BETWEEN);
            me.assign(entry, Expr::Operand(Operand::Var(between)));
            me.block(RETRY_BLOCK, args, |me| {
                let land = me.label("wfhfail");
                let depth = me.body.cleanups.len();
                me.body.handlers.push(control_flow::Handler { label: land, cleanup_depth: depth });
                let r = me.scoped(|me| {
                    me.push_handlers(&all);
                    let v = me.progn(body)?;
                    let v = me.spill_var(v);
                    me.leave_block("NIL", v.op);
                    Ok(())
                });
                me.body.handlers.pop();
                r?;
                me.place_label(land);
                let c = me.take_failure();
                let k = me.symbol_value(":%ANCESTORS");
                let anc = me.call_builtin("desig_prop", vec![c.clone(), k]);
                let mut ok = true;
                for cl in &clauses {
                    let types = me.symbols_list(&cl.types);
                    let hit = me.call_builtin("fh_active", vec![types, anc.clone()]);
                    let next = me.label("nextclause");
                    let miss = me.binop_unary_not(hit);
                    me.if_goto(miss, next);
                    // CRAM runs the clause at the signal, before unwinding (`handler-bind`);
                    // seecer after. That differs when a special binding or an `unwind-protect`
                    // lies in between (the clause would see the binding; the cleanups would
                    // run after it): then `unsupported`, never a wrong verdict.
                    let at = me.name(super::par::BETWEEN_AT_SIGNAL);
                    let same = me.binop(BinOp::Le, Operand::Var(at), Operand::Var(entry));
                    let fine = me.label("nothingbetween");
                    me.if_goto(same, fine);
                    let msg = "a `with-failure-handling` clause for a failure signalled inside a special binding or an `unwind-protect` within its form: CRAM runs the clause before unwinding (handler-bind), which seecer does not model";
                    me.call_builtin("unsupported", vec![Operand::Str(Arc::from(msg))]);
                    me.place_label(fine);
                    let r = me.scoped(|me| {
                        me.bind(&cl.var, c.clone());
                        me.progn(&cl.body)
                    });
                    ok &= r.is_ok();
                    me.place_label(next);
                }
                if !ok {
                    return Err(());
                }
                me.resignal(c);
                Ok(Val::nil())
            })?;
            // Only `(retry)` reaches the end of the retry block.
            me.goto(start);
            Ok(Val::nil())
        })
    }

    /// `(retry)`: re-runs the body of the innermost `with-failure-handling` around it.
    pub(super) fn retry_form(&mut self, f: &Form, _: &str, args: &[Form]) -> R<Val> {
        if !args.is_empty() {
            return self.err(f, "`retry` takes no arguments");
        }
        if self.leave_block(RETRY_BLOCK, Operand::Bool(false)) {
            return Ok(Val::nil());
        }
        if let Some((_, tag)) = self.outer_blocks.iter().rev().find(|(n, _)| n == RETRY_BLOCK).cloned() {
            let t = self.block_tag(&tag);
            self.throw_to(t, Operand::Bool(false));
            return Ok(Val::nil());
        }
        self.err(f, "`retry` outside `with-failure-handling`")
    }

    /// `(with-retry-counters ((name count)…) body…)`: each counter is a lexical variable the
    /// plan cannot name, read by `do-retry`, `get-counter` and `reset-counter`.
    pub(super) fn with_retry_counters(&mut self, f: &Form, _: &str, args: &[Form]) -> R<Val> {
        let Some((defs, body)) = args.split_first() else {
            return self.err(f, "`with-retry-counters` needs a list of counters `((name count)…)`");
        };
        let mut counters = Vec::new();
        if defs.as_symbol().is_none_or(|s| s.name != "NIL") {
            if !defs.is_list() {
                return self.err(defs, "expected a list of counters `((name count)…)`");
            }
            for d in defs.items() {
                let it = d.items();
                let (true, [n, init]) = (d.is_list(), it.as_slice()) else {
                    return self.err(&d, "a retry counter is `(name count)`");
                };
                let Some(s) = n.as_symbol().filter(|s| !s.keyword) else {
                    return self.err(n, "a retry counter's name must be a symbol");
                };
                counters.push((s.name, init.clone()));
            }
        }
        self.scoped(|me| {
            // As `let`: every count first, then the bindings.
            let mut vals = Vec::new();
            for (_, init) in &counters {
                let v = me.expr(init)?;
                vals.push(me.spill_var(v).op);
            }
            let n_inits = me.counter_inits.len();
            // CRAM's counters are a `macrolet` that knows only its own: this marks where the
            // innermost group starts (an outer counter is not reachable inside).
            me.counter_inits.push((String::new(), f.clone()));
            for ((name, init), v) in counters.iter().zip(vals) {
                let key = format!("{COUNTER}{name}");
                let var = me.local_var("retry_counter");
                me.assign(var, Expr::Operand(v));
                if !me.body.in_fn {
                    me.body.cleanups.push(Cleanup::Unlet(var));
                }
                me.body.scopes.push((key.clone(), Binding::Lexical(var)));
                me.counter_inits.push((key, init.clone()));
            }
            let v = me.progn(body);
            me.counter_inits.truncate(n_inits);
            let v = v?;
            Ok(me.spill_var(v))
        })
    }

    fn counter(&mut self, f: &Form, name: Option<&Form>) -> R<(Name, String)> {
        let Some(s) = name.and_then(|n| n.as_symbol()).filter(|s| !s.keyword) else {
            return self.err(f, "expected the name of a retry counter");
        };
        let key = format!("{COUNTER}{}", s.name);
        let group = self.counter_inits.iter().rposition(|(k, _)| k.is_empty()).map_or(0, |i| i + 1);
        let inner = self.counter_inits[group..].iter().any(|(k, _)| *k == key);
        match self.lookup(&key) {
            Some(Binding::Lexical(_)) if !inner => self.err(
                f,
                format!(
                    "retry counter `{}` belongs to an outer `with-retry-counters`: CRAM's inner one hides it \
                     (`get-counter` is nil there, `do-retry` a type error)",
                    s.name.to_lowercase()
                ),
            ),
            Some(Binding::Lexical(n)) => Ok((n, key)),
            Some(_) => self.err(f, "a retry counter cannot be changed from a local function"),
            None => {
                self.err(f, format!("no retry counter named `{}` (see `with-retry-counters`)", s.name.to_lowercase()))
            }
        }
    }

    /// `(do-retry counter body…)`: while the counter is above zero, decrements it and runs
    /// the body (its value is the body's, else `nil`).
    pub(super) fn do_retry(&mut self, f: &Form, _: &str, args: &[Form]) -> R<Val> {
        let (n, _) = self.counter(f, args.first())?;
        let result = self.tmp();
        self.assign(result, Expr::Operand(Operand::Bool(false)));
        let skip = self.label("noretry");
        let left = self.binop(BinOp::Gt, Operand::Var(n), Operand::Int(0.into()));
        let none = self.binop_unary_not(left);
        self.if_goto(none, skip);
        let dec = self.binop(BinOp::Sub, Operand::Var(n), Operand::Int(1.into()));
        self.assign(n, Expr::Operand(dec));
        let v = self.progn(&args[1..])?;
        self.assign(result, Expr::Operand(v.op));
        self.place_label(skip);
        Ok(Val::of(Operand::Var(result)))
    }

    /// `(get-counter c)` and `(reset-counter c)` (which evaluates the count form again, as
    /// CRAM's macro does).
    pub(super) fn counter_access(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        if args.len() != 1 {
            return self.err(f, format!("`{}` takes a retry counter", name.to_lowercase()));
        }
        let (n, key) = self.counter(f, args.first())?;
        if name == "GET-COUNTER" {
            let t = self.tmp();
            self.assign(t, Expr::Operand(Operand::Var(n)));
            return Ok(Val::of(Operand::Var(t)));
        }
        let Some(init) = self.counter_inits.iter().rev().find(|(k, _)| *k == key).map(|(_, i)| i.clone()) else {
            return self.err(f, "no retry counter of that name here");
        };
        let v = self.expr(&init)?;
        self.assign(n, Expr::Operand(v.op.clone()));
        Ok(v)
    }

    /// `(try-in-order form…)`: the value of the first form that does not fail with a plan
    /// failure; all failing signal a `composite-failure` holding their failures. Other
    /// conditions (a Lisp error) pass through at once.
    pub(super) fn try_in_order(&mut self, _: &Form, _: &str, args: &[Form]) -> R<Val> {
        let pf = vec!["PLAN-FAILURE".to_string()];
        self.block(TRY_BLOCK, args, |me| {
            let failures = me.tmp();
            me.assign(failures, Expr::Operand(Operand::Bool(false)));
            for form in args {
                let land = me.label("tryfail");
                let depth = me.body.cleanups.len();
                me.body.handlers.push(control_flow::Handler { label: land, cleanup_depth: depth });
                let r = me.scoped(|me| {
                    me.push_handlers(&pf);
                    let v = me.expr(form)?;
                    let v = me.spill_var(v);
                    me.leave_block(TRY_BLOCK, v.op);
                    Ok(())
                });
                me.body.handlers.pop();
                r?;
                me.place_label(land);
                let c = me.take_failure();
                let k = me.symbol_value(":%ANCESTORS");
                let anc = me.call_builtin("desig_prop", vec![c.clone(), k]);
                let types = me.symbols_list(&pf);
                let hit = me.call_builtin("fh_active", vec![types, anc]);
                let ours = me.label("tryfailure");
                me.if_goto(hit, ours);
                me.resignal(c.clone());
                me.place_label(ours);
                let one = me.call_builtin("list", vec![c]);
                let all = me.call_builtin("append", vec![Operand::Var(failures), one]);
                me.assign(failures, Expr::Operand(all));
            }
            me.composite_failure(Operand::Var(failures));
            Ok(Val::nil())
        })
    }

    /// While a `try-all` runs, plan failures of its branches are thrown to it.
    pub(super) fn push_try_all_handler(&mut self) {
        self.push_handlers(&["PLAN-FAILURE".to_string()]);
    }

    /// Signals a `composite-failure` holding the list `failures`.
    pub(super) fn composite_failure(&mut self, failures: Operand) {
        let c = self.make_condition("COMPOSITE-FAILURE", None, vec![("FAILURES".into(), failures)]);
        self.note_signal();
        self.signal_condition(c);
    }

    /// A reader of a condition's slot (`define-condition`'s `:reader`, CRAM's
    /// `composite-failures`), if `name` is one and the plan defines no function of that name.
    pub(super) fn condition_reader(&mut self, f: &Form, name: &str, args: &[Form]) -> Option<R<Val>> {
        if self.g.functions.contains_key(name) {
            return None;
        }
        let slot = match name {
            "COMPOSITE-FAILURES" => "FAILURES".to_string(),
            _ => conditions::reader(&self.g.conditions, name)?.to_string(),
        };
        Some((|| {
            let [c] = self.n_args::<1>(f, args)?;
            let c = self.expr(&c)?;
            let k = self.symbol_value(&format!(":{slot}"));
            let v = self.call_builtin("desig_prop", vec![c.op, k]);
            let v = self.spill_var(Val::of(v));
            // CL: reading an unbound slot signals an error (SBCL, CRAM: a simple-error).
            let u = self.symbol_value(UNBOUND);
            let unbound = self.call_builtin("eql", vec![v.op.clone(), u]);
            let bound = self.label("slotbound");
            let not = self.binop_unary_not(unbound);
            self.if_goto(not, bound);
            let msg = format!("Unbound condition slot: {}", slot.replace('~', "~~"));
            self.lisp_error(Operand::Str(Arc::from(msg.as_str())));
            self.place_label(bound);
            Ok(v)
        })())
    }
}

/// The symbol of `'sym` or `(quote sym)`.
fn quoted_symbol(f: &Form) -> Option<String> {
    let inner = match f.kind() {
        FormKind::Prefixed(SyntaxKind::QUOTE) => f.items().first().cloned(),
        _ if head_name(f).as_deref() == Some("QUOTE") => f.items().get(1).cloned(),
        _ => None,
    }?;
    inner.as_symbol().filter(|s| !s.keyword).map(|s| s.name)
}
