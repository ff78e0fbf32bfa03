//! Recompiling what changed: the contexts the open documents need, each compiled
//! incrementally over the buffers, its generation bumped when an input changed, and its
//! verification scheduled (after the debounce) or its result kept when the IPVL is the same.

use super::{adapter, diagnostics, Analysis, Context, Text, VerifyMode, VerifyResult, MAX_COMPILED_BYTES};
use crate::compile::Compiler;
use crate::ipvl::Program;
use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;
use std::time::{Duration, Instant};

impl Analysis {
    /// Recompiles what changed and schedules verifications. Returns the files whose
    /// diagnostics may have changed. Fast (no verification runs here).
    pub fn update(&mut self, now: Instant) -> Vec<String> {
        let mut touched: Vec<String> = Vec::new();
        if self.check_entries() {
            touched.extend(self.contexts.keys().cloned());
        }
        // Entries first (a non-entry is a context of its own only if no open entry loads
        // it, which needs the entries compiled), so two rounds.
        for _ in 0..2 {
            let want = self.wanted();
            let gone: Vec<String> = self
                .contexts
                .iter()
                .filter(|(r, c)| !want.iter().any(|(w, e)| w == *r && *e == c.entry))
                .map(|(r, _)| r.clone())
                .collect();
            for r in gone {
                if let Some(c) = self.contexts.remove(&r) {
                    if let Some(j) = &c.job {
                        j.cancel.cancel();
                    }
                    touched.extend(c.texts.keys().cloned());
                }
            }
            for (r, entry) in want {
                let c = self.contexts.entry(r.clone()).or_insert_with(|| Context {
                    entry,
                    compiler: Compiler::new(),
                    gen: 0,
                    dirty: true,
                    compiled: None,
                    texts: BTreeMap::new(),
                    fingerprint: None,
                    job: None,
                    cancelling: HashMap::new(),
                    due: None,
                    result: None,
                    lints: Vec::new(),
                    failure: None,
                    forced: false,
                    opened: false,
                });
                if c.dirty {
                    touched.extend(c.texts.keys().cloned());
                    self.recompile(&r, now);
                    if let Some(c) = self.contexts.get(&r) {
                        touched.extend(c.texts.keys().cloned());
                    }
                }
            }
        }
        if self.entries_error.is_some() {
            // Contexts made in this update show it too.
            touched.extend(self.contexts.keys().cloned());
        }
        touched.sort();
        touched.dedup();
        touched
    }

    fn recompile(&mut self, root: &str, now: Instant) {
        let docs = &self.docs;
        let overlay = |p: &str| docs.get(p).map(|d| d.snapshot.clone());
        let settings = self.settings.clone();
        let load_root = self.root.clone().filter(|r| root.starts_with(&format!("{}/", r.trim_end_matches('/'))));
        let Some(c) = self.contexts.get_mut(root) else { return };
        c.dirty = false;
        let too_big = overlay(root).is_some_and(|t| t.len() > MAX_COMPILED_BYTES);
        let compiled = if too_big {
            adapter::Compiled {
                program: None,
                diagnostics: vec![crate::diag::Diagnostic::whole_file(
                    crate::diag::FileId::new(root),
                    crate::diag::Severity::Warning,
                    format!("file larger than {} MiB: not analysed", MAX_COMPILED_BYTES >> 20),
                )],
                texts: vec![(root.to_string(), overlay(root).unwrap_or_else(|| Arc::from("")))],
                compiled_forms: 0,
                reused_forms: 0,
                settable: None,
            }
        } else {
            let buffers = docs.iter().map(|(p, d)| (p.as_str(), &*d.snapshot, &d.parse));
            let settable = c.compiled.as_ref().and_then(|x| x.settable.as_deref());
            adapter::compile_context(&mut c.compiler, root, buffers, &*self.source, load_root, &settings, settable)
        };
        let changed = c.compiled.as_ref().is_none_or(|old| {
            old.texts != compiled.texts
                || old.diagnostics != compiled.diagnostics
                || old.program.is_none() != compiled.program.is_none()
        });
        let fp = compiled.program.as_ref().map(|p| adapter::fingerprint(p, &settings));
        // New settings (in the fingerprint) are a new input too: older results become stale.
        if changed || c.compiled.is_none() || (fp.is_some() && c.fingerprint != fp) {
            c.gen += 1;
        }
        // An open buffer's index of the text compiled is shared (a rope clone is cheap).
        c.texts = compiled
            .texts
            .iter()
            .map(|(p, t)| {
                let idx = docs.get(p).filter(|d| d.snapshot == *t).map_or_else(|| Text::new(t), |d| d.text.clone());
                (p.clone(), idx)
            })
            .collect();
        // An open buffer's parse of the text compiled is shared; other files are read here.
        let parsed = |p: &str, t: &Arc<str>| {
            docs.get(p)
                .filter(|d| d.snapshot == *t)
                .map_or_else(|| Arc::new(crate::syntax::parse(t)), |d| d.parse.clone())
        };
        c.lints = if too_big { Vec::new() } else { diagnostics::redefinitions(root, &compiled.texts, &parsed) };
        c.fingerprint = fp;
        let prog = compiled.program.clone();
        let new_texts = compiled.texts.clone();
        c.compiled = Some(compiled);
        if !c.entry {
            return;
        }
        let gen = c.gen;
        let version = docs.get(root).map(|d| d.version);
        // A running job for other IPVL is obsolete; one for the same IPVL goes on.
        if let Some(j) = &c.job {
            if Some(j.fingerprint) != fp {
                j.cancel.cancel();
                c.cancelling.insert(j.id, now);
                c.job = None;
            } else {
                let j = c.job.as_mut().expect("checked");
                j.gen = gen;
            }
        }
        match (prog, fp) {
            (Some(prog), Some(fp)) => {
                if let Some(r) = c.result.as_mut().filter(|r| r.fingerprint == fp) {
                    // Same IPVL: the result holds, at the new positions.
                    if !Arc::ptr_eq(&r.program, &prog) {
                        remap(r, &prog, &new_texts);
                    }
                    if r.gen != gen {
                        r.reused = true;
                    }
                    r.gen = gen;
                    r.version = version;
                    c.due = None;
                } else if c.job.is_none() && settings.verify == VerifyMode::OnChange {
                    c.due = Some(now + Duration::from_millis(settings.debounce_ms));
                } else if c.job.is_none() && settings.verify == VerifyMode::OnSave && !c.opened {
                    // onSave: a plan just opened is verified once (editor7 F12), else the
                    // author sees no result for a saved file until they save it again.
                    c.due = Some(now);
                }
                c.opened = true;
            }
            _ => c.due = None,
        }
    }
}

/// Moves a result's locations to `prog`'s (same IPVL, other positions).
pub(super) fn remap(r: &mut VerifyResult, prog: &Arc<Program>, texts: &[(String, Arc<str>)]) {
    let f = adapter::loc_map(&r.program, prog);
    let mut run = (*r.run).clone();
    for v in &mut run.violations {
        v.loc = f.loc(v.loc);
        for s in &mut v.stack {
            s.loc = f.loc(s.loc);
        }
    }
    r.run = Arc::new(run);
    if let Some(c) = &r.coverage {
        let mut c = (**c).clone();
        for s in &mut c.spans {
            (s.start, s.end) = f.span(s.file, s.start, s.end);
        }
        r.coverage = Some(Arc::new(c));
    }
    r.program = prog.clone();
    r.texts = texts.into();
}
