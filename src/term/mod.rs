//! Symbolic terms: the engine's own expression language.
//!
//! Terms are hash-consed (structurally equal terms are the same allocation, so equality and
//! hashing are by id) and simplified on construction (constant folding and a few algebraic
//! identities), so concrete computation never reaches the solver. Terms are `Send + Sync`:
//! the solver backend (Z3) sits at the edge and translates terms on demand, which keeps the
//! engine free of Z3's thread-bound types.

mod eval;
mod fast_eval;
mod handle;
pub(crate) mod ids;
mod intern;
pub mod print;
mod small;
mod strings;

pub use eval::{eval, eval_bool, Model};
pub use fast_eval::Compiled;
pub use handle::{set_share_pinning, share_pinning, Term, MAX_PINNED, MAX_SHARED_PINNED};
pub use small::{enabled as concrete_fast_path, set_enabled as set_concrete_fast_path};

use num::{BigInt, BigRational, Integer, One, Signed, ToPrimitive, Zero};
use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// The sort (SMT type) of a term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Sort {
    Bool,
    Int,
    Real,
    Str,
}

impl fmt::Display for Sort {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Sort::Bool => "bool",
            Sort::Int => "int",
            Sort::Real => "real",
            Sort::Str => "string",
        })
    }
}

/// Operators of compound terms. `>`/`>=` are normalised to `<`/`<=` with swapped arguments and
/// `!=` to `not (=)`, so the solver layer sees a small operator set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    Not,
    And,
    Or,
    Ite,
    Eq,
    Lt,
    Le,
    Add,
    Sub,
    Mul,
    Neg,
    /// Real division (arguments are Real; divisor known non-zero on every feasible path).
    Div,
    /// Integer floor division (Common Lisp `floor`), Int × Int → Int.
    FloorDiv,
    /// Integer floor modulus (Common Lisp `mod`), Int × Int → Int.
    FloorMod,
    /// Int → Real.
    ToReal,
    /// Real → Int, rounding toward −∞.
    Floor,
    /// Str × … → Str: concatenation (`str.++`), flattened, at least two parts.
    StrConcat,
    /// Str → Int: length in characters.
    StrLen,
    /// Str × Str → Bool: lexicographic `<` by character code.
    StrLt,
    /// Str × Str → Bool: the first is a prefix of the second.
    StrPrefix,
    /// Int → Str: Common Lisp decimal printing (`-` before negatives).
    IntToDec,
}

/// A concrete constant.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Const {
    Bool(bool),
    Int(BigInt),
    Real(BigRational),
    Str(Arc<str>),
}

impl Const {
    pub fn sort(&self) -> Sort {
        match self {
            Const::Bool(_) => Sort::Bool,
            Const::Int(_) => Sort::Int,
            Const::Real(_) => Sort::Real,
            Const::Str(_) => Sort::Str,
        }
    }

    /// The value an unconstrained variable of `sort` takes when a model does not mention it.
    pub fn default_of(sort: Sort) -> Const {
        match sort {
            Sort::Bool => Const::Bool(false),
            Sort::Int => Const::Int(BigInt::zero()),
            Sort::Real => Const::Real(BigRational::zero()),
            Sort::Str => Const::Str(Arc::from("")),
        }
    }

    /// JSON form used in counterexamples: numbers, booleans or strings. Non-integral reals are
    /// printed as the nearest `f64`; `exact` keeps the precise fraction for display.
    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Const::Bool(b) => serde_json::Value::Bool(*b),
            Const::Int(i) => match i.to_i64() {
                Some(v) => serde_json::Value::from(v),
                None => serde_json::Value::String(i.to_string()),
            },
            Const::Real(r) => {
                if r.is_integer() {
                    if let Some(v) = r.to_integer().to_i64() {
                        return serde_json::Value::from(v as f64);
                    }
                }
                let f = r.numer().to_f64().unwrap_or(f64::NAN) / r.denom().to_f64().unwrap_or(1.0);
                serde_json::Number::from_f64(f)
                    .map(serde_json::Value::Number)
                    .unwrap_or_else(|| serde_json::Value::String(r.to_string()))
            }
            Const::Str(s) => serde_json::Value::String(s.to_string()),
        }
    }
}

impl fmt::Display for Const {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Const::Bool(b) => write!(f, "{b}"),
            Const::Int(i) => write!(f, "{i}"),
            Const::Real(r) => {
                if r.is_integer() {
                    write!(f, "{}.0", r.to_integer())
                } else {
                    write!(f, "{}", r)
                }
            }
            Const::Str(s) => write!(f, "{:?}", s),
        }
    }
}

/// The shape of a term node.
#[derive(Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    Const(Const),
    /// A symbolic variable (from a `sym` instruction), identified by its unique name.
    Var(Arc<str>),
    App(Op, Box<[Term]>),
}

/// In this order (`repr(C)`): the flags that a clone reads sit next to the `Arc`'s counts,
/// on the same cache line.
#[derive(Debug)]
#[repr(C)]
pub struct Node {
    /// The thread that made it (`handle::thread_tag`): another thread using it pins it.
    owner: u32,
    /// Set once, when the node is pinned (`handle.rs`): kept for good, handles uncounted.
    pinned: std::sync::atomic::AtomicBool,
    sort: Sort,
    id: u64,
    kind: Kind,
}

impl PartialEq for Term {
    fn eq(&self, other: &Self) -> bool {
        self.node().id == other.node().id
    }
}
impl Eq for Term {}
impl Hash for Term {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.node().id.hash(state)
    }
}
impl fmt::Debug for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl Term {
    /// A hash of the term's structure (operators, constants, variable names), equal for equal
    /// terms whatever their ids: an id is never reused, so a term the interner dropped and that
    /// was built again has a new one. `memo` caches subterms by id across calls; the walk is
    /// iterative (terms can be deep).
    pub fn structural_hash(&self, memo: &mut rustc_hash::FxHashMap<u64, u64>) -> u64 {
        let mut todo: Vec<(&Term, bool)> = vec![(self, false)];
        while let Some((t, children_done)) = todo.pop() {
            if memo.contains_key(&t.id()) {
                continue;
            }
            let mut h = rustc_hash::FxHasher::default();
            t.sort().hash(&mut h);
            match t.kind() {
                Kind::Const(c) => (0u8, c).hash(&mut h),
                Kind::Var(n) => (1u8, &**n).hash(&mut h),
                Kind::App(op, args) => {
                    if !children_done {
                        todo.push((t, true));
                        todo.extend(args.iter().map(|a| (a, false)));
                        continue;
                    }
                    (2u8, op, args.len()).hash(&mut h);
                    for a in args.iter() {
                        memo.get(&a.id()).copied().unwrap_or_default().hash(&mut h);
                    }
                }
            }
            memo.insert(t.id(), h.finish());
        }
        memo.get(&self.id()).copied().unwrap_or_default()
    }

    /// Unique id of this term; never reused within a process.
    pub fn id(&self) -> u64 {
        self.node().id
    }
    pub fn sort(&self) -> Sort {
        self.node().sort
    }
    pub fn kind(&self) -> &Kind {
        &self.node().kind
    }
    pub fn as_const(&self) -> Option<&Const> {
        match &self.node().kind {
            Kind::Const(c) => Some(c),
            _ => None,
        }
    }
    pub fn as_bool(&self) -> Option<bool> {
        match self.as_const() {
            Some(Const::Bool(b)) => Some(*b),
            _ => None,
        }
    }
    pub fn as_int(&self) -> Option<&BigInt> {
        match self.as_const() {
            Some(Const::Int(i)) => Some(i),
            _ => None,
        }
    }
    pub fn as_real(&self) -> Option<&BigRational> {
        match self.as_const() {
            Some(Const::Real(r)) => Some(r),
            _ => None,
        }
    }
    pub fn is_const(&self) -> bool {
        matches!(self.node().kind, Kind::Const(_))
    }
    fn args(&self) -> &[Term] {
        match &self.node().kind {
            Kind::App(_, a) => a,
            _ => &[],
        }
    }

    // ----- leaves -----

    pub fn constant(c: Const) -> Term {
        let fast = match &c {
            Const::Bool(b) => small::bool(*b),
            Const::Int(i) => i.to_i64().and_then(small::int),
            _ => None,
        };
        if let Some(t) = fast {
            return t;
        }
        let sort = c.sort();
        intern::mk(sort, Kind::Const(c))
    }
    pub fn bool(b: bool) -> Term {
        small::bool(b).unwrap_or_else(|| intern::mk(Sort::Bool, Kind::Const(Const::Bool(b))))
    }
    pub fn int(i: impl Into<BigInt>) -> Term {
        Term::constant(Const::Int(i.into()))
    }
    /// The integer constant `i` from the concrete fast path's table, if it is on and `i` is
    /// in the table's range (no allocation, no interner).
    pub fn small_int(i: &BigInt) -> Option<Term> {
        i.to_i64().and_then(small::int)
    }
    /// The integer constant `i`, made without a `BigInt` when it is small.
    pub fn int64(i: i64) -> Term {
        small::int_or_mk(i)
    }
    pub fn real(r: BigRational) -> Term {
        Term::constant(Const::Real(r))
    }
    pub fn string(s: &str) -> Term {
        Term::constant(Const::Str(Arc::from(s)))
    }
    /// A symbolic variable. Two calls with the same name and sort give the same term.
    pub fn var(name: &str, sort: Sort) -> Term {
        intern::mk(sort, Kind::Var(Arc::from(name)))
    }

    fn app(op: Op, sort: Sort, args: Vec<Term>) -> Term {
        intern::mk(sort, Kind::App(op, args.into_boxed_slice()))
    }

    // ----- Boolean structure -----

    pub fn not(a: &Term) -> Term {
        if let Some(b) = a.as_bool() {
            return Term::bool(!b);
        }
        if let Kind::App(Op::Not, args) = a.kind() {
            return args[0].clone();
        }
        Term::app(Op::Not, Sort::Bool, vec![a.clone()])
    }

    pub fn and(a: &Term, b: &Term) -> Term {
        match (a.as_bool(), b.as_bool()) {
            (Some(false), _) | (_, Some(false)) => Term::bool(false),
            (Some(true), _) => b.clone(),
            (_, Some(true)) => a.clone(),
            _ if a == b => a.clone(),
            _ if is_negation(a, b) => Term::bool(false),
            _ => Term::app(Op::And, Sort::Bool, ordered(a, b)),
        }
    }

    pub fn or(a: &Term, b: &Term) -> Term {
        match (a.as_bool(), b.as_bool()) {
            (Some(true), _) | (_, Some(true)) => Term::bool(true),
            (Some(false), _) => b.clone(),
            (_, Some(false)) => a.clone(),
            _ if a == b => a.clone(),
            _ if is_negation(a, b) => Term::bool(true),
            _ => Term::app(Op::Or, Sort::Bool, ordered(a, b)),
        }
    }

    /// `if c then t else e`; `t` and `e` must have the same sort.
    pub fn ite(c: &Term, t: &Term, e: &Term) -> Term {
        debug_assert_eq!(t.sort(), e.sort());
        if let Some(b) = c.as_bool() {
            return if b { t.clone() } else { e.clone() };
        }
        if t == e {
            return t.clone();
        }
        if t.sort() == Sort::Bool {
            match (t.as_bool(), e.as_bool()) {
                (Some(true), Some(false)) => return c.clone(),
                (Some(false), Some(true)) => return Term::not(c),
                _ => {}
            }
        }
        Term::app(Op::Ite, t.sort(), vec![c.clone(), t.clone(), e.clone()])
    }

    // ----- comparison -----

    /// Equality of two terms of the same sort (Int and Real are promoted to Real).
    pub fn eq(a: &Term, b: &Term) -> Term {
        if let Some((x, y)) = small::pair(a, b) {
            return Term::bool(x == y);
        }
        let (a, b) = promote(a, b);
        if a == b {
            return Term::bool(true);
        }
        if a.sort() == Sort::Str {
            if let Some(t) = strings::eq_simplify(&a, &b) {
                return t;
            }
        }
        if let (Some(x), Some(y)) = (a.as_const(), b.as_const()) {
            return Term::bool(x == y);
        }
        if a.sort() == Sort::Bool {
            if let Some(x) = a.as_bool() {
                return if x { b } else { Term::not(&b) };
            }
            if let Some(y) = b.as_bool() {
                return if y { a } else { Term::not(&a) };
            }
        }
        Term::app(Op::Eq, Sort::Bool, ordered(&a, &b))
    }

    pub fn lt(a: &Term, b: &Term) -> Term {
        if let Some((x, y)) = small::pair(a, b) {
            return Term::bool(x < y);
        }
        let (a, b) = promote(a, b);
        if a == b {
            return Term::bool(false);
        }
        if let Some(o) = cmp_consts(&a, &b) {
            return Term::bool(o == std::cmp::Ordering::Less);
        }
        Term::app(Op::Lt, Sort::Bool, vec![a, b])
    }

    pub fn le(a: &Term, b: &Term) -> Term {
        if let Some((x, y)) = small::pair(a, b) {
            return Term::bool(x <= y);
        }
        let (a, b) = promote(a, b);
        if a == b {
            return Term::bool(true);
        }
        if let Some(o) = cmp_consts(&a, &b) {
            return Term::bool(o != std::cmp::Ordering::Greater);
        }
        Term::app(Op::Le, Sort::Bool, vec![a, b])
    }

    // ----- arithmetic (Int/Real; mixed operands are promoted to Real) -----

    pub fn add(a: &Term, b: &Term) -> Term {
        if let Some(z) = small::pair(a, b).and_then(|(x, y)| x.checked_add(y)) {
            return small::int_or_mk(z);
        }
        let (a, b) = promote(a, b);
        if is_zero(&a) {
            return b;
        }
        if is_zero(&b) {
            return a;
        }
        match (a.as_const(), b.as_const()) {
            (Some(Const::Int(x)), Some(Const::Int(y))) => Term::int(x + y),
            (Some(Const::Real(x)), Some(Const::Real(y))) => Term::real(x + y),
            _ => {
                let s = a.sort();
                // Fold `(x + c1) + c2` so counters stay small.
                if let (Some(c2), Kind::App(Op::Add, args)) = (b.as_const(), a.kind()) {
                    if let Some(c1) = args[1].as_const() {
                        let c = Term::add(&Term::constant(c1.clone()), &Term::constant(c2.clone()));
                        return Term::add(&args[0], &c);
                    }
                }
                // Constants go to the right.
                if a.is_const() {
                    return Term::app(Op::Add, s, vec![b, a]);
                }
                Term::app(Op::Add, s, vec![a, b])
            }
        }
    }

    pub fn sub(a: &Term, b: &Term) -> Term {
        if let Some(z) = small::pair(a, b).and_then(|(x, y)| x.checked_sub(y)) {
            return small::int_or_mk(z);
        }
        let (a, b) = promote(a, b);
        if is_zero(&b) {
            return a;
        }
        if a == b {
            return zero_of(a.sort());
        }
        match (a.as_const(), b.as_const()) {
            (Some(Const::Int(x)), Some(Const::Int(y))) => Term::int(x - y),
            (Some(Const::Real(x)), Some(Const::Real(y))) => Term::real(x - y),
            (_, Some(_)) => Term::add(&a, &Term::neg(&b)),
            _ => Term::app(Op::Sub, a.sort(), vec![a, b]),
        }
    }

    pub fn mul(a: &Term, b: &Term) -> Term {
        if let Some(z) = small::pair(a, b).and_then(|(x, y)| x.checked_mul(y)) {
            return small::int_or_mk(z);
        }
        let (a, b) = promote(a, b);
        if is_zero(&a) || is_one(&b) {
            return a;
        }
        if is_zero(&b) || is_one(&a) {
            return b;
        }
        match (a.as_const(), b.as_const()) {
            (Some(Const::Int(x)), Some(Const::Int(y))) => Term::int(x * y),
            (Some(Const::Real(x)), Some(Const::Real(y))) => Term::real(x * y),
            _ => {
                let s = a.sort();
                if a.is_const() {
                    return Term::app(Op::Mul, s, vec![b, a]);
                }
                Term::app(Op::Mul, s, vec![a, b])
            }
        }
    }

    pub fn neg(a: &Term) -> Term {
        if let Some(z) = small::pair(a, a).and_then(|(x, _)| x.checked_neg()) {
            return small::int_or_mk(z);
        }
        match a.as_const() {
            Some(Const::Int(x)) => Term::int(-x),
            Some(Const::Real(x)) => Term::real(-x),
            _ => {
                if let Kind::App(Op::Neg, args) = a.kind() {
                    return args[0].clone();
                }
                Term::app(Op::Neg, a.sort(), vec![a.clone()])
            }
        }
    }

    /// Real division. The caller guarantees (via the path condition) that `b ≠ 0`.
    pub fn div(a: &Term, b: &Term) -> Term {
        let a = to_real(a);
        let b = to_real(b);
        if is_one(&b) {
            return a;
        }
        match (a.as_real(), b.as_real()) {
            (Some(x), Some(y)) if !y.is_zero() => Term::real(x / y),
            _ => Term::app(Op::Div, Sort::Real, vec![a, b]),
        }
    }

    /// Common Lisp `floor` quotient. Int × Int → Int; with a Real operand, `floor(a / b)`.
    pub fn floor_div(a: &Term, b: &Term) -> Term {
        // `y` is neither 0 (no constant quotient) nor -1 (`i64::MIN / -1` overflows).
        if let Some((x, y)) = small::pair(a, b).filter(|&(_, y)| y != 0 && y != -1) {
            return small::int_or_mk(Integer::div_floor(&x, &y));
        }
        if a.sort() == Sort::Int && b.sort() == Sort::Int {
            if is_one(b) {
                return a.clone();
            }
            match (a.as_int(), b.as_int()) {
                (Some(x), Some(y)) if !y.is_zero() => Term::int(x.div_floor(y)),
                _ => Term::app(Op::FloorDiv, Sort::Int, vec![a.clone(), b.clone()]),
            }
        } else {
            Term::floor(&Term::div(a, b))
        }
    }

    /// Common Lisp `mod` (result has the divisor's sign). Int × Int → Int; else Real.
    pub fn floor_mod(a: &Term, b: &Term) -> Term {
        if let Some((x, y)) = small::pair(a, b).filter(|&(_, y)| y != 0 && y != -1) {
            return small::int_or_mk(Integer::mod_floor(&x, &y));
        }
        if a.sort() == Sort::Int && b.sort() == Sort::Int {
            match (a.as_int(), b.as_int()) {
                (Some(x), Some(y)) if !y.is_zero() => Term::int(x.mod_floor(y)),
                (_, Some(y)) if y.is_one() => Term::int(0),
                _ => Term::app(Op::FloorMod, Sort::Int, vec![a.clone(), b.clone()]),
            }
        } else {
            // a - b * floor(a / b)
            let q = to_real(&Term::floor_div(a, b));
            Term::sub(&to_real(a), &Term::mul(&to_real(b), &q))
        }
    }

    /// Real → Int rounding toward −∞.
    pub fn floor(a: &Term) -> Term {
        if a.sort() == Sort::Int {
            return a.clone();
        }
        match a.as_real() {
            Some(r) => Term::int(r.floor().to_integer()),
            None => {
                if let Kind::App(Op::ToReal, args) = a.kind() {
                    return args[0].clone();
                }
                Term::app(Op::Floor, Sort::Int, vec![a.clone()])
            }
        }
    }
}

/// Int → Real promotion (identity on Real).
pub fn to_real(a: &Term) -> Term {
    match a.sort() {
        Sort::Int => match a.as_int() {
            Some(i) => Term::real(BigRational::from_integer(i.clone())),
            None => Term::app(Op::ToReal, Sort::Real, vec![a.clone()]),
        },
        _ => a.clone(),
    }
}

fn promote(a: &Term, b: &Term) -> (Term, Term) {
    match (a.sort(), b.sort()) {
        (Sort::Int, Sort::Real) => (to_real(a), b.clone()),
        (Sort::Real, Sort::Int) => (a.clone(), to_real(b)),
        _ => (a.clone(), b.clone()),
    }
}

/// The canonical order of a commutative operator's two arguments: a constant after a
/// non-constant (so conditions print as `(= wumpus-x 1)`, whatever the ids: the concrete fast
/// path's constants are made first and live for the process), else by id.
fn ordered(a: &Term, b: &Term) -> Vec<Term> {
    let a_first = match (a.is_const(), b.is_const()) {
        (false, true) => true,
        (true, false) => false,
        _ => a.id() <= b.id(),
    };
    if a_first {
        vec![a.clone(), b.clone()]
    } else {
        vec![b.clone(), a.clone()]
    }
}

fn is_negation(a: &Term, b: &Term) -> bool {
    matches!(a.kind(), Kind::App(Op::Not, x) if x[0] == *b) || matches!(b.kind(), Kind::App(Op::Not, x) if x[0] == *a)
}

fn is_zero(t: &Term) -> bool {
    match t.as_const() {
        Some(Const::Int(i)) => i.is_zero(),
        Some(Const::Real(r)) => r.is_zero(),
        _ => false,
    }
}

fn is_one(t: &Term) -> bool {
    match t.as_const() {
        Some(Const::Int(i)) => i.is_one(),
        Some(Const::Real(r)) => r.is_one(),
        _ => false,
    }
}

fn zero_of(s: Sort) -> Term {
    Term::constant(Const::default_of(s))
}

fn cmp_consts(a: &Term, b: &Term) -> Option<std::cmp::Ordering> {
    match (a.as_const()?, b.as_const()?) {
        (Const::Int(x), Const::Int(y)) => Some(x.cmp(y)),
        (Const::Real(x), Const::Real(y)) => Some(x.cmp(y)),
        _ => None,
    }
}

/// Lisp syntax, shared subterms in a `let*`, cut at [`print::DEFAULT_MAX_CHARS`].
impl fmt::Display for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_lisp(print::DEFAULT_MAX_CHARS))
    }
}

/// Dropping a term whose last reference goes away frees its subterms with a worklist, not by
/// recursion: a term built by a long loop is a chain a million nodes deep.
impl Drop for Node {
    fn drop(&mut self) {
        let Kind::App(_, args) = &mut self.kind else { return };
        let mut todo: Vec<Term> = std::mem::take(args).into_vec();
        while let Some(t) = todo.pop() {
            // `into_inner` succeeds only for the last strong reference (weak interner
            // entries do not count), so shared and pinned subterms are left alone.
            if let Some(mut n) = t.into_arc().and_then(Arc::into_inner) {
                if let Kind::App(_, a) = &mut n.kind {
                    todo.extend(std::mem::take(a).into_vec());
                }
            }
        }
    }
}

/// The number of distinct nodes in a term DAG (for statistics).
pub fn dag_size(t: &Term) -> usize {
    let mut seen = rustc_hash::FxHashSet::default();
    let mut stack = vec![t.clone()];
    while let Some(x) = stack.pop() {
        if seen.insert(x.id()) {
            stack.extend(x.args().iter().cloned());
        }
    }
    seen.len()
}

/// Sign helper used by printing negative literals.
pub fn is_negative(c: &Const) -> bool {
    match c {
        Const::Int(i) => i.is_negative(),
        Const::Real(r) => r.is_negative(),
        _ => false,
    }
}

#[cfg(test)]
mod tests;
