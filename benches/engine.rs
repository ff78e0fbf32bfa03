//! Engine throughput on branching-heavy IPVL, the cost of the observer hooks on the Slalom
//! plan, and two verifications side by side: `cargo bench --bench engine [-- GROUP]`.
//! Figures and the machine they came from are in docs/benchmarks.md.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use seecer::cancel::CancelToken;
use seecer::engine::{self, Observer, Options, Verdict};
use seecer::ipvl::Program;

mod common;
use common::slalom;

/// `n` independent symbolic branches in sequence: 2^n paths, each ending in an assertion
/// that needs the solver.
fn diamonds(n: usize) -> String {
    let mut s = String::new();
    for i in 0..n {
        s.push_str(&format!(
            "sym a{i} int;\nc := a{i} > {i};\nif c goto t{i};\nx{i} := 0;\ngoto e{i};\nt{i}:\nx{i} := 1;\ne{i}:\n"
        ));
    }
    s.push_str("total := 0;\n");
    for i in 0..n {
        s.push_str(&format!("total := total + x{i};\n"));
    }
    s.push_str(&format!("ok := total <= {n};\nassert ok;\n"));
    s
}

/// A loop with a symbolic bound and a branch per iteration.
fn symbolic_loop(n: usize) -> String {
    format!(
        "sym k int;\nc := k >= 0;\nassume c;\nc := k <= {n};\nassume c;\nsym m int;\n\
         i := 0;\nacc := 0;\nl:\nc := i >= k;\nif c goto done;\nd := m > i;\nif d goto inc;\ngoto next;\ninc:\nacc := acc + 1;\nnext:\ni := i + 1;\ngoto l;\ndone:\nok := acc <= k;\nassert ok;\n"
    )
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("engine");
    g.sample_size(10);
    for n in [8usize, 10] {
        let prog = seecer::ipvl::parse("d.ipvl", &diamonds(n)).unwrap();
        g.bench_with_input(BenchmarkId::new("diamonds", n), &prog, |b, p| {
            b.iter(|| {
                let r = engine::run(p, Options::default(), &CancelToken::new());
                assert_eq!(r.verdict, Verdict::Verified);
                assert_eq!(r.paths, 1 << n);
            })
        });
    }
    for n in [10usize, 20] {
        let prog = seecer::ipvl::parse("l.ipvl", &symbolic_loop(n)).unwrap();
        g.bench_with_input(BenchmarkId::new("symbolic_loop", n), &prog, |b, p| {
            b.iter(|| {
                let r = engine::run(p, Options::default(), &CancelToken::new());
                assert_eq!(r.verdict, Verdict::Verified);
            })
        });
    }
    g.finish();
}

/// An observer that does nothing: what the hooks cost by themselves.
struct NoOp;
impl Observer for NoOp {}

fn verify(p: &Program, observer: Option<&mut dyn Observer>) -> engine::RunResult {
    let cancel = CancelToken::new();
    let mut solver = seecer::solver::default_solver(&cancel);
    engine::run_observed(p, Options::default().max_steps(10_000_000), &cancel, &mut solver, observer)
}

/// `verify` of slalom 6×6 without pits, with and without a no-op observer.
fn observer(c: &mut Criterion) {
    let mut g = c.benchmark_group("observer");
    g.sample_size(10);
    let prog = slalom(6, 0);
    g.bench_function("slalom6x6/none", |b| {
        b.iter(|| assert_eq!(verify(&prog, None).verdict, Verdict::Verified));
    });
    g.bench_function("slalom6x6/noop", |b| {
        b.iter(|| assert_eq!(verify(&prog, Some(&mut NoOp)).verdict, Verdict::Verified));
    });
    g.finish();
}

/// Two verifications side by side (two threads, as an editor and a CLI run would) against
/// one: with an uncontended interner two take as long as one, given two free cores.
fn parallel(c: &mut Criterion) {
    let mut g = c.benchmark_group("parallel");
    g.sample_size(10);
    let prog = std::sync::Arc::new(slalom(5, 0));
    g.bench_function("slalom5x5/one", |b| {
        b.iter(|| assert_eq!(verify(&prog, None).verdict, Verdict::Verified));
    });
    g.bench_function("slalom5x5/two", |b| {
        b.iter(|| {
            let hs: Vec<_> = (0..2)
                .map(|_| {
                    let p = prog.clone();
                    std::thread::spawn(move || verify(&p, None).verdict)
                })
                .collect();
            for h in hs {
                assert_eq!(h.join().unwrap(), Verdict::Verified);
            }
        });
    });
    g.finish();
}

criterion_group!(benches, bench, observer, parallel);
criterion_main!(benches);
