//! Calls of user functions and of `flet`/`labels` local functions (lifted to IPVL
//! functions that take the captured variables as extra arguments).

use super::*;

impl Lower<'_> {
    pub(super) fn flet(&mut self, f: &Form, labels: bool, args: &[Form]) -> R<Val> {
        let Some((defs, body)) = args.split_first() else { return self.err(f, "expected function definitions") };
        let defs = defs.items();
        let fn_depth = self.local_fns.len();
        let mut compiled = Vec::new();
        let mut pending = Vec::new();
        let mut fns = Vec::new();
        for d in &defs {
            let it = d.items();
            let (Some(name), Some(params)) = (it.first().and_then(|n| n.as_symbol()), it.get(1)) else {
                return self.err(d, "expected `(name (params…) body…)`");
            };
            let ll = match lambda_list(params) {
                Ok(ll) => ll,
                Err((at, m)) => return self.err(&at, m),
            };
            if let Err((at, m)) = self.constant_parameters(&ll) {
                return self.err(&at, m);
            }
            self.counter += 1;
            let ipvl = names::lifted(&self.fn_name, &name.name, self.counter);
            let sig = ll.signature(ipvl.clone());
            // The bindings visible here, which it may capture (by value; `lower/captures.rs`).
            let id = self.new_lifted(&ipvl);
            fns.push(LocalFn { lisp: name.name.clone(), sig, id });
            pending.push((ll, it[2..].to_vec(), d.clone()));
        }
        let register = |me: &mut Self, fns: &[LocalFn]| me.local_fns.extend(fns.iter().cloned());
        if labels {
            register(self, &fns);
        }
        // The local functions see the blocks around the `flet` (as throw targets).
        let outer = self.outer_blocks.len();
        let visible: Vec<(String, Arc<str>)> =
            self.body.blocks.iter().filter_map(|b| b.tag.clone().map(|t| (b.name.clone(), t))).collect();
        self.outer_blocks.extend(visible);
        for ((ll, fbody, d), l) in pending.iter().zip(&fns) {
            let (start, end) = self.rel(d);
            let loc = FormSpan { start, end };
            let func = self.function_body(&l.sig.ipvl, ll, Some(l.id), fbody, &l.lisp, loc);
            match func {
                Ok(func) => compiled.push(func),
                Err(()) => {
                    self.outer_blocks.truncate(outer);
                    return Err(());
                }
            }
        }
        self.outer_blocks.truncate(outer);
        if !labels {
            register(self, &fns);
        }
        self.functions.extend(compiled);
        let v = self.progn(body);
        self.local_fns.truncate(fn_depth);
        v
    }

    pub(super) fn local_call(&mut self, f: &Form, i: usize, args: &[Form]) -> R<Val> {
        let sig = self.local_fns[i].sig.clone();
        let id = self.local_fns[i].id;
        let lisp = self.local_fns[i].lisp.clone();
        // The captured arguments come after these (`resolve_captures`), so a mismatch stays one.
        let ops = match self.call_args(f, &sig, args)? {
            CallArgs::Ok(ops) => ops,
            CallArgs::Mismatch(ops) => mismatched(ops, sig.ipvl_arity()),
        };
        Ok(self.call_lifted(&sig.ipvl, &lisp, id, ops))
    }

    /// A call of a user function `ipvl` (the plan's `lisp`), its value in a temporary.
    pub(super) fn call_user(&mut self, ipvl: &str, lisp: &str, ops: Vec<Operand>) -> Val {
        let t = self.tmp();
        let func = self.name(ipvl);
        self.source(func, lisp);
        self.assign(t, Expr::Call(Call { func, target: None, args: ops }));
        self.after_call();
        Val::of(Operand::Var(t))
    }

    pub(super) fn call_named(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        if let Some(i) = self.local_fns.iter().rposition(|l| l.lisp == name) {
            return self.local_call(f, i, args);
        }
        self.call_global(f, name, args)
    }

    /// A call of the global function `name`: a built-in or a user function, never an
    /// `flet`/`labels` one (`(funcall 'f)` calls the global `f`, as `symbol-function` does).
    pub(super) fn call_global(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        if let Some(v) = self.wrong_builtin_arity(f, name, args) {
            return v;
        }
        if let Some(v) = self.list_builtin(f, name, args) {
            return v;
        }
        if let Some(v) = self.string_builtin(f, name, args) {
            return v;
        }
        if let Some(v) = self.char_builtin(f, name, args) {
            return v;
        }
        match self.g.functions.get(name).cloned() {
            Some(sig) => {
                let ops = match self.call_args(f, &sig, args)? {
                    CallArgs::Ok(ops) => ops,
                    CallArgs::Mismatch(ops) => mismatched(ops, sig.ipvl_arity()),
                };
                Ok(self.call_user(&sig.ipvl, name, ops))
            }
            None => {
                // A Common Lisp operator the compiler did not handle: outside the subset.
                if let Some(m) = subset::not_in_subset(name) {
                    return self.err(f, m);
                }
                let r = self.rel(f);
                self.diag(Severity::Warning, r, format!("undefined function `{}`", name.to_lowercase()));
                let vals = self.args(args)?;
                Ok(self.call_user(&names::function(name), name, vals.into_iter().map(|v| v.op).collect()))
            }
        }
    }
}

/// The arguments of a call that cannot match its callee's lambda list, made sure not to match
/// its IPVL arity either, so that the call is an `arity` violation when it runs.
pub(super) fn mismatched(mut ops: Vec<Operand>, ipvl_arity: usize) -> Vec<Operand> {
    if ops.len() == ipvl_arity {
        ops.push(Operand::Bool(false));
    }
    ops
}
