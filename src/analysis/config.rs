//! Settings: the client's (`initializationOptions`, `workspace/didChangeConfiguration`, parsed
//! by the LSP layer) and a `seecer.toml` at the workspace root, which takes precedence. The
//! CLI reads the same file.

/// When verifications run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum VerifyMode {
    #[default]
    OnChange,
    OnSave,
    Off,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub max_paths: Option<u64>,
    pub timeout: f64,
    pub max_steps: u64,
    /// `--set NAME=VALUE` pairs.
    pub set: Vec<(String, String)>,
    pub verify: VerifyMode,
    pub debounce_ms: u64,
    /// Files verified as entries (workspace-relative or absolute); `None`: detected.
    pub entries: Option<Vec<String>>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_paths: None,
            timeout: 10.0,
            max_steps: 1_000_000,
            set: Vec::new(),
            verify: VerifyMode::OnChange,
            debounce_ms: 300,
            entries: None,
        }
    }
}

/// What `seecer.toml` says; every field optional.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FileConfig {
    pub set: Vec<(String, String)>,
    pub max_paths: Option<u64>,
    pub timeout: Option<f64>,
    pub entries: Option<Vec<String>>,
}

fn value_text(v: &toml::Value) -> Option<String> {
    Some(match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => f.to_string(),
        toml::Value::Boolean(b) => if *b { "t" } else { "nil" }.to_string(),
        _ => return None,
    })
}

/// Parses `seecer.toml`: `[set]` (NAME = value), `max-paths`, `timeout`, `entries`.
pub fn parse_toml(text: &str) -> Result<FileConfig, String> {
    let t: toml::Table = text.parse().map_err(|e: toml::de::Error| format!("seecer.toml: {}", e.message()))?;
    let mut c = FileConfig::default();
    for (k, v) in &t {
        match (k.as_str(), v) {
            ("set", toml::Value::Table(s)) => {
                for (n, v) in s {
                    let v = value_text(v).ok_or_else(|| format!("seecer.toml: [set] {n}: a string or number"))?;
                    c.set.push((n.clone(), v));
                }
            }
            ("max-paths", toml::Value::Integer(n)) if *n > 0 => c.max_paths = Some(*n as u64),
            ("timeout", toml::Value::Integer(n)) if *n > 0 => c.timeout = Some(*n as f64),
            ("timeout", toml::Value::Float(f)) if f.is_finite() && *f > 0.0 => c.timeout = Some(*f),
            ("entries", toml::Value::Array(a)) => {
                let e: Option<Vec<String>> = a.iter().map(|x| x.as_str().map(str::to_string)).collect();
                c.entries = Some(e.ok_or("seecer.toml: entries: a list of file names")?);
            }
            (k, _) => return Err(format!("seecer.toml: unknown or invalid key `{k}`")),
        }
    }
    Ok(c)
}

/// Reads and parses the `seecer.toml` at `path` as the loader reads plans (a regular file of
/// at most 64 MiB: a FIFO is an error, never a hang); `Ok(None)` if there is none.
pub fn read_toml(path: &str) -> Result<Option<FileConfig>, String> {
    use crate::loader::{FileSource, ReadError};
    match crate::loader::DiskSource.read(path, None) {
        Ok(t) => parse_toml(&t).map(Some),
        Err(ReadError::NotFound) => Ok(None),
        Err(e) => Err(format!("{path}: cannot read: {e}")),
    }
}

/// `seecer.toml` over the client's settings.
pub fn merge(client: &Settings, file: &FileConfig) -> Settings {
    let mut s = client.clone();
    if !file.set.is_empty() {
        let mut set = file.set.clone();
        for (k, v) in &client.set {
            if !set.iter().any(|(n, _)| n == k) {
                set.push((k.clone(), v.clone()));
            }
        }
        s.set = set;
    }
    if file.max_paths.is_some() {
        s.max_paths = file.max_paths;
    }
    if let Some(t) = file.timeout {
        s.timeout = t;
    }
    if file.entries.is_some() {
        s.entries = file.entries.clone();
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_overrides_client_settings() {
        let f = parse_toml(
            "max-paths = 50\ntimeout = 2.5\nentries = [\"a.lisp\"]\n[set]\nworld-size = 4\npit-count = \"1\"\n",
        )
        .unwrap();
        assert_eq!(f.set, vec![("pit-count".into(), "1".into()), ("world-size".into(), "4".into())]);
        let client = Settings {
            max_paths: Some(7),
            timeout: 3.0,
            set: vec![("world-size".into(), "5".into()), ("x".into(), "1".into())],
            verify: VerifyMode::OnSave,
            ..Settings::default()
        };
        let s = merge(&client, &f);
        assert_eq!(s.max_paths, Some(50));
        assert_eq!(s.timeout, 2.5);
        assert!(s.set.contains(&("world-size".into(), "4".into())));
        assert!(s.set.contains(&("x".into(), "1".into())));
        assert_eq!(s.entries, Some(vec!["a.lisp".to_string()]));
        assert_eq!(s.verify, VerifyMode::OnSave, "the file has no say");
        // Without the file, the client's settings as they are.
        assert_eq!(merge(&client, &FileConfig::default()), client);
        assert!(parse_toml("bogus = 1").is_err());
        assert!(parse_toml("[set\n").is_err());
    }
}
