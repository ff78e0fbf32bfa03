//! The analysis thread: owns the [`Analysis`], takes the queue of document notifications
//! (in wire order), queries and worker reports, and sends what the client must hear to the
//! outgoing queue, in order. Debounced verifications start from its `recv_timeout`.

use super::convert;
use crate::analysis::{Analysis, Diagnostic, Edit, Encoding, Event, FileSource};
use serde_json::{json, Value};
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
    published: HashMap<String, (Option<i32>, Vec<Diagnostic>)>,
    waiters: Vec<(String, tokio::sync::oneshot::Sender<Value>)>,
    progress: bool,
    tokens: HashMap<String, String>,
    next_token: u64,
    dirty: bool,
    touched: Vec<String>,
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
                self.guarded(m);
                // Take what else is queued before publishing (a burst of edits costs one
                // recompile), in order.
                let mut n = 0;
                while let Ok(m) = rx.try_recv() {
                    self.guarded(m);
                    n += 1;
                    if n > 10_000 {
                        break;
                    }
                }
            }
            self.flush();
            let now = Instant::now();
            for e in self.a.start_due(now) {
                self.begin(&e);
            }
            self.answer_waiters();
        }
    }

    /// Handles one message; a panic in the analysis (a bug) is logged and the message dropped
    /// (its request, if any, gets an error when its reply channel closes), so the server keeps
    /// serving instead of leaving every later request waiting.
    fn guarded(&mut self, m: Msg) {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.handle(m)));
        if r.is_err() {
            eprintln!("seecer-lsp: internal error while handling a message (dropped)");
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
                if let Some(o) = options {
                    self.a.set_client_settings(&o);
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
                self.a.set_client_settings(&v);
                self.dirty = true;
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
                    let mut v = json!({"path": entry, "state": "cancelled", "cancelMs": ms,
                        "message": format!("verification cancelled ({ms:.0} ms)")});
                    convert::paths_to_uris(&mut v);
                    let _ = self.out.send(Out::Status(v));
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
        let Some(mut s) = self.a.status(entry) else { return };
        let state = s["state"].as_str().unwrap_or("").to_string();
        let message = s["message"].as_str().unwrap_or("").to_string();
        if let Some(t) = self.tokens.get(entry).cloned() {
            if progress {
                let _ = self.out.send(Out::Report { token: t, message: message.clone() });
            } else if state != "verifying" {
                self.tokens.remove(entry);
                let _ = self.out.send(Out::End { token: t, message: message.clone() });
            }
        }
        convert::paths_to_uris(&mut s);
        let _ = self.out.send(Out::Status(s));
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
            match self.a.verification_result(&p) {
                Some(mut v) => {
                    convert::paths_to_uris(&mut v);
                    let _ = reply.send(v);
                }
                None => self.waiters.push((p, reply)),
            }
        }
    }
}
