//! A guard in front of the JSON-RPC reader. tower-lsp-server's framed reader ends the whole
//! stream at the first message it cannot decode, so one malformed message would stop the
//! server. This thread reads stdin, frames messages itself, and passes on only well-formed
//! ones. What tower cannot answer itself is answered here, as JSON-RPC 2.0 asks, with
//! `id: null` (editor7 F9): a body that is not JSON gets `-32700 Parse error`, one that is JSON
//! but no request (`[]`, `null`, `42`, an id that is `null`, an object or no integer) gets
//! `-32600 Invalid Request`. An invalid request with a usable id becomes
//! `seecer/invalidRequest` with that id (tower answers -32600). A notification with bad
//! params and a response with a bad id are dropped with a log line.
//!
//! Framing resynchronises at the next `Content-Length:` wherever it starts (editor7 F11): a
//! body shorter than its header says ends where the next header begins, the rest of a body
//! longer than its header says is skipped up to the next header, and a Content-Length that is
//! not a number or above [`MAX_MESSAGE`] is logged and skips nothing but its own header.

use serde_json::{json, Value};
use std::io::Read;
use tokio::io::AsyncWriteExt;
use tokio::sync::mpsc::UnboundedSender;

/// The largest message accepted (a 10 MB file in `didOpen` is well within it).
const MAX_MESSAGE: usize = 256 << 20;

/// The header every message starts with (matched without regard to case).
const HEADER: &[u8] = b"content-length:";

/// How long the header block of one message may be.
const MAX_HEADER: usize = 64 << 10;

/// What becomes of one message body.
#[derive(Debug, PartialEq)]
pub enum Cleaned {
    /// Passed on to tower-lsp-server.
    Forward(Value),
    /// Answered here (an error response with `id: null`).
    Reply(Value),
    /// Dropped, with why (logged).
    Drop(String),
}

/// A JSON-RPC error response to a message whose id could not be told.
fn error_reply(code: i64, message: String) -> Cleaned {
    Cleaned::Reply(json!({"jsonrpc": "2.0", "id": null, "error": {"code": code, "message": message}}))
}

/// The error response to a body that is not JSON.
fn parse_error(why: &str) -> Cleaned {
    error_reply(-32700, format!("Parse error: {why}"))
}

pub fn clean(body: &[u8]) -> Cleaned {
    let v: Value = match serde_json::from_slice(body) {
        Ok(v) => v,
        Err(e) => return parse_error(&e.to_string()),
    };
    // tower-lsp-server decodes an id as i64 or string and ends the stream on anything else
    // (1.5, 1.0, 1e3, -0, 2^63): such ids are invalid here, for requests and responses.
    let id_ok = |id: &Value| id.as_i64().is_some() || id.is_string();
    let invalid = |v: &Value, why: &str| match v.get("id").filter(|i| id_ok(i)) {
        Some(id) => Cleaned::Forward(
            json!({"jsonrpc": "2.0", "id": id, "method": "seecer/invalidRequest", "params": {"message": why}}),
        ),
        None => error_reply(-32600, format!("Invalid Request: {why}")),
    };
    let Some(o) = v.as_object() else {
        let why = if v.is_array() { "batches are not supported" } else { "not a JSON-RPC object" };
        return invalid(&v, why);
    };
    match o.get("method") {
        Some(Value::String(m)) => {
            // tower-lsp-server drops every `$/` message; LSP asks a `$/` *request* to be
            // answered MethodNotFound (only `$/` notifications may be ignored).
            if let (true, Some(id)) = (m.starts_with("$/") && m != "$/cancelRequest", o.get("id").filter(|i| id_ok(i)))
            {
                return Cleaned::Forward(
                    json!({"jsonrpc": "2.0", "id": id, "method": "seecer/methodNotFound", "params": {"message": m}}),
                );
            }
            let mut out = json!({"jsonrpc": "2.0", "method": m});
            match o.get("id") {
                None => {}
                Some(id) if id_ok(id) => out["id"] = id.clone(),
                Some(Value::Null) => return invalid(&v, "a request id may not be null"),
                Some(_) => return invalid(&v, "a request id is a string or an integer"),
            }
            match o.get("params") {
                None | Some(Value::Null) => {}
                Some(p @ (Value::Object(_) | Value::Array(_))) => out["params"] = p.clone(),
                // A notification is never answered, not even with an error.
                Some(_) if o.get("id").is_none() => {
                    return Cleaned::Drop(format!("the params of notification {m} are not an object or an array"))
                }
                Some(_) => return invalid(&v, "params must be an object or an array"),
            }
            Cleaned::Forward(out)
        }
        Some(_) => invalid(&v, "method must be a string"),
        None if o.contains_key("result") || o.contains_key("error") => match o.get("id") {
            Some(id) if id_ok(id) || id.is_null() => Cleaned::Forward(v),
            _ => Cleaned::Drop("a response with a bad id".into()),
        },
        None => invalid(&v, "neither a request nor a response"),
    }
}

/// `message` framed as LSP frames it.
pub fn frame(message: &Value) -> Vec<u8> {
    let text = message.to_string();
    format!("Content-Length: {}\r\n\r\n{text}", text.len()).into_bytes()
}

/// Where `needle` (lower case) first occurs in `hay`, without regard to ASCII case.
fn find_ci(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w.eq_ignore_ascii_case(needle))
}

/// The end of the header block starting at 0 of `b` (just past its empty line), if it is in `b`.
fn header_end(b: &[u8]) -> Option<usize> {
    let nl = |i: usize| b[i] == b'\n';
    (0..b.len()).find_map(|i| {
        if !nl(i) {
            return None;
        }
        match b.get(i + 1..) {
            Some([b'\n', ..]) => Some(i + 2),
            Some([b'\r', b'\n', ..]) => Some(i + 3),
            _ => None,
        }
    })
}

/// What the framer makes of the input: messages and the input's faults, in order.
#[derive(Debug, PartialEq)]
pub enum Frame {
    /// A body, as its header framed it (or cut at the next header: see [`Framer::next`]).
    Body(Vec<u8>),
    /// A framing fault: logged, and the framer resynchronised.
    Fault(String),
}

/// Frames messages from a byte stream, resynchronising at the next `Content-Length:`.
pub struct Framer<R> {
    input: R,
    buf: Vec<u8>,
}

impl<R: Read> Framer<R> {
    pub fn new(input: R) -> Framer<R> {
        Framer { input, buf: Vec::new() }
    }

    /// Reads more input; false at its end (or an error reading it).
    fn fill(&mut self) -> bool {
        let mut chunk = vec![0u8; 64 << 10];
        loop {
            match self.input.read(&mut chunk) {
                Ok(0) => return false,
                Ok(n) => {
                    self.buf.extend_from_slice(&chunk[..n]);
                    return true;
                }
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(_) => return false,
            }
        }
    }

    /// The next message body or fault; `None` at the end of the input.
    pub fn next(&mut self) -> Option<Frame> {
        // The next header, wherever it starts (bytes before it are no message).
        let mut scanned = 0;
        let start = loop {
            if let Some(i) = find_ci(&self.buf[scanned..], HEADER) {
                break scanned + i;
            }
            scanned = self.buf.len().saturating_sub(HEADER.len() - 1);
            if scanned > MAX_HEADER {
                let skipped: Vec<u8> = self.buf.drain(..scanned).collect();
                scanned = 0;
                if skipped.iter().any(|b| !b.is_ascii_whitespace()) {
                    return Some(Frame::Fault(format!("skipped {} bytes that are no message", skipped.len())));
                }
            }
            if !self.fill() {
                return None;
            }
        };
        let skipped: Vec<u8> = self.buf.drain(..start).collect();
        // Header lines before Content-Length (Content-Type) are no fault; a body's leftovers are.
        if skipped.contains(&b'{') || skipped.contains(&b'}') {
            return Some(Frame::Fault(format!("skipped {} bytes that are no message", skipped.len())));
        }
        let end = loop {
            if let Some(e) = header_end(&self.buf) {
                break e;
            }
            if self.buf.len() > MAX_HEADER {
                self.buf.drain(..HEADER.len());
                return Some(Frame::Fault("a message header longer than 64 KiB (skipped)".into()));
            }
            if !self.fill() {
                return None;
            }
        };
        let line_end = self.buf[..end].iter().position(|&b| b == b'\n' || b == b'\r').unwrap_or(end);
        let value = String::from_utf8_lossy(&self.buf[HEADER.len()..line_end]).trim().to_string();
        // A bad header skips only itself: the next header may follow on its line.
        let n = match value.parse::<usize>() {
            Ok(n) if n <= MAX_MESSAGE => n,
            Ok(n) => {
                self.buf.drain(..HEADER.len());
                return Some(Frame::Fault(format!(
                    "a message of {n} bytes (the limit is {MAX_MESSAGE}): skipped to the next header"
                )));
            }
            Err(_) => {
                self.buf.drain(..HEADER.len());
                return Some(Frame::Fault(format!("bad Content-Length `{value}`: skipped to the next header")));
            }
        };
        self.buf.drain(..end);
        // The body; a header inside it before its end starts the next message if what comes
        // before that header is a whole JSON value (a Content-Length longer than the message,
        // F11), so a client that waits for the answer is not left waiting for bytes that
        // never come. A header inside a JSON string leaves no whole value before it.
        let mut scanned = 0;
        while self.buf.len() < n {
            while let Some(q) = find_ci(&self.buf[scanned..], HEADER).map(|q| scanned + q) {
                if serde_json::from_slice::<serde::de::IgnoredAny>(&self.buf[..q]).is_ok() {
                    return Some(Frame::Body(self.buf.drain(..q).collect()));
                }
                scanned = q + 1;
            }
            scanned = scanned.max(self.buf.len().saturating_sub(HEADER.len() - 1));
            if !self.fill() {
                return None;
            }
        }
        // A body that is no JSON but holds a header after a whole JSON value ran on past
        // its message: it ends there.
        if serde_json::from_slice::<serde::de::IgnoredAny>(&self.buf[..n]).is_err() {
            // A header starting inside the body may end past it.
            let reach = self.buf.len().min(n + HEADER.len() - 1);
            let mut from = 0;
            while let Some(q) = find_ci(&self.buf[from..reach], HEADER).map(|q| from + q) {
                if serde_json::from_slice::<serde::de::IgnoredAny>(&self.buf[..q]).is_ok() {
                    return Some(Frame::Body(self.buf.drain(..q).collect()));
                }
                from = q + 1;
            }
        }
        Some(Frame::Body(self.buf.drain(..n).collect()))
    }
}

/// A `window/logMessage` warning (what the client shows for a message ignored here).
fn log_message(m: &str) -> Value {
    json!({"jsonrpc": "2.0", "method": "window/logMessage", "params": {"type": 2, "message": m}})
}

/// Reads framed messages from `input` and writes clean ones to `out` (tower's input), and
/// the answers given here to `replies` (the client's output, [`super::output`]), until
/// either ends.
pub fn pump(
    input: impl Read,
    out: tokio::io::DuplexStream,
    rt: tokio::runtime::Handle,
    replies: UnboundedSender<Vec<u8>>,
) {
    let mut framer = Framer::new(input);
    let mut out = out;
    while let Some(f) = framer.next() {
        let body = match f {
            Frame::Body(b) => b,
            Frame::Fault(m) => {
                super::log::log(&m);
                let _ = replies.send(frame(&log_message(&format!("malformed input: {m}"))));
                continue;
            }
        };
        match clean(&body) {
            Cleaned::Forward(msg) => {
                if rt.block_on(out.write_all(&frame(&msg))).is_err() {
                    return;
                }
            }
            Cleaned::Reply(r) => {
                let m =
                    format!("malformed JSON-RPC message answered: {}", r["error"]["message"].as_str().unwrap_or("?"));
                super::log::log(&m);
                let _ = replies.send(frame(&log_message(&m)));
                if replies.send(frame(&r)).is_err() {
                    return;
                }
            }
            Cleaned::Drop(why) => {
                let m = format!("malformed JSON-RPC message ignored: {why}");
                super::log::log(&m);
                let _ = replies.send(frame(&log_message(&m)));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{clean, frame, Cleaned, Frame, Framer};
    use serde_json::{json, Value};

    fn forwarded(body: &[u8]) -> Value {
        match clean(body) {
            Cleaned::Forward(v) => v,
            other => panic!("{}: {other:?}", String::from_utf8_lossy(body)),
        }
    }

    /// The error code of the reply given here, with `id: null`.
    fn replied(body: &[u8]) -> i64 {
        match clean(body) {
            Cleaned::Reply(v) => {
                assert_eq!(v["id"], Value::Null, "{v}");
                assert_eq!(v["jsonrpc"], "2.0");
                v["error"]["code"].as_i64().expect("a code")
            }
            other => panic!("{}: {other:?}", String::from_utf8_lossy(body)),
        }
    }

    #[test]
    fn malformed_messages_become_harmless_ones() {
        let r = forwarded(br#"{"jsonrpc":"2.0","id":7,"method":"x","params":3}"#);
        assert_eq!(
            r,
            json!({"jsonrpc":"2.0","id":7,"method":"seecer/invalidRequest","params":{"message":"params must be an object or an array"}})
        );
        let ok = forwarded(br#"{"jsonrpc":"2.0","id":"a","method":"m","params":{"p":1}}"#);
        assert_eq!(ok, json!({"jsonrpc":"2.0","id":"a","method":"m","params":{"p":1}}));
        assert_eq!(forwarded(br#"{"jsonrpc":"2.0","id":1,"result":null}"#)["result"], json!(null));
        assert_eq!(forwarded(br#"{"jsonrpc":"2.0","id":2,"method":"$/foo"}"#)["method"], "seecer/methodNotFound");
        assert_eq!(forwarded(br#"{"jsonrpc":"2.0","method":"$/foo"}"#)["method"], "$/foo");
        assert!(matches!(clean(br#"{"jsonrpc":"2.0","method":"n","params":3}"#), Cleaned::Drop(_)));
    }

    /// editor7 F9: JSON-RPC 2.0 answers what has no usable id with `id: null`.
    #[test]
    fn what_tower_cannot_answer_is_answered_with_a_null_id() {
        assert_eq!(replied(b"{nope"), -32700);
        assert_eq!(replied(br#"{"jsonrpc":"2.0","id":1,"method":"initialize","par"#), -32700);
        for body in [
            "[]",
            "[1,2]",
            "null",
            "42",
            r#""text""#,
            r#"{"jsonrpc":"2.0","id":null,"method":"m"}"#,
            r#"{"jsonrpc":"2.0","id":{"a":1},"method":"m"}"#,
            r#"{"jsonrpc":"2.0","id":true,"method":"m"}"#,
            r#"{"jsonrpc":"2.0","id":1.5,"method":"m"}"#,
            r#"{"jsonrpc":"2.0","id":null,"method":3}"#,
            r#"{"jsonrpc":"2.0"}"#,
        ] {
            assert_eq!(replied(body.as_bytes()), -32600, "{body}");
        }
        // serde_json reads no number past f64: 1e400 is answered as a parse error.
        assert_eq!(replied(br#"{"jsonrpc":"2.0","id":1e400,"method":"m"}"#), -32700);
    }

    #[test]
    fn ids_tower_cannot_decode_never_reach_it() {
        for id in ["1.5", "1.0", "1e3", "-0", "9223372036854775808", "-9223372036854775809", "18446744073709551615"] {
            let req = format!(r#"{{"jsonrpc":"2.0","id":{id},"method":"initialize","params":{{}}}}"#);
            assert_eq!(replied(req.as_bytes()), -32600, "{id}");
            let resp = format!(r#"{{"jsonrpc":"2.0","id":{id},"result":null}}"#);
            assert!(matches!(clean(resp.as_bytes()), Cleaned::Drop(_)), "{id}");
        }
        for id in ["9223372036854775807", "-9223372036854775808", "2147483648", r#""""#] {
            let req = format!(r#"{{"jsonrpc":"2.0","id":{id},"method":"m"}}"#);
            assert_eq!(forwarded(req.as_bytes())["method"], "m", "{id}");
        }
    }

    fn msg(id: i64) -> Vec<u8> {
        frame(&json!({"jsonrpc": "2.0", "id": id, "method": "m", "params": {"x": "Content-Length: 3"}}))
    }

    /// The bodies (as ids) the framer finds in `input`, and how many faults it logged.
    fn framed(input: Vec<u8>) -> (Vec<Option<i64>>, usize) {
        let mut f = Framer::new(std::io::Cursor::new(input));
        let (mut ids, mut faults) = (Vec::new(), 0);
        let mut n = 0;
        while let Some(x) = f.next() {
            n += 1;
            assert!(n < 1000, "the framer loops");
            match x {
                Frame::Body(b) => ids.push(serde_json::from_slice::<Value>(&b).ok().and_then(|v| v["id"].as_i64())),
                Frame::Fault(_) => faults += 1,
            }
        }
        (ids, faults)
    }

    /// editor7 F11: after one badly framed message the next well-formed ones are read.
    #[test]
    fn framing_resynchronises_at_the_next_header() {
        let body = |id: i64| {
            let m = msg(id);
            let at = m.windows(4).position(|w| w == b"\r\n\r\n").unwrap() + 4;
            m[at..].to_vec()
        };
        let with_length = |id: i64, len: String| {
            let mut m = format!("Content-Length: {len}\r\n\r\n").into_bytes();
            m.extend(body(id));
            m
        };
        let good = msg(1);
        assert_eq!(framed(good.clone()), (vec![Some(1)], 0));
        // Content-Type first, lower-case header, `\n` line ends: all one message each.
        let mut v = b"Content-Type: application/vscode-jsonrpc; charset=utf-8\r\n".to_vec();
        v.extend(msg(1));
        v.extend(
            String::from_utf8(msg(2))
                .unwrap()
                .replace("Content-Length", "content-length")
                .replace("\r\n", "\n")
                .into_bytes(),
        );
        assert_eq!(framed(v), (vec![Some(1), Some(2)], 0));
        for bad in [
            with_length(7, format!("{}", body(7).len() - 5)),
            with_length(7, format!("{}", body(7).len() + 10)),
            with_length(7, "abc".into()),
            with_length(7, format!("{}", (256usize << 20) + 1)),
            with_length(7, "".into()),
        ] {
            let mut input = bad.clone();
            for id in 2..6 {
                input.extend(msg(id));
            }
            let (ids, _) = framed(input);
            let tail: Vec<Option<i64>> =
                ids.iter().copied().filter(|i| *i != Some(7)).skip_while(|i| i.is_none()).collect();
            assert_eq!(tail, vec![Some(2), Some(3), Some(4), Some(5)], "{}: {ids:?}", String::from_utf8_lossy(&bad));
        }
        // Too long by more than what follows: the message and the next are read, without
        // waiting for bytes that never come (here: the end of the input).
        let mut input = with_length(8, format!("{}", body(8).len() + 1000));
        input.extend(msg(9));
        assert_eq!(framed(input), (vec![Some(8), Some(9)], 0));
    }
}
