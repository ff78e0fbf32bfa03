//! The editor's queries over the analysed state: diagnostics per file, hover, symbols,
//! definitions, folding, semantic tokens, and a violation's counterexample.

use super::{cex, diagnostics, ide, Analysis, CounterexampleView, EditorDiagnostic, FoldRange, HoverPart, Pos, Range};
use super::{SemToken, Severity, Symbol, Text, VerifyResult};
use crate::compile;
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
            if let Some(cfg) = &self.config_error {
                if *root == path {
                    out.push(EditorDiagnostic::new(Range::default(), Severity::Warning, cfg.clone()));
                }
            }
            if let Some((_, m)) = c.failure.as_ref().filter(|(g, _)| *g == c.gen && *root == path) {
                out.push(EditorDiagnostic::new(Range::default(), Severity::Error, m.clone()));
            }
            if let Some(r) = &c.result {
                let stale = r.gen != c.gen;
                diagnostics::violations(root, &path, r, &c.texts, stale, self.encoding, &mut out);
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

    pub fn hover(&self, path: &str, pos: Pos) -> Option<(Range, Vec<HoverPart>)> {
        let path = compile::normalize(Path::new(path));
        let d = self.docs.get(&path)?;
        let off = d.text.offset(pos, self.encoding);
        let ctx = self.context_for(&path).or_else(|| self.contexts.get_key_value(&path));
        ide::hover(&path, &d.snapshot, &d.text, off, self.encoding, ctx.map(|(r, c)| (r.as_str(), c)), &|p| {
            self.text_of(p)
        })
    }

    pub fn symbols(&self, path: &str) -> Vec<Symbol> {
        let path = compile::normalize(Path::new(path));
        let Some(d) = self.docs.get(&path) else { return Vec::new() };
        ide::symbols(&d.snapshot, &d.text, self.encoding)
    }

    /// Where the symbol at `pos` is defined: (path, range), in the files of its contexts.
    pub fn definition(&self, path: &str, pos: Pos) -> Vec<(String, Range)> {
        let path = compile::normalize(Path::new(path));
        let Some(d) = self.docs.get(&path) else { return Vec::new() };
        let off = d.text.offset(pos, self.encoding);
        let Some(name) = ide::symbol_at(&d.snapshot, off) else { return Vec::new() };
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
            let Some(t) = self.text_of(&f) else { continue };
            let idx = Text::new(&t);
            for s in ide::symbols(&t, &idx, self.encoding) {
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
        ide::folding(&d.snapshot, &d.text)
    }

    pub fn semantic_tokens(&self, path: &str) -> Vec<SemToken> {
        let path = compile::normalize(Path::new(path));
        let Some(d) = self.docs.get(&path) else { return Vec::new() };
        ide::semantic_tokens(&d.snapshot, &d.text, self.encoding)
    }

    /// The violation `index` of the entry `entry`, with its program.
    fn violation(&self, entry: &str, index: usize) -> Option<(&VerifyResult, &crate::engine::Violation)> {
        let c = self.contexts.get(&compile::normalize(Path::new(entry)))?;
        let r = c.result.as_ref()?;
        Some((r, r.run.violations.get(index)?))
    }

    /// `seecer.showCounterexample`.
    pub fn show_counterexample(&self, entry: &str, index: usize) -> Option<CounterexampleView> {
        let entry = compile::normalize(Path::new(entry));
        let (r, v) = self.violation(&entry, index)?;
        let c = self.contexts.get(&entry)?;
        Some(cex::show(&r.program, v, &c.texts, self.encoding))
    }

    /// `seecer.copyCounterexampleAsTest`: the text of a test pinning the counterexample.
    pub fn counterexample_as_test(&self, entry: &str, index: usize) -> Option<String> {
        let entry = compile::normalize(Path::new(entry));
        let (r, v) = self.violation(&entry, index)?;
        let texts = self.contexts.get(&entry)?.compiled.as_ref()?.texts.clone();
        Some(cex::as_test(&entry, &r.program, v, &texts, &self.settings))
    }

    /// The entry a violation diagnostic's `data` names, falling back to `path`'s context.
    pub fn entry_for(&self, path: &str) -> Option<String> {
        self.context_for(path).map(|(r, _)| r.clone())
    }
}
