//! The extended `loop`'s clauses, read into a [`LoopSpec`] before any code is made. The
//! structure is SBCL's (MIT `loop`): variable clauses (`with`, `for`/`as`, `repeat`) make
//! bindings in the order written; each iteration runs the *stage* — every `for` clause's
//! step and end test, `repeat`, and the `while`/`until` written before any body clause — in
//! the order written, then the *body* (main clauses, `always`/`never`/`thereis` among them). SBCL calls a
//! `for` clause after a body clause an error ("iteration in LOOP follows body code"), and so
//! does this reader. Only the reading is here; `loops.rs` lowers the spec.

use crate::syntax::{Form, FormKind};

/// A parse error: the form to point at and the message.
pub(super) type PErr = (Form, String);

pub(super) struct LoopSpec {
    pub name: Option<String>,
    pub items: Vec<Item>,
}

pub(super) enum Item {
    /// `with var [= form] {and var [= form]}*`: the group binds in parallel.
    With(Vec<(Form, Option<Form>)>),
    For(For),
    /// `repeat form`: a stage item wherever it is written (SBCL).
    Repeat(Form),
    Initially(Vec<Form>),
    Finally(Vec<Form>),
    /// A `while` or `until` written before any body clause.
    Stage(Main),
    Main(Main),
}

pub(super) struct For {
    /// The variable (the symbol `nil`: no variable).
    pub var: Form,
    pub kind: ForKind,
}

pub(super) enum ForKind {
    /// `from`/`upfrom`/`downfrom`, `to`/`upto`/`below`/`downto`/`above`, `by`: the forms in
    /// the order written (they are evaluated in that order).
    Arith { preps: Vec<(Prep, Form)> },
    /// `in list [by step]`: `cdrs` is the step's number of `cdr`s.
    In { list: Form, cdrs: usize },
    /// `on list [by step]`.
    On { list: Form, cdrs: usize },
    /// `= form [then form]`.
    Equals { init: Form, then: Option<Form> },
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Prep {
    From,
    UpFrom,
    DownFrom,
    To,
    UpTo,
    Below,
    DownTo,
    Above,
    By,
}

/// A value in a clause: a form, or `it` (the test value of the enclosing conditional).
pub(super) enum Arg {
    Form(Form),
    It,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Accum {
    Collect,
    Append,
    Count,
    Sum,
    Maximize,
    Minimize,
}

impl Accum {
    /// Accumulations of one class may share a collector (SBCL: list, sum, max/min).
    pub fn class(self) -> u8 {
        match self {
            Accum::Collect | Accum::Append => 0,
            Accum::Count | Accum::Sum => 1,
            Accum::Maximize | Accum::Minimize => 2,
        }
    }
}

pub(super) enum Main {
    Do(Vec<Form>),
    Return(Arg),
    Accumulate {
        kind: Accum,
        value: Arg,
        into: Option<Form>,
        at: Form,
    },
    /// `when`/`if` (`negate`: `unless`).
    Cond {
        test: Form,
        negate: bool,
        then: Vec<Main>,
        otherwise: Vec<Main>,
    },
    /// `while` (`negate`: `until`) after a body clause.
    While {
        test: Form,
        negate: bool,
    },
    Always {
        test: Form,
        negate: bool,
    },
    Thereis(Form),
}

fn kw(f: &Form) -> Option<String> {
    // `loop` keywords compare by name, in any package (`:collect` works too).
    f.as_symbol().map(|s| s.name)
}

/// A compound form (a cons when read: a list or a prefixed form like `'x`, `#'f`).
pub(super) fn compound(f: &Form) -> bool {
    f.is_list() || matches!(f.kind(), FormKind::Prefixed(_))
}

struct Reader<'a> {
    args: &'a [Form],
    i: usize,
    /// The whole `loop` form, for errors at its end.
    whole: &'a Form,
    body_seen: bool,
}

impl<'a> Reader<'a> {
    fn peek_kw(&self) -> Option<String> {
        self.args.get(self.i).and_then(kw)
    }

    fn next_form(&mut self, after: &Form, what: &str) -> Result<Form, PErr> {
        match self.args.get(self.i) {
            Some(f) => {
                self.i += 1;
                Ok(f.clone())
            }
            None => Err((after.clone(), format!("expected {what}"))),
        }
    }

    /// One or more compound forms (`do`, `initially`, `finally`).
    fn progn(&mut self, key: &Form) -> Result<Vec<Form>, PErr> {
        let mut forms = Vec::new();
        while let Some(f) = self.args.get(self.i).filter(|f| compound(f)) {
            forms.push(f.clone());
            self.i += 1;
        }
        if forms.is_empty() {
            return Err((key.clone(), "a compound form was expected here".into()));
        }
        Ok(forms)
    }

    fn type_spec_check(&self) -> Result<(), PErr> {
        if let Some(f) = self.args.get(self.i) {
            if let Some(k) = kw(f) {
                if k == "OF-TYPE" || TYPE_SYMBOLS.contains(&k.as_str()) {
                    return Err((f.clone(), "typed `loop` variables are not in the verifiable subset yet".into()));
                }
            }
        }
        Ok(())
    }

    fn read(mut self) -> Result<LoopSpec, PErr> {
        let mut name = None;
        let mut items = Vec::new();
        if self.peek_kw().as_deref() == Some("NAMED") {
            let key = self.next_form(self.whole, "a name")?;
            let n = self.next_form(&key, "a name")?;
            match n.as_symbol() {
                Some(s) => name = Some(s.name),
                None => return Err((n, "a `loop` name must be a symbol".into())),
            }
        }
        while self.i < self.args.len() {
            let key = self.args[self.i].clone();
            let Some(k) = kw(&key) else {
                return Err((key, "a `loop` keyword was expected here".into()));
            };
            self.i += 1;
            match k.as_str() {
                "WITH" => {
                    let mut group = Vec::new();
                    loop {
                        let var = self.next_form(&key, "a variable")?;
                        if var.is_list() {
                            return Err((var, "destructuring in `loop` is not in the verifiable subset yet".into()));
                        }
                        self.type_spec_check()?;
                        let init = if self.peek_kw().as_deref() == Some("=") {
                            self.i += 1;
                            Some(self.next_form(&key, "a form")?)
                        } else {
                            None
                        };
                        group.push((var, init));
                        if self.peek_kw().as_deref() == Some("AND") {
                            self.i += 1;
                        } else {
                            break;
                        }
                    }
                    items.push(Item::With(group));
                }
                "FOR" | "AS" => {
                    if self.body_seen {
                        return Err((key, "iteration in `loop` follows body code".into()));
                    }
                    let f = self.for_clause(&key)?;
                    items.push(Item::For(f));
                    if self.peek_kw().as_deref() == Some("AND") {
                        let a = self.args[self.i].clone();
                        return Err((
                            a,
                            "`for … and …` (parallel stepping) is not in the verifiable subset yet".into(),
                        ));
                    }
                }
                "REPEAT" => items.push(Item::Repeat(self.next_form(&key, "a count")?)),
                "INITIALLY" => items.push(Item::Initially(self.progn(&key)?)),
                "FINALLY" => items.push(Item::Finally(self.progn(&key)?)),
                "WHILE" | "UNTIL" => {
                    let test = self.next_form(&key, "a condition")?;
                    let m = Main::While { test, negate: k == "UNTIL" };
                    // SBCL's "pseudo body": a stage item until a body clause was written.
                    items.push(if self.body_seen { Item::Main(m) } else { Item::Stage(m) });
                }
                "ALWAYS" | "NEVER" | "THEREIS" => {
                    // Body clauses in SBCL (`loop-emit-body`), wherever they are written: a
                    // later `repeat` or `for` test still runs before them each iteration.
                    let test = self.next_form(&key, "a condition")?;
                    let m =
                        if k == "THEREIS" { Main::Thereis(test) } else { Main::Always { test, negate: k == "NEVER" } };
                    self.body_seen = true;
                    items.push(Item::Main(m));
                }
                "AND" | "ELSE" | "END" => {
                    return Err((key, format!("`{}` is misplaced at the top level of `loop`", k.to_lowercase())))
                }
                _ => {
                    let m = self.main_clause(&key, &k, false)?;
                    self.body_seen = true;
                    items.push(Item::Main(m));
                }
            }
        }
        Ok(LoopSpec { name, items })
    }

    fn for_clause(&mut self, key: &Form) -> Result<For, PErr> {
        let var = self.next_form(key, "a variable after `for`")?;
        if var.is_list() {
            return Err((var, "destructuring in `loop` is not in the verifiable subset yet".into()));
        }
        if var.as_symbol().is_none() {
            return Err((var, "expected a variable after `for`".into()));
        }
        self.type_spec_check()?;
        let kf = self.next_form(key, "`from`, `to`, `below`, `in`, `on` or `=` after the variable")?;
        let Some(k) = kw(&kf) else {
            return Err((kf, "expected `from`, `in`, `on` or `=` after the variable".into()));
        };
        let kind = match k.as_str() {
            "IN" | "ON" => {
                let list = self.next_form(&kf, "a list")?;
                let mut cdrs = 1;
                if self.peek_kw().as_deref() == Some("BY") {
                    let by = self.args[self.i].clone();
                    self.i += 1;
                    let step = self.next_form(&by, "a step function")?;
                    cdrs = cdr_step(&step).ok_or_else(|| {
                        (
                            step.clone(),
                            "a `loop` step function other than #'cdr … #'cddddr is not in the verifiable subset yet"
                                .to_string(),
                        )
                    })?;
                }
                if k == "IN" {
                    ForKind::In { list, cdrs }
                } else {
                    ForKind::On { list, cdrs }
                }
            }
            "=" => {
                let init = self.next_form(&kf, "a form")?;
                let then = if self.peek_kw().as_deref() == Some("THEN") {
                    self.i += 1;
                    Some(self.next_form(&kf, "a form")?)
                } else {
                    None
                };
                ForKind::Equals { init, then }
            }
            "ACROSS" | "BEING" => {
                return Err((kf, format!("`for … {}` is not in the verifiable subset yet", k.to_lowercase())))
            }
            _ => {
                self.i -= 1;
                ForKind::Arith { preps: self.preps(&kf)? }
            }
        };
        Ok(For { var, kind })
    }

    /// The prepositions of an arithmetic `for`, each group at most once, in any order.
    fn preps(&mut self, first: &Form) -> Result<Vec<(Prep, Form)>, PErr> {
        let mut out: Vec<(Prep, Form)> = Vec::new();
        let mut groups = [false; 3];
        while let Some(k) = self.peek_kw() {
            let (p, g) = match k.as_str() {
                "FROM" => (Prep::From, 0),
                "UPFROM" => (Prep::UpFrom, 0),
                "DOWNFROM" => (Prep::DownFrom, 0),
                "TO" => (Prep::To, 1),
                "UPTO" => (Prep::UpTo, 1),
                "BELOW" => (Prep::Below, 1),
                "DOWNTO" => (Prep::DownTo, 1),
                "ABOVE" => (Prep::Above, 1),
                "BY" => (Prep::By, 2),
                _ => break,
            };
            let pf = self.args[self.i].clone();
            if groups[g] {
                return Err((pf, format!("a second `{}` phrase in one `for` clause", k.to_lowercase())));
            }
            groups[g] = true;
            self.i += 1;
            let what = match g {
                0 => "a start value",
                1 => "an end value",
                _ => "a step",
            };
            let v = self.next_form(&pf, what)?;
            out.push((p, v));
        }
        if out.is_empty() {
            return Err((first.clone(), "expected `from`, `to`, `below`, `in`, `on` or `=` after the variable".into()));
        }
        let has = |ps: &[Prep]| out.iter().any(|(p, _)| ps.contains(p));
        let up = has(&[Prep::UpFrom, Prep::UpTo, Prep::Below]);
        let down = has(&[Prep::DownFrom, Prep::DownTo, Prep::Above]);
        if up && down {
            return Err((first.clone(), "conflicting stepping directions in `loop`".into()));
        }
        if down && !has(&[Prep::From, Prep::DownFrom]) {
            return Err((first.clone(), "a downward `for` needs a `from` (where to start stepping)".into()));
        }
        Ok(out)
    }

    /// A clause that may follow `when`/`else`/`and` or stand in the body. `in_cond`: `it`
    /// is allowed (the first clause of a conditional's `then` part).
    fn main_clause(&mut self, key: &Form, k: &str, it_ok: bool) -> Result<Main, PErr> {
        let arg = |me: &mut Self| -> Result<Arg, PErr> {
            let f = me.next_form(key, "a form")?;
            Ok(if it_ok && kw(&f).as_deref() == Some("IT") && !f.as_symbol().is_some_and(|s| s.keyword) {
                Arg::It
            } else {
                Arg::Form(f)
            })
        };
        Ok(match k {
            "DO" | "DOING" => Main::Do(self.progn(key)?),
            "RETURN" => Main::Return(arg(self)?),
            "COLLECT" | "COLLECTING" | "APPEND" | "APPENDING" | "COUNT" | "COUNTING" | "SUM" | "SUMMING"
            | "MAXIMIZE" | "MAXIMIZING" | "MINIMIZE" | "MINIMIZING" => {
                let kind = match k {
                    "COLLECT" | "COLLECTING" => Accum::Collect,
                    "APPEND" | "APPENDING" => Accum::Append,
                    "COUNT" | "COUNTING" => Accum::Count,
                    "SUM" | "SUMMING" => Accum::Sum,
                    "MAXIMIZE" | "MAXIMIZING" => Accum::Maximize,
                    _ => Accum::Minimize,
                };
                let value = arg(self)?;
                let into = if self.peek_kw().as_deref() == Some("INTO") {
                    let i = self.args[self.i].clone();
                    self.i += 1;
                    let v = self.next_form(&i, "a variable")?;
                    if v.as_symbol().is_none() {
                        return Err((v, "the `into` variable must be a symbol".into()));
                    }
                    Some(v)
                } else {
                    None
                };
                self.type_spec_check()?;
                Main::Accumulate { kind, value, into, at: key.clone() }
            }
            "WHEN" | "IF" | "UNLESS" => self.conditional(key, k == "UNLESS")?,
            "NCONC" | "NCONCING" => {
                return Err((
                    key.clone(),
                    "the `loop` clause `nconc` (destructive) is not in the verifiable subset yet".into(),
                ))
            }
            _ => {
                let what = key.text();
                return Err((key.clone(), format!("the `loop` clause `{what}` is not in the verifiable subset yet")));
            }
        })
    }

    fn conditional(&mut self, key: &Form, negate: bool) -> Result<Main, PErr> {
        let test = self.next_form(key, "a test form")?;
        let then = self.clause_list(key, true)?;
        let otherwise = if self.peek_kw().as_deref() == Some("ELSE") {
            let e = self.args[self.i].clone();
            self.i += 1;
            self.clause_list(&e, false)?
        } else {
            Vec::new()
        };
        if self.peek_kw().as_deref() == Some("END") {
            self.i += 1;
        }
        Ok(Main::Cond { test, negate, then, otherwise })
    }

    /// `clause {and clause}*` after `when …` or `else`.
    fn clause_list(&mut self, after: &Form, it_first: bool) -> Result<Vec<Main>, PErr> {
        let mut out = Vec::new();
        loop {
            let key = self.next_form(after, "a clause")?;
            let Some(k) = kw(&key) else {
                return Err((key, "a `loop` clause was expected after a conditional".into()));
            };
            if !matches!(
                k.as_str(),
                "DO" | "DOING"
                    | "RETURN"
                    | "COLLECT"
                    | "COLLECTING"
                    | "APPEND"
                    | "APPENDING"
                    | "NCONC"
                    | "NCONCING"
                    | "COUNT"
                    | "COUNTING"
                    | "SUM"
                    | "SUMMING"
                    | "MAXIMIZE"
                    | "MAXIMIZING"
                    | "MINIMIZE"
                    | "MINIMIZING"
                    | "WHEN"
                    | "IF"
                    | "UNLESS"
            ) {
                return Err((key, format!("`{}` cannot follow a `loop` conditional", k.to_lowercase())));
            }
            out.push(self.main_clause(&key, &k, it_first && out.is_empty())?);
            if self.peek_kw().as_deref() == Some("AND") {
                self.i += 1;
            } else {
                break;
            }
        }
        Ok(out)
    }
}

/// `#'cdr`, `'cddr`, `(function cdddr)` …: the number of `cdr`s the step takes.
fn cdr_step(f: &Form) -> Option<usize> {
    let name = match f.kind() {
        FormKind::Prefixed(_) => f.items().into_iter().next()?.as_symbol()?.name,
        FormKind::List => {
            let it = f.items();
            match (it.first().and_then(|h| h.as_symbol()), it.get(1).and_then(|x| x.as_symbol())) {
                (Some(h), Some(n)) if h.name == "FUNCTION" && it.len() == 2 => n.name,
                _ => return None,
            }
        }
        _ => return None,
    };
    match name.as_str() {
        "CDR" | "REST" => Some(1),
        "CDDR" => Some(2),
        "CDDDR" => Some(3),
        "CDDDDR" => Some(4),
        _ => None,
    }
}

/// SBCL's `loop` type symbols (a variable followed by one is typed).
const TYPE_SYMBOLS: &[&str] = &[
    "ARRAY",
    "ATOM",
    "BIGNUM",
    "BIT",
    "BIT-VECTOR",
    "CHARACTER",
    "COMPILED-FUNCTION",
    "COMPLEX",
    "CONS",
    "DOUBLE-FLOAT",
    "FIXNUM",
    "FLOAT",
    "FUNCTION",
    "HASH-TABLE",
    "INTEGER",
    "KEYWORD",
    "LIST",
    "LONG-FLOAT",
    "NULL",
    "NUMBER",
    "PACKAGE",
    "PATHNAME",
    "RANDOM-STATE",
    "RATIO",
    "RATIONAL",
    "READTABLE",
    "SEQUENCE",
    "SHORT-FLOAT",
    "SIMPLE-ARRAY",
    "SIMPLE-BIT-VECTOR",
    "SIMPLE-STRING",
    "SIMPLE-VECTOR",
    "SINGLE-FLOAT",
    "STANDARD-CHAR",
    "STREAM",
    "STRING",
    "BASE-CHAR",
    "SYMBOL",
    "VECTOR",
    "T",
];

/// Reads the clauses of an extended `loop` (`args` after the head).
pub(super) fn read(whole: &Form, args: &[Form]) -> Result<LoopSpec, PErr> {
    Reader { args, i: 0, whole, body_seen: false }.read()
}
