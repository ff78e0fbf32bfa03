//! The table of the operators the compiler handles itself (special operators, macros, CPL
//! forms and the built-ins compiled to control flow): `list_form` looks a head up here
//! first, then in the built-in operators (`arith`, `lists`), then calls a user function.
//! The handlers of the small forms are here; the others live with their construct group.

use super::*;

/// Compiles a form `(NAME ARGS…)`: the form, its head name (upper-case) and its arguments.
pub(super) type Handler = fn(&mut Lower<'_>, &Form, &str, &[Form]) -> R<Val>;

/// Every head with a handler. Looked up by [`handler`]; a name appears once.
const SPECIAL_FORMS: &[(&str, Handler)] = &[
    // `(quote x)` itself reads as `'x` (`Form::kind`); what reaches here is malformed.
    ("QUOTE", |me, f, _, a| me.err(f, format!("`quote` takes 1 argument, got {}", a.len()))),
    ("PROGN", |me, _, _, a| me.progn(a)),
    ("SEQ", |me, _, _, a| me.progn(a)),
    ("TOP-LEVEL", |me, _, _, a| me.top_level(a)),
    ("WITH-TAGS", |me, _, _, a| me.progn(a)),
    ("PAR", |me, f, n, a| me.concurrent(f, n, a)),
    ("PURSUE", |me, f, n, a| me.concurrent(f, n, a)),
    ("TRY-ALL", |me, f, n, a| me.concurrent(f, n, a)),
    ("PROG1", |me, f, n, a| me.prog1(f, n, a)),
    ("IF", |me, f, _, a| me.if_form(f, a)),
    ("WHEN", |me, f, n, a| me.when_unless(f, n, a)),
    ("UNLESS", |me, f, n, a| me.when_unless(f, n, a)),
    ("COND", |me, f, _, a| me.cond(f, a)),
    ("AND", |me, f, n, a| me.and_or_form(f, n, a)),
    ("OR", |me, f, n, a| me.and_or_form(f, n, a)),
    ("NOT", |me, f, n, a| me.not_form(f, n, a)),
    ("NULL", |me, f, n, a| me.not_form(f, n, a)),
    ("ENDP", |me, f, n, a| me.not_form(f, n, a)),
    ("CASE", |me, f, n, a| me.case(f, n, a)),
    ("ECASE", |me, f, n, a| me.case(f, n, a)),
    ("PRINT", |me, f, n, a| me.print_form(f, n, a)),
    ("PRIN1", |me, f, n, a| me.print_form(f, n, a)),
    ("PRINC", |me, f, n, a| me.print_form(f, n, a)),
    ("TERPRI", |me, f, n, a| me.print_form(f, n, a)),
    ("VALUES", |me, _, _, a| me.values_form(a)),
    ("MULTIPLE-VALUE-BIND", |me, f, _, a| me.multiple_value_bind(f, a)),
    ("MULTIPLE-VALUE-LIST", |me, f, _, a| me.multiple_value_list(f, a)),
    ("NTH-VALUE", |me, f, _, a| me.nth_value(f, a)),
    ("CATCH", |me, f, _, a| me.catch_form(f, a)),
    ("THROW", |me, f, _, a| me.throw_form(f, a)),
    ("UNWIND-PROTECT", |me, f, _, a| me.unwind_protect(f, a)),
    ("TYPEP", |me, f, _, a| me.typep_form(f, a)),
    ("TYPECASE", |me, f, n, a| me.typecase(f, n, a)),
    ("ETYPECASE", |me, f, n, a| me.typecase(f, n, a)),
    ("CTYPECASE", |me, f, n, a| me.typecase(f, n, a)),
    ("LET", |me, f, _, _| me.let_form(f)),
    ("LET*", |me, f, _, _| me.let_form(f)),
    ("SETQ", |me, f, _, a| me.setq(f, a)),
    ("SETF", |me, f, _, a| me.setq(f, a)),
    ("INCF", |me, f, n, a| me.incf_decf(f, n, a)),
    ("DECF", |me, f, n, a| me.incf_decf(f, n, a)),
    ("PUSH", |me, f, n, a| me.push_form(f, n, a)),
    ("POP", |me, f, n, a| me.pop_form(f, n, a)),
    ("BLOCK", |me, f, n, a| me.block_form(f, n, a)),
    ("RETURN-FROM", |me, f, _, a| {
        let Some(bname) = a.first().and_then(|b| b.as_symbol()) else {
            return me.err(f, "`return-from` needs a block name");
        };
        me.return_from(f, &bname.name, a.get(1))
    }),
    ("RETURN", |me, f, _, a| me.return_from(f, "NIL", a.first())),
    ("LOOP", |me, f, _, a| me.loop_form(f, a)),
    ("DOTIMES", |me, f, _, a| me.dotimes(f, a)),
    ("DOLIST", |me, f, _, a| me.dolist(f, a)),
    ("FLET", |me, f, _, a| me.flet(f, false, a)),
    ("LABELS", |me, f, _, a| me.flet(f, true, a)),
    ("FUNCALL", |me, f, n, a| me.funcall(f, n, a)),
    ("FORMAT", |me, f, n, a| me.format_form(f, n, a)),
    ("ERROR", |me, f, n, a| me.error_form(f, n, a)),
    ("FAIL", |me, f, n, a| me.fail_form(f, n, a)),
    ("WITH-FAILURE-HANDLING", |me, f, n, a| me.with_failure_handling(f, n, a)),
    ("RETRY", |me, f, n, a| me.retry_form(f, n, a)),
    ("WITH-RETRY-COUNTERS", |me, f, n, a| me.with_retry_counters(f, n, a)),
    ("DO-RETRY", |me, f, n, a| me.do_retry(f, n, a)),
    ("GET-COUNTER", |me, f, n, a| me.counter_access(f, n, a)),
    ("RESET-COUNTER", |me, f, n, a| me.counter_access(f, n, a)),
    ("TRY-IN-ORDER", |me, f, n, a| me.try_in_order(f, n, a)),
    ("ASSERT", |me, f, _, a| me.assert_form(f, a)),
    ("ASSUME", |me, f, n, a| me.assume_form(f, n, a)),
    ("SYM-INT", |me, f, n, a| me.sym_form(f, n, a)),
    ("SYM-BOOL", |me, f, n, a| me.sym_form(f, n, a)),
    ("SYM-REAL", |me, f, n, a| me.sym_form(f, n, a)),
    ("A", |me, f, _, a| me.designator(f, a)),
    ("AN", |me, f, _, a| me.designator(f, a)),
    ("DESIG-PROP-VALUE", |me, f, _, a| {
        let [d, k] = me.n_args::<2>(f, a)?;
        let vals = me.args(&[d, k])?;
        Ok(Val::of(me.call_builtin("desig_prop", vals.into_iter().map(|v| v.op).collect())))
    }),
    ("THE", |me, f, _, a| {
        let [ty, x] = me.n_args::<2>(f, a)?;
        if super::types::values_types(&ty).is_some_and(|t| t.needs_all_values()) {
            // SBCL checks every value that has a type (hunt6 005), so all of them are needed.
            let vals = me.all_values("the", &x)?;
            let vals = me.the_values(vals, &ty)?;
            return Ok(vals.into_iter().next().unwrap_or_else(Val::nil));
        }
        let v = me.expr(&x)?;
        me.the_check(v, &ty)
    }),
    ("DECLARE", |me, f, _, _| {
        if crate::compile::declarations::misplaced_declare(f) {
            return me.err(
                f,
                "misplaced `declare`: declarations may only begin a body (of `defun`, `let`, `flet`, `dolist`, …); here Lisp would call an undefined function DECLARE",
            );
        }
        Ok(Val::nil())
    }),
    ("LAMBDA", |me, f, _, _| me.err(f, "lambda expressions are not in the verifiable subset yet")),
    // `(function f)` reads as `#'f`; `(function (lambda …))` and malformed ones reach here.
    ("FUNCTION", |me, f, _, a| match a {
        [x] if x.kind() == FormKind::List => me.err(f, "lambda expressions are not in the verifiable subset yet"),
        _ => me.err(f, format!("`function` takes 1 argument, got {}", a.len())),
    }),
];

/// The handler of head `name`, if the compiler handles it itself.
pub(super) fn handler(name: &str) -> Option<Handler> {
    SPECIAL_FORMS.iter().find(|(n, _)| *n == name).map(|(_, h)| *h)
}

impl Lower<'_> {
    fn prog1(&mut self, f: &Form, _: &str, args: &[Form]) -> R<Val> {
        let Some((first, rest)) = args.split_first() else { return self.err(f, "`prog1` needs a form") };
        let v = self.expr(first)?;
        let v = self.spill(v);
        self.progn(rest)?;
        Ok(v)
    }

    fn when_unless(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        let Some((c, body)) = args.split_first() else { return self.err(f, "expected a condition") };
        let cv = self.expr(c)?;
        let c = self.truth(cv);
        let result = self.tmp();
        self.assign(result, Expr::Operand(Operand::Bool(false)));
        let skip = self.label("skip");
        if name == "WHEN" {
            let nc = self.binop_unary_not(c);
            self.if_goto(nc, skip);
        } else {
            self.if_goto(c, skip);
        }
        let v = self.progn(body)?;
        self.assign(result, Expr::Operand(v.op));
        self.place_label(skip);
        Ok(Val::of(Operand::Var(result)))
    }

    fn and_or_form(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        if pure_bool(f) {
            self.eager_bool(f, |me| me.and_or(name, args))
        } else {
            self.and_or(name, args)
        }
    }

    fn not_form(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        let [x] = self.n_args::<1>(f, args)?;
        let mut v = self.expr(&x)?;
        if name == "ENDP" {
            // `endp` takes a list: `(endp 5)` is a type error (`null` of anything is fine).
            v = Val::of(self.call_builtin("check_list", vec![v.op, Operand::Str(Arc::from("endp"))]));
        }
        if v.boolean {
            let t = self.tmp();
            self.assign(t, Expr::Unary(UnOp::Not, v.op));
            Ok(Val::bool(Operand::Var(t)))
        } else {
            Ok(Val::bool(self.call_builtin("null", vec![v.op])))
        }
    }

    /// Output is not modelled (as `format` to a stream): the value is the object.
    fn print_form(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        let n_obj = usize::from(name != "TERPRI");
        let stream_ok = args.get(n_obj).is_none_or(|s| s.as_symbol().is_some_and(|s| s.name == "T" || s.name == "NIL"));
        if args.len() > n_obj + 1 || args.len() < n_obj || !stream_ok {
            return self.err(
                f,
                format!(
                    "`{}` takes {}an optional stream `t` or `nil`",
                    name.to_lowercase(),
                    if n_obj == 1 { "an object and " } else { "" }
                ),
            );
        }
        let v = self.args(&args[..n_obj])?;
        Ok(v.into_iter().next().unwrap_or_else(Val::nil))
    }

    /// `incf`/`decf`/`push`/`pop` evaluate the place's subforms once, first (after `push`'s
    /// item); `incf`/`decf` then evaluate the delta and only then read the place, as SBCL's
    /// expansion `(setq x (+ delta x))` does; then the write.
    fn incf_decf(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        let Some(place) = args.first() else { return self.err(f, "expected a place") };
        if args.len() > 2 {
            return self.err(f, format!("`{}` takes a place and an optional delta", name.to_lowercase()));
        }
        let p = self.place(place)?;
        let delta = match args.get(1) {
            Some(d) => {
                let d = self.expr(d)?;
                self.spill_var(d).op
            }
            None => Operand::Int(1.into()),
        };
        let cur = self.read_place(&p)?;
        let op = if name == "INCF" { BinOp::Add } else { BinOp::Sub };
        let new = self.binop(op, cur.op, delta);
        self.write_place(&p, new.clone())?;
        Ok(Val::of(new))
    }

    fn push_form(&mut self, f: &Form, _: &str, args: &[Form]) -> R<Val> {
        let [x, place] = self.n_args::<2>(f, args)?;
        let v = self.expr(&x)?;
        let v = self.spill_var(v);
        let p = self.place(&place)?;
        let cur = self.read_place(&p)?;
        let new = self.call_builtin("cons", vec![v.op, cur.op]);
        self.write_place(&p, new.clone())?;
        Ok(Val::of(new))
    }

    fn pop_form(&mut self, f: &Form, _: &str, args: &[Form]) -> R<Val> {
        let [place] = self.n_args::<1>(f, args)?;
        let p = self.place(&place)?;
        let cur = self.read_place(&p)?;
        let head = self.call_builtin("car", vec![cur.op.clone()]);
        let rest = self.call_builtin("cdr", vec![cur.op]);
        self.write_place(&p, rest)?;
        Ok(Val::of(head))
    }

    fn block_form(&mut self, f: &Form, _: &str, args: &[Form]) -> R<Val> {
        let Some((bname, body)) = args.split_first() else { return self.err(f, "`block` needs a name") };
        let Some(b) = bname.as_symbol() else { return self.err(bname, "a block name must be a symbol") };
        self.block(&b.name, body, |me| me.progn(body))
    }

    fn funcall(&mut self, f: &Form, _: &str, args: &[Form]) -> R<Val> {
        let Some((fun, rest)) = args.split_first() else { return self.err(f, "`funcall` needs a function") };
        let (target, global) = match fun.kind() {
            FormKind::Prefixed(k @ (SyntaxKind::FUNCTION | SyntaxKind::QUOTE)) => {
                (fun.items().into_iter().next().and_then(|s| s.as_symbol()), k == SyntaxKind::QUOTE)
            }
            _ => (None, false),
        };
        let Some(target) = target.filter(|s| !s.keyword) else {
            return self.err(fun, "`funcall` of a computed function is not in the verifiable subset yet; use `#'name`");
        };
        // `#'f` sees local functions; `'f` names the global function (its symbol-function).
        let name = target.name;
        if !global {
            if let Some(i) = self.local_fns.iter().rposition(|l| l.lisp == name) {
                return self.local_call(f, i, rest);
            }
        }
        if let Some(v) = self.wrong_builtin_arity(f, &name, rest) {
            return v;
        }
        // A built-in operator compiled inline (`#'+`, `#'max`, …).
        if special::handler(&name).is_none() && forms::class(&name).is_none() {
            if let Some(v) = self.arith(f, &name, rest) {
                return v;
            }
        }
        self.call_global(f, &name, rest)
    }

    fn format_form(&mut self, f: &Form, _: &str, args: &[Form]) -> R<Val> {
        let Some((dest, rest)) = args.split_first() else { return self.err(f, "`format` needs a destination") };
        let d = self.expr(dest)?;
        let d = self.spill(d);
        let vals = self.args(rest)?;
        // The control string is checked (and the string made) whatever the destination:
        // output is not modelled, but a malformed control or missing argument is an error.
        let s = self.call_builtin("format", vals.into_iter().map(|v| v.op).collect());
        match d.op {
            Operand::Bool(false) => Ok(Val::of(s)),
            Operand::Var(_) => {
                // A destination known only at run time: the string for nil, else nil.
                let Operand::Var(r) = s else { return Ok(Val::of(s)) };
                let to_string = self.truth(d);
                let done = self.label("formatnil");
                let n = self.binop_unary_not(to_string);
                self.if_goto(n, done);
                self.assign(r, Expr::Operand(Operand::Bool(false)));
                self.place_label(done);
                Ok(Val::of(Operand::Var(r)))
            }
            _ => Ok(Val::nil()),
        }
    }

    fn error_form(&mut self, _: &Form, _: &str, args: &[Form]) -> R<Val> {
        // `(error 'condition-type :initarg v …)` signals a condition object, whose message
        // seecer cannot build (it would print the type's name): outside the subset.
        if let Some(first) = args.first() {
            let quoted = match first.kind() {
                FormKind::Prefixed(SyntaxKind::QUOTE) => first.items().first().cloned(),
                _ if crate::syntax::ast::head_name(first).as_deref() == Some("QUOTE") => first.items().get(1).cloned(),
                _ => None,
            };
            let quoted_symbol = quoted.is_some_and(|s| s.as_symbol().is_some());
            if quoted_symbol {
                return self.err(first, "`error` with a condition type is not in the verifiable subset yet");
            }
        }
        let vals = self.args(args)?;
        if self.g.handles && !vals.is_empty() {
            self.error_with_handlers(vals);
            return Ok(Val::nil());
        }
        let t = self.tmp();
        let func = self.name("error");
        self.assign(t, Expr::Call(Call { func, target: None, args: vals.into_iter().map(|v| v.op).collect() }));
        Ok(Val::nil())
    }

    fn assume_form(&mut self, f: &Form, _: &str, args: &[Form]) -> R<Val> {
        let [c] = self.n_args::<1>(f, args)?;
        let cv = self.expr(&c)?;
        let c = self.truth(cv);
        self.emit(InstrKind::Assume(c));
        Ok(Val::nil())
    }
}
