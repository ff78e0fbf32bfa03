//! Editor features over the syntax tree: document symbols, the symbol at a position,
//! folding ranges, semantic tokens for the annotations, and hover.

use super::text::{Encoding, Range, Text};
use super::Context;
use crate::compile;
use crate::syntax::{self, Atom, Form, FormKind, SyntaxKind, SyntaxNode, TextSize};
use std::path::Path;
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SymbolKind {
    Function,
    Macro,
    Variable,
    Constant,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Symbol {
    /// As written (`step-forward`).
    pub name: String,
    /// As the reader folds it (`STEP-FORWARD`), for matching.
    pub lisp_name: String,
    pub kind: SymbolKind,
    /// The definition's head (`defun`, `defparameter`, …).
    pub head: String,
    pub range: Range,
    pub selection: Range,
    /// `(step-forward)`, `(face direction)`, or the initial value form of a variable.
    pub detail: String,
    pub doc: Option<String>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FoldRange {
    pub start_line: u32,
    pub end_line: u32,
}

/// A semantic token: line, start and length in the position encoding, index in
/// [`TOKEN_TYPES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SemToken {
    pub line: u32,
    pub start: u32,
    pub length: u32,
    pub token_type: u32,
}

/// The semantic token legend: `assert`/`assume` are keywords, `sym-*` functions.
pub const TOKEN_TYPES: &[&str] = &["keyword", "function"];

const DEFINERS: &[(&str, SymbolKind)] = &[
    ("DEFUN", SymbolKind::Function),
    ("DEF-CRAM-FUNCTION", SymbolKind::Function),
    ("DEF-TOP-LEVEL-CRAM-FUNCTION", SymbolKind::Function),
    ("DEF-PLAN", SymbolKind::Function),
    ("DEFMACRO", SymbolKind::Macro),
    ("DEFVAR", SymbolKind::Variable),
    ("DEFPARAMETER", SymbolKind::Variable),
    ("DEFCONSTANT", SymbolKind::Constant),
];

fn range_of(f: &Form, t: &Text, enc: Encoding) -> Range {
    t.range(f.range().start().into(), f.range().end().into(), enc)
}

/// The definitions of a parsed file (`t` its text).
pub fn symbols(p: &syntax::Parse, t: &Text, enc: Encoding) -> Vec<Symbol> {
    definitions(p, t, enc, None)
}

/// The definitions of a parsed file, or (`only`) those of one reader-folded name: a hover
/// looks one name up in a large file without describing every definition in it.
pub fn definitions(p: &syntax::Parse, t: &Text, enc: Encoding, only: Option<&str>) -> Vec<Symbol> {
    let mut out = Vec::new();
    for f in p.forms() {
        if !f.is_list() {
            continue;
        }
        let Some(head) = compile::head_name(&f) else { continue };
        let Some(&(_, kind)) = DEFINERS.iter().find(|(h, _)| *h == head) else { continue };
        let items = f.items();
        let Some(name_form) = items.get(1) else { continue };
        let Some(sym) = name_form.as_symbol() else { continue };
        if only.is_some_and(|n| n != sym.name) {
            continue;
        }
        let written = name_form.text();
        let doc_at = 3;
        let doc = match items.get(doc_at).map(|d| d.kind()) {
            Some(FormKind::Str(s))
                if !matches!(kind, SymbolKind::Function | SymbolKind::Macro) || items.len() > doc_at + 1 =>
            {
                Some(s)
            }
            _ => None,
        };
        let detail = match kind {
            SymbolKind::Function | SymbolKind::Macro => {
                let params = items.get(2).map(|p| p.text()).unwrap_or_else(|| "()".into());
                let inner = params.trim().trim_start_matches('(').trim_end_matches(')').trim().to_string();
                if inner.is_empty() {
                    format!("({written})")
                } else {
                    format!("({written} {inner})")
                }
            }
            _ => items.get(2).map(|v| v.text()).unwrap_or_default(),
        };
        out.push(Symbol {
            name: written,
            lisp_name: sym.name,
            kind,
            head: head.to_lowercase(),
            range: range_of(&f, t, enc),
            selection: range_of(name_form, t, enc),
            detail,
            doc,
        });
    }
    out
}

/// The symbol (reader-folded name) at byte `off`.
pub fn symbol_at(p: &syntax::Parse, off: usize) -> Option<String> {
    let root = p.root();
    let tok = atom_at(&root, off)?;
    match syntax::classify(tok.text())? {
        Atom::Symbol(s) if !s.keyword => Some(s.name),
        _ => None,
    }
}

fn atom_at(root: &SyntaxNode, off: usize) -> Option<syntax::SyntaxToken> {
    let off = TextSize::from(u32::try_from(off.min(u32::MAX as usize)).ok()?);
    if off > root.text_range().end() {
        return None;
    }
    let toks = root.token_at_offset(off);
    let mut best = None;
    for t in toks {
        if t.kind() == SyntaxKind::ATOM {
            best = Some(t);
        }
    }
    best
}

pub fn folding(p: &syntax::Parse, t: &Text) -> Vec<FoldRange> {
    let root = p.root();
    let mut out = Vec::new();
    for n in root.descendants().take(1_000_000) {
        if !matches!(n.kind(), SyntaxKind::LIST | SyntaxKind::VECTOR) {
            continue;
        }
        let r = n.text_range();
        let a = t.pos(r.start().into(), Encoding::Utf8).line;
        let b = t.pos(r.end().into(), Encoding::Utf8).line;
        if b > a {
            out.push(FoldRange { start_line: a, end_line: b });
        }
    }
    // Nested lists spanning the same lines (an unclosed `(defun f (` ends both at the end of
    // the file) are one fold to the editor.
    let mut seen = std::collections::HashSet::new();
    out.retain(|f| seen.insert((f.start_line, f.end_line)));
    out
}

pub fn semantic_tokens(p: &syntax::Parse, t: &Text, enc: Encoding) -> Vec<SemToken> {
    let root = p.root();
    let mut out = Vec::new();
    for n in root.descendants().take(1_000_000) {
        if n.kind() != SyntaxKind::LIST {
            continue;
        }
        let Some(head) = n.children_with_tokens().find(|c| !c.kind().is_trivia() && c.kind() != SyntaxKind::L_PAREN)
        else {
            continue;
        };
        let Some(tok) = head.into_token().filter(|t| t.kind() == SyntaxKind::ATOM) else { continue };
        let Some(Atom::Symbol(s)) = syntax::classify(tok.text()) else { continue };
        let ty = match s.name.as_str() {
            "ASSERT" | "ASSUME" => 0,
            n if n.starts_with("SYM-") => 1,
            _ => continue,
        };
        let r = tok.text_range();
        let a = t.pos(r.start().into(), enc);
        let b = t.pos(r.end().into(), enc);
        if a.line == b.line {
            out.push(SemToken { line: a.line, start: a.character, length: b.character - a.character, token_type: ty });
        }
    }
    out.sort_by_key(|s| (s.line, s.start));
    out
}

/// One part of a hover: code (shown as Lisp) or prose.
#[derive(Clone, Debug, PartialEq)]
pub enum HoverPart {
    Code(String),
    Text(String),
}

/// Reads a file of a context: its parse and indexed text.
pub type ParsedFile<'a> = dyn Fn(&str) -> Option<(Arc<syntax::Parse>, Text)> + 'a;

/// Hover at byte `off` of `path` (read as `parse`, its text `t`): the definition of the
/// symbol there, and the violations whose form (or failing path) covers it. `parsed` reads
/// another file of the context (an open buffer's parse is shared, not read again).
pub fn hover(
    path: &str,
    parse: &syntax::Parse,
    t: &Text,
    off: usize,
    enc: Encoding,
    ctx: Option<(&str, &Context)>,
    parsed: &ParsedFile,
) -> Option<(Range, Vec<HoverPart>)> {
    let mut parts = Vec::new();
    let mut range = None;
    let root = parse.root();
    if let Some(tok) = atom_at(&root, off) {
        if let Some(Atom::Symbol(s)) = syntax::classify(tok.text()) {
            let mut files = vec![path.to_string()];
            if let Some((_, c)) = ctx {
                files.extend(c.texts.keys().filter(|f| *f != path).cloned());
            }
            for f in files {
                let Some((fp, idx)) = parsed(&f) else { continue };
                if let Some(d) =
                    definitions(&fp, &idx, enc, Some(&s.name)).into_iter().find(|d| d.lisp_name == s.name && !s.keyword)
                {
                    parts.push(HoverPart::Code(format!(
                        "({} {}{})",
                        d.head,
                        d.name,
                        match d.kind {
                            SymbolKind::Function | SymbolKind::Macro => {
                                let sig = d.detail.trim_start_matches('(').trim_end_matches(')');
                                let rest = sig.strip_prefix(d.name.as_str()).unwrap_or("").trim();
                                format!(" ({rest})")
                            }
                            _ => format!(" {}", d.detail),
                        }
                    )));
                    if let Some(doc) = &d.doc {
                        parts.push(HoverPart::Text(doc.clone()));
                    }
                    if f != path {
                        parts.push(HoverPart::Text(format!(
                            "defined in {}",
                            Path::new(&f).file_name().map(|x| x.to_string_lossy().to_string()).unwrap_or(f.clone())
                        )));
                    }
                    let r = tok.text_range();
                    range = Some(t.range(r.start().into(), r.end().into(), enc));
                    break;
                }
            }
        }
    }
    if let Some((_, c)) = ctx {
        if let Some(r) = &c.result {
            let prog = &r.program;
            let stale = if r.gen != c.gen { " (stale)" } else { "" };
            // The innermost violated form (or failing-path call) covering `off`.
            let mut best: Option<(u32, usize, bool)> = None;
            for (i, v) in r.run.violations.iter().enumerate() {
                let locs = std::iter::once((v.loc, true)).chain(v.stack.iter().map(|e| (e.loc, false)));
                for (loc, own) in locs {
                    if compile::normalize(Path::new(prog.file(loc))) == path
                        && (loc.start as usize) <= off
                        && off <= loc.end as usize
                        && best.is_none_or(|(w, _, _)| loc.end - loc.start < w)
                    {
                        best = Some((loc.end - loc.start, i, own));
                    }
                }
            }
            if let Some((_, i, own)) = best {
                let v = &r.run.violations[i];
                let what = if own {
                    format!("**{}**: {}{stale}", v.kind.as_str(), v.message)
                } else {
                    format!(
                        "on the failing path of **{}** at {}:{}:{}: {}{stale}",
                        v.kind.as_str(),
                        Path::new(prog.file(v.loc))
                            .file_name()
                            .map(|x| x.to_string_lossy().to_string())
                            .unwrap_or_default(),
                        v.loc.line,
                        v.loc.col,
                        v.message
                    )
                };
                parts.push(HoverPart::Text(what));
                parts.push(HoverPart::Text("counterexample:".into()));
                parts.push(HoverPart::Code(crate::report::cex_text(v).replace(", ", "\n")));
                parts.push(HoverPart::Text("on the path where:".into()));
                parts.push(HoverPart::Code(v.condition.to_lisp(FAILING_CONDITION_CHARS)));
                if range.is_none() {
                    let loc = if own {
                        v.loc
                    } else {
                        v.stack
                            .iter()
                            .find(|e| compile::normalize(Path::new(prog.file(e.loc))) == path)
                            .map(|e| e.loc)
                            .unwrap_or(v.loc)
                    };
                    range = Some(t.range(loc.start as usize, loc.end as usize, enc));
                }
            }
        }
    }
    if let Some((_, c)) = ctx {
        if let Some((r, cov)) = c.result.as_ref().and_then(|r| Some((r, r.coverage.as_ref()?))) {
            let file = r.program.files.iter().position(|f| compile::normalize(Path::new(f)) == path);
            if let Some(file) = file {
                let off32 = u32::try_from(off).unwrap_or(u32::MAX);
                // Only over code (not comments, blanks or names in a definition's header).
                if let Some(span) = cov.at(file as u32, off32) {
                    parts.extend(coverage_parts(Some(&super::coverage::render(&span.tally))));
                }
            }
        }
    }
    if parts.is_empty() {
        return None;
    }
    Some((range.unwrap_or_else(|| t.range(off, off, enc)), parts))
}

/// Characters of the failing path's condition in a hover.
const FAILING_CONDITION_CHARS: usize = 800;

/// The hover lines for a span's coverage: on how many forked paths it is reached, and the
/// disjunction of their conditions, cut to [`super::coverage::SHOWN_CONDITIONS`] disjuncts.
/// The count is of the recording's paths: each fork adds one, also a path an `assume` later
/// pruned or a merge joined, so it may exceed the run's path count (which counts neither
/// pruned paths nor, with merging, the forks merged away twice): editor7 F12 saw 2 138 on a
/// run of 53 paths, and the hover says what it counts.
pub fn coverage_parts(s: Option<&super::coverage::SpanCoverage>) -> Vec<HoverPart> {
    let Some(s) = s else { return vec![HoverPart::Text("not reached on any forked path".into())] };
    let mut out = vec![HoverPart::Text(format!(
        "reached on {} forked path{} (each fork of the run counts one, pruned and merged ones too), under:",
        s.paths,
        if s.paths == 1 { "" } else { "s" }
    ))];
    let cond = match s.conditions.as_slice() {
        [] => "t".to_string(),
        [one] if s.more == 0 => one.clone(),
        many => format!("(or {})", many.iter().map(|c| format!("\n    {c}")).collect::<String>()),
    };
    out.push(HoverPart::Code(cond));
    if s.more > 0 {
        out.push(HoverPart::Text(format!("… and {} more path{}", s.more, if s.more == 1 { "" } else { "s" })));
    }
    if let Some(c) = &s.common {
        out.push(HoverPart::Text("and, on every path shown:".into()));
        out.push(HoverPart::Code(c.clone()));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::coverage::{Coverage, CoveredSpan, SpanCoverage};

    #[test]
    fn nested_lists_on_the_same_lines_fold_once() {
        let src = "(defun ok ()\n  1)\n(defun broken (\n  x\n";
        let f = super::folding(&syntax::parse(src), &super::Text::new(src));
        let pairs: Vec<(u32, u32)> = f.iter().map(|r| (r.start_line, r.end_line)).collect();
        assert_eq!(pairs, vec![(0, 1), (2, 4)]);
    }

    #[test]
    fn coverage_is_shown_innermost_and_cut() {
        let covered = |start, end, paths| {
            let mut s = CoveredSpan { file: 0, start, end, ..CoveredSpan::default() };
            s.tally.paths = paths;
            s
        };
        let cov = Coverage { spans: vec![covered(0, 100, 45), covered(10, 20, 1)] };
        assert_eq!(cov.at(0, 15).unwrap().tally.paths, 1);
        assert_eq!(cov.at(0, 50).unwrap().tally.paths, 45);
        assert!(cov.at(1, 15).is_none());
        let span = |paths, n: usize, more| SpanCoverage {
            paths,
            conditions: (0..n).map(|i| format!("(= wumpus-x {i})")).collect(),
            common: None,
            more,
        };
        let p = coverage_parts(Some(&span(1, 1, 0)));
        assert_eq!(
            p,
            vec![
                HoverPart::Text(
                    "reached on 1 forked path (each fork of the run counts one, pruned and merged ones too), under:"
                        .into()
                ),
                HoverPart::Code("(= wumpus-x 0)".into())
            ]
        );
        let p = coverage_parts(Some(&span(45, 4, 40)));
        assert_eq!(p.len(), 3);
        assert!(
            matches!(&p[1], HoverPart::Code(c) if c.starts_with("(or \n    (= wumpus-x 0)") && c.ends_with("(= wumpus-x 3))"))
        );
        assert_eq!(p[2], HoverPart::Text("… and 40 more paths".into()));
        assert_eq!(coverage_parts(None), vec![HoverPart::Text("not reached on any forked path".into())]);
    }
}
