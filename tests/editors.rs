//! The editor integrations (`editors/`): runs `tests/editors/run.sh`, which drives the real
//! `seecer-lsp --stdio` from Emacs (ERT + eglot) and Neovim (headless) and runs the VS Code
//! extension's `npm test`. With `CI` set, a missing editor fails there instead of skipping.
//!
//! The server is this crate's `seecer-lsp` (or `$SEECER_LSP`, to try another build).

use std::path::PathBuf;
use std::process::Command;

#[test]
fn editors_drive_the_real_server() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let server = std::env::var_os("SEECER_LSP")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_seecer-lsp")));
    assert!(server.is_file(), "no seecer-lsp at {}", server.display());
    let out = Command::new("bash")
        .arg(root.join("tests/editors/run.sh"))
        .env("SEECER_LSP", &server)
        .current_dir(&root)
        .output()
        .expect("bash runs tests/editors/run.sh");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    // The driver's output is the test's report.
    println!("{stdout}");
    eprintln!("{stderr}");
    assert!(out.status.success(), "tests/editors/run.sh failed:\n{stdout}\n{stderr}");
    let closing = stdout.lines().last().unwrap_or("");
    assert!(closing.ends_with("skipped") && closing.contains(" passed, 0 failed"), "{closing}");
}
