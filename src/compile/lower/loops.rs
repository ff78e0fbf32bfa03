//! Iteration: `dotimes`, `dolist` and the `loop` clauses of the subset.

use super::loop_clauses::{self, Accum, Arg, ForKind, Item, LoopSpec, Main, Prep};
use super::*;

impl Lower<'_> {
    pub(super) fn dotimes(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let Some((spec, body)) = args.split_first() else { return self.err(f, "`dotimes` needs `(var count)`") };
        let sp = spec.items();
        let (Some(var), Some(count)) = (sp.first().filter(|v| v.as_symbol().is_some()), sp.get(1)) else {
            return self.err(spec, "expected `(var count [result])`");
        };
        let var = self.binding_variable(var)?;
        let n = self.expr(count)?;
        // The count must be an integer (SBCL: a type-error for `5/2` or `2.5`, hunt6 010).
        let n = Val::of(self.call_builtin("check_integer", vec![n.op, Operand::Str(Arc::from("dotimes"))]));
        let n = self.spill(n);
        self.block("NIL", body, |me| {
            me.scoped(|me| {
                me.bind(&var.name, Operand::Int(0.into()));
                let head = me.label("dotimes");
                let done = me.label("enddotimes");
                me.place_label(head);
                // Read at each test: the variable may be a cell (`cells.rs`), read into a temporary.
                let i = me.var_operand(&var.name);
                let c = me.binop(BinOp::Ge, i, n.op.clone());
                me.if_goto(c, done);
                me.progn(body)?;
                let i2 = me.var_operand(&var.name);
                let next = me.binop(BinOp::Add, i2, Operand::Int(1.into()));
                me.store_var(&var.name, next);
                me.goto(head);
                me.place_label(done);
                me.result_form(sp.get(2))
            })
        })
    }

    pub(super) fn dolist(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let Some((spec, body)) = args.split_first() else { return self.err(f, "`dolist` needs `(var list)`") };
        let sp = spec.items();
        let (Some(var), Some(list)) = (sp.first().filter(|v| v.as_symbol().is_some()), sp.get(1)) else {
            return self.err(spec, "expected `(var list [result])`");
        };
        let var = self.binding_variable(var)?;
        let l = self.expr(list)?;
        let rest = self.tmp();
        self.assign(rest, Expr::Operand(l.op));
        self.block("NIL", body, |me| {
            me.scoped(|me| {
                me.bind(&var.name, Operand::Bool(false));
                let head = me.label("dolist");
                let done = me.label("enddolist");
                me.place_label(head);
                let empty = me.call_builtin("null", vec![Operand::Var(rest)]);
                me.if_goto(empty, done);
                let x = me.call_builtin("car", vec![Operand::Var(rest)]);
                me.store_var(&var.name, x);
                let tail = me.call_builtin("cdr", vec![Operand::Var(rest)]);
                me.assign(rest, Expr::Operand(tail));
                me.progn(body)?;
                me.goto(head);
                me.place_label(done);
                // The result form sees the variable bound to nil (CLHS `dolist`).
                me.store_var(&var.name, Operand::Bool(false));
                me.result_form(sp.get(2))
            })
        })
    }

    /// `loop`: the simple form (a body repeated until `return`) and the extended one, read by
    /// `loop_clauses.rs` and lowered in SBCL's order: the bindings of `with`/`for`/`repeat`
    /// and the `into` variables as written, `initially`, then each iteration the stage (`for`
    /// steps and end tests, `repeat`, leading `while`/`until`/…) and the body; at the end
    /// (an end test or a `while`) `finally` and the default result.
    pub(super) fn loop_form(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        if args.iter().all(loop_clauses::compound) {
            return self.block("NIL", args, |me| {
                me.scoped(|me| {
                    let head = me.label("loop");
                    me.place_label(head);
                    me.progn(args)?;
                    me.goto(head);
                    Ok(Val::nil())
                })
            });
        }
        let spec = match loop_clauses::read(f, args) {
            Ok(s) => s,
            Err((at, msg)) => return self.err(&at, msg),
        };
        let name = spec.name.clone().unwrap_or_else(|| "NIL".to_string());
        self.block(&name, args, |me| me.scoped(|me| me.extended_loop(&spec)))
    }
}

/// A collector: where an accumulation's value goes.
struct Collector {
    /// The Lisp name of an `into` variable, or the default collector's temporary.
    var: CollVar,
    kind: Accum,
    /// For `maximize`/`minimize`: true until the first value.
    first: Option<Name>,
}

enum CollVar {
    Lisp(String),
    Tmp(Name),
}

/// What lowering a spec's clauses needs to know.
struct LoopCx {
    done: Name,
    /// The loop's block (index into `blocks`), for `return`, `always`, `thereis`.
    block: usize,
    collectors: Vec<(Option<String>, Collector)>,
}

/// A stage item ready to lower: its Lisp variable and the temporaries made at binding time.
enum Stage<'s> {
    Arith { var: String, end: Option<(Operand, BinOp)>, step: Operand, down: bool },
    In { var: String, rest: Name, cdrs: usize },
    On { var: String, cdrs: usize },
    Equals { var: String, init: &'s Form, then: Option<&'s Form> },
    Repeat { counter: Name },
    Test(&'s Main),
}

impl Stage<'_> {
    /// Whether the first iteration runs other code than the later ones.
    fn varies(&self) -> bool {
        matches!(self, Stage::Arith { .. } | Stage::On { .. } | Stage::Equals { then: Some(_), .. })
    }
}

impl Lower<'_> {
    fn extended_loop(&mut self, spec: &LoopSpec) -> R<Val> {
        let done = self.label("endloop");
        let block = self.body.blocks.len() - 1;
        let mut cx = LoopCx { done, block, collectors: Vec::new() };
        let mut seen: Vec<String> = Vec::new();
        let mut dup = |me: &mut Self, var: &Form, name: &str| -> R<()> {
            if name != "NIL" && seen.iter().any(|s| s == name) {
                return me.err(var, format!("the variable `{}` is bound twice by this `loop`", name.to_lowercase()));
            }
            seen.push(name.to_string());
            Ok(())
        };
        // Bindings, in the order written.
        let mut stage: Vec<Stage> = Vec::new();
        for item in &spec.items {
            match item {
                Item::With(group) => {
                    let mut vals = Vec::new();
                    for (var, init) in group {
                        let v = self.loop_var(var)?;
                        dup(self, var, &v)?;
                        let op = match init {
                            Some(x) => {
                                let val = self.expr(x)?;
                                if group.len() > 1 {
                                    self.spill(val).op
                                } else {
                                    val.op
                                }
                            }
                            None => Operand::Bool(false),
                        };
                        vals.push((v, op));
                    }
                    for (v, op) in vals {
                        self.bind(&v, op);
                    }
                }
                Item::For(fc) => {
                    let var = self.loop_var(&fc.var)?;
                    dup(self, &fc.var, &var)?;
                    stage.push(self.for_binding(&var, &fc.kind)?);
                }
                Item::Repeat(n) => {
                    let v = self.expr(n)?;
                    let counter = self.tmp();
                    self.assign(counter, Expr::Operand(v.op));
                    stage.push(Stage::Repeat { counter });
                }
                Item::Stage(m) => stage.push(Stage::Test(m)),
                Item::Main(m) => self.bind_collectors(m, &mut cx, &mut dup)?,
                Item::Initially(_) | Item::Finally(_) => {}
            }
        }
        // SBCL: "This anonymous collection LOOP clause is not permitted with aggregate booleans."
        if cx.collectors.iter().any(|(n, _)| n.is_none()) {
            let agg = spec.items.iter().find_map(|i| match i {
                Item::Stage(m @ (Main::Always { test, .. } | Main::Thereis(test)))
                | Item::Main(m @ (Main::Always { test, .. } | Main::Thereis(test))) => aggregate(m).map(|_| test),
                _ => None,
            });
            if let Some(at) = agg {
                return self.err(at, "`always`, `never` and `thereis` cannot be combined with an anonymous collection");
            }
        }
        for item in &spec.items {
            if let Item::Initially(forms) = item {
                self.progn(forms)?;
            }
        }
        // The first stage item's first-iteration-only code runs before the loop's head and its
        // later-iterations-only code at the body's end (the same place in the iteration
        // order); later items that vary test a flag.
        let flag = stage.iter().skip(1).any(Stage::varies).then(|| self.tmp());
        if let Some(fl) = flag {
            self.assign(fl, Expr::Operand(Operand::Bool(true)));
        }
        if let Some(Stage::Equals { var, init, then: Some(_) }) = stage.first() {
            let v = self.expr(init)?;
            self.store_var(var, v.op);
        }
        let head = self.label("loop");
        self.place_label(head);
        for (k, st) in stage.iter().enumerate() {
            self.stage_item(st, k == 0, flag, &cx)?;
        }
        if let Some(fl) = flag {
            self.assign(fl, Expr::Operand(Operand::Bool(false)));
        }
        for item in &spec.items {
            if let Item::Main(m) = item {
                self.main_clause(m, None, &cx)?;
            }
        }
        if let Some(first) = stage.first() {
            self.later_step(first)?;
        }
        self.goto(head);
        self.place_label(done);
        for item in &spec.items {
            if let Item::Finally(forms) = item {
                self.progn(forms)?;
            }
        }
        // The default result: the anonymous collector, `t` after `always`/`never`, else nil.
        if let Some((_, c)) = cx.collectors.iter().find(|(n, _)| n.is_none()) {
            if let CollVar::Tmp(t) = c.var {
                return Ok(Val::of(Operand::Var(t)));
            }
        }
        let boolean =
            spec.items.iter().any(|i| matches!(i, Item::Stage(m) | Item::Main(m) if aggregate(m) == Some(true)));
        Ok(if boolean { Val::bool(Operand::Bool(true)) } else { Val::nil() })
    }

    /// A `loop` variable's Lisp name (`nil`: none; its binding is never read).
    fn loop_var(&mut self, var: &Form) -> R<String> {
        match var.as_symbol() {
            Some(s) if s.name == "NIL" && s.package.is_none() => Ok(s.name),
            Some(_) => Ok(self.binding_variable(var)?.name),
            None => self.err(var, "expected a variable name"),
        }
    }

    /// Evaluates a `for` clause's forms (in the order written) and binds its variable.
    fn for_binding<'s>(&mut self, var: &str, kind: &'s ForKind) -> R<Stage<'s>> {
        Ok(match kind {
            ForKind::Arith { preps } => {
                let mut start = None;
                let mut end = None;
                let mut step = Operand::Int(1.into());
                let mut down = false;
                for (p, form) in preps {
                    let v = self.expr(form)?;
                    match p {
                        Prep::From | Prep::UpFrom | Prep::DownFrom => {
                            down |= *p == Prep::DownFrom;
                            start = Some(self.spill_var(v).op);
                        }
                        Prep::By => {
                            step = self.spill(v).op;
                            // SBCL's `loop` declares the step `(real (0))`: a step ≤ 0 is a
                            // type-error there (never a loop forever).
                            let pos = self.binop(BinOp::Gt, step.clone(), Operand::Int(0.into()));
                            let fine = self.label("stepok");
                            self.if_goto(pos, fine);
                            let msg = Operand::Str(Arc::from("the loop step ~s is not a positive number"));
                            self.call_builtin("type_error", vec![msg, step.clone()]);
                            self.place_label(fine);
                        }
                        _ => {
                            let e = self.spill(v).op;
                            let op = match p {
                                Prep::To | Prep::UpTo => BinOp::Gt,
                                Prep::Below => BinOp::Ge,
                                Prep::DownTo => {
                                    down = true;
                                    BinOp::Lt
                                }
                                _ => {
                                    down = true;
                                    BinOp::Le
                                }
                            };
                            end = Some((e, op));
                        }
                    }
                }
                // `to` after `downfrom` counts down too.
                if down {
                    if let Some((_, op @ BinOp::Gt)) = &mut end {
                        *op = BinOp::Lt;
                    }
                }
                self.bind(var, start.unwrap_or_else(|| Operand::Int(0.into())));
                Stage::Arith { var: var.to_string(), end, step, down }
            }
            ForKind::In { list, cdrs } => {
                let l = self.expr(list)?;
                let rest = self.tmp();
                self.assign(rest, Expr::Operand(l.op));
                self.bind(var, Operand::Bool(false));
                Stage::In { var: var.to_string(), rest, cdrs: *cdrs }
            }
            ForKind::On { list, cdrs } => {
                let l = self.expr(list)?;
                // SBCL declares the variable a list: a non-list start is a type-error (hunt6 011).
                let l = self.call_builtin("check_list", vec![l.op, Operand::Str(Arc::from("loop for … on"))]);
                self.bind(var, l);
                Stage::On { var: var.to_string(), cdrs: *cdrs }
            }
            ForKind::Equals { init, then } => {
                self.bind(var, Operand::Bool(false));
                Stage::Equals { var: var.to_string(), init, then: then.as_ref() }
            }
        })
    }

    /// Binds the `into` variables of a main clause and makes its collectors.
    fn bind_collectors(
        &mut self,
        m: &Main,
        cx: &mut LoopCx,
        dup: &mut impl FnMut(&mut Self, &Form, &str) -> R<()>,
    ) -> R<()> {
        match m {
            Main::Accumulate { kind, into, at, .. } => {
                let key = match into {
                    Some(v) => Some(self.loop_var(v)?),
                    None => None,
                };
                if let Some((_, c)) = cx.collectors.iter().find(|(n, _)| *n == key) {
                    if c.kind.class() != kind.class() {
                        return self.err(at, "incompatible accumulations share one `loop` collector");
                    }
                    return Ok(());
                }
                let init = if kind.class() == 0 { Operand::Bool(false) } else { Operand::Int(0.into()) };
                let var = match (&key, into) {
                    (Some(k), Some(v)) => {
                        dup(self, v, k)?;
                        self.bind(k, init);
                        CollVar::Lisp(k.clone())
                    }
                    _ => {
                        let t = self.tmp();
                        self.assign(t, Expr::Operand(init));
                        CollVar::Tmp(t)
                    }
                };
                let first = (kind.class() == 2).then(|| {
                    let t = self.tmp();
                    self.assign(t, Expr::Operand(Operand::Bool(true)));
                    t
                });
                cx.collectors.push((key, Collector { var, kind: *kind, first }));
                Ok(())
            }
            Main::Cond { then, otherwise, .. } => {
                for c in then.iter().chain(otherwise) {
                    self.bind_collectors(c, cx, dup)?;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// One stage item; `first_item`: its later-iterations-only code is at the body's end.
    fn stage_item(&mut self, st: &Stage, first_item: bool, flag: Option<Name>, cx: &LoopCx) -> R<()> {
        let done = cx.done;
        if !first_item && st.varies() {
            // Later iterations only: skipped on the first.
            let Some(fl) = flag else { return Ok(()) };
            let skip = self.label("loopfirst");
            self.if_goto(Operand::Var(fl), skip);
            self.later_step(st)?;
            let over = self.label("looplater");
            self.goto(over);
            self.place_label(skip);
            if let Stage::Equals { var, init, then: Some(_) } = st {
                let v = self.expr(init)?;
                self.store_var(var, v.op);
            }
            self.place_label(over);
        }
        match st {
            Stage::Arith { var, end: Some((e, op)), .. } => {
                let x = self.var_operand(var);
                let t = self.binop(*op, x, e.clone());
                self.if_goto(t, done);
            }
            Stage::Arith { end: None, .. } | Stage::Equals { then: Some(_), .. } => {}
            Stage::In { var, rest, cdrs } => {
                let empty = self.call_builtin("null", vec![Operand::Var(*rest)]);
                self.if_goto(empty, done);
                let x = self.call_builtin("car", vec![Operand::Var(*rest)]);
                self.store_var(var, x);
                for _ in 0..*cdrs {
                    let tail = self.call_builtin("cdr", vec![Operand::Var(*rest)]);
                    self.assign(*rest, Expr::Operand(tail));
                }
            }
            Stage::On { var, .. } => {
                // `atom`: not a cons.
                let x = self.var_operand(var);
                let l = self.call_builtin("listp", vec![x.clone()]);
                let not_list = self.binop_unary_not(l);
                self.if_goto(not_list, done);
                let empty = self.call_builtin("null", vec![x]);
                self.if_goto(empty, done);
            }
            Stage::Equals { var, init, then: None } => {
                let v = self.expr(init)?;
                self.store_var(var, v.op);
            }
            Stage::Repeat { counter } => {
                let t = self.binop(BinOp::Le, Operand::Var(*counter), Operand::Int(0.into()));
                self.if_goto(t, done);
                let d = self.binop(BinOp::Sub, Operand::Var(*counter), Operand::Int(1.into()));
                self.assign(*counter, Expr::Operand(d));
            }
            Stage::Test(m) => self.main_clause(m, None, cx)?,
        }
        Ok(())
    }

    /// A varying stage item's code for the iterations after the first.
    fn later_step(&mut self, st: &Stage) -> R<()> {
        match st {
            Stage::Arith { var, step, down, .. } => {
                let x = self.var_operand(var);
                let n = self.binop(if *down { BinOp::Sub } else { BinOp::Add }, x, step.clone());
                self.store_var(var, n);
            }
            Stage::On { var, cdrs } => {
                let mut x = self.var_operand(var);
                for _ in 0..*cdrs {
                    x = self.call_builtin("cdr", vec![x]);
                }
                self.store_var(var, x);
            }
            Stage::Equals { var, then: Some(t), .. } => {
                let v = self.expr(t)?;
                self.store_var(var, v.op);
            }
            _ => {}
        }
        Ok(())
    }

    /// A body clause (or a leading test in the stage); `it`: the enclosing conditional's test
    /// value.
    fn main_clause(&mut self, m: &Main, it: Option<&Operand>, cx: &LoopCx) -> R<()> {
        let value = |me: &mut Self, a: &Arg| -> R<Operand> {
            match (a, it) {
                (Arg::Form(f), _) => Ok(me.expr(f)?.op),
                (Arg::It, Some(v)) => Ok(v.clone()),
                (Arg::It, None) => Ok(Operand::Bool(false)),
            }
        };
        match m {
            Main::Do(forms) => {
                self.progn(forms)?;
            }
            Main::Return(a) => {
                let v = value(self, a)?;
                self.loop_return(cx, v);
            }
            Main::Accumulate { kind, value: a, into, .. } => {
                let v = value(self, a)?;
                let key = into.as_ref().and_then(|f| f.as_symbol()).map(|s| s.name);
                let Some((_, c)) = cx.collectors.iter().find(|(n, _)| *n == key) else { return Ok(()) };
                let cur = match &c.var {
                    CollVar::Lisp(l) => self.var_operand(l),
                    CollVar::Tmp(t) => Operand::Var(*t),
                };
                let new = match kind {
                    Accum::Collect => {
                        let one = self.call_builtin("list", vec![v]);
                        Some(self.call_builtin("append", vec![cur, one]))
                    }
                    // SBCL's `append` copies each list it appends.
                    Accum::Append => Some(self.call_builtin("append", vec![cur, v, Operand::Bool(false)])),
                    Accum::Sum => Some(self.binop(BinOp::Add, cur, v)),
                    Accum::Count => {
                        let t = self.truth(Val::of(v));
                        let skip = self.label("nocount");
                        let n = self.binop_unary_not(t);
                        self.if_goto(n, skip);
                        let inc = self.binop(BinOp::Add, cur, Operand::Int(1.into()));
                        self.store_coll(&c.var, inc);
                        self.place_label(skip);
                        None
                    }
                    Accum::Maximize | Accum::Minimize => {
                        let f = if *kind == Accum::Maximize { "max" } else { "min" };
                        let Some(first) = c.first else { return Ok(()) };
                        let later = self.label("maxmin");
                        let over = self.label("maxmindone");
                        let v = self.spill_var(Val::of(v)).op;
                        let n = self.binop_unary_not(Operand::Var(first));
                        self.if_goto(n, later);
                        // The first value: still checked to be a real.
                        let x = self.call_builtin(f, vec![v.clone(), v.clone()]);
                        self.store_coll(&c.var, x);
                        self.assign(first, Expr::Operand(Operand::Bool(false)));
                        self.goto(over);
                        self.place_label(later);
                        let x = self.call_builtin(f, vec![cur, v]);
                        self.store_coll(&c.var, x);
                        self.place_label(over);
                        None
                    }
                };
                if let Some(n) = new {
                    self.store_coll(&c.var, n);
                }
            }
            Main::Cond { test, negate, then, otherwise } => {
                let v = self.expr(test)?;
                let v = self.spill_var(v);
                let t = self.truth(v.clone());
                let other = self.label("loopelse");
                let end = self.label("loopendif");
                let skip = if *negate { t } else { self.binop_unary_not(t) };
                self.if_goto(skip, other);
                for c in then {
                    self.main_clause(c, Some(&v.op), cx)?;
                }
                self.goto(end);
                self.place_label(other);
                for c in otherwise {
                    self.main_clause(c, None, cx)?;
                }
                self.place_label(end);
            }
            Main::While { test, negate } => {
                let v = self.expr(test)?;
                let t = self.truth(v);
                let stop = if *negate { t } else { self.binop_unary_not(t) };
                self.if_goto(stop, cx.done);
            }
            Main::Always { test, negate } => {
                let v = self.expr(test)?;
                let t = self.truth(v);
                let fine = self.label("always");
                let ok = if *negate { self.binop_unary_not(t) } else { t };
                self.if_goto(ok, fine);
                self.loop_return(cx, Operand::Bool(false));
                self.place_label(fine);
            }
            Main::Thereis(test) => {
                let v = self.expr(test)?;
                let v = self.spill_var(v);
                let t = self.truth(v.clone());
                let none = self.label("thereis");
                let n = self.binop_unary_not(t);
                self.if_goto(n, none);
                self.loop_return(cx, v.op);
                self.place_label(none);
            }
        }
        Ok(())
    }

    fn store_coll(&mut self, c: &CollVar, v: Operand) {
        match c {
            CollVar::Lisp(l) => self.store_var(l, v),
            CollVar::Tmp(t) => self.assign(*t, Expr::Operand(v)),
        }
    }

    /// Leaves the loop's block with `v`, skipping `finally` (SBCL's `return-from`).
    fn loop_return(&mut self, cx: &LoopCx, v: Operand) {
        let result = self.body.blocks[cx.block].result;
        self.assign(result, Expr::Operand(v));
        let top = self.body.cleanups.len();
        self.leave_to_block(cx.block, top);
    }
}

/// `Some(true)` for `always`/`never` (the loop's default result is then `t`), `Some(false)`
/// for `thereis`.
fn aggregate(m: &Main) -> Option<bool> {
    match m {
        Main::Always { .. } => Some(true),
        Main::Thereis(_) => Some(false),
        _ => None,
    }
}
