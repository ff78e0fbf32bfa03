//! Lambda lists: parsing (`&optional`, `&rest`, `&key` with `((:kw var) default sp)`,
//! `&allow-other-keys`, `&aux`), the IPVL argument layout of a call, and the binding of the
//! parameters in the callee (sequential, as in Lisp: a default sees the parameters before it,
//! and a special parameter is bound dynamically for the call).

use super::{Binding, Cleanup, Lower, Signature, R};
use crate::compile::Severity;
use crate::ipvl::{Expr, Name, Operand};
use crate::syntax::{Atom, Form, FormKind};

#[derive(Default)]
/// The lambda list of a `defun`: the parts a caller needs ([`Signature`]) plus the parameter
/// forms the callee needs.
pub struct LambdaList {
    pub required: Vec<Form>,
    /// (variable, default, supplied-p variable)
    pub optional: Vec<(Form, Option<Form>, Option<Form>)>,
    pub rest: Option<Form>,
    /// `&key` appears (even with no parameters after it: the function then takes keyword
    /// arguments, though none is known).
    pub key: bool,
    /// (keyword name, variable, default, supplied-p)
    pub keys: Vec<(String, Form, Option<Form>, Option<Form>)>,
    pub allow_other_keys: bool,
    /// (variable, initial value): `let*` bindings around the body.
    pub aux: Vec<(Form, Option<Form>)>,
}

impl LambdaList {
    pub fn signature(&self, ipvl: String) -> Signature {
        Signature {
            ipvl,
            required: self.required.len(),
            optional: self.optional.len(),
            keys: self.keys.iter().map(|k| k.0.clone()).collect(),
            rest: self.rest.is_some(),
            key: self.key,
            allow_other_keys: self.allow_other_keys,
        }
    }
}

/// The sections of a lambda list, in the order Lisp requires them.
#[derive(Clone, Copy, PartialEq, PartialOrd)]
enum Section {
    Required,
    Optional,
    Rest,
    Key,
    AllowOtherKeys,
    Aux,
}

pub fn lambda_list(list: &Form) -> Result<LambdaList, (Form, String)> {
    let mut ll = LambdaList {
        required: vec![],
        optional: vec![],
        rest: None,
        key: false,
        keys: vec![],
        allow_other_keys: false,
        aux: vec![],
    };
    if !list.is_list() {
        if list.as_symbol().is_some_and(|s| s.name == "NIL") {
            return Ok(ll);
        }
        return Err((list.clone(), "expected a parameter list".into()));
    }
    let mut section = Section::Required;
    let mut rest_kw: Option<Form> = None;
    let mut seen: Vec<String> = Vec::new();
    for p in list.items() {
        if let Some(s) = p.as_symbol().filter(|s| s.name.starts_with('&')) {
            let next = match s.name.as_str() {
                "&OPTIONAL" => Section::Optional,
                "&REST" => Section::Rest,
                "&BODY" => {
                    return Err((p.clone(), "`&body` is only allowed in macro lambda lists; use `&rest`".into()))
                }
                "&KEY" => Section::Key,
                "&ALLOW-OTHER-KEYS" => Section::AllowOtherKeys,
                "&AUX" => Section::Aux,
                n => return Err((p.clone(), format!("`{}` is not in the verifiable subset yet", n.to_lowercase()))),
            };
            if next == Section::Rest && section == Section::Rest {
                return Err((p.clone(), "only one `&rest` parameter is allowed".into()));
            }
            if next <= section {
                return Err((p.clone(), format!("`{}` is out of place in this lambda list", s.name.to_lowercase())));
            }
            if next == Section::AllowOtherKeys && section != Section::Key {
                return Err((p.clone(), "`&allow-other-keys` must follow `&key`".into()));
            }
            if section == Section::Rest && ll.rest.is_none() {
                return Err((rest_kw.unwrap_or(p.clone()), "`&rest` needs a variable".into()));
            }
            match next {
                Section::Rest => rest_kw = Some(p.clone()),
                Section::Key => ll.key = true,
                Section::AllowOtherKeys => ll.allow_other_keys = true,
                _ => {}
            }
            section = next;
            continue;
        }
        let (var, default, supplied) = if p.is_list() {
            let it = p.items();
            if it.len() > 3 || (section == Section::Aux && it.len() > 2) {
                return Err((p.clone(), "a parameter is `(name [default [supplied-p]])`".into()));
            }
            (it.first().cloned(), it.get(1).cloned(), it.get(2).cloned())
        } else {
            (Some(p.clone()), None, None)
        };
        // `&key ((:kw var) …)`: the keyword is given explicitly.
        let (keyword, var) = match var {
            Some(v) if section == Section::Key && v.is_list() => {
                let it = v.items();
                match (it.first().and_then(|k| k.as_symbol()), it.get(1), it.len()) {
                    (Some(k), Some(var), 2) => (Some(k.name), Some(var.clone())),
                    _ => return Err((v.clone(), "expected `(:keyword variable)`".into())),
                }
            }
            v => (None, v),
        };
        let Some(var) = var.filter(is_variable) else {
            return Err((p.clone(), "expected a parameter name".into()));
        };
        for v in std::iter::once(&var).chain(supplied.iter()) {
            if !is_variable(v) {
                return Err((v.clone(), "expected a variable name".into()));
            }
            let name = v.as_symbol().map(|s| s.name).unwrap_or_default();
            if seen.contains(&name) {
                return Err((v.clone(), format!("the parameter `{}` appears twice", name.to_lowercase())));
            }
            seen.push(name);
        }
        match section {
            Section::Required => {
                if p.is_list() {
                    return Err((p.clone(), "a required parameter must be a symbol".into()));
                }
                ll.required.push(var)
            }
            Section::Optional => ll.optional.push((var, default, supplied)),
            Section::Rest => {
                if ll.rest.is_some() || p.is_list() {
                    return Err((p.clone(), "`&rest` takes exactly one variable".into()));
                }
                ll.rest = Some(var)
            }
            Section::Key => {
                let key = keyword.unwrap_or_else(|| var.as_symbol().map(|s| s.name).unwrap_or_default());
                ll.keys.push((key, var, default, supplied))
            }
            Section::AllowOtherKeys => {
                return Err((p.clone(), "no parameters may follow `&allow-other-keys` except after `&aux`".into()))
            }
            Section::Aux => ll.aux.push((var, default)),
        }
    }
    if section == Section::Rest && ll.rest.is_none() {
        return Err((rest_kw.unwrap_or(list.clone()), "`&rest` needs a variable".into()));
    }
    Ok(ll)
}

impl LambdaList {
    /// Every variable the lambda list binds, supplied-p variables included.
    pub fn variables(&self) -> impl Iterator<Item = &Form> {
        let opt = self.optional.iter().flat_map(|(v, _, sp)| std::iter::once(v).chain(sp));
        let keys = self.keys.iter().flat_map(|(_, v, _, sp)| std::iter::once(v).chain(sp));
        self.required.iter().chain(opt).chain(&self.rest).chain(keys).chain(self.aux.iter().map(|(v, _)| v))
    }
}

impl Lower<'_> {
    /// A parameter that names a `defconstant` is an error, as in SBCL (`lambda_list` itself
    /// rejects `nil`, `t` and keywords; it does not know the program's constants).
    pub(super) fn constant_parameters(&self, ll: &LambdaList) -> Result<(), (Form, String)> {
        for v in ll.variables() {
            let Some(s) = v.as_symbol() else { continue };
            if let Some(m) = self.constant_binding(&s) {
                return Err((v.clone(), m));
            }
            crate::compile::packages::plan_symbol(&s).map_err(|m| (v.clone(), m))?;
        }
        Ok(())
    }
}

/// A symbol that can name a variable (not a keyword, `t` or `nil`).
fn is_variable(v: &Form) -> bool {
    v.as_symbol().is_some_and(|s| !s.keyword && s.name != "T" && s.name != "NIL")
}

/// The arguments of a call, checked against the callee's lambda list.
pub(super) enum CallArgs {
    /// The IPVL arguments, in the callee's layout.
    Ok(Vec<Operand>),
    /// The call cannot match the lambda list (a warning says why); these are the arguments as
    /// given, so the call fails at run time with an `arity` violation, as in Lisp.
    Mismatch(Vec<Operand>),
}

impl Lower<'_> {
    /// Arguments for a call of a function with signature `sig`, as IPVL parameters.
    pub(super) fn call_args(&mut self, f: &Form, sig: &Signature, args: &[Form]) -> R<CallArgs> {
        let positional = sig.required + sig.optional;
        let vals = self.args(args)?;
        let given = || vals.iter().map(|v| v.op.clone()).collect::<Vec<_>>();
        let fixed = !sig.rest && !sig.key;
        if args.len() < sig.required || (fixed && args.len() > positional) {
            let r = self.rel(f);
            self.diag(
                Severity::Warning,
                r,
                format!("this call passes {} arguments; the function takes {}", args.len(), describe_arity(sig)),
            );
            return Ok(CallArgs::Mismatch(given()));
        }
        let mut ops: Vec<Operand> = Vec::new();
        for v in &vals[..sig.required] {
            ops.push(v.op.clone());
        }
        for k in 0..sig.optional {
            match vals.get(sig.required + k) {
                Some(v) => ops.extend([v.op.clone(), Operand::Bool(true)]),
                None => ops.extend([Operand::Bool(false), Operand::Bool(false)]),
            }
        }
        let n_pos = positional.min(args.len());
        let extra = &args[n_pos..];
        let extra_vals = &vals[n_pos..];
        if sig.key {
            match self.key_args(sig, extra, extra_vals)? {
                Some(keyed) => ops.extend(keyed),
                None => return Ok(CallArgs::Mismatch(given())),
            }
        }
        if sig.rest {
            // The rest list holds every argument after the optional ones, keyword pairs too.
            let rest: Vec<Operand> = extra_vals.iter().map(|v| v.op.clone()).collect();
            let l = if rest.is_empty() { Operand::Bool(false) } else { self.call_builtin("list", rest) };
            ops.push(l);
        }
        Ok(CallArgs::Ok(ops))
    }

    /// The (value, supplied) pairs of `sig`'s keys from the keyword arguments `extra`; `None`
    /// (after a warning) if they cannot match, which Lisp signals when the call runs.
    fn key_args(&mut self, sig: &Signature, extra: &[Form], vals: &[super::Val]) -> R<Option<Vec<Operand>>> {
        let mismatch = |me: &mut Self, at: &Form, msg: String| {
            let r = me.rel(at);
            me.diag(Severity::Warning, r, msg);
            Ok(None)
        };
        if !extra.len().is_multiple_of(2) {
            return mismatch(self, &extra[extra.len() - 1], "keyword arguments must come in pairs".into());
        }
        let mut given: Vec<(String, Operand)> = Vec::new();
        let mut allow: Option<bool> = None;
        let mut unknown: Option<(Form, String)> = None;
        for (kv, pair) in vals.chunks(2).zip(extra.chunks(2)) {
            let key = match pair[0].kind() {
                FormKind::Atom(Atom::Symbol(s)) if s.keyword => s.name,
                FormKind::Atom(Atom::Symbol(_)) | FormKind::List | FormKind::Prefixed(_) => {
                    return self.err(&pair[0], "expected a keyword: keyword arguments must be literal `:name`s");
                }
                _ => return mismatch(self, &pair[0], format!("`{}` is not a keyword", pair[0].text())),
            };
            if key == "ALLOW-OTHER-KEYS" && !sig.keys.contains(&key) {
                // The first `:allow-other-keys` counts; its value must be known here.
                let v = match &kv[1].op {
                    Operand::Bool(b) => *b,
                    Operand::Var(_) => match pair[1].as_symbol() {
                        Some(s) if s.keyword => true,
                        _ => return self.err(&pair[1], "the value of `:allow-other-keys` must be a constant here"),
                    },
                    _ => true,
                };
                allow.get_or_insert(v);
                continue;
            }
            if !sig.keys.contains(&key) {
                unknown.get_or_insert((pair[0].clone(), key.clone()));
                continue;
            }
            if !given.iter().any(|(g, _)| *g == key) {
                given.push((key, kv[1].op.clone()));
            }
        }
        if let Some((at, key)) = unknown {
            if !sig.allow_other_keys && allow != Some(true) {
                return mismatch(self, &at, format!("unknown keyword argument `:{}`", key.to_lowercase()));
            }
        }
        let mut ops = Vec::new();
        for key in &sig.keys {
            match given.iter().find(|(g, _)| g == key) {
                Some((_, v)) => ops.extend([v.clone(), Operand::Bool(true)]),
                None => ops.extend([Operand::Bool(false), Operand::Bool(false)]),
            }
        }
        Ok(Some(ops))
    }

    /// Declares the IPVL parameters of a function with lambda list `ll` (the `captured`
    /// variables of enclosing scopes, visible by these names, are added to the parameters by
    /// `Lower::resolve_captures`) and binds them in order: each default is evaluated
    /// with the parameters before it in scope, special parameters are bound dynamically (the
    /// global holds the value for the call; a cleanup restores it on every exit), then the
    /// `&aux` variables.
    pub(super) fn bind_params(&mut self, ll: &LambdaList, captured: &[(String, Name)]) -> R<Vec<Name>> {
        let mut params = Vec::new();
        let lisp = |v: &Form| v.as_symbol().map(|s| s.name).unwrap_or_default();
        let param = |me: &mut Self, lisp: &str| -> Name {
            let n = me.local_var(lisp);
            me.body.locals.retain(|x| *x != n);
            n
        };
        let required: Vec<(String, Name)> = ll
            .required
            .iter()
            .map(|v| {
                let l = lisp(v);
                let n = param(self, &l);
                (l, n)
            })
            .collect();
        params.extend(required.iter().map(|r| r.1));
        let mut defaulted = Vec::new();
        for (v, d, sp) in
            ll.optional.iter().map(|(v, d, sp)| (v, d, sp)).chain(ll.keys.iter().map(|(_, v, d, sp)| (v, d, sp)))
        {
            let l = lisp(v);
            let n = param(self, &l);
            let flag = param(self, "supplied");
            params.extend([n, flag]);
            defaulted.push((l, n, flag, d.clone(), sp.clone()));
        }
        let rest = ll.rest.as_ref().map(|r| {
            let l = lisp(r);
            let n = param(self, &l);
            params.push(n);
            (l, n)
        });
        // Captured variables come first in scope, so that parameters shadow them.
        for (l, n) in captured {
            let b = self.captured_binding(*n);
            self.body.scopes.push((l.clone(), b));
        }
        for (l, n) in &required {
            self.bind_param(l, *n);
        }
        let n_opt = ll.optional.len();
        for (k, (l, n, flag, d, sp)) in defaulted.into_iter().enumerate() {
            if k == n_opt {
                if let Some((rl, rn)) = &rest {
                    self.bind_param(rl, *rn);
                }
            }
            let skip = self.label("supplied");
            self.if_goto(Operand::Var(flag), skip);
            let v = match &d {
                Some(d) => self.expr(d)?,
                None => super::Val::nil(),
            };
            self.assign(n, Expr::Operand(v.op));
            self.place_label(skip);
            self.bind_param(&l, n);
            if let Some(sp) = sp {
                self.bind(&lisp(&sp), Operand::Var(flag));
            }
        }
        if ll.keys.is_empty() {
            if let Some((rl, rn)) = &rest {
                self.bind_param(rl, *rn);
            }
        }
        for (v, init) in &ll.aux {
            let val = match init {
                Some(i) => self.expr(i)?,
                None => super::Val::nil(),
            };
            self.bind(&lisp(v), val.op);
        }
        Ok(params)
    }

    /// Binds the parameter `lisp`, whose value is in the IPVL parameter `n`.
    fn bind_param(&mut self, lisp: &str, n: Name) {
        self.check_bindable(lisp);
        if self.g.specials.contains(lisp) {
            let g = self.global_name(lisp);
            let flag = self.bound_flag(lisp);
            let depth = self.special_binding(lisp);
            for (m, v) in [(Some(g), Operand::Var(n))].into_iter().chain([(flag, Operand::Bool(true))]).chain(depth) {
                let Some(m) = m else { continue };
                let saved = self.tmp();
                self.assign(saved, Expr::Operand(Operand::Var(m)));
                self.assign(m, Expr::Operand(v));
                self.body.cleanups.push(Cleanup::Restore { global: m, saved });
            }
            self.body.scopes.push((lisp.to_string(), Binding::Special));
        } else if self.needs_cell(lisp) {
            let b = self.alloc_cell(lisp, Operand::Var(n));
            self.body.scopes.push((lisp.to_string(), b));
        } else {
            self.body.scopes.push((lisp.to_string(), Binding::Lexical(n)));
        }
    }
}

/// How many arguments a function takes, for messages.
pub(super) fn describe_arity(sig: &Signature) -> String {
    let max = sig.required + sig.optional;
    if sig.rest || sig.key {
        format!("at least {}", sig.required)
    } else if sig.optional == 0 {
        format!("{}", sig.required)
    } else {
        format!("{} to {max}", sig.required)
    }
}
