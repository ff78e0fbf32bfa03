//! The Lisp reader, in rust-analyzer's style: a lossless, error-resilient syntax tree (rowan)
//! that holds every byte of the input, with errors beside it, and a typed layer on top
//! ([`Form`], [`Atom`]) that classifies atoms the way the Common Lisp reader does.
//!
//! Invariant: for every input, `parse(text).text() == text`, and parsing never panics. A file
//! with one broken form still yields every other top-level form.
//!
//! Positions are byte offsets ([`rowan::TextRange`]); lines and columns come from
//! [`crate::diag::LineIndex`]; UTF-16 is the LSP layer's business.

pub mod ast;
mod case;
pub use case::reads_as_itself;
mod kind;
mod lexer;
mod parser;

pub use kind::{Lang, SyntaxElement, SyntaxKind, SyntaxNode, SyntaxToken};
pub use parser::MAX_NESTING;
pub use rowan::{TextRange, TextSize};

use crate::diag::{Diagnostic, FileId, LineIndex, Severity};
use num::{BigInt, BigRational, One, Zero};
use rowan::{GreenNode, NodeOrToken};

/// The result of reading a file: the tree and the errors found on the way.
#[derive(Clone, Debug)]
pub struct Parse {
    green: GreenNode,
    /// Every reader error, in the file the text was read as.
    pub errors: Vec<Diagnostic>,
}

/// Reads `text`, a text that is no file (its errors are in [`FileId::untitled`]). Never fails.
pub fn parse(text: &str) -> Parse {
    parse_file(&FileId::untitled(), text)
}

/// Reads `text`, the contents of `file`. Never fails.
pub fn parse_file(file: &FileId, text: &str) -> Parse {
    let (green, errors) = parser::parse(text);
    let errors = if errors.is_empty() {
        Vec::new()
    } else {
        let index = LineIndex::new(text);
        errors
            .into_iter()
            .map(|(range, message)| Diagnostic::in_text(file.clone(), text, &index, range, Severity::Error, message))
            .collect()
    };
    Parse { green, errors }
}

impl Parse {
    pub fn root(&self) -> SyntaxNode {
        SyntaxNode::new_root(self.green.clone())
    }

    /// The exact input text.
    pub fn text(&self) -> String {
        self.root().text().to_string()
    }

    /// The top-level forms (datum comments and features not selected are left out).
    pub fn forms(&self) -> Vec<Form> {
        forms_of(&self.root())
    }
}

/// The features `#+`/`#-` test against: SBCL's on Linux/x86-64, plus `:seecer` (the SBCL
/// prelude pushes it too, so both readings of a plan agree).
pub const FEATURES: &[&str] =
    &["SBCL", "COMMON-LISP", "ANSI-CL", "UNIX", "LINUX", "X86-64", "64-BIT", "LITTLE-ENDIAN", "SEECER"];

/// A form: any element of the tree that is not trivia.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Form(pub(crate) SyntaxElement);

/// What a form is.
#[derive(Clone, Debug, PartialEq)]
pub enum FormKind {
    List,
    Vector,
    /// `'x`, `` `x ``, `,x`, `,@x`, `#'x`: the prefix kind and the form after it.
    Prefixed(SyntaxKind),
    Atom(Atom),
    Str(String),
    Char(char),
    /// Something that did not read (the error is in [`Parse::errors`]).
    Error,
}

/// A classified atom.
#[derive(Clone, Debug, PartialEq)]
pub enum Atom {
    Int(BigInt),
    Ratio(BigRational),
    /// A float, read as the exact decimal it denotes (`0.2d0` is 1/5).
    Float(BigRational),
    Symbol(Symbol),
    /// A lone `.` (dotted pair).
    Dot,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Symbol {
    /// The package prefix (upper-cased), if any; `None` for keywords and plain symbols.
    pub package: Option<String>,
    /// The name, case-folded (upper-cased) except inside `|…|` or after `\`.
    pub name: String,
    pub keyword: bool,
    /// `#:name`
    pub uninterned: bool,
    /// Written with `::` (`pkg::name`: the symbol need not be external in `pkg`).
    pub internal: bool,
}

impl Form {
    /// The rowan element (for walks over its tokens, such as a form's cache key).
    pub fn syntax(&self) -> &SyntaxElement {
        &self.0
    }

    pub fn range(&self) -> TextRange {
        self.0.text_range()
    }

    pub fn syntax_kind(&self) -> SyntaxKind {
        self.0.kind()
    }

    pub fn text(&self) -> String {
        match &self.0 {
            NodeOrToken::Node(n) => n.text().to_string(),
            NodeOrToken::Token(t) => t.text().to_string(),
        }
    }

    pub fn kind(&self) -> FormKind {
        match &self.0 {
            NodeOrToken::Node(n) => match n.kind() {
                SyntaxKind::LIST => match written_out_prefix(n) {
                    Some(k) => FormKind::Prefixed(k),
                    None => FormKind::List,
                },
                SyntaxKind::VECTOR => FormKind::Vector,
                k @ (SyntaxKind::QUOTE
                | SyntaxKind::QUASIQUOTE
                | SyntaxKind::UNQUOTE
                | SyntaxKind::UNQUOTE_SPLICING
                | SyntaxKind::FUNCTION) => FormKind::Prefixed(k),
                _ => FormKind::Error,
            },
            NodeOrToken::Token(t) => match t.kind() {
                SyntaxKind::ATOM => match classify(t.text()) {
                    Some(a) => FormKind::Atom(a),
                    None => FormKind::Error,
                },
                SyntaxKind::STRING => FormKind::Str(string_value(t.text())),
                SyntaxKind::CHAR => match char_value(t.text()) {
                    Some(c) => FormKind::Char(c),
                    None => FormKind::Error,
                },
                _ => FormKind::Error,
            },
        }
    }

    /// The elements of a list or vector, or the form after a prefix (also of `(quote x)` and
    /// `(function f)` written out, which [`Form::kind`] reports as prefixed).
    pub fn items(&self) -> Vec<Form> {
        match &self.0 {
            NodeOrToken::Node(n) if n.kind() == SyntaxKind::LIST && written_out_prefix(n).is_some() => {
                forms_of(n).into_iter().skip(1).collect()
            }
            NodeOrToken::Node(n) => forms_of(n),
            NodeOrToken::Token(_) => Vec::new(),
        }
    }

    pub fn is_list(&self) -> bool {
        self.syntax_kind() == SyntaxKind::LIST
    }

    /// True for a list whose closing paren is missing.
    pub fn is_unclosed(&self) -> bool {
        match &self.0 {
            NodeOrToken::Node(n) if matches!(n.kind(), SyntaxKind::LIST | SyntaxKind::VECTOR) => {
                n.last_token().map(|t| t.kind()) != Some(SyntaxKind::R_PAREN)
            }
            _ => false,
        }
    }

    pub fn as_symbol(&self) -> Option<Symbol> {
        match self.kind() {
            FormKind::Atom(Atom::Symbol(s)) => Some(s),
            _ => None,
        }
    }

    /// The symbol's name if this is a symbol without a package prefix other than `pkgs`
    /// (e.g. `cpl:par` or `par`, with `pkgs = ["CPL"]`).
    pub fn symbol_name(&self) -> Option<String> {
        self.as_symbol().filter(|s| !s.keyword).map(|s| s.name)
    }
}

/// `(quote x)` and `(function f)` are what the reader makes of `'x` and `#'f`: the same form to
/// every later stage, so no stage can accept one spelling and reject the other (hunt6 008).
/// `cl:quote`/`common-lisp:function` too; a malformed `(quote)` or `(quote a b)` stays a list
/// (and is reported as such).
fn written_out_prefix(n: &SyntaxNode) -> Option<SyntaxKind> {
    let head = n.children_with_tokens().find(|c| !c.kind().is_trivia() && c.kind() != SyntaxKind::L_PAREN)?;
    let NodeOrToken::Token(t) = &head else { return None };
    if t.kind() != SyntaxKind::ATOM {
        return None;
    }
    // Every list's kind asks this: rule most heads out by their text before `classify`
    // allocates a symbol (escapes, `|QUOTE|`, go the long way).
    let text = t.text();
    let bare = text.rsplit(':').next().unwrap_or(text);
    let plain = !text.contains(['|', '\\']);
    if plain && !bare.eq_ignore_ascii_case("quote") && !bare.eq_ignore_ascii_case("function") {
        return None;
    }
    let Some(Atom::Symbol(s)) = classify(text) else { return None };
    if s.keyword || s.uninterned || !s.package.as_deref().is_none_or(|p| p == "CL" || p == "COMMON-LISP") {
        return None;
    }
    let k = match s.name.as_str() {
        "QUOTE" => SyntaxKind::QUOTE,
        "FUNCTION" => SyntaxKind::FUNCTION,
        _ => return None,
    };
    (forms_of(n).len() == 2).then_some(k)
}

fn forms_of(n: &SyntaxNode) -> Vec<Form> {
    let mut out = Vec::new();
    for c in n.children_with_tokens() {
        let k = c.kind();
        if k.is_trivia()
            || matches!(
                k,
                SyntaxKind::L_PAREN
                    | SyntaxKind::R_PAREN
                    | SyntaxKind::HASH_PAREN
                    | SyntaxKind::QUOTE_MARK
                    | SyntaxKind::BACKQUOTE_MARK
                    | SyntaxKind::COMMA_MARK
                    | SyntaxKind::COMMA_AT_MARK
                    | SyntaxKind::HASH_QUOTE_MARK
                    | SyntaxKind::DATUM_COMMENT
            )
        {
            continue;
        }
        if k == SyntaxKind::FEATURE {
            if let NodeOrToken::Node(f) = &c {
                let parts = forms_of_raw(f);
                let plus = f.first_token().map(|t| t.kind()) == Some(SyntaxKind::HASH_PLUS);
                if let (Some(test), Some(form)) = (parts.first(), parts.get(1)) {
                    if feature_holds(test) == plus {
                        out.push(form.clone());
                    }
                }
            }
            continue;
        }
        out.push(Form(c));
    }
    out
}

/// Children forms without feature selection (for the parts of a `#+` node).
fn forms_of_raw(n: &SyntaxNode) -> Vec<Form> {
    n.children_with_tokens()
        .filter(|c| !c.kind().is_trivia() && !matches!(c.kind(), SyntaxKind::HASH_PLUS | SyntaxKind::HASH_MINUS))
        .map(Form)
        .collect()
}

/// Evaluates a feature expression: a symbol, or `(:and …)`, `(:or …)`, `(:not x)`.
pub fn feature_holds(f: &Form) -> bool {
    if let Some(s) = f.as_symbol() {
        return FEATURES.contains(&s.name.as_str());
    }
    if f.is_list() {
        let items = f.items();
        let Some(op) = items.first().and_then(|o| o.as_symbol()) else { return false };
        let rest = &items[1..];
        return match op.name.as_str() {
            "AND" => rest.iter().all(feature_holds),
            "OR" => rest.iter().any(feature_holds),
            "NOT" => !rest.first().is_some_and(feature_holds),
            _ => false,
        };
    }
    false
}

/// Classifies an atom token as the Common Lisp reader would (radix 10).
pub fn classify(text: &str) -> Option<Atom> {
    if text == "." {
        return Some(Atom::Dot);
    }
    let has_escape = text.contains('|') || text.contains('\\');
    if !has_escape {
        if let Some(n) = number(text) {
            return Some(n);
        }
        if zero_ratio(text) {
            return None;
        }
    }
    let (uninterned, body) = match text.strip_prefix("#:") {
        Some(b) => (true, b),
        None => (false, text),
    };
    // Split at the first unescaped colon(s).
    let mut package = None;
    let mut name_part = body;
    let mut keyword = false;
    let mut internal = false;
    if let Some(i) = unescaped_colon(body) {
        let pkg = &body[..i];
        let rest = &body[i..];
        internal = rest.starts_with("::");
        let rest = rest.strip_prefix("::").or_else(|| rest.strip_prefix(':')).unwrap_or(rest);
        let pkg = fold(pkg);
        // `keyword:x` and `keyword::x` are `:x`.
        if pkg.is_empty() || pkg == "KEYWORD" {
            keyword = true;
            internal = false;
        } else {
            package = Some(pkg);
        }
        name_part = rest;
    }
    Some(Atom::Symbol(Symbol { package, name: fold(name_part), keyword, uninterned, internal }))
}

fn unescaped_colon(s: &str) -> Option<usize> {
    let mut in_bar = false;
    let mut esc = false;
    for (i, c) in s.char_indices() {
        if esc {
            esc = false;
            continue;
        }
        match c {
            '\\' => esc = true,
            '|' => in_bar = !in_bar,
            ':' if !in_bar => return Some(i),
            _ => {}
        }
    }
    None
}

/// Upper-cases outside `|…|` and escapes, and removes the escape characters.
fn fold(s: &str) -> String {
    let mut out = String::new();
    let mut in_bar = false;
    let mut esc = false;
    for c in s.chars() {
        if esc {
            out.push(c);
            esc = false;
            continue;
        }
        match c {
            '\\' => esc = true,
            '|' => in_bar = !in_bar,
            c if in_bar => out.push(c),
            c => case::upcase_into(c, &mut out),
        }
    }
    out
}

/// `1/0`, `-3/00`: a ratio with a zero denominator, which the Common Lisp reader rejects
/// (division by zero) rather than reading as a symbol.
pub fn zero_ratio(t: &str) -> bool {
    let body = t.strip_prefix(['-', '+']).unwrap_or(t);
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    match body.split_once('/') {
        Some((n, d)) => digits(n) && digits(d) && d.bytes().all(|b| b == b'0'),
        None => false,
    }
}

fn number(t: &str) -> Option<Atom> {
    let (neg, body) = match t.as_bytes().first()? {
        b'-' => (true, &t[1..]),
        b'+' => (false, &t[1..]),
        _ => (false, t),
    };
    if body.is_empty() {
        return None;
    }
    let sign = |x: BigInt| if neg { -x } else { x };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    // integer, with an optional trailing decimal point
    let int_body = body.strip_suffix('.').unwrap_or(body);
    if digits(int_body) {
        return Some(Atom::Int(sign(int_body.parse().ok()?)));
    }
    // ratio
    if let Some((n, d)) = body.split_once('/') {
        if digits(n) && digits(d) {
            let d: BigInt = d.parse().ok()?;
            if d.is_zero() {
                return None;
            }
            return Some(Atom::Ratio(BigRational::new(sign(n.parse().ok()?), d)));
        }
        return None;
    }
    // float: [digits][.digits][exponent]
    let lower = body.to_ascii_lowercase();
    let (mant, exp) = match lower.find(['e', 's', 'f', 'd', 'l']) {
        Some(i) => (&lower[..i], Some(&lower[i + 1..])),
        None => (&lower[..], None),
    };
    let (ip, fp) = match mant.split_once('.') {
        Some((a, b)) => (a, b),
        None => (mant, ""),
    };
    if !(ip.is_empty() || digits(ip)) || !(fp.is_empty() || digits(fp)) || (ip.is_empty() && fp.is_empty()) {
        return None;
    }
    if exp.is_none() && fp.is_empty() {
        return None;
    }
    let e: i64 = match exp {
        Some(e) => {
            let (en, ed) = match e.as_bytes().first() {
                Some(b'-') => (true, &e[1..]),
                Some(b'+') => (false, &e[1..]),
                _ => (false, e),
            };
            if !digits(ed) {
                return None;
            }
            // Past 18 digits the exponent only says "beyond every format": saturate.
            let v: i64 = if ed.len() > 18 { 1 << 40 } else { ed.parse().ok()? };
            if en {
                -v
            } else {
                v
            }
        }
        None => 0,
    };
    Some(Atom::Float(float_value(neg, ip, fp, e)))
}

/// The decimal exponent past which (in magnitude) a float literal's value lies outside every
/// format: above it every format overflows, below it every format's value is zero (under half
/// the least subnormal double, 2^-1075 ≈ 2.5e-324, which SBCL's reader reads as `0.0`).
const FLOAT_EXPONENT_LIMIT: i64 = 400;

/// The exact value of the float literal `±ip.fp × 10^e`, built in time linear in its digits:
/// trailing zeros are dropped, the common factors of 2 and 5 with the power of ten are
/// counted instead of found by a gcd (num's binary gcd is quadratic: `1e99999` took 10–20 s),
/// and a value outside every format is replaced by one that rounds the same in every format
/// (`10^401`: overflow; `10^-401`: zero), so no power of ten beyond ~10^(400 + digits) is made.
fn float_value(neg: bool, ip: &str, fp: &str, e: i64) -> BigRational {
    use num::Integer;
    let all = format!("{ip}{fp}");
    let sig = all.trim_start_matches('0');
    let trimmed = sig.trim_end_matches('0');
    if trimmed.is_empty() {
        return BigRational::zero();
    }
    // value = trimmed × 10^scale; its leading digit has the decimal exponent `lead`.
    let scale = e.saturating_sub(fp.len() as i64).saturating_add((sig.len() - trimmed.len()) as i64);
    let lead = scale.saturating_add(trimmed.len() as i64 - 1);
    let sign = |x: BigInt| if neg { -x } else { x };
    let ten = BigInt::from(10);
    if lead > FLOAT_EXPONENT_LIMIT {
        return BigRational::from_integer(sign(num::pow(ten, FLOAT_EXPONENT_LIMIT as usize + 1)));
    }
    if lead < -FLOAT_EXPONENT_LIMIT {
        let den = num::pow(ten, FLOAT_EXPONENT_LIMIT as usize + 1);
        return BigRational::new_raw(sign(BigInt::one()), den);
    }
    let Ok(mut m) = trimmed.parse::<BigInt>() else {
        return BigRational::zero();
    };
    if scale >= 0 {
        return BigRational::from_integer(sign(m * num::pow(ten, scale as usize)));
    }
    // m × 10^-k with m not a multiple of 10: at most one of 2 and 5 divides m.
    let k = (-scale) as usize;
    let mut twos = k;
    let mut fives = k;
    if m.is_even() {
        let t = (m.trailing_zeros().unwrap_or(0) as usize).min(k);
        m >>= t;
        twos -= t;
    } else if (&m % 5u32).is_zero() {
        let f = strip_fives(&mut m, k);
        fives -= f;
    }
    let den = num::pow(BigInt::from(5), fives) << twos;
    BigRational::new_raw(sign(m), den)
}

/// Divides `m` by 5 as often as it goes, at most `max` times, and says how often: by 5^(2^i)
/// for growing i first, then back down, so a long run of fives costs O(log) divisions.
fn strip_fives(m: &mut BigInt, max: usize) -> usize {
    use num::Integer;
    let mut powers = vec![(BigInt::from(5), 1usize)];
    let mut done = 0usize;
    while let Some((p, n)) = powers.last().cloned() {
        if done + n > max {
            break;
        }
        let (q, r) = m.div_rem(&p);
        if !r.is_zero() {
            break;
        }
        *m = q;
        done += n;
        if n <= max / 2 {
            powers.push((&p * &p, 2 * n));
        }
    }
    while let Some((p, n)) = powers.pop() {
        while done + n <= max {
            let (q, r) = m.div_rem(&p);
            if !r.is_zero() {
                break;
            }
            *m = q;
            done += n;
        }
    }
    done
}

/// The value of a string token (`\` escapes the next character, as in Common Lisp).
pub fn string_value(t: &str) -> String {
    let body = t.strip_prefix('"').unwrap_or(t);
    let body = body.strip_suffix('"').unwrap_or(body);
    let mut out = String::new();
    let mut esc = false;
    for c in body.chars() {
        if esc {
            out.push(c);
            esc = false;
        } else if c == '\\' {
            esc = true;
        } else {
            out.push(c);
        }
    }
    out
}

/// The value of a character token `#\x` / `#\Name`.
pub fn char_value(t: &str) -> Option<char> {
    let body = t.strip_prefix("#\\")?;
    let mut cs = body.chars();
    let first = cs.next()?;
    if cs.next().is_none() {
        return Some(first);
    }
    let lower = body.to_ascii_lowercase();
    // `#\U41`, `#\U+41`: SBCL's code-point names.
    if let Some(hex) = lower.strip_prefix("u+").or_else(|| lower.strip_prefix('u')) {
        if !hex.is_empty() && hex.len() <= 6 && hex.bytes().all(|b| b.is_ascii_hexdigit()) {
            return u32::from_str_radix(hex, 16).ok().and_then(char::from_u32);
        }
    }
    // The names SBCL prints for the control characters (`(char-name (code-char 11))` is
    // "Vt", hunt7 004) and the aliases its reader takes. Unicode names (`#\LATIN_SMALL_LETTER_A`,
    // `#\Bell`, which SBCL reads as U+1F514) are not known here.
    const NAMES: &[(&str, u32)] = &[
        ("nul", 0),
        ("null", 0),
        ("soh", 1),
        ("stx", 2),
        ("etx", 3),
        ("eot", 4),
        ("enq", 5),
        ("ack", 6),
        ("bel", 7),
        ("backspace", 8),
        ("bs", 8),
        ("tab", 9),
        ("ht", 9),
        ("newline", 10),
        ("linefeed", 10),
        ("lf", 10),
        ("nl", 10),
        ("vt", 11),
        ("page", 12),
        ("ff", 12),
        ("formfeed", 12),
        ("return", 13),
        ("cr", 13),
        ("so", 14),
        ("si", 15),
        ("dle", 16),
        ("dc1", 17),
        ("dc2", 18),
        ("dc3", 19),
        ("dc4", 20),
        ("nak", 21),
        ("syn", 22),
        ("etb", 23),
        ("can", 24),
        ("em", 25),
        ("sub", 26),
        ("esc", 27),
        ("escape", 27),
        ("altmode", 27),
        ("fs", 28),
        ("gs", 29),
        ("rs", 30),
        ("us", 31),
        ("space", 32),
        ("sp", 32),
        ("rubout", 127),
        ("del", 127),
        ("delete", 127),
    ];
    NAMES.iter().find(|(n, _)| *n == lower).and_then(|&(_, c)| char::from_u32(c))
}

/// The `load` targets of a file's top-level `(load "…")` forms, for callers that gather the
/// files a plan needs before compiling it.
pub fn load_targets(p: &Parse) -> Vec<String> {
    let mut out = Vec::new();
    for f in p.forms() {
        if !f.is_list() {
            continue;
        }
        let items = f.items();
        if items.first().and_then(|h| h.symbol_name()).as_deref() == Some("LOAD") {
            if let Some(FormKind::Str(s)) = items.get(1).map(|a| a.kind()) {
                out.push(s);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests;
