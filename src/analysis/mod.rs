//! The language server's analysis core: pure, no I/O and no async runtime (rust-analyzer's
//! split). It holds the open documents (over the files on disk, read through an injected
//! [`FileSource`]), keeps one incremental [`Compiler`](crate::compile::Compiler) per context,
//! starts and cancels verifications on worker threads, keeps their results keyed by the
//! context's generation (a counter bumped whenever any of its input texts changes), and
//! answers queries. The LSP layer (`crate::lsp`) only converts and transports.
//!
//! A *context* is a file compiled as a program: every open entry (a file that runs a plan at
//! top level) and every open file no open entry loads (compiled alone, for its diagnostics,
//! never verified). An edit of any file of a context recompiles it; an entry whose compiled
//! IPVL did not change keeps its verification result (`reused`).

pub mod adapter;
mod cex;
pub mod config;
mod coverage;
mod diagnostics;
mod ide;
#[cfg(test)]
mod tests;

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
pub mod text;

pub use adapter::FileSource;
pub use config::{Settings, VerifyMode};
pub use diagnostics::{Diagnostic, Related, Severity};
pub use ide::{FoldRange, HoverPart, SemToken, Symbol, SymbolKind, TOKEN_TYPES};
pub use text::{Edit, Encoding, Pos, Range, Text};

use crate::cancel::CancelToken;
use crate::compile::{self, Compiler};
use crate::engine::RunResult;
use crate::ipvl::Program;
use serde_json::{json, Value};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// A verification thread's stack: the engine's term walks are iterative, so what the CLI's
/// worker has (`WORKER_STACK` in main.rs).
const VERIFY_STACK: usize = 16 << 20;

/// Files larger than this are kept as buffers but not compiled.
pub const MAX_COMPILED_BYTES: usize = 4 << 20;

/// What a verification worker reports back; the owner of the [`Analysis`] passes it to
/// [`Analysis::on_event`] on its own thread.
pub enum Event {
    Progress {
        entry: String,
        job: u64,
        paths: u64,
    },
    Finished {
        entry: String,
        job: u64,
        result: Box<RunResult>,
        coverage: Option<adapter::Coverage>,
    },
    /// The worker panicked (a bug): the entry shows an error instead of waiting forever.
    Failed {
        entry: String,
        job: u64,
        message: String,
    },
}

pub type Notify = Arc<dyn Fn(Event) + Send + Sync>;

/// What the owner should tell the client after [`Analysis::on_event`].
#[derive(Debug, Default)]
pub struct Outcome {
    /// Files whose diagnostics may have changed.
    pub files: Vec<String>,
    /// Entries whose status changed (for status notifications and progress).
    pub status: Vec<String>,
    /// A cancelled run stopped: (entry, milliseconds from the cancel to the stop).
    pub cancelled: Option<(String, f64)>,
}

struct Doc {
    text: Text,
    version: i32,
    snapshot: Arc<str>,
    entry: bool,
}

struct Job {
    id: u64,
    gen: u64,
    cancel: CancelToken,
    fingerprint: u64,
    program: Arc<Program>,
    started: Instant,
    cancelled_at: Option<Instant>,
    paths: u64,
}

/// A finished verification.
pub struct VerifyResult {
    pub gen: u64,
    pub version: Option<i32>,
    pub program: Arc<Program>,
    pub run: Arc<RunResult>,
    pub reused: bool,
    pub fingerprint: u64,
    /// Per span, the paths reaching it (`None` without the engine's observer).
    pub coverage: Option<Arc<adapter::Coverage>>,
}

struct Context {
    entry: bool,
    compiler: Compiler,
    gen: u64,
    dirty: bool,
    compiled: Option<adapter::Compiled>,
    /// Per file of the last compile, its text indexed for positions.
    texts: BTreeMap<String, Text>,
    fingerprint: Option<u64>,
    job: Option<Job>,
    /// Jobs cancelled and not yet stopped, by id: when the cancel was asked.
    cancelling: HashMap<u64, Instant>,
    due: Option<Instant>,
    result: Option<VerifyResult>,
    /// Diagnostics of the plan found by analysis (e.g. redefined globals).
    lints: Vec<(String, u32, u32, String)>,
    /// A verification of this generation that crashed, with its message.
    failure: Option<(u64, String)>,
}

pub struct Analysis {
    docs: HashMap<String, Doc>,
    contexts: BTreeMap<String, Context>,
    source: Arc<dyn FileSource>,
    notify: Notify,
    client: Settings,
    file_config: config::FileConfig,
    config_error: Option<String>,
    settings: Settings,
    root: Option<String>,
    pub encoding: Encoding,
    next_job: u64,
}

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

/// Does a top-level form of `text` run code (`top-level`, a call, `assert`, a `let`, …)?
/// Such a file is an entry unless another open entry loads it (a model run by its plans).
fn is_entry_text(text: &str) -> bool {
    if text.len() > MAX_COMPILED_BYTES {
        return false;
    }
    let p = crate::syntax::parse(text);
    p.forms().iter().any(|f| f.is_list() && compile::head_name(f).is_some_and(|h| !DEFINING.contains(&h.as_str())))
}

impl Analysis {
    pub fn new(source: Arc<dyn FileSource>, notify: Notify) -> Analysis {
        Analysis {
            docs: HashMap::new(),
            contexts: BTreeMap::new(),
            source,
            notify,
            client: Settings::default(),
            file_config: config::FileConfig::default(),
            config_error: None,
            settings: Settings::default(),
            root: None,
            encoding: Encoding::Utf16,
            next_job: 1,
        }
    }

    /// The workspace root: `seecer.toml` is read there and `load` may not leave it.
    pub fn set_root(&mut self, root: Option<String>) {
        self.root = root.map(|r| compile::normalize(Path::new(&r)));
        self.reload_config();
    }

    /// Re-reads `seecer.toml` (call when it changed on disk).
    pub fn reload_config(&mut self) {
        self.file_config = config::FileConfig::default();
        self.config_error = None;
        if let Some(r) = &self.root {
            match self.source.read(&format!("{r}/seecer.toml"), None) {
                Ok(t) => match config::parse_toml(&t) {
                    Ok(c) => self.file_config = c,
                    Err(e) => self.config_error = Some(e),
                },
                Err(crate::loader::ReadError::NotFound) => {}
                Err(e) => self.config_error = Some(format!("seecer.toml: cannot read: {e}")),
            }
        }
        self.apply_settings();
    }

    /// The client's settings (`initializationOptions` or `didChangeConfiguration`).
    pub fn set_client_settings(&mut self, v: &Value) {
        self.client = config::from_client(&self.client, v);
        self.apply_settings();
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    pub fn config_error(&self) -> Option<&str> {
        self.config_error.as_deref()
    }

    fn apply_settings(&mut self) {
        let s = config::merge(&self.client, &self.file_config);
        if s != self.settings {
            self.settings = s;
            for c in self.contexts.values_mut() {
                c.dirty = true;
            }
        }
    }

    pub fn open(&mut self, path: &str, text: &str, version: i32) {
        let path = compile::normalize(Path::new(path));
        let entry = is_entry_text(text);
        self.docs.insert(path.clone(), Doc { text: Text::new(text), version, snapshot: Arc::from(text), entry });
        self.touch(&path);
    }

    /// Applies `edits` in order; false if the document is not open.
    pub fn change(&mut self, path: &str, version: i32, edits: &[Edit]) -> bool {
        let path = compile::normalize(Path::new(path));
        let enc = self.encoding;
        let Some(d) = self.docs.get_mut(&path) else { return false };
        for e in edits {
            d.text.apply(e, enc);
        }
        d.version = version;
        d.snapshot = Arc::from(d.text.to_text());
        d.entry = is_entry_text(&d.snapshot);
        self.touch(&path);
        true
    }

    /// Drops the buffer (the disk's text counts again) and, for an entry, its results.
    pub fn close(&mut self, path: &str) {
        let path = compile::normalize(Path::new(path));
        if self.docs.remove(&path).is_some() {
            self.touch(&path);
        }
    }

    /// `didSave`: in `onSave` mode, the entries involving the file verify now.
    pub fn save(&mut self, path: &str, now: Instant) {
        let path = compile::normalize(Path::new(path));
        if self.settings.verify != VerifyMode::OnSave {
            return;
        }
        for c in self.contexts.values_mut() {
            if c.entry && c.texts.contains_key(&path) {
                c.due = Some(now);
            }
        }
    }

    /// `seecer.verifyNow`: verifies the entries involving `path` now, even if nothing changed.
    pub fn verify_now(&mut self, path: &str, now: Instant) {
        let path = compile::normalize(Path::new(path));
        for c in self.contexts.values_mut() {
            if c.entry && (c.texts.contains_key(&path)) {
                c.result = None;
                c.due = Some(now);
            }
        }
    }

    /// A file changed on disk: contexts that read it recompile.
    pub fn disk_changed(&mut self, path: &str) {
        let path = compile::normalize(Path::new(path));
        self.touch(&path);
    }

    /// Marks every context that reads `path` as needing a recompile.
    fn touch(&mut self, path: &str) {
        for (root, c) in self.contexts.iter_mut() {
            if root == path || c.texts.contains_key(path) {
                c.dirty = true;
            }
        }
    }

    pub fn document_text(&self, path: &str) -> Option<(i32, String)> {
        let d = self.docs.get(&compile::normalize(Path::new(path)))?;
        Some((d.version, d.snapshot.to_string()))
    }

    pub fn is_open(&self, path: &str) -> bool {
        self.docs.contains_key(&compile::normalize(Path::new(path)))
    }

    pub fn version(&self, path: &str) -> Option<i32> {
        self.docs.get(path).map(|d| d.version)
    }

    fn is_entry(&self, path: &str, d: &Doc) -> bool {
        match &self.settings.entries {
            Some(list) => list.iter().any(|e| {
                let e = match &self.root {
                    Some(r) if !e.starts_with('/') => format!("{r}/{e}"),
                    _ => e.clone(),
                };
                compile::normalize(Path::new(&e)) == path
            }),
            None => d.entry,
        }
    }

    /// Which contexts the open documents need: (root, entry).
    fn wanted(&self) -> Vec<(String, bool)> {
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

    /// Recompiles what changed and schedules verifications. Returns the files whose
    /// diagnostics may have changed. Fast (no verification runs here).
    pub fn update(&mut self, now: Instant) -> Vec<String> {
        let mut touched: Vec<String> = Vec::new();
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
            }
        } else {
            let buffers = docs.iter().map(|(p, d)| (p.as_str(), &*d.snapshot));
            adapter::compile_context(&mut c.compiler, root, buffers, &*self.source, load_root, &settings)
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
        c.texts = compiled.texts.iter().map(|(p, t)| (p.clone(), Text::new(t))).collect();
        c.lints = if too_big { Vec::new() } else { diagnostics::redefinitions(root, &compiled.texts) };
        c.fingerprint = fp;
        let prog = compiled.program.clone();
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
                        remap(r, &prog);
                    }
                    if r.gen != gen {
                        r.reused = true;
                    }
                    r.gen = gen;
                    r.version = version;
                    c.due = None;
                } else if c.job.is_none() && settings.verify == VerifyMode::OnChange {
                    c.due = Some(now + Duration::from_millis(settings.debounce_ms));
                }
            }
            _ => c.due = None,
        }
    }

    /// When the next debounced verification is due.
    pub fn next_deadline(&self) -> Option<Instant> {
        self.contexts.values().filter_map(|c| c.due).min()
    }

    /// Starts the verifications that are due; returns their entries.
    pub fn start_due(&mut self, now: Instant) -> Vec<String> {
        let mut started = Vec::new();
        for (root, c) in self.contexts.iter_mut() {
            if c.due.is_none_or(|d| d > now) || self.settings.verify == VerifyMode::Off {
                continue;
            }
            c.due = None;
            let (Some(prog), Some(fp)) = (c.compiled.as_ref().and_then(|x| x.program.clone()), c.fingerprint) else {
                continue;
            };
            if let Some(j) = c.job.take() {
                j.cancel.cancel();
                c.cancelling.insert(j.id, now);
            }
            let id = self.next_job;
            self.next_job += 1;
            let cancel = CancelToken::new();
            let job = Job {
                id,
                gen: c.gen,
                cancel: cancel.clone(),
                fingerprint: fp,
                program: prog.clone(),
                started: now,
                cancelled_at: None,
                paths: 0,
            };
            let notify = self.notify.clone();
            let settings = self.settings.clone();
            let entry = root.clone();
            let spawned =
                std::thread::Builder::new().name("seecer-verify".into()).stack_size(VERIFY_STACK).spawn(move || {
                    let n2 = notify.clone();
                    let e2 = entry.clone();
                    let progress = Box::new(move |paths| n2(Event::Progress { entry: e2.clone(), job: id, paths }));
                    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        adapter::verify(&prog, &settings, &cancel, progress)
                    }));
                    match run {
                        Ok((r, coverage)) => notify(Event::Finished { entry, job: id, result: Box::new(r), coverage }),
                        Err(p) => {
                            let message = p
                                .downcast_ref::<&str>()
                                .map(|s| s.to_string())
                                .or_else(|| p.downcast_ref::<String>().cloned())
                                .unwrap_or_else(|| "panic".into());
                            notify(Event::Failed { entry, job: id, message })
                        }
                    }
                });
            if spawned.is_ok() {
                c.job = Some(job);
                started.push(root.clone());
            }
        }
        started
    }

    /// Takes a worker's report.
    pub fn on_event(&mut self, ev: Event, now: Instant) -> Outcome {
        let mut out = Outcome::default();
        match ev {
            Event::Progress { entry, job, paths } => {
                if let Some(j) = self.contexts.get_mut(&entry).and_then(|c| c.job.as_mut()).filter(|j| j.id == job) {
                    j.paths = paths;
                    out.status.push(entry);
                }
            }
            Event::Failed { entry, job, message } => {
                if let Some(c) = self.contexts.get_mut(&entry) {
                    c.cancelling.remove(&job);
                    if c.job.take_if(|j| j.id == job).is_some() {
                        c.failure = Some((c.gen, format!("internal error in the verifier: {message}")));
                        c.result = None;
                        out.files.extend(c.texts.keys().cloned());
                        out.status.push(entry);
                    }
                }
            }
            Event::Finished { entry, job, result, coverage } => {
                let Some(c) = self.contexts.get_mut(&entry) else { return out };
                if let Some(at) = c.cancelling.remove(&job) {
                    out.cancelled = Some((entry.clone(), now.saturating_duration_since(at).as_secs_f64() * 1000.0));
                }
                let Some(j) = c.job.take_if(|j| j.id == job) else { return out };
                let _ = (j.started, j.cancelled_at);
                if adapter::was_cancelled(&result) {
                    return out;
                }
                let mut r = VerifyResult {
                    gen: j.gen,
                    version: self.docs.get(&entry).map(|d| d.version),
                    program: j.program.clone(),
                    run: Arc::from(result),
                    reused: false,
                    fingerprint: j.fingerprint,
                    coverage: coverage.map(Arc::new),
                };
                if let Some(prog) = c.compiled.as_ref().and_then(|x| x.program.clone()) {
                    if c.fingerprint == Some(j.fingerprint) && !Arc::ptr_eq(&prog, &j.program) {
                        remap(&mut r, &prog);
                    }
                }
                c.result = Some(r);
                out.files.extend(c.texts.keys().cloned());
                out.status.push(entry);
            }
        }
        out
    }

    /// The entries, for status displays.
    pub fn entries(&self) -> Vec<String> {
        self.contexts.iter().filter(|(_, c)| c.entry).map(|(r, _)| r.clone()).collect()
    }

    /// The context whose result speaks for `path`: its own, or the first entry loading it.
    fn context_for(&self, path: &str) -> Option<(&String, &Context)> {
        let path = compile::normalize(Path::new(path));
        if let Some((r, c)) = self.contexts.get_key_value(&path) {
            if c.entry {
                return Some((r, c));
            }
        }
        self.contexts.iter().find(|(_, c)| c.entry && c.texts.contains_key(&path))
    }

    /// `seecer/status` of an entry.
    pub fn status(&self, entry: &str) -> Option<Value> {
        let c = self.contexts.get(entry)?;
        let name = Path::new(entry).file_name().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
        let version = self.docs.get(entry).map(|d| d.version);
        let (state, paths, nviol, message) = if let Some(j) = &c.job {
            ("verifying", j.paths, 0, format!("Verifying {name}: {} paths", j.paths))
        } else if self.settings.verify == VerifyMode::Off {
            ("off", 0, 0, format!("{name}: verification off"))
        } else if c.compiled.as_ref().is_some_and(|x| x.program.is_none()) {
            ("error", 0, 0, format!("{name}: does not compile"))
        } else if let Some(r) = &c.result {
            let stale = r.gen != c.gen;
            let nv = r.run.violations.len();
            let st = if stale {
                "stale"
            } else if nv > 0 {
                "violated"
            } else if r.run.reason.is_some() {
                "incomplete"
            } else {
                "verified"
            };
            (st, r.run.paths, nv, format!("{name}: {st}, {} paths, {nv} violations", r.run.paths))
        } else {
            ("stale", 0, 0, format!("{name}: waiting"))
        };
        Some(
            json!({"path": entry, "version": version, "state": state, "paths": paths, "violations": nviol, "message": message}),
        )
    }

    /// `seecer/verificationResult`, once the latest version's verification is done: `None`
    /// while it is pending.
    pub fn verification_result(&self, path: &str) -> Option<Value> {
        let p = compile::normalize(Path::new(path));
        let Some((root, c)) = self.context_for(&p) else {
            let verdict = if self.docs.contains_key(&p) { "off" } else { "error" };
            let reason = if self.docs.contains_key(&p) {
                "not an entry: no open plan runs this file"
            } else {
                "unknown document"
            };
            return Some(json!({"path": p, "version": Value::Null, "verdict": verdict, "paths": 0, "timeMs": 0.0,
                "reused": false, "reason": reason, "violations": []}));
        };
        let version = self.docs.get(root).map(|d| d.version);
        let base = |verdict: &str, reason: Value| {
            json!({"path": root, "version": version, "verdict": verdict, "paths": 0, "timeMs": 0.0, "reused": false,
                "reason": reason, "violations": []})
        };
        if c.dirty {
            return None;
        }
        if c.compiled.as_ref().is_some_and(|x| x.program.is_none()) {
            return Some(base("error", json!("the plan does not compile")));
        }
        if self.settings.verify == VerifyMode::Off {
            return Some(base("off", Value::Null));
        }
        if let Some((g, m)) = &c.failure {
            if *g == c.gen && c.job.is_none() && c.due.is_none() {
                return Some(base("error", json!(m)));
            }
        }
        match &c.result {
            Some(r) if r.gen == c.gen && c.job.is_none() => {
                Some(diagnostics::result_json(root, version, r, &c.texts, self.encoding))
            }
            _ if c.job.is_some() || c.due.is_some() => None,
            Some(r) => {
                // onSave mode, not saved since the edit: the latest result, marked stale.
                let mut v = diagnostics::result_json(root, version, r, &c.texts, self.encoding);
                v["stale"] = json!(true);
                Some(v)
            }
            None => Some(base("unknown", json!("not verified yet (verification runs on save)"))),
        }
    }

    /// The files a context read, for publishing diagnostics.
    pub fn involved_files(&self) -> Vec<String> {
        let mut v: Vec<String> = self.contexts.values().flat_map(|c| c.texts.keys().cloned()).collect();
        v.sort();
        v.dedup();
        v
    }

    /// Every diagnostic for `path`, from every context that reads it.
    pub fn diagnostics(&self, path: &str) -> Vec<Diagnostic> {
        let path = compile::normalize(Path::new(path));
        let mut out: Vec<Diagnostic> = Vec::new();
        for (root, c) in &self.contexts {
            let Some(text) = c.texts.get(&path) else { continue };
            let Some(compiled) = &c.compiled else { continue };
            for d in compiled.diagnostics.iter().filter(|d| compile::normalize(Path::new(&d.file)) == path) {
                out.push(diagnostics::compile_diag(d, text, self.encoding));
            }
            for (f, s, e, m) in &c.lints {
                if *f == path {
                    out.push(Diagnostic::new(
                        text.range(*s as usize, *e as usize, self.encoding),
                        Severity::Warning,
                        m.clone(),
                    ));
                }
            }
            if let Some(cfg) = &self.config_error {
                if *root == path {
                    out.push(Diagnostic::new(Range::default(), Severity::Warning, cfg.clone()));
                }
            }
            if let Some((_, m)) = c.failure.as_ref().filter(|(g, _)| *g == c.gen && *root == path) {
                out.push(Diagnostic::new(Range::default(), Severity::Error, m.clone()));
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
    pub fn show_counterexample(&self, entry: &str, index: usize) -> Option<Value> {
        let entry = compile::normalize(Path::new(entry));
        let (r, v) = self.violation(&entry, index)?;
        let c = self.contexts.get(&entry)?;
        Some(cex::show(&r.program, v, &c.texts, self.encoding))
    }

    /// `seecer.copyCounterexampleAsTest`.
    pub fn counterexample_as_test(&self, entry: &str, index: usize) -> Option<Value> {
        let entry = compile::normalize(Path::new(entry));
        let (r, v) = self.violation(&entry, index)?;
        let texts = self.contexts.get(&entry)?.compiled.as_ref()?.texts.clone();
        Some(json!({"text": cex::as_test(&entry, &r.program, v, &texts, &self.settings)}))
    }

    /// The entry a violation diagnostic's `data` names, falling back to `path`'s context.
    pub fn entry_for(&self, path: &str) -> Option<String> {
        self.context_for(path).map(|(r, _)| r.clone())
    }
}

/// Moves a result's locations to `prog`'s (same IPVL, other positions).
fn remap(r: &mut VerifyResult, prog: &Arc<Program>) {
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
}

/// The `--set` pairs of the settings, as `seecer verify` takes them.
fn settings_set_args(s: &Settings) -> Vec<(String, String)> {
    s.set.clone()
}
