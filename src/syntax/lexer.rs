//! The Lisp lexer (logos). Lossless: every byte of the input belongs to exactly one token,
//! and it never fails; what starts no token becomes an `ERROR_TOKEN`.

use super::kind::SyntaxKind;
use logos::{Lexer, Logos};

/// Characters that end a symbol or number token (Common Lisp's whitespace and terminating
/// macro characters).
fn terminates(c: char) -> bool {
    c.is_whitespace() || matches!(c, '(' | ')' | '\'' | '"' | ';' | '`' | ',')
}

/// Consumes the rest of a symbol/number token (with `|…|` and `\x` escapes).
fn atom_rest(lex: &mut Lexer<Tok>) {
    let rest = lex.remainder();
    let chars = rest.char_indices();
    let mut end = 0;
    let mut in_bar = lex.slice().ends_with('|');
    let mut escaped = lex.slice().ends_with('\\');
    for (i, c) in chars {
        if escaped {
            escaped = false;
            end = i + c.len_utf8();
            continue;
        }
        if in_bar {
            match c {
                '|' => in_bar = false,
                '\\' => escaped = true,
                _ => {}
            }
            end = i + c.len_utf8();
            continue;
        }
        match c {
            '|' => in_bar = true,
            '\\' => escaped = true,
            c if terminates(c) => break,
            _ => {}
        }
        end = i + c.len_utf8();
    }
    lex.bump(end);
}

fn block_comment(lex: &mut Lexer<Tok>) {
    // The opening `#|` is consumed; find the matching `|#`, counting nested ones.
    let rest = lex.remainder().as_bytes();
    let mut depth = 1;
    let mut i = 0;
    while i < rest.len() {
        if rest[i] == b'#' && rest.get(i + 1) == Some(&b'|') {
            depth += 1;
            i += 2;
        } else if rest[i] == b'|' && rest.get(i + 1) == Some(&b'#') {
            depth -= 1;
            i += 2;
            if depth == 0 {
                break;
            }
        } else {
            i += 1;
        }
    }
    // Never split a UTF-8 character.
    let mut n = i.min(rest.len());
    while !lex.remainder().is_char_boundary(n) {
        n += 1;
    }
    lex.bump(n);
}

fn char_rest(lex: &mut Lexer<Tok>) {
    // `#\` is consumed: one character, then constituents (`#\Space`, `#\a`).
    let rest = lex.remainder();
    let mut it = rest.char_indices();
    let Some((_, first)) = it.next() else { return };
    let mut end = first.len_utf8();
    for (i, c) in it {
        if terminates(c) {
            break;
        }
        end = i + c.len_utf8();
    }
    lex.bump(end);
}

fn string_rest(lex: &mut Lexer<Tok>) {
    let rest = lex.remainder();
    let mut escaped = false;
    for (i, c) in rest.char_indices() {
        if escaped {
            escaped = false;
        } else if c == '\\' {
            escaped = true;
        } else if c == '"' {
            lex.bump(i + 1);
            return;
        }
    }
    lex.bump(rest.len());
}

#[derive(Logos, Debug, Clone, Copy, PartialEq)]
enum Tok {
    #[regex(r"[ \t\r\n\x0C\x0B]+")]
    #[regex(r"[\u{85}\u{a0}\u{1680}\u{2000}-\u{200a}\u{2028}\u{2029}\u{202f}\u{205f}\u{3000}]+")]
    Whitespace,
    #[regex(r";[^\n]*", allow_greedy = true)]
    LineComment,
    #[token("#|", |lex| block_comment(lex))]
    BlockComment,
    #[token("(")]
    LParen,
    #[token(")")]
    RParen,
    #[token("#(")]
    HashParen,
    #[token("'")]
    Quote,
    #[token("`")]
    Backquote,
    #[token(",")]
    Comma,
    #[token(",@")]
    CommaAt,
    #[token("#'")]
    HashQuote,
    #[token("#+")]
    HashPlus,
    #[token("#-")]
    HashMinus,
    #[token("#;")]
    HashSemi,
    #[token("\"", |lex| string_rest(lex))]
    Str,
    #[token("#\\", |lex| char_rest(lex))]
    Char,
    #[token("#:", |lex| atom_rest(lex))]
    #[regex(r#"[^ \t\r\n\x0C\x0B()'";`,#\u{85}\u{a0}\u{1680}\u{2000}-\u{200a}\u{2028}\u{2029}\u{202f}\u{205f}\u{3000}]"#, |lex| atom_rest(lex))]
    Atom,
}

/// Splits `text` into (kind, length in bytes) tokens whose lengths add up to `text.len()`.
pub fn lex(text: &str) -> Vec<(SyntaxKind, usize)> {
    let mut out = Vec::new();
    let mut lex = Tok::lexer(text);
    while let Some(t) = lex.next() {
        let len = lex.span().len();
        let kind = match t {
            Ok(Tok::Whitespace) => SyntaxKind::WHITESPACE,
            Ok(Tok::LineComment) => SyntaxKind::LINE_COMMENT,
            Ok(Tok::BlockComment) => SyntaxKind::BLOCK_COMMENT,
            Ok(Tok::LParen) => SyntaxKind::L_PAREN,
            Ok(Tok::RParen) => SyntaxKind::R_PAREN,
            Ok(Tok::HashParen) => SyntaxKind::HASH_PAREN,
            Ok(Tok::Quote) => SyntaxKind::QUOTE_MARK,
            Ok(Tok::Backquote) => SyntaxKind::BACKQUOTE_MARK,
            Ok(Tok::Comma) => SyntaxKind::COMMA_MARK,
            Ok(Tok::CommaAt) => SyntaxKind::COMMA_AT_MARK,
            Ok(Tok::HashQuote) => SyntaxKind::HASH_QUOTE_MARK,
            Ok(Tok::HashPlus) => SyntaxKind::HASH_PLUS,
            Ok(Tok::HashMinus) => SyntaxKind::HASH_MINUS,
            Ok(Tok::HashSemi) => SyntaxKind::HASH_SEMI,
            Ok(Tok::Str) => SyntaxKind::STRING,
            Ok(Tok::Char) => SyntaxKind::CHAR,
            Ok(Tok::Atom) => SyntaxKind::ATOM,
            Err(()) => SyntaxKind::ERROR_TOKEN,
        };
        // Merge consecutive error bytes into one token.
        if kind == SyntaxKind::ERROR_TOKEN {
            if let Some((SyntaxKind::ERROR_TOKEN, l)) = out.last_mut() {
                *l += len;
                continue;
            }
        }
        out.push((kind, len));
    }
    out
}
