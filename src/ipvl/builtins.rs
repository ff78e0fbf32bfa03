//! The names of IPVL's built-in functions: part of the intermediate language (a call of one
//! of these names needs no definition), so both the compiler (which must not name a user
//! function like one) and the engine (which implements them) read this one list.

/// Names of the built-ins, for documentation, the compiler and the engine.
pub const BUILTINS: &[&str] = &[
    "truthy",
    "null",
    "list",
    "cons",
    "car",
    "cdr",
    "nth",
    "length",
    "append",
    "reverse",
    "equal",
    "symbol",
    "designator",
    "desig_prop",
    "abs",
    "min",
    "max",
    "truncate",
    "rem",
    "format",
    "error",
    "set_nth",
    "listp",
    "numberp",
    "symbolp",
    "stringp",
    "type_error",
    "check_number",
    "check_integer",
    "typep",
    "eql",
    "wrong_arity",
];
