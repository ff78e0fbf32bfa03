//! Compiling a plan given as text, as `seecer verify` would from a file: the text goes to a
//! temporary file of its own (a process-wide counter names it, so tests running in parallel
//! never share one), and the loader compiles it from disk.
#![allow(dead_code)]

use seecer::compile::{Compiler, Options};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The program, or the compiler's diagnostics as text.
pub fn compile_text(tag: &str, text: &str) -> Result<seecer::ipvl::Program, String> {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!("seecer-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let p = dir.join(format!("plan-{}.lisp", NEXT.fetch_add(1, Ordering::Relaxed)));
    std::fs::write(&p, text).map_err(|e| e.to_string())?;
    let out = seecer::loader::compile(
        &mut Compiler::new(),
        &seecer::loader::DiskSource,
        &p.to_string_lossy(),
        &Options { root: None, set: vec![] },
    );
    out.program.ok_or_else(|| format!("{:?}", out.diagnostics))
}

/// `;; set: NAME=VALUE …` on a plan's first line: its --set overrides.
pub fn sets_of(text: &str) -> Vec<String> {
    text.lines()
        .next()
        .and_then(|l| l.strip_prefix(";; set:"))
        .map(|s| s.split_whitespace().map(String::from).collect())
        .unwrap_or_default()
}

/// `;; merge-always: skip REASON` on a line of a plan's header (its leading comment lines):
/// `--merge always` makes this plan's queries too hard to finish (the reason says why), so
/// the comparisons of merging modes leave that mode out for it; `off` and `auto` still run.
pub fn skips_merge_always(text: &str) -> bool {
    text.lines().take_while(|l| l.starts_with(';')).any(|l| l.starts_with(";; merge-always: skip"))
}

/// Checks a table of erroneous plans `(text, part of the message, line, column)`: each must
/// give no program and an error with that message at that position, inside the text. Returns
/// the failures.
pub fn error_table(cases: &[(&str, &str, u32, u32)]) -> Vec<String> {
    let mut failures = Vec::new();
    for (src, msg, line, col) in cases {
        let mut fs = seecer::compile::FileSet::new();
        fs.insert("plan.lisp", src);
        let out = Compiler::new().compile(&fs, "plan.lisp", &Options::default());
        let errs: Vec<_> = out.errors().collect();
        if out.program.is_some() {
            failures.push(format!("{src:?}: an erroneous plan must not produce a program"));
        }
        match errs.iter().find(|e| e.message.contains(msg)) {
            None => failures.push(format!("{src:?}: no error saying {msg:?}: {errs:?}")),
            Some(e) if (e.line, e.col) != (*line, *col) => {
                failures.push(format!("{src:?}: at {}:{}, not {line}:{col}: {e}", e.line, e.col))
            }
            Some(e) if e.span().end > src.len() => failures.push(format!("{src:?}: {e} at {:?}", e.range)),
            Some(_) => {}
        }
    }
    failures
}
