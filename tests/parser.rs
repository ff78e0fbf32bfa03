//! The IPVL parser: accepted syntax, round trip through the printer, and no panic on any input.

use proptest::prelude::*;
use seecer::ipvl::{self, parse, InstrKind, Operand};

#[test]
fn whitespace_is_free_and_comments_are_ignored() {
    let a =
        parse("a.ipvl", "defun sq ( x ) # square\n r := x * x ;\n return r ;\nend defun ;\ny := sq ( 10 ) ;").unwrap();
    let b = parse("b.ipvl", "defun sq(x) r:=x*x; return r; end defun; y:=sq(10);").unwrap();
    assert_eq!(ipvl::print(&a, false), ipvl::print(&b, false));
}

#[test]
fn negative_literals_and_reals_are_exact() {
    let p = parse("t.ipvl", "x := -5;\ny := x - -3;\nz := 0.1 + 1.5e-3;\nw := - x;\n").unwrap();
    match &p.top[0].kind {
        InstrKind::Assign { expr: ipvl::Expr::Operand(Operand::Int(i)), .. } => assert_eq!(i.to_string(), "-5"),
        k => panic!("{k:?}"),
    }
    match &p.top[2].kind {
        InstrKind::Assign { expr: ipvl::Expr::Binary(_, Operand::Real(a), Operand::Real(b)), .. } => {
            assert_eq!(a.to_string(), "1/10");
            assert_eq!(b.to_string(), "3/2000");
        }
        k => panic!("{k:?}"),
    }
    assert!(matches!(p.top[3].kind, InstrKind::Assign { expr: ipvl::Expr::Unary(ipvl::UnOp::Neg, _), .. }));
}

#[test]
fn float_literals_keep_their_format_and_round_trip() {
    use ipvl::{BinOp, Expr, FloatFormat};
    let text = "x := 1.5f0 + -2d3;\ny := x == 0.25D-1;\nz := 2e0 = 3F2;\n";
    let p = parse("t.ipvl", text).unwrap();
    let half = |n: i64, d: i64| num::BigRational::new(n.into(), d.into());
    match &p.top[0].kind {
        InstrKind::Assign { expr: Expr::Binary(BinOp::Add, Operand::Float(a, fa), Operand::Float(b, fb)), .. } => {
            assert_eq!((a, *fa), (&half(3, 2), FloatFormat::Single));
            assert_eq!((b, *fb), (&half(-2000, 1), FloatFormat::Double));
        }
        k => panic!("{k:?}"),
    }
    match &p.top[1].kind {
        InstrKind::Assign { expr: Expr::Binary(BinOp::Eql, _, Operand::Float(c, FloatFormat::Double)), .. } => {
            // 0.025 rounded to the nearest binary64 value (IPVL float literals are binary).
            assert_eq!(c, &num::BigRational::from_float(0.025f64).unwrap_or_default())
        }
        k => panic!("{k:?}"),
    }
    // `e` keeps a real a rational; `f` makes it a float.
    match &p.top[2].kind {
        InstrKind::Assign {
            expr: Expr::Binary(BinOp::Eq, Operand::Real(_), Operand::Float(_, FloatFormat::Single)),
            ..
        } => {}
        k => panic!("{k:?}"),
    }
    let printed = ipvl::print(&p, false);
    let q = parse("t.ipvl", &printed).unwrap_or_else(|d| panic!("{}\n{printed}", d[0]));
    assert_eq!(printed, ipvl::print(&q, false));
    for (a, b) in p.top.iter().zip(&q.top) {
        match (&a.kind, &b.kind) {
            (
                InstrKind::Assign { expr: Expr::Binary(o1, a1, b1), .. },
                InstrKind::Assign { expr: Expr::Binary(o2, a2, b2), .. },
            ) => {
                assert_eq!((o1, a1, b1), (o2, a2, b2))
            }
            k => panic!("{k:?}"),
        }
    }
    // A marker needs an exponent, as `e` does.
    assert!(parse("t.ipvl", "x := 1.5f;\n").is_err());
}

proptest! {
    /// Every literal the compiler can emit (a denominator 2^a·5^b, here up to 2^200·5^200) prints
    /// as text that reads back as the same value: `1d-45` and `2d-45` once printed alike (40
    /// places), so `--emit-ipvl` did not read back and the server's fingerprint of two such
    /// programs was equal.
    #[test]
    fn real_and_float_literals_print_exactly(n in -10_000_000i64..10_000_000, a in 0u32..200, b in 0u32..200,
                                             kind in 0u8..3) {
        let d = num::pow(num::BigInt::from(2), a as usize) * num::pow(num::BigInt::from(5), b as usize);
        let r = num::BigRational::new(n.into(), d);
        // A float literal is a binary value of its format (the compiler rounds it): that one.
        let binary = |f| match seecer::engine::floats::round(&r, f) {
            seecer::engine::floats::Rounded::Finite { value, .. } => value,
            seecer::engine::floats::Rounded::Overflow => r.clone(),
        };
        let lit = match kind {
            0 => Operand::Real(r.clone()),
            1 => Operand::Float(binary(ipvl::FloatFormat::Single), ipvl::FloatFormat::Single),
            _ => Operand::Float(binary(ipvl::FloatFormat::Double), ipvl::FloatFormat::Double),
        };
        let p = parse("t.ipvl", "x := 0.5;\n").unwrap();
        let mut p = p;
        match &mut p.top[0].kind {
            InstrKind::Assign { expr: ipvl::Expr::Operand(o), .. } => *o = lit.clone(),
            k => panic!("{k:?}"),
        }
        let printed = ipvl::print(&p, false);
        let q = parse("t.ipvl", &printed).unwrap_or_else(|d| panic!("{}\n{printed}", d[0]));
        match &q.top[0].kind {
            InstrKind::Assign { expr: ipvl::Expr::Operand(o), .. } => {
                let same = match (o, &lit) {
                    (Operand::Real(x), Operand::Real(y)) => x == y,
                    (Operand::Float(x, f), Operand::Float(y, g)) => x == y && f == g,
                    (Operand::Int(x), Operand::Real(y)) => y.is_integer() && &num::BigRational::from_integer(x.clone()) == y,
                    _ => false,
                };
                prop_assert!(same, "{printed} read back as {o:?}, not {lit:?}");
            }
            k => panic!("{k:?}"),
        }
    }
}

#[test]
fn tiny_literals_that_differ_print_differently() {
    let a = parse("a.ipvl", "x := 1d-45;\ny := 1.0e-60;\n").unwrap();
    let b = parse("b.ipvl", "x := 2d-45;\ny := 1.1e-60;\n").unwrap();
    let (pa, pb) = (ipvl::print(&a, false), ipvl::print(&b, false));
    for (la, lb) in pa.lines().zip(pb.lines()) {
        assert_ne!(la, lb);
    }
}

#[test]
fn printer_round_trips_every_example() {
    for n in 3..=7 {
        let f = format!("examples/ipvl/listing{n}.ipvl");
        let text = std::fs::read_to_string(&f).unwrap();
        let p = parse(&f, &text).unwrap();
        let printed = ipvl::print(&p, false);
        let q = parse(&f, &printed).unwrap_or_else(|d| panic!("{}\n{printed}", d[0]));
        assert_eq!(printed, ipvl::print(&q, false));
    }
}

#[test]
fn assert_may_carry_a_message_and_labels_are_per_function() {
    let p = parse("t.ipvl", "defun f()\nl:\nreturn 1;\nend defun;\nl:\nassert true \"it \\\"holds\\\"\";\ngoto l;\n")
        .unwrap();
    match &p.top[1].kind {
        InstrKind::Assert(_, Some(m)) => assert_eq!(&**m, "it \"holds\""),
        k => panic!("{k:?}"),
    }
    assert!(
        parse("t.ipvl", "defun f()\ngoto l;\nend defun;\nl:\n").is_err(),
        "a function cannot jump to a top-level label"
    );
    assert!(parse("t.ipvl", "defun f()\nend defun;\ndefun f()\nend defun;\n").is_err());
    assert!(parse("t.ipvl", "x := let;\n").is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, .. ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = parse("fuzz.ipvl", &text);
    }

    #[test]
    fn random_token_soup_never_panics_and_errors_point_inside(
        toks in proptest::collection::vec(prop_oneof![
            Just("x"), Just(":="), Just(":"), Just(";"), Just("("), Just(")"), Just(","), Just("-"),
            Just("1"), Just("2.5"), Just("\"s\""), Just("if"), Just("goto"), Just("defun"), Just("end"),
            Just("let"), Just("unlet"), Just("sym"), Just("int"), Just("assert"), Just("return"),
            Just("div"), Just("not"), Just("\n"), Just("#c\n"), Just("f"),
        ], 0..40)
    ) {
        let text = toks.join(" ");
        if let Err(ds) = parse("soup.ipvl", &text) {
            let lines = text.split('\n').count() as u32;
            prop_assert!(!ds.is_empty() && ds.len() <= 100);
            for d in ds {
                prop_assert!(d.line >= 1 && d.line <= lines.max(1));
                prop_assert!(d.col >= 1);
            }
        }
    }
}

/// `parse` reports every error it can recover from: bad statements at top level and in
/// functions, a bad function header, and every undefined label, each at its position.
#[test]
fn parse_reports_every_recoverable_error() {
    let text = "x := ;\ny := 1;\ndefun f(a) \n  z := ) ;\n  return a;\nend defun;\ndefun (b)\n  return b;\nend defun;\ngoto nowhere;\ngoto elsewhere;\nw := 2 +;\n";
    let errs = seecer::ipvl::parse("e.ipvl", text).unwrap_err();
    let at: Vec<(u32, u32)> = errs.iter().map(|d| (d.line, d.col)).collect();
    assert_eq!(at, vec![(1, 6), (4, 8), (7, 7), (12, 9), (10, 6), (11, 6)], "{errs:?}");
    assert!(errs[4].message.contains("undefined label `nowhere`"), "{errs:?}");
    assert!(errs[5].message.contains("undefined label `elsewhere`"), "{errs:?}");
    // A good program parses.
    assert!(seecer::ipvl::parse("ok.ipvl", "x := 1;\n").is_ok());
    // Bounded: a file of nothing but bad statements gives at most 100 errors.
    let many = "x := ;\n".repeat(10_000);
    assert_eq!(seecer::ipvl::parse("m.ipvl", &many).unwrap_err().len(), 100);
}
