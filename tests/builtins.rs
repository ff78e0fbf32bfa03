//! Built-in functions of the engine, checked symbolically against their defining properties
//! (so a wrong encoding shows up as a violation with a counterexample) and concretely.

use seecer::cancel::CancelToken;
use seecer::engine::{self, Options, Verdict};

fn run(text: &str) -> engine::RunResult {
    let prog = seecer::ipvl::parse("t.ipvl", text).unwrap_or_else(|d| panic!("{}", d[0]));
    engine::run(&prog, Options::default(), &CancelToken::new())
}

fn verified(text: &str) {
    let r = run(text);
    assert_eq!(r.verdict, Verdict::Verified, "{:?}\n{text}", r.violations);
}

const BOUNDS: &str = "sym a int;\nsym b int;\nc := a >= -20;\nassume c;\nc := a <= 20;\nassume c;\nc := b >= -7;\nassume c;\nc := b <= 7;\nassume c;\n";

#[test]
fn truncate_and_rem_satisfy_their_definition() {
    verified(&format!(
        "{BOUNDS}nz := b != 0;\nassume nz;\nq := truncate(a, b);\nr := rem(a, b);\n\
         p := q * b;\ns := p + r;\nok := s = a;\nassert ok;\n\
         ar := abs(r);\nab := abs(b);\nok := ar < ab;\nassert ok;\n\
         # the remainder has the dividend's sign (or is zero)\n\
         rn := r < 0;\nan := a < 0;\nrz := r = 0;\nsame := rn = an;\nok := same or rz;\nassert ok;\n"
    ));
}

#[test]
fn division_by_zero_in_truncate_is_reported() {
    let r = run(&format!("{BOUNDS}q := truncate(a, b);\n"));
    assert_eq!(r.verdict, Verdict::Violated);
    assert_eq!(r.violations[0].kind.as_str(), "division-by-zero");
}

#[test]
fn min_max_abs() {
    verified(&format!(
        "{BOUNDS}m := min(a, b);\nx := max(a, b, 3);\nok := m <= a;\nassert ok;\nok := m <= b;\nassert ok;\n\
         e1 := m = a;\ne2 := m = b;\nok := e1 or e2;\nassert ok;\nok := x >= 3;\nassert ok;\nok := x >= a;\nassert ok;\n\
         y := abs(a);\nok := y >= 0;\nassert ok;\nn := - a;\ne1 := y = a;\ne2 := y = n;\nok := e1 or e2;\nassert ok;\n"
    ));
}

#[test]
fn lists_symbols_and_designators() {
    verified(
        "sym a int;\nl := list(1, a, 3);\nn := length(l);\nok := n = 3;\nassert ok;\n\
         x := nth(1, l);\nok := x = a;\nassert ok;\nt := cdr(l);\nh := car(t);\nok := h = a;\nassert ok;\n\
         e := list();\nok := null(e);\nassert ok;\nk := cons(0, e);\nm := length(k);\nok := m = 1;\nassert ok;\n\
         r := reverse(l);\nf := car(r);\nok := f = 3;\nassert ok;\nap := append(l, r);\nn := length(ap);\nok := n = 6;\nassert ok;\n\
         l2 := list(1, a, 3);\nok := equal(l, l2);\nassert ok;\nl3 := set_nth(1, l2, 7);\nok := l3 = 7;\nassert ok;\nz := nth(1, l2);\nok := z = 7;\nassert ok;\n\
         s := symbol(\":WALKING\");\nt2 := symbol(\":WALKING\");\nok := s = t2;\nassert ok;\n\
         ty := symbol(\":TYPE\");\nkind := symbol(\"ACTION\");\nd := designator(kind, ty, s);\nv := desig_prop(d, ty);\nok := v = s;\nassert ok;\n\
         other := symbol(\":ARM\");\nw := desig_prop(d, other);\nok := null(w);\nassert ok;\n\
         tr := truthy(l);\nassert tr;\nnm := format(\"pit-~a-x\", 2);\nok := nm = \"pit-2-x\";\nassert ok;\n",
    );
}

#[test]
fn error_builtin_is_a_violation_with_its_message() {
    let r = run("sym a int;\nc := a > 3;\nif c goto bad;\ngoto done;\nbad:\nerror(\"too big: ~a\", a);\ndone:\n");
    assert_eq!(r.verdict, Verdict::Violated);
    let v = &r.violations[0];
    assert_eq!(v.kind.as_str(), "error");
    assert!(v.message.starts_with("too big: "), "{}", v.message);
}

#[test]
fn sym_display_names_name_counterexamples() {
    let r = run("i := 1;\nl:\nn := format(\"pit-~a-x\", i);\nsym p int n;\nc := p != 5;\nassert c;\ni := i + 1;\nk := i <= 2;\nif k goto l;\n");
    assert_eq!(r.verdict, Verdict::Violated);
    let names: Vec<&str> = r.violations[0].counterexample.iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(names, vec!["pit-1-x"]);
    let r = run("sym w int \"wumpus-x\";\nc := w != 2;\nassert c;\n");
    assert_eq!(r.violations[0].counterexample[0].0, "wumpus-x");
}

#[test]
fn type_errors_of_builtins() {
    let r = run("x := car(5);\n");
    assert_eq!(r.violations[0].kind.as_str(), "type-error");
    let r = run("sym i int;\nl := list(1, 2);\nx := nth(i, l);\n");
    assert_eq!(r.violations[0].kind.as_str(), "unsupported");
    let r = run("x := cons(1, 2);\n");
    assert_eq!(r.violations[0].kind.as_str(), "unsupported");
    let r = run("x := car(1, 2);\n");
    assert_eq!(r.violations[0].kind.as_str(), "arity");
}

#[test]
fn loc_comments_give_instruction_locations() {
    let p = seecer::ipvl::parse("c.ipvl", "x := 1;    # plan.lisp:7:3\nassert false;    # plan.lisp:9:5\n").unwrap();
    let r = engine::run(&p, Options::default(), &CancelToken::new());
    let v = &r.violations[0];
    assert_eq!((p.file(v.loc), v.loc.line, v.loc.col), ("plan.lisp", 9, 5));
}

/// Every built-in, called with each number of arguments from 0 to 4 and with arguments of
/// every kind (int, string, symbol, list, bool): a call either succeeds or ends its path with
/// exactly one violation, never one of kind `unknown-function` (a built-in's argument error
/// once fell back to "unknown function" and gave a second violation).
#[test]
fn argument_errors_give_one_violation_and_never_unknown_function() {
    let values = ["5", "\"s\"", "sy", "li", "true"];
    let mut checked = 0;
    for name in engine::BUILTINS {
        for n in 0..=4usize {
            for v in values {
                let args = vec![v; n].join(", ");
                let r = run(&format!("sy := symbol(\"X\");\nli := list(1, 2);\nx := {name}({args});\n"));
                let kinds: Vec<&str> = r.violations.iter().map(|v| v.kind.as_str()).collect();
                assert!(kinds.len() <= 1, "{name}({args}): {kinds:?}");
                assert!(!kinds.contains(&"unknown-function"), "{name}({args}): {kinds:?}");
                checked += 1;
            }
        }
    }
    let r = run("x := no_such_builtin(1);\n");
    assert_eq!(r.violations.iter().map(|v| v.kind.as_str()).collect::<Vec<_>>(), ["unknown-function"]);
    assert!(checked > 500);
}

/// What `format` cannot print exactly is `unsupported`, never a guess.
#[test]
fn format_reports_what_it_cannot_print() {
    for (prog, what) in [
        ("sym r real;\ns := format(\"~a\", r);\n", "symbolic real"),
        ("sym n int;\ns := format(\"~x\", n);\n", "base 16"),
        ("s := format(\"~5d\", 3);\n", "`~5d`"),
        ("sym n int;\ns := format(\"~a\", n);\nsym p int s;\n", "`sym` name"),
        ("sym n int;\na := format(\"~a\", n);\nb := format(\"~a!\", n);\nm := string_mismatch(a, b);\n", "mismatch"),
        ("sym n int;\ns := format(\"~a\", n);\ny := symbol(s);\n", "symbolic string"),
    ] {
        let r = run(prog);
        assert_eq!(r.violations.len(), 1, "{prog}");
        assert_eq!(r.violations[0].kind.as_str(), "unsupported", "{prog}");
        assert!(r.violations[0].message.contains(what), "{prog}: {}", r.violations[0].message);
    }
}

/// `error`'s message shows symbolic values as the counterexample has them.
#[test]
fn error_message_is_evaluated_under_the_counterexample() {
    let r = run("sym a int;\nc := a = 7;\nif c goto bad;\ngoto done;\nbad:\nl := list(a, true);\nerror(\"bad ~a in ~s\", a, l);\ndone:\n");
    assert_eq!(r.violations[0].message, "bad 7 in (7 T)");
    // A long list of symbolic numbers may cross column 80: unsupported only where it can.
    let r = run("sym a int;\nc := a < 1000;\nassume c;\nl := list(a, a);\ns := format(\"~a\", l);\n");
    assert_eq!(r.verdict, Verdict::Violated);
    assert_eq!(r.violations[0].kind.as_str(), "unsupported");
    verified("sym a int;\nc := a < 1000;\nassume c;\nc := a > -1000;\nassume c;\nl := list(a, a);\ns := format(\"~a\", l);\n");
}

/// Designators print as CRAM's `print-object` does: the quantifier and class, then one
/// `(KEY VALUE)` line per property, keywords without their colon.
#[test]
fn designators_print_as_cram_does() {
    use seecer::engine::format::format_term;
    use seecer::engine::value::{Designator, Value};
    use seecer::term::{Const, Term};
    use std::sync::Arc;
    let d = Value::Desig(Arc::new(Designator {
        kind: Arc::from("ACTION"),
        props: vec![
            (Arc::from(":TYPE"), Value::Symbol(Arc::from(":WALKING"))),
            (Arc::from(":TO"), Value::Scalar(Term::string("x"))),
        ],
    }));
    let r = format_term("~a|~s", &[d.clone(), d]).unwrap();
    let want = "#<A ACTION\n    (TYPE WALKING)\n    (TO x)>|#<A ACTION\n    (TYPE WALKING)\n    (TO \"x\")>";
    assert_eq!(r.text.as_const(), Some(&Const::Str(Arc::from(want))));
}
