//! IPVL, the Intermediate Plan Verification Language (paper §III-C): an assembly-like,
//! dynamically typed language of assignments, labels, gotos, calls and the verification
//! instructions `sym`, `assume` and `assert`. This module holds its syntax tree, the parser
//! (text → [`Program`]) and the printer ([`Program`] → text). It knows nothing of execution.

pub mod builtins;
mod lexer;
pub mod opt;
mod parser;
pub mod postdom;
mod print;

pub use parser::parse;

use crate::diag::FileId;
use num::{BigInt, BigRational};
use std::sync::Arc;

/// Index into [`Program::names`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Name(pub u32);

/// Index into [`Program::functions`].
pub type FuncId = usize;

/// Where an instruction came from, an absolute position: a file of [`Program::files`] (by
/// index: the program's own compact handle for the [`FileId`] there), a 1-based line and
/// column, and the byte range `start..end` in that file. For parsed IPVL this is the IPVL
/// statement; for compiled plans it is the Lisp form (or the location a `# file:line:col`
/// comment names, whose byte range the comment does not give: empty at 0). The compiler's
/// fragments hold positions relative to their form instead (`compile::FormSpan`, see
/// [`Instr`]'s parameter) and turn them into `Loc`s when the program is assembled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Loc {
    pub file: u32,
    pub line: u32,
    pub col: u32,
    pub start: u32,
    pub end: u32,
}

impl Loc {
    /// The start of file `file` (1:1, an empty range): where code is attributed that the
    /// compiler adds and no form wrote (bindings at the start of the program).
    pub fn start_of(file: u32) -> Loc {
        Loc { file, line: 1, col: 1, start: 0, end: 0 }
    }

    /// The byte range `start..end`.
    pub fn range(&self) -> crate::diag::TextRange {
        crate::diag::range(self.start, self.end)
    }
}

/// A whole IPVL program: top-level statements plus function definitions.
#[derive(Clone, Debug, Default)]
pub struct Program {
    /// The files instructions come from; a [`Loc::file`] indexes this list.
    pub files: Vec<FileId>,
    pub names: Vec<Arc<str>>,
    /// Top-level code; execution starts at its first instruction.
    pub top: Vec<Instr>,
    pub functions: Vec<Function>,
    /// The source-language name an IPVL name stands for (a compiled plan's `*world-size*` for
    /// `g_world_size`), for messages; names without an entry are shown as they are.
    pub source_names: std::collections::BTreeMap<Name, Arc<str>>,
    /// The source spans each instruction stands for besides its own, by body (0: the
    /// top-level code, `f + 1`: function `f`): what `opt` removed in front of it when the
    /// removed instruction had another span. Observers see them before the instruction
    /// (`engine::observer`), so coverage is the unoptimised program's. Empty when parsed or
    /// compiled.
    pub covers: Vec<Covers>,
}

/// One body's extra spans per instruction (see [`Program::covers`]), flattened: instruction
/// `i`'s are `locs[start[i]..start[i + 1]]`; no entries at all when none has any.
#[derive(Clone, Debug, Default)]
pub struct Covers {
    start: Vec<u32>,
    locs: Vec<Loc>,
}

impl Covers {
    /// From a list per instruction (empty if no instruction has one).
    pub fn of(per_instr: &[Vec<Loc>]) -> Covers {
        if per_instr.iter().all(Vec::is_empty) {
            return Covers::default();
        }
        let mut c = Covers { start: Vec::with_capacity(per_instr.len() + 1), locs: Vec::new() };
        for l in per_instr {
            c.start.push(c.locs.len() as u32);
            c.locs.extend_from_slice(l);
        }
        c.start.push(c.locs.len() as u32);
        c
    }

    /// No instruction has extra spans.
    pub fn is_empty(&self) -> bool {
        self.locs.is_empty()
    }

    /// Instruction `ip`'s extra spans.
    #[inline]
    pub fn at(&self, ip: usize) -> &[Loc] {
        match (self.start.get(ip), self.start.get(ip + 1)) {
            (Some(&a), Some(&b)) => self.locs.get(a as usize..b as usize).unwrap_or(&[]),
            _ => &[],
        }
    }
}

/// A function; `L` is the type of its positions (absolute [`Loc`]s in a program).
#[derive(Clone, Debug)]
pub struct Function<L = Loc> {
    pub name: Name,
    /// The name in the source language (a Lisp `defun`'s), shown in call stacks.
    pub display: Option<Arc<str>>,
    pub params: Vec<Name>,
    pub body: Vec<Instr<L>>,
    pub loc: L,
}

/// An instruction and where it came from: an absolute [`Loc`] in a program; in a compiler
/// fragment, a position relative to its form.
#[derive(Clone, Debug)]
pub struct Instr<L = Loc> {
    pub kind: InstrKind,
    pub loc: L,
}

/// The type of a `sym` instruction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SymType {
    Int,
    Real,
    Bool,
    Str,
}

#[derive(Clone, Debug)]
pub enum InstrKind {
    /// A jump target; executes as a no-op.
    Label(Name),
    /// `x := e;` (`is_let == false`) or `let x := e;`.
    Assign {
        dst: Name,
        expr: Expr,
        is_let: bool,
    },
    Unlet(Name),
    /// `sym x T;` or, as an extension, `sym x T name;` where the operand (a string) is the
    /// name the value gets in counterexamples (default: the variable's name).
    Sym(Name, SymType, Option<Operand>),
    /// `if c goto l;` with `target` the index of the label instruction in the same body.
    If {
        cond: Operand,
        label: Name,
        target: usize,
    },
    Goto {
        label: Name,
        target: usize,
    },
    Assume(Operand),
    /// `assert c;` or, as an extension, `assert c "message";`.
    Assert(Operand, Option<Arc<str>>),
    Return(Operand),
    /// A call whose result is dropped.
    Call(Call),
}

#[derive(Clone, Debug)]
pub enum Expr {
    Operand(Operand),
    Binary(BinOp, Operand, Operand),
    Unary(UnOp, Operand),
    Call(Call),
}

#[derive(Clone, Debug)]
pub struct Call {
    pub func: Name,
    /// Resolved at parse time; `None` means an unknown function (a violation when executed).
    pub target: Option<FuncId>,
    pub args: Vec<Operand>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Operand {
    Var(Name),
    Int(BigInt),
    /// An exact rational (a Lisp ratio, or an integer when its value is one).
    Real(BigRational),
    /// A Lisp float, by its exact value: the text `1.5f0` (single) or `1.5d0` (double).
    Float(BigRational, FloatFormat),
    Bool(bool),
    Str(Arc<str>),
}

/// Which float type a float is (Lisp's `single-float` or `double-float`; SBCL's short and
/// long floats are these two). Part of the value, never of a term: `(eql 1.0 1.0d0)` is false.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FloatFormat {
    Single,
    Double,
}

impl FloatFormat {
    /// The format of the result of an operation on floats of formats `self` and `o` (float
    /// contagion: the wider one).
    pub fn max(self, o: FloatFormat) -> FloatFormat {
        if self == FloatFormat::Double || o == FloatFormat::Double {
            FloatFormat::Double
        } else {
            FloatFormat::Single
        }
    }
    /// The exponent marker IPVL (and Lisp's printer) writes: `f` or `d`.
    pub fn marker(self) -> char {
        match self {
            FloatFormat::Single => 'f',
            FloatFormat::Double => 'd',
        }
    }
    /// The Lisp type name (`SINGLE-FLOAT`, `DOUBLE-FLOAT`).
    pub fn lisp_type(self) -> &'static str {
        match self {
            FloatFormat::Single => "SINGLE-FLOAT",
            FloatFormat::Double => "DOUBLE-FLOAT",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    IntDiv,
    Mod,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    /// `==`: `=`, except that a float never equals a rational (Lisp's `eql` on numbers; `case`
    /// keys). `=` compares numbers by value across kinds, as Lisp's `=`.
    Eql,
    And,
    Or,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum UnOp {
    Not,
    Neg,
}

impl BinOp {
    pub fn text(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::IntDiv => "div",
            BinOp::Mod => "mod",
            BinOp::Lt => "<",
            BinOp::Le => "<=",
            BinOp::Gt => ">",
            BinOp::Ge => ">=",
            BinOp::Eq => "=",
            BinOp::Ne => "!=",
            BinOp::Eql => "==",
            BinOp::And => "and",
            BinOp::Or => "or",
        }
    }
}

impl SymType {
    pub fn text(self) -> &'static str {
        match self {
            SymType::Int => "int",
            SymType::Real => "real",
            SymType::Bool => "bool",
            SymType::Str => "string",
        }
    }
}

impl Program {
    pub fn name(&self, n: Name) -> &str {
        self.names.get(n.0 as usize).map(|s| &**s).unwrap_or("?")
    }

    /// The name to show for `n` in messages: the source name it stands for, else itself.
    pub fn source_name(&self, n: Name) -> &str {
        self.source_names.get(&n).map(|s| &**s).unwrap_or_else(|| self.name(n))
    }

    pub fn file(&self, loc: Loc) -> &str {
        self.files.get(loc.file as usize).map(|s| s.as_str()).unwrap_or("?")
    }

    /// The id of the file `loc` is in.
    pub fn file_id(&self, loc: Loc) -> Option<&FileId> {
        self.files.get(loc.file as usize)
    }

    /// The body of `f`, or the top-level code for `None`.
    pub fn body(&self, f: Option<FuncId>) -> &[Instr] {
        match f {
            None => &self.top,
            Some(i) => &self.functions[i].body,
        }
    }

    /// The extra spans instruction `ip` of body `f` stands for ([`Program::covers`]).
    #[inline]
    pub fn covered(&self, f: Option<FuncId>, ip: usize) -> &[Loc] {
        let b = f.map_or(0, |f| f + 1);
        self.covers.get(b).map_or(&[], |c| c.at(ip))
    }

    /// The counterexample name and type of every `sym` whose name is known statically, in
    /// program order, each name once. (A `sym` named by a variable is named at run time.)
    pub fn syms(&self) -> Vec<(Arc<str>, SymType)> {
        let mut out: Vec<(Arc<str>, SymType)> = Vec::new();
        let all = self.top.iter().chain(self.functions.iter().flat_map(|f| f.body.iter()));
        for i in all {
            let (name, t) = match &i.kind {
                InstrKind::Sym(n, t, None) => (self.names[n.0 as usize].clone(), *t),
                InstrKind::Sym(_, t, Some(Operand::Str(s))) => (s.clone(), *t),
                _ => continue,
            };
            if !out.iter().any(|(m, _)| *m == name) {
                out.push((name, t));
            }
        }
        out
    }
}

pub(crate) use print::operand as print_operand;
pub use print::print;
