//! The server's log: `--log-file PATH`, else stderr (editors show it in their server log).

use parking_lot::Mutex;
use std::io::Write;

static SINK: Mutex<Option<std::fs::File>> = Mutex::new(None);

pub fn set_file(f: std::fs::File) {
    *SINK.lock() = Some(f);
}

/// Back to stderr (a test that pointed the process-wide sink at a file puts it back).
#[cfg(test)]
pub fn reset() {
    *SINK.lock() = None;
}

pub fn log(msg: &str) {
    let line = format!("seecer-lsp: {msg}\n");
    let mut g = SINK.lock();
    match g.as_mut() {
        Some(f) => {
            let _ = f.write_all(line.as_bytes());
            let _ = f.flush();
        }
        None => {
            let _ = std::io::stderr().write_all(line.as_bytes());
        }
    }
}
