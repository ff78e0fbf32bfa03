//! Latency of the language server's fast path: an edit of one form of a 1 000-line file, then
//! reparse, incremental recompile and the file's diagnostics (what is published before any
//! verification starts). The budget is 50 ms.

use criterion::{criterion_group, criterion_main, Criterion};
use seecer::analysis::{Analysis, Edit, Pos, Range};
use std::sync::Arc;
use std::time::Instant;

struct NoDisk;
impl seecer::loader::FileSource for NoDisk {
    fn read(&self, _: &str, _: Option<&str>) -> Result<Arc<str>, seecer::loader::ReadError> {
        Err(seecer::loader::ReadError::NotFound)
    }
}

fn thousand_lines() -> String {
    let mut s = String::from("(defvar *n* (sym-int 'n 0 10))\n");
    for i in 0..199 {
        s.push_str(&format!(
            "(defun f{i} (x)\n  \"Function {i}.\"\n  (let ((y (+ x {i})))\n    (assert (>= y 0) () \"f{i}\")\n    (* y 2)))\n"
        ));
    }
    s.push_str("(f0 *n*)\n");
    s
}

fn bench(c: &mut Criterion) {
    let text = thousand_lines();
    assert!(text.lines().count() >= 996);
    let mut a = Analysis::new(Arc::new(NoDisk), Arc::new(|_| {}));
    a.set_client_settings(&serde_json::json!({"seecer": {"verify": "off"}}));
    a.open("/bench/plan.lisp", &text, 1);
    a.update(Instant::now());
    let mut version = 1;
    // Line 500 is inside `f99`'s body: `(* y 2)` ↔ `(* y 3)`.
    let line = 500u32;
    let col = text.lines().nth(line as usize).unwrap().find("2)))").unwrap() as u32;
    c.bench_function("lsp edit one form of 1000 lines → diagnostics", |b| {
        b.iter(|| {
            version += 1;
            let digit = if version % 2 == 0 { "3" } else { "2" };
            let r = Range { start: Pos { line, character: col }, end: Pos { line, character: col + 1 } };
            a.change("/bench/plan.lisp", version, &[Edit { range: Some(r), text: digit.into() }]);
            a.update(Instant::now());
            a.diagnostics("/bench/plan.lisp")
        })
    });
    c.bench_function("lsp open 1000 lines → diagnostics (cold compiler)", |b| {
        b.iter(|| {
            let mut a = Analysis::new(Arc::new(NoDisk), Arc::new(|_| {}));
            a.set_client_settings(&serde_json::json!({"seecer": {"verify": "off"}}));
            a.open("/bench/plan.lisp", &text, 1);
            a.update(Instant::now());
            a.diagnostics("/bench/plan.lisp")
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
