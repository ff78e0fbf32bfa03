//! The language server's analysis core: pure, no I/O and no async runtime (rust-analyzer's
//! split). It holds the open documents (over the files on disk, read through an injected
//! [`FileSource`]), keeps one incremental [`Compiler`](crate::compile::Compiler) per context,
//! starts and cancels verifications on worker threads, keeps their results keyed by the
//! context's generation (a counter bumped whenever any of its input texts changes), and
//! answers queries with typed values. The LSP layer (`crate::lsp`) only converts, serialises
//! and transports.
//!
//! A *context* is a file compiled as a program: every open entry (a file that runs a plan at
//! top level) and every open file no open entry loads (compiled alone, for its diagnostics,
//! never verified). An edit of any file of a context recompiles it; an entry whose compiled
//! IPVL did not change keeps its verification result (`reused`).
//!
//! The modules, one job each: the documents and settings here; [`entries`] (which files are
//! verified); [`update`] (recompiling contexts, scheduling verifications); [`jobs`] (the
//! verification threads and their reports); [`results`] (verification results and status);
//! [`queries`] (diagnostics, hover, symbols, counterexamples); below them [`adapter`] (the
//! compiler and engine), [`diagnostics`], [`ide`], [`cex`], [`coverage`], [`text`], [`config`].

pub mod adapter;
mod cex;
pub mod config;
pub mod coverage;
mod diagnostics;
mod entries;
mod ide;
mod jobs;
mod queries;
mod results;
#[cfg(test)]
mod tests;
pub mod text;
mod update;

pub use adapter::FileSource;
pub use cex::{CounterexampleView, TraceStep, WumpusView};
pub use config::{Settings, VerifyMode};
pub use diagnostics::{EditorDiagnostic, EditorRelated, Severity, ViolationRef};
pub use ide::{FoldRange, HoverPart, SemToken, Symbol, SymbolKind, TOKEN_TYPES};
pub use jobs::{catch_panic, Event, Notify, Outcome};
pub use queries::CexError;
pub use results::{State, Status, Verdict, VerificationReport, ViolationReport};
pub use text::{Edit, Encoding, Pos, Range, Text};

use crate::cancel::CancelToken;
use crate::compile::{self, Compiler};
use crate::engine::RunResult;
use crate::ipvl::Program;
use entries::is_entry_parse;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

/// Files larger than this are kept as buffers but not compiled.
pub const MAX_COMPILED_BYTES: usize = 4 << 20;

/// An open document.
struct Doc {
    text: Text,
    version: i32,
    snapshot: Arc<str>,
    /// `snapshot` read once per version, shared by the entry check, the compiler
    /// (`Compiler::prime_parse`) and the queries, instead of a parse each (editor7 F7).
    parse: Arc<crate::syntax::Parse>,
    entry: bool,
}

impl Doc {
    fn new(path: &str, text: Text, version: i32) -> Doc {
        let snapshot: Arc<str> = Arc::from(text.to_text());
        // Also a file too large to compile: its symbols and folds are still shown.
        let parse = Arc::new(crate::syntax::parse_file(&crate::diag::FileId::normalized(path), &snapshot));
        let entry = snapshot.len() <= MAX_COMPILED_BYTES && is_entry_parse(&parse);
        Doc { text, version, snapshot, parse, entry }
    }
}

/// A verification in flight.
struct Job {
    id: u64,
    gen: u64,
    cancel: CancelToken,
    fingerprint: u64,
    program: Arc<Program>,
    /// The texts `program`'s locations refer to.
    texts: Arc<[(String, Arc<str>)]>,
    paths: u64,
}

/// A finished verification.
pub struct VerifyResult {
    pub gen: u64,
    pub version: Option<i32>,
    pub program: Arc<Program>,
    /// The texts `program`'s (and so the run's) byte locations refer to: a stale result's
    /// locations are mapped from these to the current texts (`diagnostics::Moved`).
    pub texts: Arc<[(String, Arc<str>)]>,
    pub run: Arc<RunResult>,
    pub reused: bool,
    pub fingerprint: u64,
    /// Per span, the paths reaching it (`None` without the engine's observer).
    pub coverage: Option<Arc<coverage::Coverage>>,
}

/// A file compiled as a program, with its verification.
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
    lints: Vec<crate::diag::Diagnostic>,
    /// A verification of this generation that crashed, with its message.
    failure: Option<(u64, String)>,
    /// `seecer.verifyNow` asked for a verification: it runs, and its result is shown, even
    /// with `verify` "off" (then the one way to verify).
    forced: bool,
    /// Its program compiled once: in `onSave` mode the first one is verified (on open).
    opened: bool,
}

/// The analysis state; owned by one thread (the server's analysis thread, or a test).
pub struct Analysis {
    docs: HashMap<String, Doc>,
    contexts: BTreeMap<String, Context>,
    source: Arc<dyn FileSource>,
    notify: Notify,
    client: Settings,
    file_config: config::FileConfig,
    config_error: Option<String>,
    /// `seecer.toml`'s `entries` that name no file, said as `config_error` is; `None` in
    /// `entries_checked` until files or settings change.
    entries_error: Option<String>,
    entries_checked: bool,
    settings: Settings,
    root: Option<String>,
    pub encoding: Encoding,
    next_job: u64,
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
            entries_error: None,
            entries_checked: false,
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

    /// The client's settings (`initializationOptions` or `didChangeConfiguration`): they
    /// replace the client's earlier ones; `seecer.toml` is applied over them.
    pub fn set_client_settings(&mut self, s: Settings) {
        self.client = s;
        self.apply_settings();
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    pub fn config_error(&self) -> Option<&str> {
        self.config_error.as_deref()
    }

    fn apply_settings(&mut self) {
        self.entries_checked = false;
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
        self.docs.insert(path.clone(), Doc::new(&path, Text::new(text), version));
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
        *d = Doc::new(&path, std::mem::take(&mut d.text), version);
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
                // A new generation (the run asked for is the one `verificationResult` waits
                // for); the last result stays, shown stale, so its counterexamples are still
                // served for the unchanged text until the new run replaces it (editor7 F12).
                c.gen += 1;
                c.due = Some(now);
                c.forced = true;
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
        self.entries_checked = false;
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
        self.docs.get(&compile::normalize(Path::new(path))).map(|d| d.version)
    }
}
