//! Tokens → green tree. Error-resilient: it never fails, every byte ends up in the tree, and
//! errors are collected beside it (and wrapped in `ERROR` nodes where there is no form).
//!
//! Recovery: an unmatched `)` becomes an `ERROR` node; an unclosed list ends at the end of
//! the file, or earlier at a `(` in column 0 (the start of the next top-level form, by the
//! convention every Lisp editor uses), so one broken form leaves the others intact.

use super::kind::SyntaxKind::{self, *};
use super::SyntaxError;
use rowan::{GreenNode, GreenNodeBuilder, TextRange, TextSize};

struct P<'t> {
    text: &'t str,
    toks: Vec<(SyntaxKind, usize, usize)>, // kind, start, len
    pos: usize,
    b: GreenNodeBuilder<'static>,
    errors: Vec<SyntaxError>,
}

pub fn parse(text: &str) -> (GreenNode, Vec<SyntaxError>) {
    let mut start = 0;
    let toks = super::lexer::lex(text)
        .into_iter()
        .map(|(k, l)| {
            let t = (k, start, l);
            start += l;
            t
        })
        .collect();
    let mut p = P { text, toks, pos: 0, b: GreenNodeBuilder::new(), errors: Vec::new() };
    p.b.start_node(ROOT.into());
    loop {
        p.trivia();
        match p.peek() {
            None => break,
            Some(R_PAREN) => {
                p.error_here("unmatched `)`");
                p.b.start_node(ERROR.into());
                p.bump();
                p.b.finish_node();
            }
            Some(_) => p.form(0),
        }
    }
    p.b.finish_node();
    (p.b.finish(), p.errors)
}

impl P<'_> {
    fn peek(&self) -> Option<SyntaxKind> {
        self.toks.get(self.pos).map(|t| t.0)
    }
    fn range(&self, i: usize) -> TextRange {
        let (_, s, l) = self.toks[i];
        TextRange::at(TextSize::from(s as u32), TextSize::from(l as u32))
    }
    fn bump(&mut self) {
        if let Some(&(k, s, l)) = self.toks.get(self.pos) {
            self.b.token(k.into(), &self.text[s..s + l]);
            self.pos += 1;
        }
    }
    fn trivia(&mut self) {
        while matches!(self.peek(), Some(k) if k.is_trivia()) {
            if self.peek() == Some(BLOCK_COMMENT) {
                let (_, s, l) = self.toks[self.pos];
                if !self.text[s..s + l].ends_with("|#") {
                    self.error_at(self.range(self.pos), "unterminated `#|` comment");
                }
            }
            self.bump();
        }
    }
    fn error_at(&mut self, range: TextRange, msg: &str) {
        self.errors.push(SyntaxError { range, message: msg.to_string() });
    }
    fn error_here(&mut self, msg: &str) {
        let r = if self.pos < self.toks.len() {
            self.range(self.pos)
        } else {
            TextRange::empty(TextSize::from(self.text.len() as u32))
        };
        self.error_at(r, msg);
    }
    /// True if the token at `i` is a `(` in column 0.
    fn at_line_start(&self, i: usize) -> bool {
        let (k, s, _) = self.toks[i];
        k == L_PAREN && (s == 0 || self.text.as_bytes()[s - 1] == b'\n')
    }

    /// One form (the caller has skipped trivia). `depth` is the list nesting.
    fn form(&mut self, depth: usize) {
        let Some(k) = self.peek() else { return };
        match k {
            L_PAREN | HASH_PAREN => self.list(depth, if k == L_PAREN { LIST } else { VECTOR }),
            QUOTE_MARK | BACKQUOTE_MARK | COMMA_MARK | COMMA_AT_MARK | HASH_QUOTE_MARK => {
                let node = match k {
                    QUOTE_MARK => QUOTE,
                    BACKQUOTE_MARK => QUASIQUOTE,
                    COMMA_MARK => UNQUOTE,
                    COMMA_AT_MARK => UNQUOTE_SPLICING,
                    _ => FUNCTION,
                };
                self.b.start_node(node.into());
                let at = self.pos;
                self.bump();
                self.operand_form(depth, at);
                self.b.finish_node();
            }
            HASH_PLUS | HASH_MINUS => {
                self.b.start_node(FEATURE.into());
                let at = self.pos;
                self.bump();
                self.operand_form(depth, at);
                self.operand_form(depth, at);
                self.b.finish_node();
            }
            HASH_SEMI => {
                self.b.start_node(DATUM_COMMENT.into());
                let at = self.pos;
                self.bump();
                self.operand_form(depth, at);
                self.b.finish_node();
            }
            STRING => {
                let (_, s, l) = self.toks[self.pos];
                let t = &self.text[s..s + l];
                if l < 2 || !t.ends_with('"') || is_escaped_end(t) {
                    self.error_here("unterminated string");
                }
                self.bump();
            }
            ATOM | CHAR => self.bump(),
            ERROR_TOKEN => {
                let (_, s, l) = self.toks[self.pos];
                let msg = if self.text[s..s + l].starts_with('#') {
                    "unsupported `#` reader syntax"
                } else {
                    "unexpected character"
                };
                self.error_here(msg);
                self.b.start_node(ERROR.into());
                self.bump();
                self.b.finish_node();
            }
            R_PAREN => {
                // Only reached as an operand of a prefix (`'` then `)`): leave it to the list.
            }
            _ => self.bump(),
        }
    }

    /// The form after a prefix such as `'` or `#+`.
    fn operand_form(&mut self, depth: usize, prefix: usize) {
        self.trivia();
        match self.peek() {
            None | Some(R_PAREN) => {
                let r = self.range(prefix);
                self.error_at(r, "expected a form after this");
            }
            Some(_) if depth > 0 && self.at_line_start(self.pos) => {
                let r = self.range(prefix);
                self.error_at(r, "expected a form after this");
            }
            Some(_) => self.form(depth),
        }
    }

    fn list(&mut self, depth: usize, node: SyntaxKind) {
        let open = self.pos;
        self.b.start_node(node.into());
        self.bump();
        loop {
            self.trivia();
            match self.peek() {
                // Only the top-level form reports: the lists inside it end for the same reason.
                None => {
                    if depth == 0 {
                        let r = self.range(open);
                        self.error_at(r, "unclosed `(`: this list has no matching `)`");
                    }
                    break;
                }
                Some(R_PAREN) => {
                    self.bump();
                    break;
                }
                Some(_) if self.at_line_start(self.pos) => {
                    if depth == 0 {
                        let r = self.range(open);
                        self.error_at(r, "unclosed `(`: a new top-level form starts before its `)`");
                    }
                    break;
                }
                Some(_) => self.form(depth + 1),
            }
        }
        self.b.finish_node();
    }
}

/// A string token like `"abc\"` ends in an escaped quote, so it is unterminated.
fn is_escaped_end(t: &str) -> bool {
    let body = &t[1..t.len() - 1];
    body.chars().rev().take_while(|c| *c == '\\').count() % 2 == 1
}
