//! IPVL text → [`Program`]. Resolves labels (per function; the top level is one scope) and
//! function names; an unknown function is left for the engine to report when it is called.

use super::lexer::{lex, Tok, Token};
use super::*;
use crate::diag::{range, Diagnostic, FileId, LineIndex, Severity};
use rustc_hash::FxHashMap;

const RESERVED: &[&str] = &[
    "defun", "end", "let", "unlet", "sym", "if", "goto", "assume", "assert", "return", "div", "mod", "and", "or",
    "not", "true", "false",
];

/// At most this many errors are reported for one file (the rest would mostly follow from them).
const MAX_ERRORS: usize = 100;

/// Parses IPVL `text` read from `file`, reporting every error it can recover from (at most
/// [`MAX_ERRORS`], never none): a bad statement is skipped to its `;`, a bad function header
/// to its `end defun;`, and every undefined label is named.
pub fn parse(file: &str, text: &str) -> Result<Program, Vec<Diagnostic>> {
    let index = LineIndex::new(text);
    let id = FileId::new(file);
    // A lexer error is at the character it cannot go on from (an unexpected character, the
    // opening quote of an unterminated string, …): that character's range.
    let lex_err = |at: usize, message: String| {
        let end = at + text.get(at..).and_then(|r| r.chars().next()).map_or(0, char::len_utf8);
        Diagnostic::in_text(id.clone(), text, &index, range(at as u32, end as u32), Severity::Error, message)
    };
    let (toks, comments) = lex(text).map_err(|(at, m)| vec![lex_err(at, m)])?;
    let mut loc_comments = FxHashMap::default();
    let mut sources: Vec<(String, String)> = Vec::new();
    for (at, c) in comments {
        if let Some(s) = parse_source_comment(&c) {
            sources.push(s);
        } else if let Some(l) = parse_loc_comment(&c) {
            loc_comments.insert(index.line_col(text, at).0, l);
        }
    }
    let mut p = Parser {
        loc_comments,
        toks,
        pos: 0,
        prog: Program { files: vec![id.clone()], ..Program::default() },
        names: FxHashMap::default(),
        index: &index,
        text,
    };
    let mut calls: Vec<(bool, usize, usize, usize)> = Vec::new(); // (in fn, fn index, instr, at)
    let mut fn_names: FxHashMap<Name, (FuncId, usize)> = FxHashMap::default();
    let mut top_labels = Labels::default();
    let mut errors: Vec<Diagnostic> = Vec::new();
    while errors.len() < MAX_ERRORS {
        match p.peek() {
            Tok::Eof => break,
            Tok::Ident(s) if s == "defun" => {
                if let Err(e) = defun(&mut p, &mut calls, &mut fn_names, &mut errors) {
                    errors.push(e);
                    p.skip_function();
                }
            }
            Tok::Ident(s) if s == "end" => {
                errors.push(p.err(p.at(), "`end defun` without a matching `defun`".into()));
                p.skip_past_semi();
            }
            _ => {
                let idx = p.prog.top.len();
                match p.stmt(&mut top_labels, idx) {
                    Ok((instr, call_at)) => {
                        if let Some(c) = call_at {
                            calls.push((false, 0, idx, c));
                        }
                        p.prog.top.push(instr);
                    }
                    Err(e) => {
                        errors.push(e);
                        p.skip_past_semi();
                    }
                }
            }
        }
    }
    let mut top = std::mem::take(&mut p.prog.top);
    for (at, m) in top_labels.resolve(&mut top) {
        errors.push(p.err(at, m));
    }
    p.prog.top = top;
    if !errors.is_empty() {
        errors.truncate(MAX_ERRORS);
        return Err(errors);
    }
    finish(p, calls, fn_names, sources)
}

type Calls = Vec<(bool, usize, usize, usize)>;

/// `defun NAME(PARAMS) … end defun;`. A bad statement in the body is recorded in `errors` and
/// skipped; an error in the header or the structure is returned (the caller skips the function).
fn defun(
    p: &mut Parser,
    calls: &mut Calls,
    fn_names: &mut FxHashMap<Name, (FuncId, usize)>,
    errors: &mut Vec<Diagnostic>,
) -> Result<(), Diagnostic> {
    let index = p.index;
    let text = p.text;
    let at = p.at();
    p.bump();
    let (name, name_at) = p.ident("a function name")?;
    p.expect(Tok::LParen)?;
    let mut params: Vec<Name> = Vec::new();
    if *p.peek() != Tok::RParen {
        loop {
            let (param, pat) = p.ident("a parameter name")?;
            if params.contains(&param) {
                return Err(p.err(pat, format!("duplicate parameter `{}`", p.prog.name(param))));
            }
            params.push(param);
            if *p.peek() == Tok::Comma {
                p.bump();
            } else {
                break;
            }
        }
    }
    p.expect(Tok::RParen)?;
    let fid = p.prog.functions.len();
    if let Some(&(_, prev)) = fn_names.get(&name) {
        let (l, _) = index.line_col(text, prev);
        return Err(p.err(name_at, format!("function `{}` is already defined on line {l}", p.prog.name(name))));
    }
    fn_names.insert(name, (fid, name_at));
    let loc = p.loc(at);
    let mut body = Vec::new();
    let mut labels = Labels::default();
    loop {
        match p.peek() {
            Tok::Ident(s) if s == "end" => {
                p.bump();
                match p.peek() {
                    Tok::Ident(s) if s == "defun" => p.bump(),
                    _ => return Err(p.unexpected("`defun` after `end`")),
                }
                p.expect(Tok::Semi)?;
                break;
            }
            Tok::Eof => {
                return Err(p.err(at, format!("`defun {}` has no `end defun;`", p.prog.name(name))));
            }
            Tok::Ident(s) if s == "defun" => {
                return Err(p.err(p.at(), "functions cannot be nested: missing `end defun;`".into()));
            }
            _ => match p.stmt(&mut labels, body.len()) {
                Ok((instr, call_at)) => {
                    if let Some(c) = call_at {
                        calls.push((true, fid, body.len(), c));
                    }
                    body.push(instr);
                }
                Err(e) => {
                    errors.push(e);
                    if errors.len() >= MAX_ERRORS {
                        return Ok(());
                    }
                    p.skip_past_semi();
                }
            },
        }
    }
    for (at, m) in labels.resolve(&mut body) {
        errors.push(p.err(at, m));
    }
    p.prog.functions.push(Function { name, display: None, params, body, loc });
    Ok(())
}

/// Resolves call targets and source names of a program that parsed without errors.
fn finish(
    mut p: Parser,
    calls: Calls,
    fn_names: FxHashMap<Name, (FuncId, usize)>,
    sources: Vec<(String, String)>,
) -> Result<Program, Vec<Diagnostic>> {
    // Resolve call targets now that every function is known.
    for (in_fn, fid, i, _at) in calls {
        let instr = if in_fn { &mut p.prog.functions[fid].body[i] } else { &mut p.prog.top[i] };
        let call = match &mut instr.kind {
            InstrKind::Call(c) => c,
            InstrKind::Assign { expr: Expr::Call(c), .. } => c,
            _ => continue,
        };
        call.target = fn_names.get(&call.func).map(|&(f, _)| f);
    }
    // The source names of a compiled plan (for messages and call stacks).
    for (ipvl, source) in sources {
        if let Some(&n) = p.names.get(&ipvl) {
            p.prog.source_names.insert(n, Arc::from(source.as_str()));
        }
    }
    for f in &mut p.prog.functions {
        f.display = p.prog.source_names.get(&f.name).cloned();
    }
    Ok(p.prog)
}

/// `# source NAME = SOURCE-NAME` (as `seecer compile` writes) → (NAME, SOURCE-NAME).
fn parse_source_comment(c: &str) -> Option<(String, String)> {
    let body = c.strip_prefix('#')?.trim_start().strip_prefix("source ")?;
    let (ipvl, source) = body.split_once(" = ")?;
    let ipvl = ipvl.trim();
    if ipvl.is_empty() || !ipvl.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') || source.is_empty() {
        return None;
    }
    Some((ipvl.to_string(), source.to_string()))
}

#[derive(Default)]
struct Labels {
    defs: FxHashMap<Name, (usize, usize)>,
    uses: Vec<(usize, Name, usize)>,
    names: FxHashMap<Name, String>,
}

impl Labels {
    /// Sets jump targets; the undefined labels used, each with its position.
    fn resolve(self, body: &mut [Instr]) -> Vec<(usize, String)> {
        let mut errors = Vec::new();
        for (i, label, at) in self.uses {
            let Some(&(target, _)) = self.defs.get(&label) else {
                let n = self.names.get(&label).cloned().unwrap_or_default();
                errors.push((at, format!("undefined label `{n}`")));
                continue;
            };
            if let Some(InstrKind::If { target: t, .. } | InstrKind::Goto { target: t, .. }) =
                body.get_mut(i).map(|x| &mut x.kind)
            {
                *t = target;
            }
        }
        errors
    }
}

/// `# file:line:col` (as `seecer compile` writes) → (file, line, col).
fn parse_loc_comment(c: &str) -> Option<(String, u32, u32)> {
    let body = c.strip_prefix('#')?.trim();
    let mut parts = body.rsplitn(3, ':');
    let col: u32 = parts.next()?.parse().ok()?;
    let line: u32 = parts.next()?.parse().ok()?;
    let file = parts.next()?;
    if file.is_empty() || file.contains(char::is_whitespace) || line == 0 || col == 0 {
        return None;
    }
    Some((file.to_string(), line, col))
}

struct Parser<'a> {
    /// Instruction lines that carry a `# file:line:col` comment, by line.
    loc_comments: FxHashMap<u32, (String, u32, u32)>,
    toks: Vec<Token>,
    pos: usize,
    prog: Program,
    names: FxHashMap<String, Name>,
    index: &'a LineIndex,
    text: &'a str,
}

impl Parser<'_> {
    fn peek(&self) -> &Tok {
        &self.toks[self.pos.min(self.toks.len() - 1)].tok
    }
    fn peek2(&self) -> &Tok {
        &self.toks[(self.pos + 1).min(self.toks.len() - 1)].tok
    }
    fn at(&self) -> usize {
        self.toks[self.pos.min(self.toks.len() - 1)].at
    }
    fn bump(&mut self) {
        if self.pos < self.toks.len() - 1 {
            self.pos += 1;
        }
    }
    /// Error recovery: past the next `;` (or to the end).
    fn skip_past_semi(&mut self) {
        while !matches!(self.peek(), Tok::Semi | Tok::Eof) {
            self.bump();
        }
        self.bump();
    }
    /// Error recovery in a function: past its `end defun;` (or to the end).
    fn skip_function(&mut self) {
        loop {
            match self.peek() {
                Tok::Eof => return,
                Tok::Ident(s) if s == "end" && matches!(self.peek2(), Tok::Ident(d) if d == "defun") => {
                    self.bump();
                    self.bump();
                    if *self.peek() == Tok::Semi {
                        self.bump();
                    }
                    return;
                }
                _ => self.bump(),
            }
        }
    }
    fn loc(&mut self, at: usize) -> Loc {
        let (line, col) = self.index.line_col(self.text, at);
        if let Some((file, l, c)) = self.loc_comments.get(&line).cloned() {
            let id = FileId::normalized(&file);
            let idx = match self.prog.files.iter().position(|f| *f == id) {
                Some(i) => i,
                None => {
                    self.prog.files.push(id);
                    self.prog.files.len() - 1
                }
            };
            return Loc { file: idx as u32, line: l, col: c, start: 0, end: 0 };
        }
        Loc { file: 0, line, col, start: at as u32, end: at as u32 }
    }
    /// The end of the previous token (to close a statement's byte range).
    fn prev_end(&self) -> u32 {
        match self.pos.checked_sub(1).and_then(|i| self.toks.get(i)) {
            Some(t) => (t.at + t.len) as u32,
            None => 0,
        }
    }
    /// An error at the token starting at byte `at` (its whole range), or at `at`.
    fn err(&self, at: usize, message: String) -> Diagnostic {
        let len = match self.toks.binary_search_by_key(&at, |t| t.at) {
            Ok(i) => self.toks[i].len,
            Err(_) => 0,
        };
        let r = range(at as u32, (at + len) as u32);
        Diagnostic::in_text(self.prog.files[0].clone(), self.text, self.index, r, Severity::Error, message)
    }
    /// A float literal denotes the nearest binary value of its format (docs/ipvl.md); past
    /// the greatest one, or a negative zero (not modelled), it is an error.
    fn float(&self, r: num::BigRational, f: super::FloatFormat, negated: bool) -> Result<Operand, Diagnostic> {
        use crate::engine::floats::{round, Rounded};
        use num::Zero;
        match round(&r, f) {
            Rounded::Finite { value, .. } if negated && value.is_zero() => {
                Err(self.err(self.at(), "a negative zero float literal: not modelled".into()))
            }
            Rounded::Finite { value, .. } => Ok(Operand::Float(value, f)),
            Rounded::Overflow => {
                Err(self.err(self.at(), "a float literal past the greatest float of its format".into()))
            }
        }
    }

    fn unexpected(&self, wanted: &str) -> Diagnostic {
        self.err(self.at(), format!("expected {wanted}, found {}", self.peek().describe()))
    }
    fn expect(&mut self, t: Tok) -> Result<(), Diagnostic> {
        if *self.peek() == t {
            self.bump();
            Ok(())
        } else {
            Err(self.unexpected(&t.describe()))
        }
    }
    fn intern(&mut self, s: &str) -> Name {
        if let Some(&n) = self.names.get(s) {
            return n;
        }
        let n = Name(self.prog.names.len() as u32);
        self.prog.names.push(Arc::from(s));
        self.names.insert(s.to_string(), n);
        n
    }
    /// A non-reserved identifier.
    fn ident(&mut self, what: &str) -> Result<(Name, usize), Diagnostic> {
        let at = self.at();
        match self.peek().clone() {
            Tok::Ident(s) if !RESERVED.contains(&s.as_str()) => {
                self.bump();
                Ok((self.intern(&s), at))
            }
            Tok::Ident(s) => Err(self.err(at, format!("expected {what}, found the reserved word `{s}`"))),
            _ => Err(self.unexpected(what)),
        }
    }

    /// One statement. Returns the instruction and, if it contains a call, the call's offset.
    fn stmt(&mut self, labels: &mut Labels, idx: usize) -> Result<(Instr, Option<usize>), Diagnostic> {
        let at = self.at();
        let loc = self.loc(at);
        let word = match self.peek() {
            Tok::Ident(s) => s.clone(),
            _ => return Err(self.unexpected("a statement")),
        };
        let mut call_at = None;
        let mut loc = loc;
        let kind = match word.as_str() {
            "let" => {
                self.bump();
                let (dst, _) = self.ident("a variable name")?;
                self.expect(Tok::Assign)?;
                let (expr, c) = self.expr()?;
                call_at = c;
                InstrKind::Assign { dst, expr, is_let: true }
            }
            "unlet" => {
                self.bump();
                let (n, _) = self.ident("a variable name")?;
                InstrKind::Unlet(n)
            }
            "sym" => {
                self.bump();
                let (n, _) = self.ident("a variable name")?;
                let t = match self.peek() {
                    Tok::Ident(s) if s == "int" => SymType::Int,
                    Tok::Ident(s) if s == "real" => SymType::Real,
                    Tok::Ident(s) if s == "bool" => SymType::Bool,
                    Tok::Ident(s) if s == "string" => SymType::Str,
                    _ => return Err(self.unexpected("a type (`int`, `real`, `bool` or `string`)")),
                };
                self.bump();
                let display = if *self.peek() == Tok::Semi { None } else { Some(self.operand()?) };
                InstrKind::Sym(n, t, display)
            }
            "if" => {
                self.bump();
                let cond = self.operand()?;
                match self.peek() {
                    Tok::Ident(s) if s == "goto" => self.bump(),
                    _ => return Err(self.unexpected("`goto`")),
                }
                let lat = self.at();
                let (label, _) = self.ident("a label")?;
                labels.uses.push((idx, label, lat));
                labels.names.insert(label, self.prog.name(label).to_string());
                InstrKind::If { cond, label, target: 0 }
            }
            "goto" => {
                self.bump();
                let lat = self.at();
                let (label, _) = self.ident("a label")?;
                labels.uses.push((idx, label, lat));
                labels.names.insert(label, self.prog.name(label).to_string());
                InstrKind::Goto { label, target: 0 }
            }
            "assume" => {
                self.bump();
                InstrKind::Assume(self.operand()?)
            }
            "assert" => {
                self.bump();
                let c = self.operand()?;
                let msg = if let Tok::Str(s) = self.peek().clone() {
                    self.bump();
                    Some(Arc::from(s.as_str()))
                } else {
                    None
                };
                InstrKind::Assert(c, msg)
            }
            "return" => {
                self.bump();
                InstrKind::Return(self.operand()?)
            }
            w if RESERVED.contains(&w) => {
                return Err(self.err(at, format!("`{w}` cannot start a statement")));
            }
            _ => match self.peek2() {
                Tok::Colon => {
                    let (n, _) = self.ident("a label")?;
                    self.bump();
                    if let Some(&(_, prev)) = labels.defs.get(&n) {
                        let (l, _) = self.index.line_col(self.text, prev);
                        return Err(
                            self.err(at, format!("label `{}` is already defined on line {l}", self.prog.name(n)))
                        );
                    }
                    labels.defs.insert(n, (idx, at));
                    return Ok((Instr { kind: InstrKind::Label(n), loc }, None));
                }
                Tok::Assign => {
                    let (dst, _) = self.ident("a variable name")?;
                    self.bump();
                    let (expr, c) = self.expr()?;
                    call_at = c;
                    InstrKind::Assign { dst, expr, is_let: false }
                }
                Tok::LParen => {
                    call_at = Some(at);
                    InstrKind::Call(self.call()?)
                }
                _ => {
                    self.bump();
                    return Err(self.unexpected("`:=`, `:` or `(` after a name"));
                }
            },
        };
        self.expect(Tok::Semi)?;
        if loc.file == 0 {
            loc.end = self.prev_end();
        }
        Ok((Instr { kind, loc }, call_at))
    }

    fn call(&mut self) -> Result<Call, Diagnostic> {
        let (func, _) = self.ident("a function name")?;
        self.expect(Tok::LParen)?;
        let mut args = Vec::new();
        if *self.peek() != Tok::RParen {
            loop {
                args.push(self.operand()?);
                if *self.peek() == Tok::Comma {
                    self.bump();
                } else {
                    break;
                }
            }
        }
        self.expect(Tok::RParen)?;
        Ok(Call { func, target: None, args })
    }

    fn expr(&mut self) -> Result<(Expr, Option<usize>), Diagnostic> {
        let at = self.at();
        match self.peek().clone() {
            Tok::Ident(s) if s == "not" => {
                self.bump();
                return Ok((Expr::Unary(UnOp::Not, self.operand()?), None));
            }
            Tok::Minus if !matches!(self.peek2(), Tok::Int(_) | Tok::Real(_) | Tok::Float(..)) => {
                self.bump();
                return Ok((Expr::Unary(UnOp::Neg, self.operand()?), None));
            }
            Tok::Ident(s) if !RESERVED.contains(&s.as_str()) && *self.peek2() == Tok::LParen => {
                return Ok((Expr::Call(self.call()?), Some(at)));
            }
            _ => {}
        }
        let a = self.operand()?;
        let op = match self.peek() {
            Tok::Plus => BinOp::Add,
            Tok::Minus => BinOp::Sub,
            Tok::Star => BinOp::Mul,
            Tok::Slash => BinOp::Div,
            Tok::Lt => BinOp::Lt,
            Tok::Le => BinOp::Le,
            Tok::Gt => BinOp::Gt,
            Tok::Ge => BinOp::Ge,
            Tok::Eq => BinOp::Eq,
            Tok::Ne => BinOp::Ne,
            Tok::EqEq => BinOp::Eql,
            Tok::Ident(s) if s == "div" => BinOp::IntDiv,
            Tok::Ident(s) if s == "mod" => BinOp::Mod,
            Tok::Ident(s) if s == "and" => BinOp::And,
            Tok::Ident(s) if s == "or" => BinOp::Or,
            _ => return Ok((Expr::Operand(a), None)),
        };
        self.bump();
        let b = self.operand()?;
        Ok((Expr::Binary(op, a, b), None))
    }

    fn operand(&mut self) -> Result<Operand, Diagnostic> {
        let t = self.peek().clone();
        let o = match t {
            Tok::Int(i) => Operand::Int(i),
            Tok::Real(r) => Operand::Real(r),
            Tok::Float(r, f) => self.float(r, f, false)?,
            Tok::Str(s) => Operand::Str(Arc::from(s.as_str())),
            Tok::Minus => match self.peek2().clone() {
                Tok::Int(i) => {
                    self.bump();
                    Operand::Int(-i)
                }
                Tok::Real(r) => {
                    self.bump();
                    Operand::Real(-r)
                }
                Tok::Float(r, f) => {
                    self.bump();
                    self.float(-r, f, true)?
                }
                _ => return Err(self.unexpected("an operand")),
            },
            Tok::Ident(s) if s == "true" => Operand::Bool(true),
            Tok::Ident(s) if s == "false" => Operand::Bool(false),
            Tok::Ident(_) => {
                let (n, _) = self.ident("an operand")?;
                return Ok(Operand::Var(n));
            }
            _ => return Err(self.unexpected("an operand")),
        };
        self.bump();
        Ok(o)
    }
}
