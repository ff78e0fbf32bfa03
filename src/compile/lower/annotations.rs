//! Verification annotations: `assert` (a property to prove) and `sym-int`/`sym-bool`/
//! `sym-real` (symbolic inputs).

use super::*;

impl Lower<'_> {
    pub(super) fn assert_form(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let Some(test) = args.first() else { return self.err(f, "`assert` needs a test form") };
        let message = match args.get(2).map(|m| m.kind()) {
            // The format string is the message; its arguments are not evaluated (Lisp
            // evaluates them only to print the message of a failed assertion).
            Some(FormKind::Str(s)) => Some(s),
            Some(_) => return self.err(&args[2], "the message of `assert` must be a string"),
            None => None,
        };
        if let Some(places) = args.get(1) {
            let empty =
                places.is_list() && places.items().is_empty() || places.as_symbol().is_some_and(|s| s.name == "NIL");
            if !empty {
                return self.err(places, "`assert` with places to correct is not in the verifiable subset; use `()`");
            }
        }
        let v = self.expr(test)?;
        let c = self.truth(v);
        // The assertion's location is the `(assert …)` form itself.
        let saved = self.span;
        self.span = self.rel(f);
        let text = test.text();
        let msg = message.unwrap_or_else(|| format!("assertion {} failed", squeeze(&text)));
        self.emit(InstrKind::Assert(c, Some(Arc::from(msg.as_str()))));
        self.span = saved;
        Ok(Val::nil())
    }

    /// `(sym-int NAME [LOW HIGH])`, `(sym-real NAME [LOW HIGH])`, `(sym-bool NAME)`. NAME is a
    /// quoted symbol, a keyword, a string, or a form computing a string; literal arguments of
    /// the wrong kind are compile errors.
    pub(super) fn sym_form(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        let lower = name.to_lowercase();
        let t = match name {
            "SYM-INT" => SymType::Int,
            "SYM-BOOL" => SymType::Bool,
            _ => SymType::Real,
        };
        let counts_ok = if t == SymType::Bool { args.len() == 1 } else { args.len() == 1 || args.len() == 3 };
        if !counts_ok {
            let n = args.len();
            let msg = if t == SymType::Bool {
                format!("`{lower}` takes one argument, a name, e.g. `({lower} 'b)`; got {n}")
            } else {
                format!("`{lower}` takes a name and optionally LOW and HIGH bounds, e.g. `({lower} 'x 0 3)`; got {n} argument{}", if n == 1 { "" } else { "s" })
            };
            return self.err(f, msg);
        }
        let n = &args[0];
        let bad_name =
            |me: &mut Self| me.err(n, format!("the name of `{lower}` must be a quoted symbol or a string, e.g. `'x`"));
        let display: Operand = match n.kind() {
            FormKind::Prefixed(SyntaxKind::QUOTE) => match n.items().first().and_then(|s| s.as_symbol()) {
                Some(s) => Operand::Str(Arc::from(s.name.to_lowercase().as_str())),
                None => return bad_name(self),
            },
            FormKind::Str(s) => Operand::Str(Arc::from(s.to_lowercase().as_str())),
            FormKind::Atom(Atom::Symbol(s)) if s.keyword => Operand::Str(Arc::from(s.name.to_lowercase().as_str())),
            FormKind::Atom(Atom::Symbol(s)) if s.name != "T" && s.name != "NIL" => self.expr(n)?.op,
            FormKind::List | FormKind::Prefixed(SyntaxKind::QUASIQUOTE) => {
                let v = self.expr(n)?;
                self.spill_var(v).op
            }
            _ => return bad_name(self),
        };
        let mut bounds = Vec::new();
        for b in &args[1..] {
            let literal_ok = match b.kind() {
                FormKind::Atom(Atom::Int(_)) => true,
                FormKind::Atom(Atom::Ratio(_) | Atom::Float(_)) => t == SymType::Real,
                FormKind::Atom(Atom::Symbol(s)) => !s.keyword && s.name != "T" && s.name != "NIL",
                FormKind::List => true,
                _ => false,
            };
            if !literal_ok {
                let what = if t == SymType::Int { "integers" } else { "numbers" };
                return self.err(b, format!("the bounds of `{lower}` must be {what}"));
            }
            let v = self.expr(b)?;
            bounds.push(self.spill_var(v).op);
        }
        let base = match &display {
            Operand::Str(s) => names::local(&s.to_uppercase()),
            _ => "sym".to_string(),
        };
        let s = self.fresh(&format!("{}{base}", if self.body.in_fn { "_s_" } else { "_S_" }));
        let v = self.name(&s);
        if self.body.in_fn {
            self.body.locals.push(v);
        }
        self.with_span(f, |me| me.emit(InstrKind::Sym(v, t, Some(display))));
        if let [lo, hi] = &bounds[..] {
            let c = self.binop(BinOp::Ge, Operand::Var(v), lo.clone());
            self.emit(InstrKind::Assume(c));
            let c = self.binop(BinOp::Le, Operand::Var(v), hi.clone());
            self.emit(InstrKind::Assume(c));
        }
        Ok(Val { op: Operand::Var(v), boolean: t == SymType::Bool })
    }
}

/// Collapses white space so a form's text fits in a one-line message.
pub(super) fn squeeze(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}
