//! Open buffers as ropes, and LSP-style positions (line, character in UTF-16 code units or
//! UTF-8 bytes) to byte offsets and back. Lines end at `\n`, `\r\n` or `\r`, as LSP counts
//! them (ropey is built with `cr_lines` and without Unicode line breaks, so a form feed is
//! not a line end). Positions past a line's end, or past the last line, are clamped.

use ropey::{Rope, RopeSlice};

/// How the `character` of a position counts: negotiated at `initialize`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Encoding {
    Utf8,
    #[default]
    Utf16,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Pos {
    pub line: u32,
    pub character: u32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Range {
    pub start: Pos,
    pub end: Pos,
}

/// One content change of `didChange`: a range and its replacement, or the whole text.
#[derive(Clone, Debug)]
pub struct Edit {
    pub range: Option<Range>,
    pub text: String,
}

/// A text indexed for position conversion.
#[derive(Clone, Debug, Default)]
pub struct Text {
    pub rope: Rope,
}

/// Characters of a line slice without its line terminator.
fn content_chars(line: RopeSlice) -> usize {
    let n = line.len_chars();
    let mut end = n;
    if end > 0 && line.char(end - 1) == '\n' {
        end -= 1;
    }
    if end > 0 && line.char(end - 1) == '\r' {
        end -= 1;
    }
    end
}

impl Text {
    pub fn new(s: &str) -> Text {
        Text { rope: Rope::from_str(s) }
    }

    pub fn len(&self) -> usize {
        self.rope.len_bytes()
    }

    pub fn is_empty(&self) -> bool {
        self.rope.len_bytes() == 0
    }

    /// The byte offset of `p`, clamped to the text.
    pub fn offset(&self, p: Pos, enc: Encoding) -> usize {
        let lines = self.rope.len_lines();
        let line = p.line as usize;
        if line >= lines {
            return self.rope.len_bytes();
        }
        let slice = self.rope.line(line);
        let chars = content_chars(slice);
        let content = slice.slice(..chars);
        let col = p.character as usize;
        let ch = match enc {
            Encoding::Utf16 => content.utf16_cu_to_char(col.min(content.len_utf16_cu())),
            Encoding::Utf8 => content.byte_to_char(col.min(content.len_bytes())),
        };
        self.rope.char_to_byte(self.rope.line_to_char(line) + ch)
    }

    /// The byte offset of the 1-based `line` and character column `col` (as the CLI and a
    /// `# file:line:col` comment count), clamped to the line and the text.
    pub fn offset_of_line_col(&self, line: u32, col: u32) -> usize {
        let line = line.saturating_sub(1) as usize;
        if line >= self.rope.len_lines() {
            return self.rope.len_bytes();
        }
        let slice = self.rope.line(line);
        let ch = (col.saturating_sub(1) as usize).min(content_chars(slice));
        self.rope.char_to_byte(self.rope.line_to_char(line) + ch)
    }

    /// The position of byte `offset` (clamped; inside a character it means that character).
    pub fn pos(&self, offset: usize, enc: Encoding) -> Pos {
        let offset = offset.min(self.rope.len_bytes());
        let ch = self.rope.byte_to_char(offset);
        let line = self.rope.char_to_line(ch);
        let start = self.rope.line_to_char(line);
        let character = match enc {
            Encoding::Utf16 => self.rope.char_to_utf16_cu(ch) - self.rope.char_to_utf16_cu(start),
            Encoding::Utf8 => self.rope.char_to_byte(ch) - self.rope.char_to_byte(start),
        };
        Pos { line: line as u32, character: character as u32 }
    }

    pub fn range(&self, start: usize, end: usize, enc: Encoding) -> Range {
        Range { start: self.pos(start, enc), end: self.pos(end.max(start), enc) }
    }

    /// Applies one edit (an inverted range is taken as empty at its start).
    pub fn apply(&mut self, e: &Edit, enc: Encoding) {
        match e.range {
            None => self.rope = Rope::from_str(&e.text),
            Some(r) => {
                let a = self.offset(r.start, enc);
                let b = self.offset(r.end, enc).max(a);
                let (ca, cb) = (self.rope.byte_to_char(a), self.rope.byte_to_char(b));
                self.rope.remove(ca..cb);
                self.rope.insert(ca, &e.text);
            }
        }
    }

    pub fn to_text(&self) -> String {
        self.rope.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf16_and_utf8_positions_round_trip_and_clamp() {
        let t = Text::new("a😀b\r\nxy\rz\u{c}w\n");
        // Lines: "a😀b", "xy", "z\u{c}w", "" — the form feed is not a line end.
        assert_eq!(t.rope.len_lines(), 4);
        let p = Pos { line: 0, character: 3 };
        assert_eq!(t.offset(p, Encoding::Utf16), 5); // after the emoji (2 code units, 4 bytes)
        assert_eq!(t.pos(5, Encoding::Utf16), p);
        assert_eq!(t.offset(Pos { line: 0, character: 5 }, Encoding::Utf8), 5);
        // Past the line's end: clamped before the `\r\n`.
        assert_eq!(t.offset(Pos { line: 0, character: 99 }, Encoding::Utf16), 6);
        assert_eq!(t.offset(Pos { line: 2, character: 2 }, Encoding::Utf16), 13);
        // Past the last line: the end.
        assert_eq!(t.offset(Pos { line: 99, character: 0 }, Encoding::Utf16), t.len());
    }

    #[test]
    fn edits_apply_in_place() {
        let mut t = Text::new("(foo)\n(bar)\n");
        let r = Range { start: Pos { line: 1, character: 1 }, end: Pos { line: 1, character: 4 } };
        t.apply(&Edit { range: Some(r), text: "baz qux".into() }, Encoding::Utf16);
        assert_eq!(t.to_text(), "(foo)\n(baz qux)\n");
        t.apply(&Edit { range: None, text: "x".into() }, Encoding::Utf16);
        assert_eq!(t.to_text(), "x");
    }
}
