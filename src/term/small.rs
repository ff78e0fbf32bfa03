//! The concrete fast path (issue 11): Booleans and small integers are made without the
//! interner, and arithmetic and comparisons on them are done in `i64`.
//!
//! A plan computes mostly on concrete values (the agent's position, counters, indices); every
//! such operation used to build its result through [`super::intern::mk`]: a `BigInt`
//! allocation, a hash of it, a shard lock and a lookup — only to find the constant that was
//! there already. Here the constants `false`, `true` and the integers [`LO`]`..=`[`HI`] are
//! interned once, up front, and pinned (`handle.rs`); a constant in that range is an index
//! into the table (a copy of a pointer, no reference count: two workers used to fight over
//! these counts' cache lines). The table's terms are the interner's own nodes, so
//! hash-consing still holds (a term built either way is the same node, with the same id).
//!
//! The path can be switched off per thread ([`set_enabled`], `--concrete-fast-path off`),
//! which makes every operation take the general route again, to measure it.

use super::{intern, Const, Kind, Sort, Term};
use num::ToPrimitive;
use std::cell::Cell;
use std::sync::LazyLock;

/// The smallest and largest integer held in the table: indices, coordinates, counters and
/// the bounds of the plans' loops fall in this range.
pub const LO: i64 = -1024;
pub const HI: i64 = 4096;

struct Table {
    bools: [Term; 2],
    ints: Box<[Term]>,
}

static TABLE: LazyLock<Table> = LazyLock::new(|| Table {
    bools: [
        intern::mk(Sort::Bool, Kind::Const(Const::Bool(false))).pin(),
        intern::mk(Sort::Bool, Kind::Const(Const::Bool(true))).pin(),
    ],
    ints: (LO..=HI).map(|i| intern::mk(Sort::Int, Kind::Const(Const::Int(i.into()))).pin()).collect(),
});

thread_local! {
    static ENABLED: Cell<bool> = const { Cell::new(true) };
}

/// Turns the fast path on or off for terms built on this thread; returns the previous
/// setting. The engine sets it from its options on every thread that runs a path.
pub fn set_enabled(on: bool) -> bool {
    ENABLED.with(|e| e.replace(on))
}

/// Whether terms built on this thread take the fast path.
pub fn enabled() -> bool {
    ENABLED.with(|e| e.get())
}

/// The Boolean constant `b`, if the fast path is on.
#[inline]
pub(super) fn bool(b: bool) -> Option<Term> {
    enabled().then(|| TABLE.bools[b as usize].clone())
}

/// The integer constant `i` from the table, if it is in range (and the fast path is on).
#[inline]
pub(super) fn int(i: i64) -> Option<Term> {
    if !(LO..=HI).contains(&i) || !enabled() {
        return None;
    }
    Some(TABLE.ints[(i - LO) as usize].clone())
}

/// The integer constant `i`: from the table when possible, else interned.
pub(super) fn int_or_mk(i: i64) -> Term {
    int(i).unwrap_or_else(|| intern::mk(Sort::Int, Kind::Const(Const::Int(i.into()))))
}

/// The value of an integer constant that fits an `i64` (both operands of an operation having
/// one is the case the fast path handles; [`pair`] checks that it is on).
#[inline]
pub(super) fn value(t: &Term) -> Option<i64> {
    match t.as_const() {
        Some(Const::Int(i)) => i.to_i64(),
        _ => None,
    }
}

/// Both operands as `i64`s, if the fast path is on and both are small enough.
#[inline]
pub(super) fn pair(a: &Term, b: &Term) -> Option<(i64, i64)> {
    if !enabled() {
        return None;
    }
    Some((value(a)?, value(b)?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use num::BigInt;

    /// The table's constants and the interner's are one node each, with the fast path on or
    /// off, inside the range, at its edges and outside it.
    #[test]
    fn table_terms_are_the_interners_nodes() {
        let prev = set_enabled(true);
        for i in [LO - 1, LO, -1, 0, 1, 77, HI, HI + 1, i64::MAX, i64::MIN] {
            let fast = Term::int(i);
            set_enabled(false);
            let slow = Term::constant(Const::Int(BigInt::from(i)));
            set_enabled(true);
            assert_eq!(fast, slow, "{i}");
            assert_eq!(fast.as_int(), Some(&BigInt::from(i)));
        }
        for b in [false, true] {
            let fast = Term::bool(b);
            set_enabled(false);
            assert_eq!(fast, Term::bool(b));
            set_enabled(true);
        }
        set_enabled(prev);
    }

    /// Every operation with the fast path gives the term the general route gives, over
    /// operands around the table's edges and `i64`'s (where checked arithmetic overflows).
    #[test]
    fn fast_operations_equal_the_general_ones() {
        let prev = set_enabled(true);
        let vals =
            [i64::MIN, i64::MIN + 1, -4097, LO - 1, LO, -3, -1, 0, 1, 2, 7, HI - 1, HI, HI + 1, 1 << 40, i64::MAX];
        type Op = fn(&Term, &Term) -> Term;
        let ops: [(&str, Op); 8] = [
            ("add", Term::add),
            ("sub", Term::sub),
            ("mul", Term::mul),
            ("lt", Term::lt),
            ("le", Term::le),
            ("eq", Term::eq),
            ("floor_div", Term::floor_div),
            ("floor_mod", Term::floor_mod),
        ];
        for &x in &vals {
            for &y in &vals {
                for (name, op) in &ops {
                    if name.starts_with("floor") && y == 0 {
                        continue;
                    }
                    set_enabled(true);
                    let fast = op(&Term::int(x), &Term::int(y));
                    set_enabled(false);
                    let slow = op(&Term::int(x), &Term::int(y));
                    assert_eq!(fast, slow, "{name} {x} {y}");
                }
            }
            set_enabled(true);
            let fast = Term::neg(&Term::int(x));
            set_enabled(false);
            assert_eq!(fast, Term::neg(&Term::int(x)), "neg {x}");
        }
        set_enabled(prev);
    }
}
