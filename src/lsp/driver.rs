//! The analysis thread: owns the [`Analysis`], takes the queue of document notifications
//! (in wire order), queries and worker reports, and sends what the client must hear to the
//! outgoing queue, in order. Debounced verifications start from its `recv_timeout`.

use super::convert;
use crate::analysis::{catch_panic, Analysis, Edit, EditorDiagnostic, Encoding, Event, FileSource, State};
use serde_json::Value;
use std::collections::HashMap;
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tower_lsp_server::ls_types as ls;

pub enum Msg {
    Init {
        root: Option<String>,
        encoding: Encoding,
        options: Option<Value>,
        progress: bool,
    },
    Open {
        path: String,
        text: String,
        version: i32,
    },
    Change {
        path: String,
        version: i32,
        edits: Vec<Edit>,
    },
    Close {
        path: String,
    },
    Save {
        path: String,
    },
    Config(Value),
    /// A file changed on disk (`workspace/didChangeWatchedFiles`).
    Disk(String),
    Engine(Event),
    Query(Box<dyn FnOnce(&mut Analysis) + Send>),
    WaitResult {
        path: String,
        reply: tokio::sync::oneshot::Sender<Value>,
    },
}

/// What the client is sent, in this order.
pub enum Out {
    Diagnostics { path: String, version: Option<i32>, diags: Vec<ls::Diagnostic> },
    Status(Value),
    Begin { token: String, title: String, message: String },
    Report { token: String, message: String },
    End { token: String, message: String },
}

struct Driver {
    a: Analysis,
    out: tokio::sync::mpsc::UnboundedSender<Out>,
    published: HashMap<String, (Option<i32>, Vec<EditorDiagnostic>)>,
    waiters: Vec<(String, tokio::sync::oneshot::Sender<Value>)>,
    progress: bool,
    tokens: HashMap<String, String>,
    next_token: u64,
    dirty: bool,
    touched: Vec<String>,
    /// The state and version of the last `seecer/status` sent for each entry. A version can
    /// end without a run (it does not compile; it compiles to a program already verified, as
    /// after an undo; verification was switched off; the file stopped being an entry), and
    /// the editor shows the last status until another comes: `flush` sends one whenever the
    /// entry's settled state differs from this (editor7 F8, editor8 G1).
    shown: HashMap<String, (State, Option<i32>)>,
}

/// Starts the analysis thread; returns its queue.
pub fn spawn(source: Arc<dyn FileSource>, out: tokio::sync::mpsc::UnboundedSender<Out>) -> Sender<Msg> {
    let (tx, rx) = std::sync::mpsc::channel::<Msg>();
    let etx = tx.clone();
    let notify = Arc::new(move |e: Event| {
        let _ = etx.send(Msg::Engine(e));
    });
    let a = Analysis::new(source, notify);
    let mut d = Driver {
        a,
        out,
        published: HashMap::new(),
        waiters: Vec::new(),
        progress: false,
        tokens: HashMap::new(),
        next_token: 1,
        dirty: false,
        touched: Vec::new(),
        shown: HashMap::new(),
    };
    if let Err(e) =
        std::thread::Builder::new().name("seecer-analysis".into()).stack_size(64 << 20).spawn(move || d.run(rx))
    {
        // Without the thread every request would wait forever: say so and stop.
        eprintln!("seecer-lsp: cannot start the analysis thread: {e}");
        std::process::exit(1);
    }
    tx
}

/// Runs one step of the analysis thread; a panic in it (a bug) is logged and the step's work
/// dropped, and the thread goes on serving instead of leaving every later request waiting.
/// A request being handled gets an error response: its reply channel closes unanswered, which
/// `Backend::query` answers with -32603. False if `f` panicked.
fn guard(what: &str, f: impl FnOnce()) -> bool {
    match catch_panic(f) {
        Ok(()) => true,
        Err(m) => {
            super::log::log(&format!("internal error while {what} (dropped): {m}"));
            false
        }
    }
}

impl Driver {
    fn run(&mut self, rx: Receiver<Msg>) {
        loop {
            let msg = match self.a.next_deadline() {
                Some(d) => match rx.recv_timeout(d.saturating_duration_since(Instant::now())) {
                    Ok(m) => Some(m),
                    Err(RecvTimeoutError::Timeout) => None,
                    Err(RecvTimeoutError::Disconnected) => return,
                },
                None => match rx.recv() {
                    Ok(m) => Some(m),
                    Err(_) => return,
                },
            };
            if let Some(m) = msg {
                self.handle_guarded(m);
                // Take what else is queued before publishing (a burst of edits costs one
                // recompile), in order.
                let mut n = 0;
                while let Ok(m) = rx.try_recv() {
                    self.handle_guarded(m);
                    n += 1;
                    if n > 10_000 {
                        break;
                    }
                }
            }
            guard("publishing diagnostics", || self.flush());
            guard("starting verifications", || {
                for e in self.a.start_due(Instant::now()) {
                    self.begin(&e);
                }
            });
            self.answer_waiters();
        }
    }

    /// Handles `m`; after a panic the analysis recompiles and re-verifies every context, so
    /// that a half-done step leaves no waiter unanswered.
    fn handle_guarded(&mut self, m: Msg) {
        if !guard("handling a message", || self.handle(m)) {
            self.a.recover(Instant::now());
            self.dirty = true;
        }
    }

    fn sync(&mut self) {
        if self.dirty {
            self.dirty = false;
            let t = self.a.update(Instant::now());
            self.touched.extend(t);
        }
    }

    fn handle(&mut self, m: Msg) {
        match m {
            Msg::Init { root, encoding, options, progress } => {
                self.a.encoding = encoding;
                self.progress = progress;
                if let Some(s) = options.as_ref().and_then(super::settings::from_client) {
                    self.a.set_client_settings(s);
                }
                self.a.set_root(root);
                self.dirty = true;
            }
            Msg::Open { path, text, version } => {
                self.a.open(&path, &text, version);
                self.dirty = true;
            }
            Msg::Change { path, version, edits } => {
                if !self.a.change(&path, version, &edits) {
                    super::log::log(&format!("didChange for a document that is not open: {path}"));
                }
                self.dirty = true;
            }
            Msg::Close { path } => {
                self.a.close(&path);
                self.dirty = true;
            }
            Msg::Save { path } => {
                self.sync();
                self.a.save(&path, Instant::now());
            }
            Msg::Config(v) => {
                if let Some(s) = super::settings::from_client(&v) {
                    self.a.set_client_settings(s);
                    self.dirty = true;
                }
            }
            Msg::Disk(path) => {
                if path.ends_with("seecer.toml") {
                    self.a.reload_config();
                }
                self.a.disk_changed(&path);
                self.dirty = true;
            }
            Msg::Engine(ev) => {
                let progress = matches!(ev, Event::Progress { .. });
                let o = self.a.on_event(ev, Instant::now());
                self.touched.extend(o.files);
                if let Some((entry, ms)) = o.cancelled {
                    super::log::log(&format!(
                        "cancelled the verification of {entry}: stopped {ms:.1} ms after the cancel"
                    ));
                    let _ = self.out.send(Out::Status(super::wire::cancelled(&entry, self.a.version(&entry), ms)));
                    // The edit that cancelled the run has a status of its own by now (a new
                    // run's `verifying`, or a result kept for its text): it follows, so the
                    // editor does not keep showing `cancelled` (editor8 G1).
                    self.shown.remove(&entry);
                    self.status(&entry, false);
                }
                for e in o.status {
                    self.status(&e, progress);
                }
            }
            Msg::Query(f) => {
                self.sync();
                f(&mut self.a);
            }
            Msg::WaitResult { path, reply } => {
                self.sync();
                self.waiters.push((path, reply));
            }
        }
    }

    fn status(&mut self, entry: &str, progress: bool) {
        let Some(s) = self.a.status(entry) else { return };
        if let Some(t) = self.tokens.get(entry).cloned() {
            if progress {
                let _ = self.out.send(Out::Report { token: t, message: s.message.clone() });
            } else if s.state != State::Verifying {
                self.tokens.remove(entry);
                let _ = self.out.send(Out::End { token: t, message: s.message.clone() });
            }
        }
        let _ = self.out.send(Out::Status(super::wire::status(&s)));
        self.shown.insert(entry.to_string(), (s.state, s.version));
    }

    fn begin(&mut self, entry: &str) {
        if self.progress {
            if let Some(t) = self.tokens.remove(entry) {
                let _ = self.out.send(Out::End { token: t, message: "restarted".into() });
            }
            let token = format!("seecer/verify/{}", self.next_token);
            self.next_token += 1;
            let name =
                std::path::Path::new(entry).file_name().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
            let _ = self.out.send(Out::Begin {
                token: token.clone(),
                title: format!("Verifying {name}"),
                message: "0 paths".into(),
            });
            self.tokens.insert(entry.to_string(), token);
        }
        self.status(entry, false);
    }

    /// Recompiles if needed and publishes the diagnostics that changed.
    fn flush(&mut self) {
        let t0 = Instant::now();
        self.sync();
        let mut files = std::mem::take(&mut self.touched);
        let involved = self.a.involved_files();
        files.extend(self.published.keys().filter(|p| !involved.contains(p)).cloned());
        files.sort();
        files.dedup();
        for p in files {
            let diags = if involved.contains(&p) { self.a.diagnostics(&p) } else { Vec::new() };
            let version = self.a.version(&p);
            if self.published.get(&p).is_some_and(|(v, d)| *v == version && *d == diags) {
                continue;
            }
            let lsd = diags.iter().map(convert::diagnostic).collect();
            let _ = self.out.send(Out::Diagnostics { path: p.clone(), version, diags: lsd });
            if involved.contains(&p) {
                self.published.insert(p, (version, diags));
            } else {
                self.published.remove(&p);
            }
        }
        let entries = self.a.entries();
        // A file that is no entry any more (emptied, or its plan closed) shows `off`.
        let gone: Vec<String> = self.shown.keys().filter(|e| !entries.contains(e)).cloned().collect();
        for e in gone {
            if self.shown.remove(&e).is_some_and(|(st, _)| st != State::Off) {
                let name = std::path::Path::new(&e).file_name().map(|s| s.to_string_lossy().to_string());
                let s = crate::analysis::Status {
                    path: e.clone(),
                    version: self.a.version(&e),
                    state: State::Off,
                    paths: 0,
                    violations: 0,
                    message: format!("{}: not verified (no plan runs it)", name.unwrap_or_default()),
                };
                let _ = self.out.send(Out::Status(super::wire::status(&s)));
            }
        }
        for e in entries {
            let Some(s) = self.a.status(&e) else { continue };
            // `verifying` and `stale` are sent by the run's start and end; a settled state
            // nothing else announces is sent here.
            let settled = !matches!(s.state, State::Verifying | State::Stale);
            if settled && self.shown.get(&e) != Some(&(s.state, s.version)) {
                self.status(&e, false);
            }
        }
        let ms = t0.elapsed();
        if ms > Duration::from_millis(50) {
            super::log::log(&format!("analysis took {:.1} ms", ms.as_secs_f64() * 1000.0));
        }
    }

    fn answer_waiters(&mut self) {
        let ws = std::mem::take(&mut self.waiters);
        for (p, reply) in ws {
            if reply.is_closed() {
                continue;
            }
            let mut answer = None;
            // A panic drops this reply (the request gets an error), not the other waiters.
            if !guard("answering seecer/verificationResult", || answer = Some(self.a.verification_result(&p))) {
                continue;
            }
            match answer.flatten() {
                Some(r) => {
                    let _ = reply.send(super::wire::verification_result(&r));
                }
                None => self.waiters.push((p, reply)),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct NoFiles;
    impl crate::loader::FileSource for NoFiles {
        fn read(&self, _: &str, _: Option<&str>) -> Result<Arc<str>, crate::loader::ReadError> {
            Err(crate::loader::ReadError::NotFound)
        }
    }

    #[test]
    fn guard_reports_a_panic_and_returns() {
        let mut ran = false;
        assert!(guard("testing", || ran = true));
        assert!(ran);
        assert!(!guard("testing", || panic!("a bug")));
    }

    /// A request whose handling panics gets an error (its reply is dropped unanswered), the
    /// panic is logged, and the analysis thread serves the next request. Without the guard
    /// the thread dies and the second request cannot even be queued.
    #[test]
    fn a_panicking_request_is_answered_with_an_error_and_the_next_is_served() {
        let log = std::env::temp_dir().join(format!("seecer-guard-{}.log", std::process::id()));
        super::super::log::set_file(std::fs::File::create(&log).unwrap());
        let (out, _keep) = tokio::sync::mpsc::unbounded_channel();
        let tx = spawn(Arc::new(NoFiles), out);
        let (reply, answer) = tokio::sync::oneshot::channel::<usize>();
        let doomed = Msg::Query(Box::new(move |_| {
            let _reply = reply;
            panic!("a bug in a query");
        }));
        tx.send(doomed).unwrap();
        assert!(answer.blocking_recv().is_err(), "no answer: Backend::query responds -32603");
        for i in 0..3 {
            let (reply, answer) = tokio::sync::oneshot::channel();
            let open = Msg::Open { path: format!("/w/p{i}.lisp"), text: "(defun f () 1)".into(), version: 1 };
            tx.send(open).expect("the analysis thread is alive");
            tx.send(Msg::Query(Box::new(move |a| {
                let _ = reply.send(a.is_open(&format!("/w/p{i}.lisp")));
            })))
            .expect("the analysis thread is alive");
            assert_eq!(answer.blocking_recv(), Ok(true));
        }
        // A step that panics half way (here: a document opened, the driver not yet told to
        // recompile) leaves no waiter behind: the analysis recovers and verifies afresh.
        let half_done = Msg::Query(Box::new(|a| {
            a.open("/w/e.lisp", "(defvar *x* (sym-int 'x 0 3))\n(assert (< *x* 9))\n", 1);
            panic!("a bug half way");
        }));
        tx.send(half_done).unwrap();
        let (reply, answer) = tokio::sync::oneshot::channel();
        tx.send(Msg::WaitResult { path: "/w/e.lisp".into(), reply }).unwrap();
        let r = answer.blocking_recv().expect("the waiter is answered");
        assert_eq!(r["verdict"], "verified", "{r}");
        let logged = std::fs::read_to_string(&log).unwrap();
        assert!(logged.contains("internal error while handling a message (dropped): a bug in a query"), "{logged}");
        super::super::log::reset();
        let _ = std::fs::remove_file(&log);
    }
}
