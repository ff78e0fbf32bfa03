//! The client's settings on the wire (`initializationOptions`, `workspace/didChangeConfiguration`)
//! as the analysis's typed [`Settings`].
//!
//! Each message carries the client's whole configuration (LSP: the notification "carries the
//! settings"), so a key it leaves out takes its default, not the value an earlier message gave
//! it; `seecer.toml` still takes precedence over whatever the client says (the analysis merges
//! it). A message without a seecer section at all (eglot sends `{"settings": {}}` after
//! `initialized` unless `eglot-workspace-configuration` is set) says nothing about seecer and
//! changes nothing.

use crate::analysis::{Settings, VerifyMode};
use serde_json::Value;

/// The keys of the `seecer` object.
const KEYS: &[&str] = &["maxPaths", "timeoutSeconds", "set", "verify", "debounceMs"];

/// The `seecer` section of `v`: `{"seecer": {…}}`, or the object itself if it has a seecer key.
fn section(v: &Value) -> Option<&serde_json::Map<String, Value>> {
    match v.get("seecer") {
        Some(Value::Object(o)) => Some(o),
        Some(_) => None,
        None => v.as_object().filter(|o| KEYS.iter().any(|k| o.contains_key(*k))),
    }
}

/// The client's settings, every key left out or invalid at its default; `None` if `v` has no
/// seecer section (the settings stay as they are).
pub fn from_client(v: &Value) -> Option<Settings> {
    let o = section(v)?;
    let mut s =
        Settings { max_paths: o.get("maxPaths").and_then(Value::as_u64).filter(|n| *n > 0), ..Settings::default() };
    if let Some(t) = o.get("timeoutSeconds").and_then(Value::as_f64).filter(|t| t.is_finite() && *t > 0.0) {
        s.timeout = t;
    }
    if let Some(m) = o.get("set").and_then(Value::as_object) {
        s.set = m
            .iter()
            .filter_map(|(k, v)| {
                let v = match v {
                    Value::String(x) => x.clone(),
                    Value::Number(n) => n.to_string(),
                    Value::Bool(b) => if *b { "t" } else { "nil" }.to_string(),
                    _ => return None,
                };
                Some((k.clone(), v))
            })
            .collect();
    }
    s.verify = match o.get("verify").and_then(Value::as_str) {
        Some("onSave") => VerifyMode::OnSave,
        Some("off") => VerifyMode::Off,
        _ => VerifyMode::OnChange,
    };
    if let Some(d) = o.get("debounceMs").and_then(Value::as_u64) {
        s.debounce_ms = d.min(60_000);
    }
    Some(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Analysis;
    use serde_json::json;
    use std::collections::HashMap;
    use std::sync::Arc;

    #[test]
    fn every_key_is_read_and_a_key_left_out_is_its_default() {
        let s = from_client(&json!({"seecer": {"maxPaths": 7, "timeoutSeconds": 3, "set": {"world-size": "5", "x": 1, "b": true, "bad": []}, "verify": "onSave", "debounceMs": 99999}}))
            .unwrap();
        assert_eq!(s.max_paths, Some(7));
        assert_eq!(s.timeout, 3.0);
        assert_eq!(s.set, vec![("b".into(), "t".into()), ("world-size".into(), "5".into()), ("x".into(), "1".into())]);
        assert_eq!(s.verify, VerifyMode::OnSave);
        assert_eq!(s.debounce_ms, 60_000);
        // The object itself is accepted too.
        assert_eq!(from_client(&json!({"maxPaths": 7})).unwrap().max_paths, Some(7));
        // Left out, null or invalid: the default.
        let d = Settings::default();
        assert_eq!(from_client(&json!({"seecer": {}})), Some(d.clone()));
        assert_eq!(
            from_client(&json!({"seecer": {"maxPaths": null, "timeoutSeconds": -1, "verify": "never"}})),
            Some(d)
        );
        // No seecer section: nothing said.
        for v in [json!({}), json!(null), json!({"other": {"maxPaths": 3}}), json!({"seecer": 5})] {
            assert_eq!(from_client(&v), None, "{v}");
        }
    }

    struct Mem(HashMap<String, String>);
    impl crate::loader::FileSource for Mem {
        fn read(&self, path: &str, _: Option<&str>) -> Result<Arc<str>, crate::loader::ReadError> {
            self.0.get(path).map(|t| Arc::from(t.as_str())).ok_or(crate::loader::ReadError::NotFound)
        }
    }

    /// The driver's handling of a configuration message, without the thread.
    fn configure(a: &mut Analysis, v: Value) {
        if let Some(s) = from_client(&v) {
            a.set_client_settings(s);
        }
    }

    #[test]
    fn a_later_configuration_without_a_key_resets_it_and_seecer_toml_still_wins() {
        let mut a = Analysis::new(Arc::new(Mem(HashMap::new())), Arc::new(|_| {}));
        configure(&mut a, json!({"seecer": {"maxPaths": 5, "timeoutSeconds": 2}}));
        assert_eq!((a.settings().max_paths, a.settings().timeout), (Some(5), 2.0));
        configure(&mut a, json!({"settings-less": true}));
        assert_eq!(a.settings().max_paths, Some(5), "no seecer section: unchanged");
        configure(&mut a, json!({"seecer": {"timeoutSeconds": 2}}));
        assert_eq!((a.settings().max_paths, a.settings().timeout), (None, 2.0), "maxPaths left out: default");
        // seecer.toml's values take precedence over the client's, whatever it sends.
        let toml = HashMap::from([("/w/seecer.toml".to_string(), "max-paths = 9\ntimeout = 4\n".to_string())]);
        let mut a = Analysis::new(Arc::new(Mem(toml)), Arc::new(|_| {}));
        a.set_root(Some("/w".into()));
        configure(&mut a, json!({"seecer": {"maxPaths": 5, "verify": "onSave"}}));
        assert_eq!((a.settings().max_paths, a.settings().timeout), (Some(9), 4.0));
        assert_eq!(a.settings().verify, VerifyMode::OnSave);
        configure(&mut a, json!({"seecer": {}}));
        assert_eq!((a.settings().max_paths, a.settings().timeout), (Some(9), 4.0));
        assert_eq!(a.settings().verify, VerifyMode::OnChange, "verify left out: default");
    }
}
