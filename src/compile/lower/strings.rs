//! The string functions of Common Lisp a plan plausibly uses, mapped onto the engine's string
//! built-ins (which work on symbolic strings too). `string/=`, `string<` and friends return
//! the mismatch index or `nil` as in Lisp, so they are a branch here: the engine forks where
//! the comparison is symbolic, and computes the index only on the side where it exists.

use super::{Lower, Val, R};
use crate::ipvl::{Expr, Operand};
use crate::syntax::{Form, FormKind, SyntaxKind};

impl Lower<'_> {
    /// `None` if `name` is not one of the string functions.
    pub(super) fn string_builtin(&mut self, f: &Form, name: &str, args: &[Form]) -> Option<R<Val>> {
        if let Some(k) = bounding_keyword(name, args) {
            return Some(self.err(
                k,
                format!("`{}` with `:start`/`:end` bounds is not in the verifiable subset yet", name.to_lowercase()),
            ));
        }
        let r = match name {
            "STRING=" | "STRING/=" | "STRING<" | "STRING>" | "STRING<=" | "STRING>=" => (|| {
                let [a, b] = self.n_args::<2>(f, args)?;
                let vals = self.args(&[a, b])?;
                let (a, b) = (vals[0].op.clone(), vals[1].op.clone());
                // The Boolean test, as `string_eq` / `string_lt` with swapped or negated sides.
                let (builtin, swap, negate) = match name {
                    "STRING=" => ("string_eq", false, false),
                    "STRING/=" => ("string_eq", false, true),
                    "STRING<" => ("string_lt", false, false),
                    "STRING>" => ("string_lt", true, false),
                    "STRING<=" => ("string_lt", true, true),
                    _ => ("string_lt", false, true),
                };
                let ops = if swap { vec![b.clone(), a.clone()] } else { vec![a.clone(), b.clone()] };
                let mut c = self.call_builtin(builtin, ops);
                if negate {
                    c = self.call_builtin("null", vec![c]);
                }
                if name == "STRING=" {
                    return Ok(Val::bool(c));
                }
                let result = self.tmp();
                self.assign(result, Expr::Operand(Operand::Bool(false)));
                let done = self.label("endstrcmp");
                let no = self.call_builtin("null", vec![c]);
                self.if_goto(no, done);
                let idx = self.call_builtin("string_mismatch", vec![a, b]);
                self.assign(result, Expr::Operand(idx));
                self.place_label(done);
                Ok(Val::of(Operand::Var(result)))
            })(),
            "STRING-UPCASE" | "STRING-DOWNCASE" | "STRING-CAPITALIZE" | "STRING" => (|| {
                let [a] = self.n_args::<1>(f, args)?;
                let v = self.expr(&a)?;
                let builtin = match name {
                    "STRING-UPCASE" => "string_upcase",
                    "STRING-DOWNCASE" => "string_downcase",
                    "STRING-CAPITALIZE" => "string_capitalize",
                    _ => "string",
                };
                Ok(Val::of(self.call_builtin(builtin, vec![v.op])))
            })(),
            "CONCATENATE" => (|| {
                let Some((ty, rest)) = args.split_first() else {
                    return self.err(f, "`concatenate` needs a result type");
                };
                let is_string = matches!(ty.kind(), FormKind::Prefixed(SyntaxKind::QUOTE))
                    && ty.items().first().and_then(|s| s.as_symbol()).is_some_and(|s| s.name == "STRING");
                if !is_string {
                    return self.err(ty, "only `(concatenate 'string …)` is in the verifiable subset");
                }
                let vals = self.args(rest)?;
                Ok(Val::of(self.call_builtin("concatenate_string", vals.into_iter().map(|v| v.op).collect())))
            })(),
            _ => return None,
        };
        Some(r)
    }
}

/// The first `:start…`/`:end…` keyword argument of a string function that takes them (SBCL's
/// lambda lists), so that a plan using them hears that bounds are not supported rather than
/// a wrong argument count (hunt6 002).
fn bounding_keyword<'a>(name: &str, args: &'a [Form]) -> Option<&'a Form> {
    let (fixed, keys): (usize, &[&str]) = match name {
        "STRING=" | "STRING/=" | "STRING<" | "STRING>" | "STRING<=" | "STRING>=" => {
            (2, &["START1", "END1", "START2", "END2"])
        }
        "STRING-UPCASE" | "STRING-DOWNCASE" | "STRING-CAPITALIZE" => (1, &["START", "END"]),
        _ => return None,
    };
    args.iter()
        .skip(fixed)
        .step_by(2)
        .find(|a| a.as_symbol().is_some_and(|s| s.keyword && keys.contains(&s.name.as_str())))
}
