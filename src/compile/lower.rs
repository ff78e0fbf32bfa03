//! One top-level Lisp form → an IPVL fragment (paper §III-C2: linearisation). Expressions
//! compile to instructions that leave their value in an operand (a literal or a variable);
//! `let` scopes end with `unlet` at top level (as in Listing 7); a function declares its locals
//! in a prologue (assembly keeps the declarations of names the top level binds), and its
//! temporaries are named apart from top-level ones, so a callee never writes a caller's
//! variables through IPVL's fall-back to top-level bindings.

mod annotations;
mod arith;
mod arity;
mod bindings;
mod calls;
mod captures;
mod cells;
mod chars;
mod control;
mod definitions;
mod failures;
mod lambda;
mod lists;
mod loop_clauses;
mod loops;
mod par;
use par::BETWEEN;
mod quote;
mod special;
mod strings;
mod undeclared;

use control::pure_bool;

use super::forms;
use super::names;
use super::subset;
use super::Severity;
use crate::diag::TextRange;
use crate::ipvl::{BinOp, Call, Expr, Function, Instr, InstrKind, Name, Operand, SymType, UnOp};
pub use crate::syntax::ast::head_name;
use crate::syntax::{Atom, Form, FormKind, SyntaxKind};
use lambda::CallArgs;
pub use lambda::{lambda_list, LambdaList};
use num::{BigInt, BigRational, One, Signed, Zero};
use rustc_hash::{FxHashMap, FxHashSet};
use std::sync::Arc;

#[path = "control_flow.rs"]
mod control_flow;
#[path = "designators.rs"]
mod designators;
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
    /// Globals some `defvar` defines: whether one is bound is tracked at run time (a
    /// `defvar` assigns only an unbound variable; `(defvar x)` leaves it unbound).
    pub defvars: FxHashSet<String>,
    /// `defconstant`s: assigning or binding one is a compile error, as in SBCL.
    pub constants: FxHashSet<String>,
    pub functions: FxHashMap<String, Signature>,
    /// `--set` overrides: Lisp name (`*WORLD-SIZE*`) → value form text.
    pub overrides: FxHashMap<String, String>,
    /// Whether any form mentions `throw` (then calls test for a throw in flight).
    pub throws: bool,
    /// Whether any form establishes a failure handler (`with-failure-handling`,
    /// `try-in-order`, `try-all`): then `fail` and `error` throw when one is active.
    pub handles: bool,
    /// Whether any form mentions `par`, `pursue`, `try-all`, `top-level` or a CRAM function
    /// definition: then special bindings are counted, as CRAM's threads (branches, those
    /// bodies) do not share them (`lower/par.rs`).
    pub par: bool,
    /// The plan's `define-condition`s.
    pub conditions: super::conditions::Conditions,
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

/// A byte range relative to the start of the top-level form being compiled. Fragments hold
/// these, not absolute positions, so that a form that only moved in its file is reused from
/// the cache; assembly makes them absolute ([`crate::ipvl::Loc`], [`crate::diag::Diagnostic`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct FormSpan {
    pub start: u32,
    pub end: u32,
}

impl FormSpan {
    /// The byte range in the file of a form starting at `base`.
    pub fn absolute(self, base: u32) -> TextRange {
        crate::diag::range(base + self.start, base + self.end)
    }
}

/// A diagnostic of a fragment, at a span of its form; assembly makes it a `Diagnostic`.
#[derive(Clone, Debug, PartialEq)]
pub struct FragDiag {
    pub span: FormSpan,
    pub severity: Severity,
    pub message: String,
}

/// A compiled top-level form. Names index `names`; positions are [`FormSpan`]s, relative to
/// the form's start (assembly makes them `Loc`s with file, line and column), so the fragment
/// stays valid when the form moves in its file.
#[derive(Debug, Default)]
pub struct Frag {
    pub names: Vec<Arc<str>>,
    pub top: Vec<Instr<FormSpan>>,
    pub functions: Vec<Function<FormSpan>>,
    /// For each function, how many instructions at its start are the prologue declaring its
    /// locals (assembly drops those a top-level binding cannot shadow).
    pub prologues: Vec<usize>,
    pub diags: Vec<FragDiag>,
    pub failed: bool,
    /// The index in `functions` of the function a top-level `defun` defines.
    pub defun: Option<usize>,
    /// IPVL names that stand for a name of the plan (globals, functions), with that name as
    /// the plan spells it: messages show it instead of the IPVL name.
    pub sources: Vec<(Name, Arc<str>)>,
    /// (value, assigned-flag) of each undeclared global the form reads or assigns: assembly
    /// binds them at the start of the program (see `undeclared.rs`).
    pub undeclared: Vec<(Name, Name)>,
    /// Globals assembly binds to `nil` at the start of the program: the lists holding shared
    /// cells (`lower/cells.rs`) and the flag that a plan (`top-level`) runs (`lower/par.rs`).
    pub nil_globals: Vec<Name>,
}

#[derive(Clone)]
enum Binding {
    Lexical(Name),
    /// A variable of an enclosing function, passed by value into a lifted local function:
    /// it can be read, not assigned.
    Captured(Name),
    /// A variable some local function or branch assigns: element `r` (a lexical holding
    /// the index) of the global list `store` (see `lower/cells.rs`).
    Cell {
        r: Name,
        store: Name,
    },
    Special,
}

struct Block {
    name: String,
    end: Name,
    result: Name,
    cleanup_depth: usize,
    /// The throw tag a local function's `return-from` to this block throws (only blocks
    /// around an `flet`/`labels` have one; see `lower/control.rs`).
    tag: Option<Arc<str>>,
}

#[derive(Clone)]
enum Cleanup {
    Unlet(Name),
    Restore {
        global: Name,
        saved: Name,
    },
    /// An `unwind-protect`: its cleanup forms are lowered once, at `label`; an exit through
    /// it stores which exit it is in `selector` and jumps there (see `control_flow`). `slot`
    /// indexes `Body::unwind_exits`, the `return-from`s through it.
    Forms {
        label: Name,
        selector: Name,
        slot: usize,
    },
}

#[derive(Clone)]
struct LocalFn {
    lisp: String,
    sig: Signature,
    /// Its index in `Lower::lifted` (its captured variables, `lower/captures.rs`).
    id: usize,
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
    code: Vec<Instr<FormSpan>>,
    in_fn: bool,
    /// The body of a `par`/`pursue`/`try-all` branch (a thread in CRAM): a throw no catch of
    /// the branch takes is an error here, not a throw to the spawner (`control_flow.rs`).
    branch: bool,
    /// The body of a `def-cram-function` or `def-top-level-cram-function` (a thread in CRAM).
    cram_fn: bool,
    /// Blocks below this index in `blocks` are outside the CRAM thread running here (a
    /// `top-level`'s body, a `def-cram-function`'s): a `return-from` to one is an error.
    block_barrier: usize,
    /// The labels of the handlers in `handlers` that are edges of CRAM threads compiled in
    /// place (`control_flow.rs`).
    thread_edges: Vec<Name>,
    scopes: Vec<(String, Binding)>,
    blocks: Vec<Block>,
    cleanups: Vec<Cleanup>,
    locals: Vec<Name>,
    handlers: Vec<control_flow::Handler>,
    /// For each `unwind-protect` of the body, the blocks (indices in `blocks`) that a
    /// `return-from` through it leaves to; its selector value for entry `k` is `k + 2`.
    unwind_exits: Vec<Vec<usize>>,
    /// The lifted function this is the body of (`Lower::lifted`).
    lifted: Option<usize>,
    /// Calls of lifted functions: (index in `code`, callee in `Lower::lifted`).
    calls: Vec<(usize, usize)>,
}

pub struct Lower<'g> {
    g: &'g Globals,
    base: u32,
    names: Vec<Arc<str>>,
    name_map: FxHashMap<String, Name>,
    body: Body,
    used: FxHashSet<String>,
    counter: usize,
    span: (u32, u32),
    local_fns: Vec<LocalFn>,
    functions: Vec<(Function<FormSpan>, usize)>,
    diags: Vec<FragDiag>,
    /// The IPVL name of the function being compiled (for lifted local functions).
    fn_name: String,
    sources: FxHashMap<Name, Arc<str>>,
    undeclared: Vec<(Name, Name)>,
    defun: Option<usize>,
    /// Blocks of the enclosing bodies, visible to the local function being compiled:
    /// (name, throw tag), innermost last.
    outer_blocks: Vec<(String, Arc<str>)>,
    /// The count forms of the retry counters in scope (`reset-counter` evaluates them again).
    counter_inits: Vec<(String, Form)>,
    /// Names whose lexical bindings are cells, and what names the cell stores of this form
    /// (see `lower/cells.rs`); the globals to bind to `nil` at the start (`Frag::nil_globals`).
    cells: FxHashSet<String>,
    cell_prefix: String,
    nil_globals: Vec<Name>,
    /// Cell references (lexicals and the parameters they are passed in) → their store.
    cell_of: FxHashMap<Name, Name>,
    /// The function body about to be compiled is a `def-top-level-cram-function`'s.
    plan_entry: bool,
    /// The lifted functions (local functions, branches) and the calls of them in finished
    /// function bodies, whose captured variables `finish` adds (`lower/captures.rs`).
    lifted: Vec<captures::Lifted>,
    lifted_calls: Vec<captures::LiftedCall>,
    /// Set while the eager branch of a pure Boolean form is compiled, whose numeric operands
    /// are known to be numbers (`control.rs`, `eager_bool`): `=` needs no `check_number`.
    numbers_known: bool,
    /// The function body about to be compiled runs in a thread of its own in CRAM
    /// (`def-cram-function`, `def-top-level-cram-function`; `lower/par.rs`).
    thread_entry: bool,
}

impl<'g> Lower<'g> {
    /// `base` is the form's start offset; `prefix` names the top level in the names of
    /// lifted local functions (stable for the form's text, so fragments stay cacheable).
    pub fn new(g: &'g Globals, base: u32, prefix: &str) -> Self {
        Lower {
            g,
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
            outer_blocks: Vec::new(),
            counter_inits: Vec::new(),
            cells: FxHashSet::default(),
            cell_prefix: prefix.to_string(),
            nil_globals: Vec::new(),
            cell_of: FxHashMap::default(),
            plan_entry: false,
            lifted: Vec::new(),
            lifted_calls: Vec::new(),
            numbers_known: false,
            thread_entry: false,
        }
    }

    pub fn finish(mut self, failed: bool) -> Frag {
        let mut top = std::mem::take(&mut self.body.code);
        if resolve_labels(&mut top).is_err() && !failed {
            self.diag(Severity::Error, self.span, "internal: unresolved label".into());
        }
        self.resolve_captures(&mut top, failed);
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
            nil_globals: self.nil_globals,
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
        self.diags.push(FragDiag { span: FormSpan { start: range.0, end: range.1 }, severity, message });
    }

    fn err<T>(&mut self, f: &Form, msg: impl Into<String>) -> R<T> {
        let r = self.rel(f);
        self.diag(Severity::Error, r, msg.into());
        Err(())
    }

    /// The span of the form being compiled.
    fn form_span(&self) -> FormSpan {
        FormSpan { start: self.span.0, end: self.span.1 }
    }

    fn emit(&mut self, kind: InstrKind) {
        let loc = self.form_span();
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

    pub(super) fn real_operand(&mut self, r: &BigRational) -> Operand {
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

    fn progn(&mut self, forms: &[Form]) -> R<Val> {
        Ok(self.each(forms, false)?.pop().unwrap_or_else(Val::nil))
    }

    fn expr(&mut self, f: &Form) -> R<Val> {
        self.with_span(f, |me| me.expr_inner(f))
    }

    fn expr_inner(&mut self, f: &Form) -> R<Val> {
        match f.kind() {
            FormKind::Atom(Atom::Int(i)) => Ok(Val::of(Operand::Int(i))),
            FormKind::Atom(Atom::Ratio(r)) => Ok(Val::of(self.real_operand(&r))),
            FormKind::Atom(Atom::Float(r)) => {
                let text = f.text().to_string();
                match float_literal(&r, &text) {
                    Ok(op) => Ok(Val::of(op)),
                    Err(msg) => self.err(f, msg),
                }
            }
            FormKind::Str(s) => Ok(Val::of(Operand::Str(Arc::from(s.as_str())))),
            FormKind::Char(c) => Ok(self.char_literal(c)),
            FormKind::Atom(Atom::Symbol(s)) => {
                if s.keyword {
                    return Ok(Val::of(self.symbol_value(&format!(":{}", s.name))));
                }
                if let Err(m) = crate::compile::packages::plan_symbol(&s) {
                    return self.err(f, m);
                }
                match s.name.as_str() {
                    "T" => return Ok(Val::of(Operand::Bool(true))),
                    "NIL" => return Ok(Val::nil()),
                    _ => {}
                }
                if let Some(i) = super::cl_vars::int_constant(&s) {
                    return Ok(Val::of(Operand::Int(i.into())));
                }
                match self.lookup(&s.name) {
                    Some(Binding::Lexical(n) | Binding::Captured(n)) => Ok(Val::of(Operand::Var(n))),
                    Some(Binding::Cell { r, store }) => Ok(Val::of(self.read_cell(r, store))),
                    Some(Binding::Special) | None => {
                        if !self.g.specials.contains(&s.name) && self.lookup(&s.name).is_none() {
                            let r = self.rel(f);
                            self.diag(Severity::Warning, r, format!("undefined variable `{}`", s.name.to_lowercase()));
                            return Ok(self.read_undeclared(&s.name));
                        }
                        if self.g.defvars.contains(&s.name) {
                            // Bound only once a `defvar` (or an assignment) gave it a value.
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
            FormKind::Error if f.syntax_kind() == SyntaxKind::CHAR => self.err(
                f,
                format!("the character `{}` is not known here (Unicode character names are not in the verifiable subset; write `#\\U+hex`)", f.text()),
            ),
            FormKind::Error => self.err(f, "this does not read as a Lisp form"),
            FormKind::List => {
                if f.is_unclosed() {
                    return self.err(f, "this list has no closing `)`");
                }
                self.list_form(f)
            }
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
        if let Some(v) = self.wrong_builtin_arity(f, &name, args) {
            return v;
        }
        if let Some(h) = special::handler(&name) {
            return h(self, f, &name, args);
        }
        if let Some(c) = forms::class(&name) {
            return self.err(f, forms::nested_error(c, &name));
        }
        if subset::UNSUPPORTED_CPL.contains(&name.as_str()) {
            return self.err(f, format!("`{}` is not in the verifiable subset yet", name.to_lowercase()));
        }
        if let Some(v) = self.arith(f, &name, args) {
            return v;
        }
        if let Some(v) = self.condition_reader(f, &name, args) {
            return v;
        }
        self.call_named(f, &name, args)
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
}

/// Resolves `If`/`Goto` targets to the index of their label in `code`.
pub fn resolve_labels(code: &mut [Instr<FormSpan>]) -> Result<(), ()> {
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

/// The float a literal denotes: its decimal value converted to its format as SBCL's reader
/// converts it (`floats::from_rational`: the nearest binary value but for some values just
/// above a tie; `0.1` is 13421773/134217728). SBCL's reader signals a
/// `reader-error` past the greatest float; below the least normal one its value is not
/// always the nearest (it reads `1e-45` and even `1.4e-45` as `0.0`), and seecer has no
/// `-0.0`: errors; but under half the least subnormal value (`1e-99999`, `1d-400`) SBCL's
/// reader gives `0.0` as correct rounding does, so seecer reads those as `0.0` too.
pub(super) fn float_literal(r: &BigRational, text: &str) -> Result<Operand, String> {
    use crate::engine::floats::{from_rational, params, Rounded};
    let f = float_format(text);
    let (p, emin, _) = params(f);
    let half_least = BigRational::new(BigInt::one(), BigInt::one() << ((p as i64 - emin) as usize));
    let r = &if !r.is_zero() && r.abs() < half_least { BigRational::zero() } else { r.clone() };
    match from_rational(r, f) {
        Rounded::Overflow => Err(format!("reader-error: the float `{text}` is too large (SBCL's floating-point-overflow)")),
        Rounded::Finite { tiny: true, .. } if !r.is_zero() => Err(format!(
            "the float `{text}` is below the least normal float, where SBCL's reader does not give the nearest binary value: not in the verifiable subset"
        )),
        Rounded::Finite { value, .. } if value.is_zero() && text.trim_start().starts_with('-') => {
            Err(format!("the float `{text}` is -0.0: seecer does not model negative zero"))
        }
        Rounded::Finite { value, .. } => Ok(Operand::Float(value, f)),
    }
}

/// The format of a float literal, from its exponent marker as SBCL reads it (with
/// `*read-default-float-format*` `single-float`): `d` and `l` make a double float; `e`, `f`,
/// `s` or none a single one.
pub(super) fn float_format(text: &str) -> crate::ipvl::FloatFormat {
    match text.bytes().find(|b| b.is_ascii_alphabetic()) {
        Some(b'd' | b'D' | b'l' | b'L') => crate::ipvl::FloatFormat::Double,
        _ => crate::ipvl::FloatFormat::Single,
    }
}
