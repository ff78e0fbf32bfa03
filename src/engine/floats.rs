//! Lisp floats as SBCL (x86-64) has them: IEEE binary32 (`single-float`) and binary64
//! (`double-float`), rounded to nearest, ties to even. A float's value is kept as the exact
//! rational of its binary value (every finite IEEE value is a dyadic rational), so terms stay
//! `Real` and comparisons stay exact; this module rounds an exact rational to the nearest
//! binary value of a format (as the hardware rounds each operation's exact result, and as
//! SBCL's reader rounds a literal) and prints a binary value as SBCL prints it.

use super::value::FloatFormat;
use num::{BigInt, BigRational, Integer, One, Signed, Zero};

/// Significand bits (with the hidden one), least normal exponent, greatest exponent.
pub fn params(f: FloatFormat) -> (u64, i64, i64) {
    match f {
        FloatFormat::Single => (24, -126, 127),
        FloatFormat::Double => (53, -1022, 1023),
    }
}

/// The result of rounding an exact rational to a format.
#[derive(Clone, Debug, PartialEq)]
pub enum Rounded {
    /// The nearest binary value; `tiny`: the exact value's magnitude is below the least
    /// normal number (the value is subnormal, or zero from a nonzero number).
    Finite { value: BigRational, tiny: bool },
    /// Past the greatest finite value (round to nearest gives an infinity): SBCL's
    /// `floating-point-overflow`.
    Overflow,
}

/// `x · 2^e` for an integer `x`, exactly.
fn scaled(x: BigInt, e: i64) -> BigRational {
    if e >= 0 {
        BigRational::from_integer(x << (e as usize))
    } else {
        BigRational::new(x, BigInt::one() << ((-e) as usize))
    }
}

/// `r` rounded to the nearest value of format `f`, ties to even (IEEE 754 roundTiesToEven,
/// gradual underflow). Exact rational arithmetic, so there is no double rounding.
pub fn round(r: &BigRational, f: FloatFormat) -> Rounded {
    if r.is_zero() {
        return Rounded::Finite { value: BigRational::zero(), tiny: false };
    }
    let (p, emin, emax) = params(f);
    let n = r.numer().abs();
    let d = r.denom().abs();
    // e = floor(log2(n/d)): bits(n) - bits(d) or one less.
    let mut e = n.bits() as i64 - d.bits() as i64;
    let below = if e >= 0 { n < (&d << (e as usize)) } else { (&n << ((-e) as usize)) < d };
    if below {
        e -= 1;
    }
    let tiny = e < emin;
    // The quantum: the value is m · 2^q with m an integer below 2^p.
    let q = e.max(emin) - (p as i64 - 1);
    let (num, den) = if q >= 0 { (n, d << (q as usize)) } else { (n << ((-q) as usize), d) };
    let (mut m, rem) = num.div_rem(&den);
    let twice: BigInt = rem << 1usize;
    if twice > den || (twice == den && m.is_odd()) {
        m += 1;
    }
    // m · 2^q ≥ 2^(bits(m) - 1 + q): past the greatest finite value iff that reaches 2^(emax+1).
    if !m.is_zero() && m.bits() as i64 - 1 + q > emax {
        return Rounded::Overflow;
    }
    let value = scaled(if r.is_negative() { -m } else { m }, q);
    Rounded::Finite { value, tiny }
}

/// A rational converted to format `f` as SBCL converts it (`coerce`, `float`, contagion, and
/// its reader for a literal): an integer by SBCL's `bignum-to-float` ([`from_integer`]: the
/// nearest value but for some integers longer than 64 bits past the significand), a ratio by SBCL's
/// `float-ratio` (src/code/float.lisp), which is *not* always the nearest. It strips the
/// denominator's factors of two, shifts the numerator so the integer quotient has one guard
/// bit past the significand, and rounds on the guard bit and the division's remainder — but a
/// negative first shift, or the extra shift when the estimate gave one bit too many, drops
/// low bits without counting them, so a value just above a tie can round as a tie, to even:
/// one ulp low (`(float 53687091/536870912)` is 0.099999994, hunt7 003). Results below the
/// least normal value go through [`round`] (flagged `tiny`: callers treat an inexact one as
/// unsupported, since SBCL's denormalisation is not modelled).
pub fn from_rational(r: &BigRational, f: FloatFormat) -> Rounded {
    if r.is_integer() {
        return from_integer(r.numer(), f);
    }
    let (p, emin, emax) = params(f);
    let digits = p as i64;
    let num = r.numer().abs();
    let den = r.denom().abs();
    let twos = den.trailing_zeros().unwrap_or(0);
    let den = &den >> (twos as usize);
    let delta = den.bits() as i64 - num.bits() as i64;
    let mut scale = -(twos as i64) - delta;
    let shift = 1 + delta + digits;
    let mut shifted = if shift >= 0 { num << (shift as usize) } else { num >> ((-shift) as usize) };
    // The estimate is off by at most one bit: the loop runs at most twice.
    for _ in 0..4 {
        let (q, rem) = shifted.div_rem(&den);
        let extra = q.bits() as i64 - digits;
        if extra > 1 {
            shifted >>= 1usize;
            scale += 1;
            continue;
        }
        if extra < 1 {
            break;
        }
        let guarded = if q.is_odd() && (!rem.is_zero() || (&q >> 1usize).is_odd()) { q + 1 } else { q };
        let mut bits = guarded >> 1usize;
        if bits.bits() as i64 > digits {
            bits >>= 1usize;
            scale += 1;
        }
        // `bits` has `digits` bits: the value lies in [2^(scale-1), 2^scale).
        if scale - 1 < emin {
            break;
        }
        if scale - 1 > emax {
            return Rounded::Overflow;
        }
        let value = scaled(if r.is_negative() { -bits } else { bits }, scale - digits);
        return Rounded::Finite { value, tiny: false };
    }
    round(r, f)
}

/// An integer converted to format `f` as SBCL converts it: the nearest value while it has at
/// most `keep` = significand + 64 bits (fixnums and words go through the hardware; bignums of
/// that length lose nothing in SBCL's `bignum-to-float`, src/code/bignum.lisp). A longer one is
/// shifted right to `keep` bits first, and the bits shifted out count only where its tie test
/// looks: the 64-bit digits below the top two of the magnitude's normalised bignum
/// (`floor(len/64) + 1` digits, a sign digit included). A value just above a tie whose extra
/// bits lie in the digit it skips rounds as a tie, to even: one ulp low
/// (`(float (+ (expt 2 88) (expt 2 64) 1))` is 2^88; hunt8 001).
fn from_integer(x: &BigInt, f: FloatFormat) -> Rounded {
    const DIGIT: u64 = 64;
    let (p, _, emax) = params(f);
    let keep = p + DIGIT;
    let a = x.abs();
    let len = a.bits();
    if len <= keep {
        return round(&BigRational::from_integer(x.clone()), f);
    }
    let cut = len - keep;
    let shifted: BigInt = &a >> (cut as usize);
    let low: BigInt = &shifted & ((BigInt::one() << DIGIT as usize) - 1u32);
    let round_bit = BigInt::one() << (DIGIT as usize - 1);
    let mut m: BigInt = &shifted >> (DIGIT as usize);
    let round_up = if (&low & &round_bit).is_zero() {
        false
    } else if low == round_bit {
        // SBCL's tie test: the digits below the top two of `a` are zero.
        let digits = len / DIGIT + 1;
        let checked = digits.saturating_sub(2) * DIGIT;
        let tie = checked == 0 || (&a & ((BigInt::one() << checked as usize) - 1u32)).is_zero();
        !tie || m.is_odd()
    } else {
        true
    };
    if round_up {
        m += 1u32;
    }
    let value = scaled(m, (cut + DIGIT) as i64);
    // A magnitude of 2^(emax+1) or more has no finite value (`check-exponent`).
    if value.numer().bits() as i64 - 1 > emax {
        return Rounded::Overflow;
    }
    Rounded::Finite { value: if x.is_negative() { -value } else { value }, tiny: false }
}

/// Whether `r` is exactly a value of format `f` (a finite binary value, subnormals included).
pub fn representable(r: &BigRational, f: FloatFormat) -> bool {
    matches!(round(r, f), Rounded::Finite { ref value, .. } if value == r)
}

/// The least normal magnitude of `f`, `2^emin`.
pub fn least_normal(f: FloatFormat) -> BigRational {
    scaled(BigInt::one(), params(f).1)
}

/// The shortest decimal digits that read back as the binary value `r` of format `f`, and the
/// exponent `s` with value = d.ddd × 10^s (`None` if `r` is not such a value, or zero).
/// Rust's float formatting prints the shortest round-trip digits (nearest of them when
/// several are shortest), as SBCL's `flonum-to-digits` (Burger and Dybvig) does.
fn shortest_digits(r: &BigRational, f: FloatFormat) -> Option<(String, i64)> {
    if r.is_zero() || !representable(r, f) {
        return None;
    }
    // The exact decimal of the dyadic r = n / 2^k is n·5^k × 10^-k; Rust's parser rounds
    // correctly, and r is a binary value, so the parse is exact.
    let k = r.denom().bits() as usize - 1;
    let n = r.numer().abs() * num::pow(BigInt::from(5), k);
    let text = format!("{n}e-{k}");
    let sci = match f {
        FloatFormat::Single => format!("{:e}", text.parse::<f32>().ok()?),
        FloatFormat::Double => format!("{:e}", text.parse::<f64>().ok()?),
    };
    let (mant, exp) = sci.split_once('e')?;
    let digits: String = mant.chars().filter(char::is_ascii_digit).collect();
    let digits = digits.trim_end_matches('0');
    let digits = if digits.is_empty() { "0" } else { digits };
    Some((digits.to_string(), exp.parse().ok()?))
}

/// A float as SBCL prints it (`princ` and `prin1` alike, in any base): the shortest digits
/// that read back, fixed for 10^-3 ≤ |x| < 10^7 (`1.0`, `0.5`, `0.001`, `1234567.0`), else
/// scientific (`1.0e7`, `1.6777216e7`, `1.5e-4`); a double float with the marker `d` (`1.5d0`,
/// `1.0d7`), as SBCL reads floats as single by default. `None` where seecer is not sure to
/// print as SBCL: a subnormal value (SBCL prints more digits than the shortest there,
/// `4.9406564584124654d-324`) or a value that is not a binary value of the format.
pub fn print_float(r: &BigRational, f: FloatFormat) -> Option<String> {
    let double = f == FloatFormat::Double;
    if r.is_zero() {
        return Some(if double { "0.0d0".into() } else { "0.0".into() });
    }
    if r.abs() < least_normal(f) {
        return None;
    }
    let (digits, sci) = shortest_digits(r, f)?;
    let sign = if r.is_negative() { "-" } else { "" };
    let body = if (-3..7).contains(&sci) {
        let point = sci + 1; // digits before the point
        let text = if point <= 0 {
            format!("0.{}{}", "0".repeat((-point) as usize), digits)
        } else if point as usize >= digits.len() {
            format!("{}{}.0", digits, "0".repeat(point as usize - digits.len()))
        } else {
            let (i, d) = digits.split_at(point as usize);
            format!("{i}.{d}")
        };
        if double {
            format!("{text}d0")
        } else {
            text
        }
    } else {
        let (first, rest) = digits.split_at(1);
        let rest = if rest.is_empty() { "0" } else { rest };
        format!("{first}.{rest}{}{sci}", if double { 'd' } else { 'e' })
    };
    Some(format!("{sign}{body}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    fn value(x: &BigRational, f: FloatFormat) -> BigRational {
        match round(x, f) {
            Rounded::Finite { value, .. } => value,
            Rounded::Overflow => panic!("overflow"),
        }
    }

    /// Rounding agrees with the hardware's (Rust's `as f32`/`as f64` of an exact `f64`/integer,
    /// and `from_float` for the exact rational of a float).
    #[test]
    fn rounding_agrees_with_ieee() {
        let s = FloatFormat::Single;
        let d = FloatFormat::Double;
        // SBCL: (rational 0.1) is 13421773/134217728, (float 16777217) is 1.6777216e7.
        assert_eq!(value(&r(1, 10), s), r(13421773, 134217728));
        assert_eq!(value(&r(16777217, 1), s), r(16777216, 1));
        assert_eq!(value(&r(16777219, 1), s), r(16777220, 1));
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..20_000 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let x = f64::from_bits(seed);
            if !x.is_finite() {
                continue;
            }
            let exact = BigRational::from_float(x).unwrap_or_default();
            assert_eq!(value(&exact, d), exact, "{x:e}");
            let want = x as f32;
            match round(&exact, s) {
                Rounded::Finite { value, .. } => {
                    assert!(want.is_finite(), "{x:e}");
                    assert_eq!(value, BigRational::from_float(want).unwrap_or_default(), "{x:e}");
                }
                Rounded::Overflow => assert!(want.is_infinite(), "{x:e}"),
            }
        }
        // The greatest single float and the overflow threshold (max + half an ulp).
        let max = BigRational::from_float(f32::MAX).unwrap_or_default();
        assert_eq!(value(&max, s), max);
        let half_ulp = scaled(BigInt::one(), 103);
        assert_eq!(round(&(&max + &half_ulp), s), Rounded::Overflow);
        assert_eq!(value(&(&max + &half_ulp - r(1, 1)), s), max);
        // Subnormals: 2^-149 is the least single; half of it ties to zero (even).
        assert_eq!(value(&scaled(BigInt::one(), -149), s), scaled(BigInt::one(), -149));
        assert_eq!(value(&scaled(BigInt::one(), -150), s), r(0, 1));
        assert_eq!(value(&scaled(BigInt::from(3), -151), s), scaled(BigInt::one(), -149));
    }

    #[test]
    fn floats_print_as_sbcl_prints_them_or_not_at_all() {
        let s = FloatFormat::Single;
        let d = FloatFormat::Double;
        // Each text is SBCL 2's `prin1-to-string` of the float.
        for (x, f, want) in [
            (r(3, 2), d, "1.5d0"),
            (r(1, 1), s, "1.0"),
            (r(-9, 4), s, "-2.25"),
            (r(10_000_000, 1), d, "1.0d7"),
            (r(100, 1), s, "100.0"),
            (r(2469, 2), d, "1234.5d0"),
            (r(0, 1), s, "0.0"),
            (r(0, 1), d, "0.0d0"),
            (r(123_456, 1), s, "123456.0"),
            (r(16777216, 1), s, "1.6777216e7"),
            (r(1_234_567, 1), s, "1234567.0"),
            (r(10_000_000_000, 1), s, "1.0e10"),
        ] {
            assert_eq!(print_float(&x, f).as_deref(), Some(want), "{x}");
        }
        for (x, f, want) in [
            (r(1, 10), s, "0.1"),
            (r(1, 1000), s, "0.001"),
            (r(-1, 1000), s, "-0.001"),
            (r(1, 10000), s, "1.0e-4"),
            (r(3, 20000), s, "1.5e-4"),
            (r(1, 100_000), d, "1.0d-5"),
            (r(1, 3), s, "0.33333334"),
            (r(1, 3), d, "0.3333333333333333d0"),
            (r(12_345_678, 1), s, "1.2345678e7"),
        ] {
            assert_eq!(print_float(&value(&x, f), f).as_deref(), Some(want), "{x}");
        }
        // Not a binary value of the format, or subnormal: not printed.
        assert_eq!(print_float(&r(1, 3), s), None);
        assert_eq!(print_float(&r(1, 10), d), None);
        assert_eq!(print_float(&scaled(BigInt::one(), -149), s), None);
    }
}
