//! Argument counts of the built-in *functions* the compiler compiles inline. A call with a
//! wrong count is not a compile error: SBCL compiles it with a warning and signals a
//! `program-error` only when the call runs, so seecer warns and compiles a run-time `arity`
//! violation (after evaluating the arguments, as the call would).

use super::*;

/// (name, least, most) arguments; `None` for no upper bound.
const ARITIES: &[(&str, usize, Option<usize>)] = &[
    ("CONS", 2, Some(2)),
    ("CAR", 1, Some(1)),
    ("FIRST", 1, Some(1)),
    ("CDR", 1, Some(1)),
    ("REST", 1, Some(1)),
    ("SECOND", 1, Some(1)),
    ("THIRD", 1, Some(1)),
    ("NTH", 2, Some(2)),
    ("LENGTH", 1, Some(1)),
    ("REVERSE", 1, Some(1)),
    ("EQ", 2, Some(2)),
    ("EQL", 2, Some(2)),
    ("EQUAL", 2, Some(2)),
    ("LISTP", 1, Some(1)),
    ("CONSP", 1, Some(1)),
    ("NUMBERP", 1, Some(1)),
    ("SYMBOLP", 1, Some(1)),
    ("STRINGP", 1, Some(1)),
    ("NOT", 1, Some(1)),
    ("NULL", 1, Some(1)),
    ("ENDP", 1, Some(1)),
    ("1+", 1, Some(1)),
    ("1-", 1, Some(1)),
    ("-", 1, None),
    ("/", 1, None),
    ("MOD", 2, Some(2)),
    ("REM", 2, Some(2)),
    ("FLOOR", 1, Some(2)),
    ("TRUNCATE", 1, Some(2)),
    ("CEILING", 1, Some(2)),
    ("ROUND", 1, Some(2)),
    ("EXPT", 2, Some(2)),
    ("INTEGERP", 1, Some(1)),
    ("RATIONALP", 1, Some(1)),
    ("REALP", 1, Some(1)),
    ("FLOATP", 1, Some(1)),
    ("FLOAT", 1, Some(2)),
    ("RATIONAL", 1, Some(1)),
    ("MIN", 1, None),
    ("MAX", 1, None),
    ("ABS", 1, Some(1)),
    ("=", 1, None),
    ("/=", 1, None),
    ("<", 1, None),
    (">", 1, None),
    ("<=", 1, None),
    (">=", 1, None),
    ("ZEROP", 1, Some(1)),
    ("PLUSP", 1, Some(1)),
    ("MINUSP", 1, Some(1)),
    ("EVENP", 1, Some(1)),
    ("ODDP", 1, Some(1)),
    ("DESIG-PROP-VALUE", 2, Some(2)),
];

/// The argument counts built-in function `name` accepts, if it has a fixed range.
pub(super) fn arity(name: &str) -> Option<(usize, Option<usize>)> {
    ARITIES.iter().find(|(n, _, _)| *n == name).map(|&(_, lo, hi)| (lo, hi))
}

impl Lower<'_> {
    /// For a call of built-in `name` with a count it does not accept: a warning, then the
    /// arguments and an `arity` violation at run time. `None` if the count is right.
    pub(super) fn wrong_builtin_arity(&mut self, f: &Form, name: &str, args: &[Form]) -> Option<R<Val>> {
        let (lo, hi) = arity(name)?;
        if args.len() >= lo && hi.is_none_or(|h| args.len() <= h) {
            return None;
        }
        let shown = name.to_lowercase();
        let takes = match hi {
            Some(h) if h == lo => format!("{lo}"),
            Some(h) => format!("{lo} to {h}"),
            None => format!("at least {lo}"),
        };
        let r = self.rel(f);
        self.diag(
            Severity::Warning,
            r,
            format!(
                "`{shown}` takes {takes} argument{} but is called with {}: the call signals an error when it runs",
                if takes == "1" || takes.ends_with(" 1") { "" } else { "s" },
                args.len()
            ),
        );
        Some((|| {
            let vals = self.args(args)?;
            let mut ops = vec![Operand::Str(Arc::from(shown.as_str()))];
            ops.extend(vals.into_iter().map(|v| v.op));
            self.call_builtin("wrong_arity", ops);
            Ok(Val::nil())
        })())
    }
}
