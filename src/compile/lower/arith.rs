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
                    acc = self.binop(op, acc, v.op);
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
                    1 => {
                        let unit = Operand::Int(if name == "-" { 0 } else { 1 }.into());
                        Ok(Val::of(self.binop(op, unit, vals[0].op.clone())))
                    }
                    _ => {
                        let mut acc = vals[0].op.clone();
                        for v in &vals[1..] {
                            acc = self.binop(op, acc, v.op.clone());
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
                    "FLOOR" => self.binop(BinOp::IntDiv, a, b),
                    "REM" => self.call_builtin("rem", vec![a, b]),
                    _ => self.call_builtin("truncate", vec![a, b]),
                }))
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
                    // (< x) is true for any number; keep the number check.
                    let t = self.binop(BinOp::Eq, vals[0].op.clone(), vals[0].op.clone());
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

    /// `vals`, each checked to be a number (IPVL's `=` is structural; Lisp's `=` and `zerop`
    /// signal a type error on anything else). Numeric literals need no check.
    pub(super) fn numbers(&mut self, op: &str, vals: Vec<Val>) -> Vec<Val> {
        vals.into_iter()
            .map(|v| match v.op {
                Operand::Int(_) | Operand::Real(_) => v,
                _ => Val::of(self.call_builtin("check_number", vec![v.op, Operand::Str(Arc::from(op))])),
            })
            .collect()
    }
}
