//! End to end: text synchronisation, editor features and robustness of `seecer-lsp --stdio`.

#[path = "common/lsp_client.rs"]
mod lsp_client;

use lsp_client::{frame, range, repo, Client};
use serde_json::{json, Value};
use std::time::Duration;

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("seecer-lsp-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The client's model of a buffer, edited like the server's (UTF-16 positions).
fn apply(text: &mut Vec<char>, line: usize, col: usize, del: usize, ins: &str) {
    let mut l = 0;
    let mut i = 0;
    while l < line {
        if text[i] == '\n' {
            l += 1;
        }
        i += 1;
    }
    let at = i + col;
    text.splice(at..at + del, ins.chars());
}

#[test]
fn a_burst_of_1000_single_character_edits_arrives_in_order() {
    let dir = tmp("burst");
    let mut c = Client::spawn();
    c.initialize(&dir, json!({"seecer": {"verify": "off"}}), json!({}));
    let path = dir.join("burst.lisp");
    let start = "(defun f (x)\n  (+ x 1))\n\n(f 2)\n";
    let u = c.open(&path, start);
    let mut model: Vec<char> = start.chars().collect();
    // A deterministic mix of inserts and deletes on several lines; each depends on the
    // previous ones, so any reordering changes the text.
    let mut seed: u64 = 12345;
    let mut frames = Vec::new();
    for k in 0..1000 {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let lines: Vec<usize> = {
            let s: String = model.iter().collect();
            s.split('\n').map(|l| l.chars().count()).collect()
        };
        let line = (seed >> 33) as usize % lines.len();
        let col = (seed >> 17) as usize % (lines[line] + 1);
        let delete = lines[line] > 0 && col < lines[line] && (seed >> 5).is_multiple_of(3);
        let ch = ["a", "b", "(", ")", " ", "é", "x"][(seed >> 40) as usize % 7];
        let (r, ins) = if delete {
            apply(&mut model, line, col, 1, "");
            (range(line as u32, col as u32, line as u32, col as u32 + 1), "")
        } else {
            apply(&mut model, line, col, 0, ch);
            (range(line as u32, col as u32, line as u32, col as u32), ch)
        };
        frames.extend(frame(&json!({"jsonrpc": "2.0", "method": "textDocument/didChange",
            "params": {"textDocument": {"uri": u, "version": k + 2}, "contentChanges": [{"range": r, "text": ins}]}})));
    }
    c.send_raw(&frames);
    let t = c.request("seecer/documentText", json!({"textDocument": {"uri": u}}));
    let want: String = model.iter().collect();
    assert_eq!(t["version"], 1001);
    assert_eq!(t["text"].as_str().unwrap(), want);
    assert!(c.shutdown().success());
}

#[test]
fn symbols_definition_folding_semantic_tokens_and_utf8_positions() {
    let dir = repo("examples/wumpus");
    let mut c = Client::spawn();
    let init = c.initialize(
        &dir,
        json!({"seecer": {"verify": "off"}}),
        json!({"general": {"positionEncodings": ["utf-8", "utf-16"]}, "textDocument": {"hover": {"contentFormat": ["markdown"]}}}),
    );
    assert_eq!(init["capabilities"]["positionEncoding"], "utf-8");
    let plan = dir.join("slalom.lisp");
    let text = std::fs::read_to_string(&plan).unwrap();
    let pu = c.open(&plan, &text);
    let syms = c.request("textDocument/documentSymbol", json!({"textDocument": {"uri": pu}}));
    let names: Vec<&str> = syms.as_array().unwrap().iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert!(names.contains(&"go-home") && names.contains(&"slalom"), "{names:?}");
    // Go to the definition of `explore` (in slalom-explore.lisp) and `*path*` (agent's).
    let (l, ch) = text.lines().enumerate().find_map(|(i, l)| l.find("(explore)").map(|c| (i, c + 1))).unwrap();
    let d = c.request(
        "textDocument/definition",
        json!({"textDocument": {"uri": pu}, "position": {"line": l, "character": ch}}),
    );
    let d = d.as_array().unwrap();
    assert_eq!(d.len(), 1);
    assert!(d[0]["uri"].as_str().unwrap().ends_with("slalom-explore.lisp"), "{d:?}");
    let (l, ch) = text.lines().enumerate().find_map(|(i, l)| l.find("*path*").map(|c| (i, c + 2))).unwrap();
    let d = c.request(
        "textDocument/definition",
        json!({"textDocument": {"uri": pu}, "position": {"line": l, "character": ch}}),
    );
    assert!(!d.as_array().unwrap().is_empty(), "no definition of *path*");
    let f = c.request("textDocument/foldingRange", json!({"textDocument": {"uri": pu}}));
    assert!(f.as_array().unwrap().iter().any(|r| r["endLine"].as_u64() > r["startLine"].as_u64()));
    // Semantic tokens for annotations, in UTF-8 columns after a multi-byte character.
    let p2 = dir.join("not-on-disk-tokens.lisp");
    let u2 = c.open(&p2, ";; é\n(é (assert (= 1 1)) (sym-int 'a 0 1))\n");
    let t = c.request("textDocument/semanticTokens/full", json!({"textDocument": {"uri": u2}}));
    let data: Vec<u64> = t["data"].as_array().unwrap().iter().map(|x| x.as_u64().unwrap()).collect();
    // `assert` at line 1, byte column 5 (`(é (` is 5 bytes), length 6, type 0; then
    // `sym-int` on the same line.
    assert_eq!(&data[..5], &[1, 5, 6, 0, 0]);
    assert_eq!(data[5..].len(), 5);
    assert_eq!(data[8], 1);
    // Hover in markdown over a symbol.
    let h =
        c.request("textDocument/hover", json!({"textDocument": {"uri": pu}, "position": {"line": l, "character": ch}}));
    assert_eq!(h["contents"]["kind"], "markdown");
    assert!(h["contents"]["value"].as_str().unwrap().contains("```lisp"));
    assert!(c.shutdown().success());
}

#[test]
fn malformed_input_unknown_methods_and_documents_get_errors_not_crashes() {
    let dir = tmp("robust");
    let mut c = Client::spawn();
    c.initialize(&dir, json!({}), json!({}));
    // Not JSON.
    let body = b"{this is not json";
    c.send_raw(format!("Content-Length: {}\r\n\r\n", body.len()).as_bytes());
    c.send_raw(body);
    // Ids tower-lsp-server cannot decode (editor7 F1: each one ended the server), in a
    // request and in a response.
    for id in ["1.5", "1.0", "1e3", "-0", "9223372036854775808"] {
        let body = format!(r#"{{"jsonrpc":"2.0","id":{id},"method":"seecer/noSuchMethod"}}"#);
        c.send_raw(format!("Content-Length: {}\r\n\r\n{body}", body.len()).as_bytes());
        let body = format!(r#"{{"jsonrpc":"2.0","id":{id},"result":null}}"#);
        c.send_raw(format!("Content-Length: {}\r\n\r\n{body}", body.len()).as_bytes());
    }
    // A `$/` request is answered MethodNotFound (editor7 F9); a `$/` notification ignored.
    let id = c.send_request("$/foo", json!({}));
    assert_eq!(c.response(id, Duration::from_secs(10))["error"]["code"], -32601);
    c.notify("$/bar", json!({}));
    // Unknown method.
    let id = c.send_request("seecer/noSuchMethod", json!({}));
    let r = c.response(id, Duration::from_secs(10));
    assert_eq!(r["error"]["code"], -32601);
    // Unknown document: empty answers, no crash.
    let ghost = "file:///no/such/file.lisp";
    let h = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": ghost}, "position": {"line": 0, "character": 0}}),
    );
    assert!(h.is_null());
    let r = c.result(ghost);
    assert_eq!(r["verdict"], "error");
    c.change(ghost, 2, None, "(x)");
    // Out-of-range positions are clamped.
    let path = dir.join("a.lisp");
    let u = c.open(&path, "(defun f () 1)\n(f)\n");
    c.change(&u, 2, Some(range(0, 400, 99, 7)), " ; tail");
    let t = c.request("seecer/documentText", json!({"textDocument": {"uri": u}}));
    assert_eq!(t["text"], "(defun f () 1) ; tail");
    let h = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": u}, "position": {"line": 9999, "character": 9999}}),
    );
    assert!(h.is_null() || h.is_object());
    // Params of the wrong shape.
    let id = c.send_request("textDocument/hover", json!({"bogus": 1}));
    let r = c.response(id, Duration::from_secs(10));
    assert!(r.get("error").is_some(), "{r}");
    c.notify("textDocument/didChange", json!({"nonsense": true}));
    // A 10 MB file: kept, not analysed, answered.
    let big = format!("(defun g () 1)\n{}", "; padding padding padding padding padding padding\n".repeat(210_000));
    let bu = c.open(&dir.join("big.lisp"), &big);
    let t = c.request("seecer/documentText", json!({"textDocument": {"uri": bu}}));
    assert_eq!(t["text"].as_str().unwrap().len(), big.len());
    let syms = c.request("textDocument/documentSymbol", json!({"textDocument": {"uri": bu}}));
    assert_eq!(syms.as_array().unwrap().len(), 1);
    // Still alive and well.
    let s = c.request("textDocument/documentSymbol", json!({"textDocument": {"uri": u}}));
    assert_eq!(s.as_array().unwrap().len(), 1);
    assert!(c.shutdown().success());
}

#[test]
fn a_vanishing_client_and_exit_without_shutdown_end_the_server() {
    // stdin closed after `shutdown`, without `exit` (eglot): exit 0.
    let mut c = Client::spawn();
    c.initialize(&tmp("vanish"), json!({}), json!({}));
    let _ = c.request("shutdown", Value::Null);
    c.close_stdin();
    assert_eq!(c.wait_exit(Duration::from_secs(5)).code(), Some(0));
    // stdin closed with no shutdown: exit 1, promptly.
    let mut c = Client::spawn();
    c.initialize(&tmp("vanish2"), json!({}), json!({}));
    c.close_stdin();
    assert_eq!(c.wait_exit(Duration::from_secs(5)).code(), Some(1));
    // `exit` without `shutdown`: exit 1.
    let mut c = Client::spawn();
    c.initialize(&tmp("vanish3"), json!({}), json!({}));
    c.notify("exit", Value::Null);
    assert_eq!(c.wait_exit(Duration::from_secs(5)).code(), Some(1));
    // `--version`.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_seecer-lsp")).arg("--version").output().unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("seecer-lsp "));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_seecer-lsp")).arg("--bogus").output().unwrap();
    assert_eq!(out.status.code(), Some(3));
}

#[test]
fn syntax_and_compile_errors_are_published_with_the_version() {
    let dir = tmp("errors");
    let mut c = Client::spawn();
    c.initialize(&dir, json!({"seecer": {"debounceMs": 0}}), json!({}));
    let path = dir.join("e.lisp");
    let u = c.open(&path, "(defun f (x) (+ x 1))\n(assert (= (f 1) 2))\n");
    let r = c.result(&u);
    assert_eq!(r["verdict"], "verified", "{r}");
    c.change(&u, 2, Some(range(1, 0, 1, 0)), "(unwind-protect-nonsense ))\n");
    c.settle(Duration::from_millis(300));
    let last = c.diags[&u].last().unwrap().clone();
    assert_eq!(last["version"], 2);
    let d = last["diagnostics"].as_array().unwrap();
    assert!(d.iter().any(|x| x["severity"] == 1 && x["range"]["start"]["line"] == 1), "{d:?}");
    let r = c.result(&u);
    assert_eq!(r["verdict"], "error");
    // A violated top-level assert of the file itself.
    c.change(&u, 3, None, "(defvar *x* (sym-int 'x 0 3))\n(assert (< *x* 3) () \"x is small\")\n");
    let r = c.result(&u);
    assert_eq!(r["verdict"], "violated", "{r}");
    assert_eq!(r["violations"][0]["counterexample"]["x"], 3);
    let d = c.latest_diags(&u);
    assert!(d.iter().any(|x| x["message"] == "assert: x is small" && x["range"]["start"]["line"] == 1), "{d:?}");
    assert!(c.shutdown().success());
}

/// A code action carries the entry version its violation index is of; after an edit (a new
/// result whose violation 0 is another one) the old action is refused, the new one answered.
#[test]
fn a_code_action_of_an_older_result_is_refused() {
    let dir = tmp("stale-action");
    let mut c = Client::spawn();
    c.initialize(&dir, json!({"seecer": {"debounceMs": 0}}), json!({}));
    let u = c.open(&dir.join("s.lisp"), "(defvar *x* (sym-int 'x 0 3))\n(assert (< *x* 3) () \"x is small\")\n");
    assert_eq!(c.result(&u)["verdict"], "violated");
    let action = |c: &mut Client, u: &str| {
        let d = c.latest_diags(u).into_iter().find(|d| d["data"]["violation"] == 0).expect("a violation diagnostic");
        let acts = c.request(
            "textDocument/codeAction",
            json!({"textDocument": {"uri": u}, "range": d["range"], "context": {"diagnostics": [d]}}),
        );
        acts[0]["command"].clone()
    };
    let old = action(&mut c, &u);
    assert_eq!(old["arguments"][0]["version"], 1, "{old}");
    c.change(&u, 2, None, "(defvar *y* (sym-int 'y 0 3))\n(assert (< *y* 2) () \"y is small\")\n");
    assert_eq!(c.result(&u)["violations"][0]["message"], "y is small");
    let id =
        c.send_request("workspace/executeCommand", json!({"command": old["command"], "arguments": old["arguments"]}));
    let e = c.response(id, Duration::from_secs(60));
    assert_eq!(e["error"]["code"], -32602, "{e}");
    assert!(e["error"]["message"].as_str().unwrap().contains("version 1"), "{e}");
    let new = action(&mut c, &u);
    let w = c.request("workspace/executeCommand", json!({"command": new["command"], "arguments": new["arguments"]}));
    assert_eq!(w["violation"]["message"], "y is small", "{w}");
    assert!(c.shutdown().success());
}

#[test]
fn latency_of_diagnostics_and_hover_over_the_pipes() {
    let dir = tmp("latency");
    let mut c = Client::spawn();
    c.initialize(&dir, json!({"seecer": {"debounceMs": 0}}), json!({}));
    let mut text = String::from("(defvar *n* (sym-int 'n 0 10))\n");
    for i in 0..199 {
        text.push_str(&format!(
            "(defun f{i} (x)\n  \"Function {i}.\"\n  (let ((y (+ x {i})))\n    (assert (>= y 0) () \"f{i}\")\n    (* y 2)))\n"
        ));
    }
    text.push_str("(f0 *n*)\n");
    let u = c.open(&dir.join("big.lisp"), &text);
    assert_eq!(c.result(&u)["verdict"], "verified");
    let mut worst = Duration::ZERO;
    for v in 2..12 {
        // Break and mend `f99` in turn: an unclosed string is a syntax error.
        let t0 = std::time::Instant::now();
        let ins = if v % 2 == 0 { "(x" } else { "" };
        let r = if v % 2 == 0 { range(500, 0, 500, 0) } else { range(500, 0, 500, 2) };
        c.change(&u, v, Some(r), ins);
        let note = c.wait_note(Duration::from_secs(10), |n| {
            n["method"] == "textDocument/publishDiagnostics"
                && n["params"]["uri"] == json!(u)
                && n["params"]["version"] == v
        });
        assert!(note.is_some(), "no diagnostics for version {v}");
        worst = worst.max(t0.elapsed());
    }
    assert_eq!(c.result(&u)["verdict"], "verified");
    let t0 = std::time::Instant::now();
    let h =
        c.request("textDocument/hover", json!({"textDocument": {"uri": u}, "position": {"line": 996, "character": 2}}));
    let hover = t0.elapsed();
    assert!(h["contents"]["value"].as_str().unwrap().contains("(defun f0 (x))"));
    eprintln!("latency: edit → diagnostics worst of 10: {worst:?}; hover after verification: {hover:?}");
    assert!(worst < Duration::from_millis(500), "{worst:?}");
    assert!(c.shutdown().success());
}

#[test]
fn progress_tokens_and_status_notifications_accompany_a_verification() {
    let dir = tmp("progress");
    let mut c = Client::spawn();
    c.initialize(&dir, json!({"seecer": {"debounceMs": 0}}), json!({"window": {"workDoneProgress": true}}));
    let u = c.open(&dir.join("p.lisp"), "(defvar *x* (sym-int 'x 0 3))\n(assert (<= *x* 3))\n");
    assert_eq!(c.result(&u)["verdict"], "verified");
    c.settle(Duration::from_millis(300));
    let notes = c.notes.clone();
    let begin = notes.iter().find(|n| n["method"] == "$/progress" && n["params"]["value"]["kind"] == "begin");
    let begin = begin.expect("a progress begin");
    assert_eq!(begin["params"]["value"]["title"], "Verifying p.lisp");
    let token = begin["params"]["token"].clone();
    let end = notes.iter().find(|n| {
        n["method"] == "$/progress" && n["params"]["token"] == token && n["params"]["value"]["kind"] == "end"
    });
    assert!(end.is_some(), "no progress end");
    let st = notes.iter().find(|n| n["method"] == "seecer/status" && n["params"]["state"] == "verified");
    let st = st.expect("a verified status");
    assert_eq!(st["params"]["uri"], json!(u));
    assert!(st["params"]["message"].as_str().unwrap().starts_with("p.lisp: verified, "));
    assert!(c.shutdown().success());
}

#[test]
fn a_new_max_paths_applies_and_let_files_are_entries_and_vacuity_warns() {
    let dir = tmp("config");
    let mut c = Client::spawn();
    c.initialize(&dir, json!({"seecer": {"debounceMs": 0}}), json!({}));
    // A file whose only non-definition is a top-level `let` (the tests/cpl shape) is an entry.
    let path = dir.join("l.lisp");
    let text = "(defun f (x) (* 2 x))\n(let ((a (sym-int 'a 0 3)) (b (sym-int 'b 0 3)))\n  (if (< a b) (assert (< (f a) 8)) (assert (<= b 3))))\n";
    let u = c.open(&path, text);
    let r = c.result(&u);
    assert_eq!(r["verdict"], "verified", "{r}");
    let all = r["paths"].as_u64().unwrap();
    assert!(all >= 2, "{r}");
    // `maxPaths` sent later applies: the next result is cut at one path.
    c.notify("workspace/didChangeConfiguration", json!({"settings": {"seecer": {"maxPaths": 1, "debounceMs": 0}}}));
    c.settle(Duration::from_millis(200));
    let r = c.result(&u);
    assert_eq!(r["verdict"], "unknown", "{r}");
    assert_eq!(r["paths"], 1, "{r}");
    // A configuration without a seecer section (eglot's `{}`) changes nothing.
    c.notify("workspace/didChangeConfiguration", json!({"settings": {}}));
    c.settle(Duration::from_millis(200));
    assert_eq!(c.result(&u)["paths"], 1);
    // Each configuration is the client's whole: `maxPaths` left out is the default again
    // (no bound), not the 1 sent before.
    c.notify("workspace/didChangeConfiguration", json!({"settings": {"seecer": {"debounceMs": 0}}}));
    c.settle(Duration::from_millis(200));
    let r = c.result(&u);
    assert_eq!(r["verdict"], "verified", "{r}");
    assert_eq!(r["paths"].as_u64(), Some(all), "{r}");
    // `seecer.toml` takes precedence over the client's settings, whichever they are.
    std::fs::write(
        dir.join("seecer.toml"),
        "max-paths = 1
",
    )
    .unwrap();
    let toml_uri = lsp_client::uri(&dir.join("seecer.toml"));
    c.notify("workspace/didChangeWatchedFiles", json!({"changes": [{"uri": toml_uri, "type": 2}]}));
    c.settle(Duration::from_millis(200));
    assert_eq!(c.result(&u)["paths"], 1, "seecer.toml's max-paths");
    c.notify("workspace/didChangeConfiguration", json!({"settings": {"seecer": {"maxPaths": 5, "debounceMs": 0}}}));
    c.settle(Duration::from_millis(200));
    assert_eq!(c.result(&u)["paths"], 1, "seecer.toml's max-paths over the client's");
    std::fs::remove_file(dir.join("seecer.toml")).unwrap();
    c.notify("workspace/didChangeWatchedFiles", json!({"changes": [{"uri": toml_uri, "type": 3}]}));
    c.notify("workspace/didChangeConfiguration", json!({"settings": {"seecer": {"maxPaths": null, "debounceMs": 0}}}));
    c.settle(Duration::from_millis(200));
    assert_eq!(c.result(&u)["paths"].as_u64(), Some(all));
    // Every path pruned by an assumption: verified vacuously, a Warning on the first form.
    let vpath = dir.join("v.lisp");
    let vu = c.open(&vpath, "\n(defvar *x* (sym-int 'x 0 3))\n(assume (> *x* 5))\n(assert nil)\n");
    let r = c.result(&vu);
    assert_eq!(r["verdict"], "verified", "{r}");
    assert_eq!(r["vacuous"], true, "{r}");
    let d = c.latest_diags(&vu);
    let w = d.iter().find(|x| x["message"].as_str().unwrap().contains("verified vacuously")).cloned();
    let w = w.unwrap_or_else(|| panic!("no vacuity warning in {d:?}"));
    assert_eq!(w["severity"], 2);
    assert_eq!(w["range"]["start"]["line"], 1);
    // Not for a plan verified with paths that finish.
    assert!(!c.latest_diags(&u).iter().any(|x| x["message"].as_str().unwrap().contains("vacuously")));
    assert!(c.shutdown().success());
}

#[test]
fn load_is_confined_as_the_cli_confines_it() {
    let dir = tmp("confine");
    let out = tmp("confine-outside");
    std::fs::write(out.join("x.lisp"), "(defun g () 1)\n").unwrap();
    let link = dir.join("link.lisp");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(out.join("x.lisp"), &link).unwrap();
    let mut c = Client::spawn();
    c.initialize(&dir, json!({"seecer": {"debounceMs": 0}}), json!({}));
    let u = c.open(&dir.join("p.lisp"), "(load \"link.lisp\")\n(assert (= (g) 1))\n");
    let r = c.result(&u);
    assert_eq!(r["verdict"], "error", "{r}");
    let d = c.latest_diags(&u);
    assert!(
        d.iter().any(|x| x["severity"] == 1
            && x["range"]["start"]["line"] == 0
            && x["message"].as_str().unwrap().contains("outside the project root")),
        "{d:?}"
    );
    assert!(c.shutdown().success());
}

#[test]
fn every_plan_of_the_sbcl_suite_is_an_entry() {
    let dir = repo("tests/cpl");
    let mut c = Client::spawn();
    c.initialize(&dir, json!({"seecer": {"debounceMs": 0, "timeoutSeconds": 30}}), json!({}));
    let mut plans: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "lisp") && !p.to_string_lossy().ends_with("_helper.lisp"))
        .collect();
    plans.sort();
    assert!(plans.len() > 50);
    for p in &plans {
        let u = c.open(p, &std::fs::read_to_string(p).unwrap());
        let r = c.result(&u);
        assert_ne!(r["verdict"], "off", "{}: {r}", p.display());
        c.notify("textDocument/didClose", json!({"textDocument": {"uri": u}}));
    }
    assert!(c.shutdown().success());
}

/// A `seecer/status` notification for `uri` in `state` at `version`.
fn status_is<'a>(uri: &'a str, state: &'static str, version: i64) -> impl Fn(&Value) -> bool + 'a {
    move |n: &Value| {
        n["method"] == "seecer/status"
            && n["params"]["uri"] == uri
            && n["params"]["state"] == state
            && n["params"]["version"] == version
    }
}

#[test]
fn plans_that_do_not_compile_say_so_in_the_status_and_at_the_load_of_a_broken_model() {
    let dir = tmp("errstatus");
    std::fs::write(dir.join("model.lisp"), "(defun f () 2\n").unwrap();
    let mut c = Client::spawn();
    c.initialize(&dir, json!({"seecer": {"debounceMs": 0}}), json!({}));
    // A plan that verifies, then stops parsing (editor7 F8): the status must not stay `verified`.
    let u = c.open(&dir.join("good.lisp"), "(assert (= 1 1))\n");
    assert!(c.wait_note(Duration::from_secs(30), status_is(&u, "verified", 1)).is_some());
    c.change(&u, 2, None, "(assert (= 1 1)))\n");
    assert!(c.wait_note(Duration::from_secs(10), status_is(&u, "error", 2)).is_some());
    // Fixed again (an undo): the text compiles to the program already verified, so no run
    // starts, but the status must leave `error` (editor8 G1).
    c.change(&u, 3, None, "(assert (= 1 1))\n");
    assert!(c.wait_note(Duration::from_secs(10), status_is(&u, "verified", 3)).is_some());
    // Emptied: no longer an entry, shown as `off` rather than the last verdict.
    c.change(&u, 4, None, "; nothing yet\n");
    assert!(c.wait_note(Duration::from_secs(10), status_is(&u, "off", 4)).is_some());
    // A plan whose model does not parse (editor7 F3): an error status from the start, and an
    // Error at its `load`, since editors do not show diagnostics of files they do not visit.
    let pu = c.open(&dir.join("plan.lisp"), "(load \"model.lisp\")\n(assert (= (f) 2))\n");
    assert!(c.wait_note(Duration::from_secs(10), status_is(&pu, "error", 1)).is_some());
    assert_eq!(c.result(&pu)["verdict"], "error");
    let d = c.latest_diags(&pu);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0]["severity"], 1);
    assert_eq!(d[0]["range"], range(0, 0, 0, 19));
    let m = d[0]["message"].as_str().unwrap();
    assert!(m.starts_with("model.lisp does not compile: unclosed") && m.ends_with("at 1:1"), "{m}");
    // Fixed in an open buffer: the plan's error goes, the status follows.
    let mu = c.open(&dir.join("model.lisp"), "(defun f () 2)\n");
    assert!(c.wait_note(Duration::from_secs(30), status_is(&pu, "verified", 1)).is_some());
    assert!(c.latest_diags(&pu).is_empty());
    c.change(&mu, 2, None, "(defun f () 2\n");
    assert!(c.wait_note(Duration::from_secs(10), status_is(&pu, "error", 1)).is_some());
    assert!(c.shutdown().success());
}

#[test]
fn documents_that_are_no_local_files_get_diagnostics_at_their_own_uri() {
    let dir = tmp("untitled");
    let mut c = Client::spawn();
    c.initialize(&dir, json!({"seecer": {"debounceMs": 0}}), json!({}));
    // VS Code's unsaved documents, another scheme, and a file on another host (editor7 F4).
    for u in ["untitled:Untitled-1", "inmemory://model/1", "file://host/x.lisp"] {
        c.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": u, "languageId": "commonlisp", "version": 1, "text": "(assert (= 1 2))\n"}}),
        );
        let r = c.result(u);
        assert_eq!((r["uri"].as_str(), r["verdict"].as_str()), (Some(u), Some("violated")), "{r}");
        let d = c.latest_diags(u);
        assert_eq!(d.len(), 1, "{u}: {d:?}");
    }
    for aliased in ["file:///1", "file:///x.lisp", "Untitled-1"] {
        assert!(!c.diags.contains_key(aliased), "published for {aliased}");
    }
    assert!(c.shutdown().success());
}

/// editor7 F9 and F11: a message without a usable id is answered with `id: null` (-32700 for
/// what is not JSON, -32600 for JSON that is no request), and after a badly framed message
/// the next well-formed ones are read (the reader resynchronises at the next
/// `Content-Length:`, wherever it starts). Before, none of these got an answer and ids
/// 102–106 were lost; the server stays up throughout.
#[test]
fn messages_without_a_usable_id_are_answered_and_framing_resynchronises() {
    let dir = tmp("resync");
    let mut c = Client::spawn();
    c.initialize(&dir, json!({}), json!({}));
    let bodies: [&[u8]; 7] = [
        b"{\"jsonrpc\":\"2.0\",\"id\":5,\"method\":\"x\"",
        b"[]",
        b"null",
        b"42",
        br#"{"jsonrpc":"2.0","id":null,"method":"textDocument/hover"}"#,
        br#"{"jsonrpc":"2.0","id":{"a":1},"method":"textDocument/hover"}"#,
        br#"{"jsonrpc":"2.0","id":1e400,"method":"textDocument/hover"}"#,
    ];
    for b in bodies {
        c.send_raw(format!("Content-Length: {}\r\n\r\n", b.len()).as_bytes());
        c.send_raw(b);
    }
    let id = c.send_request("seecer/noSuchMethod", json!({}));
    assert_eq!(c.response(id, Duration::from_secs(10))["error"]["code"], -32601);
    let codes: Vec<i64> = c
        .unmatched
        .iter()
        .inspect(|r| assert_eq!(r["id"], Value::Null, "{r}"))
        .map(|r| r["error"]["code"].as_i64().unwrap_or(0))
        .collect();
    assert_eq!(codes, vec![-32700, -32600, -32600, -32600, -32600, -32600, -32700]);
    // Badly framed requests, each followed by a good one: every good one is answered.
    let req = |id: i64| {
        serde_json::to_vec(&json!({"jsonrpc": "2.0", "id": id, "method": "seecer/documentText", "params": {"textDocument": {"uri": "file:///nope.lisp"}}})).unwrap()
    };
    let mut next = 100;
    let lens: [fn(usize) -> String; 4] =
        [|n| (n - 5).to_string(), |n| (n + 10).to_string(), |_| "many".to_string(), |_| (300usize << 20).to_string()];
    for len in lens {
        let bad = req(next);
        c.send_raw(format!("Content-Length: {}\r\n\r\n", len(bad.len())).as_bytes());
        c.send_raw(&bad);
        for k in 1..=2 {
            c.send_raw(&frame(&serde_json::from_slice::<Value>(&req(next + k)).unwrap()));
        }
        for k in 1..=2 {
            let r = c.response(next + k, Duration::from_secs(10));
            assert!(r["error"]["message"].as_str().is_some_and(|m| m.contains("unknown document")), "{r}");
        }
        next += 10;
    }
    let s = c.request("textDocument/documentSymbol", json!({"textDocument": {"uri": "file:///nope.lisp"}}));
    assert!(s.is_array());
    assert!(c.shutdown().success());
}
