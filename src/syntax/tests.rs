use super::*;

fn kinds(text: &str) -> Vec<FormKind> {
    parse(text).forms().iter().map(|f| f.kind()).collect()
}

fn sym(pkg: Option<&str>, name: &str, keyword: bool) -> FormKind {
    FormKind::Atom(Atom::Symbol(Symbol {
        package: pkg.map(String::from),
        name: name.into(),
        keyword,
        uninterned: false,
        internal: false,
    }))
}

#[test]
fn numbers_read_as_common_lisp_does() {
    let r = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    assert_eq!(
        kinds("42 -7 +3 10."),
        vec![
            FormKind::Atom(Atom::Int(42.into())),
            FormKind::Atom(Atom::Int((-7).into())),
            FormKind::Atom(Atom::Int(3.into())),
            FormKind::Atom(Atom::Int(10.into())),
        ]
    );
    assert_eq!(kinds("1/2 -3/6"), vec![FormKind::Atom(Atom::Ratio(r(1, 2))), FormKind::Atom(Atom::Ratio(r(-1, 2)))]);
    assert_eq!(
        kinds("0.2d0 1e3 1.0f0 .5 -2.5e-1"),
        vec![
            FormKind::Atom(Atom::Float(r(1, 5))),
            FormKind::Atom(Atom::Float(r(1000, 1))),
            FormKind::Atom(Atom::Float(r(1, 1))),
            FormKind::Atom(Atom::Float(r(1, 2))),
            FormKind::Atom(Atom::Float(r(-1, 4))),
        ]
    );
    // Not numbers: symbols.
    assert_eq!(kinds("1+ - +"), vec![sym(None, "1+", false), sym(None, "-", false), sym(None, "+", false)]);
}

#[test]
fn symbols_packages_keywords_and_escapes() {
    assert_eq!(
        kinds("Foo cpl:par desig:a :type ?var |odd Sym| a\\b keyword::zz Keyword:y"),
        vec![
            sym(None, "FOO", false),
            sym(Some("CPL"), "PAR", false),
            sym(Some("DESIG"), "A", false),
            sym(None, "TYPE", true),
            sym(None, "?VAR", false),
            sym(None, "odd Sym", false),
            sym(None, "Ab", false),
            sym(None, "ZZ", true),
            sym(None, "Y", true),
        ]
    );
    match &kinds("desig::a")[0] {
        FormKind::Atom(Atom::Symbol(s)) => assert!(s.internal && s.package.as_deref() == Some("DESIG")),
        k => panic!("{k:?}"),
    }
    match &kinds("#:gensym")[0] {
        FormKind::Atom(Atom::Symbol(s)) => assert!(s.uninterned && s.name == "GENSYM"),
        k => panic!("{k:?}"),
    }
}

#[test]
fn strings_chars_and_prefixes() {
    assert_eq!(kinds(r#""a\"b\\c""#), vec![FormKind::Str("a\"b\\c".into())]);
    assert_eq!(
        kinds(r"#\a #\Space #\Newline #\("),
        vec![FormKind::Char('a'), FormKind::Char(' '), FormKind::Char('\n'), FormKind::Char('('),]
    );
    let f = parse("'x `(a ,b ,@c) #'car #(1 2)").forms();
    assert_eq!(f[0].kind(), FormKind::Prefixed(SyntaxKind::QUOTE));
    assert_eq!(f[1].kind(), FormKind::Prefixed(SyntaxKind::QUASIQUOTE));
    let inner = &f[1].items()[0].items();
    assert_eq!(inner[1].kind(), FormKind::Prefixed(SyntaxKind::UNQUOTE));
    assert_eq!(inner[2].kind(), FormKind::Prefixed(SyntaxKind::UNQUOTE_SPLICING));
    assert_eq!(f[2].kind(), FormKind::Prefixed(SyntaxKind::FUNCTION));
    assert_eq!(f[3].kind(), FormKind::Vector);
    assert_eq!(f[3].items().len(), 2);
}

#[test]
fn comments_features_and_datum_comments() {
    let p = parse("; line\n#| outer #| nested |# still |# (a) #;(skipped) (b) #+sbcl (c) #-sbcl (d) #+(or foo seecer) (e) #+(and sbcl (not seecer)) (f)");
    assert!(p.errors.is_empty(), "{:?}", p.errors);
    let heads: Vec<String> = p.forms().iter().map(|f| f.items()[0].symbol_name().unwrap()).collect();
    assert_eq!(heads, vec!["A", "B", "C", "E"]);
}

#[test]
fn lossless_on_tricky_input() {
    for t in [
        "(a . b)\r\n\x0c(c)",
        "(unclosed (list",
        ")) stray",
        "\"unterminated",
        "#| unterminated",
        "#x1F #. weird",
        "(λ ünïcödé 'ok)",
        "'",
        "(a 'b ')",
        "#+",
    ] {
        assert_eq!(parse(t).text(), t);
    }
}

#[test]
fn one_broken_form_keeps_the_others() {
    let text = "(defun ok1 () 1)\n(defun broken (x\n  (+ x 1)\n(defun ok2 () 2)\n)\n(defun ok3 () 3)\n";
    let p = parse(text);
    assert_eq!(p.text(), text);
    assert!(!p.errors.is_empty());
    let names: Vec<String> = p
        .forms()
        .iter()
        .filter(|f| f.is_list())
        .filter_map(|f| f.items().get(1).and_then(|n| n.symbol_name()))
        .collect();
    assert_eq!(names, vec!["OK1", "BROKEN", "OK2", "OK3"]);
    let e = &p.errors[0];
    assert_eq!(u32::from(e.range.start()), 17, "{:?}", p.errors);
    assert!(p.errors.iter().any(|e| e.message.contains("unmatched")));
}

#[test]
fn load_targets_are_found() {
    let p = parse("(load \"wumpus-world.lisp\")\n(defun f ())\n(cl:load \"b.lisp\")");
    assert_eq!(load_targets(&p), vec!["wumpus-world.lisp", "b.lisp"]);
}

/// Every depth of nesting, by lists and by prefixes, reads in linear time: within the limit
/// without error, beyond it with exactly one error at the first node too deep.
#[test]
fn nesting_is_bounded_with_one_error() {
    let n = MAX_NESTING;
    let closed = |d: usize| format!("{}x{}", "(".repeat(d), ")".repeat(d));
    let p = parse(&closed(n));
    assert!(p.errors.is_empty(), "{:?}", p.errors);
    let quotes = format!("{}x", "'".repeat(n));
    assert!(parse(&quotes).errors.is_empty());
    for text in [
        closed(n + 1),
        closed(100_000),
        "(".repeat(100_000),
        format!("{}x", "'".repeat(100_000)),
        format!("{}x", "#+sbcl ".repeat(100_000)),
        format!("{}1{}", "(a '#(".repeat(40_000), ")".repeat(80_000)),
    ] {
        let t = std::time::Instant::now();
        let p = parse(&text);
        assert!(t.elapsed().as_secs_f64() < 5.0, "{:?}", t.elapsed());
        assert_eq!(p.text(), text);
        let msgs: Vec<&str> = p.errors.iter().map(|e| e.message.as_str()).collect();
        assert_eq!(msgs, vec![format!("nesting deeper than {n}")], "{}", &text[..40]);
        // Deeper elements are kept flat: no node is nested much deeper than the limit.
        let (mut depth, mut max) = (0usize, 0usize);
        for e in p.root().preorder() {
            match e {
                rowan::WalkEvent::Enter(_) => {
                    depth += 1;
                    max = max.max(depth);
                }
                rowan::WalkEvent::Leave(_) => depth -= 1,
            }
        }
        let depth = max;
        assert!(depth <= n + 3, "{depth}");
    }
    // The rest of the file is still read after a too-deep form that closes.
    let p = parse(&format!("{}\n(defun f ())", closed(5000)));
    assert_eq!(p.errors.len(), 1);
    assert_eq!(p.forms().len(), 2);
}

/// A ratio with a zero denominator is a reader error (as in Common Lisp), not a symbol.
#[test]
fn zero_denominator_is_a_reader_error() {
    for t in ["1/0", "-3/00", "+0/0"] {
        let p = parse(t);
        assert_eq!(p.errors.len(), 1, "{t}");
        assert_eq!(p.forms()[0].kind(), FormKind::Error, "{t}");
    }
    assert_eq!(parse("1/2 a/0 1/0a").errors.len(), 0);
}
