//! Diagnostics and positions shared by every front end.

use std::fmt;

/// A bad-input error at a source position: printed as `file:line:col: error: message`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    pub file: String,
    /// 1-based line.
    pub line: u32,
    /// 1-based column, counted in characters.
    pub col: u32,
    pub message: String,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}: error: {}", self.file, self.line, self.col, self.message)
    }
}

impl std::error::Error for Diagnostic {}

/// How a column counts: LSP clients speak UTF-16 code units unless they offer UTF-8; the CLI
/// counts characters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// UTF-8 bytes.
    Utf8,
    /// UTF-16 code units (LSP's default).
    Utf16,
    /// Unicode scalar values (characters).
    Chars,
}

impl Encoding {
    fn width(self, c: char) -> usize {
        match self {
            Encoding::Utf8 => c.len_utf8(),
            Encoding::Utf16 => c.len_utf16(),
            Encoding::Chars => 1,
        }
    }
}

/// A 0-based line and a 0-based column in some [`Encoding`] (LSP's `Position`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct LineCol {
    pub line: u32,
    pub col: u32,
}

/// Maps byte offsets of a text to lines and columns and back. Lines end at `\n`, `\r\n` or a
/// lone `\r` (as in LSP); a form feed is an ordinary character, never a line break.
#[derive(Clone, Debug)]
pub struct LineIndex {
    /// Byte offset of each line's first character.
    starts: Vec<usize>,
    /// Byte offset where each line's text ends (before its terminator).
    ends: Vec<usize>,
    /// Per line: true if it is all ASCII, so a column is a byte difference (counting
    /// characters per lookup made a long one-line file quadratic).
    ascii: Vec<bool>,
}

impl LineIndex {
    pub fn new(text: &str) -> LineIndex {
        let b = text.as_bytes();
        let mut starts = vec![0];
        let mut ends = Vec::new();
        let mut ascii = vec![true];
        let mut i = 0;
        while i < b.len() {
            match b[i] {
                b'\n' => {
                    ends.push(i);
                    starts.push(i + 1);
                    ascii.push(true);
                }
                b'\r' => {
                    ends.push(i);
                    if b.get(i + 1) == Some(&b'\n') {
                        i += 1;
                    }
                    starts.push(i + 1);
                    ascii.push(true);
                }
                c if !c.is_ascii() => {
                    if let Some(a) = ascii.last_mut() {
                        *a = false;
                    }
                }
                _ => {}
            }
            i += 1;
        }
        ends.push(b.len());
        LineIndex { starts, ends, ascii }
    }

    /// The number of lines (a text without a trailing newline still has its last line).
    pub fn line_count(&self) -> usize {
        self.starts.len()
    }

    fn line_of(&self, offset: usize) -> usize {
        match self.starts.binary_search(&offset) {
            Ok(l) => l,
            Err(l) => l.saturating_sub(1),
        }
    }

    /// 0-based line and column of byte `offset` in `text`, columns counted in `enc`. An offset
    /// inside a character or a line terminator is moved back to the character's start or the
    /// line's end.
    pub fn position(&self, text: &str, offset: usize, enc: Encoding) -> LineCol {
        let offset = offset.min(text.len());
        let line = self.line_of(offset);
        let start = self.starts[line];
        let end = self.ends[line].min(offset);
        if self.ascii[line] {
            return LineCol { line: line as u32, col: (end - start) as u32 };
        }
        let col: usize = text
            .get(start..)
            .map(|s| s.char_indices().take_while(|(i, _)| start + i < end).map(|(_, c)| enc.width(c)).sum())
            .unwrap_or(0);
        LineCol { line: line as u32, col: col as u32 }
    }

    /// The byte offset of `pos`, columns counted in `enc`. A line past the end gives the end
    /// of the text; a column past the line's end, or inside a character, is clamped to the
    /// line's end or the character's start (LSP asks servers to clamp).
    pub fn offset(&self, text: &str, pos: LineCol, enc: Encoding) -> usize {
        let line = pos.line as usize;
        if line >= self.starts.len() {
            return text.len();
        }
        let (start, end) = (self.starts[line], self.ends[line]);
        let want = pos.col as usize;
        if self.ascii[line] {
            return (start + want).min(end);
        }
        let mut col = 0usize;
        for (i, c) in text.get(start..end).unwrap_or("").char_indices() {
            let w = enc.width(c);
            if col + w > want {
                return start + i;
            }
            col += w;
        }
        end
    }

    /// 1-based line and character column of byte `offset` in `text` (the CLI's positions).
    pub fn line_col(&self, text: &str, offset: usize) -> (u32, u32) {
        let p = self.position(text, offset, Encoding::Chars);
        (p.line + 1, p.col + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_and_cli_positions() {
        let t = "(a)\n(bc d)\n";
        let ix = LineIndex::new(t);
        assert_eq!(ix.line_col(t, 0), (1, 1));
        assert_eq!(ix.line_col(t, 5), (2, 2));
        assert_eq!(ix.line_col(t, t.len()), (3, 1));
        assert_eq!(ix.line_count(), 3);
    }

    #[test]
    fn non_ascii_columns_per_encoding() {
        // "ü" is 2 UTF-8 bytes, 1 UTF-16 unit; "𝄞" is 4 bytes, 2 units, 1 char.
        let t = ";ü𝄞x\n(f)";
        let ix = LineIndex::new(t);
        let x = t.find('x').unwrap();
        assert_eq!(ix.position(t, x, Encoding::Utf8), LineCol { line: 0, col: 7 });
        assert_eq!(ix.position(t, x, Encoding::Utf16), LineCol { line: 0, col: 4 });
        assert_eq!(ix.position(t, x, Encoding::Chars), LineCol { line: 0, col: 3 });
        for enc in [Encoding::Utf8, Encoding::Utf16, Encoding::Chars] {
            for (i, _) in t.char_indices() {
                assert_eq!(ix.offset(t, ix.position(t, i, enc), enc), i, "{enc:?} at {i}");
            }
        }
        // Inside the surrogate pair: clamped to the character's start.
        assert_eq!(ix.offset(t, LineCol { line: 0, col: 3 }, Encoding::Utf16), t.find('𝄞').unwrap());
    }

    #[test]
    fn crlf_lone_cr_and_form_feed() {
        let t = "a\r\nb\rc\x0cd\ne";
        let ix = LineIndex::new(t);
        assert_eq!(ix.line_count(), 4);
        assert_eq!(ix.position(t, t.find('b').unwrap(), Encoding::Utf16), LineCol { line: 1, col: 0 });
        assert_eq!(ix.position(t, t.find('d').unwrap(), Encoding::Utf16), LineCol { line: 2, col: 2 });
        // The `\n` of a `\r\n` belongs to the terminator: it maps to the line's end.
        assert_eq!(ix.position(t, 2, Encoding::Utf16), LineCol { line: 0, col: 1 });
        assert_eq!(ix.line_col(t, t.find('e').unwrap()), (4, 1));
    }

    #[test]
    fn out_of_range_positions_clamp() {
        let t = "ab\ncd";
        let ix = LineIndex::new(t);
        assert_eq!(ix.offset(t, LineCol { line: 0, col: 99 }, Encoding::Utf16), 2);
        assert_eq!(ix.offset(t, LineCol { line: 7, col: 0 }, Encoding::Utf16), t.len());
        assert_eq!(ix.position(t, 999, Encoding::Utf16), LineCol { line: 1, col: 2 });
    }
}
