//! Latency of the language server's fast path: an edit of one form of a 1 000-line file, then
//! reparse, incremental recompile and the file's diagnostics (what is published before any
//! verification starts). The budget is 50 ms. And what the hover's recording costs
//! a verification: the Slalom plan with and without the engine's `RecordingObserver`
//! (`cargo bench --bench lsp -- hover_recording`). Figures in docs/benchmarks.md.

use criterion::{criterion_group, criterion_main, Criterion};
use seecer::analysis::{coverage, Analysis, Edit, Pos, Range, Settings, VerifyMode};
use seecer::cancel::CancelToken;
use seecer::engine;
use std::sync::Arc;
use std::time::Instant;

mod common;
use common::slalom;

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
    a.set_client_settings(Settings { verify: VerifyMode::Off, ..Settings::default() });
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
            a.set_client_settings(Settings { verify: VerifyMode::Off, ..Settings::default() });
            a.open("/bench/plan.lisp", &text, 1);
            a.update(Instant::now());
            a.diagnostics("/bench/plan.lisp")
        })
    });
}

/// What a verification records for the hover.
#[derive(Clone, Copy, PartialEq)]
enum Record {
    /// No observer.
    None,
    /// The server's observer and its tallies (a hover prints the span it shows).
    Recording,
    /// The same, then every span printed (what the server did before: the cost of printing
    /// conditions nobody hovers over).
    PrintAll,
}

fn verify(p: &seecer::ipvl::Program, record: Record) -> (engine::Verdict, usize) {
    let cancel = CancelToken::new();
    let mut solver = seecer::solver::default_solver(&cancel);
    let opts = engine::Options::default().max_steps(10_000_000);
    if record == Record::None {
        return (engine::run_observed(p, opts, &cancel, &mut solver, None).verdict, 0);
    }
    let mut obs = engine::RecordingObserver::new();
    let r = engine::run_observed(p, opts, &cancel, &mut solver, Some(&mut obs));
    let cov = coverage::finish(obs);
    if record == Record::PrintAll {
        let printed: usize = cov.spans.iter().map(|s| coverage::render(&s.tally).conditions.len()).sum();
        assert!(printed > 0);
    }
    (r.verdict, cov.spans.len())
}

fn hover_recording(c: &mut Criterion) {
    let mut g = c.benchmark_group("hover_recording");
    g.sample_size(10);
    for (n, pits) in [(4, 1), (6, 0)] {
        let prog = slalom(n, pits);
        let want = verify(&prog, Record::None).0;
        assert!(verify(&prog, Record::Recording).1 > 0, "the observer recorded spans");
        for (name, record) in
            [("none", Record::None), ("recording", Record::Recording), ("print-all", Record::PrintAll)]
        {
            g.bench_function(format!("slalom{n}x{n}/{name}"), |b| b.iter(|| assert_eq!(verify(&prog, record).0, want)));
        }
    }
    g.finish();
}

criterion_group!(benches, bench, hover_recording);
criterion_main!(benches);
