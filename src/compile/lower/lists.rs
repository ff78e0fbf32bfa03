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
            "EQ" | "EQL" => ("eql", Some(2), true),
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
            "INTEGERP" | "RATIONALP" | "REALP" => {
                // As `(typep x 'integer)` etc. (see `types.rs`): `rationalp` of a non-integer
                // real is `unsupported` (seecer's exact reals do not tell a ratio from a float).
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
            "MEMBER" => {
                return Some((|| {
                    // `:test #'equal` (or `eq`/`eql`); the default test is `eql`.
                    let (test, pos) = match args.get(2..) {
                        Some([k, t]) if k.as_symbol().is_some_and(|s| s.keyword && s.name == "TEST") => {
                            let fun = match t.kind() {
                                FormKind::Prefixed(SyntaxKind::FUNCTION | SyntaxKind::QUOTE) => {
                                    t.items().into_iter().next().and_then(|s| s.as_symbol())
                                }
                                _ => None,
                            };
                            match fun.map(|s| s.name).as_deref() {
                                Some("EQUAL") => ("equal", &args[..2]),
                                Some("EQ" | "EQL") => ("eql", &args[..2]),
                                _ => {
                                    return self
                                        .err(t, "`member` with this `:test` is not in the verifiable subset yet")
                                }
                            }
                        }
                        _ => ("eql", args),
                    };
                    let [x, l] = self.n_args::<2>(f, pos)?;
                    let vals = self.args(&[x, l])?;
                    Ok(self.member(vals[0].op.clone(), vals[1].op.clone(), test))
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
