//! Built-in numeric operators and comparisons, with the type checks SBCL makes.

use super::*;

impl Lower<'_> {
    /// Arithmetic, comparison and numeric predicates; `None` if `name` is none of them.
    pub(super) fn arith(&mut self, f: &Form, name: &str, args: &[Form]) -> Option<R<Val>> {
        let r = match name {
            "+" | "*" => (|| {
                let vals = self.args(args)?;
                let op = if name == "+" { BinOp::Add } else { BinOp::Mul };
                let unit = Operand::Int(if name == "+" { 0 } else { 1 }.into());
                let mut it = vals.into_iter();
                let mut acc = match it.next() {
                    None => return Ok(Val::of(unit)),
                    // (+ x) is x, but still a number check: x + 0.
                    Some(v) => v.op,
                };
                let mut any = false;
                for v in it {
                    acc = self.accumulate(op, acc, v.op, any);
                    any = true;
                }
                if !any {
                    acc = self.binop(op, acc, unit);
                }
                Ok(Val::of(acc))
            })(),
            "-" | "/" => (|| {
                let vals = self.args(args)?;
                let op = if name == "-" { BinOp::Sub } else { BinOp::Div };
                match vals.len() {
                    0 => self.err(f, format!("`{}` needs at least one argument", name)),
                    // (- x) negates: for 0.0 that is -0.0 in SBCL, where (- 0 0.0) is 0.0.
                    1 if name == "-" => {
                        let t = self.tmp();
                        self.assign(t, Expr::Unary(UnOp::Neg, vals[0].op.clone()));
                        Ok(Val::of(Operand::Var(t)))
                    }
                    1 => Ok(Val::of(self.binop(op, Operand::Int(1.into()), vals[0].op.clone()))),
                    _ => {
                        let mut acc = vals[0].op.clone();
                        for (i, v) in vals[1..].iter().enumerate() {
                            acc = self.accumulate(op, acc, v.op.clone(), i > 0);
                        }
                        Ok(Val::of(acc))
                    }
                }
            })(),
            "1+" | "1-" => (|| {
                let [x] = self.n_args::<1>(f, args)?;
                let v = self.expr(&x)?;
                let op = if name == "1+" { BinOp::Add } else { BinOp::Sub };
                Ok(Val::of(self.binop(op, v.op, Operand::Int(1.into()))))
            })(),
            "MOD" | "FLOOR" | "REM" | "TRUNCATE" => (|| {
                let vals = self.args(args)?;
                let (a, b) = match (name, vals.len()) {
                    (_, 2) => (vals[0].op.clone(), vals[1].op.clone()),
                    ("FLOOR" | "TRUNCATE", 1) => (vals[0].op.clone(), Operand::Int(1.into())),
                    _ => return self.err(f, format!("`{}` takes 2 arguments", name.to_lowercase())),
                };
                Ok(Val::of(match name {
                    "MOD" => self.binop(BinOp::Mod, a, b),
                    "REM" => self.call_builtin("rem", vec![a, b]),
                    _ => self.quotient(name, a, b),
                }))
            })(),
            "CEILING" | "ROUND" => (|| {
                let vals = self.args(args)?;
                let (a, b) = match vals.len() {
                    2 => (vals[0].op.clone(), vals[1].op.clone()),
                    _ => (vals[0].op.clone(), Operand::Int(1.into())),
                };
                Ok(Val::of(self.quotient(name, a, b)))
            })(),
            "EXPT" => (|| {
                let [base, power] = self.n_args::<2>(f, args)?;
                let vals = self.args(&[base, power])?;
                Ok(Val::of(self.expt(vals[0].op.clone(), vals[1].op.clone())))
            })(),
            "MIN" | "MAX" | "ABS" => (|| {
                let vals = self.args(args)?;
                if vals.is_empty() || (name == "ABS" && vals.len() != 1) {
                    return self.err(f, format!("wrong number of arguments to `{}`", name.to_lowercase()));
                }
                Ok(Val::of(self.call_builtin(&name.to_lowercase(), vals.into_iter().map(|v| v.op).collect())))
            })(),
            "=" | "/=" | "<" | ">" | "<=" | ">=" => (|| {
                let vals = self.args(args)?;
                if vals.is_empty() {
                    return self.err(f, format!("`{}` needs at least one argument", name));
                }
                let vals = if matches!(name, "=" | "/=") { self.numbers(name, vals) } else { vals };
                let op = match name {
                    "=" => BinOp::Eq,
                    "/=" => BinOp::Ne,
                    "<" => BinOp::Lt,
                    ">" => BinOp::Gt,
                    "<=" => BinOp::Le,
                    _ => BinOp::Ge,
                };
                if vals.len() == 1 {
                    // (< x) is true for any number and a type-error for anything else (hunt6
                    // 011b: IPVL's `=` is structural, so `x = x` did not check).
                    let checked = self.numbers(name, vals);
                    let t = self.binop(BinOp::Eq, checked[0].op.clone(), checked[0].op.clone());
                    return Ok(Val::bool(t));
                }
                let pairs: Vec<(usize, usize)> = if op == BinOp::Ne {
                    (0..vals.len()).flat_map(|i| ((i + 1)..vals.len()).map(move |j| (i, j))).collect()
                } else {
                    (0..vals.len() - 1).map(|i| (i, i + 1)).collect()
                };
                let mut acc: Option<Operand> = None;
                for (i, j) in pairs {
                    let c = self.binop(op, vals[i].op.clone(), vals[j].op.clone());
                    acc = Some(match acc {
                        None => c,
                        Some(a) => self.binop(BinOp::And, a, c),
                    });
                }
                Ok(Val::bool(acc.unwrap_or(Operand::Bool(true))))
            })(),
            "ZEROP" | "PLUSP" | "MINUSP" | "EVENP" | "ODDP" => (|| {
                let [x] = self.n_args::<1>(f, args)?;
                let v = self.expr(&x)?;
                let v = match name {
                    "ZEROP" => self.numbers("zerop", vec![v]).remove(0),
                    "EVENP" | "ODDP" => {
                        let op = Operand::Str(Arc::from(name.to_lowercase().as_str()));
                        Val::of(self.call_builtin("check_integer", vec![v.op, op]))
                    }
                    _ => v,
                };
                let zero = Operand::Int(0.into());
                let t = match name {
                    "ZEROP" => self.binop(BinOp::Eq, v.op, zero),
                    "PLUSP" => self.binop(BinOp::Gt, v.op, zero),
                    "MINUSP" => self.binop(BinOp::Lt, v.op, zero),
                    _ => {
                        let m = self.binop(BinOp::Mod, v.op, Operand::Int(2.into()));
                        let want = if name == "EVENP" { 0 } else { 1 };
                        self.binop(BinOp::Eq, m, Operand::Int(want.into()))
                    }
                };
                Ok(Val::bool(t))
            })(),
            _ => return None,
        };
        Some(r)
    }

    /// The quotient of `floor`, `truncate`, `ceiling` or `round` (`name`) of `a` by `b`; the
    /// remainder (second value) is `a - q*b` for all four.
    pub(super) fn quotient(&mut self, name: &str, a: Operand, b: Operand) -> Operand {
        // The type errors name the function the plan called, not the operations below.
        let (a, b) = if matches!(name, "CEILING" | "ROUND") {
            let shown = Operand::Str(Arc::from(name.to_lowercase().as_str()));
            let a = self.call_builtin("check_number", vec![a, shown.clone()]);
            let a = self.spill_var(Val::of(a)).op;
            (a, self.call_builtin("check_number", vec![b, shown]))
        } else {
            (a, b)
        };
        match name {
            "FLOOR" => self.binop(BinOp::IntDiv, a, b),
            "TRUNCATE" => self.call_builtin("truncate", vec![a, b]),
            // ceiling(a/b) = -floor(-a/b).
            "CEILING" => {
                let na = self.binop(BinOp::Sub, Operand::Int(0.into()), a);
                let q = self.binop(BinOp::IntDiv, na, b);
                self.binop(BinOp::Sub, Operand::Int(0.into()), q)
            }
            // Round to the nearest integer, halves to the even one (CLHS `round`). Of floats
            // by another divisor than 1, SBCL rounds by the truncated float quotient's
            // remainder, not the rounded quotient: `float_check` makes sure they agree.
            _ => {
                if !matches!(&b, Operand::Int(i) if *i == 1.into()) {
                    let what = Operand::Str(Arc::from("round"));
                    self.call_builtin("float_check", vec![what, a.clone(), b.clone()]);
                }
                let x = self.binop(BinOp::Div, a, b);
                let x = self.spill_var(Val::of(x)).op;
                let fl = self.binop(BinOp::IntDiv, x.clone(), Operand::Int(1.into()));
                let fl = self.spill_var(Val::of(fl)).op;
                let frac = self.binop(BinOp::Sub, x, fl.clone());
                let frac = self.spill_var(Val::of(frac)).op;
                let half = self.real_operand(&BigRational::new(1.into(), 2.into()));
                let q = self.tmp();
                self.assign(q, Expr::Operand(fl.clone()));
                let up = self.label("roundup");
                let done = self.label("rounddone");
                let above = self.binop(BinOp::Gt, frac.clone(), half.clone());
                self.if_goto(above, up);
                let at = self.binop(BinOp::Eq, frac, half);
                let m = self.binop(BinOp::Mod, fl.clone(), Operand::Int(2.into()));
                let odd = self.binop(BinOp::Eq, m, Operand::Int(1.into()));
                let tie_up = self.binop(BinOp::And, at, odd);
                self.if_goto(tie_up, up);
                self.goto(done);
                self.place_label(up);
                let next = self.binop(BinOp::Add, fl, Operand::Int(1.into()));
                self.assign(q, Expr::Operand(next));
                self.place_label(done);
                Operand::Var(q)
            }
        }
    }

    /// `(expt base power)` for an integer `power` ≥ 0, by repeated multiplication (exact);
    /// another exponent is an `unsupported` violation (Lisp gives a float or a ratio).
    pub(super) fn expt(&mut self, base: Operand, power: Operand) -> Operand {
        let base = self.call_builtin("check_number", vec![base, Operand::Str(Arc::from("expt"))]);
        let base = self.spill_var(Val::of(base)).op;
        let power = self.spill_var(Val::of(power)).op;
        let int = self.call_builtin("typep", vec![power.clone(), Operand::Str(Arc::from("INTEGER"))]);
        let ok = self.label("exptint");
        self.if_goto(int, ok);
        self.call_builtin(
            "unsupported",
            vec![Operand::Str(Arc::from("`expt` with an exponent that is not an integer ≥ 0 is not modelled"))],
        );
        self.place_label(ok);
        let neg = self.binop(BinOp::Lt, power.clone(), Operand::Int(0.into()));
        let fine = self.label("exptnonneg");
        let nn = self.binop_unary_not(neg);
        self.if_goto(nn, fine);
        self.call_builtin(
            "unsupported",
            vec![Operand::Str(Arc::from("`expt` with an exponent that is not an integer ≥ 0 is not modelled"))],
        );
        self.place_label(fine);
        // Of a float base, SBCL multiplies by repeated squaring: the same value only where
        // every partial product is exact.
        self.call_builtin("float_check", vec![Operand::Str(Arc::from("expt")), base.clone(), power.clone()]);
        // One in the type of the base (`(expt 2.0 0)` is 1.0): `(base - base) + 1`.
        let zero = self.binop(BinOp::Sub, base.clone(), base.clone());
        let acc = self.tmp();
        self.assign(acc, Expr::Binary(BinOp::Add, zero, Operand::Int(1.into())));
        let i = self.tmp();
        self.assign(i, Expr::Operand(Operand::Int(0.into())));
        let head = self.label("expt");
        let done = self.label("endexpt");
        self.place_label(head);
        let stop = self.binop(BinOp::Ge, Operand::Var(i), power);
        self.if_goto(stop, done);
        let m = self.binop(BinOp::Mul, Operand::Var(acc), base);
        self.assign(acc, Expr::Operand(m));
        let n = self.binop(BinOp::Add, Operand::Var(i), Operand::Int(1.into()));
        self.assign(i, Expr::Operand(n));
        self.goto(head);
        self.place_label(done);
        Operand::Var(acc)
    }

    /// `vals`, each checked to be a number (IPVL's `=` is structural; Lisp's `=` and `zerop`
    /// signal a type error on anything else). Numeric literals need no check.
    pub(super) fn numbers(&mut self, op: &str, vals: Vec<Val>) -> Vec<Val> {
        if self.numbers_known {
            return vals;
        }
        vals.into_iter()
            .map(|v| match v.op {
                Operand::Int(_) | Operand::Real(_) | Operand::Float(..) => v,
                _ => Val::of(self.call_builtin("check_number", vec![v.op, Operand::Str(Arc::from(op))])),
            })
            .collect()
    }

    /// `acc op x`: into a fresh temporary the first time, then (`again`, `acc` being that
    /// temporary) into `acc` itself, so an n-ary `(+ …)` of a million arguments uses one
    /// temporary rather than a million names.
    fn accumulate(&mut self, op: BinOp, acc: Operand, x: Operand, again: bool) -> Operand {
        match acc {
            Operand::Var(t) if again => {
                self.assign(t, Expr::Binary(op, Operand::Var(t), x));
                Operand::Var(t)
            }
            acc => self.binop(op, acc, x),
        }
    }
}
