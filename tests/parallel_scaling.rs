//! A measurement, not a check (ignored by default): one verification alone against two on
//! two threads at once, wall and CPU time, to find what serialises threads.
//! `cargo test --release --test parallel_scaling -- --ignored --nocapture`

use seecer::cancel::CancelToken;
use seecer::engine::{self, Options, Verdict};
use std::time::Instant;

#[path = "../benches/common/mod.rs"]
mod common;
use common::slalom;

fn cpu() -> f64 {
    let t = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let f: Vec<&str> = t.rsplit(')').next().unwrap_or("").split_whitespace().collect();
    let ticks: f64 =
        f.get(11).and_then(|x| x.parse().ok()).unwrap_or(0.0) + f.get(12).and_then(|x| x.parse().ok()).unwrap_or(0.0);
    ticks / 100.0
}

/// CPU-bound work that shares nothing: the machine's own two-thread scaling, to compare with.
fn spin() -> u64 {
    let mut x: u64 = 1;
    for i in 0..150_000_000u64 {
        x = x.wrapping_mul(6364136223846793005).wrapping_add(i);
    }
    std::hint::black_box(x)
}

#[test]
#[ignore]
fn one_against_two_threads() {
    for round in 0..2 {
        let w0 = Instant::now();
        spin();
        let one = w0.elapsed().as_secs_f64();
        let w0 = Instant::now();
        let hs: Vec<_> = (0..2).map(|_| std::thread::spawn(spin)).collect();
        for h in hs {
            h.join().unwrap();
        }
        let two = w0.elapsed().as_secs_f64();
        println!("control {round}: one {one:.3} s, two {two:.3} s wall (ratio {:.2})", two / one);
    }
    let n: u32 = std::env::var("SIZE").ok().and_then(|s| s.parse().ok()).unwrap_or(5);
    let prog = std::sync::Arc::new(slalom(n, 0));
    let run = |p: &seecer::ipvl::Program| engine::run(p, Options::default(), &CancelToken::new()).verdict;
    for round in 0..3 {
        let (w0, c0) = (Instant::now(), cpu());
        assert_eq!(run(&prog), Verdict::Verified);
        let (one_w, one_c) = (w0.elapsed().as_secs_f64(), cpu() - c0);
        let (w0, c0) = (Instant::now(), cpu());
        let hs: Vec<_> = (0..2)
            .map(|_| {
                let p = prog.clone();
                std::thread::spawn(move || run(&p))
            })
            .collect();
        for h in hs {
            assert_eq!(h.join().unwrap(), Verdict::Verified);
        }
        let (two_w, two_c) = (w0.elapsed().as_secs_f64(), cpu() - c0);
        println!(
            "round {round}: one {one_w:.3} s wall {one_c:.2} s cpu; two {two_w:.3} s wall {two_c:.2} s cpu (cpu ratio {:.2})",
            two_c / one_c.max(1e-9)
        );
    }
}
