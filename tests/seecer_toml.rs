//! `seecer.toml` in the current directory feeds the CLI (as it feeds the language server).

use std::process::Command;

#[test]
fn the_cli_reads_seecer_toml_and_its_flags_win() {
    let d = std::env::temp_dir().join(format!("seecer-toml-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("plan.lisp"), "(defvar *x* 1)\n(assert (= *x* 1) () \"x is one\")\n").unwrap();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_seecer"))
            .current_dir(&d)
            .arg("verify")
            .arg("plan.lisp")
            .args(args)
            .output()
            .unwrap()
    };
    assert_eq!(run(&[]).status.code(), Some(0));
    std::fs::write(d.join("seecer.toml"), "timeout = 5\n[set]\nx = 2\n").unwrap();
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stdout));
    assert_eq!(run(&["--set", "x=1"]).status.code(), Some(0));
    std::fs::write(d.join("seecer.toml"), "max-paths = 0\n").unwrap();
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&o.stderr).starts_with("seecer.toml:1:1: error:"));
    // A FIFO (or anything not a regular file) is an error, never a hang.
    std::fs::remove_file(d.join("seecer.toml")).unwrap();
    assert!(Command::new("mkfifo").arg(d.join("seecer.toml")).status().unwrap().success());
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(3));
    let e = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(e.starts_with("seecer.toml:1:1: error:") && e.contains("FIFO"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}
