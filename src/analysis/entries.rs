//! Which open files are entries (verified as plans), and which contexts the open documents
//! need.

use super::{Analysis, Doc};
use crate::compile;
use std::path::Path;

/// Heads of top-level forms that only define: a file of nothing else runs no plan.
const DEFINING: &[&str] = &[
    "DEFUN",
    "DEFMACRO",
    "DEFVAR",
    "DEFPARAMETER",
    "DEFCONSTANT",
    "DEF-CRAM-FUNCTION",
    "DEF-TOP-LEVEL-CRAM-FUNCTION",
    "DEF-PLAN",
    "LOAD",
    "IN-PACKAGE",
    "DEFPACKAGE",
    "DECLAIM",
    "PROCLAIM",
    "DEFSTRUCT",
    "DEFTYPE",
];

/// A text's [`is_entry_parse`] (the text read here).
#[cfg(test)]
fn is_entry_text(text: &str) -> bool {
    text.len() <= super::MAX_COMPILED_BYTES && is_entry_parse(&crate::syntax::parse(text))
}

/// Does a top-level form of the parsed text run code (`top-level`, a call, `assert`, a
/// `let`, …)? Such a file is an entry unless another open entry loads it (a model run by its
/// plans).
pub(super) fn is_entry_parse(p: &crate::syntax::Parse) -> bool {
    p.forms().iter().any(|f| f.is_list() && compile::head_name(f).is_some_and(|h| !DEFINING.contains(&h.as_str())))
}

impl Analysis {
    /// The path an `entries` item names (relative to the workspace root).
    fn entry_path(&self, e: &str) -> String {
        let e = match &self.root {
            Some(r) if !e.starts_with('/') => format!("{r}/{e}"),
            _ => e.to_string(),
        };
        compile::normalize(Path::new(&e))
    }

    fn is_entry(&self, path: &str, d: &Doc) -> bool {
        match &self.settings.entries {
            Some(list) => list.iter().any(|e| self.entry_path(e) == path),
            None => d.entry,
        }
    }

    /// `seecer.toml`'s `entries` naming a file that is neither open nor on disk (a renamed
    /// plan): said at 1:1 of every plan, as other `seecer.toml` mistakes are (editor7 F12),
    /// instead of verification silently off. Checked again after a file or setting changed.
    pub(super) fn check_entries(&mut self) -> bool {
        if self.entries_checked {
            return false;
        }
        self.entries_checked = true;
        let missing: Vec<String> = self
            .file_config
            .entries
            .iter()
            .flatten()
            .filter(|e| {
                let p = self.entry_path(e);
                !self.docs.contains_key(&p)
                    && matches!(self.source.read(&p, None), Err(crate::loader::ReadError::NotFound))
            })
            .map(|e| format!("`{e}`"))
            .collect();
        let err = (!missing.is_empty()).then(|| format!("seecer.toml: entries: no such file {}", missing.join(", ")));
        let changed = err != self.entries_error;
        self.entries_error = err;
        changed
    }

    /// Which contexts the open documents need: (root, entry).
    pub(super) fn wanted(&self) -> Vec<(String, bool)> {
        let mut want: Vec<(String, bool)> = Vec::new();
        let mut paths: Vec<&String> = self.docs.keys().collect();
        paths.sort();
        let cands: Vec<&String> = paths.iter().copied().filter(|p| self.is_entry(p, &self.docs[*p])).collect();
        for p in &cands {
            // A file another open entry loads is part of that entry (the model of a plan),
            // unless `seecer.toml` names the entries.
            let loaded = self.settings.entries.is_none()
                && cands
                    .iter()
                    .any(|q| q != p && self.contexts.get(*q).is_some_and(|c| c.entry && c.texts.contains_key(*p)));
            if !loaded {
                want.push(((*p).clone(), true));
            }
        }
        for p in &paths {
            if want.iter().any(|(r, _)| r == *p) {
                continue;
            }
            let loaded = want.iter().any(|(r, e)| *e && self.contexts.get(r).is_some_and(|c| c.texts.contains_key(*p)));
            if !loaded {
                want.push(((*p).clone(), false));
            }
        }
        want
    }
}

#[cfg(test)]
#[test]
fn entries_are_files_that_run_something() {
    assert!(is_entry_text("(defun f () 1)\n(cpl:top-level (f))"));
    assert!(is_entry_text("(f)"));
    assert!(is_entry_text("(assert t)"));
    assert!(is_entry_text("(let ((x (sym-int 'x 0 1))) (assert (< x 2)))"));
    assert!(!is_entry_text("(defun f () (assert t))\n(defvar *x* (sym-int 'x 0 1))\n(load \"a.lisp\")"));
    // The model runs code at load (its world's assumptions): an entry when alone.
    assert!(is_entry_text(&std::fs::read_to_string("examples/wumpus/wumpus-world.lisp").unwrap()));
    assert!(!is_entry_text(&std::fs::read_to_string("examples/wumpus/agent.lisp").unwrap()));
    assert!(is_entry_text(&std::fs::read_to_string("examples/wumpus/slalom.lisp").unwrap()));
    // Every plan of the SBCL differential suite runs something.
    for e in std::fs::read_dir("tests/cpl").unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "lisp") && !p.ends_with("_helper.lisp") {
            assert!(is_entry_text(&std::fs::read_to_string(&p).unwrap()), "{}", p.display());
        }
    }
}
