//! What one keystroke costs the language server's analysis thread in a large file (editor7
//! F7): the plan of N top-level forms (`defun`s and `assert`s, the tester's `huge.lisp`) is
//! verified once, then a space is typed at the start of its last line and the edit, the
//! recompile and a hover are timed, as the server does them before it answers the hover.
//! A measurement, not a timed assertion: `cargo test --release --test lsp_scaling -- --ignored
//! --nocapture` (figures in docs/benchmarks.md, "lspfix2"). The checks that do run are that the
//! edit keeps the result (the IPVL is the same) at the new positions.

use seecer::analysis::{Analysis, Edit, Event, Pos, Range, Settings};
use std::sync::mpsc::channel;
use std::sync::Arc;
use std::time::{Duration, Instant};

struct NoDisk;
impl seecer::loader::FileSource for NoDisk {
    fn read(&self, _: &str, _: Option<&str>) -> Result<Arc<str>, seecer::loader::ReadError> {
        Err(seecer::loader::ReadError::NotFound)
    }
}

fn plan(n: usize) -> String {
    (0..n)
        .map(|i| {
            if i % 2 == 0 {
                format!("(defun f{i} (x) (+ x {i}))\n")
            } else {
                format!("(assert (= (f{} 1) {i}))\n", i - 1)
            }
        })
        .collect()
}

/// Opens the plan, verifies it, then types `edits` spaces at the start of the last line,
/// each followed by an update and a hover; returns the median time of edit + update + hover.
fn keystroke(n: usize, edits: usize) -> Duration {
    let (tx, rx) = channel();
    let tx = parking_lot::Mutex::new(tx);
    let mut a = Analysis::new(
        Arc::new(NoDisk),
        Arc::new(move |e: Event| {
            let _ = tx.lock().send(e);
        }),
    );
    a.set_client_settings(Settings { debounce_ms: 0, ..Settings::default() });
    let path = "/scaling/plan.lisp";
    a.open(path, &plan(n), 1);
    a.update(Instant::now());
    a.start_due(Instant::now() + Duration::from_secs(3600));
    while a.verification_result(path).is_none() {
        let e = rx.recv_timeout(Duration::from_secs(120)).expect("a worker report");
        a.on_event(e, Instant::now());
    }
    let mut times = Vec::new();
    for k in 0..edits {
        let at = Pos { line: n as u32 - 1, character: 0 };
        let t = Instant::now();
        a.change(path, 2 + k as i32, &[Edit { range: Some(Range { start: at, end: at }), text: " ".into() }]);
        a.update(Instant::now());
        let h = a.hover(path, Pos { line: 0, character: 2 });
        times.push(t.elapsed());
        assert!(h.is_some());
        let r = a.verification_result(path).expect("the same IPVL keeps its result");
        assert!(r.reused);
    }
    times.sort();
    times[times.len() / 2]
}

#[test]
#[ignore = "a measurement: run with --ignored --nocapture"]
fn one_keystroke_in_a_large_file() {
    for n in [1_000, 5_000, 10_000] {
        let t = keystroke(n, 7);
        println!("{n:>6} forms: edit + update + hover {:.1} ms (median of 7)", t.as_secs_f64() * 1000.0);
    }
}

/// Small enough to run with the suite: the edit is reused at 200 forms too.
#[test]
fn a_keystroke_keeps_the_result() {
    keystroke(200, 2);
}
