//! The server's log: `--log-file PATH`, else stderr (editors show it in their server log).

use parking_lot::Mutex;
use std::io::Write;

static SINK: Mutex<Option<std::fs::File>> = Mutex::new(None);

pub fn set_file(f: std::fs::File) {
    *SINK.lock() = Some(f);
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
