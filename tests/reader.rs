//! The Lisp reader's invariants, by property tests: lossless on every input, no panic, and a
//! file with one broken top-level form still yields every other top-level form.

use proptest::prelude::*;
use seecer::syntax::parse;

fn lispy() -> impl Strategy<Value = String> {
    proptest::collection::vec(
        prop_oneof![
            Just("(".to_string()),
            Just(")".to_string()),
            Just(" ".to_string()),
            Just("\n".to_string()),
            Just("'".to_string()),
            Just("`".to_string()),
            Just(",".to_string()),
            Just(",@".to_string()),
            Just("#'".to_string()),
            Just("#(".to_string()),
            Just("#+".to_string()),
            Just("#-".to_string()),
            Just("#;".to_string()),
            Just("#|".to_string()),
            Just("|#".to_string()),
            Just(";".to_string()),
            Just("\"".to_string()),
            Just("\\".to_string()),
            Just("|".to_string()),
            Just("#\\".to_string()),
            Just("#:".to_string()),
            Just(":".to_string()),
            Just(".".to_string()),
            Just("\r\n".to_string()),
            Just("\x0c".to_string()),
            "[a-z0-9+*/?-]{1,6}",
            "\\PC{1,3}",
        ],
        0..60,
    )
    .prop_map(|v| v.concat())
}

/// A well-formed top-level form named `name`, spanning a few lines.
fn form(name: &str, body: &str) -> String {
    format!("(defun {name} (x)\n  \"doc\" ; comment\n  (let ((y '(1 2 . 3)))\n    {body}))\n")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, .. ProptestConfig::default() })]

    #[test]
    fn lossless_and_never_panics(text in lispy()) {
        let p = parse(&text);
        prop_assert_eq!(p.text(), text);
    }

    #[test]
    fn arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        let text = String::from_utf8_lossy(&bytes).into_owned();
        prop_assert_eq!(parse(&text).text(), text);
    }

    #[test]
    fn one_broken_form_leaves_the_others(
        n in 2usize..6,
        broken in 0usize..6,
        how in 0usize..5,
        // `"` and `|` open tokens that run to their closing character across lines, as in
        // Common Lisp, so they are tested by `how == 3` only.
        junk in "[()'`,#;a-z ]{1,8}",
    ) {
        let broken = broken % n;
        let mut text = String::new();
        for i in 0..n {
            let mut f = form(&format!("f{i}"), "(+ x y)");
            if i == broken {
                f = match how {
                    0 => f.replacen("))\n", ")\n", 1),          // a missing `)`
                    1 => f.replacen("(+ x y)", "(+ x y", 1),    // missing `)` inside
                    2 => f.replacen("(+ x y)", "(+ x y)))", 1), // extra `)`
                    3 => f.replacen("\"doc\"", "\"doc", 1),    // unterminated string
                    _ => f.replacen("(+ x y)", &format!("(+ x {junk})"), 1),
                };
            }
            text.push_str(&f);
        }
        let p = parse(&text);
        prop_assert_eq!(p.text(), text.clone());
        let names: Vec<String> = p
            .forms()
            .iter()
            .filter(|f| f.is_list())
            .filter_map(|f| f.items().get(1).and_then(|x| x.symbol_name()))
            .collect();
        for i in 0..n {
            // An unterminated string swallows the rest of the file: Lisp itself reads it so.
            if how == 3 && i > broken {
                continue;
            }
            let want = format!("F{i}");
            prop_assert!(names.contains(&want), "{} missing from {:?} in\n{}", want, names, text);
        }
    }
}
