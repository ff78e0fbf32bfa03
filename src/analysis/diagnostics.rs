//! Diagnostics: compile errors, violations of a verification (at the violated form, and at
//! the innermost form of the failing path in every other file it passes through), an
//! incomplete run, and plans that redefine a global of a file they load.

use super::text::{Encoding, Range, Text};
use super::VerifyResult;
use crate::compile;
use crate::diag;
use crate::ipvl::{Loc, Program};
use crate::syntax;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use std::sync::Arc;

pub use crate::diag::Severity;

/// Related information in the editor's positions: a place (path, range) and what it is.
#[derive(Clone, Debug, PartialEq)]
pub struct EditorRelated {
    pub path: String,
    pub range: Range,
    pub message: String,
}

/// A [`diag::Diagnostic`] in the editor's positions (line and column in the client's
/// encoding), with what only the editor shows: the violation kind as code and the violation
/// it reports, for code actions. Made from a `diag::Diagnostic` by [`EditorDiagnostic::of`] only.
#[derive(Clone, Debug, PartialEq)]
pub struct EditorDiagnostic {
    pub range: Range,
    pub severity: Severity,
    /// The violation kind (`assert`, `division-by-zero`, …), for violations.
    pub code: Option<String>,
    pub message: String,
    pub related: Vec<EditorRelated>,
    /// The violation this diagnostic reports, for code actions.
    pub data: Option<ViolationRef>,
}

/// Which violation of which entry's result a diagnostic reports (its `data` on the wire).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ViolationRef {
    /// Its index in the entry's result.
    pub violation: usize,
    /// The entry (path).
    pub entry: String,
    /// The entry's document version the result is of.
    pub version: Option<i32>,
}

impl EditorDiagnostic {
    /// A diagnostic only the editor shows (a broken `seecer.toml`, a failed run), already in
    /// its positions.
    pub fn new(range: Range, severity: Severity, message: String) -> EditorDiagnostic {
        EditorDiagnostic { range, severity, code: None, message, related: Vec::new(), data: None }
    }

    /// `d` in the editor's positions: its range and its related places' ranges converted
    /// with the texts of their files (a file not among `texts` gets the empty range at 0:0).
    pub fn of(d: &diag::Diagnostic, texts: &BTreeMap<String, Text>, enc: Encoding) -> EditorDiagnostic {
        let at = |file: &diag::FileId, r: diag::TextRange| {
            texts.get(file.as_str()).map(|t| t.range(r.start().into(), r.end().into(), enc)).unwrap_or_default()
        };
        let range = match texts.get(d.file.as_str()) {
            Some(t) if d.position_only() => {
                let o = t.offset_of_line_col(d.line, d.col);
                t.range(o, o, enc)
            }
            _ => at(&d.file, d.range),
        };
        let related = d
            .related
            .iter()
            .map(|e| EditorRelated {
                path: e.file.to_string(),
                range: at(&e.file, e.range),
                message: e.message.clone(),
            })
            .collect();
        EditorDiagnostic { range, severity: d.severity, code: None, message: d.message.clone(), related, data: None }
    }
}

/// `d` with its file ids normalised as the analysis keys its texts.
fn normalized(d: &diag::Diagnostic) -> diag::Diagnostic {
    let mut d = d.clone();
    d.file = diag::FileId::normalized(&d.file);
    for r in &mut d.related {
        r.file = diag::FileId::normalized(&r.file);
    }
    d
}

/// A compile diagnostic in the editor's positions (its related places too).
pub fn compile_diag(d: &diag::Diagnostic, texts: &BTreeMap<String, Text>, enc: Encoding) -> EditorDiagnostic {
    EditorDiagnostic::of(&normalized(d), texts, enc)
}

fn file_of(prog: &Program, loc: Loc) -> String {
    compile::normalize(Path::new(prog.file(loc)))
}

/// Byte offsets of the texts a stale result was computed on, moved to where the same text
/// is now. Per file the old and new texts differ in one span found as their common prefix
/// and suffix (however many edits made it): an offset before the span stays, one after it
/// moves by the span's change in length, one inside goes to the span's start. (Where the
/// inserted text repeats the text next to it the split is ambiguous, and a diagnostic there
/// may land on the repeated copy: the same text, one copy over.)
#[derive(Default)]
pub struct Moved(HashMap<String, (usize, usize, usize)>);

impl Moved {
    pub fn new(old: &[(String, Arc<str>)], new: &[(String, Arc<str>)]) -> Moved {
        let mut m = HashMap::new();
        for (path, o) in old {
            let Some((_, n)) = new.iter().find(|(p, _)| p == path) else { continue };
            if Arc::ptr_eq(o, n) || o == n {
                continue;
            }
            let (ob, nb) = (o.as_bytes(), n.as_bytes());
            let mut p = ob.iter().zip(nb).take_while(|(a, b)| a == b).count();
            let most = ob.len().min(nb.len()) - p;
            let mut s = ob.iter().rev().zip(nb.iter().rev()).take(most).take_while(|(a, b)| a == b).count();
            // Whole characters only (the prefix and suffix are the same bytes in both texts).
            while !o.is_char_boundary(p) {
                p -= 1;
            }
            while !o.is_char_boundary(o.len() - s) {
                s -= 1;
            }
            m.insert(path.clone(), (p, o.len() - s, n.len() - s));
        }
        Moved(m)
    }

    /// Where offset `o` of `file`'s old text is in its new text. At a pure insertion
    /// point a range's start goes after the inserted text and its end before it.
    pub fn offset(&self, file: &str, o: u32, end: bool) -> u32 {
        let Some(&(p, old_end, new_end)) = self.0.get(file) else { return o };
        let o = o as usize;
        let at = if o < p || (end && o == p) {
            o
        } else if o >= old_end {
            o - old_end + new_end
        } else {
            p
        };
        u32::try_from(at).unwrap_or(u32::MAX)
    }

    fn range(&self, file: &str, r: diag::TextRange) -> diag::TextRange {
        diag::range(self.offset(file, r.start().into(), false), self.offset(file, r.end().into(), true))
    }
}

fn loc_range(texts: &BTreeMap<String, Text>, prog: &Program, loc: Loc, enc: Encoding, moved: &Moved) -> Range {
    let file = file_of(prog, loc);
    let loc = Loc { start: moved.offset(&file, loc.start, false), end: moved.offset(&file, loc.end, true), ..loc };
    match texts.get(&file) {
        Some(t) if diag::position_only(diag::range(loc.start, loc.end), loc.line, loc.col) => {
            let o = t.offset_of_line_col(loc.line, loc.col);
            t.range(o, o, enc)
        }
        Some(t) => t.range(loc.start as usize, loc.end as usize, enc),
        None => Range::default(),
    }
}

fn short(path: &str) -> String {
    Path::new(path).file_name().map(|s| s.to_string_lossy().to_string()).unwrap_or_else(|| path.to_string())
}

/// The violation diagnostics of `r` (the result of entry `root`) that land in `path`.
pub fn violations(
    root: &str,
    path: &str,
    r: &VerifyResult,
    texts: &BTreeMap<String, Text>,
    stale: Option<&Moved>,
    enc: Encoding,
    out: &mut Vec<EditorDiagnostic>,
) {
    let prog = &r.program;
    let suffix = if stale.is_some() { " (stale)" } else { "" };
    let none = Moved::default();
    let moved = stale.unwrap_or(&none);
    for (i, v) in r.run.violations.iter().enumerate() {
        let mut d = normalized(&v.diagnostic(prog));
        d.range = moved.range(d.file.as_str(), d.range);
        for e in &mut d.related {
            e.range = moved.range(e.file.as_str(), e.range);
        }
        let vfile = d.file.to_string();
        let data = ViolationRef { violation: i, entry: root.to_string(), version: r.version };
        let ed = EditorDiagnostic::of(&d, texts, enc);
        if vfile == path {
            out.push(EditorDiagnostic {
                code: Some(v.kind.as_str().to_string()),
                message: format!("{}{suffix}", d.message),
                data: Some(data.clone()),
                ..ed
            });
            continue;
        }
        // Elsewhere: the innermost form of the failing path in this file, or the `load`
        // that brought the failing code in.
        let at =
            v.stack.iter().find(|e| file_of(prog, e.loc) == path).map(|e| loc_range(texts, prog, e.loc, enc, moved));
        let at = at.or_else(|| {
            let t = texts.get(path)?;
            let (s, e) = load_bringing(path, &vfile, texts)?;
            Some(t.range(s, e, enc))
        });
        if let Some(range) = at {
            out.push(EditorDiagnostic {
                range,
                severity: Severity::Error,
                code: Some(v.kind.as_str().to_string()),
                message: format!(
                    "violates {} at {}:{}:{}: {}{suffix}",
                    v.kind.as_str(),
                    short(&vfile),
                    v.loc.line,
                    v.loc.col,
                    v.message
                ),
                related: ed.related,
                data: Some(data),
            });
        }
    }
    if path == root {
        if let Some(reason) = &r.run.reason {
            let range =
                texts.get(root).and_then(|t| first_form(t).map(|(s, e)| t.range(s, e, enc))).unwrap_or_default();
            out.push(EditorDiagnostic {
                range,
                severity: Severity::Information,
                code: Some("incomplete".into()),
                message: format!("verification incomplete: {reason}, {} paths explored{suffix}", r.run.paths),
                related: Vec::new(),
                data: None,
            });
        }
        if r.run.vacuous {
            // A "verified" no path reached the end of: the assumptions exclude every world.
            let range =
                texts.get(root).and_then(|t| first_form(t).map(|(s, e)| t.range(s, e, enc))).unwrap_or_default();
            out.push(EditorDiagnostic {
                range,
                severity: Severity::Warning,
                code: Some("vacuous".into()),
                message: format!("verified vacuously: every path was pruned by an assumption{suffix}"),
                related: Vec::new(),
                data: None,
            });
        }
    }
}

/// For each file `root` loads that has compile errors, one Error at the `(load …)` form of
/// `root` that brings it in, naming the file and its first error: editors show only the
/// diagnostics of files they visit, and the author edits the plan, not the model.
pub fn loaded_errors(
    root: &str,
    diags: &[diag::Diagnostic],
    texts: &BTreeMap<String, Text>,
    enc: Encoding,
    out: &mut Vec<EditorDiagnostic>,
) {
    let mut seen = std::collections::BTreeSet::new();
    for d in diags.iter().filter(|d| d.severity == Severity::Error) {
        let d = normalized(d);
        let file = d.file.to_string();
        if file == root || !seen.insert(file.clone()) {
            continue;
        }
        let Some(t) = texts.get(root) else { return };
        let range = match load_bringing(root, &file, texts) {
            Some((s, e)) => t.range(s, e, enc),
            None => first_form(t).map(|(s, e)| t.range(s, e, enc)).unwrap_or_default(),
        };
        let mut ed = EditorDiagnostic::new(
            range,
            Severity::Error,
            format!("{} does not compile: {} at {}:{}", short(&file), d.message, d.line, d.col),
        );
        ed.related = vec![EditorRelated {
            path: file.clone(),
            range: EditorDiagnostic::of(&d, texts, enc).range,
            message: d.message.clone(),
        }];
        out.push(ed);
    }
}

fn first_form(t: &Text) -> Option<(usize, usize)> {
    let p = syntax::parse(&t.to_text());
    let f = p.forms().into_iter().next()?;
    Some((f.range().start().into(), f.range().end().into()))
}

/// The `(load …)` form of `path` through which `target` is loaded (directly or not).
fn load_bringing(path: &str, target: &str, texts: &BTreeMap<String, Text>) -> Option<(usize, usize)> {
    let t = texts.get(path)?.to_text();
    let p = syntax::parse(&t);
    let mut targets = LoadGraph::default();
    for f in p.forms() {
        if !(f.is_list() && compile::head_name(&f).as_deref() == Some("LOAD")) {
            continue;
        }
        let Some(syntax::FormKind::Str(name)) = f.items().get(1).map(|x| x.kind()) else { continue };
        let resolved = compile::resolve_load(path, &name);
        if resolved == target || targets.reaches(&resolved, target, texts) {
            return Some((f.range().start().into(), f.range().end().into()));
        }
    }
    None
}

/// The `load` targets of each file, parsed once: a breadth-first walk with a visited set,
/// so that load cycles (which the compiler reports, but the texts still hold) cost one
/// visit per file rather than one per path through the cycle.
#[derive(Default)]
struct LoadGraph {
    targets: BTreeMap<String, Vec<String>>,
}

impl LoadGraph {
    fn targets_of(&mut self, from: &str, texts: &BTreeMap<String, Text>) -> &[String] {
        self.targets.entry(from.to_string()).or_insert_with(|| match texts.get(from) {
            Some(t) => syntax::load_targets(&syntax::parse(&t.to_text()))
                .iter()
                .map(|n| compile::resolve_load(from, n))
                .collect(),
            None => Vec::new(),
        })
    }

    /// Whether `from` loads `target`, directly or through other files of `texts`.
    fn reaches(&mut self, from: &str, target: &str, texts: &BTreeMap<String, Text>) -> bool {
        let mut seen: std::collections::BTreeSet<String> = std::collections::BTreeSet::new();
        let mut queue = std::collections::VecDeque::from([from.to_string()]);
        seen.insert(from.to_string());
        while let Some(f) = queue.pop_front() {
            for r in self.targets_of(&f, texts).to_vec() {
                if r == target {
                    return true;
                }
                if seen.insert(r.clone()) {
                    queue.push_back(r);
                }
            }
        }
        false
    }
}

/// Warnings where `root` redefines (`defvar`, `defparameter`, `defconstant`) a global that
/// a file it loads defines.
pub fn redefinitions(
    root: &str,
    texts: &[(String, Arc<str>)],
    parsed: &dyn Fn(&str, &Arc<str>) -> Arc<syntax::Parse>,
) -> Vec<diag::Diagnostic> {
    let defs = |p: &str, t: &Arc<str>| -> Vec<(String, diag::TextRange, String)> {
        parsed(p, t)
            .forms()
            .iter()
            .filter(|f| f.is_list())
            .filter_map(|f| {
                let head = compile::head_name(f)?;
                if !matches!(head.as_str(), "DEFVAR" | "DEFPARAMETER" | "DEFCONSTANT") {
                    return None;
                }
                let name = f.items().get(1)?.as_symbol()?.name;
                Some((name, f.range(), head.to_lowercase()))
            })
            .collect()
    };
    let Some((_, rt)) = texts.iter().find(|(p, _)| p == root) else { return Vec::new() };
    let file = diag::SourceFile::new(diag::FileId::new(root), rt.clone());
    let mine = defs(root, rt);
    if mine.is_empty() {
        return Vec::new();
    }
    // Each loaded file read once (not once per definition of the plan).
    let theirs: Vec<(&String, Vec<String>)> = texts
        .iter()
        .filter(|(p, _)| p != root)
        .map(|(p, t)| (p, defs(p, t).into_iter().map(|(n, ..)| n).collect()))
        .collect();
    let mut out = Vec::new();
    for (name, at, head) in mine {
        if let Some((p, _)) = theirs.iter().find(|(_, names)| names.contains(&name)) {
            let what = if head == "defvar" {
                "has no effect (a defvar keeps the value it has)".to_string()
            } else {
                "changes the value the loaded code sees".to_string()
            };
            let message = format!("`{}` is already defined in `{}`: this {head} {what}", name.to_lowercase(), short(p));
            out.push(file.diagnostic(at, Severity::Warning, message));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(files: &[(&str, &str)]) -> BTreeMap<String, Text> {
        files.iter().map(|(p, t)| (p.to_string(), Text::new(t))).collect()
    }

    /// a loads b and c, both load a: one visit per file, not one per path through the cycle
    /// (which, with a depth cap alone, was 2^64 visits).
    /// Related places of a compile diagnostic reach the editor, in its positions.
    #[test]
    fn compile_diagnostics_keep_their_related_places() {
        let t = texts(&[("w/a.lisp", "(f)\n(g)\n"), ("w/b.lisp", "\n  (h)\n")]);
        let d = diag::Diagnostic::at(
            diag::FileId::new("w/./a.lisp"),
            diag::range(4, 7),
            2,
            1,
            Severity::Error,
            "bad".into(),
        )
        .with_related(vec![diag::Related {
            file: diag::FileId::new("w/b.lisp"),
            range: diag::range(3, 6),
            message: "in h".into(),
        }]);
        let e = compile_diag(&d, &t, Encoding::Utf16);
        let pos = |line, character| super::super::Pos { line, character };
        assert_eq!((e.range.start, e.range.end), (pos(1, 0), pos(1, 3)));
        assert_eq!(e.severity, Severity::Error);
        assert_eq!(
            e.related,
            vec![EditorRelated {
                path: "w/b.lisp".into(),
                range: Range { start: pos(1, 2), end: pos(1, 5) },
                message: "in h".into()
            }]
        );
    }

    /// A position only a `# file:line:col` comment names (empty range at 0) lands at its line
    /// and column, not at the file's start; one with a range at the range.
    #[test]
    fn a_position_named_by_a_comment_is_placed_by_line_and_column() {
        let t = texts(&[("w/a.lisp", "(f)\n  ;ü\n  (g)\n")]);
        let pos = |line, character| super::super::Pos { line, character };
        let named =
            diag::Diagnostic::at(diag::FileId::new("w/a.lisp"), diag::range(0, 0), 3, 3, Severity::Error, "x".into());
        assert!(named.position_only());
        let e = EditorDiagnostic::of(&named, &t, Encoding::Utf8);
        assert_eq!((e.range.start, e.range.end), (pos(2, 2), pos(2, 2)));
        // Columns count characters: after "ü" (two UTF-8 bytes) column 4 is byte 5.
        let after =
            diag::Diagnostic::at(diag::FileId::new("w/a.lisp"), diag::range(0, 0), 2, 5, Severity::Error, "y".into());
        assert_eq!(EditorDiagnostic::of(&after, &t, Encoding::Utf8).range.start, pos(1, 5));
        assert_eq!(EditorDiagnostic::of(&after, &t, Encoding::Utf16).range.start, pos(1, 4));
        let ranged =
            diag::Diagnostic::at(diag::FileId::new("w/a.lisp"), diag::range(0, 3), 1, 1, Severity::Error, "z".into());
        assert!(!ranged.position_only());
        assert_eq!(EditorDiagnostic::of(&ranged, &t, Encoding::Utf8).range.end, pos(0, 3));
    }

    #[test]
    fn a_load_cycle_is_walked_once_per_file() {
        let t = texts(&[
            ("w/a.lisp", "(load \"b.lisp\")\n(load \"c.lisp\")\n(load \"d.lisp\")\n"),
            ("w/b.lisp", "(load \"a.lisp\")\n"),
            ("w/c.lisp", "(load \"a.lisp\")\n"),
            ("w/d.lisp", "(f)\n"),
        ]);
        let started = std::time::Instant::now();
        assert_eq!(load_bringing("w/b.lisp", "w/d.lisp", &t), Some((0, 15)));
        assert_eq!(load_bringing("w/c.lisp", "w/z.lisp", &t), None);
        assert_eq!(load_bringing("w/a.lisp", "w/d.lisp", &t), Some((0, 15)));
        assert_eq!(load_bringing("w/d.lisp", "w/a.lisp", &t), None);
        assert!(started.elapsed() < std::time::Duration::from_secs(5), "took {:?}", started.elapsed());
    }
}
