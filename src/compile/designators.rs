//! CRAM designators `(a kind (key value)…)`: property values are parsed as
//! `cram-designators`' `parse-key-value-pairs` does when the macro expands (checked against
//! the real CRAM under SBCL), then built by the `designator` built-in.

use super::{head_name, Lower, Val, R};
use crate::ipvl::Operand;
use crate::syntax::{Atom, Form, FormKind, SyntaxKind};

impl Lower<'_> {
    /// `(a kind (key value)…)`: CRAM's property rules: the key becomes a keyword, the value is
    /// parsed as [`Self::desig_value`] says.
    pub(super) fn designator(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let Some((kind, props)) = args.split_first() else {
            return self.err(f, "a designator needs a kind, e.g. `(an action …)`");
        };
        let Some(k) = kind.as_symbol() else { return self.err(kind, "a designator kind must be a symbol") };
        let mut ops = vec![self.symbol_value(&k.name)];
        for p in props {
            let it = p.items();
            if !p.is_list() || it.len() != 2 {
                return self.err(p, "a designator property must be `(key value)`");
            }
            let Some(key) = it[0].as_symbol() else { return self.err(&it[0], "a property key must be a symbol") };
            ops.push(self.symbol_value(&format!(":{}", key.name)));
            let value = &it[1];
            let v = self.desig_value(value)?;
            ops.push(v);
        }
        Ok(Val::of(self.call_builtin("designator", ops)))
    }

    /// A designator property value, as `cram-designators`' `parse-key-value-pairs` makes it
    /// when the macro expands: a `?var` is evaluated (when the plan runs); a keyword, `t` and
    /// `nil` are themselves; any other symbol becomes a keyword; numbers, strings and
    /// characters are literal; a nested `(a …)`/`(an …)` is a designator; any other list is
    /// not evaluated but becomes the list of its parsed elements (`(type (list 1 2))` holds
    /// `(:list 1 2)`, `(pose (list ?x 1))` holds `(:list X 1)`), at any depth. The real macro
    /// replaces a symbol that is bound when it expands (a special variable) by its value at
    /// that time, which depends on when the code is compiled: that is rejected.
    fn desig_value(&mut self, v: &Form) -> R<Operand> {
        match v.kind() {
            FormKind::Atom(Atom::Symbol(s)) => {
                if s.keyword {
                    return Ok(self.symbol_value(&format!(":{}", s.name)));
                }
                match s.name.as_str() {
                    "T" => Ok(Operand::Bool(true)),
                    "NIL" => Ok(Operand::Bool(false)),
                    n if n.starts_with('?') => {
                        let x = self.expr(v)?;
                        Ok(self.spill_var(x).op)
                    }
                    n if self.g.specials.contains(n) => self.err(
                        v,
                        format!(
                            "the special variable `{}` in a designator is replaced by its value when the macro expands: not in the verifiable subset yet (bind it to a `?var`)",
                            n.to_lowercase()
                        ),
                    ),
                    n => Ok(self.symbol_value(&format!(":{n}"))),
                }
            }
            FormKind::List if !v.is_unclosed() => {
                let items = v.items();
                if items.is_empty() {
                    return Ok(Operand::Bool(false));
                }
                match head_name(v).as_deref() {
                    Some("A" | "AN") => {
                        let x = self.expr(v)?;
                        return Ok(self.spill(x).op);
                    }
                    Some(q @ ("ALL" | "THE" | "WHEN")) => {
                        return self.err(
                            v,
                            format!("`{}` in a designator is not in the verifiable subset yet", q.to_lowercase()),
                        )
                    }
                    _ => {}
                }
                let mut ops = Vec::new();
                for i in &items {
                    if i.kind() == FormKind::Atom(Atom::Dot) {
                        return self.err(i, "dotted lists are not in the verifiable subset yet");
                    }
                    ops.push(self.desig_value(i)?);
                }
                Ok(self.call_builtin("list", ops))
            }
            FormKind::Prefixed(SyntaxKind::QUOTE) => {
                // `'x` is the list `(quote x)`, parsed like any other.
                let Some(x) = v.items().into_iter().next() else { return self.err(v, "expected a form") };
                let q = self.symbol_value(":QUOTE");
                let x = self.desig_value(&x)?;
                Ok(self.call_builtin("list", vec![q, x]))
            }
            FormKind::Atom(_) | FormKind::Str(_) | FormKind::Char(_) => Ok(self.expr(v)?.op),
            _ => self.err(v, "this designator property value is not in the verifiable subset yet"),
        }
    }
}
