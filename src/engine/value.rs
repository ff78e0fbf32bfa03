//! Cells of the variable map (paper §III-D1). Values are dynamically typed; the type of a
//! value is always concrete, only the contents of scalars (and of list elements) may be
//! symbolic. Symbols, designators and list structure are concrete, as in the paper.
//!
//! Lisp's `nil` is the Boolean `false`, and it is also the empty list: a `List` is never
//! empty, list operations take `false` for the empty list and return it.
//!
//! A list is its elements and, in parallel, the identities of its cons cells
//! ([`super::cells`]): two list values holding one cell are views of the same Lisp object,
//! so a destructive write is seen through both.

pub use crate::ipvl::FloatFormat;
use crate::term::{Sort, Term};
use std::fmt;
use std::sync::Arc;

#[derive(Clone, Debug)]
pub enum Value {
    /// A Boolean, integer, rational or string; its sort is the term's. A `Real` term is a
    /// Lisp rational: a ratio, or an integer where its value is one (`(/ 4 2)` is 2).
    Scalar(Term),
    /// A Lisp float: its exact value (a `Real` term) and its format. Whether a number is a
    /// float is concrete, a property of the value (never of a term): it comes from float
    /// literals, `float`, and contagion (an operation with a float operand gives a float).
    Float(Term, FloatFormat),
    /// A Lisp character, by its code point (an `Int` term, symbolic where the character is:
    /// `(code-char n)`, `(char s i)` at a symbolic index). Never a string: `stringp`, `eql`,
    /// `equal` and `case` tell `#\a` from `"a"`, as Lisp does (`engine/chars.rs`).
    Char(Term),
    /// A Lisp symbol, by its (upper-case) name; keywords keep their colon (`:TYPE`).
    Symbol(Arc<str>),
    /// A non-empty proper list.
    List(List),
    Desig(Arc<Designator>),
}

/// A non-empty proper list: its elements and the identity of each of its cons cells (the
/// `i`-th cell holds element `i`; its cdr is cell `i + 1`). One allocation, shared by clones.
#[derive(Clone, Debug)]
pub struct List(Arc<ListData>);

#[derive(Debug)]
pub struct ListData {
    items: Vec<Value>,
    cells: Vec<Cell>,
}

/// The identity of a cons cell (see [`super::cells`]).
pub use super::cells::Cell;

impl List {
    /// A list of `items` with the given cells (`cells.len() == items.len()`, non-empty).
    pub(super) fn from_parts(items: Vec<Value>, cells: Vec<Cell>) -> List {
        debug_assert_eq!(items.len(), cells.len());
        debug_assert!(!items.is_empty());
        List(Arc::new(ListData { items, cells }))
    }
    /// The cells, in order.
    pub fn cells(&self) -> &[Cell] {
        &self.0.cells
    }
    /// The first cell: the list's identity.
    pub fn head(&self) -> Cell {
        self.0.cells[0]
    }
    /// Same allocation (then certainly the same cells).
    pub fn ptr_eq(&self, o: &List) -> bool {
        Arc::ptr_eq(&self.0, &o.0)
    }
    pub(super) fn addr(&self) -> usize {
        Arc::as_ptr(&self.0) as usize
    }
    /// The same cells with other elements (`items.len()` must be the list's length).
    pub(super) fn with_items(&self, items: Vec<Value>) -> List {
        List::from_parts(items, self.0.cells.clone())
    }
}

impl std::ops::Deref for List {
    type Target = [Value];
    fn deref(&self) -> &[Value] {
        &self.0.items
    }
}

/// A CRAM designator: a kind (`action`, `location`, …) and properties in order.
#[derive(Clone, Debug)]
pub struct Designator {
    pub kind: Arc<str>,
    pub props: Vec<(Arc<str>, Value)>,
}

impl Value {
    pub fn bool(b: bool) -> Value {
        Value::Scalar(Term::bool(b))
    }

    pub fn nil() -> Value {
        Value::bool(false)
    }

    /// The symbol named `name`. With shared pinning on (`share-pin`), the name is this
    /// thread's copy: a symbol made from a program's string constant would otherwise share
    /// that constant's count with every `--jobs` worker, bumped at each copy of the value.
    pub fn symbol(name: &str) -> Value {
        Value::symbol_named(name, || Arc::from(name))
    }

    /// [`Value::symbol`] of a name already held (a string constant's): without shared
    /// pinning, that very name, as before; with it, no count of `name` is touched when this
    /// thread has the name already.
    pub fn symbol_in(name: &Arc<str>) -> Value {
        Value::symbol_named(name, || name.clone())
    }

    fn symbol_named(name: &str, make: impl FnOnce() -> Arc<str>) -> Value {
        if !crate::term::share_pinning() {
            return Value::Symbol(make());
        }
        NAMES.with(|n| {
            let mut n = n.borrow_mut();
            if let Some(a) = n.get(name) {
                return Value::Symbol(a.clone());
            }
            let a = make();
            if n.len() < MAX_THREAD_SYMBOLS {
                n.insert(a.clone());
            }
            Value::Symbol(a)
        })
    }

    /// A symbol's name; `None` for anything else.
    pub fn as_symbol(&self) -> Option<&str> {
        match self {
            Value::Symbol(s) => Some(s),
            _ => None,
        }
    }

    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Scalar(t) => match t.sort() {
                Sort::Bool => "bool",
                Sort::Int => "int",
                Sort::Real => "real",
                Sort::Str => "string",
            },
            Value::Float(..) => "float",
            Value::Char(_) => "character",
            Value::Symbol(_) => "symbol",
            Value::List(_) => "list",
            Value::Desig(_) => "designator",
        }
    }

    /// The term of a scalar, a float's included (its value).
    pub fn scalar(&self) -> Option<&Term> {
        match self {
            Value::Scalar(t) | Value::Float(t, _) => Some(t),
            _ => None,
        }
    }

    /// A float of value `t` (an integer term is made a real one).
    pub fn float(t: &Term, f: FloatFormat) -> Value {
        Value::Float(crate::term::to_real(t), f)
    }

    pub fn is_float(&self) -> bool {
        matches!(self, Value::Float(..))
    }

    /// The float format of a float, `None` for anything else.
    pub fn float_format(&self) -> Option<FloatFormat> {
        match self {
            Value::Float(_, f) => Some(*f),
            _ => None,
        }
    }

    /// The number of value `t` with the kind an arithmetic operation on `self` and `o`
    /// gives (float contagion): a float if either is one, else a rational (`t` as it is).
    pub fn contagion(&self, o: &Value, t: Term) -> Value {
        match (self.float_format(), o.float_format()) {
            (None, None) => Value::Scalar(t),
            (Some(f), None) | (None, Some(f)) => Value::float(&t, f),
            (Some(f), Some(g)) => Value::float(&t, f.max(g)),
        }
    }

    pub fn sort(&self) -> Option<Sort> {
        self.scalar().map(Term::sort)
    }

    pub fn is_number(&self) -> bool {
        matches!(self.sort(), Some(Sort::Int | Sort::Real))
    }

    pub fn is_bool(&self) -> bool {
        self.sort() == Some(Sort::Bool)
    }

    /// Lisp truth: everything but `false` (nil) is true.
    pub fn truthy(&self) -> Term {
        match self {
            Value::Scalar(t) if t.sort() == Sort::Bool => t.clone(),
            _ => Term::bool(true),
        }
    }

    /// The elements of a list (`false` is the empty list); `None` if not a list.
    pub fn list_items(&self) -> Option<&[Value]> {
        match self {
            Value::List(l) => Some(l),
            Value::Scalar(t) if t.as_bool() == Some(false) => Some(&[]),
            _ => None,
        }
    }

    /// A list value of freshly allocated cells (`false` when empty).
    pub fn list(items: Vec<Value>) -> Value {
        if items.is_empty() {
            Value::nil()
        } else {
            let cells = super::cells::fresh(items.len(), false);
            Value::List(List::from_parts(items, cells))
        }
    }

    /// A list of cells a quoted literal owns (`false` when empty): writing one is
    /// `unsupported`, and identity with another literal is not decided (Lisp may coalesce).
    pub fn literal_list(items: Vec<Value>) -> Value {
        if items.is_empty() {
            Value::nil()
        } else {
            let cells = super::cells::fresh(items.len(), true);
            Value::List(List::from_parts(items, cells))
        }
    }

    /// The cells of a list (`false`: none); `None` if not a list.
    pub fn list_cells(&self) -> Option<&[Cell]> {
        match self {
            Value::List(l) => Some(l.cells()),
            Value::Scalar(t) if t.as_bool() == Some(false) => Some(&[]),
            _ => None,
        }
    }

    /// A list from elements and their cells (`false` when empty).
    pub fn list_of(items: Vec<Value>, cells: Vec<Cell>) -> Value {
        if items.is_empty() {
            Value::nil()
        } else {
            Value::List(List::from_parts(items, cells))
        }
    }
}

thread_local! {
    /// The empty list data that a dropped list's place is taken by (shared, so taking costs
    /// no allocation). One per thread: a process-wide one had its count bumped by every
    /// `--jobs` worker at every list dropped, one cache line for both cores.
    static HOLLOW: Arc<ListData> = Arc::new(ListData { items: Vec::new(), cells: Vec::new() });
    /// This thread's symbol names ([`Value::symbol`]), at most [`MAX_THREAD_SYMBOLS`].
    static NAMES: std::cell::RefCell<rustc_hash::FxHashSet<Arc<str>>> = Default::default();
}

/// The most symbol names a thread keeps ([`Value::symbol`]; past it, a name of its own).
pub const MAX_THREAD_SYMBOLS: usize = 4096;

fn hollow() -> Arc<ListData> {
    HOLLOW.with(Arc::clone)
}

/// Nested lists (`(setq l (list l))` in a loop) are dropped with a worklist, not by a recursion
/// as deep as the nesting: a list held only here is emptied into the worklist first.
impl Drop for Value {
    #[inline]
    fn drop(&mut self) {
        // Scalars and symbols (most drops, one per overwritten variable) hold no list: only
        // their fields' drop runs.
        if matches!(self, Value::Scalar(_) | Value::Float(..) | Value::Char(_) | Value::Symbol(_)) {
            return;
        }
        drop_nested(self);
    }
}

/// The worklist drop of a list or designator (see `Drop for Value`).
#[inline(never)]
fn drop_nested(v: &mut Value) {
    {
        let mut todo: Vec<Arc<ListData>> = Vec::new();
        let take = |v: &mut Value, todo: &mut Vec<Arc<ListData>>| match v {
            Value::List(List(l)) if Arc::strong_count(l) == 1 && !l.items.is_empty() => {
                todo.push(std::mem::replace(l, hollow()));
            }
            Value::Desig(d) => {
                if let Some(d) = Arc::get_mut(d) {
                    for (_, x) in d.props.iter_mut() {
                        if let Value::List(List(l)) = x {
                            if Arc::strong_count(l) == 1 && !l.items.is_empty() {
                                todo.push(std::mem::replace(l, hollow()));
                            }
                        }
                    }
                }
            }
            _ => {}
        };
        take(v, &mut todo);
        while let Some(mut l) = todo.pop() {
            if let Some(data) = Arc::get_mut(&mut l) {
                for x in data.items.iter_mut() {
                    take(x, &mut todo);
                }
            }
            // `l`'s elements hold no unique nested list any more: this drop is shallow.
        }
    }
}

/// Lisp's `equal` as a Boolean term: numbers as `eql` compares them (rationals by value, an
/// integer and an integer-valued ratio alike; floats of one format by value; a float never
/// equals a rational or a float of the other format), other scalars of one sort by value,
/// symbols by name, lists element-wise, designators by identity of their contents. Values of
/// different types are unequal.
pub fn equal(a: &Value, b: &Value) -> Term {
    equal_as(a, b, false)
}

/// [`equal`], but numbers by value whatever their kinds (`1` and `1.0` alike): IPVL's `=`,
/// which Lisp's `=` compiles to.
pub fn equal_numbers(a: &Value, b: &Value) -> Term {
    equal_as(a, b, true)
}

/// Iterative (a worklist of pairs), so lists nested arbitrarily deep compare without a deep
/// native stack. Two non-lists (nearly every comparison: numbers, symbols) are compared at
/// once, without the worklist's allocation.
fn equal_as(a: &Value, b: &Value, by_value: bool) -> Term {
    let (Value::List(_), Value::List(_)) = (a, b) else { return equal_leaf(a, b, by_value) };
    let mut acc = Term::bool(true);
    let mut todo = vec![(a, b)];
    while let Some((a, b)) = todo.pop() {
        let t = match (a, b) {
            (Value::List(x), Value::List(y)) => {
                if x.len() != y.len() {
                    return Term::bool(false);
                }
                if x.head() == y.head() {
                    // One object (a shared cell has the same cdr chain and cars).
                    continue;
                }
                todo.extend(x.iter().zip(y.iter()).rev());
                continue;
            }
            _ => equal_leaf(a, b, by_value),
        };
        acc = Term::and(&acc, &t);
        if acc.as_bool() == Some(false) {
            return acc;
        }
    }
    acc
}

/// [`equal_as`] of two values that are not both lists.
fn equal_leaf(a: &Value, b: &Value, by_value: bool) -> Term {
    match (a, b) {
        (Value::Float(x, f), Value::Float(y, g)) => {
            if by_value || f == g {
                Term::eq(x, y)
            } else {
                Term::bool(false)
            }
        }
        (Value::Float(x, _), Value::Scalar(y)) | (Value::Scalar(y), Value::Float(x, _)) => {
            if by_value && matches!(y.sort(), Sort::Int | Sort::Real) {
                Term::eq(x, y)
            } else {
                Term::bool(false)
            }
        }
        (Value::Scalar(x), Value::Scalar(y)) => {
            let num = |s: Sort| matches!(s, Sort::Int | Sort::Real);
            if x.sort() == y.sort() || (num(x.sort()) && num(y.sort())) {
                Term::eq(x, y)
            } else {
                Term::bool(false)
            }
        }
        (Value::Symbol(x), Value::Symbol(y)) => Term::bool(Arc::ptr_eq(x, y) || x == y),
        // Characters are immediate: `eql`, `equal` (and `eq`) compare their codes.
        (Value::Char(x), Value::Char(y)) => Term::eq(x, y),
        // A designator is an object (a CLOS instance in CRAM, a structure in the SBCL
        // prelude), which `equal` compares with `eq`. Each evaluation of `(a …)` makes a
        // new one, and a designator value is only ever passed on (shared), never copied
        // on a path, so the same object is the same `Arc`.
        (Value::Desig(x), Value::Desig(y)) => Term::bool(Arc::ptr_eq(x, y)),
        _ => Term::bool(false),
    }
}

/// Lisp printing, iterative (an explicit stack), so a list nested arbitrarily deep prints
/// without a deep native stack.
impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        enum Item<'a> {
            V(&'a Value),
            Text(&'static str),
            Key(&'a str),
        }
        let mut stack = vec![Item::V(self)];
        while let Some(item) = stack.pop() {
            let v = match item {
                Item::Text(t) => {
                    f.write_str(t)?;
                    continue;
                }
                Item::Key(k) => {
                    write!(f, " ({} ", k.trim_start_matches(':').to_lowercase())?;
                    continue;
                }
                Item::V(v) => v,
            };
            match v {
                Value::Scalar(t) => match t.as_bool() {
                    Some(true) => f.write_str("t")?,
                    Some(false) => f.write_str("nil")?,
                    None => write!(f, "{t}")?,
                },
                // As Lisp prints it where that is exact (`0.5`, `1.0d0`), else the exact value.
                Value::Float(t, fmt) => match t.as_real().and_then(|r| super::floats::print_float(r, *fmt)) {
                    Some(text) => f.write_str(&text)?,
                    None => write!(f, "{t}")?,
                },
                Value::Char(t) => f.write_str(&super::chars::display(t))?,
                Value::Symbol(s) => write!(f, "{}", s.to_lowercase())?,
                Value::List(l) => {
                    f.write_str("(")?;
                    stack.push(Item::Text(")"));
                    for (i, x) in l.iter().enumerate().rev() {
                        stack.push(Item::V(x));
                        if i > 0 {
                            stack.push(Item::Text(" "));
                        }
                    }
                }
                Value::Desig(d) => {
                    write!(f, "(a {}", d.kind.to_lowercase())?;
                    stack.push(Item::Text(")"));
                    for (k, x) in d.props.iter().rev() {
                        stack.push(Item::Text(")"));
                        stack.push(Item::V(x));
                        stack.push(Item::Key(k));
                    }
                }
            }
        }
        Ok(())
    }
}

/// Feeds `v` to `h`: equal values hash equally. A constant is hashed by its value (a term's id
/// is not stable: the interner forgets a term nobody holds, and the same constant made again
/// gets a new id), a symbolic term by its id (the state holds it, so it is stable while the
/// state lives; an equal term with another id only hashes differently, which is safe for the
/// scheduler's state matching). Nested lists are walked with an explicit stack.
///
/// Cells are hashed by `names`, their order of first occurrence over everything hashed with
/// it (one `CellNames` per state): states with the same aliasing structure hash equally
/// whatever the cells' ids, states where other lists share cells do not. A cell met before
/// ends its list's hashing: the rest of the list (cells and elements) was hashed then.
pub fn hash_value(v: &Value, h: &mut impl std::hash::Hasher, names: &mut super::cells::CellNames) {
    use std::hash::Hash;
    let mut memo = rustc_hash::FxHashMap::default();
    let mut todo = vec![v];
    while let Some(v) = todo.pop() {
        match v {
            Value::Scalar(t) => match t.as_const() {
                Some(c) => (0u8, c).hash(h),
                None => (4u8, t.structural_hash(&mut memo)).hash(h),
            },
            Value::Float(t, fmt) => match t.as_const() {
                Some(c) => (5u8, fmt, c).hash(h),
                None => (6u8, fmt, t.structural_hash(&mut memo)).hash(h),
            },
            Value::Char(t) => match t.as_const() {
                Some(c) => (7u8, c).hash(h),
                None => (8u8, t.structural_hash(&mut memo)).hash(h),
            },
            Value::Symbol(s) => (1u8, &**s).hash(h),
            Value::List(xs) => {
                (2u8, xs.len()).hash(h);
                let mut fresh = xs.len();
                for (i, c) in xs.cells().iter().enumerate() {
                    let (name, new) = names.name(*c);
                    (name, c.is_literal()).hash(h);
                    if !new {
                        fresh = i;
                        break;
                    }
                }
                todo.extend(xs[..fresh].iter().rev());
            }
            Value::Desig(d) => {
                (3u8, &*d.kind, d.props.len()).hash(h);
                for (k, _) in &d.props {
                    (**k).hash(h);
                }
                todo.extend(d.props.iter().rev().map(|(_, x)| x));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printing_is_lisp_and_handles_deep_nesting() {
        let sym = |s: &str| Value::Symbol(Arc::from(s));
        let d = Value::Desig(Arc::new(Designator {
            kind: Arc::from("ACTION"),
            props: vec![(Arc::from(":TYPE"), sym("GOING")), (Arc::from(":TO"), Value::list(vec![Value::bool(true)]))],
        }));
        let v = Value::list(vec![Value::Scalar(Term::int(1)), d, Value::nil(), Value::list(vec![sym("A")])]);
        assert_eq!(v.to_string(), "(1 (a action (type going) (to (t))) nil (a))");
        let mut deep = Value::nil();
        for _ in 0..200_000 {
            deep = Value::list(vec![deep]);
        }
        let text = std::thread::Builder::new()
            .stack_size(1 << 20)
            .spawn(move || {
                let t = deep.to_string();
                assert_eq!(equal(&deep, &deep).as_bool(), Some(true));
                t
            })
            .unwrap()
            .join()
            .unwrap();
        assert_eq!(text.len(), 2 * 200_000 + 3);
    }
}
