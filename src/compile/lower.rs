//! One top-level Lisp form → an IPVL fragment (paper §III-C2: linearisation). Expressions
//! compile to instructions that leave their value in an operand (a literal or a variable);
//! `let` scopes end with `unlet` at top level (as in Listing 7); a function declares its locals
//! in a prologue (assembly keeps the declarations of names the top level binds), and its
//! temporaries are named apart from top-level ones, so a callee never writes a caller's
//! variables through IPVL's fall-back to top-level bindings.

mod lambda;
mod undeclared;

use super::names;
use super::subset;
use super::{CDiag, Severity};
use crate::ipvl::{BinOp, Call, Expr, Function, Instr, InstrKind, Loc, Name, Operand, SymType, UnOp};
use crate::syntax::{Atom, Form, FormKind, SyntaxKind};
use lambda::CallArgs;
pub use lambda::{lambda_list, LambdaList};
use num::{BigInt, BigRational, Zero};
use rustc_hash::{FxHashMap, FxHashSet};
use std::sync::Arc;

#[path = "control_flow.rs"]
mod control_flow;
#[path = "designators.rs"]
mod designators;
mod strings;
#[path = "types.rs"]
mod types;
#[path = "values.rs"]
mod values;

type R<T> = Result<T, ()>;

/// What the whole program defines, as far as compiling one form needs to know.
#[derive(Default, Debug)]
pub struct Globals {
    /// Special (global) variables: `defvar`, `defparameter`, `defconstant`.
    pub specials: FxHashSet<String>,
    pub functions: FxHashMap<String, Signature>,
    /// `--set` overrides: Lisp name (`*WORLD-SIZE*`) → value form text.
    pub overrides: FxHashMap<String, String>,
    /// Whether any form mentions `throw` (then calls test for a throw in flight).
    pub throws: bool,
}

/// How a function is called: what a caller must know to pass arguments.
#[derive(Clone, Debug, Hash, PartialEq, Eq, Default)]
pub struct Signature {
    pub ipvl: String,
    pub required: usize,
    pub optional: usize,
    /// Keyword names (upper-case, without colon) of `&key` parameters, in order.
    pub keys: Vec<String>,
    pub rest: bool,
    /// `&key` appears in the lambda list.
    pub key: bool,
    pub allow_other_keys: bool,
}

impl Signature {
    /// Number of IPVL parameters: required, then (value, supplied-flag) for each optional and
    /// key parameter, then the rest list.
    pub fn ipvl_arity(&self) -> usize {
        self.required + 2 * (self.optional + self.keys.len()) + usize::from(self.rest)
    }
}

/// A compiled top-level form. Names index `names`; `Loc`s carry the file and the byte range
/// relative to the form's start (line and column are filled in when the program is assembled,
/// so the fragment stays valid when the form moves in its file).
#[derive(Debug, Default)]
pub struct Frag {
    pub names: Vec<Arc<str>>,
    pub top: Vec<Instr>,
    pub functions: Vec<Function>,
    /// For each function, how many instructions at its start are the prologue declaring its
    /// locals (assembly drops those a top-level binding cannot shadow).
    pub prologues: Vec<usize>,
    pub diags: Vec<CDiag>,
    pub failed: bool,
    /// The index in `functions` of the function a top-level `defun` defines.
    pub defun: Option<usize>,
    /// IPVL names that stand for a name of the plan (globals, functions), with that name as
    /// the plan spells it: messages show it instead of the IPVL name.
    pub sources: Vec<(Name, Arc<str>)>,
    /// (value, assigned-flag) of each undeclared global the form reads or assigns: assembly
    /// binds them at the start of the program (see `undeclared.rs`).
    pub undeclared: Vec<(Name, Name)>,
}

#[derive(Clone)]
enum Binding {
    Lexical(Name),
    /// A variable of an enclosing function, passed by value into a lifted local function:
    /// it can be read, not assigned.
    Captured(Name),
    Special,
}

struct Block {
    name: String,
    end: Name,
    result: Name,
    cleanup_depth: usize,
}

#[derive(Clone)]
enum Cleanup {
    Unlet(Name),
    Restore {
        global: Name,
        saved: Name,
    },
    /// The cleanup forms of an `unwind-protect`, run on a `return-from` through it (see
    /// `control_flow`), with the lexical context depths they were written in.
    Forms {
        forms: Vec<Form>,
        scope_depth: usize,
        block_depth: usize,
        handler_depth: usize,
    },
}

struct LocalFn {
    lisp: String,
    sig: Signature,
    /// Captured lexical variables, passed as extra trailing arguments.
    captured: Vec<Name>,
}

/// A compiled expression: where its value is, and whether it is known to be a Boolean.
#[derive(Clone)]
struct Val {
    op: Operand,
    boolean: bool,
}

impl Val {
    fn of(op: Operand) -> Val {
        let boolean = matches!(op, Operand::Bool(_));
        Val { op, boolean }
    }
    fn bool(op: Operand) -> Val {
        Val { op, boolean: true }
    }
    fn nil() -> Val {
        Val::of(Operand::Bool(false))
    }
}

/// The state of one body (top level or a function) being emitted.
#[derive(Default)]
struct Body {
    code: Vec<Instr>,
    in_fn: bool,
    scopes: Vec<(String, Binding)>,
    blocks: Vec<Block>,
    cleanups: Vec<Cleanup>,
    locals: Vec<Name>,
    handlers: Vec<control_flow::Handler>,
}

pub struct Lower<'g> {
    g: &'g Globals,
    file: u32,
    base: u32,
    names: Vec<Arc<str>>,
    name_map: FxHashMap<String, Name>,
    body: Body,
    used: FxHashSet<String>,
    counter: usize,
    span: (u32, u32),
    local_fns: Vec<LocalFn>,
    functions: Vec<(Function, usize)>,
    diags: Vec<CDiag>,
    /// The IPVL name of the function being compiled (for lifted local functions).
    fn_name: String,
    sources: FxHashMap<Name, Arc<str>>,
    undeclared: Vec<(Name, Name)>,
    defun: Option<usize>,
}

/// Symbol names of the packages whose symbols the compiler knows (`cl:car`, `cpl:par`, …).
const KNOWN_PACKAGES: &[&str] = &[
    "CL",
    "COMMON-LISP",
    "CPL",
    "CRAM-LANGUAGE",
    "DESIG",
    "CRAM-DESIGNATORS",
    "EXE",
    "CRAM-EXECUTIVES",
    "CL-USER",
    "COMMON-LISP-USER",
];

/// The head name of a list form, package prefixes of known packages dropped.
pub fn head_name(f: &Form) -> Option<String> {
    let h = f.items().into_iter().next()?;
    let s = h.as_symbol()?;
    if s.keyword {
        return None;
    }
    match &s.package {
        Some(p) if !KNOWN_PACKAGES.contains(&p.as_str()) => Some(format!("{p}:{}", s.name)),
        _ => Some(s.name),
    }
}

/// Forms that define a function: `defun` and CRAM's macros for plans (compiled as `defun`).
pub const FUNCTION_DEFINERS: &[&str] = &["DEFUN", "DEF-CRAM-FUNCTION", "DEF-TOP-LEVEL-CRAM-FUNCTION", "DEF-PLAN"];
/// Forms that define a special variable.
pub const VARIABLE_DEFINERS: &[&str] = &["DEFVAR", "DEFPARAMETER", "DEFCONSTANT"];
/// Top-level declarations without a meaning for verification.
const IGNORED_AT_TOP: &[&str] = &["IN-PACKAGE", "DEFPACKAGE", "DECLAIM", "PROCLAIM"];
/// Definitions and macro forms outside the subset, wherever they appear.
const UNSUPPORTED_DEFINERS: &[&str] = &[
    "DEFMACRO",
    "DEFINE-SYMBOL-MACRO",
    "DEFINE-COMPILER-MACRO",
    "DEFINE-MODIFY-MACRO",
    "MACROLET",
    "SYMBOL-MACROLET",
    "DEFSTRUCT",
    "DEFCLASS",
    "DEFMETHOD",
    "DEFGENERIC",
    "DEFINE-CONDITION",
    "DEFTYPE",
    "DEFSETF",
    "DEFINE-SETF-EXPANDER",
];

impl<'g> Lower<'g> {
    /// `base` is the form's start offset; `prefix` names the top level in the names of
    /// lifted local functions (stable for the form's text, so fragments stay cacheable).
    pub fn new(g: &'g Globals, file: u32, base: u32, prefix: &str) -> Self {
        Lower {
            g,
            file,
            base,
            names: Vec::new(),
            name_map: FxHashMap::default(),
            body: Body::default(),
            used: FxHashSet::default(),
            counter: 0,
            span: (0, 0),
            local_fns: Vec::new(),
            functions: Vec::new(),
            diags: Vec::new(),
            fn_name: prefix.to_string(),
            sources: FxHashMap::default(),
            undeclared: Vec::new(),
            defun: None,
        }
    }

    pub fn finish(mut self, failed: bool) -> Frag {
        let mut top = std::mem::take(&mut self.body.code);
        if resolve_labels(&mut top).is_err() {
            self.diag(Severity::Error, self.span, "internal: unresolved label".into());
        }
        let failed = failed || self.diags.iter().any(|d| d.severity == Severity::Error);
        let (functions, prologues) = self.functions.into_iter().unzip();
        let mut sources: Vec<(Name, Arc<str>)> = self.sources.into_iter().collect();
        sources.sort_by_key(|s| s.0);
        Frag {
            names: self.names,
            top,
            functions,
            prologues,
            diags: self.diags,
            failed,
            sources,
            undeclared: self.undeclared,
            defun: self.defun,
        }
    }

    // ----- small helpers -----

    fn name(&mut self, s: &str) -> Name {
        if let Some(&n) = self.name_map.get(s) {
            return n;
        }
        let n = Name(self.names.len() as u32);
        self.names.push(Arc::from(s));
        self.name_map.insert(s.to_string(), n);
        n
    }

    /// Records that the IPVL name `n` stands for the plan's `lisp` (shown in messages).
    fn source(&mut self, n: Name, lisp: &str) {
        self.sources.entry(n).or_insert_with(|| Arc::from(lisp.to_lowercase().as_str()));
    }

    fn rel(&self, f: &Form) -> (u32, u32) {
        let r = f.range();
        (u32::from(r.start()).saturating_sub(self.base), u32::from(r.end()).saturating_sub(self.base))
    }

    /// Records a diagnostic; its range is relative to the form's start, like `Loc`s.
    fn diag(&mut self, severity: Severity, range: (u32, u32), message: String) {
        self.diags.push(CDiag { file: self.file, start: range.0, end: range.1, severity, message });
    }

    fn err<T>(&mut self, f: &Form, msg: impl Into<String>) -> R<T> {
        let r = self.rel(f);
        self.diag(Severity::Error, r, msg.into());
        Err(())
    }

    fn emit(&mut self, kind: InstrKind) {
        let loc = Loc { file: self.file, line: 0, col: 0, start: self.span.0, end: self.span.1 };
        self.body.code.push(Instr { kind, loc });
    }

    fn assign(&mut self, dst: Name, e: Expr) {
        self.emit(InstrKind::Assign { dst, expr: e, is_let: false });
    }

    fn fresh(&mut self, base: &str) -> String {
        let mut cand = base.to_string();
        let mut k = 1;
        while self.used.contains(&cand) {
            k += 1;
            cand = format!("{base}_{k}");
        }
        self.used.insert(cand.clone());
        cand
    }

    /// A temporary. Top-level ones are `_T…`, function ones `_t…`: no function temporary is
    /// ever bound at top level, so functions need not declare their temporaries.
    fn tmp(&mut self) -> Name {
        self.counter += 1;
        let prefix = if self.body.in_fn { "_t" } else { "_T" };
        let s = self.fresh(&format!("{prefix}{}", self.counter));
        let n = self.name(&s);
        if self.body.in_fn {
            self.body.locals.push(n);
        }
        n
    }

    fn label(&mut self, hint: &str) -> Name {
        self.counter += 1;
        let s = format!("{hint}{}", self.counter);
        self.name(&s)
    }

    fn place_label(&mut self, l: Name) {
        self.emit(InstrKind::Label(l));
    }

    fn goto(&mut self, l: Name) {
        self.emit(InstrKind::Goto { label: l, target: 0 });
    }

    fn if_goto(&mut self, c: Operand, l: Name) {
        self.emit(InstrKind::If { cond: c, label: l, target: 0 });
    }

    /// A fresh variable for a lexical binding of `lisp`.
    fn local_var(&mut self, lisp: &str) -> Name {
        let s = self.fresh(&names::local(lisp));
        let n = self.name(&s);
        if self.body.in_fn {
            self.body.locals.push(n);
        }
        n
    }

    /// Stores an operand in a new temporary (to keep a value across later side effects).
    fn spill(&mut self, v: Val) -> Val {
        let t = self.tmp();
        self.assign(t, Expr::Operand(v.op));
        Val { op: Operand::Var(t), boolean: v.boolean }
    }

    /// `v`, copied to a temporary if it is a variable (whose value later code could change).
    fn spill_var(&mut self, v: Val) -> Val {
        if matches!(v.op, Operand::Var(_)) {
            self.spill(v)
        } else {
            v
        }
    }

    /// Runs `k` in a new lexical scope: the bindings it makes end (with their cleanups: `unlet`,
    /// restoring dynamically bound globals) when it returns.
    fn scoped<T>(&mut self, k: impl FnOnce(&mut Self) -> R<T>) -> R<T> {
        let depth = self.body.scopes.len();
        let cleanup_depth = self.body.cleanups.len();
        let r = k(self);
        self.run_cleanups(cleanup_depth);
        self.body.scopes.truncate(depth);
        r
    }

    /// The value of an optional result form (`dotimes`, `dolist`), kept safe from the cleanups.
    fn result_form(&mut self, f: Option<&Form>) -> R<Val> {
        let r = match f {
            Some(r) => self.expr(r)?,
            None => Val::nil(),
        };
        Ok(self.spill_var(r))
    }

    fn call_builtin(&mut self, f: &str, args: Vec<Operand>) -> Operand {
        let t = self.tmp();
        let func = self.name(f);
        self.assign(t, Expr::Call(Call { func, target: None, args }));
        Operand::Var(t)
    }

    fn binop(&mut self, op: BinOp, a: Operand, b: Operand) -> Operand {
        let t = self.tmp();
        self.assign(t, Expr::Binary(op, a, b));
        Operand::Var(t)
    }

    /// A Boolean operand for `v`: itself if known Boolean, else `truthy(v)`.
    fn truth(&mut self, v: Val) -> Operand {
        if v.boolean {
            v.op
        } else {
            self.call_builtin("truthy", vec![v.op])
        }
    }

    fn symbol_value(&mut self, lisp_name: &str) -> Operand {
        self.call_builtin("symbol", vec![Operand::Str(Arc::from(lisp_name))])
    }

    fn real_operand(&mut self, r: &BigRational) -> Operand {
        // A decimal literal when exact, else numerator / denominator.
        let mut d = r.denom().clone();
        let two = BigInt::from(2);
        let five = BigInt::from(5);
        while (&d % &two).is_zero() {
            d /= &two;
        }
        while (&d % &five).is_zero() {
            d /= &five;
        }
        if d == BigInt::from(1) {
            return Operand::Real(r.clone());
        }
        let n = Operand::Int(r.numer().clone());
        let dn = Operand::Int(r.denom().clone());
        self.binop(BinOp::Div, n, dn)
    }

    fn lookup(&self, lisp: &str) -> Option<Binding> {
        self.body.scopes.iter().rev().find(|(n, _)| n == lisp).map(|(_, b)| b.clone())
    }

    fn global_name(&mut self, lisp: &str) -> Name {
        let s = names::global(lisp);
        let n = self.name(&s);
        self.source(n, lisp);
        n
    }

    fn with_span<T>(&mut self, f: &Form, k: impl FnOnce(&mut Self) -> T) -> T {
        let saved = self.span;
        self.span = self.rel(f);
        let r = k(self);
        self.span = saved;
        r
    }

    // ----- top-level forms -----

    /// Compiles a top-level form (other than `load`, handled by the caller).
    pub fn top_form(&mut self, f: &Form) -> R<()> {
        self.span = self.rel(f);
        let head = if f.is_list() { head_name(f) } else { None };
        match head.as_deref() {
            Some(h) if FUNCTION_DEFINERS.contains(&h) => self.defun(f),
            Some(h) if VARIABLE_DEFINERS.contains(&h) => {
                self.init_throw_state();
                self.defvar(f)
            }
            Some(h) if IGNORED_AT_TOP.contains(&h) => Ok(()),
            _ => {
                self.init_throw_state();
                self.expr(f)?;
                Ok(())
            }
        }
    }

    fn defvar(&mut self, f: &Form) -> R<()> {
        let items = f.items();
        let Some(var) = items.get(1).and_then(|v| v.as_symbol()) else {
            return self.err(f, "expected a variable name");
        };
        let g = self.global_name(&var.name);
        let value = if let Some(text) = self.g.overrides.get(&var.name) {
            let p = crate::syntax::parse(text);
            match p.forms().first() {
                Some(vf) if p.errors.is_empty() => {
                    let vf = vf.clone();
                    // The override's text is not in the file: give its code the form's span.
                    let saved = (self.base, self.span);
                    self.base = 0;
                    let v = self.expr_in(&vf, Some(saved.1));
                    (self.base, self.span) = saved;
                    v?
                }
                _ => return self.err(f, format!("--set value `{text}` does not read as a Lisp value")),
            }
        } else {
            match items.get(2) {
                Some(init) => self.expr(init)?,
                None => Val::nil(),
            }
        };
        self.assign(g, Expr::Operand(value.op));
        Ok(())
    }

    /// Compiles `f` (text that is not in the file, such as a `--set` value) with every
    /// instruction attributed to `span`.
    fn expr_in(&mut self, f: &Form, span: Option<(u32, u32)>) -> R<Val> {
        let start = self.body.code.len();
        let v = self.expr(f);
        if let Some(s) = span {
            for i in &mut self.body.code[start..] {
                i.loc.start = s.0;
                i.loc.end = s.1;
            }
        }
        v
    }

    fn defun(&mut self, f: &Form) -> R<()> {
        let items = f.items();
        let Some(name) = items.get(1).and_then(|n| n.as_symbol()) else {
            return self.err(f, "expected a function name");
        };
        let Some(params) = items.get(2) else {
            return self.err(f, "expected a parameter list");
        };
        let ll = match lambda_list(params) {
            Ok(ll) => ll,
            Err((at, m)) => return self.err(&at, m),
        };
        let ipvl = names::function(&name.name);
        let mut body: &[Form] = &items[3..];
        // A docstring (a string followed by more forms) and declarations are skipped.
        if body.len() > 1 && matches!(body[0].kind(), FormKind::Str(_)) {
            body = &body[1..];
        }
        let loc = Loc { file: self.file, line: 0, col: 0, start: self.span.0, end: self.span.1 };
        let func = self.function_body(&ipvl, &ll, &[], body, &name.name, loc)?;
        self.defun = Some(self.functions.len());
        self.functions.push(func);
        Ok(())
    }

    /// Compiles a function body into an IPVL function. `captured` are lexical variables of an
    /// enclosing scope (for lifted local functions), passed after the regular parameters.
    fn function_body(
        &mut self,
        ipvl: &str,
        ll: &LambdaList,
        captured: &[(String, Name)],
        body: &[Form],
        block: &str,
        loc: Loc,
    ) -> R<(Function, usize)> {
        let saved_body = std::mem::replace(&mut self.body, Body { in_fn: true, ..Body::default() });
        let saved_fn = std::mem::replace(&mut self.fn_name, ipvl.to_string());
        let r = self.function_body_inner(ipvl, ll, captured, body, block, loc);
        self.body = saved_body;
        self.fn_name = saved_fn;
        r
    }

    fn function_body_inner(
        &mut self,
        ipvl: &str,
        ll: &LambdaList,
        captured: &[(String, Name)],
        body: &[Form],
        block: &str,
        loc: Loc,
    ) -> R<(Function, usize)> {
        let params = self.bind_params(ll, captured)?;
        // The function is an implicit block named after it.
        let result = self.tmp();
        let end = self.label("return");
        self.body.blocks.push(Block { name: block.to_string(), end, result, cleanup_depth: 0 });
        let v = self.progn(body)?;
        self.assign(result, Expr::Operand(v.op));
        self.place_label(end);
        self.body.blocks.pop();
        self.run_cleanups(0);
        self.emit(InstrKind::Return(Operand::Var(result)));
        // Prologue: declare every local in this frame (so that no assignment falls back to a
        // top-level binding of the same name).
        let mut code = Vec::new();
        let mut seen = FxHashSet::default();
        for n in std::mem::take(&mut self.body.locals) {
            if seen.insert(n) && !params.contains(&n) {
                code.push(Instr {
                    kind: InstrKind::Assign { dst: n, expr: Expr::Operand(Operand::Bool(false)), is_let: true },
                    loc,
                });
            }
        }
        let prologue = code.len();
        code.append(&mut self.body.code);
        if resolve_labels(&mut code).is_err() {
            self.diag(Severity::Error, self.span, "internal: unresolved label".into());
            return Err(());
        }
        let fname = self.name(ipvl);
        self.source(fname, block);
        let display = Some(Arc::from(block.to_lowercase().as_str()));
        Ok((Function { name: fname, display, params, body: code, loc }, prologue))
    }

    fn run_cleanups(&mut self, depth: usize) {
        while self.body.cleanups.len() > depth {
            match self.body.cleanups.pop() {
                Some(c) => self.emit_cleanup(&c),
                None => break,
            }
        }
    }

    fn emit_cleanup(&mut self, c: &Cleanup) {
        match c {
            Cleanup::Unlet(n) => self.emit(InstrKind::Unlet(*n)),
            Cleanup::Restore { global, saved } => self.assign(*global, Expr::Operand(Operand::Var(*saved))),
            Cleanup::Forms { forms, scope_depth, block_depth, handler_depth } => {
                self.emit_cleanup_forms(forms, *scope_depth, *block_depth, *handler_depth)
            }
        }
    }

    // ----- expressions -----

    fn progn(&mut self, forms: &[Form]) -> R<Val> {
        Ok(self.each(forms, false)?.pop().unwrap_or_else(Val::nil))
    }

    fn expr(&mut self, f: &Form) -> R<Val> {
        self.with_span(f, |me| me.expr_inner(f))
    }

    fn expr_inner(&mut self, f: &Form) -> R<Val> {
        match f.kind() {
            FormKind::Atom(Atom::Int(i)) => Ok(Val::of(Operand::Int(i))),
            FormKind::Atom(Atom::Ratio(r)) | FormKind::Atom(Atom::Float(r)) => Ok(Val::of(self.real_operand(&r))),
            FormKind::Str(s) => Ok(Val::of(Operand::Str(Arc::from(s.as_str())))),
            FormKind::Char(c) => Ok(Val::of(Operand::Str(Arc::from(c.to_string().as_str())))),
            FormKind::Atom(Atom::Symbol(s)) => {
                if s.keyword {
                    return Ok(Val::of(self.symbol_value(&format!(":{}", s.name))));
                }
                match s.name.as_str() {
                    "T" => return Ok(Val::of(Operand::Bool(true))),
                    "NIL" => return Ok(Val::nil()),
                    _ => {}
                }
                match self.lookup(&s.name) {
                    Some(Binding::Lexical(n) | Binding::Captured(n)) => Ok(Val::of(Operand::Var(n))),
                    Some(Binding::Special) | None => {
                        if !self.g.specials.contains(&s.name) && self.lookup(&s.name).is_none() {
                            let r = self.rel(f);
                            self.diag(Severity::Warning, r, format!("undefined variable `{}`", s.name.to_lowercase()));
                            return Ok(self.read_undeclared(&s.name));
                        }
                        let g = self.global_name(&s.name);
                        Ok(Val::of(Operand::Var(g)))
                    }
                }
            }
            FormKind::Atom(Atom::Dot) => self.err(f, "a dot is only allowed inside a list"),
            FormKind::Prefixed(SyntaxKind::QUOTE) => {
                let inner = f.items().into_iter().next();
                match inner {
                    Some(q) => self.quoted(&q),
                    None => self.err(f, "expected a form after `'`"),
                }
            }
            FormKind::Prefixed(SyntaxKind::FUNCTION) => {
                self.err(f, "a function object (`#'f`) is only supported as the first argument of `funcall`")
            }
            FormKind::Prefixed(SyntaxKind::QUASIQUOTE) => {
                let inner = f.items().into_iter().next();
                match inner {
                    Some(q) => self.quasi(&q),
                    None => self.err(f, "expected a form after the backquote"),
                }
            }
            FormKind::Prefixed(_) => self.err(f, "a comma outside of a backquote"),
            FormKind::Vector => self.err(f, "vectors (`#(…)`) are not in the verifiable subset yet"),
            FormKind::Error => self.err(f, "this does not read as a Lisp form"),
            FormKind::List => {
                if f.is_unclosed() {
                    return self.err(f, "this list has no closing `)`");
                }
                self.list_form(f)
            }
        }
    }

    fn quoted(&mut self, q: &Form) -> R<Val> {
        match q.kind() {
            FormKind::Atom(Atom::Symbol(s)) => {
                if s.name == "NIL" && !s.keyword {
                    return Ok(Val::nil());
                }
                if s.name == "T" && !s.keyword {
                    return Ok(Val::of(Operand::Bool(true)));
                }
                let text = if s.keyword { format!(":{}", s.name) } else { s.name.clone() };
                Ok(Val::of(self.symbol_value(&text)))
            }
            FormKind::List => {
                let items = q.items();
                if items.iter().any(|i| i.kind() == FormKind::Atom(Atom::Dot)) {
                    return self.err(q, "dotted lists are not in the verifiable subset yet");
                }
                let mut ops = Vec::new();
                for i in &items {
                    ops.push(self.quoted(i)?.op);
                }
                if ops.is_empty() {
                    return Ok(Val::nil());
                }
                Ok(Val::of(self.call_builtin("list", ops)))
            }
            FormKind::Prefixed(SyntaxKind::QUOTE) => {
                let inner = q.items().into_iter().next();
                match inner {
                    Some(x) => {
                        let quote = self.symbol_value("QUOTE");
                        let v = self.quoted(&x)?;
                        Ok(Val::of(self.call_builtin("list", vec![quote, v.op])))
                    }
                    None => self.err(q, "expected a form"),
                }
            }
            _ => self.expr(q),
        }
    }

    /// Backquote: `(a ,b ,@c)` builds a list; unquoted parts are evaluated.
    fn quasi(&mut self, q: &Form) -> R<Val> {
        match q.kind() {
            FormKind::List => {
                let mut parts: Vec<Operand> = Vec::new(); // lists to append
                let mut run: Vec<Operand> = Vec::new();
                for i in q.items() {
                    match i.kind() {
                        FormKind::Prefixed(SyntaxKind::UNQUOTE) => {
                            let inner = i.items().into_iter().next();
                            let Some(x) = inner else { return self.err(&i, "expected a form after `,`") };
                            let v = self.expr(&x)?;
                            let v = self.spill(v);
                            run.push(v.op);
                        }
                        FormKind::Prefixed(SyntaxKind::UNQUOTE_SPLICING) => {
                            let inner = i.items().into_iter().next();
                            let Some(x) = inner else { return self.err(&i, "expected a form after `,@`") };
                            if !run.is_empty() {
                                let l = self.call_builtin("list", std::mem::take(&mut run));
                                parts.push(l);
                            }
                            let v = self.expr(&x)?;
                            let v = self.spill(v);
                            parts.push(v.op);
                        }
                        FormKind::Atom(Atom::Dot) => {
                            return self.err(&i, "dotted lists are not in the verifiable subset yet")
                        }
                        _ => {
                            let v = self.quasi(&i)?;
                            run.push(v.op);
                        }
                    }
                }
                if !run.is_empty() {
                    let l = self.call_builtin("list", run);
                    parts.push(l);
                }
                Ok(Val::of(match parts.len() {
                    0 => Operand::Bool(false),
                    1 => parts.remove(0),
                    _ => self.call_builtin("append", parts),
                }))
            }
            _ => self.quoted(q),
        }
    }

    /// Compiles argument forms left to right; variables are copied when a later argument
    /// could change them, so every argument has its value at the time it was evaluated.
    fn args(&mut self, forms: &[Form]) -> R<Vec<Val>> {
        self.each(forms, true)
    }

    /// Compiles `forms` in order, going on after an error so that every error is reported.
    /// With `spill`, a variable's value is copied if a later form could change the variable.
    fn each(&mut self, forms: &[Form], spill: bool) -> R<Vec<Val>> {
        let mut out = Vec::new();
        let mut ok = true;
        // Computed once: asking per argument made a call with many arguments quadratic.
        let last_list = forms.iter().rposition(|g| g.is_list());
        for (i, f) in forms.iter().enumerate() {
            match self.expr(f) {
                Ok(v) => {
                    let later_effects = spill && last_list.is_some_and(|j| j > i);
                    let v = if matches!(v.op, Operand::Var(_)) && later_effects { self.spill(v) } else { v };
                    out.push(v)
                }
                Err(()) => ok = false,
            }
        }
        if ok {
            Ok(out)
        } else {
            Err(())
        }
    }

    fn list_form(&mut self, f: &Form) -> R<Val> {
        let items = f.items();
        let Some(head) = items.first() else { return Ok(Val::nil()) };
        let args = &items[1..];
        if head.is_list() {
            let lambda = head_name(head);
            if lambda.as_deref() == Some("LAMBDA") {
                return self.err(head, "lambda expressions are not in the verifiable subset yet");
            }
            return self.err(head, "the head of a form must be a symbol");
        }
        let Some(sym) = head.as_symbol() else { return self.err(head, "the head of a form must be a symbol") };
        if sym.keyword {
            return self.err(head, "a keyword cannot be called");
        }
        let name = head_name(f).unwrap_or_default();
        // Local functions shadow everything.
        if let Some(i) = self.local_fns.iter().rposition(|l| l.lisp == name) {
            return self.local_call(f, i, args);
        }
        match name.as_str() {
            "QUOTE" => match args.first() {
                Some(q) => self.quoted(q),
                None => self.err(f, "`quote` needs a form"),
            },
            "PROGN" | "SEQ" | "TOP-LEVEL" | "WITH-TAGS" => self.progn(args),
            "PAR" => {
                let r = self.rel(f);
                self.diag(Severity::Hint, r, "`par` runs its branches one after the other, in textual order: seecer verifies this one interleaving".into());
                self.progn(args)
            }
            "PROG1" => {
                let Some((first, rest)) = args.split_first() else { return self.err(f, "`prog1` needs a form") };
                let v = self.expr(first)?;
                let v = self.spill(v);
                self.progn(rest)?;
                Ok(v)
            }
            "IF" => self.if_form(f, args),
            "WHEN" | "UNLESS" => {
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
            "COND" => self.cond(f, args),
            "AND" | "OR" => {
                if pure_bool(f) {
                    self.eager_bool(f, |me| me.and_or(&name, args))
                } else {
                    self.and_or(&name, args)
                }
            }
            "NOT" | "NULL" | "ENDP" => {
                let [x] = self.n_args::<1>(f, args)?;
                let v = self.expr(&x)?;
                if v.boolean {
                    let t = self.tmp();
                    self.assign(t, Expr::Unary(UnOp::Not, v.op));
                    Ok(Val::bool(Operand::Var(t)))
                } else {
                    Ok(Val::bool(self.call_builtin("null", vec![v.op])))
                }
            }
            "CASE" | "ECASE" => self.case(f, &name, args),
            // Output is not modelled (as `format` to a stream): the value is the object.
            "PRINT" | "PRIN1" | "PRINC" | "TERPRI" => {
                let n_obj = usize::from(name != "TERPRI");
                let stream_ok =
                    args.get(n_obj).is_none_or(|s| s.as_symbol().is_some_and(|s| s.name == "T" || s.name == "NIL"));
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
            "VALUES" => self.values_form(args),
            "MULTIPLE-VALUE-BIND" => self.multiple_value_bind(f, args),
            "MULTIPLE-VALUE-LIST" => self.multiple_value_list(f, args),
            "NTH-VALUE" => self.nth_value(f, args),
            "CATCH" => self.catch_form(f, args),
            "THROW" => self.throw_form(f, args),
            "UNWIND-PROTECT" => self.unwind_protect(f, args),
            "TYPEP" => self.typep_form(f, args),
            "TYPECASE" | "ETYPECASE" | "CTYPECASE" => self.typecase(f, &name, args),
            "LET" | "LET*" => self.let_form(f, name == "LET*", args),
            "SETQ" | "SETF" => self.setq(f, args),
            "INCF" | "DECF" => {
                let Some(place) = args.first() else { return self.err(f, "expected a place") };
                let delta = match args.get(1) {
                    Some(d) => self.expr(d)?.op,
                    None => Operand::Int(1.into()),
                };
                let cur = self.expr(place)?;
                let op = if name == "INCF" { BinOp::Add } else { BinOp::Sub };
                let new = self.binop(op, cur.op, delta);
                self.store(place, new.clone())?;
                Ok(Val::of(new))
            }
            "PUSH" => {
                let [x, place] = self.n_args::<2>(f, args)?;
                let v = self.expr(&x)?;
                let v = self.spill(v);
                let cur = self.expr(&place)?;
                let new = self.call_builtin("cons", vec![v.op, cur.op]);
                self.store(&place, new.clone())?;
                Ok(Val::of(new))
            }
            "POP" => {
                let [place] = self.n_args::<1>(f, args)?;
                let cur = self.expr(&place)?;
                let head = self.call_builtin("car", vec![cur.op.clone()]);
                let rest = self.call_builtin("cdr", vec![cur.op]);
                self.store(&place, rest)?;
                Ok(Val::of(head))
            }
            "BLOCK" => {
                let Some((bname, body)) = args.split_first() else { return self.err(f, "`block` needs a name") };
                let Some(b) = bname.as_symbol() else { return self.err(bname, "a block name must be a symbol") };
                self.block(&b.name, |me| me.progn(body))
            }
            "RETURN-FROM" => {
                let Some(bname) = args.first().and_then(|b| b.as_symbol()) else {
                    return self.err(f, "`return-from` needs a block name");
                };
                self.return_from(f, &bname.name, args.get(1))
            }
            "RETURN" => self.return_from(f, "NIL", args.first()),
            "LOOP" => self.loop_form(f, args),
            "DOTIMES" => self.dotimes(f, args),
            "DOLIST" => self.dolist(f, args),
            "FLET" | "LABELS" => self.flet(f, name == "LABELS", args),
            "FUNCALL" => {
                let Some((fun, rest)) = args.split_first() else { return self.err(f, "`funcall` needs a function") };
                let target = match fun.kind() {
                    FormKind::Prefixed(SyntaxKind::FUNCTION) | FormKind::Prefixed(SyntaxKind::QUOTE) => {
                        fun.items().into_iter().next().and_then(|s| s.as_symbol())
                    }
                    _ => None,
                };
                let Some(target) = target else {
                    return self.err(
                        fun,
                        "`funcall` of a computed function is not in the verifiable subset yet; use `#'name`",
                    );
                };
                self.call_named(f, &target.name, rest)
            }
            "FORMAT" => {
                let Some((dest, rest)) = args.split_first() else { return self.err(f, "`format` needs a destination") };
                let d = self.expr(dest)?;
                let vals = self.args(rest)?;
                if matches!(d.op, Operand::Bool(false)) {
                    Ok(Val::of(self.call_builtin("format", vals.into_iter().map(|v| v.op).collect())))
                } else {
                    // Output is not modelled: the value is nil.
                    Ok(Val::nil())
                }
            }
            "ERROR" => {
                let vals = self.args(args)?;
                let t = self.tmp();
                let func = self.name("error");
                self.assign(t, Expr::Call(Call { func, target: None, args: vals.into_iter().map(|v| v.op).collect() }));
                Ok(Val::nil())
            }
            "ASSERT" => self.assert_form(f, args),
            "ASSUME" => {
                let [c] = self.n_args::<1>(f, args)?;
                let cv = self.expr(&c)?;
                let c = self.truth(cv);
                self.emit(InstrKind::Assume(c));
                Ok(Val::nil())
            }
            "SYM-INT" | "SYM-BOOL" | "SYM-REAL" => self.sym_form(f, &name, args),
            "A" | "AN" => self.designator(f, args),
            "DESIG-PROP-VALUE" => {
                let [d, k] = self.n_args::<2>(f, args)?;
                let vals = self.args(&[d, k])?;
                Ok(Val::of(self.call_builtin("desig_prop", vals.into_iter().map(|v| v.op).collect())))
            }
            "THE" => {
                let [_, x] = self.n_args::<2>(f, args)?;
                self.expr(&x)
            }
            "DECLARE" => Ok(Val::nil()),
            "LAMBDA" | "FUNCTION" => self.err(f, "lambda expressions are not in the verifiable subset yet"),
            "LOAD" => self.err(f, "`load` is only supported at top level"),
            n if FUNCTION_DEFINERS.contains(&n) || VARIABLE_DEFINERS.contains(&n) || IGNORED_AT_TOP.contains(&n) => {
                self.err(f, format!("`{}` inside another form is not in the verifiable subset yet: seecer compiles definitions at top level only", n.to_lowercase()))
            }
            n if UNSUPPORTED_DEFINERS.contains(&n) => {
                self.err(f, format!("`{}` is not in the verifiable subset yet", n.to_lowercase()))
            }
            n if subset::UNSUPPORTED_CPL.contains(&n) => {
                self.err(f, format!("`{}` is not in the verifiable subset yet", n.to_lowercase()))
            }
            _ => {
                if let Some(v) = self.arith(f, &name, args) {
                    return v;
                }
                self.call_named(f, &name, args)
            }
        }
    }

    fn binop_unary_not(&mut self, c: Operand) -> Operand {
        let t = self.tmp();
        self.assign(t, Expr::Unary(UnOp::Not, c));
        Operand::Var(t)
    }

    fn n_args<const N: usize>(&mut self, f: &Form, args: &[Form]) -> R<[Form; N]> {
        match <[Form; N]>::try_from(args.to_vec()) {
            Ok(a) => Ok(a),
            Err(_) => {
                let name = head_name(f).unwrap_or_default().to_lowercase();
                self.err(f, format!("`{name}` takes {N} argument{}, got {}", if N == 1 { "" } else { "s" }, args.len()))
            }
        }
    }

    fn if_form(&mut self, f: &Form, args: &[Form]) -> R<Val> {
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

    fn cond(&mut self, _f: &Form, clauses: &[Form]) -> R<Val> {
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
    fn eager_bool(&mut self, f: &Form, lazy: impl FnOnce(&mut Self) -> R<Val>) -> R<Val> {
        let mut guarded = Vec::new();
        numeric_vars(f, false, &mut guarded);
        guarded.sort_by_key(|g| g.range().start());
        guarded.dedup_by(|a, b| a.text() == b.text());
        if guarded.is_empty() {
            let op = self.eager(f)?;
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
        let e = self.eager(f)?;
        self.assign(result, Expr::Operand(e));
        self.place_label(end);
        Ok(Val::bool(Operand::Var(result)))
    }

    fn eager(&mut self, f: &Form) -> R<Operand> {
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

    fn and_or(&mut self, name: &str, args: &[Form]) -> R<Val> {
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

    fn case(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        let Some((key, clauses)) = args.split_first() else { return self.err(f, "`case` needs a key form") };
        let k = self.expr(key)?;
        let k = self.spill(k);
        let result = self.tmp();
        self.assign(result, Expr::Operand(Operand::Bool(false)));
        let end = self.label("endcase");
        let mut has_default = false;
        for cl in clauses {
            let items = cl.items();
            if !cl.is_list() || items.is_empty() {
                return self.err(cl, "a `case` clause must be a list `(keys form…)`");
            }
            let keys = &items[0];
            let next = self.label("nextcase");
            let is_default = keys.as_symbol().is_some_and(|s| !s.keyword && (s.name == "OTHERWISE" || s.name == "T"));
            if is_default {
                has_default = true;
            } else {
                let key_forms = if keys.is_list() { keys.items() } else { vec![keys.clone()] };
                let hit = self.label("casehit");
                for kf in &key_forms {
                    let kv = self.quoted(kf)?;
                    let c = self.binop(BinOp::Eq, k.op.clone(), kv.op);
                    self.if_goto(c, hit);
                }
                self.goto(next);
                self.place_label(hit);
            }
            let v = self.progn(&items[1..])?;
            self.assign(result, Expr::Operand(v.op));
            self.goto(end);
            self.place_label(next);
            if is_default {
                break;
            }
        }
        if name == "ECASE" && !has_default {
            let func = self.name("type_error");
            let t = self.tmp();
            self.assign(
                t,
                Expr::Call(Call {
                    func,
                    target: None,
                    args: vec![Operand::Str(Arc::from("ecase: no clause matches the key ~a")), k.op],
                }),
            );
        }
        self.place_label(end);
        Ok(Val::of(Operand::Var(result)))
    }

    /// Binds `lisp` to the value in `v` in the current scope (lexical or dynamic).
    fn bind(&mut self, lisp: &str, v: Operand) {
        if self.g.specials.contains(lisp) {
            let g = self.global_name(lisp);
            if self.body.in_fn {
                let saved = self.tmp();
                self.assign(saved, Expr::Operand(Operand::Var(g)));
                self.assign(g, Expr::Operand(v));
                self.body.cleanups.push(Cleanup::Restore { global: g, saved });
            } else {
                // At top level a `let` binding of the global shadows it for callees too.
                self.emit(InstrKind::Assign { dst: g, expr: Expr::Operand(v), is_let: true });
                self.body.cleanups.push(Cleanup::Unlet(g));
            }
            self.body.scopes.push((lisp.to_string(), Binding::Special));
        } else {
            let n = self.local_var(lisp);
            self.assign(n, Expr::Operand(v));
            if !self.body.in_fn {
                self.body.cleanups.push(Cleanup::Unlet(n));
            }
            self.body.scopes.push((lisp.to_string(), Binding::Lexical(n)));
        }
    }

    fn let_form(&mut self, f: &Form, star: bool, args: &[Form]) -> R<Val> {
        let Some((bindings, body)) = args.split_first() else { return self.err(f, "`let` needs a binding list") };
        let list = if bindings.is_list() {
            bindings.items()
        } else if bindings.as_symbol().is_some_and(|s| s.name == "NIL") {
            vec![]
        } else {
            return self.err(bindings, "expected a list of bindings");
        };
        self.scoped(|me| {
            let mut pending = Vec::new();
            for b in &list {
                let (var, init) = if b.is_list() {
                    let it = b.items();
                    (it.first().cloned(), it.get(1).cloned())
                } else {
                    (Some(b.clone()), None)
                };
                let Some(var) = var.and_then(|v| v.as_symbol()).filter(|s| !s.keyword) else {
                    return me.err(b, "expected a variable name");
                };
                let v = match &init {
                    Some(i) => me.expr(i)?,
                    None => Val::nil(),
                };
                if star {
                    me.bind(&var.name, v.op);
                } else {
                    // `let`: all initial values first, then the bindings.
                    let v = me.spill_var(v);
                    pending.push((var.name, v.op));
                }
            }
            for (name, op) in pending {
                me.bind(&name, op);
            }
            let mut body = body;
            while body.first().is_some_and(|b| b.is_list() && head_name(b).as_deref() == Some("DECLARE")) {
                body = &body[1..];
            }
            // The result must survive the `unlet`s.
            let v = me.progn(body)?;
            Ok(me.spill_var(v))
        })
    }

    fn setq(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        if !args.len().is_multiple_of(2) {
            return self.err(f, "`setq`/`setf` need place/value pairs");
        }
        let mut last = Val::nil();
        for pair in args.chunks(2) {
            let v = self.expr(&pair[1])?;
            let v = self.spill_var(v);
            self.store(&pair[0], v.op.clone())?;
            last = v;
        }
        Ok(last)
    }

    /// Assigns `v` to a place: a variable, or `(car x)`, `(first x)`, `(nth i x)` of one.
    fn store(&mut self, place: &Form, v: Operand) -> R<()> {
        if let Some(s) = place.as_symbol() {
            if s.keyword || s.name == "T" || s.name == "NIL" {
                return self.err(place, "cannot assign to a constant");
            }
            let dst = match self.lookup(&s.name) {
                Some(Binding::Lexical(n)) => n,
                Some(Binding::Captured(_)) => {
                    return self.err(place, format!("assigning `{}`, a variable of an enclosing function, from a local function is not in the verifiable subset yet", s.name.to_lowercase()));
                }
                Some(Binding::Special) => self.global_name(&s.name),
                None if self.g.specials.contains(&s.name) => self.global_name(&s.name),
                None => {
                    self.write_undeclared(&s.name, v);
                    return Ok(());
                }
            };
            self.assign(dst, Expr::Operand(v));
            return Ok(());
        }
        if place.is_list() {
            let head = head_name(place).unwrap_or_default();
            let items = place.items();
            let (index, target) = match (head.as_str(), items.len()) {
                ("CAR" | "FIRST", 2) => (Operand::Int(0.into()), &items[1]),
                ("SECOND", 2) => (Operand::Int(1.into()), &items[1]),
                ("THIRD", 2) => (Operand::Int(2.into()), &items[1]),
                ("NTH", 3) => {
                    let i = self.expr(&items[1])?;
                    (i.op, &items[2])
                }
                _ => return self.err(place, "only variables and `(car x)`, `(nth i x)` of a variable can be assigned"),
            };
            if target.as_symbol().is_none() {
                return self.err(target, "the list of a `setf` place must be a variable");
            }
            let cur = self.expr(target)?;
            let new = self.call_builtin("set_nth", vec![index, cur.op, v]);
            return self.store(target, new);
        }
        self.err(place, "this place cannot be assigned")
    }

    fn block(&mut self, name: &str, body: impl FnOnce(&mut Self) -> R<Val>) -> R<Val> {
        let result = self.tmp();
        self.assign(result, Expr::Operand(Operand::Bool(false)));
        let end = self.label("endblock");
        self.body.blocks.push(Block { name: name.to_string(), end, result, cleanup_depth: self.body.cleanups.len() });
        let v = body(self);
        self.body.blocks.pop();
        let v = v?;
        self.assign(result, Expr::Operand(v.op));
        self.place_label(end);
        Ok(Val::of(Operand::Var(result)))
    }

    fn return_from(&mut self, f: &Form, name: &str, value: Option<&Form>) -> R<Val> {
        let Some(bi) = self.body.blocks.iter().rposition(|b| b.name == name) else {
            return self.err(f, format!("no enclosing block named `{}`", name.to_lowercase()));
        };
        let v = match value {
            Some(x) => self.expr(x)?,
            None => Val::nil(),
        };
        let (result, end, depth) = {
            let b = &self.body.blocks[bi];
            (b.result, b.end, b.cleanup_depth)
        };
        self.assign(result, Expr::Operand(v.op));
        // Undo the bindings made inside the block, innermost first, without popping them:
        // the code after this jump still needs them for the other paths.
        let pending: Vec<Cleanup> = self.body.cleanups[depth..].to_vec();
        for (i, c) in pending.iter().enumerate().rev() {
            // An `unwind-protect`'s cleanup forms run with only the cleanups outside it.
            let kept = self.body.cleanups.split_off(depth + i);
            self.emit_cleanup(c);
            self.body.cleanups.extend(kept);
        }
        self.goto(end);
        Ok(Val::nil())
    }

    fn dotimes(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let Some((spec, body)) = args.split_first() else { return self.err(f, "`dotimes` needs `(var count)`") };
        let sp = spec.items();
        let (Some(var), Some(count)) = (sp.first().and_then(|v| v.as_symbol()), sp.get(1)) else {
            return self.err(spec, "expected `(var count [result])`");
        };
        let n = self.expr(count)?;
        let n = self.spill(n);
        self.block("NIL", |me| {
            me.scoped(|me| {
                me.bind(&var.name, Operand::Int(0.into()));
                let i = me.var_operand(&var.name);
                let head = me.label("dotimes");
                let done = me.label("enddotimes");
                me.place_label(head);
                let c = me.binop(BinOp::Ge, i, n.op.clone());
                me.if_goto(c, done);
                me.progn(body)?;
                let i2 = me.var_operand(&var.name);
                let next = me.binop(BinOp::Add, i2, Operand::Int(1.into()));
                me.store_var(&var.name, next);
                me.goto(head);
                me.place_label(done);
                me.result_form(sp.get(2))
            })
        })
    }

    fn var_operand(&mut self, lisp: &str) -> Operand {
        match self.lookup(lisp) {
            Some(Binding::Lexical(n) | Binding::Captured(n)) => Operand::Var(n),
            _ => Operand::Var(self.global_name(lisp)),
        }
    }

    fn store_var(&mut self, lisp: &str, v: Operand) {
        let dst = match self.lookup(lisp) {
            Some(Binding::Lexical(n)) => n,
            _ => self.global_name(lisp),
        };
        self.assign(dst, Expr::Operand(v));
    }

    fn dolist(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let Some((spec, body)) = args.split_first() else { return self.err(f, "`dolist` needs `(var list)`") };
        let sp = spec.items();
        let (Some(var), Some(list)) = (sp.first().and_then(|v| v.as_symbol()), sp.get(1)) else {
            return self.err(spec, "expected `(var list [result])`");
        };
        let l = self.expr(list)?;
        let rest = self.tmp();
        self.assign(rest, Expr::Operand(l.op));
        self.block("NIL", |me| {
            me.scoped(|me| {
                me.bind(&var.name, Operand::Bool(false));
                let head = me.label("dolist");
                let done = me.label("enddolist");
                me.place_label(head);
                let empty = me.call_builtin("null", vec![Operand::Var(rest)]);
                me.if_goto(empty, done);
                let x = me.call_builtin("car", vec![Operand::Var(rest)]);
                me.store_var(&var.name, x);
                let tail = me.call_builtin("cdr", vec![Operand::Var(rest)]);
                me.assign(rest, Expr::Operand(tail));
                me.progn(body)?;
                me.goto(head);
                me.place_label(done);
                // The result form sees the variable bound to nil (CLHS `dolist`).
                me.store_var(&var.name, Operand::Bool(false));
                me.result_form(sp.get(2))
            })
        })
    }

    /// `loop`: the simple form (a body repeated until `return`) and the clauses `for … from …
    /// to/below/downto … [by …]`, `for … in …`, `repeat`, `while`, `until`, `do`.
    fn loop_form(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let is_kw = |x: &Form, names: &[&str]| x.as_symbol().is_some_and(|s| names.contains(&s.name.as_str()));
        let simple = args.iter().all(|a| a.is_list());
        self.block("NIL", |me| {
            me.scoped(|me| {
                let head = me.label("loop");
                let done = me.label("endloop");
                if simple {
                    me.place_label(head);
                    me.progn(args)?;
                    me.goto(head);
                    me.place_label(done);
                    return Ok(Val::nil());
                }
                // Parse clauses into (test-and-body code emitters) in order.
                enum Clause {
                    From { var: String, end: Option<(Operand, BinOp)>, step: Operand, down: bool },
                    In { var: String, rest: Name },
                    Repeat { counter: Name },
                    While(Form, bool),
                    Do(Vec<Form>),
                }
                let mut clauses = Vec::new();
                let mut i = 0;
                while i < args.len() {
                    let a = &args[i];
                    if is_kw(a, &["FOR", "AS"]) {
                        let Some(var) = args.get(i + 1).and_then(|v| v.as_symbol()) else {
                            return me.err(a, "expected a variable after `for`");
                        };
                        let Some(kw) = args.get(i + 2) else { return me.err(a, "expected `from` or `in`") };
                        if is_kw(kw, &["IN"]) {
                            let Some(lf) = args.get(i + 3) else { return me.err(kw, "expected a list") };
                            let l = me.expr(lf)?;
                            let rest = me.tmp();
                            me.assign(rest, Expr::Operand(l.op));
                            me.bind(&var.name, Operand::Bool(false));
                            clauses.push(Clause::In { var: var.name.clone(), rest });
                            i += 4;
                        } else if is_kw(kw, &["FROM", "UPFROM", "DOWNFROM"]) {
                            let Some(start) = args.get(i + 3) else { return me.err(kw, "expected a start value") };
                            let s = me.expr(start)?;
                            let s = me.spill_var(s);
                            let mut down = is_kw(kw, &["DOWNFROM"]);
                            let mut end = None;
                            let mut step = Operand::Int(1.into());
                            let mut j = i + 4;
                            loop {
                                match args.get(j) {
                                    Some(k) if is_kw(k, &["TO", "UPTO", "BELOW", "DOWNTO", "ABOVE"]) => {
                                        let Some(ef) = args.get(j + 1) else {
                                            return me.err(k, "expected an end value");
                                        };
                                        let e = me.expr(ef)?;
                                        let e = me.spill(e);
                                        let name = k.as_symbol().map(|s| s.name).unwrap_or_default();
                                        let op = match name.as_str() {
                                            "TO" | "UPTO" => BinOp::Gt,
                                            "BELOW" => BinOp::Ge,
                                            "DOWNTO" => {
                                                down = true;
                                                BinOp::Lt
                                            }
                                            _ => {
                                                down = true;
                                                BinOp::Le
                                            }
                                        };
                                        end = Some((e.op, op));
                                        j += 2;
                                    }
                                    Some(k) if is_kw(k, &["BY"]) => {
                                        let Some(bf) = args.get(j + 1) else { return me.err(k, "expected a step") };
                                        let b = me.expr(bf)?;
                                        step = me.spill(b).op;
                                        j += 2;
                                    }
                                    _ => break,
                                }
                            }
                            me.bind(&var.name, s.op);
                            clauses.push(Clause::From { var: var.name.clone(), end, step, down });
                            i = j;
                        } else {
                            return me.err(kw, "only `for … from …` and `for … in …` are in the verifiable subset");
                        }
                    } else if is_kw(a, &["REPEAT"]) {
                        let Some(nf) = args.get(i + 1) else { return me.err(a, "expected a count") };
                        let n = me.expr(nf)?;
                        let counter = me.tmp();
                        me.assign(counter, Expr::Operand(n.op));
                        clauses.push(Clause::Repeat { counter });
                        i += 2;
                    } else if is_kw(a, &["WHILE", "UNTIL"]) {
                        let Some(c) = args.get(i + 1) else { return me.err(a, "expected a condition") };
                        clauses.push(Clause::While(c.clone(), is_kw(a, &["WHILE"])));
                        i += 2;
                    } else if is_kw(a, &["DO", "DOING"]) {
                        let mut forms = Vec::new();
                        let mut j = i + 1;
                        while let Some(x) = args.get(j) {
                            if !x.is_list() {
                                break;
                            }
                            forms.push(x.clone());
                            j += 1;
                        }
                        clauses.push(Clause::Do(forms));
                        i = j;
                    } else {
                        let what = a.text();
                        return me.err(a, format!("the `loop` clause `{what}` is not in the verifiable subset yet"));
                    }
                }
                me.place_label(head);
                for c in &clauses {
                    match c {
                        Clause::From { var, end: Some((e, op)), .. } => {
                            let x = me.var_operand(var);
                            let t = me.binop(*op, x, e.clone());
                            me.if_goto(t, done);
                        }
                        Clause::From { end: None, .. } => {}
                        Clause::In { var, rest } => {
                            let empty = me.call_builtin("null", vec![Operand::Var(*rest)]);
                            me.if_goto(empty, done);
                            let x = me.call_builtin("car", vec![Operand::Var(*rest)]);
                            me.store_var(var, x);
                        }
                        Clause::Repeat { counter } => {
                            let t = me.binop(BinOp::Le, Operand::Var(*counter), Operand::Int(0.into()));
                            me.if_goto(t, done);
                            let d = me.binop(BinOp::Sub, Operand::Var(*counter), Operand::Int(1.into()));
                            me.assign(*counter, Expr::Operand(d));
                        }
                        Clause::While(cf, is_while) => {
                            let v = me.expr(cf)?;
                            let t = me.truth(v);
                            if *is_while {
                                let nt = me.binop_unary_not(t);
                                me.if_goto(nt, done);
                            } else {
                                me.if_goto(t, done);
                            }
                        }
                        Clause::Do(forms) => {
                            me.progn(forms)?;
                        }
                    }
                }
                for c in &clauses {
                    match c {
                        Clause::From { var, step, down, .. } => {
                            let x = me.var_operand(var);
                            let n = me.binop(if *down { BinOp::Sub } else { BinOp::Add }, x, step.clone());
                            me.store_var(var, n);
                        }
                        Clause::In { rest, .. } => {
                            let tail = me.call_builtin("cdr", vec![Operand::Var(*rest)]);
                            me.assign(*rest, Expr::Operand(tail));
                        }
                        _ => {}
                    }
                }
                me.goto(head);
                me.place_label(done);
                let _ = f;
                Ok(Val::nil())
            })
        })
    }

    fn flet(&mut self, f: &Form, labels: bool, args: &[Form]) -> R<Val> {
        let Some((defs, body)) = args.split_first() else { return self.err(f, "expected function definitions") };
        let defs = defs.items();
        let fn_depth = self.local_fns.len();
        // Lexical variables visible here are captured by value.
        let mut captured: Vec<(String, Name)> = Vec::new();
        for (lisp, b) in &self.body.scopes {
            if let Binding::Lexical(n) = b {
                captured.retain(|(l, _)| l != lisp);
                captured.push((lisp.clone(), *n));
            }
        }
        let mut compiled = Vec::new();
        let mut pending = Vec::new();
        for d in &defs {
            let it = d.items();
            let (Some(name), Some(params)) = (it.first().and_then(|n| n.as_symbol()), it.get(1)) else {
                return self.err(d, "expected `(name (params…) body…)`");
            };
            let ll = match lambda_list(params) {
                Ok(ll) => ll,
                Err((at, m)) => return self.err(&at, m),
            };
            self.counter += 1;
            let ipvl = format!("{}__{}_{}", self.fn_name, names::mangle(&name.name), self.counter);
            let sig = ll.signature(ipvl.clone());
            pending.push((name.name.clone(), sig, ll, it[2..].to_vec(), d.clone()));
        }
        let register = |me: &mut Self, pending: &[(String, Signature, LambdaList, Vec<Form>, Form)]| {
            for (lisp, sig, _, _, _) in pending {
                me.local_fns.push(LocalFn {
                    lisp: lisp.clone(),
                    sig: sig.clone(),
                    captured: captured.iter().map(|c| c.1).collect(),
                });
            }
        };
        if labels {
            register(self, &pending);
        }
        for (lisp, sig, ll, fbody, d) in &pending {
            let loc = Loc { file: self.file, line: 0, col: 0, start: self.rel(d).0, end: self.rel(d).1 };
            let cap: Vec<(String, Name)> = captured.iter().map(|(l, n)| (l.clone(), *n)).collect();
            let func = self.function_body(&sig.ipvl, ll, &cap, fbody, lisp, loc)?;
            compiled.push(func);
        }
        if !labels {
            register(self, &pending);
        }
        self.functions.extend(compiled);
        let v = self.progn(body);
        self.local_fns.truncate(fn_depth);
        v
    }

    fn local_call(&mut self, f: &Form, i: usize, args: &[Form]) -> R<Val> {
        let sig = self.local_fns[i].sig.clone();
        let captured = self.local_fns[i].captured.clone();
        let lisp = self.local_fns[i].lisp.clone();
        let ops = match self.call_args(f, &sig, args)? {
            CallArgs::Ok(mut ops) => {
                ops.extend(captured.into_iter().map(Operand::Var));
                ops
            }
            CallArgs::Mismatch(ops) => mismatched(ops, sig.ipvl_arity() + captured.len()),
        };
        Ok(self.call_user(&sig.ipvl, &lisp, ops))
    }

    /// A call of a user function `ipvl` (the plan's `lisp`), its value in a temporary.
    fn call_user(&mut self, ipvl: &str, lisp: &str, ops: Vec<Operand>) -> Val {
        let t = self.tmp();
        let func = self.name(ipvl);
        self.source(func, lisp);
        self.assign(t, Expr::Call(Call { func, target: None, args: ops }));
        self.after_call();
        Val::of(Operand::Var(t))
    }

    fn call_named(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
        if let Some(i) = self.local_fns.iter().rposition(|l| l.lisp == name) {
            return self.local_call(f, i, args);
        }
        if let Some(v) = self.list_builtin(f, name, args) {
            return v;
        }
        if let Some(v) = self.string_builtin(f, name, args) {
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

    /// List functions and predicates that map onto built-ins.
    fn list_builtin(&mut self, f: &Form, name: &str, args: &[Form]) -> Option<R<Val>> {
        let (builtin, arity, boolean): (&str, Option<usize>, bool) = match name {
            "LIST" => ("list", None, false),
            "CONS" => ("cons", Some(2), false),
            "CAR" | "FIRST" => ("car", Some(1), false),
            "CDR" | "REST" => ("cdr", Some(1), false),
            "NTH" => ("nth", Some(2), false),
            "LENGTH" => ("length", Some(1), false),
            "APPEND" => ("append", None, false),
            "REVERSE" => ("reverse", Some(1), false),
            "EQ" | "EQL" => ("eql", Some(2), true),
            "EQUAL" => ("equal", Some(2), true),
            "LISTP" | "CONSP" => ("listp", Some(1), true),
            "NUMBERP" => ("numberp", Some(1), true),
            "SYMBOLP" => ("symbolp", Some(1), true),
            "STRINGP" => ("stringp", Some(1), true),
            "SECOND" | "THIRD" => {
                let idx = if name == "SECOND" { 1 } else { 2 };
                return Some((|| {
                    let [l] = self.n_args::<1>(f, args)?;
                    let v = self.expr(&l)?;
                    Ok(Val::of(self.call_builtin("nth", vec![Operand::Int(idx.into()), v.op])))
                })());
            }
            "MEMBER" => {
                return Some((|| {
                    // `:test #'equal` (or `eq`/`eql`); the default test is `eql`.
                    let (test, pos) = match args.get(2..) {
                        Some([k, t]) if k.as_symbol().is_some_and(|s| s.keyword && s.name == "TEST") => {
                            let fun = match t.kind() {
                                FormKind::Prefixed(SyntaxKind::FUNCTION | SyntaxKind::QUOTE) => {
                                    t.items().into_iter().next().and_then(|s| s.as_symbol())
                                }
                                _ => None,
                            };
                            match fun.map(|s| s.name).as_deref() {
                                Some("EQUAL") => ("equal", &args[..2]),
                                Some("EQ" | "EQL") => ("eql", &args[..2]),
                                _ => {
                                    return self
                                        .err(t, "`member` with this `:test` is not in the verifiable subset yet")
                                }
                            }
                        }
                        _ => ("eql", args),
                    };
                    let [x, l] = self.n_args::<2>(f, pos)?;
                    let vals = self.args(&[x, l])?;
                    Ok(self.member(vals[0].op.clone(), vals[1].op.clone(), test))
                })());
            }
            _ => return None,
        };
        Some((|| {
            if let Some(n) = arity {
                if args.len() != n {
                    return self.err(
                        f,
                        format!(
                            "`{}` takes {n} argument{}, got {}",
                            name.to_lowercase(),
                            if n == 1 { "" } else { "s" },
                            args.len()
                        ),
                    );
                }
            }
            let vals = self.args(args)?;
            let op = self.call_builtin(builtin, vals.into_iter().map(|v| v.op).collect());
            Ok(Val { op, boolean })
        })())
    }

    /// `(member x l)`: the tail of `l` starting at the first element `eql` to `x`, or nil.
    /// A loop in IPVL, so symbolic comparisons branch like the Lisp code would.
    fn member(&mut self, x: Operand, l: Operand, test: &str) -> Val {
        let rest = self.tmp();
        self.assign(rest, Expr::Operand(l));
        let result = self.tmp();
        self.assign(result, Expr::Operand(Operand::Bool(false)));
        let head = self.label("member");
        let done = self.label("endmember");
        let found = self.label("found");
        self.place_label(head);
        let empty = self.call_builtin("null", vec![Operand::Var(rest)]);
        self.if_goto(empty, done);
        let e = self.call_builtin("car", vec![Operand::Var(rest)]);
        let c = self.call_builtin(test, vec![x, e]);
        self.if_goto(c, found);
        let tail = self.call_builtin("cdr", vec![Operand::Var(rest)]);
        self.assign(rest, Expr::Operand(tail));
        self.goto(head);
        self.place_label(found);
        self.assign(result, Expr::Operand(Operand::Var(rest)));
        self.place_label(done);
        Val::of(Operand::Var(result))
    }

    /// Arithmetic, comparison and numeric predicates; `None` if `name` is none of them.
    fn arith(&mut self, f: &Form, name: &str, args: &[Form]) -> Option<R<Val>> {
        let r = match name {
            "+" | "*" => (|| {
                let vals = self.args(args)?;
                let op = if name == "+" { BinOp::Add } else { BinOp::Mul };
                let unit = Operand::Int(if name == "+" { 0 } else { 1 }.into());
                let mut it = vals.into_iter();
                let mut acc = match it.next() {
                    None => return Ok(Val::of(unit)),
                    // (+ x) is x, but still a number check: x + 0.
                    Some(v) => v.op,
                };
                let mut any = false;
                for v in it {
                    acc = self.binop(op, acc, v.op);
                    any = true;
                }
                if !any {
                    acc = self.binop(op, acc, unit);
                }
                Ok(Val::of(acc))
            })(),
            "-" | "/" => (|| {
                let vals = self.args(args)?;
                let op = if name == "-" { BinOp::Sub } else { BinOp::Div };
                match vals.len() {
                    0 => self.err(f, format!("`{}` needs at least one argument", name)),
                    1 => {
                        let unit = Operand::Int(if name == "-" { 0 } else { 1 }.into());
                        Ok(Val::of(self.binop(op, unit, vals[0].op.clone())))
                    }
                    _ => {
                        let mut acc = vals[0].op.clone();
                        for v in &vals[1..] {
                            acc = self.binop(op, acc, v.op.clone());
                        }
                        Ok(Val::of(acc))
                    }
                }
            })(),
            "1+" | "1-" => (|| {
                let [x] = self.n_args::<1>(f, args)?;
                let v = self.expr(&x)?;
                let op = if name == "1+" { BinOp::Add } else { BinOp::Sub };
                Ok(Val::of(self.binop(op, v.op, Operand::Int(1.into()))))
            })(),
            "MOD" | "FLOOR" | "REM" | "TRUNCATE" => (|| {
                let vals = self.args(args)?;
                let (a, b) = match (name, vals.len()) {
                    (_, 2) => (vals[0].op.clone(), vals[1].op.clone()),
                    ("FLOOR" | "TRUNCATE", 1) => (vals[0].op.clone(), Operand::Int(1.into())),
                    _ => return self.err(f, format!("`{}` takes 2 arguments", name.to_lowercase())),
                };
                Ok(Val::of(match name {
                    "MOD" => self.binop(BinOp::Mod, a, b),
                    "FLOOR" => self.binop(BinOp::IntDiv, a, b),
                    "REM" => self.call_builtin("rem", vec![a, b]),
                    _ => self.call_builtin("truncate", vec![a, b]),
                }))
            })(),
            "MIN" | "MAX" | "ABS" => (|| {
                let vals = self.args(args)?;
                if vals.is_empty() || (name == "ABS" && vals.len() != 1) {
                    return self.err(f, format!("wrong number of arguments to `{}`", name.to_lowercase()));
                }
                Ok(Val::of(self.call_builtin(&name.to_lowercase(), vals.into_iter().map(|v| v.op).collect())))
            })(),
            "=" | "/=" | "<" | ">" | "<=" | ">=" => (|| {
                let vals = self.args(args)?;
                if vals.is_empty() {
                    return self.err(f, format!("`{}` needs at least one argument", name));
                }
                let vals = if matches!(name, "=" | "/=") { self.numbers(name, vals) } else { vals };
                let op = match name {
                    "=" => BinOp::Eq,
                    "/=" => BinOp::Ne,
                    "<" => BinOp::Lt,
                    ">" => BinOp::Gt,
                    "<=" => BinOp::Le,
                    _ => BinOp::Ge,
                };
                if vals.len() == 1 {
                    // (< x) is true for any number; keep the number check.
                    let t = self.binop(BinOp::Eq, vals[0].op.clone(), vals[0].op.clone());
                    return Ok(Val::bool(t));
                }
                let pairs: Vec<(usize, usize)> = if op == BinOp::Ne {
                    (0..vals.len()).flat_map(|i| ((i + 1)..vals.len()).map(move |j| (i, j))).collect()
                } else {
                    (0..vals.len() - 1).map(|i| (i, i + 1)).collect()
                };
                let mut acc: Option<Operand> = None;
                for (i, j) in pairs {
                    let c = self.binop(op, vals[i].op.clone(), vals[j].op.clone());
                    acc = Some(match acc {
                        None => c,
                        Some(a) => self.binop(BinOp::And, a, c),
                    });
                }
                Ok(Val::bool(acc.unwrap_or(Operand::Bool(true))))
            })(),
            "ZEROP" | "PLUSP" | "MINUSP" | "EVENP" | "ODDP" => (|| {
                let [x] = self.n_args::<1>(f, args)?;
                let v = self.expr(&x)?;
                let v = match name {
                    "ZEROP" => self.numbers("zerop", vec![v]).remove(0),
                    "EVENP" | "ODDP" => {
                        let op = Operand::Str(Arc::from(name.to_lowercase().as_str()));
                        Val::of(self.call_builtin("check_integer", vec![v.op, op]))
                    }
                    _ => v,
                };
                let zero = Operand::Int(0.into());
                let t = match name {
                    "ZEROP" => self.binop(BinOp::Eq, v.op, zero),
                    "PLUSP" => self.binop(BinOp::Gt, v.op, zero),
                    "MINUSP" => self.binop(BinOp::Lt, v.op, zero),
                    _ => {
                        let m = self.binop(BinOp::Mod, v.op, Operand::Int(2.into()));
                        let want = if name == "EVENP" { 0 } else { 1 };
                        self.binop(BinOp::Eq, m, Operand::Int(want.into()))
                    }
                };
                Ok(Val::bool(t))
            })(),
            _ => return None,
        };
        Some(r)
    }

    /// `vals`, each checked to be a number (IPVL's `=` is structural; Lisp's `=` and `zerop`
    /// signal a type error on anything else). Numeric literals need no check.
    fn numbers(&mut self, op: &str, vals: Vec<Val>) -> Vec<Val> {
        vals.into_iter()
            .map(|v| match v.op {
                Operand::Int(_) | Operand::Real(_) => v,
                _ => Val::of(self.call_builtin("check_number", vec![v.op, Operand::Str(Arc::from(op))])),
            })
            .collect()
    }

    fn assert_form(&mut self, f: &Form, args: &[Form]) -> R<Val> {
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
    fn sym_form(&mut self, f: &Form, name: &str, args: &[Form]) -> R<Val> {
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

/// A Boolean combination that can be evaluated without branching: `and`, `or`, `not`, `null`
/// over comparisons (`= /= < > <= >= eq eql equal`) of variables, literals and `+ - * 1+ 1-`
/// of those, and `t`/`nil`.
fn pure_bool(f: &Form) -> bool {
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

fn pure_num(f: &Form) -> bool {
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

fn pure_const(f: &Form) -> bool {
    match f.kind() {
        FormKind::Atom(Atom::Symbol(s)) => s.keyword || s.name == "T" || s.name == "NIL",
        FormKind::Str(_) => true,
        FormKind::Prefixed(SyntaxKind::QUOTE) => f.items().first().is_some_and(|q| q.as_symbol().is_some()),
        _ => false,
    }
}

/// The variables of a pure Boolean form that appear where a non-number would be an error:
/// operands of ordering comparisons and of arithmetic.
fn numeric_vars(f: &Form, numeric: bool, out: &mut Vec<Form>) {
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

/// The arguments of a call that cannot match its callee's lambda list, made sure not to match
/// its IPVL arity either, so that the call is an `arity` violation when it runs.
fn mismatched(mut ops: Vec<Operand>, ipvl_arity: usize) -> Vec<Operand> {
    if ops.len() == ipvl_arity {
        ops.push(Operand::Bool(false));
    }
    ops
}

/// Collapses white space so a form's text fits in a one-line message.
fn squeeze(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Resolves `If`/`Goto` targets to the index of their label in `code`.
pub fn resolve_labels(code: &mut [Instr]) -> Result<(), ()> {
    let mut at = FxHashMap::default();
    for (i, ins) in code.iter().enumerate() {
        if let InstrKind::Label(l) = ins.kind {
            at.insert(l, i);
        }
    }
    for ins in code.iter_mut() {
        match &mut ins.kind {
            InstrKind::If { label, target, .. } | InstrKind::Goto { label, target } => {
                *target = *at.get(label).ok_or(())?;
            }
            _ => {}
        }
    }
    Ok(())
}
