//! `typep` and `typecase`/`etypecase`/`ctypecase`: a type specifier compiles to a Boolean
//! built from the `typep` built-in (one atomic type or an integer range per call) and `and`,
//! `or`, `not`. Types are checked on the value's run-time representation (see
//! `engine::builtins` `typep` for what each type means, in particular for exact reals).

use super::control::ClauseShape;
use super::{head_name, Lower, Val, R};
use crate::ipvl::{BinOp, Expr, Operand, UnOp};
use crate::syntax::{Atom, Form, FormKind, SyntaxKind};
use std::sync::Arc;

/// The atomic type specifiers the `typep` built-in knows.
pub const ATOMIC_TYPES: &[&str] = &[
    "T",
    "NIL",
    "INTEGER",
    "FIXNUM",
    "NUMBER",
    "REAL",
    "RATIONAL",
    "RATIO",
    "FLOAT",
    "SINGLE-FLOAT",
    "DOUBLE-FLOAT",
    "SHORT-FLOAT",
    "LONG-FLOAT",
    "STRING",
    "CHARACTER",
    "BASE-CHAR",
    "STANDARD-CHAR",
    "SYMBOL",
    "KEYWORD",
    "LIST",
    "CONS",
    "NULL",
    "BOOLEAN",
    "ATOM",
];

impl Lower<'_> {
    /// `(typep x 'type)`: the type must be a quoted (constant) specifier.
    pub(super) fn typep_form(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let [x, ty] = self.n_args::<2>(f, args)?;
        let spec = match ty.kind() {
            FormKind::Prefixed(SyntaxKind::QUOTE) => ty.items().into_iter().next(),
            _ => None,
        };
        let Some(spec) = spec else {
            return self.err(&ty, "`typep` of a computed type is not in the verifiable subset yet; quote the type");
        };
        let v = self.expr(&x)?;
        let v = self.spill_var(v);
        Ok(Val::bool(self.type_test(v.op, &spec)?))
    }

    /// A Boolean operand: whether the value in `x` is of type `spec`.
    pub(super) fn type_test(&mut self, x: Operand, spec: &Form) -> R<Operand> {
        if let Some(s) = spec.as_symbol() {
            if s.keyword || !ATOMIC_TYPES.contains(&s.name.as_str()) {
                return self
                    .err(spec, format!("the type `{}` is not in the verifiable subset yet", s.name.to_lowercase()));
            }
            return Ok(match s.name.as_str() {
                "T" => Operand::Bool(true),
                "NIL" => Operand::Bool(false),
                n => self.call_builtin("typep", vec![x, Operand::Str(Arc::from(n))]),
            });
        }
        if !spec.is_list() || spec.is_unclosed() || spec.items().is_empty() {
            return self.err(spec, "expected a type specifier");
        }
        let items = spec.items();
        let parts = &items[1..];
        match head_name(spec).as_deref() {
            Some(op @ ("OR" | "AND")) => {
                let bop = if op == "OR" { BinOp::Or } else { BinOp::And };
                let mut acc = Operand::Bool(op == "AND");
                for (i, p) in parts.iter().enumerate() {
                    let t = self.type_test(x.clone(), p)?;
                    acc = if i == 0 { t } else { self.binop(bop, acc, t) };
                }
                Ok(acc)
            }
            Some("NOT") if parts.len() == 1 => {
                let t = self.type_test(x, &parts[0])?;
                let n = self.tmp();
                self.assign(n, Expr::Unary(UnOp::Not, t));
                Ok(Operand::Var(n))
            }
            Some("INTEGER") if parts.len() <= 2 => {
                let mut bounds = Vec::new();
                for k in 0..2 {
                    bounds.push(match parts.get(k) {
                        None => Operand::Str(Arc::from("*")),
                        Some(b) => match b.kind() {
                            FormKind::Atom(Atom::Int(i)) => Operand::Int(i),
                            FormKind::Atom(Atom::Symbol(s)) if s.name == "*" => Operand::Str(Arc::from("*")),
                            _ => return self.err(b, "an integer type bound must be an integer or `*`"),
                        },
                    });
                }
                let mut args = vec![x, Operand::Str(Arc::from("INTEGER"))];
                args.extend(bounds);
                Ok(self.call_builtin("typep", args))
            }
            _ => self.err(spec, format!("the type `{}` is not in the verifiable subset yet", spec.text())),
        }
    }

    /// `(the ty form)` of a form whose values are all known, checked as SBCL does at its
    /// default safety (a `type-error`; ignoring it would verify plans that crash): each value
    /// against its type in `(values t1 t2 …)` (a missing required value is NIL, a missing
    /// optional one is not checked, more values than a `&optional` list without `&rest`
    /// allows is an error), or the primary one against a plain type.
    pub(super) fn the_values(&mut self, vals: Vec<Val>, ty: &Form) -> R<Vec<Val>> {
        let Some(types) = values_types(ty) else {
            let mut vals = vals;
            let first = if vals.is_empty() { Val::nil() } else { vals.remove(0) };
            let first = self.the_check(first, ty)?;
            vals.insert(0, first);
            return Ok(vals);
        };
        if types.bounded && vals.len() > types.positional() {
            // More values than `(values … &optional …)` allows: known here, so always an error.
            let msg = format!("~a values are more than the type {} allows", ty.text().to_uppercase());
            let count = Operand::Int((vals.len() as i64).into());
            self.call_builtin("type_error", vec![Operand::Str(Arc::from(msg.as_str())), count]);
        }
        let mut out = Vec::with_capacity(vals.len());
        let n = vals.len().max(types.req.len());
        let mut vals = vals.into_iter();
        for i in 0..n {
            let v = vals.next();
            let t = if i < types.req.len() {
                types.req.get(i)
            } else {
                types.opt.get(i - types.req.len()).or(types.rest.as_ref())
            };
            match (t, v) {
                // A missing required value is NIL; a missing optional one is not checked.
                (Some(t), None) if i < types.req.len() => {
                    self.the_check(Val::nil(), t)?;
                }
                (Some(t), Some(v)) => out.push(self.the_check(v, t)?),
                (_, v) => out.extend(v),
            }
        }
        Ok(out)
    }

    pub(super) fn the_check(&mut self, v: Val, ty: &Form) -> R<Val> {
        let spec = if let Some(vt) = values_types(ty) {
            match vt.req.first().or(vt.opt.first()).or(vt.rest.as_ref()) {
                Some(t) => t.clone(),
                None => return Ok(v),
            }
        } else {
            ty.clone()
        };
        let v = self.spill_var(v);
        let ok = self.type_test(v.op.clone(), &spec)?;
        let fine = self.label("theok");
        self.if_goto(ok, fine);
        let msg = format!("the value ~s is not of type {}", spec.text().to_uppercase());
        self.call_builtin("type_error", vec![Operand::Str(Arc::from(msg.as_str())), v.op.clone()]);
        self.place_label(fine);
        Ok(v)
    }

    /// `typecase`, `etypecase` and `ctypecase` (no match is a `type-error` for the last two; the
    /// correction `ctypecase` offers is not modelled).
    pub(super) fn typecase(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        let Some((key, clauses)) = args.split_first() else {
            return self.err(f, format!("`{}` needs a key form", name.to_lowercase()));
        };
        if name == "CTYPECASE" && !ctypecase_key_ok(key) {
            return self.err(
                key,
                "`ctypecase` takes its key as a place (SBCL evaluates every subform of any other form, \
                 even `(if t 1 (error …))`, or cannot compile it, `(case …)`, `(let …)`): only an atom, a \
                 variable or `(car l)`, `(first l)`, `(second l)`, `(third l)`, `(nth i l)` are in the verifiable subset",
            );
        }
        let shape = ClauseShape {
            labels: ("endtypecase", "nexttype"),
            bad_clause: "a `typecase` clause must be a list `(type form…)`",
            default_allowed: name == "TYPECASE",
            t_only_last: false,
            no_match: (name != "TYPECASE")
                .then(|| format!("{}: the value ~a is of none of the types", name.to_lowercase())),
        };
        self.clauses(key, clauses, &shape, |this, k, ty, next| {
            let c = this.type_test(k.clone(), ty)?;
            let nc = this.tmp();
            this.assign(nc, Expr::Unary(UnOp::Not, c));
            this.if_goto(Operand::Var(nc), next);
            Ok(())
        })
    }
}

/// Whether `ctypecase`'s key is a place SBCL reads as seecer evaluates it (hunt7 002): an atom
/// (SBCL defers the store until the correction, which is not modelled) or one of the accessor
/// places `setf` supports. For any other form SBCL's `get-setf-expansion` treats it as a call and
/// evaluates each subform first: wrong for macros and special forms, an error for `let`/`case`.
/// A quoted form is a call of `quote` to SBCL here: `(ctypecase 'x …)` evaluates `x`.
fn ctypecase_key_ok(key: &Form) -> bool {
    match key.kind() {
        FormKind::Atom(_) | FormKind::Str(_) | FormKind::Char(_) => true,
        FormKind::List => {
            let items = key.items();
            items.is_empty()
                || matches!(
                    (head_name(key).as_deref(), items.len()),
                    (Some("CAR" | "FIRST" | "SECOND" | "THIRD"), 2) | (Some("NTH"), 3)
                )
        }
        _ => false,
    }
}

/// A `(values …)` type: the types of the required values, of the `&optional` ones and of the
/// `&rest` (SBCL checks each value that has a type; a missing required value is NIL, a missing
/// optional one is not checked). After another lambda-list keyword nothing is checked.
pub(crate) struct ValuesType {
    pub req: Vec<Form>,
    pub opt: Vec<Form>,
    pub rest: Option<Form>,
    /// Written with `&optional` and without `&rest`: at most [`ValuesType::positional`] values
    /// (SBCL signals a type-error for more, hunt7 005); without `&optional` the list is loose.
    pub bounded: bool,
}

impl ValuesType {
    /// How many values have a type of their own (the required and optional ones).
    pub fn positional(&self) -> usize {
        self.req.len() + self.opt.len()
    }

    /// Whether checking it needs every value of the form, not only the primary one: several
    /// typed values, a `&rest` type, a bound on their number, or a first value that is
    /// optional (a missing one is not checked, so whether it is there matters).
    pub fn needs_all_values(&self) -> bool {
        self.positional() > 1 || self.rest.is_some() || self.bounded || (self.req.is_empty() && !self.opt.is_empty())
    }
}

/// The parts of a `(values …)` type, or `None` for a type that is not one.
pub(crate) fn values_types(ty: &Form) -> Option<ValuesType> {
    if head_name(ty).as_deref() != Some("VALUES") {
        return None;
    }
    let mut out = ValuesType { req: Vec::new(), opt: Vec::new(), rest: None, bounded: false };
    let mut mode = 0; // 0 required, 1 optional, 2 rest, 3 unchecked
    let (mut optional, mut open) = (false, false);
    for t in ty.items().iter().skip(1) {
        let name = t.as_symbol().map(|s| s.name.clone());
        match name.as_deref() {
            Some("&OPTIONAL") => {
                mode = 1;
                optional = true;
            }
            Some("&REST") => {
                mode = 2;
                open = true;
            }
            Some(k) if k.starts_with('&') => {
                mode = 3;
                open = true;
            }
            _ => match mode {
                0 => out.req.push(t.clone()),
                1 => out.opt.push(t.clone()),
                2 if out.rest.is_none() => out.rest = Some(t.clone()),
                _ => {}
            },
        }
    }
    out.bounded = optional && !open;
    Some(out)
}
