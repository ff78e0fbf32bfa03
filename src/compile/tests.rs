use super::*;

fn compile_one(text: &str) -> Output {
    let mut fs = FileSet::new();
    fs.insert("plan.lisp", text);
    Compiler::new().compile(&fs, "plan.lisp", &Options::default())
}

#[test]
fn listing1_compiles_with_unlets() {
    let out = compile_one("(let* ((a 10) (b 12))\n  (if (> a 0)\n    (* 3 (+ a b))\n    (* 3 b)))\n");
    assert!(out.errors().next().is_none(), "{:?}", out.diagnostics);
    let text = crate::ipvl::print(out.program.as_ref().unwrap(), false);
    assert!(text.contains("unlet a;") && text.contains("unlet b;"), "{text}");
}

#[test]
fn paths_normalize_lexically() {
    assert_eq!(normalize(Path::new("a/./b/../c.lisp")), "a/c.lisp");
    assert_eq!(resolve_load("examples/wumpus/plan.lisp", "wumpus-world.lisp"), "examples/wumpus/wumpus-world.lisp");
    assert_eq!(resolve_load("plan.lisp", "../x.lisp"), "../x.lisp");
    assert!(within("examples/w/a.lisp", "examples/w"));
    assert!(!within("examples/x.lisp", "examples/w"));
    assert!(!within("../x.lisp", "."));
    // A load that climbs out by exactly the root's depth normalises to a bare `..`.
    assert_eq!(resolve_load("a/plan.lisp", "../.."), "..");
    assert!(!within("..", "."));
    assert!(!within("/x.lisp", "."));
    assert!(within("x/../y.lisp", ".") && within("y.lisp", "."));
    assert!(!within("examples/wx/a.lisp", "examples/w"));
    assert!(!within("../../x.lisp", ".."));
    assert!(within("../x.lisp", ".."));
    assert!(within("/r/a.lisp", "/r") && !within("/ra.lisp", "/r") && !within("/", "/r"));
}
