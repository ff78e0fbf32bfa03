//! The Z3 backend. Z3's types are bound to the thread that made them, so this is the only
//! module that touches them: terms are translated here on demand (with a cache), and models
//! come back as plain [`Model`]s.
//!
//! Incrementality: the solver keeps the constraints of the last query's path condition
//! asserted, one push level each. A new query pops back to the longest common prefix and
//! pushes the rest, so along a depth-first search each constraint is asserted once. The query
//! itself is passed as an assumption of `check`, not pushed: on the column-wise plan with 5
//! pits this was 28 % faster (5×5: 22.2 s → 15.9 s).

use super::{PathCond, SatResult, Solver, SolverStats};
use crate::cancel::CancelToken;
use crate::term::{Const, Kind, Model, Op, Sort, Term};
use num::{BigInt, BigRational};
use rustc_hash::{FxHashMap, FxHashSet};
use std::ffi::CStr;
use std::ptr::NonNull;
use std::sync::Arc;
use std::time::Instant;
use z3::ast::{Ast, Bool, Int, Real, String as ZStr};

#[derive(Clone)]
enum Z {
    B(Bool),
    I(Int),
    R(Real),
    S(ZStr),
}

impl Z {
    fn sort(&self) -> Sort {
        match self {
            Z::B(_) => Sort::Bool,
            Z::I(_) => Sort::Int,
            Z::R(_) => Sort::Real,
            Z::S(_) => Sort::Str,
        }
    }
}

struct SendCtx(NonNull<z3_sys::_Z3_context>);
// SAFETY: Z3_interrupt is documented as callable from any thread; the hook is unregistered
// (under the token's lock) before the context can be dropped.
unsafe impl Send for SendCtx {}

impl SendCtx {
    fn interrupt(&self) {
        unsafe { z3_sys::Z3_interrupt(self.0) }
    }
}

pub struct Z3Solver {
    ctx: z3::Context,
    solver: z3::Solver,
    /// Translated terms. The term is kept alive with its translation so that hash-consing
    /// hands out the same id (and so hits this cache) when the term is built again.
    cache: FxHashMap<u64, (Term, Z)>,
    /// Every variable Z3 has seen, by name: the model reports a value for each.
    vars: FxHashMap<Arc<str>, Z>,
    /// The number the next new variable gets as its Z3 symbol.
    next_sym: u32,
    /// Ids of terms that have no faithful translation (an operator applied to sorts Z3 has no
    /// meaning for, or a string character past Z3's range), and of every term above one. A
    /// query that involves one is answered `Unknown`: a stand-in `false` could make a real
    /// violation look unsatisfiable.
    poisoned: FxHashSet<u64>,
    /// Term ids of the constraints asserted, one per push level.
    stack: Vec<u64>,
    /// With cores: each level's constraint is asserted as `lit ⇒ c` and `lit` is passed as an
    /// assumption, so an `unsat` answer names the constraints it needed.
    cores: bool,
    lits: Vec<Bool>,
    core: Option<Vec<u64>>,
    cancel: CancelToken,
    slot: usize,
    stats: SolverStats,
    /// On the finite-domain path: `solver` is configured for linear integer arithmetic.
    lia: bool,
    /// A term outside linear integer arithmetic has been translated.
    outside_lia: bool,
}

/// The finite-domain path (issue 11): a solver for the logic QF_LIA with Z3's older simplex
/// arithmetic (`arith.solver=2`). The plans' queries are over a few bounded integer syms
/// (coordinates, indices) compared with constants and with each other; on Column-wise 5×5
/// with 5 pits this configuration spends 2.5–3× less time in Z3 than the default one (see
/// docs/benchmarks.md). It is only a configuration: every answer is still Z3's, sound for any
/// formula; `leave_lia` leaves it when a term is not linear integer arithmetic or an answer
/// is `unknown`, so no verdict can change.
fn lia_solver() -> z3::Solver {
    let s = z3::Solver::new_for_logic("QF_LIA").unwrap_or_default();
    let mut p = z3::Params::new();
    p.set_u32("arith.solver", 2);
    p.set_u32("timeout", query_timeout_ms());
    s.set_params(&p);
    s
}

/// The general solver, with the per-query bound.
fn general_solver() -> z3::Solver {
    let s = z3::Solver::new();
    let mut p = z3::Params::new();
    p.set_u32("timeout", query_timeout_ms());
    s.set_params(&p);
    s
}

/// How long Z3 may spend on one query: 30 s, or `SEECER_QUERY_TIMEOUT_MS`. Nonlinear integer
/// arithmetic (`(* n n)` of a sym) is undecidable and Z3 may never answer (hunt7 006: a plan
/// SBCL checks in 3 s ran for 400 s with growing memory); past the bound the query is
/// `unknown` and so is the verdict, with the reason, instead of a run that never ends.
fn query_timeout_ms() -> u32 {
    std::env::var("SEECER_QUERY_TIMEOUT_MS").ok().and_then(|s| s.parse().ok()).unwrap_or(30_000)
}

/// Whether `t`'s own operator leaves linear integer arithmetic (its arguments are checked
/// when they are translated): reals, strings, a product of two non-constants, a division.
fn outside_lia(t: &Term) -> bool {
    if matches!(t.sort(), Sort::Real | Sort::Str) {
        return true;
    }
    match t.kind() {
        Kind::App(Op::Mul, a) => !a.iter().any(Term::is_const),
        Kind::App(Op::FloorDiv | Op::FloorMod, a) => !a.get(1).is_some_and(Term::is_const),
        Kind::App(op, a) => {
            matches!(op, Op::Div | Op::ToReal | Op::Floor | Op::StrLen | Op::StrLt | Op::StrPrefix)
                || a.iter().any(|x| matches!(x.sort(), Sort::Real | Sort::Str))
        }
        _ => false,
    }
}

impl Z3Solver {
    pub fn new(cancel: &CancelToken) -> Z3Solver {
        Z3Solver::with_cores(cancel, false)
    }

    /// `cores`: track constraints so that [`Solver::take_core`] answers after `unsat`.
    pub fn with_cores(cancel: &CancelToken, cores: bool) -> Z3Solver {
        Z3Solver::with_options(cancel, cores, false)
    }

    /// `lia`: start on the finite-domain path (see [`lia_solver`]); the solver leaves it for
    /// good at the first term outside linear integer arithmetic, or the first `unknown`.
    pub fn with_options(cancel: &CancelToken, cores: bool, lia: bool) -> Z3Solver {
        let ctx = z3::Context::thread_local();
        let raw = SendCtx(ctx.get_z3_context());
        let slot = cancel.register(Box::new(move || raw.interrupt()));
        let solver = if lia { lia_solver() } else { general_solver() };
        Z3Solver {
            solver,
            ctx,
            cache: FxHashMap::default(),
            vars: FxHashMap::default(),
            next_sym: 0,
            poisoned: FxHashSet::default(),
            stack: Vec::new(),
            cores,
            lits: Vec::new(),
            core: None,
            cancel: cancel.clone(),
            slot,
            stats: SolverStats::default(),
            lia,
            outside_lia: false,
        }
    }

    /// Whether queries still go to the linear-integer configuration.
    pub fn on_lia_path(&self) -> bool {
        self.lia
    }

    /// Leaves the finite-domain path: a general solver, with nothing asserted (the next
    /// query asserts its whole path condition again). Translations stay valid (one context).
    fn leave_lia(&mut self) {
        self.lia = false;
        self.solver = general_solver();
        self.stack.clear();
        self.lits.clear();
    }

    /// Translates `t` (and every subterm not yet in the cache), children first with an
    /// explicit stack: a term a million nodes deep needs no deep native stack.
    fn tr(&mut self, t: &Term) -> Z {
        let mut stack: Vec<Term> = vec![t.clone()];
        while let Some(x) = stack.last().cloned() {
            if self.cache.contains_key(&x.id()) {
                stack.pop();
                continue;
            }
            let z = match x.kind() {
                Kind::Const(c) => match c {
                    Const::Bool(b) => Z::B(Bool::from_bool(*b)),
                    Const::Int(i) => Z::I(Int::from_big_int(i)),
                    Const::Real(r) => Z::R(Real::from_big_rational(r)),
                    Const::Str(s) => match z3_string(s) {
                        Some(z) => Z::S(z),
                        None => {
                            self.poisoned.insert(x.id());
                            Z::S(ZStr::from(""))
                        }
                    },
                },
                Kind::Var(name) => {
                    // Z3 gets a number, not the plan's name: a name with a NUL byte, or an
                    // empty one, is no Z3 symbol (the crate panics), and the model is read
                    // back through `vars` anyway.
                    // A name seen before (its term rebuilt after it was dropped) is the same
                    // constant; a new one gets the next number.
                    let seen = self.vars.get(name).filter(|z| z.sort() == x.sort()).cloned();
                    let sym = z3::Symbol::Int(self.next_sym);
                    let z = match (seen, x.sort()) {
                        (Some(z), _) => z,
                        (None, Sort::Bool) => Z::B(Bool::new_const(sym)),
                        (None, Sort::Int) => Z::I(Int::new_const(sym)),
                        (None, Sort::Real) => Z::R(Real::new_const(sym)),
                        (None, Sort::Str) => Z::S(ZStr::new_const(sym)),
                    };
                    self.next_sym += 1;
                    self.vars.insert(name.clone(), z.clone());
                    z
                }
                Kind::App(op, args) => {
                    let before = stack.len();
                    stack.extend(args.iter().filter(|a| !self.cache.contains_key(&a.id())).cloned());
                    if stack.len() > before {
                        continue;
                    }
                    let a: Vec<Z> = args.iter().filter_map(|a| self.cache.get(&a.id()).map(|e| e.1.clone())).collect();
                    let bad_arg = args.iter().any(|a| self.poisoned.contains(&a.id()));
                    match app(*op, &a) {
                        Some(z) if !bad_arg => z,
                        z => {
                            self.poisoned.insert(x.id());
                            z.unwrap_or_else(|| Z::B(Bool::from_bool(false)))
                        }
                    }
                }
            };
            if !self.outside_lia && outside_lia(&x) {
                self.outside_lia = true;
            }
            self.cache.insert(x.id(), (x.clone(), z));
            stack.pop();
        }
        match self.cache.get(&t.id()) {
            Some((_, z)) => z.clone(),
            None => Z::B(Bool::from_bool(false)),
        }
    }

    fn tr_bool(&mut self, t: &Term) -> Bool {
        match self.tr(t) {
            Z::B(b) => b,
            _ => {
                self.poisoned.insert(t.id());
                Bool::from_bool(false)
            }
        }
    }

    fn model(&self, m: &z3::Model) -> Option<Model> {
        let mut out = Model::default();
        let raw = self.ctx.get_z3_context();
        for (name, z) in &self.vars {
            let c = match z {
                Z::B(b) => Const::Bool(m.eval(b, true)?.as_bool()?),
                Z::I(i) => {
                    let v = m.eval(i, true)?;
                    Const::Int(numeral(raw, v.get_z3_ast())?.parse::<BigInt>().ok()?)
                }
                Z::R(r) => {
                    let v = m.eval(r, true)?;
                    Const::Real(parse_rational(&numeral(raw, v.get_z3_ast())?)?)
                }
                Z::S(s) => Const::Str(Arc::from(model_string(m, s)?.as_str())),
            };
            out.values.insert(name.clone(), c);
        }
        Some(out)
    }
}

fn numeral(ctx: NonNull<z3_sys::_Z3_context>, a: z3_sys::Z3_ast) -> Option<String> {
    unsafe {
        if !z3_sys::Z3_is_numeral_ast(ctx, a) {
            return None;
        }
        let p = z3_sys::Z3_get_numeral_string(ctx, a);
        if p.is_null() {
            return None;
        }
        Some(CStr::from_ptr(p).to_string_lossy().into_owned())
    }
}

fn parse_rational(s: &str) -> Option<BigRational> {
    match s.split_once('/') {
        Some((n, d)) => {
            let d: BigInt = d.trim().parse().ok()?;
            if d == BigInt::from(0) {
                return None;
            }
            Some(BigRational::new(n.trim().parse().ok()?, d))
        }
        None => {
            if let Some((i, f)) = s.split_once('.') {
                let digits: BigInt = format!("{i}{f}").parse().ok()?;
                let den = num::pow(BigInt::from(10), f.len());
                Some(BigRational::new(digits, den))
            } else {
                Some(BigRational::from_integer(s.parse().ok()?))
            }
        }
    }
}

/// The Z3 term of `op` over translated arguments; `None` where Z3 has no meaning for it (the
/// caller then refuses to answer queries that involve it).
fn app(op: Op, a: &[Z]) -> Option<Z> {
    use Z::*;
    Some(match (op, a) {
        (Op::Not, [B(x)]) => B(x.not()),
        (Op::And, [B(x), B(y)]) => B(Bool::and(&[x.clone(), y.clone()])),
        (Op::Or, [B(x), B(y)]) => B(Bool::or(&[x.clone(), y.clone()])),
        (Op::Ite, [B(c), t, e]) => match (t, e) {
            (B(t), B(e)) => B(c.ite(t, e)),
            (I(t), I(e)) => I(c.ite(t, e)),
            (R(t), R(e)) => R(c.ite(t, e)),
            (S(t), S(e)) => S(c.ite(t, e)),
            _ => return None,
        },
        (Op::Eq, [x, y]) => B(match (x, y) {
            (B(x), B(y)) => x.eq(y),
            (I(x), I(y)) => x.eq(y),
            (R(x), R(y)) => x.eq(y),
            (S(x), S(y)) => x.eq(y),
            _ => return None,
        }),
        (Op::Lt, [I(x), I(y)]) => B(x.lt(y)),
        (Op::Lt, [R(x), R(y)]) => B(x.lt(y)),
        (Op::Le, [I(x), I(y)]) => B(x.le(y)),
        (Op::Le, [R(x), R(y)]) => B(x.le(y)),
        (Op::Add, [I(x), I(y)]) => I(Int::add(&[x.clone(), y.clone()])),
        (Op::Add, [R(x), R(y)]) => R(Real::add(&[x.clone(), y.clone()])),
        (Op::Sub, [I(x), I(y)]) => I(Int::sub(&[x.clone(), y.clone()])),
        (Op::Sub, [R(x), R(y)]) => R(Real::sub(&[x.clone(), y.clone()])),
        (Op::Mul, [I(x), I(y)]) => I(Int::mul(&[x.clone(), y.clone()])),
        (Op::Mul, [R(x), R(y)]) => R(Real::mul(&[x.clone(), y.clone()])),
        (Op::Neg, [I(x)]) => I(x.unary_minus()),
        (Op::Neg, [R(x)]) => R(x.unary_minus()),
        (Op::Div, [R(x), R(y)]) => R(x.div(y)),
        (Op::FloorDiv, [I(x), I(y)]) => I(floor_div(x, y)),
        (Op::FloorMod, [I(x), I(y)]) => {
            // a - b * floor(a / b): the remainder takes the divisor's sign, as in Lisp's `mod`.
            let q = floor_div(x, y);
            I(Int::sub(&[x.clone(), Int::mul(&[y.clone(), q])]))
        }
        (Op::ToReal, [I(x)]) => R(x.to_real()),
        (Op::Floor, [R(x)]) => I(x.to_int()),
        (Op::StrConcat, parts) => {
            let mut ss = Vec::with_capacity(parts.len());
            for p in parts {
                let S(p) = p else { return None };
                ss.push(p.clone());
            }
            match ss.len() {
                0 => S(ZStr::from("")),
                1 => S(ss[0].clone()),
                _ => S(ZStr::concat(&ss)),
            }
        }
        (Op::StrLen, [S(x)]) => I(x.length()),
        (Op::StrLt, [S(x), S(y)]) => B(x.str_lt(y)),
        (Op::StrPrefix, [S(p), S(x)]) => B(p.prefix(x)),
        (Op::IntToDec, [I(n)]) => {
            // `int.to.str` is the empty string for negatives: print |n| after a `-`.
            let zero = Int::from_i64(0);
            let neg = n.lt(&zero);
            let minus = ZStr::concat(&[ZStr::from("-"), int_to_str(&n.unary_minus())]);
            S(neg.ite(&minus, &int_to_str(n)))
        }
        _ => return None,
    })
}

/// `int.to.str` (the crate has no wrapper for it).
fn int_to_str(n: &Int) -> ZStr {
    let ctx = z3::Context::thread_local();
    // SAFETY: `n` is a live AST of this thread's context; Z3_mk_int_to_str returns a new AST
    // of the same context, which `wrap` reference-counts.
    unsafe {
        let raw = ctx.get_z3_context();
        match z3_sys::Z3_mk_int_to_str(raw, n.get_z3_ast()) {
            Some(a) => ZStr::wrap(&ctx, a),
            None => ZStr::from(""),
        }
    }
}

/// A Z3 string constant with exactly the characters of `s`. `Z3_mk_string` reads escape
/// sequences (`\u{…}`), so every character outside printable ASCII, and `\` itself, is
/// passed escaped; this also keeps NUL out of the C string. `None` for a character past
/// Z3's range (U+2FFFF in 4.8.12; the crate panics on one).
fn z3_string(s: &str) -> Option<ZStr> {
    let mut e = String::with_capacity(s.len());
    for c in s.chars() {
        if c as u32 > Z3_MAX_CHAR {
            return None;
        }
        if (' '..='~').contains(&c) && c != '\\' {
            e.push(c);
        } else {
            e.push_str(&format!("\\u{{{:x}}}", c as u32));
        }
    }
    Some(ZStr::from(e.as_str()))
}

/// The largest character Z3 4.8.12's string theory represents.
const Z3_MAX_CHAR: u32 = 0x2FFFF;

/// The value of string `s` in `m`. Z3 4.8.12 prints non-ASCII characters as `\\u{…}` but a
/// backslash as itself, so the printed text is ambiguous: each reading is checked against the
/// model, and `None` (an unknown answer, never a wrong value) if neither is the value.
fn model_string(m: &z3::Model, s: &ZStr) -> Option<String> {
    let printed = m.eval(s, true)?.as_string()?;
    let mut candidates = vec![printed.clone()];
    if let Some(u) = unescape(&printed) {
        if u != printed {
            candidates.insert(0, u);
        }
    }
    candidates
        .into_iter()
        .find(|c| z3_string(c).is_some_and(|z| m.eval(&s.eq(z), true).and_then(|b| b.as_bool()) == Some(true)))
}

/// The characters of a string Z3 printed with escapes (`Z3_get_string` escapes every
/// character outside printable ASCII as `\u{…}`); `None` for an escape it cannot be.
fn unescape(s: &str) -> Option<String> {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(i) = rest.find('\\') {
        out.push_str(&rest[..i]);
        let after = &rest[i + 1..];
        if let Some(body) = after.strip_prefix("u{") {
            let end = body.find('}')?;
            out.push(char::from_u32(u32::from_str_radix(&body[..end], 16).ok()?)?);
            rest = &body[end + 1..];
        } else {
            out.push('\\');
            rest = after;
        }
    }
    out.push_str(rest);
    Some(out)
}

/// Floor division from SMT-LIB's Euclidean `div`: for b > 0 they agree; for b < 0,
/// floor(a/b) = floor(-a/-b) = div(-a, -b).
fn floor_div(a: &Int, b: &Int) -> Int {
    let zero = Int::from_i64(0);
    b.gt(&zero).ite(&a.div(b), &a.unary_minus().div(b.unary_minus()))
}

impl Solver for Z3Solver {
    fn check(&mut self, pc: &PathCond, q: &Term, _hint: Option<&Arc<Model>>) -> SatResult {
        self.core = None;
        if self.cancel.is_cancelled() {
            return SatResult::Unknown("cancelled".into());
        }
        let cs = pc.to_vec();
        let mut common = self.stack.iter().zip(cs.iter()).take_while(|(a, b)| **a == b.id()).count();
        if self.lia {
            // Translate first: a term outside linear integer arithmetic ends the path here.
            for c in cs[common..].iter().chain(std::iter::once(q)) {
                self.tr(c);
            }
            if self.outside_lia {
                self.leave_lia();
                common = 0;
            }
        }
        if self.stack.len() > common {
            self.solver.pop((self.stack.len() - common) as u32);
            self.stack.truncate(common);
            self.lits.truncate(common.min(self.lits.len()));
        }
        for c in &cs[common..] {
            self.solver.push();
            let z = self.tr_bool(c);
            if self.cores {
                let lit = Bool::fresh_const("seecer-track");
                self.solver.assert(lit.implies(&z));
                self.lits.push(lit);
            } else {
                self.solver.assert(&z);
            }
            self.stack.push(c.id());
        }
        let zq = self.tr_bool(q);
        if !self.poisoned.is_empty()
            && (self.poisoned.contains(&q.id()) || cs.iter().any(|c| self.poisoned.contains(&c.id())))
        {
            return SatResult::Unknown("a term the Z3 backend cannot translate faithfully".into());
        }
        let start = Instant::now();
        let r = if self.cores {
            let mut a = self.lits.clone();
            a.push(zq.clone());
            self.solver.check_assumptions(&a)
        } else {
            self.solver.check_assumptions(std::slice::from_ref(&zq))
        };
        self.stats.z3_checks += 1;
        self.stats.z3_time += start.elapsed();
        match r {
            z3::SatResult::Sat => match self.solver.get_model().and_then(|m| self.model(&m)) {
                Some(m) => SatResult::Sat(Arc::new(m)),
                None => SatResult::Unknown(
                    "the solver's model has a value seecer cannot represent (an irrational number?)".into(),
                ),
            },
            z3::SatResult::Unsat => {
                if self.cores {
                    let raw: Vec<_> = self.solver.get_unsat_core().iter().map(|b| b.get_z3_ast()).collect();
                    let mut core = Vec::with_capacity(raw.len());
                    for a in raw {
                        if a == zq.get_z3_ast() {
                            core.push(q.id());
                        } else if let Some(i) = self.lits.iter().position(|l| l.get_z3_ast() == a) {
                            core.push(self.stack[i]);
                        }
                    }
                    self.core = Some(core);
                }
                SatResult::Unsat
            }
            // On the finite-domain path an `unknown` is asked again of the general solver.
            z3::SatResult::Unknown if self.lia && !self.cancel.is_cancelled() => {
                self.leave_lia();
                self.check(pc, q, _hint)
            }
            z3::SatResult::Unknown => {
                let why = self.solver.get_reason_unknown().unwrap_or_else(|| "unknown".into());
                // Z3 4.8 reports its own timeout as "canceled".
                if (why.contains("timeout") || why.contains("canceled")) && !self.cancel.is_cancelled() {
                    SatResult::Unknown(format!(
                        "Z3 gave no answer to one query within {} ms (nonlinear arithmetic?)",
                        query_timeout_ms()
                    ))
                } else {
                    SatResult::Unknown(why)
                }
            }
        }
    }

    fn stats(&self) -> SolverStats {
        self.stats.clone()
    }

    fn take_core(&mut self) -> Option<Vec<u64>> {
        self.core.take()
    }
}

impl Drop for Z3Solver {
    fn drop(&mut self) {
        self.cancel.unregister(self.slot);
    }
}

/// A [`Z3Solver`] made at the first query that reaches it (layer `lazy-z3`). Why: a worker's
/// Z3 context costs milliseconds and about 15 MB to make, and most runs of the plans never ask
/// Z3 anything (the layers in front answer every query), so a second worker or a short run
/// would pay it for nothing.
pub struct LazyZ3 {
    cancel: CancelToken,
    cores: bool,
    lia: bool,
    inner: Option<Z3Solver>,
}

impl LazyZ3 {
    pub fn new(cancel: &CancelToken, cores: bool, lia: bool) -> LazyZ3 {
        LazyZ3 { cancel: cancel.clone(), cores, lia, inner: None }
    }

    /// Whether the solver has been made (for tests).
    pub fn is_made(&self) -> bool {
        self.inner.is_some()
    }
}

impl Solver for LazyZ3 {
    fn check(&mut self, pc: &PathCond, q: &Term, hint: Option<&Arc<Model>>) -> SatResult {
        let (cancel, cores, lia) = (&self.cancel, self.cores, self.lia);
        self.inner.get_or_insert_with(|| Z3Solver::with_options(cancel, cores, lia)).check(pc, q, hint)
    }

    fn stats(&self) -> SolverStats {
        self.inner.as_ref().map(Z3Solver::stats).unwrap_or_default()
    }

    fn take_core(&mut self) -> Option<Vec<u64>> {
        self.inner.as_mut()?.take_core()
    }
}
