//! IPVL resolved when a run starts (issue 11, the paper's "compiled symbolic simulation"):
//! what the interpreter would otherwise look up or build again at every execution of an
//! instruction. Labels and user functions are already indices in IPVL (the parser and the
//! compiler resolve them); here the built-in each name calls, and the term of every constant
//! operand that the concrete fast path does not make for free (strings, reals, large
//! integers), are computed once per run.

use crate::ipvl::{builtins::BUILTINS, Expr, InstrKind, Operand, Program};
use crate::term::Term;
use rustc_hash::FxHashMap;

/// The resolved program: built-ins by IPVL name index, constant terms by operand address.
pub struct Resolved {
    builtin_of: Vec<Option<&'static str>>,
    /// Keyed by the operand's address in the program, which outlives the run (the terms are
    /// held here, so the interner keeps them and ids stay stable).
    constants: FxHashMap<usize, Term>,
}

impl Resolved {
    pub fn new(prog: &Program) -> Resolved {
        let builtin_of = prog.names.iter().map(|n| BUILTINS.iter().copied().find(|b| *b == &**n)).collect();
        let mut constants = FxHashMap::default();
        let all = prog.top.iter().chain(prog.functions.iter().flat_map(|f| f.body.iter()));
        for i in all {
            let mut add = |o: &Operand| {
                let t = match o {
                    Operand::Str(s) => Term::string(s),
                    Operand::Real(r) | Operand::Float(r, _) => Term::real(r.clone()),
                    Operand::Int(i) => Term::int(i.clone()),
                    Operand::Var(_) | Operand::Bool(_) => return,
                };
                // Pinned: every worker clones these at every execution (`term/handle.rs`).
                constants.insert(o as *const Operand as usize, t.pin());
            };
            match &i.kind {
                InstrKind::Assign { expr, .. } => match expr {
                    Expr::Operand(o) | Expr::Unary(_, o) => add(o),
                    Expr::Binary(_, a, b) => {
                        add(a);
                        add(b);
                    }
                    Expr::Call(c) => c.args.iter().for_each(add),
                },
                InstrKind::Sym(_, _, Some(o))
                | InstrKind::If { cond: o, .. }
                | InstrKind::Assume(o)
                | InstrKind::Assert(o, _)
                | InstrKind::Return(o) => add(o),
                InstrKind::Call(c) => c.args.iter().for_each(add),
                InstrKind::Label(_) | InstrKind::Unlet(_) | InstrKind::Sym(_, _, None) | InstrKind::Goto { .. } => {}
            }
        }
        Resolved { builtin_of, constants }
    }

    /// The built-in a call of IPVL name `n` runs, if any.
    pub fn builtin(&self, n: crate::ipvl::Name) -> Option<&'static str> {
        self.builtin_of.get(n.0 as usize).copied().flatten()
    }

    /// The term of constant operand `o` (an operand of the program this was made from).
    pub fn constant(&self, o: &Operand) -> Option<&Term> {
        self.constants.get(&(o as *const Operand as usize))
    }
}

/// A built-in call the `builtins` fast path runs without the general call (`interp/hot.rs`):
/// its arguments are read in place instead of cloned into a vector, and the built-in is known
/// without a look-up by name. Only calls whose argument count is the built-in's are decoded,
/// so a wrong count still gets the general path's `arity` violation.
pub enum Hot {
    /// `symbol("NAME")`: the compiler's quoted symbol (`'foo`, `:key`, a `case` key), made
    /// once per run.
    Const(crate::engine::value::Value),
    Null,
    Truthy,
    Numberp,
    /// `check_number(x, "op")`; a non-number takes the general path (which reports it).
    CheckNumber,
    Car,
    Cdr,
    /// `eq`/`eql` of two symbols or Booleans (`equal` of them; anything else, whose identity
    /// or boxing the general call checks, takes the general path).
    Eq,
}

/// The [`Hot`] call of each instruction, by body (0: top level, `k + 1`: function `k`) and
/// instruction index.
pub struct HotCalls(Vec<Vec<Option<Hot>>>);

impl HotCalls {
    pub fn new(prog: &Program) -> HotCalls {
        let decode = |i: &crate::ipvl::Instr| -> Option<Hot> {
            let InstrKind::Assign { expr: Expr::Call(c), .. } = &i.kind else { return None };
            if c.target.is_some() {
                return None;
            }
            let name = prog.name(c.func);
            Some(match (name, &c.args[..]) {
                ("symbol", [Operand::Str(s)]) => Hot::Const(crate::engine::value::Value::Symbol(s.clone())),
                ("null", [_]) => Hot::Null,
                ("truthy", [_]) => Hot::Truthy,
                ("numberp", [_]) => Hot::Numberp,
                ("check_number", [_, Operand::Str(_)]) => Hot::CheckNumber,
                ("car", [_]) => Hot::Car,
                ("cdr", [_]) => Hot::Cdr,
                ("eq" | "eql", [_, _]) => Hot::Eq,
                _ => return None,
            })
        };
        let bodies = std::iter::once(&prog.top).chain(prog.functions.iter().map(|f| &f.body));
        HotCalls(bodies.map(|b| b.iter().map(decode).collect()).collect())
    }

    /// The hot call at instruction `ip` of function `f` (`None`: the top level), if any.
    #[inline]
    pub fn at(&self, f: Option<crate::ipvl::FuncId>, ip: usize) -> Option<&Hot> {
        let b = f.map_or(0, |k| k + 1);
        self.0.get(b)?.get(ip)?.as_ref()
    }
}
