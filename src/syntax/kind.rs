//! Token and node kinds of the Lisp syntax tree (one enum, as rowan wants).

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u16)]
#[allow(non_camel_case_types)]
pub enum SyntaxKind {
    // tokens
    WHITESPACE = 0,
    LINE_COMMENT,
    BLOCK_COMMENT,
    L_PAREN,
    R_PAREN,
    /// `#(`
    HASH_PAREN,
    QUOTE_MARK,
    BACKQUOTE_MARK,
    COMMA_MARK,
    COMMA_AT_MARK,
    /// `#'`
    HASH_QUOTE_MARK,
    /// `#+`
    HASH_PLUS,
    /// `#-`
    HASH_MINUS,
    /// `#;`
    HASH_SEMI,
    STRING,
    CHAR,
    /// A symbol or number token (classified by the typed layer), including `#:sym`.
    ATOM,
    /// Bytes that start no token (an unknown `#` dispatch, a stray `|`).
    ERROR_TOKEN,
    // nodes
    ROOT,
    LIST,
    VECTOR,
    QUOTE,
    QUASIQUOTE,
    UNQUOTE,
    UNQUOTE_SPLICING,
    FUNCTION,
    /// `#+feature form` / `#-feature form`
    FEATURE,
    /// `#; form`
    DATUM_COMMENT,
    ERROR,
}

impl SyntaxKind {
    pub fn is_trivia(self) -> bool {
        matches!(self, SyntaxKind::WHITESPACE | SyntaxKind::LINE_COMMENT | SyntaxKind::BLOCK_COMMENT)
    }
}

impl From<SyntaxKind> for rowan::SyntaxKind {
    fn from(k: SyntaxKind) -> Self {
        rowan::SyntaxKind(k as u16)
    }
}

#[derive(Debug, Copy, Clone, Ord, PartialOrd, Eq, PartialEq, Hash)]
pub enum Lang {}

impl rowan::Language for Lang {
    type Kind = SyntaxKind;
    fn kind_from_raw(raw: rowan::SyntaxKind) -> SyntaxKind {
        assert!(raw.0 <= SyntaxKind::ERROR as u16);
        // SAFETY: SyntaxKind is repr(u16) and raw.0 is in range (checked above).
        unsafe { std::mem::transmute::<u16, SyntaxKind>(raw.0) }
    }
    fn kind_to_raw(kind: SyntaxKind) -> rowan::SyntaxKind {
        kind.into()
    }
}

pub type SyntaxNode = rowan::SyntaxNode<Lang>;
pub type SyntaxToken = rowan::SyntaxToken<Lang>;
pub type SyntaxElement = rowan::SyntaxElement<Lang>;
