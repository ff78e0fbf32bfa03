//! Conditionals and non-local exits: `if`, `cond`, `case`, `and`/`or` (eagerly as one
//! Boolean term where no operand can fail), `block`/`return-from`.

use super::*;

/// What distinguishes `case`-like forms in their shared clause loop ([`Lower::clauses`]).
pub(super) struct ClauseShape {
    /// Hints for the end label and each clause's next label.
    pub(super) labels: (&'static str, &'static str),
    /// The error for a clause that is no list.
    pub(super) bad_clause: &'static str,
    /// Whether a `t`/`otherwise` head is the default clause (in `ecase` they are keys, in
    /// `etypecase` `t` is the type that every value has).
    pub(super) default_allowed: bool,
    /// Whether a `t` head is the default only in the last clause (`case`: elsewhere SBCL
    /// rejects it; `typecase`: `t` is the type `t` anywhere). `otherwise` must always be last.
    pub(super) t_only_last: bool,
    /// The `type-error` message (with `~a` for the key) when no clause applies, or none.
    pub(super) no_match: Option<String>,
}

const NEVER_MATCHES: &str =
    "this `case` key never matches: `case` compares with `eql`, and no value is `eql` to a literal string or list";

/// One key of a `case` clause.
enum CaseKey {
    Form(Form),
    /// The symbol a reader macro stands for (`'a` is the key list `(quote a)`).
    Symbol(&'static str),
}

/// The keys of a `case` clause head, as Lisp reads them: a list is a list of keys, `nil` (or
/// `()`) the empty list (the clause never applies), `'a` the two-key list `(quote a)` and `#'f`
/// `(function f)`; anything else is one key.
fn case_keys(head: &Form) -> Vec<CaseKey> {
    match head.kind() {
        FormKind::List => head.items().into_iter().map(CaseKey::Form).collect(),
        FormKind::Atom(Atom::Symbol(s)) if s.name == "NIL" && !s.keyword && s.package.is_none() => Vec::new(),
        FormKind::Prefixed(k @ (SyntaxKind::QUOTE | SyntaxKind::FUNCTION)) => {
            let name = if k == SyntaxKind::QUOTE { "QUOTE" } else { "FUNCTION" };
            std::iter::once(CaseKey::Symbol(name)).chain(head.items().into_iter().map(CaseKey::Form)).collect()
        }
        _ => vec![CaseKey::Form(head.clone())],
    }
}

impl Lower<'_> {
    pub(super) fn binop_unary_not(&mut self, c: Operand) -> Operand {
        let t = self.tmp();
        self.assign(t, Expr::Unary(UnOp::Not, c));
        Operand::Var(t)
    }

    pub(super) fn if_form(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        if args.len() < 2 || args.len() > 3 {
            return self.err(f, format!("`if` takes 2 or 3 arguments, got {}", args.len()));
        }
        let cv = self.expr(&args[0])?;
        let c = self.truth(cv);
        let result = self.tmp();
        let then = self.label("then");
        let end = self.label("endif");
        self.if_goto(c, then);
        let e = match args.get(2) {
            Some(e) => self.expr(e)?,
            None => Val::nil(),
        };
        self.assign(result, Expr::Operand(e.op.clone()));
        self.goto(end);
        self.place_label(then);
        let t = self.expr(&args[1])?;
        self.assign(result, Expr::Operand(t.op.clone()));
        self.place_label(end);
        Ok(Val { op: Operand::Var(result), boolean: t.boolean && e.boolean })
    }

    pub(super) fn cond(&mut self, _f: &Form, clauses: &[Form]) -> R<Val> {
        let result = self.tmp();
        self.assign(result, Expr::Operand(Operand::Bool(false)));
        let end = self.label("endcond");
        for cl in clauses {
            if !cl.is_list() || cl.items().is_empty() {
                return self.err(cl, "a `cond` clause must be a list `(test form…)`");
            }
            let items = cl.items();
            let tv = self.expr(&items[0])?;
            let tv = if items.len() == 1 { self.spill(tv) } else { tv };
            let c = self.truth(tv.clone());
            let next = self.label("nextclause");
            let nc = self.binop_unary_not(c);
            self.if_goto(nc, next);
            let v = if items.len() == 1 { tv } else { self.progn(&items[1..])? };
            self.assign(result, Expr::Operand(v.op));
            self.goto(end);
            self.place_label(next);
        }
        self.place_label(end);
        Ok(Val::of(Operand::Var(result)))
    }

    /// A pure Boolean combination of comparisons (see [`pure_bool`]) evaluated without
    /// branching, as one Boolean term: a path forks once on the whole condition instead of once
    /// per operand. The result equals the short-circuit one whenever no operand can signal an
    /// error; the only operands that could (ordering comparisons and arithmetic of a variable
    /// that is not a number) are checked first (types are concrete, so the check never forks),
    /// and if one is not a number the short-circuit code `lazy` runs instead.
    pub(super) fn eager_bool(&mut self, f: &Form, lazy: impl FnOnce(&mut Self) -> R<Val>) -> R<Val> {
        let mut guarded = Vec::new();
        numeric_vars(f, false, &mut guarded);
        guarded.sort_by_key(|g| g.range().start());
        // Each variable once (a variable read twice in a row has one value).
        let mut seen = FxHashSet::default();
        guarded.retain(|g| seen.insert(g.text().to_string()));
        if guarded.is_empty() {
            let op = self.eager_numbers(f)?;
            return Ok(Val::bool(op));
        }
        let mut ok: Option<Operand> = None;
        for g in &guarded {
            let v = self.expr(g)?;
            let c = self.call_builtin("numberp", vec![v.op]);
            ok = Some(match ok {
                None => c,
                Some(o) => self.binop(BinOp::And, o, c),
            });
        }
        let result = self.tmp();
        let fast = self.label("eager");
        let end = self.label("endeager");
        self.if_goto(ok.unwrap_or(Operand::Bool(true)), fast);
        let v = lazy(self)?;
        let t = self.truth(v);
        self.assign(result, Expr::Operand(t));
        self.goto(end);
        self.place_label(fast);
        let e = self.eager_numbers(f)?;
        self.assign(result, Expr::Operand(e));
        self.place_label(end);
        Ok(Val::bool(Operand::Var(result)))
    }

    /// [`Self::eager`] where every variable under a numeric operator has been checked to be a
    /// number (the other numeric operands are numerals or arithmetic of numbers, `pure_num`),
    /// so the comparisons' own `check_number`s would never fail and are left out.
    fn eager_numbers(&mut self, f: &Form) -> R<Operand> {
        let was = std::mem::replace(&mut self.numbers_known, true);
        let r = self.eager(f);
        self.numbers_known = was;
        r
    }

    pub(super) fn eager(&mut self, f: &Form) -> R<Operand> {
        if let Some(s) = f.as_symbol() {
            return Ok(Operand::Bool(s.name == "T"));
        }
        let items = f.items();
        match head_name(f).as_deref() {
            Some(h @ ("AND" | "OR")) => {
                let op = if h == "AND" { BinOp::And } else { BinOp::Or };
                let mut acc = Operand::Bool(h == "AND");
                for (i, a) in items[1..].iter().enumerate() {
                    let x = self.eager(a)?;
                    acc = if i == 0 { x } else { self.binop(op, acc, x) };
                }
                Ok(acc)
            }
            Some("NOT" | "NULL") => {
                let x = self.eager(&items[1])?;
                Ok(self.binop_unary_not(x))
            }
            _ => Ok(self.expr(f)?.op),
        }
    }

    pub(super) fn and_or(&mut self, name: &str, args: &[Form]) -> R<Val> {
        if args.is_empty() {
            return Ok(Val::of(Operand::Bool(name == "AND")));
        }
        let result = self.tmp();
        let end = self.label(if name == "AND" { "endand" } else { "endor" });
        let mut all_bool = true;
        for (i, a) in args.iter().enumerate() {
            let v = self.expr(a)?;
            all_bool &= v.boolean;
            self.assign(result, Expr::Operand(v.op.clone()));
            if i + 1 < args.len() {
                let c = self.truth(Val { op: Operand::Var(result), boolean: v.boolean });
                if name == "AND" {
                    let nc = self.binop_unary_not(c);
                    self.if_goto(nc, end);
                } else {
                    self.if_goto(c, end);
                }
            }
        }
        self.place_label(end);
        Ok(Val { op: Operand::Var(result), boolean: all_bool })
    }

    pub(super) fn case(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        let Some((key, clauses)) = args.split_first() else { return self.err(f, "`case` needs a key form") };
        let shape = ClauseShape {
            labels: ("endcase", "nextcase"),
            bad_clause: "a `case` clause must be a list `(keys form…)`",
            // In `ecase`, `(t …)` and `(otherwise …)` are the keys T and OTHERWISE (SBCL).
            default_allowed: name != "ECASE",
            t_only_last: true,
            no_match: (name == "ECASE").then(|| "ecase: no clause matches the key ~a".to_string()),
        };
        self.clauses(key, clauses, &shape, |this, k, keys, next| {
            let hit = this.label("casehit");
            for key in case_keys(keys) {
                let kv = match key {
                    CaseKey::Form(kf) => match kf.kind() {
                        // `eql` to a literal string or list is never true: the literal is an
                        // object of its own, which no key form can return.
                        FormKind::Str(_) | FormKind::List | FormKind::Vector | FormKind::Prefixed(_) => {
                            let r = this.rel(&kf);
                            this.diag(Severity::Warning, r, NEVER_MATCHES.to_string());
                            continue;
                        }
                        _ => this.quoted(&kf)?,
                    },
                    CaseKey::Symbol(name) => Val::of(this.symbol_value(name)),
                };
                // `==` is `eql` on numbers (a float key never matches a rational and the other
                // way round), and as cheap as `=`.
                let c = this.binop(BinOp::Eql, k.clone(), kv.op);
                this.if_goto(c, hit);
            }
            this.goto(next);
            this.place_label(hit);
            Ok(())
        })
    }

    /// The clause loop `case` and `typecase` share: the key is evaluated once; each clause's
    /// `test` jumps to its `next` label unless the clause applies; the first clause that applies
    /// gives the value (`nil` when none does, or a `type-error` when `shape.no_match` says so).
    /// A `t`/`otherwise` head, where allowed, is the default and ends the clauses.
    pub(super) fn clauses(
        &mut self,
        key: &Form,
        clauses: &[Form],
        shape: &ClauseShape,
        mut test: impl FnMut(&mut Self, &Operand, &Form, Name) -> R<()>,
    ) -> R<Val> {
        let k = self.expr(key)?;
        let k = self.spill(k);
        let result = self.tmp();
        self.assign(result, Expr::Operand(Operand::Bool(false)));
        let end = self.label(shape.labels.0);
        let mut has_default = false;
        for (i, cl) in clauses.iter().enumerate() {
            let items = cl.items();
            if !cl.is_list() || items.is_empty() {
                return self.err(cl, shape.bad_clause);
            }
            let head = &items[0];
            let next = self.label(shape.labels.1);
            let is_default = shape.default_allowed
                && head.as_symbol().is_some_and(|s| !s.keyword && (s.name == "OTHERWISE" || s.name == "T"));
            let last = i + 1 == clauses.len();
            if is_default && !last && (shape.t_only_last || head.as_symbol().is_some_and(|s| s.name == "OTHERWISE")) {
                return self.err(head, "a `t` or `otherwise` clause must be the last clause");
            }
            if is_default {
                has_default = true;
            } else {
                test(self, &k.op, head, next)?;
            }
            let v = self.progn(&items[1..])?;
            self.assign(result, Expr::Operand(v.op));
            self.goto(end);
            self.place_label(next);
            if is_default {
                break;
            }
        }
        if let (Some(msg), false) = (&shape.no_match, has_default) {
            let func = self.name("type_error");
            let t = self.tmp();
            self.assign(
                t,
                Expr::Call(Call { func, target: None, args: vec![Operand::Str(Arc::from(msg.as_str())), k.op] }),
            );
        }
        self.place_label(end);
        Ok(Val::of(Operand::Var(result)))
    }

    /// A block named `name` around `body`; `forms` are its body forms as written (a block
    /// around an `flet`/`labels` is also a catch for `return-from` in the local functions).
    pub(super) fn block(&mut self, name: &str, forms: &[Form], body: impl FnOnce(&mut Self) -> R<Val>) -> R<Val> {
        let result = self.tmp();
        self.assign(result, Expr::Operand(Operand::Bool(false)));
        let end = self.label("endblock");
        let tag = self.escape_tag(forms);
        let cleanup_depth = self.body.cleanups.len();
        self.body.blocks.push(Block { name: name.to_string(), end, result, cleanup_depth, tag: tag.clone() });
        let land = tag.as_ref().map(|_| self.push_block_handler());
        let v = body(self);
        if land.is_some() {
            self.body.handlers.pop();
        }
        self.body.blocks.pop();
        let v = v?;
        self.assign(result, Expr::Operand(v.op));
        if let (Some(land), Some(tag)) = (land, &tag) {
            self.goto(end);
            self.block_landing(land, tag, result);
        }
        self.place_label(end);
        Ok(Val::of(Operand::Var(result)))
    }

    /// The throw tag of a block whose body has local functions (which may `return-from` it
    /// from their own IPVL function), in programs compiled with throws; unique per block.
    pub(super) fn escape_tag(&mut self, forms: &[Form]) -> Option<Arc<str>> {
        let local = forms.iter().any(|f| crate::compile::mentions(f, "FLET") || crate::compile::mentions(f, "LABELS"));
        if !(self.g.throws && local) {
            return None;
        }
        self.counter += 1;
        Some(Arc::from(format!("%block {} {}", self.fn_name, self.counter).as_str()))
    }

    pub(super) fn return_from(&mut self, f: &Form, name: &str, value: Option<&Form>) -> R<Val> {
        let Some(bi) = self.body.blocks.iter().rposition(|b| b.name == name) else {
            // A block of an enclosing function body: leave this local function by a throw.
            if let Some((_, tag)) = self.outer_blocks.iter().rev().find(|(n, _)| n == name).cloned() {
                let v = match value {
                    Some(x) => self.expr(x)?,
                    None => Val::nil(),
                };
                let t = self.block_tag(&tag);
                self.throw_to(t, v.op);
                return Ok(Val::nil());
            }
            return self.err(f, format!("no enclosing block named `{}`", name.to_lowercase()));
        };
        let v = match value {
            Some(x) => self.expr(x)?,
            None => Val::nil(),
        };
        if bi < self.body.block_barrier {
            // The block is outside the CRAM thread running here (`lower/par.rs`).
            self.return_out_of_thread(name);
            return Ok(Val::nil());
        }
        let result = self.body.blocks[bi].result;
        self.assign(result, Expr::Operand(v.op));
        let top = self.body.cleanups.len();
        self.leave_to_block(bi, top);
        Ok(Val::nil())
    }

    /// Leaves for the end of block `bi` from cleanup depth `top`: undoes the bindings made
    /// inside the block, innermost first, without popping them (the code after this jump
    /// still needs them for the other paths). At an `unwind-protect` it records the exit with
    /// it and jumps to its cleanup block, which continues the exit after the cleanup forms.
    pub(super) fn leave_to_block(&mut self, bi: usize, top: usize) {
        let (end, depth) = {
            let b = &self.body.blocks[bi];
            (b.end, b.cleanup_depth)
        };
        for i in (depth..top.min(self.body.cleanups.len())).rev() {
            match self.body.cleanups[i].clone() {
                Cleanup::Forms { label, selector, slot } => {
                    let exits = &mut self.body.unwind_exits[slot];
                    let k = exits.iter().position(|&b| b == bi).unwrap_or_else(|| {
                        exits.push(bi);
                        exits.len() - 1
                    });
                    self.assign(selector, Expr::Operand(Operand::Int((k + 2).into())));
                    self.goto(label);
                    return;
                }
                c => self.emit_cleanup(&c),
            }
        }
        self.goto(end);
    }
}

/// A Boolean combination that can be evaluated without branching: `and`, `or`, `not`, `null`
/// over comparisons (`= /= < > <= >= eq eql equal`) of variables, literals and `+ - * 1+ 1-`
/// of those, and `t`/`nil`.
pub(super) fn pure_bool(f: &Form) -> bool {
    if let Some(s) = f.as_symbol() {
        return !s.keyword && (s.name == "T" || s.name == "NIL");
    }
    if !f.is_list() || f.is_unclosed() {
        return false;
    }
    let items = f.items();
    let args = &items[1..];
    match head_name(f).as_deref() {
        Some("AND" | "OR") => args.iter().all(pure_bool),
        Some("NOT" | "NULL") => args.len() == 1 && pure_bool(&args[0]),
        Some("=" | "/=" | "<" | ">" | "<=" | ">=") => !args.is_empty() && args.iter().all(pure_num),
        Some("EQ" | "EQL" | "EQUAL") => args.len() == 2 && args.iter().all(|a| pure_num(a) || pure_const(a)),
        _ => false,
    }
}

pub(super) fn pure_num(f: &Form) -> bool {
    match f.kind() {
        FormKind::Atom(Atom::Int(_) | Atom::Ratio(_) | Atom::Float(_)) => true,
        FormKind::Atom(Atom::Symbol(s)) => !s.keyword && s.name != "T" && s.name != "NIL",
        FormKind::List => {
            let items = f.items();
            matches!(head_name(f).as_deref(), Some("+" | "-" | "*" | "1+" | "1-"))
                && items.len() > 1
                && items[1..].iter().all(pure_num)
                && !f.is_unclosed()
        }
        _ => false,
    }
}

pub(super) fn pure_const(f: &Form) -> bool {
    match f.kind() {
        FormKind::Atom(Atom::Symbol(s)) => s.keyword || s.name == "T" || s.name == "NIL",
        FormKind::Str(_) => true,
        FormKind::Prefixed(SyntaxKind::QUOTE) => f.items().first().is_some_and(|q| q.as_symbol().is_some()),
        _ => false,
    }
}

/// The variables of a pure Boolean form that appear where a non-number would be an error:
/// operands of ordering comparisons and of arithmetic.
pub(super) fn numeric_vars(f: &Form, numeric: bool, out: &mut Vec<Form>) {
    if let Some(s) = f.as_symbol() {
        if numeric && !s.keyword && s.name != "T" && s.name != "NIL" {
            out.push(f.clone());
        }
        return;
    }
    if !f.is_list() {
        return;
    }
    let items = f.items();
    let child_numeric = match head_name(f).as_deref() {
        // `=` and `/=` check their operands are numbers too (see `Lower::numbers`).
        Some("<" | ">" | "<=" | ">=" | "+" | "-" | "*" | "1+" | "1-" | "=" | "/=") => true,
        _ => false,
    };
    for a in &items[1..] {
        numeric_vars(a, child_numeric, out);
    }
}
