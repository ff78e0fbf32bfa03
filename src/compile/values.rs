//! Multiple values, where they are visible at compile time: `values`, the two values of
//! `floor` and `truncate`, and the forms that receive them (`multiple-value-bind`,
//! `multiple-value-list`, `nth-value`). Elsewhere a form has its primary value, as in Lisp.
//! A receiver of a form whose values are not known statically (a call of a plan function,
//! `if`, …) is rejected: guessing one value there could verify a wrong plan.

use super::{head_name, Lower, Val, R};
use crate::ipvl::{BinOp, Expr, Operand};
use crate::syntax::{Atom, Form, FormKind};

/// Built-ins that return exactly one value (besides atoms and quoted data).
const SINGLE_VALUED: &[&str] = &[
    "+",
    "-",
    "*",
    "/",
    "1+",
    "1-",
    "MOD",
    "REM",
    "MIN",
    "MAX",
    "ABS",
    "=",
    "/=",
    "<",
    ">",
    "<=",
    ">=",
    "ZEROP",
    "PLUSP",
    "MINUSP",
    "EVENP",
    "ODDP",
    "LIST",
    "CONS",
    "CAR",
    "CDR",
    "FIRST",
    "REST",
    "SECOND",
    "THIRD",
    "NTH",
    "LENGTH",
    "APPEND",
    "REVERSE",
    "MEMBER",
    "EQ",
    "EQL",
    "EQUAL",
    "LISTP",
    "CONSP",
    "NUMBERP",
    "FLOAT",
    "FLOATP",
    "RATIONAL",
    "INTEGERP",
    "RATIONALP",
    "REALP",
    "SYMBOLP",
    "STRINGP",
    "CHARACTERP",
    "CHAR-CODE",
    "CHAR-INT",
    "CODE-CHAR",
    "CHAR-UPCASE",
    "CHAR-DOWNCASE",
    "DIGIT-CHAR-P",
    "CHAR",
    "SCHAR",
    "NOT",
    "NULL",
    "ENDP",
    "TYPEP",
    "A",
    "AN",
    "DESIG-PROP-VALUE",
    "SYM-INT",
    "SYM-REAL",
    "SYM-BOOL",
];

impl Lower<'_> {
    /// `(values x…)` where one value is wanted: all are evaluated, the first is the value.
    pub(super) fn values_form(&mut self, args: &[Form]) -> R<Val> {
        let vals = self.args(args)?;
        Ok(vals.into_iter().next().unwrap_or_else(Val::nil))
    }

    /// Every value of `f`, or an error if they are not known at compile time.
    pub(super) fn all_values(&mut self, who: &str, f: &Form) -> R<Vec<Val>> {
        let head = if f.is_list() { head_name(f) } else { None };
        let items = f.items();
        let args = if items.is_empty() { &[][..] } else { &items[1..] };
        match head.as_deref() {
            None => Ok(vec![self.expr(f)?]),
            Some("VALUES") => {
                let vals = self.args(args)?;
                Ok(vals.into_iter().map(|v| self.spill_var(v)).collect())
            }
            Some("THE") if args.len() == 2 => {
                let vals = self.all_values(who, &args[1])?;
                self.the_values(vals, &args[0])
            }
            Some("PROGN") if !args.is_empty() => {
                self.each(&args[..args.len() - 1], false)?;
                self.all_values(who, &args[args.len() - 1])
            }
            Some(op @ ("FLOOR" | "TRUNCATE" | "CEILING" | "ROUND")) if (1..=2).contains(&args.len()) => {
                let vals = self.args(args)?;
                let a = self.spill_var(vals[0].clone()).op;
                let b = match vals.get(1) {
                    Some(b) => self.spill_var(b.clone()).op,
                    None => Operand::Int(1.into()),
                };
                let q = self.quotient(op, a.clone(), b.clone());
                // Lisp takes `a - q*b` after the operands' contagion: a single divisor of a
                // double is widened before the product (hunt8 003). An integer divisor stays.
                let b = match b {
                    Operand::Int(_) => b,
                    b => self.call_builtin("float_widen", vec![b, a.clone()]),
                };
                let qb = self.binop(BinOp::Mul, q.clone(), b);
                let r = self.binop(BinOp::Sub, a, qb);
                Ok(vec![Val::of(q), Val::of(r)])
            }
            Some("QUOTE") => Ok(vec![self.expr(f)?]),
            Some(h) if SINGLE_VALUED.contains(&h) && self.local_fns.iter().all(|l| l.lisp != h) => {
                Ok(vec![self.expr(f)?])
            }
            _ => self.err(
                f,
                format!(
                    "`{who}` of this form is not in the verifiable subset yet: its values are known only for `values`, `floor`, `truncate`, `progn`, `the` and single-valued built-ins"
                ),
            ),
        }
    }

    /// `(multiple-value-bind (var…) form body…)`: missing values are nil, extra ones dropped.
    pub(super) fn multiple_value_bind(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let (Some(vars), Some(form)) = (args.first(), args.get(1)) else {
            return self.err(f, "`multiple-value-bind` needs `(vars…) form`");
        };
        let names: Vec<String> = if vars.as_symbol().is_some_and(|s| s.name == "NIL") {
            vec![]
        } else if vars.is_list() {
            let mut out = Vec::new();
            for v in vars.items() {
                out.push(self.binding_variable(&v)?.name);
            }
            out
        } else {
            return self.err(vars, "expected a list of variables");
        };
        let vals = self.all_values("multiple-value-bind", form)?;
        let mut body = &args[2..];
        while body.first().is_some_and(|b| b.is_list() && head_name(b).as_deref() == Some("DECLARE")) {
            body = &body[1..];
        }
        self.scoped(|me| {
            for (i, n) in names.iter().enumerate() {
                let v = vals.get(i).map(|v| v.op.clone()).unwrap_or(Operand::Bool(false));
                me.bind(n, v);
            }
            let v = me.progn(body)?;
            Ok(me.spill_var(v))
        })
    }

    /// `(multiple-value-list form)`.
    pub(super) fn multiple_value_list(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let [form] = self.n_args::<1>(f, args)?;
        let vals = self.all_values("multiple-value-list", &form)?;
        if vals.is_empty() {
            return Ok(Val::nil());
        }
        Ok(Val::of(self.call_builtin("list", vals.into_iter().map(|v| v.op).collect())))
    }

    /// `(nth-value n form)` with a literal `n`.
    pub(super) fn nth_value(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let [n, form] = self.n_args::<2>(f, args)?;
        let FormKind::Atom(Atom::Int(i)) = n.kind() else {
            return self.err(&n, "`nth-value` with a computed index is not in the verifiable subset yet");
        };
        let vals = self.all_values("nth-value", &form)?;
        let k = usize::try_from(i).unwrap_or(usize::MAX);
        let v = vals.get(k).cloned().unwrap_or_else(Val::nil);
        let t = self.tmp();
        self.assign(t, Expr::Operand(v.op));
        Ok(Val::of(Operand::Var(t)))
    }
}
