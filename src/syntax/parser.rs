//! Tokens → green tree. Error-resilient: it never fails, every byte ends up in the tree, and
//! errors are collected beside it (and wrapped in `ERROR` nodes where there is no form).
//!
//! Recovery: an unmatched `)` becomes an `ERROR` node; an unclosed list ends at the end of
//! the file, or earlier at a `(` in column 0 (the start of the next top-level form, by the
//! convention every Lisp editor uses), so one broken form leaves the others intact.
//!
//! Nesting is bounded: a node deeper than [`MAX_NESTING`] (lists, vectors, quote and feature
//! prefixes all count) is reported once and its text kept flat in an `ERROR` node, so every
//! walk of the tree, here and downstream (the compiler, quasiquote, rowan's recursive drop),
//! recurses at most that deep. The tree is built without rowan's node cache, whose rehashing
//! rehashes whole subtrees and made deep input quadratic.

use super::kind::SyntaxKind::{self, *};
use rowan::{GreenNode, GreenToken, NodeOrToken, TextRange, TextSize};
use rustc_hash::FxHashMap;

/// How deep nodes may nest. Real Lisp code stays far below; the compiler's recursive walk
/// needs 1–2 KiB of stack per level (so 2 MiB, a test thread's stack, suffice today).
pub const MAX_NESTING: usize = 1000;

struct P<'t> {
    text: &'t str,
    toks: Vec<(SyntaxKind, usize, usize)>, // kind, start, len
    pos: usize,
    b: Builder<'t>,
    /// (range, message): made diagnostics of the file by `syntax::parse_file`.
    errors: Vec<(TextRange, String)>,
    /// An error already reported (an unterminated string or comment, nesting too deep) ran
    /// to the end of the file: the top-level form's "unclosed" would be the same problem.
    swallowed: bool,
    /// Nodes open around the current position (lists, vectors, prefixes).
    nest: usize,
}

/// A green-tree builder without rowan's node cache (linear in the input, whatever its shape).
/// Tokens are still shared by (kind, text).
struct Builder<'t> {
    open: Vec<(SyntaxKind, usize)>,
    children: Vec<NodeOrToken<GreenNode, GreenToken>>,
    tokens: FxHashMap<(SyntaxKind, &'t str), GreenToken>,
}

impl<'t> Builder<'t> {
    fn start_node(&mut self, k: SyntaxKind) {
        self.open.push((k, self.children.len()));
    }
    fn finish_node(&mut self) {
        if let Some((k, first)) = self.open.pop() {
            let node = GreenNode::new(k.into(), self.children.drain(first..));
            self.children.push(NodeOrToken::Node(node));
        }
    }
    fn token(&mut self, k: SyntaxKind, text: &'t str) {
        let t = self.tokens.entry((k, text)).or_insert_with(|| GreenToken::new(k.into(), text)).clone();
        self.children.push(NodeOrToken::Token(t));
    }
    fn finish(mut self) -> GreenNode {
        while !self.open.is_empty() {
            self.finish_node();
        }
        match self.children.pop() {
            Some(NodeOrToken::Node(n)) => n,
            _ => GreenNode::new(ROOT.into(), std::iter::empty()),
        }
    }
}

pub fn parse(text: &str) -> (GreenNode, Vec<(TextRange, String)>) {
    let mut start = 0;
    let toks = super::lexer::lex(text)
        .into_iter()
        .map(|(k, l)| {
            let t = (k, start, l);
            start += l;
            t
        })
        .collect();
    let b = Builder { open: Vec::new(), children: Vec::new(), tokens: FxHashMap::default() };
    let mut p = P { text, toks, pos: 0, b, errors: Vec::new(), swallowed: false, nest: 0 };
    p.b.start_node(ROOT);
    loop {
        p.trivia();
        match p.peek() {
            None => break,
            Some(R_PAREN) => {
                p.error_here("unmatched `)`");
                p.b.start_node(ERROR);
                p.bump();
                p.b.finish_node();
            }
            Some(_) => {
                p.swallowed = false;
                p.form(0)
            }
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
            self.b.token(k, &self.text[s..s + l]);
            self.pos += 1;
        }
    }
    fn trivia(&mut self) {
        while matches!(self.peek(), Some(k) if k.is_trivia()) {
            if self.peek() == Some(BLOCK_COMMENT) {
                let (_, s, l) = self.toks[self.pos];
                if !self.text[s..s + l].ends_with("|#") {
                    self.error_at(self.range(self.pos), "unterminated `#|` comment");
                    self.swallowed = true;
                }
            }
            self.bump();
        }
    }
    fn error_at(&mut self, range: TextRange, msg: &str) {
        self.errors.push((range, msg.to_string()));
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

    /// One form (the caller has skipped trivia). `depth` is the list nesting; `self.nest`
    /// counts every enclosing node (prefixes too) and bounds the recursion.
    fn form(&mut self, depth: usize) {
        let Some(k) = self.peek() else { return };
        let opens = matches!(
            k,
            L_PAREN
                | HASH_PAREN
                | QUOTE_MARK
                | BACKQUOTE_MARK
                | COMMA_MARK
                | COMMA_AT_MARK
                | HASH_QUOTE_MARK
                | HASH_PLUS
                | HASH_MINUS
                | HASH_SEMI
        );
        if !opens {
            return self.leaf(k);
        }
        if self.nest >= MAX_NESTING {
            return self.too_deep();
        }
        self.nest += 1;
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
                self.b.start_node(node);
                let at = self.pos;
                self.bump();
                self.operand_form(depth, at);
                self.b.finish_node();
            }
            HASH_PLUS | HASH_MINUS => {
                self.b.start_node(FEATURE);
                let at = self.pos;
                self.bump();
                self.operand_form(depth, at);
                self.operand_form(depth, at);
                self.b.finish_node();
            }
            HASH_SEMI => {
                self.b.start_node(DATUM_COMMENT);
                let at = self.pos;
                self.bump();
                self.operand_form(depth, at);
                self.b.finish_node();
            }
            _ => {}
        }
        self.nest -= 1;
    }

    /// A form that is a single token (or an `ERROR` node around one).
    fn leaf(&mut self, k: SyntaxKind) {
        match k {
            STRING => {
                let (_, s, l) = self.toks[self.pos];
                let t = &self.text[s..s + l];
                if l < 2 || !t.ends_with('"') || is_escaped_end(t) {
                    self.error_here("unterminated string");
                    self.swallowed = true;
                }
                self.bump();
            }
            ATOM => {
                let (_, s, l) = self.toks[self.pos];
                let t = &self.text[s..s + l];
                if super::zero_ratio(t) {
                    self.error_here(&format!("division by zero in the ratio `{t}`"));
                } else if let Some(c) = super::case::unsupported_char(t) {
                    self.error_here(&format!(
                        "the character `{c}` (U+{:04X}) in a symbol: SBCL's reader normalizes it with its neighbours or reads it as a digit, which seecer does not model (escape it with `|…|`)",
                        c as u32
                    ));
                }
                self.bump();
            }
            CHAR => self.bump(),
            ERROR_TOKEN => {
                let (_, s, l) = self.toks[self.pos];
                let msg = if self.text[s..s + l].starts_with('#') {
                    "unsupported `#` reader syntax"
                } else {
                    "unexpected character"
                };
                self.error_here(msg);
                self.b.start_node(ERROR);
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

    /// A node nested deeper than [`MAX_NESTING`]: one error, and the rest of the datum (up to
    /// its balancing `)`, the end of the file or a `(` in column 0) kept flat in an `ERROR` node.
    fn too_deep(&mut self) {
        self.error_here(&format!("nesting deeper than {MAX_NESTING}"));
        self.b.start_node(ERROR);
        // `open`: lists open in the skipped text; `need`: data still to read at its top (a
        // prefix turns the datum it starts into as many as it takes operands).
        let (mut open, mut need) = (0usize, 1usize);
        while let Some(k) = self.peek() {
            if open > 0 && self.at_line_start(self.pos) {
                break;
            }
            let mut datum_done = false;
            match k {
                L_PAREN | HASH_PAREN => open += 1,
                R_PAREN if open == 0 => break,
                R_PAREN => {
                    open -= 1;
                    datum_done = open == 0;
                }
                HASH_PLUS | HASH_MINUS if open == 0 => need += 1,
                QUOTE_MARK | BACKQUOTE_MARK | COMMA_MARK | COMMA_AT_MARK | HASH_QUOTE_MARK | HASH_SEMI => {}
                k if k.is_trivia() => {}
                _ => datum_done = open == 0,
            }
            self.bump();
            if datum_done {
                need -= 1;
                if need == 0 {
                    break;
                }
            }
        }
        if open > 0 || need > 0 {
            self.swallowed = true;
        }
        self.b.finish_node();
    }

    fn list(&mut self, depth: usize, node: SyntaxKind) {
        let open = self.pos;
        self.b.start_node(node);
        self.bump();
        loop {
            self.trivia();
            match self.peek() {
                // Only the top-level form reports: the lists inside it end for the same reason.
                None => {
                    if depth == 0 && !self.swallowed {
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
                    if depth == 0 && !self.swallowed {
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
