//! The CPL compiler: the paper's listings, incremental recompilation, `load`, `--set`, and a
//! message and span for every unsupported form and compile error.

mod common;

use seecer::cancel::CancelToken;
use seecer::compile::{Compiler, FileSet, Options, Output, Severity};
use seecer::engine::{self, Verdict};
use std::process::Command;

fn compile(text: &str) -> Output {
    let mut fs = FileSet::new();
    fs.insert("plan.lisp", text);
    Compiler::new().compile(&fs, "plan.lisp", &Options::default())
}

fn verify(text: &str) -> engine::RunResult {
    let out = compile(text);
    let prog = out.program.unwrap_or_else(|| panic!("{:?}", out.diagnostics));
    engine::run(&prog, engine::Options::default(), &CancelToken::new())
}

#[test]
fn listing1_is_listing7() {
    let l1 = std::fs::read_to_string("examples/cpl/listing1.lisp").unwrap();
    let out = compile(&l1);
    let ipvl = seecer::ipvl::print(out.program.as_ref().unwrap(), false);
    assert!(ipvl.contains("a := 10;") && ipvl.contains("b := 12;"), "{ipvl}");
    assert!(ipvl.contains("unlet a;") && ipvl.contains("unlet b;"), "{ipvl}");
    // Same result as Listing 7, whose `_result` is 66.
    let r = verify(&format!(
        "(assert (= {} 66) () \"listing 1 computes 66\")",
        l1.lines().filter(|l| !l.starts_with(';')).collect::<Vec<_>>().join("\n")
    ));
    assert_eq!(r.verdict, Verdict::Verified);
    let l7 = seecer::ipvl::parse("l7.ipvl", &std::fs::read_to_string("examples/ipvl/listing7.ipvl").unwrap()).unwrap();
    assert_eq!(engine::run(&l7, engine::Options::default(), &CancelToken::new()).verdict, Verdict::Verified);
    // And a wrong expectation is caught.
    let r = verify("(assert (= (let* ((a 10) (b 12)) (if (> a 0) (* 3 (+ a b)) (* 3 b))) 36))");
    assert_eq!(r.verdict, Verdict::Violated);
}

#[test]
fn listings_2_and_8_compile_and_verify() {
    for (f, func) in
        [("examples/cpl/listing2.lisp", "place_object"), ("examples/cpl/listing8.lisp", "is_neighborhood_safe")]
    {
        let out = compile(&std::fs::read_to_string(f).unwrap());
        let prog = out.program.as_ref().unwrap_or_else(|| panic!("{f}: {:?}", out.diagnostics));
        assert!(prog.functions.iter().any(|x| prog.name(x.name) == func), "{f}");
        let r = engine::run(prog, engine::Options::default(), &CancelToken::new());
        assert_eq!(r.verdict, Verdict::Verified, "{f}: {:?}", r.violations);
    }
    // Every interleaving of `par` is explored: no hint about a single one.
    let out = compile(&std::fs::read_to_string("examples/cpl/listing2.lisp").unwrap());
    assert!(!out.diagnostics.iter().any(|d| d.severity == Severity::Hint), "{:?}", out.diagnostics);
}

#[test]
fn editing_one_defun_recompiles_only_it() {
    let a = "(defun f (x) (* x 2))\n(defun g (x) (+ (f x) 1))\n(defparameter *p* 3)\n(assert (= (g 1) 3))\n";
    let mut fs = FileSet::new();
    fs.insert("plan.lisp", a);
    let mut c = Compiler::new();
    let o1 = c.compile(&fs, "plan.lisp", &Options::default());
    assert_eq!((o1.compiled_forms, o1.reused_forms), (4, 0));
    // Same text: nothing to do.
    let o2 = c.compile(&fs, "plan.lisp", &Options::default());
    assert_eq!((o2.compiled_forms, o2.reused_forms), (0, 4));
    // Edit f's body, adding lines (so the forms after it move): only f is recompiled.
    let b = a.replace("(* x 2)", "\n\n  (* x 3)");
    fs.insert("plan.lisp", &b);
    let o3 = c.compile(&fs, "plan.lisp", &Options::default());
    assert_eq!((o3.compiled_forms, o3.reused_forms), (1, 3));
    // Positions of the moved forms are still right.
    let prog = o3.program.unwrap();
    let r = engine::run(&prog, engine::Options::default(), &CancelToken::new());
    assert_eq!(r.verdict, Verdict::Violated);
    assert_eq!((r.violations[0].loc.line, r.violations[0].loc.col), (6, 1));
    // Changing f's signature recompiles its callers too.
    let c2 = b.replace("(defun f (x)", "(defun f (x &optional y)");
    fs.insert("plan.lisp", &c2);
    let o4 = c.compile(&fs, "plan.lisp", &Options::default());
    assert_eq!((o4.compiled_forms, o4.reused_forms), (2, 2));
}

#[test]
fn load_resolves_against_the_loading_file_and_stays_in_the_root() {
    let mut fs = FileSet::new();
    fs.insert("p/plan.lisp", "(load \"lib/a.lisp\")\n(assert (= (a-fn) 2))\n");
    fs.insert("p/lib/a.lisp", "(load \"b.lisp\")\n(defun a-fn () (+ (b-fn) 1))\n");
    fs.insert("p/lib/b.lisp", "(defun b-fn () 1)\n");
    let out = Compiler::new().compile(&fs, "p/plan.lisp", &Options::default());
    let prog = out.program.unwrap_or_else(|| panic!("{:?}", out.diagnostics));
    assert_eq!(prog.files, vec!["p/plan.lisp", "p/lib/a.lisp", "p/lib/b.lisp"]);
    assert_eq!(engine::run(&prog, engine::Options::default(), &CancelToken::new()).verdict, Verdict::Verified);

    let mut fs = FileSet::new();
    fs.insert("p/plan.lisp", "(defun x () 1)\n  (load \"../outside.lisp\")\n");
    fs.insert("outside.lisp", "(defun y () 2)\n");
    let out = Compiler::new().compile(&fs, "p/plan.lisp", &Options::default());
    let e = out.errors().next().unwrap();
    assert!(e.message.contains("outside the project root"), "{e}");
    assert_eq!((e.line, e.col), (2, 3));
    // With a wider root it loads.
    let out = Compiler::new().compile(&fs, "p/plan.lisp", &Options { root: Some(".".into()), set: vec![] });
    assert!(out.program.is_some(), "{:?}", out.diagnostics);

    let mut fs = FileSet::new();
    fs.insert("a.lisp", "(load \"b.lisp\")\n");
    fs.insert("b.lisp", "(load \"a.lisp\")\n");
    let out = Compiler::new().compile(&fs, "a.lisp", &Options::default());
    let e = out.errors().next().unwrap();
    assert!(e.message.contains("load cycle"), "{e}");
    assert_eq!((e.file.as_str(), e.line, e.col), ("b.lisp", 1, 1));

    let mut fs = FileSet::new();
    fs.insert("a.lisp", "(load \"missing.lisp\")\n");
    let out = Compiler::new().compile(&fs, "a.lisp", &Options::default());
    assert_eq!(out.missing, vec!["missing.lisp"]);
    assert!(out.errors().next().unwrap().message.contains("no such file"));
}

#[test]
fn set_replaces_initial_values() {
    let text = "(defparameter *size* 4)\n(defvar *pits* (+ 1 0))\n(assert (= (* *size* *pits*) 4) () \"product\")\n";
    let mut fs = FileSet::new();
    fs.insert("plan.lisp", text);
    let run = |set: Vec<(&str, &str)>| {
        let opts = Options { root: None, set: set.into_iter().map(|(a, b)| (a.to_string(), b.to_string())).collect() };
        let out = Compiler::new().compile(&fs, "plan.lisp", &opts);
        out.program
            .map(|p| engine::run(&p, engine::Options::default(), &CancelToken::new()).verdict)
            .ok_or(out.diagnostics)
    };
    assert_eq!(run(vec![]), Ok(Verdict::Verified));
    assert_eq!(run(vec![("size", "5")]), Ok(Verdict::Violated));
    assert_eq!(run(vec![("size", "2"), ("pits", "2")]), Ok(Verdict::Verified));
    let e = run(vec![("nope", "1")]).unwrap_err();
    assert!(e[0].message.contains("defines no `*nope*`"), "{e:?}");
    let e = run(vec![("size", "(1")]).unwrap_err();
    assert!(
        e.iter().any(|d| d.message.contains("--set value `(1` does not read as a Lisp value") && d.line == 1),
        "{e:?}"
    );
}

/// Every unsupported form and compile error: its message and where it points.
#[test]
fn errors_have_messages_and_spans() {
    let cases: &[(&str, &str, u32, u32)] = &[
        (
            "(progn\n  (try-each-in-order (x '(1)) (x)))",
            "`try-each-in-order` is not in the verifiable subset yet",
            2,
            3,
        ),
        ("(try-each-in-order (x '(1)) (x))", "`try-each-in-order` is not in the verifiable subset yet", 1, 1),
        ("(cpl:retry)", "`retry` outside `with-failure-handling`", 1, 1),
        ("(cpl:fail 'undefined-type)", "unknown condition type `undefined-type`", 1, 1),
        ("(make-fluent :value 1)", "`make-fluent` is not in the verifiable subset yet", 1, 1),
        ("(wait-for x)", "`wait-for` is not in the verifiable subset yet", 1, 1),
        ("(whenever (x) (y))", "`whenever` is not in the verifiable subset yet", 1, 1),
        ("(defun f (&whole w x) x)", "`&whole` is not in the verifiable subset yet", 1, 11),
        ("(let ((x 1)) (lambda (y) y))", "lambda expressions are not in the verifiable subset yet", 1, 14),
        ("(funcall f 1)", "`funcall` of a computed function", 1, 10),
        ("(list #'car)", "`#'f`) is only supported as the first argument of `funcall`", 1, 7),
        ("(list (function car))", "`#'f`) is only supported as the first argument of `funcall`", 1, 7),
        ("(quote)", "`quote` takes", 1, 1),
        (
            "(string= \"ab\" \"ac\" :end1 1)",
            "`string=` with `:start`/`:end` bounds is not in the verifiable subset",
            1,
            20,
        ),
        (
            "(string< \"ab\" \"ac\" :start2 1)",
            "`string<` with `:start`/`:end` bounds is not in the verifiable subset",
            1,
            20,
        ),
        ("(string-upcase \"ab\" :start 1)", "`string-upcase` with `:start`/`:end` bounds", 1, 21),
        ("(string= \"ab\" \"ac\" :bogus 1)", "`string=` takes 2 arguments, got 4", 1, 1),
        ("(setq x #(1 2))", "vectors (`#(…)`) are not in the verifiable subset yet", 1, 9),
        ("(list '(1 . 2))", "dotted lists are not in the verifiable subset yet", 1, 8),
        (
            "(setf (gethash k h) 1)",
            "only variables and `(car l)`, `(first l)`, `(second l)`, `(third l)`, `(nth i l)` can be assigned",
            1,
            7,
        ),
        ("(setq t 1)", "cannot assign to a constant", 1, 7),
        // hunt7 002: SBCL takes `ctypecase`'s key as a place (a `case` key does not compile there).
        (
            "(let ((n 0))\n  (ctypecase (case n (0 1.0) (t 2)) (real 'r)))",
            "`ctypecase` takes its key as a place",
            2,
            14,
        ),
        ("(let ((n 0)) (ctypecase (let ((m n)) m) (real 'r)))", "`ctypecase` takes its key as a place", 1, 25),
        ("(ctypecase (if t 1 (error \"x\")) (real 'r))", "`ctypecase` takes its key as a place", 1, 12),
        ("(ctypecase 'x (symbol 's))", "`ctypecase` takes its key as a place", 1, 12),
        ("(ctypecase (+ 1 2) (real 'r))", "`ctypecase` takes its key as a place", 1, 12),
        // review7 6: past every format's range at once (`1e123456` was read as a symbol).
        ("(list 1e99999)", "reader-error: the float `1e99999` is too large", 1, 7),
        ("(list 1d123456)", "reader-error: the float `1d123456` is too large", 1, 7),
        ("(list 1e1234567890123456789012)", "reader-error: the float", 1, 7),
        ("(list -1e-99999)", "is -0.0: seecer does not model negative zero", 1, 7),
        ("(setq x)", "`setq`/`setf` need place/value pairs", 1, 1),
        ("(if)", "`if` takes 2 or 3 arguments, got 0", 1, 1),
        ("(return-from nowhere 1)", "no enclosing block named `nowhere`", 1, 1),
        ("(return 1)", "no enclosing block named `nil`", 1, 1),
        ("(defun f (x) (defun g () 1))", "`defun` inside another form is not in the verifiable subset yet", 1, 14),
        ("(progn (load \"x.lisp\"))", "`load` is only supported at top level", 1, 8),
        ("(load x)", "`load` takes one literal file name", 1, 1),
        ("(assert (> 1 0) (x) \"m\")", "`assert` with places to correct is not in the verifiable subset", 1, 17),
        ("(assert (> 1 0) () 42)", "the message of `assert` must be a string", 1, 20),
        ("(sym-int 'x 1)", "`sym-int` takes a name and optionally LOW and HIGH bounds", 1, 1),
        ("(sym-int)", "`sym-int` takes a name and optionally LOW and HIGH bounds", 1, 1),
        ("(an)", "a designator needs a kind", 1, 1),
        ("(an action type)", "a designator property must be `(key value)`", 1, 12),
        ("(:key 1)", "a keyword cannot be called", 1, 2),
        ("((f) 1)", "the head of a form must be a symbol", 1, 2),
        ("(cond (t 1) x)", "a `cond` clause must be a list", 1, 13),
        ("(case 1 x)", "a `case` clause must be a list", 1, 9),
        ("(case 1 (t 1) (1 2))", "a `t` or `otherwise` clause must be the last clause", 1, 10),
        ("(case 1 (otherwise 1) (1 2))", "a `t` or `otherwise` clause must be the last clause", 1, 10),
        ("(typecase 1 (otherwise 1) (integer 2))", "a `t` or `otherwise` clause must be the last clause", 1, 14),
        ("(defun f (&key a) a)\n(f x 2)", "expected a keyword: keyword arguments must be literal", 2, 4),
        ("(defun f (x (y)) x)", "a required parameter must be a symbol", 1, 13),
        ("(defun 3 () 1)", "expected a function name", 1, 1),
        ("(defvar 3)", "expected a variable name", 1, 1),
        ("(let ((x 1 2)) x)", "a `let` binding is `(variable value)`", 1, 7),
        ("(let* ((x 1) (y 2 3)) x)", "a `let` binding is `(variable value)`", 1, 14),
        ("(defun f (&optional a &optional b) a)", "`&optional` is out of place", 1, 23),
        ("(defconstant +k+ 1)\n(setq +k+ 2)", "cannot assign `+k+`: it is a constant", 2, 7),
        ("(defconstant +k+ 1)\n(defun f () (setf +k+ 2))", "cannot assign `+k+`: it is a constant", 2, 19),
        ("(defconstant +k+ 1)\n(let ((+k+ 2)) +k+)", "cannot bind `+k+`: it is a constant", 2, 7),
        ("(let ((3 1)) 1)", "expected a variable name", 1, 7),
        ("(dotimes (i) 1)", "expected `(var count [result])`", 1, 10),
        ("(dolist x 1)", "expected `(var list [result])`", 1, 9),
        ("(+ 1 . 2)", "a dot is only allowed inside a list", 1, 6),
        ("(defun f (x)\n  (+ x 1)\n(defun g () 2)", "unclosed `(`", 1, 1),
        ("(f))", "unmatched `)`", 1, 4),
        ("(f \"abc)", "unterminated string", 1, 4),
        ("#x1F", "unsupported `#` reader syntax", 1, 1),
        ("'", "expected a form after this", 1, 1),
        ("(list (quote a b))", "`quote` takes 1 argument, got 2", 1, 7),
        ("(list ,x)", "a comma outside of a backquote", 1, 7),
        ("(block)", "`block` needs a name", 1, 1),
        ("(block 3 1)", "a block name must be a symbol", 1, 8),
        ("(return-from)", "`return-from` needs a block name", 1, 1),
        ("(prog1)", "`prog1` needs a form", 1, 1),
        ("(funcall)", "`funcall` needs a function", 1, 1),
        ("(format)", "`format` needs a destination", 1, 1),
        ("(assert)", "`assert` needs a test form", 1, 1),
        ("(when)", "expected a condition", 1, 1),
        ("(case)", "`case` needs a key form", 1, 1),
        ("(let)", "`let` needs a binding list", 1, 1),
        ("(let x 1)", "expected a list of bindings", 1, 6),
        ("(dotimes)", "`dotimes` needs `(var count)`", 1, 1),
        ("(dolist)", "`dolist` needs `(var list)`", 1, 1),
        ("(flet)", "expected function definitions", 1, 1),
        ("(flet ((f)) 1)", "expected `(name (params…) body…)`", 1, 8),
        ("(setf 1 2)", "this place cannot be assigned", 1, 7),
        (
            "(setf (cdr (list 1)) 2)",
            "only variables and `(car l)`, `(first l)`, `(second l)`, `(third l)`, `(nth i l)` can be assigned",
            1,
            7,
        ),
        ("(sym-int '(1) 0 1)", "the name of `sym-int` must be a quoted symbol or a string", 1, 10),
        ("(an action (3 x))", "a property key must be a symbol", 1, 13),
        ("(an 3)", "a designator kind must be a symbol", 1, 5),
        ("(defun f (&rest a &rest b) a)", "only one `&rest` parameter is allowed", 1, 19),
        ("(defun f 3 1)", "expected a parameter list", 1, 10),
        ("(defun f (&optional (3)) 1)", "expected a parameter name", 1, 21),
        ("(let ((x 1)) (defvar *y* 2))", "`defvar` inside another form is not in the verifiable subset yet", 1, 14),
        ("(push 1)", "`push` takes 2 arguments, got 1", 1, 1),
        ("(the fixnum)", "`the` takes 2 arguments, got 1", 1, 1),
        ("`(a ,)", "expected a form after this", 1, 5),
        ("(if 1 2 3 4)", "`if` takes 2 or 3 arguments, got 4", 1, 1),
        ("(print '(x `y))", "a backquote inside quoted data is not in the verifiable subset yet", 1, 12),
        ("(print '(a (b ,c)))", "a comma is only allowed inside a backquote", 1, 15),
        ("(print `(a `(b ,c)))", "a backquote inside a backquote is not in the verifiable subset yet", 1, 12),
        ("(defun f (x &body b) b)", "`&body` is only allowed in macro lambda lists", 1, 13),
        ("(defun f (&key a &optional b) a)", "`&optional` is out of place in this lambda list", 1, 18),
        ("(defun f (&aux a &rest b) a)", "`&rest` is out of place in this lambda list", 1, 18),
        ("(defun f (&optional a &allow-other-keys) a)", "`&allow-other-keys` must follow `&key`", 1, 23),
        ("(defun f (&key a &allow-other-keys b) a)", "no parameters may follow `&allow-other-keys`", 1, 36),
        ("(defun f (&rest) 1)", "`&rest` needs a variable", 1, 11),
        ("(defun f (&rest &key a) 1)", "`&rest` needs a variable", 1, 11),
        ("(defun f (&rest a b) 1)", "`&rest` takes exactly one variable", 1, 19),
        ("(defun f (x &optional x) x)", "the parameter `x` appears twice", 1, 23),
        ("(defun f (&optional (a 1 a)) a)", "the parameter `a` appears twice", 1, 26),
        ("(defun f (&key ((a) 1)) a)", "expected `(:keyword variable)`", 1, 17),
        ("(defun f (&optional (a 1 2)) a)", "expected a variable name", 1, 26),
        ("(defun f (&aux (a 1 2)) a)", "a parameter is `(name [default [supplied-p]])`", 1, 16),
        ("(defun f (:k) 1)", "expected a parameter name", 1, 11),
        (
            "(defun f (&key a) a)\n(f :allow-other-keys x :b 1)",
            "the value of `:allow-other-keys` must be a constant",
            2,
            22,
        ),
        ("(defun f (x) x)\n(defun f (x y) x)", "`f` is defined again with a different lambda list", 2, 1),
        (
            "(defun f (x) (def-plan g () 1))",
            "`def-plan` inside another form is not in the verifiable subset yet",
            1,
            14,
        ),
        ("(progn (def-cram-function g () 1))", "`def-cram-function` inside another form", 1, 8),
        ("(when t (def-top-level-cram-function g () 1))", "`def-top-level-cram-function` inside another form", 1, 9),
        ("(let () (defparameter *p* 1))", "`defparameter` inside another form", 1, 9),
        ("(defun f () (in-package :foo))", "`in-package` inside another form", 1, 13),
        ("(defmacro m (x) x)", "`defmacro` is not in the verifiable subset yet", 1, 1),
        ("(defun f () (defmacro m (x) x))", "`defmacro` is not in the verifiable subset yet", 1, 13),
        ("(defstruct point x y)", "`defstruct` is not in the verifiable subset yet", 1, 1),
        (
            "(sym-int 'x 0)",
            "`sym-int` takes a name and optionally LOW and HIGH bounds, e.g. `(sym-int 'x 0 3)`; got 2 arguments",
            1,
            1,
        ),
        ("(sym-int 'x 0 1 2)", "`sym-int` takes a name and optionally LOW and HIGH bounds", 1, 1),
        ("(sym-real 'x 0)", "`sym-real` takes a name and optionally LOW and HIGH bounds", 1, 1),
        ("(sym-bool 'b 0 1)", "`sym-bool` takes one argument, a name, e.g. `(sym-bool 'b)`; got 3", 1, 1),
        ("(sym-bool)", "`sym-bool` takes one argument, a name", 1, 1),
        ("(sym-int 3)", "the name of `sym-int` must be a quoted symbol or a string", 1, 10),
        ("(sym-bool nil)", "the name of `sym-bool` must be a quoted symbol or a string", 1, 11),
        ("(sym-real '3)", "the name of `sym-real` must be a quoted symbol or a string", 1, 11),
        ("(sym-int 'x 0 2.5)", "the bounds of `sym-int` must be integers", 1, 15),
        ("(sym-int 'x 1/2 3)", "the bounds of `sym-int` must be integers", 1, 13),
        ("(sym-int 'x \"0\" 3)", "the bounds of `sym-int` must be integers", 1, 13),
        ("(sym-real 'x :a 3)", "the bounds of `sym-real` must be numbers", 1, 14),
        (
            "(defun f () 1)\n(multiple-value-bind (a b) (f) a)",
            "`multiple-value-bind` of this form is not in the verifiable subset yet",
            2,
            28,
        ),
        (
            "(multiple-value-list (if t 1 2))",
            "`multiple-value-list` of this form is not in the verifiable subset yet",
            1,
            22,
        ),
        ("(nth-value k (floor 1 2))", "`nth-value` with a computed index", 1, 12),
        ("(multiple-value-bind (1) 2)", "expected a variable name", 1, 23),
        ("(typep 1 x)", "`typep` of a computed type", 1, 10),
        ("(typep 1 'vector)", "the type `vector` is not in the verifiable subset yet", 1, 11),
        ("(typecase 1 ((integer a) 1))", "an integer type bound must be an integer or `*`", 1, 23),
        ("(etypecase 1 (otherwise 1))", "the type `otherwise` is not in the verifiable subset yet", 1, 15),
        ("(typecase)", "`typecase` needs a key form", 1, 1),
        ("(error 'my-error :x 1)", "`error` with a condition type is not in the verifiable subset yet", 1, 8),
        ("(error (quote simple-error))", "`error` with a condition type is not in the verifiable subset yet", 1, 8),
        ("(catch)", "`catch` needs a tag", 1, 1),
        ("(print 1 s)", "`print` takes an object and an optional stream `t` or `nil`", 1, 1),
        ("(terpri 1 2)", "`terpri` takes an optional stream `t` or `nil`", 1, 1),
        ("(throw 'a)", "`throw` takes 2 arguments, got 1", 1, 1),
        ("(unwind-protect)", "`unwind-protect` needs a form", 1, 1),
        ("(defvar *v* 1)\n(an action (pose (list *v*)))", "the special variable `*v*` in a designator", 2, 24),
        ("(an action (pose (when ?x (k ?x))))", "`when` in a designator is not in the verifiable subset yet", 1, 18),
        ("(an action (pose `(1 ,x)))", "this designator property value is not in the verifiable subset yet", 1, 18),
    ];
    let failures = common::plan::error_table(cases);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Violations name variables and functions as the plan spells them, never by their IPVL names.
#[test]
fn run_time_messages_use_the_plans_names() {
    let cases: &[(&str, &str)] = &[
        ("(print *never-defined*)", "undefined variable `*never-defined*`"),
        ("(defun f () *late*)\n(f)\n(defvar *late* 1)", "undefined variable `*late*`"),
        ("(print foo-bar)", "undefined variable `foo-bar`"),
        ("(defun f () (+ 1 never-set))\n(f)", "undefined variable `never-set`"),
        ("(list-stuff 1)", "call of unknown function `list-stuff`"),
        ("(truthy 1)", "call of unknown function `truthy`"),
        ("(defun g () (h))\n(g)\n(defun h () 1)", "call of unknown function `h`"),
        ("(later 1)\n(defun later (x) x)", "call of unknown function `later`"),
        ("(defun two (a b) (+ a b))\n(two 1)", "`two` was called with the wrong number of arguments"),
        ("(defun opt (a &optional b) a)\n(opt 1 2 3)", "`opt` was called with the wrong number of arguments"),
        ("(defun k (&key a) a)\n(k :b 1)", "`k` was called with the wrong number of arguments"),
        ("(defun k (&key a) a)\n(k :a)", "`k` was called with the wrong number of arguments"),
        ("(flet ((step-it (x) x)) (step-it))", "`step-it` was called with the wrong number of arguments"),
        (
            "(let ((y 1)) (flet ((g (a &optional b) (+ a y))) (g 1 2 3)))",
            "`g` was called with the wrong number of arguments",
        ),
        // A built-in's failed check is one violation (not also an unknown function), named as
        // the plan writes it.
        ("(let ((x 5)) (setf (nth 0 x) 1))", "`(setf nth)` needs a list, got int"),
        ("(car 5)", "`car` needs a list, got int"),
        // A built-in function called with the wrong number of arguments: a warning, then an
        // `arity` violation when the call runs (as SBCL's program-error).
        ("(car 1 2)", "`car` was called with 2 arguments"),
        ("(not)", "`not` was called with 0 arguments"),
        ("(min)", "`min` was called with 0 arguments"),
        ("(-)", "`-` was called with 0 arguments"),
        ("(=)", "`=` was called with 0 arguments"),
        ("(mod 1)", "`mod` was called with 1 argument"),
        ("(1+)", "`1+` was called with 0 arguments"),
        ("(zerop 1 2)", "`zerop` was called with 2 arguments"),
        ("(second)", "`second` was called with 0 arguments"),
        ("(funcall #'max)", "`max` was called with 0 arguments"),
        ("(desig-prop-value 1)", "`desig-prop-value` was called with 1 argument"),
        ("(member 1)", "`member` was called with 1 argument"),
        ("(assoc 1)", "`assoc` was called with 1 argument"),
        (
            "(defconstant +k+ 1)\n(let ((x (list 1))) (setf (nth 3 x) 1))",
            "`(setf nth)`: index 3 is past the end of a list of length 1: the value nil is not a cons",
        ),
        (
            "(let ((x nil)) (setf (car x) 1))",
            "`(setf car)`: index 0 is past the end of a list of length 0: the value nil is not a cons",
        ),
        ("(defvar *u*)\n(print *u*)", "undefined variable `*u*`"),
    ];
    let mut failures = Vec::new();
    for (src, msg) in cases {
        let r = verify(src);
        let msgs: Vec<&str> = r.violations.iter().map(|v| v.message.as_str()).collect();
        if msgs.as_slice() != [*msg] {
            failures.push(format!("{src:?}: {msgs:?}, expected [{msg:?}]"));
        }
        // The printed IPVL (what `seecer compile` writes) carries the names for `seecer run`.
        let printed = seecer::ipvl::print(compile(src).program.as_ref().unwrap(), true);
        let back = seecer::ipvl::parse("plan.ipvl", &printed).unwrap();
        assert_eq!(seecer::ipvl::print(&back, true), printed, "{src:?}");
        let r = engine::run(&back, engine::Options::default(), &CancelToken::new());
        let msgs: Vec<&str> = r.violations.iter().map(|v| v.message.as_str()).collect();
        if msgs.as_slice() != [*msg] {
            failures.push(format!("{src:?} printed and parsed: {msgs:?}, expected [{msg:?}]"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every operator of Common Lisp (special operator, macro, function) and every unsupported CRAM
/// form either compiles to code without calls of unknown functions or is an error at the form:
/// none becomes a run-time "unknown function" (SBCL would run it).
#[test]
fn no_lisp_operator_compiles_to_an_unknown_call() {
    use seecer::compile::subset;
    use seecer::ipvl::{Expr, InstrKind};
    let all =
        subset::SPECIAL_OPERATORS.iter().chain(subset::MACROS).chain(subset::FUNCTIONS).chain(subset::UNSUPPORTED_CPL);
    let mut failures = Vec::new();
    let mut rejected = 0;
    for name in all {
        for args in ["", " 1", " x 2", " 'car '(b) \"s\""] {
            let src = format!("(defvar x 1)\n({}{args})\n", name.to_lowercase());
            let out = compile(&src);
            let Some(prog) = out.program else {
                let msg = format!("`{}` is not in the verifiable subset yet", name.to_lowercase());
                rejected += usize::from(out.errors().any(|e| e.message == msg && (e.line, e.col) == (2, 1)));
                continue;
            };
            let bodies = prog.top.iter().chain(prog.functions.iter().flat_map(|f| f.body.iter()));
            for i in bodies {
                let c = match &i.kind {
                    InstrKind::Call(c) | InstrKind::Assign { expr: Expr::Call(c), .. } => c,
                    _ => continue,
                };
                let callee = prog.name(c.func);
                if c.target.is_none() && !seecer::engine::BUILTINS.contains(&callee) {
                    failures.push(format!("{src:?} calls unknown `{callee}`"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Most operators are outside the subset, each rejected with the message at the form.
    assert!(rejected > 2000, "only {rejected} rejections");
    for (src, col) in [("(tagbody a (go a))", 1), ("(progn (prog () 1))", 8), ("(defun f () (handler-case 1))", 13)] {
        let out = compile(src);
        let head = src[col as usize..].split([' ', ')']).next().unwrap_or_default().to_string();
        assert!(
            out.errors().any(|e| e.message == format!("`{head}` is not in the verifiable subset yet") && e.col == col),
            "{src}: {:?}",
            out.diagnostics
        );
    }
}

#[test]
fn warnings_do_not_stop_compilation() {
    let out = compile("(defun f () (g 1))\n(defun h () *undefined*)\n(defun two (a b) (+ a b))\n(two 1)\n");
    assert!(out.program.is_some());
    let w: Vec<String> =
        out.diagnostics.iter().filter(|d| d.severity == Severity::Warning).map(|d| d.message.clone()).collect();
    assert!(w.iter().any(|m| m.contains("undefined function `g`")), "{w:?}");
    assert!(w.iter().any(|m| m.contains("undefined variable `*undefined*`")), "{w:?}");
    assert!(w.iter().any(|m| m.contains("passes 1 arguments; the function takes 2")), "{w:?}");
    // A top-level call before the function's defun, and keyword mismatches.
    let out = compile("(early 1)\n(defun early (x) x)\n(early 2)\n(defun k (&key a) a)\n(k :b 1)\n(k :a)\n");
    assert!(out.program.is_some());
    let w: Vec<(u32, u32, String)> = out
        .diagnostics
        .iter()
        .filter(|d| d.severity == Severity::Warning)
        .map(|d| (d.line, d.col, d.message.clone()))
        .collect();
    let want = [
        (1, 1, "`early` is called here before its `defun` runs"),
        (5, 4, "unknown keyword argument `:b`"),
        (6, 4, "keyword arguments must come in pairs"),
    ];
    for (l, c, m) in want {
        assert!(w.iter().any(|x| x.0 == l && x.1 == c && x.2.contains(m)), "{m}: {w:?}");
    }
    assert_eq!(w.len(), want.len(), "{w:?}");
}

fn seecer(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_seecer")).args(args).output().unwrap()
}

#[test]
fn cli_compile_and_verify() {
    let dir = std::env::temp_dir().join(format!("seecer-compile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plan = dir.join("plan.lisp");
    std::fs::write(dir.join("lib.lisp"), "(defun bad (x)\n  (assert (< x 2) () \"x too big\"))\n").unwrap();
    std::fs::write(&plan, "(load \"lib.lisp\")\n(defparameter *n* 3)\n(bad (sym-int 'x 0 *n*))\n").unwrap();
    let plan = plan.to_string_lossy().to_string();
    let lib = dir.join("lib.lisp").to_string_lossy().to_string();

    let out = seecer(&["verify", &plan, "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let v = &j["violations"][0];
    assert_eq!(v["file"], lib.as_str());
    assert_eq!((v["line"].as_i64(), v["column"].as_i64()), (Some(2), Some(3)));
    assert_eq!(v["message"], "x too big");
    assert_eq!(v["counterexample"]["x"], 2);
    assert_eq!(v["stack"][1]["file"], plan.as_str());
    assert_eq!((v["stack"][1]["line"].as_i64(), v["stack"][1]["column"].as_i64()), (Some(3), Some(1)));

    let out = seecer(&["verify", &plan, "--set", "n=1"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stdout));

    // `compile` output runs with `run` and reports the Lisp positions.
    let ipvl = dir.join("plan.ipvl").to_string_lossy().to_string();
    let out = seecer(&["compile", &plan, "-o", &ipvl]);
    assert_eq!(out.status.code(), Some(0));
    let text = std::fs::read_to_string(&ipvl).unwrap();
    assert!(text.contains(&format!("# {lib}:2:3")), "{text}");
    let out = seecer(&["run", &ipvl, "--json"]);
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["violations"][0]["file"], lib.as_str());
    assert_eq!(j["violations"][0]["line"], 2);

    // Errors: one line each, exit 3.
    std::fs::write(dir.join("broken.lisp"), "(defun f ()\n  (try-each-in-order (x '(1)) (x)))\n").unwrap();
    let broken = dir.join("broken.lisp").to_string_lossy().to_string();
    let out = seecer(&["verify", &broken]);
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with(&format!("{broken}:2:3: error: `try-each-in-order` is not in the verifiable subset yet")),
        "{err}"
    );
    let out = seecer(&["compile", "/no/such/plan.lisp"]);
    assert_eq!(out.status.code(), Some(3));
    let out = seecer(&["verify", &plan, "--set", "bogus"]);
    assert_eq!(out.status.code(), Some(3));
}

#[test]
fn pure_boolean_conditions_fork_once() {
    let r = verify("(let ((a (sym-int 'a 0 9)) (b (sym-int 'b 0 9)))\n  (if (or (and (= a 1) (= b 2)) (and (= a 3) (> b 4)) (= (+ a b) 17)) 1 2))\n");
    assert_eq!(r.verdict, Verdict::Verified);
    assert_eq!(r.paths, 2, "one fork on the whole condition");
    // With a call inside, evaluation must short-circuit (and may fork more).
    let r = verify("(defun f (x) (= x 2))\n(let ((a (sym-int 'a 0 9)))\n  (if (or (= a 1) (f a)) 1 2))\n");
    assert_eq!(r.paths, 3);
}

/// Where `eq`/`eql`/`member` of strings, designators or two quoted literal lists would depend
/// on their identity (not modelled: they are values; literals may be coalesced), the path
/// ends with an `unsupported` violation, never a guessed answer; where contents differ, or
/// one side is a symbol or number, the answer is exact, and lists other than two literals
/// are compared by their cons cells (`engine::cells`).
#[test]
fn identity_comparisons_are_unsupported_not_guessed() {
    for (src, unsupported) in [
        ("(assert (not (eql (list 1 2) (list 1 2))))", false),
        ("(eql '(1 2) '(1 2))", true),
        ("(assert (not (eql '(1 2) (list 1 2))))", false),
        ("(eq \"ab\" \"ab\")", true),
        ("(assert (not (member (list 1) (list (list 1)))))", false),
        ("(member '(1) '((1)))", true),
        ("(assert (not (eql (an action (type a)) (an action (type a)))))", false),
        ("(let ((l (list 1))) (assert (eq l l)))", false),
        ("(assert (not (eql (list 1) (list 2))))", false),
        ("(assert (not (eql \"a\" 'a)))", false),
        ("(assert (member (list 1) (list (list 1)) :test #'equal))", false),
        // A float is never eql to a rational or a float of the other format; an integer-valued
        // ratio is an integer (tests/cpl/590-…).
        ("(assert (not (eql 1 1.0)))", false),
        ("(assert (eql 2 (/ 4 2)))", false),
        ("(assert (eql 1.5 1.5))", false),
        ("(assert (not (eql 1.5 1.5d0)))", false),
        // SBCL boxes double floats and ratios: their `eq` is identity.
        ("(eq 1.5d0 1.5d0)", true),
        ("(eq 1/2 (/ 2 4))", true),
        ("(assert (eq 1.5 1.5))", false),
        ("(assert (not (eql 1 1.5)))", false),
        ("(assert (eql 1 1))", false),
        ("(catch '(1) (throw '(1) 2))", true),
        ("(let ((l (list 1))) (assert (= (catch (cdr (cons 0 l)) (throw l 2)) 2)))", false),
        ("(catch (format nil \"x\") (throw (format nil \"x\") 1))", true),
        ("(assert (= (catch 1.0 (throw 1.0 5)) 5))", false),
        // The value form assigns the place's list variable: SBCL changes the old list only.
        (
            "(let* ((l (list 1 2)) (m l)) (setf (nth 0 l) (progn (setq l (list 9 9)) 5)) (assert (equal (list l m) '((9 9) (5 2)))))",
            false,
        ),
        ("(let ((l (list 1 2))) (setf (nth 0 l) 5) (assert (equal l '(5 2))))", false),
        ("(defvar *l* (list 1)) (assert (= (catch *l* (throw *l* 3)) 3))", false),
    ] {
        let r = verify(src);
        let kinds: Vec<&str> = r.violations.iter().map(|v| v.kind.as_str()).collect();
        if unsupported {
            assert_eq!(kinds, ["unsupported"], "{src}");
        } else {
            assert!(kinds.is_empty() && r.verdict == Verdict::Verified, "{src}: {kinds:?}");
        }
    }
}

/// Cleanup forms are lowered once, however many exits pass through them: cleanups nested
/// 30 deep (each an `unwind-protect` with a `return-from` and a throw through it) compile
/// and verify at once, where re-lowering them at every exit was exponential.
#[test]
fn nested_unwind_protect_cleanups_compile_linearly() {
    let mut cleanup = String::from("(incf *n*)");
    for i in 0..30 {
        cleanup = format!("(unwind-protect (when (= a {i}) (throw 'k {i})) {cleanup})");
    }
    let src = format!(
        "(defvar *n* 0)\n(defun f (a) (block b (unwind-protect (if (= a 99) (return-from b 1) 2) {cleanup})))\n\
         (let ((a (sym-int 'a 98 99))) (assert (= (catch 'k (f a)) (if (= a 99) 1 2))) (assert (= *n* 1)))\n"
    );
    let start = std::time::Instant::now();
    let out = compile(&src);
    let prog = out.program.unwrap_or_else(|| panic!("{:?}", out.diagnostics));
    let size = prog.top.len() + prog.functions.iter().map(|f| f.body.len()).sum::<usize>();
    assert!(size < 5_000, "{size} IPVL instructions");
    let r = engine::run(&prog, engine::Options::default(), &CancelToken::new());
    assert_eq!(r.verdict, Verdict::Verified, "{:?}", r.violations);
    assert!(start.elapsed().as_secs() < 10, "took {:?}", start.elapsed());
}

/// `format` runs its control string whatever the destination: a missing argument or a
/// trailing `~` is an `error` (SBCL's `format-error`), a directive seecer does not model is
/// `unsupported`, never printed as text; `(format t …)` is `nil`.
#[test]
fn format_checks_its_control_for_every_destination() {
    for (src, kind) in [
        ("(format t \"~a ~a~%\" 1)", Some("error")),
        ("(format nil \"~s\")", Some("error")),
        ("(defvar *o* t) (format *o* \"x~\")", Some("error")),
        ("(format t \"~q\" 1)", Some("unsupported")),
        ("(format nil \"~5d\" 1)", Some("unsupported")),
        ("(format t \"~[a~;b~]\" 0)", Some("unsupported")),
        ("(assert (null (format t \"~a ~a~%\" 1 2)))", None),
        ("(assert (equal (format nil \"~A~~~%\" 1) \"1~\n\"))", None),
        ("(let ((d nil)) (assert (equal (format d \"~d\" 4) \"4\")))", None),
    ] {
        let r = verify(src);
        let kinds: Vec<&str> = r.violations.iter().map(|v| v.kind.as_str()).collect();
        match kind {
            Some(k) => assert_eq!(kinds, [k], "{src}"),
            None => assert!(kinds.is_empty() && r.verdict == Verdict::Verified, "{src}: {kinds:?}"),
        }
    }
}

/// A local `special` declaration would change what the plan computes (a callee sees the
/// dynamic binding), which seecer does not model: an error at the name, never ignored. One
/// of a variable special anyway changes nothing and is accepted.
#[test]
fn a_local_special_declaration_is_an_error_unless_the_variable_is_special() {
    for text in [
        "(setq y 1)\n(defun rd () y)\n(let ((y 5)) (declare (special y)) (assert (= (rd) 1)))\n",
        "(defun f (g) (declare (ignorable g) (special g)) g)\n(f 1)\n",
        "(defun rd () (declare (special z)) z)\n",
        "(let ((n 0)) (flet ((h () (declare (special n)) n)) (h)))\n",
    ] {
        let out = compile(text);
        let errors: Vec<_> = out.diagnostics.iter().filter(|d| d.severity == Severity::Error).collect();
        assert!(
            errors.iter().any(|d| d.message.contains("a local `special` declaration of")),
            "{text}: {:?}",
            out.diagnostics
        );
        assert!(out.program.is_none(), "{text}");
    }
    for text in [
        "(defvar *v* 1)\n(let ((*v* 2)) (declare (special *v*)) (assert (= *v* 2)))\n",
        "(declaim (special *w*))\n(setq *w* 3)\n(defun rd () (declare (special *w*)) *w*)\n(assert (= (rd) 3))\n",
        "(let ((x '(declare (special q)))) (assert (consp x)))\n",
    ] {
        assert_eq!(verify(text).verdict, Verdict::Verified, "{text}");
    }
}

/// Lisp's sequence functions take strings, which seecer's take only as lists: `unsupported`,
/// not a `type-error` Lisp never signals (a false alarm).
#[test]
fn sequence_functions_of_a_string_are_unsupported_not_type_errors() {
    for f in ["(position \"b\" s)", "(find \"a\" s)", "(count \"a\" s)", "(remove \"a\" s)", "(reverse s)"] {
        let text = format!("(let ((s (if (sym-bool 'b) \"abc\" (list \"a\" \"b\")))) {f})\n");
        let r = verify(&text);
        let kinds: Vec<&str> = r.violations.iter().map(|v| v.kind.as_str()).collect();
        assert_eq!(kinds, ["unsupported"], "{f}: {:?}", r.violations);
        assert!(r.violations[0].message.contains("of a string"), "{f}: {}", r.violations[0].message);
    }
}

/// Bindings SBCL rejects are errors here too: `nil`, `t` and a `defconstant` cannot be bound,
/// and a `let` may not bind one variable twice (`let*` may: each binding is nested).
#[test]
fn binding_a_constant_or_a_let_variable_twice_is_an_error() {
    for (text, msg) in [
        ("(let ((nil 1)) nil)\n", "cannot bind `nil`"),
        ("(let ((t nil)) t)\n", "cannot bind `t`"),
        ("(defconstant +c+ 1)\n(let ((+c+ 2)) +c+)\n", "cannot bind `+c+`"),
        ("(let ((x 1) (y 2) (x 3)) (list x y))\n", "occurs more than once"),
    ] {
        let out = compile(text);
        assert!(
            out.diagnostics.iter().any(|d| d.severity == Severity::Error && d.message.contains(msg)),
            "{text}: {:?}",
            out.diagnostics
        );
    }
    assert_eq!(verify("(let* ((x 1) (x (+ x 1))) (assert (= x 2)))\n").verdict, Verdict::Verified);
}

/// Every binder rejects a constant (`nil`, `t`, a keyword, a `defconstant`'s name) as its
/// variable, as SBCL does: each parameter kind of `defun`, `def-cram-function`, `flet` and
/// `labels`, and `dolist`, `dotimes`, `loop for`, `multiple-value-bind` and a failure
/// handler's clause variable. SBCL (one process for all cases) must reject each too.
#[test]
fn binding_a_constant_is_an_error_in_every_binder() {
    let lists = [
        "(C)",
        "(&optional (C 2))",
        "(&optional (x 2 C))",
        "(&key C)",
        "(&key ((:k C)))",
        "(&key (x 1 C))",
        "(&rest C)",
        "(&aux (C 1))",
        "(a &optional b &rest C)",
    ];
    let mut forms = Vec::new();
    for l in lists {
        forms.push(format!("(defun f {l} 1)"));
        forms.push(format!("(cpl:def-cram-function f {l} 1)"));
        forms.push(format!("(flet ((g {l} 1)) (g 1))"));
        forms.push(format!("(labels ((g {l} 1)) (g 1))"));
    }
    for f in [
        "(dolist (C '(1 2)) 1)",
        "(dotimes (C 2) 1)",
        "(loop for C from 1 to 2 do (print 1))",
        "(loop for C in '(1 2) do (print 1))",
        "(multiple-value-bind (x C) (values 1 2) x)",
        "(cpl:with-failure-handling ((cpl:plan-failure (C) (return 1))) (cpl:fail \"x\"))",
    ] {
        forms.push(f.to_string());
    }
    let mut sbcl_forms = String::new();
    for c in ["+c+", "nil", "t", ":k"] {
        for f in &forms {
            let form = f.replace('C', c);
            if c == "nil" && f.starts_with("(loop") {
                continue; // `loop` destructures: `for nil` is no variable (580-…)
            }
            let text = format!("(defconstant +c+ 1)\n{form}\n");
            let out = compile(&text);
            assert!(
                out.diagnostics.iter().any(|d| d.severity == Severity::Error
                    && (d.message.contains(&format!("cannot bind `{c}`"))
                        || d.message.contains("expected a parameter name")
                        || d.message.contains("expected a variable name"))),
                "{text}: {:?}",
                out.diagnostics
            );
            // With another name it compiles: the error is the constant's.
            let ok = format!("(defconstant +c+ 1)\n{}\n", f.replace('C', "v"));
            assert!(compile(&ok).program.is_some(), "{ok}: {:?}", compile(&ok).diagnostics);
            sbcl_forms.push_str(&format!("{form}\n"));
        }
    }
    // SBCL: each form signals a program-error when evaluated (compiled or interpreted).
    let dir = std::env::temp_dir().join(format!("seecer-constant-binding-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("check.lisp");
    let prelude = concat!(env!("CARGO_MANIFEST_DIR"), "/lisp/seecer-prelude.lisp");
    std::fs::write(
        &p,
        format!(
            "(load \"{prelude}\")\n(in-package :seecer-user)\n(defconstant +c+ 1)\n\
             (with-open-file (in \"{}\")\n  (loop for form = (read in nil in) until (eq form in)\n\
             do (handler-case (progn (eval `(let ((cpl::*in-plan* t)) ,form)) (print (list :accepted form)))\n\
                  (error () nil))))\n",
            dir.join("forms.lisp").display()
        ),
    )
    .unwrap();
    std::fs::write(dir.join("forms.lisp"), &sbcl_forms).unwrap();
    let out = Command::new("sbcl").arg("--script").arg(&p).output().expect("SBCL is installed");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && !text.contains(":ACCEPTED"),
        "SBCL accepts: {text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A symbol of another package than the plan's is another symbol (identity, printed name),
/// which seecer does not model: an error wherever it stands for data or a variable, never the
/// plan's symbol of the same name (`'cpl::helper` is not `'helper` in SBCL). SBCL must agree
/// that each is not the plan's symbol (or does not read at all).
#[test]
fn symbols_of_other_packages_are_errors() {
    let cases = [
        ("(print (eq 'cpl::helper 'helper))", "`cpl::helper` is a symbol of `cpl`"),
        ("(print (eq 'cram-language::x 'x))", "`cram-language::x` is a symbol of `cram-language`"),
        ("(print (eq 'desig::helper 'helper))", "`desig::helper` is a symbol of `desig`"),
        ("(print (eq 'cl-user::x 'x))", "symbols of the package `cl-user` are not modelled"),
        ("(print (eq 'foo::bar 'bar))", "symbols of the package `foo` are not modelled"),
        ("(print (eq 'foo:bar 'bar))", "symbols of the package `foo` are not modelled"),
        ("(let ((cpl::x 1)) (print x))", "`cpl::x` is a symbol of `cpl`"),
        ("(defun f (cpl::x) x)", "`cpl::x` is a symbol of `cpl`"),
        ("(dolist (cpl::x (list 1)) (print x))", "`cpl::x` is a symbol of `cpl`"),
        ("(print cpl::*v*)", "`cpl::*v*` is a symbol of `cpl`"),
        ("(print (case 'a (cpl::a 1) (t 2)))", "`cpl::a` is a symbol of `cpl`"),
        ("(print (eq '#:x 'x))", "uninterned symbols"),
        // `pkg:name` with `name` not external in `pkg` does not read at all, in any position.
        ("(print (cpl:helper))", "`helper` is not an external symbol of `cpl`"),
        ("(defun cpl:helper () 1)", "`helper` is not an external symbol of `cpl`"),
        ("(print (eq 'cl:foo 'foo))", "`foo` is not an external symbol of `cl`"),
        ("(print (list 'desig:zz))", "`zz` is not an external symbol of `desig`"),
        ("(let ((cl:x 1)) (print x))", "`x` is not an external symbol of `cl`"),
        ("(print (funcall #'cram-language:helper))", "`helper` is not an external symbol of `cram-language`"),
    ];
    let mut sbcl = String::from("(in-package :seecer-user)\n");
    for (text, msg) in cases {
        let out = compile(text);
        assert!(
            out.diagnostics.iter().any(|d| d.severity == Severity::Error && d.message.contains(msg)),
            "{text}: {:?}",
            out.diagnostics
        );
        // In SBCL the form reads as something other than the same form without the prefix.
        sbcl.push_str(&format!(
            "(print (handler-case (equal (read-from-string {:?}) (read-from-string {:?})) (error () :no-read)))\n",
            text,
            text.replace("cpl::", "")
                .replace("cram-language::", "")
                .replace("desig::", "")
                .replace("cl-user::", "")
                .replace("foo::", "")
                .replace("foo:", "")
                .replace("cram-language:", "")
                .replace("cpl:", "")
                .replace("desig:", "")
                .replace("cl:", "")
                .replace("#:", "")
        ));
    }
    let dir = std::env::temp_dir().join(format!("seecer-packages-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("check.lisp");
    let prelude = concat!(env!("CARGO_MANIFEST_DIR"), "/lisp/seecer-prelude.lisp");
    std::fs::write(&p, format!("(load \"{prelude}\")\n{sbcl}")).unwrap();
    let out = Command::new("sbcl").arg("--script").arg(&p).output().expect("SBCL is installed");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}\n{}", String::from_utf8_lossy(&out.stderr));
    let answers: Vec<&str> = text.split_whitespace().collect();
    assert_eq!(answers.len(), cases.len(), "{text}");
    assert!(answers.iter().all(|a| *a != "T"), "SBCL reads one as the plan's symbol: {text}");
}
