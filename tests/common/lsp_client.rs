//! A small LSP client for end-to-end tests: spawns `seecer-lsp --stdio`, frames JSON-RPC
//! over its pipes, keeps the notifications it sends, and answers its requests.
#![allow(dead_code)]

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

pub struct Client {
    pub child: Child,
    stdin: Option<ChildStdin>,
    rx: Receiver<Value>,
    next_id: i64,
    /// Notifications received and not yet consumed, in order.
    pub notes: Vec<Value>,
    /// Every `publishDiagnostics` by URI, latest last.
    pub diags: std::collections::HashMap<String, Vec<Value>>,
    /// Responses met while waiting for another one (e.g. errors with `id: null`), in order.
    pub unmatched: Vec<Value>,
}

pub fn frame(v: &Value) -> Vec<u8> {
    let body = serde_json::to_vec(v).expect("json");
    let mut out = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    out.extend(body);
    out
}

pub fn uri(path: &std::path::Path) -> String {
    let p = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    format!("file://{}", p.display())
}

pub fn repo(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

impl Client {
    pub fn spawn() -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_seecer-lsp"))
            .arg("--stdio")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("spawn seecer-lsp");
        let stdout = child.stdout.take().expect("stdout");
        let stdin = child.stdin.take();
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            loop {
                let mut len = None;
                loop {
                    let mut line = String::new();
                    match r.read_line(&mut line) {
                        Ok(0) | Err(_) => return,
                        Ok(_) => {}
                    }
                    let l = line.trim();
                    if l.is_empty() {
                        break;
                    }
                    if let Some(n) = l.strip_prefix("Content-Length:") {
                        len = n.trim().parse::<usize>().ok();
                    }
                }
                let Some(n) = len else { return };
                let mut buf = vec![0; n];
                if r.read_exact(&mut buf).is_err() {
                    return;
                }
                match serde_json::from_slice::<Value>(&buf) {
                    Ok(v) => {
                        if tx.send(v).is_err() {
                            return;
                        }
                    }
                    Err(_) => return,
                }
            }
        });
        Client { child, stdin, rx, next_id: 1, notes: Vec::new(), diags: Default::default(), unmatched: Vec::new() }
    }

    pub fn send_raw(&mut self, bytes: &[u8]) {
        let s = self.stdin.as_mut().expect("stdin open");
        s.write_all(bytes).expect("write");
        s.flush().expect("flush");
    }

    pub fn notify(&mut self, method: &str, params: Value) {
        self.send_raw(&frame(&json!({"jsonrpc": "2.0", "method": method, "params": params})));
    }

    pub fn send_request(&mut self, method: &str, params: Value) -> i64 {
        let id = self.next_id;
        self.next_id += 1;
        self.send_raw(&frame(&json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params})));
        id
    }

    /// Takes one message; answers server requests; files notifications.
    fn pump(&mut self, timeout: Duration) -> Option<Value> {
        match self.rx.recv_timeout(timeout) {
            Ok(v) => {
                if v.get("method").is_some() && v.get("id").is_some() {
                    // A server request (progress create, configuration): answer null.
                    let id = v["id"].clone();
                    self.send_raw(&frame(&json!({"jsonrpc": "2.0", "id": id, "result": null})));
                    return None;
                }
                if v.get("method").is_some() {
                    if v["method"] == "textDocument/publishDiagnostics" {
                        let u = v["params"]["uri"].as_str().unwrap_or("").to_string();
                        self.diags.entry(u).or_default().push(v["params"].clone());
                    }
                    self.notes.push(v);
                    return None;
                }
                Some(v)
            }
            Err(RecvTimeoutError::Timeout) => None,
            Err(RecvTimeoutError::Disconnected) => panic!("server closed its output"),
        }
    }

    /// The response to request `id` (the whole message, with `result` or `error`).
    pub fn response(&mut self, id: i64, timeout: Duration) -> Value {
        let end = Instant::now() + timeout;
        loop {
            let left = end.saturating_duration_since(Instant::now());
            assert!(!left.is_zero(), "no response to request {id} within {timeout:?}");
            if let Some(v) = self.pump(left.min(Duration::from_millis(100))) {
                if v["id"] == json!(id) {
                    return v;
                }
                self.unmatched.push(v);
            }
        }
    }

    pub fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.send_request(method, params);
        let r = self.response(id, Duration::from_secs(120));
        assert!(r.get("error").is_none(), "{method} failed: {r}");
        r["result"].clone()
    }

    /// Waits for a notification satisfying `pred` (consumes it and those before it).
    pub fn wait_note(&mut self, timeout: Duration, pred: impl Fn(&Value) -> bool) -> Option<Value> {
        let end = Instant::now() + timeout;
        loop {
            if let Some(i) = self.notes.iter().position(&pred) {
                let v = self.notes[i].clone();
                self.notes.drain(..=i);
                return Some(v);
            }
            let left = end.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return None;
            }
            if let Some(v) = self.pump(left.min(Duration::from_millis(50))) {
                panic!("unexpected response {v}");
            }
        }
    }

    /// Drains pending messages for `d` (to collect diagnostics published meanwhile).
    pub fn settle(&mut self, d: Duration) {
        let end = Instant::now() + d;
        while Instant::now() < end {
            if let Some(v) = self.pump(Duration::from_millis(20)) {
                panic!("unexpected response {v}");
            }
        }
    }

    pub fn initialize(&mut self, root: &std::path::Path, options: Value, caps: Value) -> Value {
        let r = self.request(
            "initialize",
            json!({"processId": null, "rootUri": uri(root), "capabilities": caps, "initializationOptions": options,
                   "workspaceFolders": [{"uri": uri(root), "name": "ws"}]}),
        );
        self.notify("initialized", json!({}));
        r
    }

    pub fn open(&mut self, path: &std::path::Path, text: &str) -> String {
        let u = uri(path);
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": u, "languageId": "commonlisp", "version": 1, "text": text}}),
        );
        u
    }

    pub fn change(&mut self, uri: &str, version: i32, range: Option<Value>, text: &str) {
        let change = match range {
            Some(r) => json!({"range": r, "text": text}),
            None => json!({"text": text}),
        };
        self.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [change]}),
        );
    }

    pub fn result(&mut self, uri: &str) -> Value {
        self.request("seecer/verificationResult", json!({"textDocument": {"uri": uri}}))
    }

    /// The latest diagnostics published for `uri`, once there is one for `version` (or any
    /// version if `None`).
    pub fn latest_diags(&mut self, uri: &str) -> Vec<Value> {
        self.settle(Duration::from_millis(100));
        self.diags
            .get(uri)
            .and_then(|v| v.last())
            .map(|p| p["diagnostics"].as_array().cloned().unwrap_or_default())
            .unwrap_or_default()
    }

    /// `shutdown`, `exit`, and the exit status.
    pub fn shutdown(mut self) -> std::process::ExitStatus {
        let _ = self.request("shutdown", Value::Null);
        self.notify("exit", Value::Null);
        self.wait_exit(Duration::from_secs(5))
    }

    pub fn close_stdin(&mut self) {
        self.stdin = None;
    }

    pub fn wait_exit(&mut self, timeout: Duration) -> std::process::ExitStatus {
        let end = Instant::now() + timeout;
        loop {
            if let Some(s) = self.child.try_wait().expect("wait") {
                return s;
            }
            if Instant::now() > end {
                let _ = self.child.kill();
                panic!("the server did not exit within {timeout:?}");
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

impl Drop for Client {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

pub fn range(l1: u32, c1: u32, l2: u32, c2: u32) -> Value {
    json!({"start": {"line": l1, "character": c1}, "end": {"line": l2, "character": c2}})
}
