//! Cells of the variable map (paper §III-D1). Values are dynamically typed; the type of a
//! value is always concrete (a `sym` declares it), only its contents may be symbolic.

use crate::term::{Sort, Term};

#[derive(Clone, Debug)]
pub enum Value {
    /// A Boolean, integer, real or string; its sort is the term's.
    Scalar(Term),
}

impl Value {
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Scalar(t) => match t.sort() {
                Sort::Bool => "bool",
                Sort::Int => "int",
                Sort::Real => "real",
                Sort::Str => "string",
            },
        }
    }

    pub fn term(&self) -> &Term {
        match self {
            Value::Scalar(t) => t,
        }
    }

    pub fn sort(&self) -> Sort {
        self.term().sort()
    }

    pub fn is_number(&self) -> bool {
        matches!(self.sort(), Sort::Int | Sort::Real)
    }
}
