//! Iteration: `dotimes`, `dolist` and the `loop` clauses of the subset.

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

    /// `loop`: the simple form (a body repeated until `return`) and the clauses `for … from …
    /// to/below/downto … [by …]`, `for … in …`, `repeat`, `while`, `until`, `do`.
    pub(super) fn loop_form(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let is_kw = |x: &Form, names: &[&str]| x.as_symbol().is_some_and(|s| names.contains(&s.name.as_str()));
        let simple = args.iter().all(|a| a.is_list());
        self.block("NIL", args, |me| {
            me.scoped(|me| {
                let head = me.label("loop");
                let done = me.label("endloop");
                if simple {
                    me.place_label(head);
                    me.progn(args)?;
                    me.goto(head);
                    me.place_label(done);
                    return Ok(Val::nil());
                }
                // Parse clauses into (test-and-body code emitters) in order.
                enum Clause {
                    From { var: String, end: Option<(Operand, BinOp)>, step: Operand, down: bool },
                    In { var: String, rest: Name },
                    Repeat { counter: Name },
                    While(Form, bool),
                    Do(Vec<Form>),
                }
                let mut clauses = Vec::new();
                let mut i = 0;
                while i < args.len() {
                    let a = &args[i];
                    if is_kw(a, &["FOR", "AS"]) {
                        let Some(var) = args.get(i + 1).filter(|v| v.as_symbol().is_some()) else {
                            return me.err(a, "expected a variable after `for`");
                        };
                        // `loop` destructures: a `nil` variable is no variable (the binding
                        // of `NIL` is never read: `nil` is the constant).
                        let var = match var.as_symbol() {
                            Some(s) if s.name == "NIL" && s.package.is_none() => s,
                            _ => me.binding_variable(var)?,
                        };
                        let Some(kw) = args.get(i + 2) else { return me.err(a, "expected `from` or `in`") };
                        if is_kw(kw, &["IN"]) {
                            let Some(lf) = args.get(i + 3) else { return me.err(kw, "expected a list") };
                            let l = me.expr(lf)?;
                            let rest = me.tmp();
                            me.assign(rest, Expr::Operand(l.op));
                            me.bind(&var.name, Operand::Bool(false));
                            clauses.push(Clause::In { var: var.name.clone(), rest });
                            i += 4;
                        } else if is_kw(kw, &["FROM", "UPFROM", "DOWNFROM"]) {
                            let Some(start) = args.get(i + 3) else { return me.err(kw, "expected a start value") };
                            let s = me.expr(start)?;
                            let s = me.spill_var(s);
                            let mut down = is_kw(kw, &["DOWNFROM"]);
                            let mut end = None;
                            let mut step = Operand::Int(1.into());
                            let mut j = i + 4;
                            loop {
                                match args.get(j) {
                                    Some(k) if is_kw(k, &["TO", "UPTO", "BELOW", "DOWNTO", "ABOVE"]) => {
                                        let Some(ef) = args.get(j + 1) else {
                                            return me.err(k, "expected an end value");
                                        };
                                        let e = me.expr(ef)?;
                                        let e = me.spill(e);
                                        let name = k.as_symbol().map(|s| s.name).unwrap_or_default();
                                        let op = match name.as_str() {
                                            "TO" | "UPTO" => BinOp::Gt,
                                            "BELOW" => BinOp::Ge,
                                            "DOWNTO" => {
                                                down = true;
                                                BinOp::Lt
                                            }
                                            _ => {
                                                down = true;
                                                BinOp::Le
                                            }
                                        };
                                        end = Some((e.op, op));
                                        j += 2;
                                    }
                                    Some(k) if is_kw(k, &["BY"]) => {
                                        let Some(bf) = args.get(j + 1) else { return me.err(k, "expected a step") };
                                        let b = me.expr(bf)?;
                                        step = me.spill(b).op;
                                        // SBCL's `loop` declares the step `(real (0))`: a step
                                        // ≤ 0 is a type-error there (never a loop forever).
                                        let pos = me.binop(BinOp::Gt, step.clone(), Operand::Int(0.into()));
                                        let fine = me.label("stepok");
                                        me.if_goto(pos, fine);
                                        let msg = Operand::Str(Arc::from("the loop step ~s is not a positive number"));
                                        me.call_builtin("type_error", vec![msg, step.clone()]);
                                        me.place_label(fine);
                                        j += 2;
                                    }
                                    _ => break,
                                }
                            }
                            me.bind(&var.name, s.op);
                            clauses.push(Clause::From { var: var.name.clone(), end, step, down });
                            i = j;
                        } else {
                            return me.err(kw, "only `for … from …` and `for … in …` are in the verifiable subset");
                        }
                    } else if is_kw(a, &["REPEAT"]) {
                        let Some(nf) = args.get(i + 1) else { return me.err(a, "expected a count") };
                        let n = me.expr(nf)?;
                        let counter = me.tmp();
                        me.assign(counter, Expr::Operand(n.op));
                        clauses.push(Clause::Repeat { counter });
                        i += 2;
                    } else if is_kw(a, &["WHILE", "UNTIL"]) {
                        let Some(c) = args.get(i + 1) else { return me.err(a, "expected a condition") };
                        clauses.push(Clause::While(c.clone(), is_kw(a, &["WHILE"])));
                        i += 2;
                    } else if is_kw(a, &["DO", "DOING"]) {
                        let mut forms = Vec::new();
                        let mut j = i + 1;
                        while let Some(x) = args.get(j) {
                            if !x.is_list() {
                                break;
                            }
                            forms.push(x.clone());
                            j += 1;
                        }
                        clauses.push(Clause::Do(forms));
                        i = j;
                    } else {
                        let what = a.text();
                        return me.err(a, format!("the `loop` clause `{what}` is not in the verifiable subset yet"));
                    }
                }
                me.place_label(head);
                for c in &clauses {
                    match c {
                        Clause::From { var, end: Some((e, op)), .. } => {
                            let x = me.var_operand(var);
                            let t = me.binop(*op, x, e.clone());
                            me.if_goto(t, done);
                        }
                        Clause::From { end: None, .. } => {}
                        Clause::In { var, rest } => {
                            let empty = me.call_builtin("null", vec![Operand::Var(*rest)]);
                            me.if_goto(empty, done);
                            let x = me.call_builtin("car", vec![Operand::Var(*rest)]);
                            me.store_var(var, x);
                        }
                        Clause::Repeat { counter } => {
                            let t = me.binop(BinOp::Le, Operand::Var(*counter), Operand::Int(0.into()));
                            me.if_goto(t, done);
                            let d = me.binop(BinOp::Sub, Operand::Var(*counter), Operand::Int(1.into()));
                            me.assign(*counter, Expr::Operand(d));
                        }
                        Clause::While(cf, is_while) => {
                            let v = me.expr(cf)?;
                            let t = me.truth(v);
                            if *is_while {
                                let nt = me.binop_unary_not(t);
                                me.if_goto(nt, done);
                            } else {
                                me.if_goto(t, done);
                            }
                        }
                        Clause::Do(forms) => {
                            me.progn(forms)?;
                        }
                    }
                }
                for c in &clauses {
                    match c {
                        Clause::From { var, step, down, .. } => {
                            let x = me.var_operand(var);
                            let n = me.binop(if *down { BinOp::Sub } else { BinOp::Add }, x, step.clone());
                            me.store_var(var, n);
                        }
                        Clause::In { rest, .. } => {
                            let tail = me.call_builtin("cdr", vec![Operand::Var(*rest)]);
                            me.assign(*rest, Expr::Operand(tail));
                        }
                        _ => {}
                    }
                }
                me.goto(head);
                me.place_label(done);
                let _ = f;
                Ok(Val::nil())
            })
        })
    }
}
