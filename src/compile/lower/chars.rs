//! The character functions of Common Lisp, mapped onto the engine's character built-ins
//! (`engine/chars.rs`). A character literal is `character(CODE)`; `digit-char-p`, which gives
//! a weight or `nil`, is a branch, so each side has one kind of value.

use super::{Lower, Val, R};
use crate::ipvl::{Expr, Operand};
use crate::syntax::Form;
use std::sync::Arc;

/// The class predicates, compiled to `char_test(NAME, c)`.
const TESTS: &[&str] = &[
    "UPPER-CASE-P",
    "LOWER-CASE-P",
    "BOTH-CASE-P",
    "ALPHA-CHAR-P",
    "ALPHANUMERICP",
    "GRAPHIC-CHAR-P",
    "STANDARD-CHAR-P",
];

/// The comparisons, compiled to `char_cmp(NAME, c…)` (one or more characters).
const COMPARISONS: &[&str] = &[
    "CHAR=",
    "CHAR/=",
    "CHAR<",
    "CHAR>",
    "CHAR<=",
    "CHAR>=",
    "CHAR-EQUAL",
    "CHAR-NOT-EQUAL",
    "CHAR-LESSP",
    "CHAR-GREATERP",
    "CHAR-NOT-GREATERP",
    "CHAR-NOT-LESSP",
];

fn text(s: &str) -> Operand {
    Operand::Str(Arc::from(s))
}

impl Lower<'_> {
    /// A character literal.
    pub(super) fn char_literal(&mut self, c: char) -> Val {
        Val::of(self.call_builtin("character", vec![Operand::Int(u32::from(c).into())]))
    }

    /// `None` if `name` is not one of the character functions.
    pub(super) fn char_builtin(&mut self, f: &Form, name: &str, args: &[Form]) -> Option<R<Val>> {
        let lower = name.to_lowercase();
        let r = match name {
            "CHARACTERP" => (|| {
                let [x] = self.n_args::<1>(f, args)?;
                let v = self.expr(&x)?;
                Ok(Val::bool(self.call_builtin("characterp", vec![v.op])))
            })(),
            "CHAR-CODE" | "CHAR-INT" | "CODE-CHAR" | "CHAR-UPCASE" | "CHAR-DOWNCASE" => (|| {
                let [x] = self.n_args::<1>(f, args)?;
                let v = self.expr(&x)?;
                Ok(Val::of(match name {
                    "CODE-CHAR" => self.call_builtin("code_char", vec![v.op]),
                    "CHAR-UPCASE" => self.call_builtin("char_case", vec![text("up"), v.op]),
                    "CHAR-DOWNCASE" => self.call_builtin("char_case", vec![text("down"), v.op]),
                    _ => self.call_builtin("char_code", vec![v.op]),
                }))
            })(),
            _ if TESTS.contains(&name) => (|| {
                let [x] = self.n_args::<1>(f, args)?;
                let v = self.expr(&x)?;
                Ok(Val::bool(self.call_builtin("char_test", vec![text(&lower), v.op])))
            })(),
            _ if COMPARISONS.contains(&name) => (|| {
                if args.is_empty() {
                    return self.err(f, format!("`{lower}` needs at least one argument"));
                }
                let vals = self.args(args)?;
                let mut ops = vec![text(&lower)];
                ops.extend(vals.into_iter().map(|v| v.op));
                Ok(Val::bool(self.call_builtin("char_cmp", ops)))
            })(),
            "CHAR" | "SCHAR" | "AREF" => (|| {
                let [s, i] = self.n_args::<2>(f, args)?;
                let vals = self.args(&[s, i])?;
                let (s, i) = (vals[0].op.clone(), vals[1].op.clone());
                Ok(Val::of(self.call_builtin("char_at", vec![text(&lower), s, i])))
            })(),
            // The weight where the character is a digit of the radix, else nil.
            "DIGIT-CHAR-P" => (|| {
                let vals = match args.len() {
                    1 | 2 => self.args(args)?,
                    n => return self.err(f, format!("`digit-char-p` takes 1 or 2 arguments, got {n}")),
                };
                let c = vals[0].op.clone();
                let radix = vals.get(1).map_or(Operand::Int(10.into()), |v| v.op.clone());
                let result = self.tmp();
                self.assign(result, Expr::Operand(Operand::Bool(false)));
                let done = self.label("enddigit");
                let is = self.call_builtin("char_test", vec![text("digit-char-p"), c.clone(), radix.clone()]);
                let no = self.call_builtin("null", vec![is]);
                self.if_goto(no, done);
                let w = self.call_builtin("digit_weight", vec![text("digit-char-p"), c, radix]);
                self.assign(result, Expr::Operand(w));
                self.place_label(done);
                Ok(Val::of(Operand::Var(result)))
            })(),
            _ => return None,
        };
        Some(r)
    }
}
