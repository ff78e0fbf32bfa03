//! Built-in list functions (`car`, `nth`, `member`, …) compiled to IPVL built-in calls.

use super::*;

impl Lower<'_> {
    /// List functions and predicates that map onto built-ins.
    pub(super) fn list_builtin(&mut self, f: &Form, name: &str, args: &[Form]) -> Option<R<Val>> {
        let (builtin, arity, boolean): (&str, Option<usize>, bool) = match name {
            "LIST" => ("list", None, false),
            "CONS" => ("cons", Some(2), false),
            "CAR" | "FIRST" => ("car", Some(1), false),
            "CDR" | "REST" => ("cdr", Some(1), false),
            "NTH" => ("nth", Some(2), false),
            "LENGTH" => ("length", Some(1), false),
            "APPEND" => ("append", None, false),
            "REVERSE" => ("reverse", Some(1), false),
            // One variable read twice is one object, whatever its value (a string, a bignum):
            // nothing runs between the two reads.
            "EQ" | "EQL" if matches!(args, [a, b] if same_variable(a, b)) => {
                return Some((|| {
                    self.args(args)?;
                    Ok(Val::bool(Operand::Bool(true)))
                })());
            }
            "EQ" => ("eq", Some(2), true),
            "EQL" => ("eql", Some(2), true),
            "EQUAL" => ("equal", Some(2), true),
            "LISTP" => ("listp", Some(1), true),
            "CONSP" => {
                return Some((|| {
                    // A cons is a non-empty list: `(consp nil)` is false.
                    let [x] = self.n_args::<1>(f, args)?;
                    let v = self.expr(&x)?;
                    let v = self.spill(v);
                    let l = self.call_builtin("listp", vec![v.op.clone()]);
                    let e = self.call_builtin("null", vec![v.op]);
                    let ne = self.binop_unary_not(e);
                    Ok(Val::bool(self.binop(BinOp::And, l, ne)))
                })());
            }
            "NUMBERP" => ("numberp", Some(1), true),
            "SYMBOLP" => ("symbolp", Some(1), true),
            "STRINGP" => ("stringp", Some(1), true),
            // `(float x [proto])` and `(rational x)`: the number with its kind changed.
            "FLOAT" => ("float", None, false),
            "RATIONAL" => ("rational", Some(1), false),
            "INTEGERP" | "RATIONALP" | "REALP" | "FLOATP" => {
                // As `(typep x 'integer)` etc. (see `types.rs`), exact: whether a number is a
                // float is part of its value.
                let ty = &name[..name.len() - 1];
                return Some((|| {
                    let [x] = self.n_args::<1>(f, args)?;
                    let v = self.expr(&x)?;
                    let t = self.call_builtin("typep", vec![v.op, Operand::Str(Arc::from(ty))]);
                    Ok(Val::bool(t))
                })());
            }
            "SECOND" | "THIRD" => {
                let idx = if name == "SECOND" { 1 } else { 2 };
                return Some((|| {
                    let [l] = self.n_args::<1>(f, args)?;
                    let v = self.expr(&l)?;
                    Ok(Val::of(self.call_builtin("nth", vec![Operand::Int(idx.into()), v.op])))
                })());
            }
            "MEMBER" | "ASSOC" | "FIND" | "POSITION" | "COUNT" | "REMOVE" => {
                return Some((|| {
                    let (test, pos) = self.seq_test(name, args)?;
                    if pos.len() != 2 {
                        // A wrong count (or keywords other than `:test`): compiled only as
                        // far as Lisp would get, an arity violation, or outside the subset.
                        if pos.len() > 2 {
                            return self.err(
                                &pos[2],
                                format!(
                                    "`{}` with these arguments is not in the verifiable subset yet: only `:test` is",
                                    name.to_lowercase()
                                ),
                            );
                        }
                        let vals = self.args(pos)?;
                        let mut ops = vec![Operand::Str(Arc::from(name.to_lowercase().as_str()))];
                        ops.extend(vals.into_iter().map(|v| v.op));
                        let r = self.rel(f);
                        self.diag(
                            Severity::Warning,
                            r,
                            format!(
                                "`{}` takes 2 arguments but is called with {}: the call signals an error when it runs",
                                name.to_lowercase(),
                                pos.len()
                            ),
                        );
                        self.call_builtin("wrong_arity", ops);
                        return Ok(Val::nil());
                    }
                    let vals = self.args(pos)?;
                    let x = self.spill_var(vals[0].clone()).op;
                    let l = vals[1].op.clone();
                    Ok(match name {
                        "MEMBER" => self.member(x, l, test),
                        _ => self.sequence_search(name, x, l, test),
                    })
                })());
            }
            "NTHCDR" | "LAST" => {
                return Some((|| {
                    let vals = self.args(args)?;
                    let ok = if name == "LAST" { vals.len() == 1 } else { vals.len() == 2 };
                    if !ok {
                        return self.err(
                            f,
                            format!(
                                "`{}` with these arguments is not in the verifiable subset yet",
                                name.to_lowercase()
                            ),
                        );
                    }
                    Ok(Val::of(if name == "LAST" {
                        self.last(vals[0].op.clone())
                    } else {
                        self.nthcdr(vals[0].op.clone(), vals[1].op.clone())
                    }))
                })());
            }
            _ => return None,
        };
        Some((|| {
            if let Some(n) = arity {
                if args.len() != n {
                    return self.err(
                        f,
                        format!(
                            "`{}` takes {n} argument{}, got {}",
                            name.to_lowercase(),
                            if n == 1 { "" } else { "s" },
                            args.len()
                        ),
                    );
                }
            }
            let vals = self.args(args)?;
            let op = self.call_builtin(builtin, vals.into_iter().map(|v| v.op).collect());
            Ok(Val { op, boolean })
        })())
    }

    /// The `:test` of a sequence function (`#'equal`, `#'eql`, `#'eq`; the default is `eql`)
    /// and the arguments before it.
    fn seq_test<'a>(&mut self, name: &str, args: &'a [Form]) -> R<(&'static str, &'a [Form])> {
        match args.get(2..) {
            Some([k, t]) if k.as_symbol().is_some_and(|s| s.keyword && s.name == "TEST") => {
                let fun = match t.kind() {
                    FormKind::Prefixed(SyntaxKind::FUNCTION | SyntaxKind::QUOTE) => {
                        t.items().into_iter().next().and_then(|s| s.as_symbol())
                    }
                    _ => None,
                };
                match fun.map(|s| s.name).as_deref() {
                    Some("EQUAL") => Ok(("equal", &args[..2])),
                    Some("EQ") => Ok(("eq", &args[..2])),
                    Some("EQL") => Ok(("eql", &args[..2])),
                    _ => self.err(
                        t,
                        format!("`{}` with this `:test` is not in the verifiable subset yet", name.to_lowercase()),
                    ),
                }
            }
            _ => Ok(("eql", args)),
        }
    }

    /// Walks the list `l`: `body` gets each element and the label that ends the walk early.
    /// An IPVL loop, so symbolic tests branch as the Lisp code would.
    fn walk(&mut self, l: Operand, mut body: impl FnMut(&mut Self, Operand, Name)) {
        let rest = self.tmp();
        self.assign(rest, Expr::Operand(l));
        let head = self.label("walk");
        let done = self.label("endwalk");
        self.place_label(head);
        let empty = self.call_builtin("null", vec![Operand::Var(rest)]);
        self.if_goto(empty, done);
        let e = self.call_builtin("car", vec![Operand::Var(rest)]);
        let e = self.spill_var(Val::of(e)).op;
        let tail = self.call_builtin("cdr", vec![Operand::Var(rest)]);
        self.assign(rest, Expr::Operand(tail));
        body(self, e, done);
        self.goto(head);
        self.place_label(done);
    }

    /// `assoc`, `find`, `position`, `count`, `remove` of `x` in the list `l` under `test`.
    fn sequence_search(&mut self, name: &str, x: Operand, l: Operand, test: &str) -> Val {
        let result = self.tmp();
        let init = match name {
            "COUNT" => Operand::Int(0.into()),
            _ => Operand::Bool(false),
        };
        self.assign(result, Expr::Operand(init));
        let index = self.tmp();
        self.assign(index, Expr::Operand(Operand::Int(0.into())));
        if name != "ASSOC" {
            // A sequence function: Lisp takes a string too, which this walk cannot (it is no
            // `type-error` Lisp would signal).
            let ok = self.label("notstring");
            let is_string = self.call_builtin("stringp", vec![l.clone()]);
            let not = self.binop_unary_not(is_string);
            self.if_goto(not, ok);
            let msg = format!("`{}` of a string: seecer's sequence functions take lists only", name.to_lowercase());
            self.call_builtin("unsupported", vec![Operand::Str(Arc::from(msg.as_str()))]);
            self.place_label(ok);
        }
        self.walk(l, |me, e, done| {
            // `assoc` compares the car of each (non-nil) element: an alist of lists here.
            if name == "ASSOC" {
                // Each element's car is compared; a nil element is skipped (CLHS `assoc`).
                let next = me.label("assocnext");
                let nil = me.call_builtin("null", vec![e.clone()]);
                me.if_goto(nil, next);
                let k = me.call_builtin("car", vec![e.clone()]);
                let hit = me.call_builtin(test, vec![x.clone(), k]);
                let miss = me.binop_unary_not(hit);
                me.if_goto(miss, next);
                me.assign(result, Expr::Operand(e.clone()));
                me.goto(done);
                me.place_label(next);
                return;
            }
            let key = e.clone();
            let hit = me.call_builtin(test, vec![x.clone(), key]);
            match name {
                "COUNT" => {
                    let miss = me.binop_unary_not(hit);
                    let skip = me.label("countskip");
                    me.if_goto(miss, skip);
                    let n = me.binop(BinOp::Add, Operand::Var(result), Operand::Int(1.into()));
                    me.assign(result, Expr::Operand(n));
                    me.place_label(skip);
                }
                "REMOVE" => {
                    // Kept elements, in reverse (reversed at the end).
                    let skip = me.label("removeskip");
                    me.if_goto(hit, skip);
                    let c = me.call_builtin("cons", vec![e.clone(), Operand::Var(result)]);
                    me.assign(result, Expr::Operand(c));
                    me.place_label(skip);
                }
                _ => {
                    let miss = me.binop_unary_not(hit);
                    let next = me.label("searchnext");
                    me.if_goto(miss, next);
                    let v = if name == "POSITION" { Operand::Var(index) } else { e.clone() };
                    me.assign(result, Expr::Operand(v));
                    me.goto(done);
                    me.place_label(next);
                }
            }
            let n = me.binop(BinOp::Add, Operand::Var(index), Operand::Int(1.into()));
            me.assign(index, Expr::Operand(n));
        });
        if name == "REMOVE" {
            let r = self.call_builtin("reverse", vec![Operand::Var(result)]);
            return Val::of(r);
        }
        Val::of(Operand::Var(result))
    }

    /// `(last l)`: the last cons of `l` (nil for nil).
    fn last(&mut self, l: Operand) -> Operand {
        let rest = self.tmp();
        self.assign(rest, Expr::Operand(l));
        let head = self.label("last");
        let done = self.label("endlast");
        self.place_label(head);
        let empty = self.call_builtin("null", vec![Operand::Var(rest)]);
        self.if_goto(empty, done);
        let tail = self.call_builtin("cdr", vec![Operand::Var(rest)]);
        let tail = self.spill_var(Val::of(tail)).op;
        let end = self.call_builtin("null", vec![tail.clone()]);
        self.if_goto(end, done);
        self.assign(rest, Expr::Operand(tail));
        self.goto(head);
        self.place_label(done);
        Operand::Var(rest)
    }

    /// `(nthcdr n l)` for an integer `n` ≥ 0 (a negative `n` is `unsupported`, a type error
    /// in Lisp; a non-integer is a `type-error`).
    fn nthcdr(&mut self, n: Operand, l: Operand) -> Operand {
        let n = self.call_builtin("check_integer", vec![n, Operand::Str(Arc::from("nthcdr"))]);
        let n = self.spill_var(Val::of(n)).op;
        let neg = self.binop(BinOp::Lt, n.clone(), Operand::Int(0.into()));
        let fine = self.label("nthcdrok");
        let nn = self.binop_unary_not(neg);
        self.if_goto(nn, fine);
        self.call_builtin("unsupported", vec![Operand::Str(Arc::from("`nthcdr` of a negative index"))]);
        self.place_label(fine);
        // The list is checked even for index 0, as SBCL does (hunt6 011).
        let l = self.call_builtin("check_list", vec![l, Operand::Str(Arc::from("nthcdr"))]);
        let rest = self.tmp();
        self.assign(rest, Expr::Operand(l));
        let i = self.tmp();
        self.assign(i, Expr::Operand(Operand::Int(0.into())));
        let head = self.label("nthcdr");
        let done = self.label("endnthcdr");
        self.place_label(head);
        let stop = self.binop(BinOp::Ge, Operand::Var(i), n);
        self.if_goto(stop, done);
        let tail = self.call_builtin("cdr", vec![Operand::Var(rest)]);
        self.assign(rest, Expr::Operand(tail));
        let k = self.binop(BinOp::Add, Operand::Var(i), Operand::Int(1.into()));
        self.assign(i, Expr::Operand(k));
        self.goto(head);
        self.place_label(done);
        Operand::Var(rest)
    }

    /// `(member x l)`: the tail of `l` starting at the first element `eql` to `x`, or nil.
    /// A loop in IPVL, so symbolic comparisons branch like the Lisp code would.
    pub(super) fn member(&mut self, x: Operand, l: Operand, test: &str) -> Val {
        let rest = self.tmp();
        self.assign(rest, Expr::Operand(l));
        let result = self.tmp();
        self.assign(result, Expr::Operand(Operand::Bool(false)));
        let head = self.label("member");
        let done = self.label("endmember");
        let found = self.label("found");
        self.place_label(head);
        let empty = self.call_builtin("null", vec![Operand::Var(rest)]);
        self.if_goto(empty, done);
        let e = self.call_builtin("car", vec![Operand::Var(rest)]);
        let c = self.call_builtin(test, vec![x, e]);
        self.if_goto(c, found);
        let tail = self.call_builtin("cdr", vec![Operand::Var(rest)]);
        self.assign(rest, Expr::Operand(tail));
        self.goto(head);
        self.place_label(found);
        self.assign(result, Expr::Operand(Operand::Var(rest)));
        self.place_label(done);
        Val::of(Operand::Var(result))
    }
}

/// Whether `a` and `b` are the same variable (a symbol that is not a keyword, `nil` or `t`).
fn same_variable(a: &Form, b: &Form) -> bool {
    match (a.as_symbol(), b.as_symbol()) {
        (Some(x), Some(y)) => !x.keyword && !x.uninterned && x == y && x.name != "NIL" && x.name != "T",
        _ => false,
    }
}
