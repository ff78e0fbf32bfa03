//! The editor's queries over the analysed state: diagnostics per file, hover, symbols,
//! definitions, folding, semantic tokens, and a violation's counterexample.

use super::{cex, diagnostics, ide, Analysis, CounterexampleView, EditorDiagnostic, FoldRange, HoverPart, Pos, Range};
use super::{SemToken, Severity, Symbol, Text, VerifyResult};
use crate::compile;
use crate::syntax;
use std::path::Path;
use std::sync::Arc;

impl Analysis {
    /// The files a context read, for publishing diagnostics.
    pub fn involved_files(&self) -> Vec<String> {
        let mut v: Vec<String> = self.contexts.values().flat_map(|c| c.texts.keys().cloned()).collect();
        v.sort();
        v.dedup();
        v
    }

    /// Every diagnostic for `path`, from every context that reads it.
    pub fn diagnostics(&self, path: &str) -> Vec<EditorDiagnostic> {
        let path = compile::normalize(Path::new(path));
        let mut out: Vec<EditorDiagnostic> = Vec::new();
        for (root, c) in &self.contexts {
            if !c.texts.contains_key(&path) {
                continue;
            }
            let Some(compiled) = &c.compiled else { continue };
            for d in
                compiled.diagnostics.iter().chain(&c.lints).filter(|d| compile::normalize(Path::new(&d.file)) == path)
            {
                out.push(diagnostics::compile_diag(d, &c.texts, self.encoding));
            }
            if *root == path {
                diagnostics::loaded_errors(root, &compiled.diagnostics, &c.texts, self.encoding, &mut out);
            }
            for cfg in self.config_error.iter().chain(&self.entries_error) {
                if *root == path {
                    out.push(EditorDiagnostic::new(Range::default(), Severity::Warning, cfg.clone()));
                }
            }
            if let Some((_, m)) = c.failure.as_ref().filter(|(g, _)| *g == c.gen && *root == path) {
                out.push(EditorDiagnostic::new(Range::default(), Severity::Error, m.clone()));
            }
            if let Some(r) = &c.result {
                let moved = (r.gen != c.gen).then(|| diagnostics::Moved::new(&r.texts, &compiled.texts));
                diagnostics::violations(root, &path, r, &c.texts, moved.as_ref(), self.encoding, &mut out);
            }
        }
        let mut seen = std::collections::HashSet::new();
        out.retain(|d| seen.insert((d.range.start, d.range.end, d.message.clone())));
        out
    }

    /// The text of `path` as analysed (buffer, or as a context read it).
    fn text_of(&self, path: &str) -> Option<Arc<str>> {
        if let Some(d) = self.docs.get(path) {
            return Some(d.snapshot.clone());
        }
        self.contexts
            .values()
            .find_map(|c| c.compiled.as_ref()?.texts.iter().find(|(p, _)| p == path).map(|(_, t)| t.clone()))
    }

    /// `path` read, with its text indexed: an open buffer's parse of its version, else a
    /// parse of the text a context read.
    fn parsed(&self, path: &str) -> Option<(Arc<syntax::Parse>, Text)> {
        if let Some(d) = self.docs.get(path) {
            return Some((d.parse.clone(), d.text.clone()));
        }
        let t = self.text_of(path)?;
        Some((Arc::new(syntax::parse(&t)), Text::new(&t)))
    }

    pub fn hover(&self, path: &str, pos: Pos) -> Option<(Range, Vec<HoverPart>)> {
        let path = compile::normalize(Path::new(path));
        let d = self.docs.get(&path)?;
        let off = d.text.offset(pos, self.encoding);
        let ctx = self.context_for(&path).or_else(|| self.contexts.get_key_value(&path));
        ide::hover(&path, &d.parse, &d.text, off, self.encoding, ctx.map(|(r, c)| (r.as_str(), c)), &|p| self.parsed(p))
    }

    pub fn symbols(&self, path: &str) -> Vec<Symbol> {
        let path = compile::normalize(Path::new(path));
        let Some(d) = self.docs.get(&path) else { return Vec::new() };
        ide::symbols(&d.parse, &d.text, self.encoding)
    }

    /// Where the symbol at `pos` is defined: (path, range), in the files of its contexts.
    pub fn definition(&self, path: &str, pos: Pos) -> Vec<(String, Range)> {
        let path = compile::normalize(Path::new(path));
        let Some(d) = self.docs.get(&path) else { return Vec::new() };
        let off = d.text.offset(pos, self.encoding);
        let Some(name) = ide::symbol_at(&d.parse, off) else { return Vec::new() };
        let mut files: Vec<String> = vec![path.clone()];
        for c in self.contexts.values() {
            if c.texts.contains_key(&path) {
                files.extend(c.texts.keys().cloned());
            }
        }
        files.sort();
        files.dedup();
        let mut out = Vec::new();
        for f in files {
            let Some((p, idx)) = self.parsed(&f) else { continue };
            for s in ide::symbols(&p, &idx, self.encoding) {
                if s.lisp_name == name {
                    out.push((f.clone(), s.selection));
                }
            }
        }
        out
    }

    pub fn folding(&self, path: &str) -> Vec<FoldRange> {
        let path = compile::normalize(Path::new(path));
        let Some(d) = self.docs.get(&path) else { return Vec::new() };
        ide::folding(&d.parse, &d.text)
    }

    pub fn semantic_tokens(&self, path: &str) -> Vec<SemToken> {
        let path = compile::normalize(Path::new(path));
        let Some(d) = self.docs.get(&path) else { return Vec::new() };
        ide::semantic_tokens(&d.parse, &d.text, self.encoding)
    }

    /// The violation `index` of the entry `entry`, with its program; `version`, if given, is
    /// the entry version the caller's index is of (a diagnostic's `data`): the index is only
    /// meaningful in the result of that version.
    fn violation(
        &self,
        entry: &str,
        index: usize,
        version: Option<Option<i32>>,
    ) -> Result<(&VerifyResult, &crate::engine::Violation), CexError> {
        let r = self.contexts.get(entry).and_then(|c| c.result.as_ref()).ok_or(CexError::NoSuchViolation)?;
        if let Some(asked) = version.filter(|v| *v != r.version) {
            return Err(CexError::Stale { asked, now: r.version });
        }
        Ok((r, r.run.violations.get(index).ok_or(CexError::NoSuchViolation)?))
    }

    /// `seecer.showCounterexample`.
    pub fn show_counterexample(
        &self,
        entry: &str,
        index: usize,
        version: Option<Option<i32>>,
    ) -> Result<CounterexampleView, CexError> {
        let entry = compile::normalize(Path::new(entry));
        let (r, v) = self.violation(&entry, index, version)?;
        let c = self.contexts.get(&entry).ok_or(CexError::NoSuchViolation)?;
        Ok(cex::show(&r.program, v, &c.texts, self.encoding))
    }

    /// `seecer.copyCounterexampleAsTest`: the text of a test pinning the counterexample.
    pub fn counterexample_as_test(
        &self,
        entry: &str,
        index: usize,
        version: Option<Option<i32>>,
    ) -> Result<String, CexError> {
        let entry = compile::normalize(Path::new(entry));
        let (r, v) = self.violation(&entry, index, version)?;
        let c = self.contexts.get(&entry).and_then(|c| c.compiled.as_ref()).ok_or(CexError::NoSuchViolation)?;
        Ok(cex::as_test(&entry, &r.program, v, &c.texts, &self.settings))
    }

    /// The entry a violation diagnostic's `data` names, falling back to `path`'s context.
    pub fn entry_for(&self, path: &str) -> Option<String> {
        self.context_for(path).map(|(r, _)| r.clone())
    }
}

/// Why a counterexample command has no answer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CexError {
    NoSuchViolation,
    /// The index is of the result of version `asked`; the entry's result is now of `now`.
    Stale {
        asked: Option<i32>,
        now: Option<i32>,
    },
}

impl std::fmt::Display for CexError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = |v: &Option<i32>| v.map_or("unversioned".to_string(), |v| format!("version {v}"));
        match self {
            CexError::NoSuchViolation => f.write_str("no such violation (the result may have changed)"),
            CexError::Stale { asked, now } => write!(
                f,
                "the violation is of {} of the entry, but its result is now of {}: ask again from a current diagnostic",
                v(asked),
                v(now)
            ),
        }
    }
}
