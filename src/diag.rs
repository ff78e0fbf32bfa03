//! Diagnostics and positions shared by every front end: the one [`Diagnostic`] type (syntax,
//! compiler, IPVL parser and the engine's violations all report through it), [`FileId`] (a
//! file's stable identity) and [`LineIndex`] (byte offsets ↔ lines and columns).

use std::fmt;
use std::path::{Component, Path};
use std::sync::Arc;

pub use rowan::{TextRange, TextSize};

/// A file's identity: its path as the [`crate::compile::FileSet`] stores it (normalised, relative
/// to the working directory or absolute). `..` is resolved lexically ([`normalize`]): symbolic
/// links are not followed, so `link/../a` is `a` even where the link points elsewhere (the
/// loader resolves links separately when it confines `load` to the project root). Two loads of the same file get equal ids whatever
/// the order files were read in; cloning is a reference-count increment.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(Arc<str>);

impl FileId {
    /// The id of `path` exactly as given (the file set normalises before it makes ids).
    pub fn new(path: &str) -> FileId {
        FileId(Arc::from(path))
    }
    /// The id of `path` after lexical normalisation ([`normalize`]), as the file set makes it.
    pub fn normalized(path: &str) -> FileId {
        FileId(Arc::from(normalize(Path::new(path)).as_str()))
    }
    /// The id of a text that is no file (a `--set` value, a text read on its own): whoever
    /// reads such a text re-attributes what it reports.
    pub fn untitled() -> FileId {
        FileId(Arc::from("<text>"))
    }
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl std::ops::Deref for FileId {
    type Target = str;
    fn deref(&self) -> &str {
        &self.0
    }
}

impl AsRef<str> for FileId {
    fn as_ref(&self) -> &str {
        &self.0
    }
}

impl AsRef<std::ffi::OsStr> for FileId {
    fn as_ref(&self) -> &std::ffi::OsStr {
        std::ffi::OsStr::new(&*self.0)
    }
}

impl AsRef<Path> for FileId {
    fn as_ref(&self) -> &Path {
        Path::new(&*self.0)
    }
}

impl std::borrow::Borrow<str> for FileId {
    fn borrow(&self) -> &str {
        &self.0
    }
}

impl fmt::Display for FileId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl fmt::Debug for FileId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&*self.0, f)
    }
}

impl PartialEq<str> for FileId {
    fn eq(&self, other: &str) -> bool {
        *self.0 == *other
    }
}

impl PartialEq<&str> for FileId {
    fn eq(&self, other: &&str) -> bool {
        *self.0 == **other
    }
}

/// Lexical normalisation (`a/./b/../c` → `a/c`); no file system access, so `..` removes the
/// preceding name even where that name is a symbolic link (which the file system would
/// follow first). `..` at a root stays there (`/../a` → `/a`); in a relative path, leading
/// `..`s are kept (`a/../../b` → `../b`). The result is a fixed point: normalising it again
/// gives it back. An empty result is `.`.
pub fn normalize(p: &Path) -> String {
    let mut root = String::new();
    let mut rooted = false;
    let mut parts: Vec<String> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match parts.last().map(String::as_str) {
                Some(last) if last != ".." => {
                    parts.pop();
                }
                // `..` of a root is the root itself.
                _ if rooted => {}
                _ => parts.push("..".to_string()),
            },
            Component::Normal(x) => parts.push(x.to_string_lossy().into_owned()),
            Component::RootDir => {
                rooted = true;
                root.push('/');
            }
            Component::Prefix(x) => root.push_str(&x.as_os_str().to_string_lossy()),
        }
    }
    let mut s = root;
    s.push_str(&parts.join("/"));
    if s.is_empty() {
        s.push('.');
    }
    s
}

/// How bad a diagnostic is (LSP's four levels).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Severity {
    Error,
    Warning,
    Information,
    Hint,
}

impl Severity {
    /// As the CLI prints it: `file:line:col: error: …`.
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
            Severity::Information => "info",
            Severity::Hint => "hint",
        }
    }
}

/// A place related to a diagnostic (a violation's call stack entry, say) and what it is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Related {
    pub file: FileId,
    /// Byte range in `file`.
    pub range: TextRange,
    pub message: String,
}

/// The one diagnostic type: a message about a byte range of a file, with a severity and
/// related places. The CLI prints it as `file:line:col: severity: message`; the language
/// server converts the byte range to its positions with the file's [`LineIndex`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    pub file: FileId,
    /// Byte range in `file`.
    pub range: TextRange,
    pub severity: Severity,
    pub message: String,
    pub related: Vec<Related>,
    /// 1-based line of `range`'s start, resolved when the diagnostic was made (so that it
    /// prints without the file's text); see [`Diagnostic::position_only`] for the one exception.
    pub line: u32,
    /// 1-based column of `range`'s start, counted in characters.
    pub col: u32,
}

impl Diagnostic {
    /// A diagnostic at `range` of `file`'s `text` (its line index `index`).
    pub fn in_text(
        file: FileId,
        text: &str,
        index: &LineIndex,
        range: TextRange,
        severity: Severity,
        message: String,
    ) -> Diagnostic {
        let (line, col) = index.line_col(text, usize::from(range.start()));
        Diagnostic { file, range, severity, message, related: Vec::new(), line, col }
    }

    /// A diagnostic whose line and column are already known (an instruction's `ipvl::Loc`).
    /// Line and column are `range`'s start, except for a position only a `# file:line:col`
    /// comment names: its range is empty at 0 and line and column are what counts
    /// ([`Diagnostic::position_only`]).
    pub fn at(file: FileId, range: TextRange, line: u32, col: u32, severity: Severity, message: String) -> Diagnostic {
        Diagnostic { file, range, severity, message, related: Vec::new(), line, col }
    }

    /// A diagnostic about `file` as a whole (it cannot be read, a setting it is run with):
    /// at its start, 1:1.
    pub fn whole_file(file: FileId, severity: Severity, message: String) -> Diagnostic {
        Diagnostic::at(file, TextRange::default(), 1, 1, severity, message)
    }

    pub fn with_related(mut self, related: Vec<Related>) -> Diagnostic {
        self.related = related;
        self
    }

    /// True if only `line` and `col` place this diagnostic (a position an IPVL `# file:line:col`
    /// comment names, with no byte range): whoever has the file's text converts them, rather
    /// than the empty range at 0, to a position.
    pub fn position_only(&self) -> bool {
        position_only(self.range, self.line, self.col)
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// The byte range as `usize`s (to slice the file's text).
    pub fn span(&self) -> std::ops::Range<usize> {
        usize::from(self.range.start())..usize::from(self.range.end())
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}: {}: {}", self.file, self.line, self.col, self.severity.as_str(), self.message)
    }
}

impl std::error::Error for Diagnostic {}

/// Whether a byte range with its line and column is placed by line and column only: the range
/// is empty at 0 but the position is not the file's start.
pub fn position_only(range: TextRange, line: u32, col: u32) -> bool {
    range.is_empty() && range.start() == TextSize::from(0) && (line, col) != (1, 1)
}

/// A file's text with its line index, as the file set keeps it.
#[derive(Debug)]
pub struct SourceFile {
    pub id: FileId,
    pub text: Arc<str>,
    pub lines: LineIndex,
}

impl SourceFile {
    pub fn new(id: FileId, text: Arc<str>) -> SourceFile {
        let lines = LineIndex::new(&text);
        SourceFile { id, text, lines }
    }

    /// A diagnostic at byte range `range` of this file.
    pub fn diagnostic(&self, range: TextRange, severity: Severity, message: String) -> Diagnostic {
        Diagnostic::in_text(self.id.clone(), &self.text, &self.lines, range, severity, message)
    }

    /// 1-based line and character column of byte `offset`.
    pub fn line_col(&self, offset: usize) -> (u32, u32) {
        self.lines.line_col(&self.text, offset)
    }
}

/// The byte range `start..end` (an empty range at `start` if `end < start`).
pub fn range(start: u32, end: u32) -> TextRange {
    TextRange::new(TextSize::from(start), TextSize::from(end.max(start)))
}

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

#[cfg(test)]
mod diagnostic_tests {
    use super::*;

    #[test]
    fn file_ids_are_paths_compared_by_value() {
        let a = FileId::normalized("p/./lib/../a.lisp");
        assert_eq!(a, FileId::new("p/a.lisp"));
        assert_eq!(a, "p/a.lisp");
        assert_eq!(a.as_str(), "p/a.lisp");
        assert_eq!(format!("{a} {a:?}"), "p/a.lisp \"p/a.lisp\"");
        let mut m = std::collections::BTreeMap::new();
        m.insert(a.clone(), 1);
        assert_eq!(m.get("p/a.lisp"), Some(&1));
        assert_ne!(a, FileId::new("p/b.lisp"));
    }

    #[test]
    fn diagnostics_print_as_the_cli_does() {
        let text = "(a)\n  ;ü\n  (bad)\n";
        let f = SourceFile::new(FileId::new("dir/plan.lisp"), Arc::from(text));
        let at = text.find("(bad)").unwrap() as u32;
        let d = f.diagnostic(range(at, at + 5), Severity::Error, "no good".into());
        assert_eq!((d.line, d.col), (3, 3));
        assert_eq!(&text[d.span()], "(bad)");
        assert_eq!(d.to_string(), "dir/plan.lisp:3:3: error: no good");
        assert!(d.is_error());
        let w = Diagnostic::whole_file(FileId::new("x.lisp"), Severity::Warning, "careful".into());
        assert_eq!(w.to_string(), "x.lisp:1:1: warning: careful");
        assert_eq!(w.range, TextRange::default());
        // Columns count characters: after "ü" (two bytes) the column is one less than bytes.
        let after = text.find('ü').unwrap() as u32 + 2;
        let d = f.diagnostic(range(after, after), Severity::Hint, "h".into());
        assert_eq!(d.to_string(), "dir/plan.lisp:2:5: hint: h");
        let r = Related { file: f.id.clone(), range: range(0, 3), message: "in f".into() };
        assert_eq!(d.clone().with_related(vec![r.clone()]).related, vec![r]);
    }

    #[test]
    fn parent_dirs_at_a_root_or_beyond_the_start() {
        let n = |p: &str| normalize(Path::new(p));
        assert_eq!(n("/.."), "/");
        assert_eq!(n("/../a"), "/a");
        assert_eq!(n("/a/../../b"), "/b");
        assert_eq!(n(".."), "..");
        assert_eq!(n("a/../.."), "..");
        assert_eq!(n("../a/.."), "..");
        assert_eq!(n("a/.."), ".");
        assert_eq!(n("../../a/./b/../c"), "../../a/c");
        assert_eq!(n("./"), ".");
        assert_eq!(n("/"), "/");
        assert_eq!(n("a//b/"), "a/b");
    }

    proptest::proptest! {
        /// Over random sequences of `.`, `..` and names, rooted or not: the result is a fixed
        /// point, has no empty part or trailing slash, and keeps `..` only at the start of a
        /// relative path.
        #[test]
        fn normalize_is_idempotent(rooted: bool, parts in proptest::collection::vec(0u8..5, 0..12)) {
            let names = [".", "..", "a", "b", ".."];
            let p = format!("{}{}", if rooted { "/" } else { "" },
                parts.iter().map(|&i| names[i as usize]).collect::<Vec<_>>().join("/"));
            let once = normalize(Path::new(&p));
            proptest::prop_assert_eq!(&normalize(Path::new(&once)), &once, "of {:?}", p);
            proptest::prop_assert!(!once.contains("//") && (once == "/" || !once.ends_with('/')), "{:?} → {:?}", p, once);
            proptest::prop_assert_eq!(once.starts_with('/'), rooted);
            let body = once.trim_start_matches('/');
            let ups = body.split('/').take_while(|c| *c == "..").count();
            proptest::prop_assert!(body.split('/').skip(ups).all(|c| c != ".." && c != "."  || body == "."), "{:?}", once);
            proptest::prop_assert!(!rooted || ups == 0);
        }
    }

    #[test]
    fn a_reversed_range_is_empty_at_its_start() {
        assert_eq!(range(5, 2), TextRange::empty(TextSize::from(5)));
    }
}
