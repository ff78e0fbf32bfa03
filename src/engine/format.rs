//! Common Lisp `format` with destination `nil`, and the Lisp printer it uses (`princ` for
//! `~a`, `prin1` for `~s`), over values that may be symbolic. The result is a string term:
//! a constant when every printed value is concrete, otherwise a term over the symbolic
//! values (integers print through [`Term::int_to_dec`], Booleans as `ite(c, "T", "NIL")`), so
//! a string built from a symbolic value is never a guess. What cannot be printed exactly — a
//! symbolic real, `~x` of a symbolic integer, a directive outside the subset below — is
//! [`FormatError::Unsupported`].
//!
//! Directives: `~a ~s ~d ~b ~o ~x ~c ~:c ~@c ~p ~% ~& ~~ ~*`, `~` + newline, case conversion
//! `~( … ~)` (all four variants), iteration `~{ … ~}` / `~@{ … ~}` / `~:{ … ~}` with `~^`.
//! No prefix parameters (`~5d`) and no modifiers other than those named.
//!
//! This printer follows SBCL (upper-case symbol names, `|…|` where `prin1` needs them,
//! ratios as `1/2`); the lower-case `Display` of `Value` stays the one used in seecer's own
//! messages.

use super::chars::{print_char, CharStyle};
use super::value::{equal, Value};
use crate::term::{Const, Kind, Op, Sort, Term};
use num::{BigInt, BigRational, One};

mod printer;
#[cfg(test)]
use printer::print_symbol;
pub use printer::{print, BAD_FORMAT, CONDITION_KEY};

/// Why a `format` call has no exact result.
#[derive(Debug, Clone, PartialEq)]
pub enum FormatError {
    /// Lisp would print something seecer cannot represent exactly.
    Unsupported(String),
    /// Lisp signals an error (too few arguments, a malformed control string).
    Error(String),
    /// Lisp signals a `type-error` (`~{` of something that is not a list).
    Type(String),
}

type Res<T> = Result<T, FormatError>;

fn unsupported<T>(what: impl Into<String>) -> Res<T> {
    Err(FormatError::Unsupported(what.into()))
}

/// The result of `format`: the string, exact where `fits` holds.
pub struct Formatted {
    pub text: Term,
    /// Every list printed ends by column 80 of its line. Past it SBCL's pretty printer (on by
    /// default) breaks the line, which seecer does not model: the caller reports `unsupported`
    /// where this can be false.
    pub fits: Term,
}

/// `(format nil control args…)` as a string term.
pub fn format_term(control: &str, args: &[Value]) -> Res<Formatted> {
    let dirs = parse(control)?;
    let mut f = Formatter { bufs: vec![Vec::new()], fits: Term::bool(true), steps: 0 };
    let mut cur = Args { items: args, pos: 0 };
    f.run(&dirs, &mut cur)?;
    let out = f.bufs.pop().unwrap_or_default();
    Ok(Formatted { text: Term::str_concat(&out), fits: f.fits })
}

// ----- control strings -----

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Case {
    Down,
    Up,
    /// Every word capitalized (`~:(`).
    Words,
    /// The first word capitalized, the rest lower case (`~@(`).
    First,
}

#[derive(Debug)]
enum Dir {
    Text(String),
    /// `~a` (princ) / `~s` (prin1) / `~d ~b ~o ~x` (a number in that base, anything else as `~a`).
    Print {
        escape: bool,
        base: u32,
    },
    /// `~c`, `~:c`, `~@c`.
    Char(CharStyle),
    /// `~p`: `back` reuses the previous argument, `ies` prints y/ies.
    Plural {
        back: bool,
        ies: bool,
    },
    FreshLine,
    Skip,
    Escape,
    Case(Case, Vec<Dir>),
    /// `~{ … ~}`; `rest`: over the remaining arguments (`~@{`); `sub`: each element is a list
    /// of arguments (`~:{`).
    Iter {
        rest: bool,
        sub: bool,
        body: Vec<Dir>,
    },
}

/// Parses a control string into directives; what is outside the subset is unsupported.
fn parse(s: &str) -> Res<Vec<Dir>> {
    let chars: Vec<char> = s.chars().collect();
    let mut pos = 0;
    let (dirs, end) = parse_seq(&chars, &mut pos, 0)?;
    match end {
        None => Ok(dirs),
        Some(c) => Err(FormatError::Error(format!("format: `~{c}` without its opening directive"))),
    }
}

/// Parses until a closing `~)` / `~}` (returned) or the end (`None`).
fn parse_seq(cs: &[char], pos: &mut usize, depth: usize) -> Res<(Vec<Dir>, Option<char>)> {
    if depth > 32 {
        return unsupported("format directives nested more than 32 deep");
    }
    let mut out = Vec::new();
    let mut text = String::new();
    while *pos < cs.len() {
        let c = cs[*pos];
        *pos += 1;
        if c != '~' {
            text.push(c);
            continue;
        }
        let start = *pos - 1;
        // Prefix parameters (`~5d`, `~,,'0d`, `~vd`, `~#[`): none is supported.
        let mut params = false;
        while let Some(&p) = cs.get(*pos) {
            if p.is_ascii_digit() || matches!(p, ',' | '+' | '-' | '#' | 'v' | 'V') {
                *pos += 1;
            } else if p == '\'' {
                *pos += 2;
            } else {
                break;
            }
            params = true;
        }
        let (mut colon, mut at) = (false, false);
        while *pos < cs.len() && (cs[*pos] == ':' || cs[*pos] == '@') {
            if cs[*pos] == ':' {
                colon = true;
            } else {
                at = true;
            }
            *pos += 1;
        }
        let Some(&d) = cs.get(*pos) else {
            return Err(FormatError::Error("format: the control string ends in a `~`".into()));
        };
        *pos += 1;
        let directive: String = cs[start..(*pos).min(cs.len())].iter().collect();
        if params {
            return unsupported(format!("the format directive `{directive}` (prefix parameters)"));
        }
        let plain = !colon && !at;
        let dir = match d.to_ascii_lowercase() {
            // `~:c` names a non-graphic character, `~@c` prints it as `prin1` does.
            'c' if colon && !at => Dir::Char(CharStyle::Name),
            'c' if at && !colon => Dir::Char(CharStyle::Prin1),
            'a' | 's' | 'd' | 'b' | 'o' | 'x' | 'c' | '%' | '&' | '~' | '*' | '^' if !plain => {
                return unsupported(format!("the format directive `{directive}`"))
            }
            'a' => Dir::Print { escape: false, base: 10 },
            's' => Dir::Print { escape: true, base: 10 },
            'd' => Dir::Print { escape: false, base: 10 },
            'b' => Dir::Print { escape: false, base: 2 },
            'o' => Dir::Print { escape: false, base: 8 },
            'x' => Dir::Print { escape: false, base: 16 },
            'c' => Dir::Char(CharStyle::Princ),
            'p' => Dir::Plural { back: colon, ies: at },
            '%' => Dir::Text("\n".into()),
            '&' => Dir::FreshLine,
            '~' => Dir::Text("~".into()),
            '*' => Dir::Skip,
            '^' => Dir::Escape,
            '\n' => {
                // `~` newline: skip the newline (unless `@`… no: `@` keeps it) and the
                // whitespace after it (unless `:`).
                if at {
                    text.push('\n');
                }
                if !colon {
                    while *pos < cs.len() && (cs[*pos] == ' ' || cs[*pos] == '\t') {
                        *pos += 1;
                    }
                }
                continue;
            }
            '(' => {
                let (body, end) = parse_seq(cs, pos, depth + 1)?;
                if end != Some(')') {
                    return Err(FormatError::Error("format: `~(` without `~)`".into()));
                }
                let case = match (colon, at) {
                    (false, false) => Case::Down,
                    (true, false) => Case::Words,
                    (false, true) => Case::First,
                    (true, true) => Case::Up,
                };
                Dir::Case(case, body)
            }
            '{' => {
                let (body, end) = parse_seq(cs, pos, depth + 1)?;
                if end != Some('}') {
                    return Err(FormatError::Error("format: `~{` without `~}`".into()));
                }
                Dir::Iter { rest: at, sub: colon, body }
            }
            ')' | '}' if plain => {
                if !text.is_empty() {
                    out.push(Dir::Text(std::mem::take(&mut text)));
                }
                return Ok((out, Some(d)));
            }
            _ => return unsupported(format!("the format directive `{directive}`")),
        };
        if !text.is_empty() {
            out.push(Dir::Text(std::mem::take(&mut text)));
        }
        out.push(dir);
    }
    if !text.is_empty() {
        out.push(Dir::Text(text));
    }
    Ok((out, None))
}

// ----- interpretation -----

struct Args<'a> {
    items: &'a [Value],
    pos: usize,
}

impl<'a> Args<'a> {
    fn next(&mut self, directive: &str) -> Res<&'a Value> {
        let v = self
            .items
            .get(self.pos)
            .ok_or_else(|| FormatError::Error(format!("format: no argument left for `{directive}`")))?;
        self.pos += 1;
        Ok(v)
    }
    fn done(&self) -> bool {
        self.pos >= self.items.len()
    }
}

/// The flow out of a directive sequence: `~^` ends the enclosing iteration (or the call).
#[derive(PartialEq)]
enum Flow {
    Go,
    Escaped,
}

struct Formatter {
    /// Output pieces; nested buffers for case conversion, innermost last.
    bufs: Vec<Vec<Term>>,
    /// The condition that no printed list reaches past the right margin.
    fits: Term,
    /// Iterations run, bounded so a body that consumes nothing cannot loop forever.
    steps: usize,
}

const MAX_ITERATIONS: usize = 10_000;

impl Formatter {
    fn emit(&mut self, t: Term) {
        if let Some(b) = self.bufs.last_mut() {
            b.push(t);
        }
    }

    /// The condition that `t`, printed next, ends by column [`RIGHT_MARGIN`] of its line.
    /// Widths are counted from the last newline surely in the output; a symbolic part counts
    /// with its whole length (a newline in it could only make the line shorter).
    fn fits_line(&self, t: &Term) -> Term {
        let mut parts = vec![t.clone()];
        'outer: for b in self.bufs.iter().rev() {
            for p in b.iter().rev() {
                if let Some(Const::Str(s)) = p.as_const() {
                    if let Some(i) = s.rfind('\n') {
                        parts.push(Term::string(&s[i + 1..]));
                        break 'outer;
                    }
                }
                parts.push(p.clone());
            }
        }
        parts.reverse();
        Term::le(&Term::str_len(&Term::str_concat(&parts)), &Term::int(RIGHT_MARGIN))
    }

    /// Whether the output so far is empty or ends in a newline (for `~&`).
    fn at_line_start(&self) -> Res<bool> {
        for b in self.bufs.iter().rev() {
            for t in b.iter().rev() {
                match ends_in_newline(t, &mut WALK.clone()) {
                    Some(Some(e)) => return Ok(e),
                    Some(None) => continue,
                    None => return unsupported("`~&` after a symbolic string that may end in a newline"),
                }
            }
        }
        Ok(true)
    }

    fn run(&mut self, dirs: &[Dir], args: &mut Args) -> Res<Flow> {
        for d in dirs {
            match d {
                Dir::Text(s) => self.emit(Term::string(s)),
                Dir::Print { escape, base } => {
                    let v = args.next(if *escape { "~s" } else { "~a" })?;
                    let t = print(v, *escape, *base)?;
                    // SBCL's pretty printer also breaks a list after an element whose text has a
                    // newline (`"(a\nb\n 1)"`, hunt6 009), which seecer does not model.
                    if has_list(v) && may_have_newline(&t, &mut WALK.clone()) {
                        return unsupported("printing a list with a newline in an element (SBCL's pretty printer breaks the line there)");
                    }
                    if has_long_list(v) {
                        let fits = self.fits_line(&t);
                        self.fits = Term::and(&self.fits, &fits);
                    }
                    self.emit(t);
                }
                Dir::Char(style) => {
                    let v = args.next("~c")?;
                    match v {
                        Value::Char(t) => match print_char(t, *style) {
                            Some(text) => self.emit(text),
                            None => return unsupported(format!("`~c` of the character {v}")),
                        },
                        // Anything else is SBCL's `format-error`.
                        _ => {
                            return Err(FormatError::Error(format!(
                                "format: `~c` needs a character, got {}",
                                v.type_name()
                            )))
                        }
                    }
                }
                Dir::Plural { back, ies } => {
                    let v = if *back {
                        match args.pos.checked_sub(1).and_then(|i| args.items.get(i)) {
                            Some(v) => v,
                            None => return Err(FormatError::Error("format: `~:p` with no previous argument".into())),
                        }
                    } else {
                        args.next("~p")?
                    };
                    let one = equal(v, &Value::Scalar(Term::int(1)));
                    let (sing, plur) = if *ies { ("y", "ies") } else { ("", "s") };
                    self.emit(Term::ite(&one, &Term::string(sing), &Term::string(plur)));
                }
                Dir::FreshLine => {
                    if !self.at_line_start()? {
                        self.emit(Term::string("\n"));
                    }
                }
                Dir::Skip => {
                    args.next("~*")?;
                }
                Dir::Escape => {
                    if args.done() {
                        return Ok(Flow::Escaped);
                    }
                }
                Dir::Case(case, body) => {
                    self.bufs.push(Vec::new());
                    let flow = self.run(body, args)?;
                    let inner = Term::str_concat(&self.bufs.pop().unwrap_or_default());
                    self.emit(convert_case(&inner, *case)?);
                    if flow == Flow::Escaped {
                        return Ok(flow);
                    }
                }
                Dir::Iter { rest, sub, body } => {
                    // An empty body takes its control string from the arguments (CLHS 22.3.7.4).
                    let taken;
                    let body: &[Dir] = if body.is_empty() {
                        let v = args.next("~{")?;
                        let control = match v {
                            Value::Scalar(t) => match t.as_const() {
                                Some(crate::term::Const::Str(c)) => c.clone(),
                                Some(_) => {
                                    return Err(FormatError::Type(format!(
                                        "format: `~{{~}}` needs a control string, got {}",
                                        v.type_name()
                                    )))
                                }
                                None => return unsupported("a `~{~}` whose control string is symbolic"),
                            },
                            _ => {
                                return Err(FormatError::Type(format!(
                                    "format: `~{{~}}` needs a control string, got {}",
                                    v.type_name()
                                )))
                            }
                        };
                        taken = parse(&control)?;
                        &taken
                    } else {
                        body
                    };
                    let items: &[Value] = if *rest {
                        let r = &args.items[args.pos.min(args.items.len())..];
                        args.pos = args.items.len();
                        r
                    } else {
                        let v = args.next("~{")?;
                        match v.list_items() {
                            Some(items) => items,
                            None => {
                                return Err(FormatError::Type(format!(
                                    "format: `~{{` needs a list, got {}",
                                    v.type_name()
                                )))
                            }
                        }
                    };
                    self.iterate(items, *sub, body)?;
                }
            }
        }
        Ok(Flow::Go)
    }

    fn iterate(&mut self, items: &[Value], sub: bool, body: &[Dir]) -> Res<()> {
        let mut it = Args { items, pos: 0 };
        while !it.done() {
            self.steps += 1;
            if self.steps > MAX_ITERATIONS {
                return unsupported(format!("a `~{{` that runs more than {MAX_ITERATIONS} iterations"));
            }
            let before = it.pos;
            if sub {
                let v = it.next("~:{")?;
                let Some(inner) = v.list_items() else {
                    return Err(FormatError::Type(format!(
                        "format: `~:{{` needs a list of lists, got {}",
                        v.type_name()
                    )));
                };
                // `~^` in `~:{` ends this sublist's iteration only.
                self.run(body, &mut Args { items: inner, pos: 0 })?;
            } else if self.run(body, &mut it)? == Flow::Escaped {
                break;
            }
            if it.pos == before {
                return unsupported("a `~{` whose body consumes no argument");
            }
        }
        Ok(())
    }
}

/// The prefix SBCL's pretty printer writes for a two-element list headed by `head`.
fn reader_macro(head: &Value) -> Option<&'static str> {
    match head {
        Value::Symbol(s) if &**s == "QUOTE" => Some("'"),
        Value::Symbol(s) if &**s == "FUNCTION" => Some("#'"),
        _ => None,
    }
}

/// SBCL's line width for `format nil` with `*print-pretty*` (its default): a list of two or
/// more elements that would end past this column is broken across lines.
const RIGHT_MARGIN: usize = 80;

/// Whether printing `v` prints a list of two or more elements (one the pretty printer can
/// break).
fn has_list(v: &Value) -> bool {
    match v {
        Value::List(_) => true,
        Value::Desig(d) => d.props.iter().any(|(_, x)| has_list(x)),
        _ => false,
    }
}

/// How far the walks below go into a string term (a deep merged `ite` of strings, or a DAG
/// whose tree is exponential): at most `depth` nested and `visits` subterms in all; past
/// either each gives its conservative answer ("may have a newline", "unknown",
/// `unsupported`) instead of overflowing the stack (review7 8).
#[derive(Clone)]
struct Walk {
    depth: usize,
    visits: usize,
}

const WALK: Walk = Walk { depth: 2_000, visits: 100_000 };

impl Walk {
    /// One level down, if there is room (counts the visit).
    fn down(&mut self) -> Option<Walk> {
        if self.depth == 0 || self.visits == 0 {
            return None;
        }
        self.visits -= 1;
        Some(Walk { depth: self.depth - 1, visits: self.visits })
    }
}

/// Whether the string `t` may contain a newline (false only where it surely does not).
fn may_have_newline(t: &Term, w: &mut Walk) -> bool {
    let Some(mut d) = w.down() else { return true };
    let r = match t.kind() {
        Kind::Const(Const::Str(s)) => s.contains('\n'),
        Kind::App(Op::IntToDec, _) => false,
        Kind::App(Op::Ite, a) => may_have_newline(&a[1], &mut d) || may_have_newline(&a[2], &mut d),
        Kind::App(Op::StrConcat, a) => a.iter().any(|p| may_have_newline(p, &mut d)),
        _ => true,
    };
    w.visits = d.visits;
    r
}

fn has_long_list(v: &Value) -> bool {
    match v {
        Value::List(items) => items.len() > 1 || items.iter().any(has_long_list),
        Value::Desig(d) => d.props.iter().any(|(_, x)| has_long_list(x)),
        _ => false,
    }
}

/// `Some(Some(b))`: the string is non-empty and ends in a newline iff `b`; `Some(None)`: it
/// is empty; `None`: unknown.
fn ends_in_newline(t: &Term, w: &mut Walk) -> Option<Option<bool>> {
    let mut d = w.down()?;
    let r = ends_in_newline_at(t, &mut d);
    w.visits = d.visits;
    r
}

fn ends_in_newline_at(t: &Term, w: &mut Walk) -> Option<Option<bool>> {
    match t.kind() {
        Kind::Const(Const::Str(s)) => Some(s.chars().last().map(|c| c == '\n')),
        Kind::App(Op::IntToDec, _) => Some(Some(false)),
        Kind::App(Op::Ite, a) => {
            let (x, y) = (ends_in_newline(&a[1], w)?, ends_in_newline(&a[2], w)?);
            (x == y).then_some(x)
        }
        Kind::App(Op::StrConcat, a) => {
            for p in a.iter().rev() {
                match ends_in_newline(p, w)? {
                    None => continue,
                    e => return Some(e),
                }
            }
            Some(None)
        }
        _ => None,
    }
}

/// Case conversion of a (possibly symbolic) string: constants are converted; printed
/// integers have no letters; Booleans and concatenations are converted part by part where
/// the conversion does not depend on the neighbours (lower and upper case only).
pub fn convert_case(t: &Term, case: Case) -> Res<Term> {
    convert_case_in(t, case, &mut WALK.clone())
}

fn convert_case_in(t: &Term, case: Case, w: &mut Walk) -> Res<Term> {
    let Some(mut d) = w.down() else {
        return unsupported("case conversion of a string term nested too deeply");
    };
    let r = convert_case_at(t, case, &mut d);
    w.visits = d.visits;
    r
}

fn convert_case_at(t: &Term, case: Case, w: &mut Walk) -> Res<Term> {
    if let Some(Const::Str(s)) = t.as_const() {
        // SBCL's case pairs and its `alphanumericp` (word boundaries) differ from Unicode's
        // outside ASCII (`µ`, `ı`, `ς`, `ẞ`, `²`, `½`…: hunt6 006, 007) and are not modelled.
        if let Some(c) = s.chars().find(|c| !c.is_ascii()) {
            return unsupported(format!(
                "case conversion of the non-ASCII character `{c}` (SBCL's Unicode case tables are not modelled)"
            ));
        }
        return Ok(Term::string(&case_string(s, case)));
    }
    if matches!(case, Case::Words | Case::First) {
        return unsupported("capitalizing (`~:(` or `~@(`) a symbolic string");
    }
    Ok(match t.kind() {
        Kind::App(Op::IntToDec, _) => t.clone(),
        Kind::App(Op::Ite, a) => Term::ite(&a[0], &convert_case_in(&a[1], case, w)?, &convert_case_in(&a[2], case, w)?),
        Kind::App(Op::StrConcat, a) => {
            let parts: Res<Vec<Term>> = a.iter().map(|p| convert_case_in(p, case, w)).collect();
            Term::str_concat(&parts?)
        }
        _ => return unsupported(format!("case conversion of the symbolic string `{t}`")),
    })
}

fn one_char(c: char, up: bool) -> char {
    let mut it: Box<dyn Iterator<Item = char>> =
        if up { Box::new(c.to_uppercase()) } else { Box::new(c.to_lowercase()) };
    match (it.next(), it.next()) {
        (Some(x), None) => x,
        _ => c,
    }
}

/// Lisp's `string-downcase`/`string-upcase`/`string-capitalize` (words are runs of
/// alphanumeric characters) and `~@(`'s first-word capitalization.
fn case_string(s: &str, case: Case) -> String {
    let mut out = String::with_capacity(s.len());
    let (mut in_word, mut words) = (false, 0);
    for c in s.chars() {
        let alnum = c.is_alphanumeric();
        let starts = alnum && !in_word;
        words += usize::from(starts);
        in_word = alnum;
        let up = match case {
            Case::Down => false,
            Case::Up => true,
            Case::Words => starts,
            Case::First => starts && words == 1,
        };
        out.push(one_char(c, up));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symbol_bars_follow_sbcl() {
        for (name, want) in [
            ("FOO", "FOO"),
            ("foo", "|foo|"),
            ("1", "|1|"),
            ("1+", "1+"),
            ("+", "+"),
            ("-", "-"),
            (".", "|.|"),
            ("+1", "|+1|"),
            ("1E3", "|1E3|"),
            ("1A", "|1A|"),
            ("+.", "+."),
            ("A#B", "|A#B|"),
            ("A:B", "|A:B|"),
            ("FOO-BAR*", "FOO-BAR*"),
            ("", "||"),
            (":FOO", ":FOO"),
        ] {
            assert_eq!(print_symbol(name, true), want, "{name}");
        }
    }

    /// A merged `ite` of strings 100 000 deep: the walks answer conservatively at their
    /// bound, on a small stack, instead of recursing to the end.
    #[test]
    fn deep_string_terms_are_walked_within_a_bound() {
        let x = Term::var("x", Sort::Int);
        let mut t = Term::string("a");
        for i in 0..100_000 {
            t = Term::ite(&Term::eq(&x, &Term::int(i)), &Term::string("b"), &t);
        }
        let shallow = Term::ite(&Term::eq(&x, &Term::int(0)), &Term::string("b"), &Term::string("a\n"));
        let th = std::thread::Builder::new()
            .stack_size(1 << 20)
            .spawn(move || {
                assert!(matches!(convert_case(&t, Case::Up), Err(FormatError::Unsupported(_))));
                assert!(may_have_newline(&t, &mut WALK.clone()));
                assert_eq!(ends_in_newline(&t, &mut WALK.clone()), None);
                assert!(convert_case(&shallow, Case::Up).is_ok());
                assert_eq!(ends_in_newline(&shallow, &mut WALK.clone()), None);
                assert!(may_have_newline(&shallow, &mut WALK.clone()));
                t
            })
            .unwrap();
        // Dropping the deep term is the term module's job (iterative), on this thread.
        drop(th.join().unwrap());
    }

    #[test]
    fn case_conversion_follows_sbcl() {
        assert_eq!(case_string("hello WORLD a1b", Case::Words), "Hello World A1b");
        assert_eq!(case_string("hello WORLD", Case::First), "Hello world");
        assert_eq!(case_string("Hello FOO", Case::Down), "hello foo");
        assert_eq!(case_string("hello", Case::Up), "HELLO");
    }
}
