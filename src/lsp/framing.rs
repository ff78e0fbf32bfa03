//! A guard in front of the JSON-RPC reader. tower-lsp-server's framed reader ends the whole
//! stream at the first message it cannot decode, so one malformed message would stop the
//! server. This thread reads stdin, frames messages itself, and passes on only well-formed
//! ones: a body that is not JSON becomes a `seecer/parseError` notification (logged), an
//! invalid request with an id becomes `seecer/invalidRequest` with that id (answered
//! -32600). Oversized or headerless input is skipped with a log line.

use serde_json::{json, Value};
use std::io::{BufRead, Read};
use tokio::io::AsyncWriteExt;

/// The largest message accepted (a 10 MB file in `didOpen` is well within it).
const MAX_MESSAGE: usize = 256 << 20;

fn clean(body: &[u8]) -> Value {
    let v: Value = match serde_json::from_slice(body) {
        Ok(v) => v,
        Err(e) => return json!({"jsonrpc": "2.0", "method": "seecer/parseError", "params": {"message": e.to_string()}}),
    };
    // tower-lsp-server decodes an id as i64 or string and ends the stream on anything else
    // (1.5, 1.0, 1e3, -0, 2^63): such ids are invalid here, for requests and responses.
    let id_ok = |id: &Value| id.as_i64().is_some() || id.is_string();
    let invalid = |v: &Value, why: &str| match v.get("id").filter(|i| id_ok(i)) {
        Some(id) => json!({"jsonrpc": "2.0", "id": id, "method": "seecer/invalidRequest", "params": {"message": why}}),
        None => json!({"jsonrpc": "2.0", "method": "seecer/parseError", "params": {"message": why}}),
    };
    let Some(o) = v.as_object() else { return invalid(&v, "not a JSON-RPC object") };
    match o.get("method") {
        Some(Value::String(m)) => {
            // tower-lsp-server drops every `$/` message; LSP asks a `$/` *request* to be
            // answered MethodNotFound (only `$/` notifications may be ignored).
            if let (true, Some(id)) = (m.starts_with("$/") && m != "$/cancelRequest", o.get("id").filter(|i| id_ok(i)))
            {
                return json!({"jsonrpc": "2.0", "id": id, "method": "seecer/methodNotFound", "params": {"message": m}});
            }
            let mut out = json!({"jsonrpc": "2.0", "method": m});
            match o.get("id") {
                None => {}
                Some(id) if id_ok(id) => out["id"] = id.clone(),
                Some(Value::Null) => return invalid(&v, "a request id may not be null"),
                Some(_) => return invalid(&v, "bad request id"),
            }
            match o.get("params") {
                None | Some(Value::Null) => {}
                Some(p @ (Value::Object(_) | Value::Array(_))) => out["params"] = p.clone(),
                Some(_) => return invalid(&v, "params must be an object or an array"),
            }
            out
        }
        Some(_) => invalid(&v, "method must be a string"),
        None if o.contains_key("result") || o.contains_key("error") => match o.get("id") {
            Some(id) if id_ok(id) || id.is_null() => v,
            _ => {
                json!({"jsonrpc": "2.0", "method": "seecer/parseError", "params": {"message": "a response with a bad id (dropped)"}})
            }
        },
        None => invalid(&v, "neither a request nor a response"),
    }
}

/// Reads framed messages from `input` and writes clean ones to `out`, until either ends.
pub fn pump(input: impl Read, out: tokio::io::DuplexStream, rt: tokio::runtime::Handle) {
    let mut r = std::io::BufReader::new(input);
    let mut out = out;
    loop {
        let mut len: Option<usize> = None;
        let mut header_bytes = 0usize;
        loop {
            let mut line = String::new();
            match (&mut r).take(64 << 10).read_line(&mut line) {
                Ok(0) | Err(_) => return,
                Ok(n) => header_bytes += n,
            }
            let l = line.trim();
            if l.is_empty() {
                if len.is_some() || header_bytes > 1 << 20 {
                    break;
                }
                continue;
            }
            if let Some((k, v)) = l.split_once(':') {
                if k.trim().eq_ignore_ascii_case("content-length") {
                    len = v.trim().parse().ok();
                    if len.is_none() {
                        super::log::log(&format!("bad Content-Length header `{l}`"));
                    }
                }
            }
        }
        let Some(n) = len else { continue };
        if n > MAX_MESSAGE {
            super::log::log(&format!("skipped a message of {n} bytes (the limit is {MAX_MESSAGE})"));
            if std::io::copy(&mut (&mut r).take(n as u64), &mut std::io::sink()).is_err() {
                return;
            }
            continue;
        }
        let mut body = vec![0; n];
        if r.read_exact(&mut body).is_err() {
            return;
        }
        let msg = clean(&body);
        let text = msg.to_string();
        let frame = format!("Content-Length: {}\r\n\r\n{text}", text.len());
        if rt.block_on(out.write_all(frame.as_bytes())).is_err() {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::clean;
    use serde_json::json;

    #[test]
    fn malformed_messages_become_harmless_ones() {
        assert_eq!(clean(b"{nope")["method"], "seecer/parseError");
        assert_eq!(clean(b"[1,2]")["method"], "seecer/parseError");
        let r = clean(br#"{"jsonrpc":"2.0","id":7,"method":"x","params":3}"#);
        assert_eq!(
            r,
            json!({"jsonrpc":"2.0","id":7,"method":"seecer/invalidRequest","params":{"message":"params must be an object or an array"}})
        );
        let ok = clean(br#"{"jsonrpc":"2.0","id":"a","method":"m","params":{"p":1}}"#);
        assert_eq!(ok, json!({"jsonrpc":"2.0","id":"a","method":"m","params":{"p":1}}));
        assert_eq!(clean(br#"{"jsonrpc":"2.0","id":1,"result":null}"#)["result"], json!(null));
        assert_eq!(clean(br#"{"jsonrpc":"2.0","id":2,"method":"$/foo"}"#)["method"], "seecer/methodNotFound");
        assert_eq!(clean(br#"{"jsonrpc":"2.0","method":"$/foo"}"#)["method"], "$/foo");
    }

    #[test]
    fn ids_tower_cannot_decode_never_reach_it() {
        for id in ["1.5", "1.0", "1e3", "-0", "9223372036854775808", "-9223372036854775809", "18446744073709551615"] {
            let req = format!(r#"{{"jsonrpc":"2.0","id":{id},"method":"initialize","params":{{}}}}"#);
            let r = clean(req.as_bytes());
            assert!(r.get("id").is_none(), "{id}: {r}");
            let resp = format!(r#"{{"jsonrpc":"2.0","id":{id},"result":null}}"#);
            assert_eq!(clean(resp.as_bytes())["method"], "seecer/parseError", "{id}");
        }
        for id in ["9223372036854775807", "-9223372036854775808", "2147483648", r#""""#] {
            let req = format!(r#"{{"jsonrpc":"2.0","id":{id},"method":"m"}}"#);
            assert_eq!(clean(req.as_bytes())["method"], "m", "{id}");
        }
    }
}
