//! Ratios to floats against SBCL itself (hunt7 003): SBCL's `float-ratio` is not always the
//! nearest binary value (it drops low bits before its tie test), and seecer's
//! `floats::from_rational` must give SBCL's value for every ratio — the ones it gets wrong
//! (power-of-two denominators with long numerators, long numerators over short odd
//! denominators, values just above a tie), the ones it gets right, both formats, both signs —
//! and its literals (`0.09999999776482582092285156251` reads as 0.099999994). Integers too:
//! SBCL's `bignum-to-float` rounds some just above a tie down (hunt8 001).

mod common;

use common::rng::Rng;
use num::{BigInt, BigRational, One, Signed, Zero};
use seecer::engine::floats::{from_rational, Rounded};
use seecer::ipvl::FloatFormat;
use std::process::Command;

/// Random ratios, as `(numerator, denominator)` decimal strings.
fn ratios() -> Vec<(BigInt, BigInt)> {
    let mut r = Rng(0x5bc1_f10a_7e57);
    let big = |r: &mut Rng, bits: usize| -> BigInt {
        let mut x = BigInt::one();
        for _ in 0..bits {
            x = (x << 1usize) + BigInt::from(r.below(2));
        }
        x
    };
    let mut out = Vec::new();
    for i in 0..1500 {
        let (n, d) = match i % 5 {
            // A power-of-two denominator and a numerator of 20–70 bits.
            0 | 1 => {
                let nb = 20 + r.below(50);
                (big(&mut r, nb), BigInt::one() << (1 + r.below(80)))
            }
            // A long numerator over a short odd denominator.
            2 => {
                let nb = 30 + r.below(70);
                (big(&mut r, nb), BigInt::from(2 * r.below(50) + 3))
            }
            // Just above a tie: (2m + 1) / 2^k plus a little.
            3 => {
                let k = 2 + r.below(40);
                let mb = 24 + r.below(35);
                let m = big(&mut r, mb);
                let d = BigInt::one() << k;
                let extra = BigInt::from(1 + r.below(5));
                (((m * 2u32 + 1u32) << 20usize) + extra, d << 20usize)
            }
            // Small ratios.
            _ => (BigInt::from(1 + r.below(100_000)), BigInt::from(1 + r.below(100_000))),
        };
        let n = if r.chance(30) { -n } else { n };
        out.push((n, d));
    }
    out
}

/// Integers around ties at every length from 60 to 1 030 bits, as `(n, 1)`: SBCL's
/// `bignum-to-float` skips some of the bits it shifts out in its tie test (hunt8 001).
fn integers() -> Vec<(BigInt, BigInt)> {
    let mut r = Rng(0x1e57_b19a_0f10);
    let mut out = Vec::new();
    for len in 60..1030usize {
        for p in [24usize, 53] {
            if len <= p + 1 {
                continue;
            }
            // A random significand, the tie bit below it, then a few low bits (or none).
            let mut m = BigInt::one();
            for _ in 1..p {
                m = (m << 1usize) + BigInt::from(r.below(2));
            }
            let tie = ((m << 1usize) + 1u32) << (len - p - 1);
            let low = match r.below(6) {
                0 => BigInt::zero(),
                1..=3 => BigInt::from(1 + r.below(3)),
                4 => BigInt::one() << r.below(len - p - 1),
                _ => -BigInt::from(1 + r.below(3)),
            };
            let n = tie + low;
            out.push((if r.chance(30) { -n } else { n }, BigInt::one()));
        }
    }
    out
}

/// SBCL's `(integer-decode-float (float r proto))` per ratio and format, as `m e s`.
fn sbcl(rs: &[(BigInt, BigInt)]) -> Vec<[String; 2]> {
    let dir = std::env::temp_dir().join(format!("seecer-float-ratio-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("ratios.txt");
    let lines: Vec<String> = rs.iter().map(|(n, d)| format!("{n} {d}")).collect();
    std::fs::write(&input, lines.join("\n") + "\n").unwrap();
    let script = dir.join("conv.lisp");
    let src = format!(
        "(with-open-file (in {:?})
           (loop for line = (read-line in nil) while line
                 do (with-input-from-string (s line)
                      (let ((r (/ (read s) (read s))))
                        (dolist (proto '(1.0 1d0))
                          (format t \"~a \"
                            (handler-case (multiple-value-bind (m e g) (integer-decode-float (float r proto))
                                            (format nil \"~a:~a:~a\" m e g))
                              (error (c) (format nil \"ERROR:~a\" (type-of c))))))
                        (terpri)))))",
        input.to_string_lossy()
    );
    std::fs::write(&script, src).unwrap();
    let o = Command::new("sbcl").arg("--script").arg(&script).output().expect("SBCL runs (apt install sbcl)");
    let _ = std::fs::remove_dir_all(&dir);
    let text = String::from_utf8_lossy(&o.stdout);
    let out: Vec<[String; 2]> = text
        .lines()
        .map(|l| {
            let mut w = l.split_whitespace().map(String::from);
            [w.next().unwrap_or_default(), w.next().unwrap_or_default()]
        })
        .collect();
    assert_eq!(out.len(), rs.len(), "SBCL: {}", String::from_utf8_lossy(&o.stderr));
    out
}

/// Ours in SBCL's `integer-decode-float` form, or `None` where seecer does not claim SBCL's
/// value (below the least normal float: callers make an inexact one `unsupported`).
fn ours(r: &BigRational, f: FloatFormat) -> Option<String> {
    match from_rational(r, f) {
        Rounded::Overflow => Some("ERROR:FLOATING-POINT-OVERFLOW".into()),
        Rounded::Finite { tiny: true, .. } => None,
        Rounded::Finite { value, .. } => {
            let p: u32 = if f == FloatFormat::Single { 24 } else { 53 };
            let sign = if value.is_negative() { -1 } else { 1 };
            let mut m = value.abs();
            let mut e: i64 = 0;
            if m.is_zero() {
                return Some(format!("0:0:{sign}"));
            }
            let lo = BigRational::from_integer(BigInt::one() << (p as usize - 1));
            let hi = BigRational::from_integer(BigInt::one() << p as usize);
            let two = BigRational::from_integer(BigInt::from(2));
            while m < lo {
                m *= &two;
                e -= 1;
            }
            while m >= hi {
                m /= &two;
                e += 1;
            }
            assert!(m.is_integer(), "{r} → {value} is not a binary value");
            Some(format!("{}:{e}:{sign}", m.to_integer()))
        }
    }
}

#[test]
fn ratios_convert_as_sbcl_converts_them() {
    let mut rs = ratios();
    rs.extend(integers());
    let want = sbcl(&rs);
    let (mut failures, mut nearest_differs, mut integers_differ) = (Vec::new(), 0, 0);
    for ((n, d), w) in rs.iter().zip(&want) {
        let r = BigRational::new(n.clone(), d.clone());
        for (k, f) in [FloatFormat::Single, FloatFormat::Double].into_iter().enumerate() {
            let Some(got) = ours(&r, f) else { continue };
            if got != w[k] {
                failures.push(format!("{n}/{d} as {f:?}: SBCL {}, seecer {got}", w[k]));
            }
            let differs = from_rational(&r, f) != seecer::engine::floats::round(&r, f);
            nearest_differs += usize::from(differs);
            integers_differ += usize::from(differs && r.is_integer());
        }
    }
    assert!(failures.is_empty(), "{} differ:\n{}", failures.len(), failures[..failures.len().min(20)].join("\n"));
    // Not vacuous: the sample holds ratios where SBCL's value is not the nearest.
    assert!(nearest_differs >= 50, "only {nearest_differs} conversions where SBCL is not the nearest");
    assert!(integers_differ >= 15, "only {integers_differ} integers where SBCL is not the nearest");
}
