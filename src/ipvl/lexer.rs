//! IPVL tokens. Hand-written: the token set is tiny and errors need exact positions.

use num::{BigInt, BigRational, One, Zero};

#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    Ident(String),
    Int(BigInt),
    Real(BigRational),
    Float(BigRational, super::FloatFormat),
    Str(String),
    Colon,
    Assign,
    Semi,
    LParen,
    RParen,
    Comma,
    Plus,
    Minus,
    Star,
    Slash,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    EqEq,
    Eof,
}

impl Tok {
    pub fn describe(&self) -> String {
        match self {
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Int(i) => format!("`{i}`"),
            Tok::Real(_) => "a real literal".into(),
            Tok::Float(..) => "a float literal".into(),
            Tok::Str(_) => "a string".into(),
            Tok::Colon => "`:`".into(),
            Tok::Assign => "`:=`".into(),
            Tok::Semi => "`;`".into(),
            Tok::LParen => "`(`".into(),
            Tok::RParen => "`)`".into(),
            Tok::Comma => "`,`".into(),
            Tok::Plus => "`+`".into(),
            Tok::Minus => "`-`".into(),
            Tok::Star => "`*`".into(),
            Tok::Slash => "`/`".into(),
            Tok::Lt => "`<`".into(),
            Tok::Le => "`<=`".into(),
            Tok::Gt => "`>`".into(),
            Tok::Ge => "`>=`".into(),
            Tok::Eq => "`=`".into(),
            Tok::Ne => "`!=`".into(),
            Tok::EqEq => "`==`".into(),
            Tok::Eof => "end of file".into(),
        }
    }
}

/// A token and the byte offset where it starts.
#[derive(Clone, Debug)]
pub struct Token {
    pub tok: Tok,
    pub at: usize,
    pub len: usize,
}

/// Tokens and comments (offset, text) of a text.
pub type Lexed = (Vec<Token>, Vec<(usize, String)>);

/// Splits `text` into tokens and comments; on error returns the byte offset and a message.
pub fn lex(text: &str) -> Result<Lexed, (usize, String)> {
    let mut comments = Vec::new();
    let toks = lex_inner(text, &mut comments)?;
    Ok((toks, comments))
}

fn lex_inner(text: &str, comments: &mut Vec<(usize, String)>) -> Result<Vec<Token>, (usize, String)> {
    let b = text.as_bytes();
    let mut i = 0;
    let mut out = Vec::new();
    while i < b.len() {
        let c = b[i];
        let start = i;
        match c {
            b' ' | b'\t' | b'\r' | b'\n' | 0x0c => {
                i += 1;
                continue;
            }
            b'#' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                comments.push((start, text[start..i].to_string()));
                continue;
            }
            b'a'..=b'z' | b'A'..=b'Z' | b'_' => {
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                    i += 1;
                }
                out.push(Token { tok: Tok::Ident(text[start..i].to_string()), at: start, len: i - start });
                continue;
            }
            b'0'..=b'9' => {
                let (tok, end) = number(text, i)?;
                out.push(Token { tok, at: start, len: end - start });
                i = end;
                continue;
            }
            b'"' => {
                i += 1;
                let mut s = String::new();
                loop {
                    let Some(ch) = text[i..].chars().next() else {
                        return Err((start, "unterminated string literal".into()));
                    };
                    i += ch.len_utf8();
                    match ch {
                        '"' => break,
                        '\\' => {
                            let Some(e) = text[i..].chars().next() else {
                                return Err((start, "unterminated string literal".into()));
                            };
                            i += e.len_utf8();
                            s.push(match e {
                                'n' => '\n',
                                't' => '\t',
                                '\\' => '\\',
                                '"' => '"',
                                other => {
                                    return Err((
                                        i - other.len_utf8() - 1,
                                        format!("unknown escape `\\{other}` in string"),
                                    ));
                                }
                            });
                        }
                        other => s.push(other),
                    }
                }
                out.push(Token { tok: Tok::Str(s), at: start, len: i - start });
                continue;
            }
            _ => {}
        }
        let two = b.get(i + 1).copied();
        let (tok, len) = match (c, two) {
            (b':', Some(b'=')) => (Tok::Assign, 2),
            (b':', _) => (Tok::Colon, 1),
            (b';', _) => (Tok::Semi, 1),
            (b'(', _) => (Tok::LParen, 1),
            (b')', _) => (Tok::RParen, 1),
            (b',', _) => (Tok::Comma, 1),
            (b'+', _) => (Tok::Plus, 1),
            (b'-', _) => (Tok::Minus, 1),
            (b'*', _) => (Tok::Star, 1),
            (b'/', _) => (Tok::Slash, 1),
            (b'<', Some(b'=')) => (Tok::Le, 2),
            (b'<', _) => (Tok::Lt, 1),
            (b'>', Some(b'=')) => (Tok::Ge, 2),
            (b'>', _) => (Tok::Gt, 1),
            (b'=', Some(b'=')) => (Tok::EqEq, 2),
            (b'=', _) => (Tok::Eq, 1),
            (b'!', Some(b'=')) => (Tok::Ne, 2),
            _ => {
                let ch = text[i..].chars().next().unwrap_or('?');
                return Err((i, format!("unexpected character `{}`", ch.escape_default())));
            }
        };
        out.push(Token { tok, at: start, len });
        i += len;
    }
    out.push(Token { tok: Tok::Eof, at: text.len(), len: 0 });
    Ok(out)
}

/// Reads an integer (`42`) or a decimal real (`3.8`, `1.5e-3`, `2e3`) exactly; the exponent
/// markers `f` and `d` (`1.5f0`, `2d3`) make it a single or double float of that exact value.
fn number(text: &str, start: usize) -> Result<(Tok, usize), (usize, String)> {
    let b = text.as_bytes();
    let mut i = start;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let int_part = &text[start..i];
    let mut frac = "";
    let mut is_real = false;
    if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
        let fs = i + 1;
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        frac = &text[fs..i];
        is_real = true;
    }
    let mut exp: i64 = 0;
    let mut float = None;
    if i < b.len() && matches!(b[i], b'e' | b'E' | b'f' | b'F' | b'd' | b'D') {
        let marker = match b[i] {
            b'f' | b'F' => Some(super::FloatFormat::Single),
            b'd' | b'D' => Some(super::FloatFormat::Double),
            _ => None,
        };
        let mut j = i + 1;
        let neg = j < b.len() && b[j] == b'-';
        if j < b.len() && (b[j] == b'-' || b[j] == b'+') {
            j += 1;
        }
        let es = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        if j > es {
            let e: i64 = text[es..j].parse().map_err(|_| (i, "exponent out of range".to_string()))?;
            if e > 10_000 {
                return Err((i, "exponent out of range".into()));
            }
            exp = if neg { -e } else { e };
            is_real = true;
            float = marker;
            i = j;
        }
    }
    if i < b.len() && (b[i].is_ascii_alphabetic() || b[i] == b'_') {
        return Err((i, "a number must not run into a name".into()));
    }
    let digits = format!("{int_part}{frac}");
    let mantissa: BigInt = digits.parse().map_err(|_| (start, "malformed number".to_string()))?;
    if !is_real {
        return Ok((Tok::Int(mantissa), i));
    }
    let scale = exp - frac.len() as i64;
    let ten = BigInt::from(10);
    let mut r = BigRational::from_integer(mantissa);
    if scale > 0 {
        r *= BigRational::from_integer(num::pow(ten, scale as usize));
    } else if scale < 0 {
        r /= BigRational::from_integer(num::pow(ten, (-scale) as usize));
    }
    debug_assert!(!r.denom().is_zero() && (r.denom().is_one() || !r.denom().is_zero()));
    match float {
        Some(f) => Ok((Tok::Float(r, f), i)),
        None => Ok((Tok::Real(r), i)),
    }
}
