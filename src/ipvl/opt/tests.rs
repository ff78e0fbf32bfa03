//! The pass on small bodies: each rewrite, and each case where it must hold back. Every
//! IPVL statement has its own span; tests that want a rewrite give their statements one
//! position with [`one_span`], as a compiled form's instructions share its span.

use super::optimize;
use crate::ipvl::{parse, print, Program};

/// `src` with every line attributed to one position (`# file:line:col`: no byte range), as
/// a compiled form's instructions share their form's span.
/// Statements are split one a line first (`; `, a label's `: `, a function header's `) `).
fn one_span(src: &str) -> String {
    let split = src.replace("; ", ";\n").replace(": ", ":\n").replace(") _", ")\n_").replace(") let", ")\nlet");
    let split = split.replace(") sym", ")\nsym").replace(") return", ")\nreturn").replace(") g :=", ")\ng :=");
    split.lines().map(|l| format!("{l}    # t.lisp:1:1\n")).collect()
}

/// [`optimize_text`] of `src` with one span.
fn opt(src: &str) -> (Program, String) {
    optimize_text(&one_span(src))
}

/// Parses `src`, optimises it and checks the result: every jump at a label of its name,
/// and the printed program parsing back to itself.
fn optimize_text(src: &str) -> (Program, String) {
    let p = parse("t.ipvl", src).expect("test program parses");
    let o = optimize(&p);
    // Jumps point into the body: at a label of the same name, or (the label removed) at the
    // instruction that followed it, which the printer precedes with that label.
    for body in std::iter::once(&o.top).chain(o.functions.iter().map(|f| &f.body)) {
        for i in body {
            if let crate::ipvl::InstrKind::If { label, target, .. } | crate::ipvl::InstrKind::Goto { label, target } =
                &i.kind
            {
                assert!(*target < body.len());
                if let crate::ipvl::InstrKind::Label(l) = body[*target].kind {
                    assert_eq!(l, *label);
                }
            }
        }
    }
    let text = print(&o, false);
    // The result parses back to a program that prints the same (targets renumbered
    // consistently), and runs the same.
    let again = parse("t.ipvl", &text).expect("optimised program parses");
    assert_eq!(print(&again, false), text);
    (o, text)
}

fn body_of(text: &str, f: &str) -> String {
    let start = text.find(&format!("defun {f}(")).expect("function printed");
    let rest = &text[start..];
    rest[..rest.find("end defun;").unwrap()].to_string()
}

#[test]
fn copies_of_temporaries_propagate_and_die() {
    let (_, t) = opt(
        "defun f(p) _t1 := car(p); _t2 := _t1; _t3 := _t2; x := _t3; return x; end defun;\nq := list(1);\ny := f(q);\n",
    );
    let b = body_of(&t, "f");
    // `x` occurs in `f` alone: private too.
    assert!(b.contains("return _t1;"), "{b}");
    assert!(!b.contains("_t2") && !b.contains("_t3") && !b.contains("x :="), "{b}");
}

#[test]
fn constants_propagate_and_a_dead_initial_false_goes() {
    let (_, t) = opt("defun f(p) _t1 := false; _t1 := car(p); _t2 := 3; _t4 := _t2 + _t1; return _t4; end defun;\nq := list(1);\ny := f(q);\n");
    let b = body_of(&t, "f");
    assert!(!b.contains("_t1 := false"), "{b}");
    assert!(b.contains("_t4 := 3 + _t1;"), "{b}");
    assert!(!b.contains("_t2 :="), "{b}");
}

#[test]
fn a_different_span_keeps_the_instruction() {
    // Each statement on its own line: removing `_t2 := _t1` would lose its span.
    let src = "defun f(p)\n_t1 := car(p);\n_t2 := _t1;\nreturn _t2;\nend defun;\nq := list(1);\ny := f(q);\n";
    let p = parse("t.ipvl", src).unwrap();
    let t = print(&super::optimize_with(&p, false), false);
    let b = body_of(&t, "f");
    assert!(b.contains("_t2 := _t1;"), "{b}");
    // The use is still rewritten (a use changes no span).
    assert!(b.contains("return _t1;"), "{b}");
    assert!(super::optimize_with(&p, false).covers.is_empty());
}

#[test]
fn a_folded_span_is_counted_by_the_next_instruction() {
    // With spans folded, `_t2 := _t1` goes: `return` is reached only through it and stands
    // for its span (line 3) from now on.
    let src = "defun f(p)\n_t1 := car(p);\n_t2 := _t1;\nreturn _t2;\nend defun;\nq := list(1);\ny := f(q);\n";
    let (o, t) = optimize_text(src);
    let b = body_of(&t, "f");
    assert!(!b.contains("_t2 := _t1;") && b.contains("return _t1;"), "{b}");
    let ret = o.functions[0].body.iter().position(|i| matches!(i.kind, crate::ipvl::InstrKind::Return(_))).unwrap();
    let lines: Vec<u32> = o.covered(Some(0), ret).iter().map(|l| l.line).collect();
    assert_eq!(lines, vec![3], "{t}");
    assert!(o.covered(Some(0), 0).is_empty());
    // Not when another path reaches the next instruction without it: the instruction after
    // `_t1 := 1` (line 3) is also the jump's landing, so the copy stays, and what stands for
    // the label (line 4) does not stand for it.
    let src = "defun f(p)\nif p goto a;\n_t1 := 1;\na:\nx := 2;\nreturn x;\nend defun;\ny := f(true);\n";
    let (o, t) = optimize_text(src);
    assert!(body_of(&t, "f").contains("_t1 := 1;"), "{t}");
    let all: Vec<Vec<u32>> =
        (0..o.functions[0].body.len()).map(|i| o.covered(Some(0), i).iter().map(|l| l.line).collect()).collect();
    assert!(all.iter().any(|c| c.contains(&4)), "{t}: {all:?}");
    assert!(!all.iter().any(|c| c.contains(&3)), "{t}: {all:?}");
}

#[test]
fn a_temporary_read_after_a_loop_back_edge_is_kept() {
    // `_t2` holds `_t1`'s value of the previous iteration when read at the loop head.
    let src = "defun f(n) _t1 := 0; _t2 := 5; loop: _t3 := _t2; _t2 := _t1; _t1 := _t1 + 1; _t4 := _t1 < n; if _t4 goto loop; return _t3; end defun;\ny := f(3);\n";
    let (_, t) = opt(src);
    let b = body_of(&t, "f");
    assert!(b.contains("_t3 := _t2;"), "{b}");
    assert!(b.contains("_t2 := _t1;"), "{b}");
    assert!(b.contains("return _t3;"), "{b}");
}

#[test]
fn a_copy_of_a_global_is_not_propagated_across_a_call() {
    // `g` may change in `h`; `_t1` must keep the value before the call.
    let src = "defun h() g := 2; return 0; end defun;\ndefun f() _t1 := g; _t2 := h(); return _t1; end defun;\ng := 1;\ny := f();\n";
    let (_, t) = opt(src);
    let b = body_of(&t, "f");
    assert!(b.contains("_t1 := g;") && b.contains("return _t1;"), "{b}");
}

#[test]
fn a_temporary_live_across_a_call_keeps_its_value() {
    let src = "defun h(a) r := a + 1; return r; end defun;\ndefun f(p) _t1 := p; _t2 := h(_t1); _t3 := _t1; _t4 := _t3 + _t2; return _t4; end defun;\ny := f(1);\n";
    let (_, t) = opt(src);
    let b = body_of(&t, "f");
    assert!(b.contains("_t2 := h(p);"), "{b}");
    assert!(b.contains("_t4 := p + _t2;"), "{b}");
}

#[test]
fn let_and_unlet_names_are_left_alone() {
    let src = "defun f(p) let x := p; _t1 := x; unlet x; x := 7; return _t1; end defun;\nx := 0;\ny := f(1);\n";
    let (_, t) = opt(src);
    let b = body_of(&t, "f");
    // `_t1` holds the let-bound `x`, which `unlet` drops: it must not become `x`.
    assert!(b.contains("return _t1;") && b.contains("_t1 := x;"), "{b}");
    let src2 = "defun f(p) let _t1 := p; _t2 := _t1; unlet _t1; return _t2; end defun;\ny := f(1);\n";
    let (_, t2) = opt(src2);
    let b2 = body_of(&t2, "f");
    assert!(b2.contains("return _t2;") && b2.contains("_t2 := _t1;"), "{b2}");
}

#[test]
fn a_sym_temporary_is_never_removed_nor_copied() {
    let src = "defun f() sym _t1 int; _t2 := _t1; _t3 := _t2 > 0; assert _t3; return _t2; end defun;\ny := f();\n";
    let (o, t) = opt(src);
    let b = body_of(&t, "f");
    assert!(b.contains("sym _t1 int;"), "{b}");
    assert!(b.contains("_t2 := _t1;"), "the sym's name is rebound per draw: {b}");
    assert!(b.contains("assert _t3;"), "an assertion without message keeps its operand: {b}");
    assert_eq!(o.syms().len(), 1);
}

#[test]
fn an_unbound_read_is_not_removed() {
    // `_t1 := _t2` reads `_t2` before any assignment: an `undefined variable` to keep.
    let (_, t) = opt("defun f() _t1 := _t2; _t2 := 1; return 0; end defun;\ny := f();\n");
    assert!(body_of(&t, "f").contains("_t1 := _t2;"), "{t}");
}

#[test]
fn names_used_at_top_level_are_not_private() {
    let src = "defun f() _t1 := 1; _t2 := _t1; return 0; end defun;\ndefun g() return _t2; end defun;\n_t2 := 0;\ny := f();\nz := g();\n";
    let (_, t) = opt(src);
    let b = body_of(&t, "f");
    assert!(b.contains("_t2 := "), "{b}");
}

#[test]
fn jumps_are_threaded_and_labels_renumbered() {
    let src = "x := true; if x goto a; goto b; a: goto c; b: x := 2; c: x := 3; d := x = 3; assert d \"m\";\n";
    let (o, t) = opt(src);
    assert!(t.contains("if x goto c;"), "{t}");
    assert!(!t.contains("a:"), "the label nothing jumps to goes: {t}");
    // Unreachable `goto c` after label `a` is gone, and targets index labels.
    assert!(o.top.len() < parse("t.ipvl", src).unwrap().top.len());
}

#[test]
fn unreachable_code_and_a_jump_to_the_next_instruction_go() {
    let src = "x := 1; goto n; x := 2; n: d := x = 1; assert d \"m\";\n";
    let (_, t) = opt(src);
    assert!(!t.contains("x := 2"), "{t}");
    assert!(!t.contains("goto n"), "{t}");
}

#[test]
fn a_jump_over_another_span_is_not_threaded() {
    let src = "x := true;\nif x goto a;\nx := 5;\na:\ngoto b;\nx := 4;\nb:\nassert x \"m\";\n";
    let (_, t) = optimize_text(src);
    assert!(t.contains("if x goto a;"), "{t}");
}

#[test]
fn one_name_in_two_functions_is_private_to_each() {
    let src = "defun f() _t1 := 1; _t2 := _t1; return _t2; end defun;\ndefun g() _t2 := 5; _t1 := _t2; return _t1; end defun;\ny := f();\nz := g();\n";
    let (_, t) = opt(src);
    assert!(body_of(&t, "f").contains("return 1;"), "{t}");
    assert!(body_of(&t, "g").contains("return 5;"), "{t}");
}

#[test]
fn a_spawning_body_gets_no_data_flow_rewrites() {
    let src = "defun b1() return 1; end defun;\ndefun f() _t1 := 1; _t2 := _t1; par_spawn(\"par\", 1); _t3 := b1(); _t4 := par_join(); return _t2; end defun;\ny := f();\n";
    let (_, t) = opt(src);
    assert!(body_of(&t, "f").contains("_t2 := _t1;"), "{t}");
}

#[test]
fn an_unreachable_sym_stays_for_the_counterexample() {
    let src = "goto e; sym never int; e: x := 1;\n";
    let (o, t) = opt(src);
    assert!(t.contains("sym never int;"), "{t}");
    assert_eq!(o.syms().len(), 1);
}

#[test]
fn a_targeted_label_goes_when_the_next_instruction_has_its_span() {
    let src = "defun f(p) if p goto a; g := 1; a: g := 2; return g; end defun;\ng := 0;\ny := f(true);\n";
    let (o, t) = opt(src);
    let f = &o.functions[0].body;
    // The label is gone; the jump lands on the instruction after it, printed with its label.
    assert!(!f.iter().any(|i| matches!(i.kind, crate::ipvl::InstrKind::Label(_))), "{t}");
    assert!(body_of(&t, "f").contains("a:\n  g := 2;"), "{t}");
    // With its own span, the label stays (coverage of its form) unless spans are folded:
    // then `g := 2`, reached only through the label, stands for its span.
    let src2 = "defun f(p)\nif p goto a;\ng := 1;\na:\ng := 2;\nreturn g;\nend defun;\ng := 0;\ny := f(true);\n";
    let o2 = super::optimize_with(&parse("t.ipvl", src2).unwrap(), false);
    assert!(o2.functions[0].body.iter().any(|i| matches!(i.kind, crate::ipvl::InstrKind::Label(_))));
    let (o3, t3) = optimize_text(src2);
    let body = &o3.functions[0].body;
    assert!(!body.iter().any(|i| matches!(i.kind, crate::ipvl::InstrKind::Label(_))), "{t3}");
    let at = body.iter().position(|i| i.loc.line == 5).unwrap();
    assert_eq!(o3.covered(Some(0), at).iter().map(|l| l.line).collect::<Vec<_>>(), vec![4]);
}

/// The compiler's read of a special variable that may be unbound, in `f`, and its `defvar`.
const FLAG_READ: &str = "defun f() if G goto ok; _t1 := U; ok: _t1 := g; return _t1; end defun;\n";
const FLAG_SET: &str = "if G goto bound; g := 1; G := true; bound:\n";

/// Verdicts and violations (kind, line) of `src` with every fast path and with none.
fn runs_agree(src: &str) -> Vec<(crate::engine::ViolationKind, u32)> {
    use crate::engine::{fast::FastPaths, run, Options};
    let p = parse("t.ipvl", src).expect("test program parses");
    let go = |fast| {
        let r = run(&p, Options { fast, ..Options::default() }, &crate::cancel::CancelToken::new());
        let mut v: Vec<_> = r.violations.iter().map(|v| (v.kind, v.loc.line)).collect();
        v.sort();
        (format!("{:?}", r.verdict), r.paths, v)
    };
    let (on, off) = (go(FastPaths::all()), go(FastPaths::none()));
    assert_eq!(on, off, "{src}");
    on.2
}

#[test]
fn a_bound_flag_true_at_every_call_becomes_a_jump() {
    let src = format!("{FLAG_READ}G := false;\ng := false;\n{FLAG_SET}y := f();\nz := f();\n");
    let (_, t) = opt(&src);
    let b = body_of(&t, "f");
    assert!(!b.contains("if G") && !b.contains("U"), "{b}");
    assert!(runs_agree(&one_span(&src)).is_empty());
    // A function setting the flag again (a `setq`) keeps it settled, also through callers.
    let src =
        format!("defun h() G := true; y := f(); return y; end defun;\n{FLAG_READ}G := false;\n{FLAG_SET}y := h();\n");
    assert!(!body_of(&opt(&src).1, "f").contains("if G"));
    // The top-level code reading the variable after its `defvar` tests the flag too: its
    // false branch is never taken, and the flag stays settled.
    let src = format!("{FLAG_READ}G := false;\ng := false;\n{FLAG_SET}if G goto t; x := U; t: x := g;\ny := f();\n");
    assert!(!body_of(&opt(&src).1, "f").contains("if G"));
    assert!(runs_agree(&one_span(&src)).is_empty());
}

#[test]
fn a_bound_flag_not_true_at_some_call_is_tested() {
    // `f` runs once before the `defvar`: the undefined variable must be reported.
    let src = format!("{FLAG_READ}G := false;\ng := false;\ny := f();\n{FLAG_SET}z := f();\n");
    assert!(body_of(&opt(&src).1, "f").contains("if G goto ok;"));
    let v = runs_agree(&src);
    assert!(v.iter().any(|(k, _)| *k == crate::engine::ViolationKind::UndefinedVariable), "{v:?}");
    // Reached through a caller that runs too early.
    let src =
        format!("defun h() y := f(); return y; end defun;\n{FLAG_READ}G := false;\ny := h();\n{FLAG_SET}z := f();\n");
    assert!(body_of(&opt(&src).1, "f").contains("if G goto ok;"));
    assert!(!runs_agree(&src).is_empty());
    // Set only on one path to the call.
    let src = format!("{FLAG_READ}G := false;\nsym c bool;\nif c goto skip;\nG := true;\nskip:\ny := f();\n");
    assert!(body_of(&opt(&src).1, "f").contains("if G goto ok;"));
    assert!(!runs_agree(&src).is_empty());
}

#[test]
fn a_bound_flag_a_function_clears_or_rebinds_is_tested() {
    for write in ["G := false;", "let G := true;", "G := c;", "sym G bool;"] {
        let src = format!(
            "defun h(c) {write} return 0; end defun;\n{FLAG_READ}G := false;\ng := 0;\n{FLAG_SET}x := h(false);\ny := f();\n"
        );
        assert!(body_of(&opt(&src).1, "f").contains("if G goto ok;"), "{write}");
    }
    // A parameter of that name is a frame variable, not the flag.
    let src = format!("defun h(G) return G; end defun;\n{FLAG_READ}G := false;\n{FLAG_SET}y := f();\n");
    assert!(body_of(&opt(&src).1, "f").contains("if G goto ok;"));
    // After a top-level call, a flag that was not yet true is unknown (the function may set it).
    let src = format!(
        "defun h() G := true; return 0; end defun;\n{FLAG_READ}G := false;\ny := h();\nG := false;\nz := f();\n"
    );
    assert!(body_of(&opt(&src).1, "f").contains("if G goto ok;"));
    assert!(!runs_agree(&src).is_empty());
}

#[test]
fn a_spawning_program_keeps_its_bound_flags() {
    let src = format!(
        "defun p() _t1 := par_spawn(0, 0); return 0; end defun;\n{FLAG_READ}G := false;\ng := false;\n{FLAG_SET}y := f();\n"
    );
    assert!(body_of(&opt(&src).1, "f").contains("if G goto ok;"));
}

/// [`super::optimize_full`] with the `globals` fast path on (and spans folded) or off, of
/// `src` with one span: the body of `f`.
fn globals_body(src: &str, globals: bool) -> String {
    let p = parse("t.ipvl", &one_span(src)).expect("test program parses");
    let o = super::optimize_full(&p, true, globals);
    let text = print(&o, false);
    let again = parse("t.ipvl", &text).expect("optimised program parses");
    assert_eq!(print(&again, false), text);
    body_of(&text, "f")
}

#[test]
fn a_global_bound_at_every_call_is_read_where_its_copy_was_used() {
    let src = "defun f(p) _t1 := g; _t2 := _t1 + p; return _t2; end defun;\ng := 1;\ny := f(2);\nz := f(3);\n";
    let on = globals_body(src, true);
    assert!(on.contains("_t2 := g + p;") && !on.contains("_t1 := g;"), "{on}");
    // Off: the copy stays (the pass cannot know `g` is bound).
    let off = globals_body(src, false);
    assert!(off.contains("_t1 := g;") && off.contains("_t2 := _t1 + p;"), "{off}");
}

#[test]
fn a_global_copy_stays_where_the_global_may_be_unbound_or_change() {
    // Called once before `g` is bound: reading `g` in `f` may fail there.
    let before = "defun f(p) _t1 := g; _t2 := _t1 + p; return _t2; end defun;\ny := f(2);\ng := 1;\nz := f(3);\n";
    assert!(globals_body(before, true).contains("_t1 := g;"));
    // Called from a function that an unbound call site enters (the fixed point over calls).
    let via = "defun f(p) _t1 := g; _t2 := _t1 + p; return _t2; end defun;\ndefun h() _t3 := f(1); return _t3; end defun;\ny := h();\ng := 1;\n";
    assert!(globals_body(via, true).contains("_t1 := g;"));
    // A function unbinds `g` somewhere: no function may rely on it.
    let unlet = "defun f(p) _t1 := g; _t2 := _t1 + p; return _t2; end defun;\ndefun h() unlet g; return 0; end defun;\ng := 1;\ny := f(2);\nz := h();\n";
    assert!(globals_body(unlet, true).contains("_t1 := g;"));
    // Unbound at top level before the call.
    let top_unlet = "defun f(p) _t1 := g; _t2 := _t1 + p; return _t2; end defun;\nlet g := 1;\nunlet g;\ny := f(2);\n";
    assert!(globals_body(top_unlet, true).contains("_t1 := g;"));
    // A call between the copy and its use may change `g` (a built-in too: `set_nth`).
    let call = "defun f(p) _t1 := g; _t3 := k(); _t2 := _t1 + p; return _t2; end defun;\ndefun k() g := 5; return 0; end defun;\ng := 1;\ny := f(2);\n";
    let b = globals_body(call, true);
    assert!(b.contains("_t1 := g;") && b.contains("_t2 := _t1 + p;"), "{b}");
    // Written in the body between the copy and its use.
    let write = "defun f(p) _t1 := g; g := 7; _t2 := _t1 + p; return _t2; end defun;\ng := 1;\ny := f(2);\n";
    assert!(globals_body(write, true).contains("_t2 := _t1 + p;"));
    // Rebound by the function itself (`let`): the frame's binding may be popped.
    let rebound =
        "defun f(p) let g := 2; _t1 := g; unlet g; _t2 := _t1 + p; return _t2; end defun;\ng := 1;\ny := f(2);\n";
    assert!(globals_body(rebound, true).contains("_t2 := _t1 + p;"));
}

#[test]
fn globals_are_left_alone_in_programs_that_spawn_branches() {
    let src =
        "defun f(p) _t1 := g; _t2 := _t1 + p; _t9 := par_spawn(1, 0); return _t2; end defun;\ng := 1;\ny := f(2);\n";
    assert!(globals_body(src, true).contains("_t1 := g;"));
}

/// Function `f` of `src` (one span, but the getters' `return g`) optimised with `globals`, and getters inlined or not;
/// the program too.
fn inline_body(src: &str, inline: bool, keep: Option<&str>) -> (Program, String) {
    // A getter's `return g` in a span of its own (another file).
    let text = one_span(src).replace("return g;    # t.lisp:1:1", "return g;    # u.lisp:2:1");
    let p = parse("t.ipvl", &text).expect("test program parses");
    let o = super::optimize_inline(&p, true, true, inline, keep);
    let text = print(&o, false);
    let again = parse("t.ipvl", &text).expect("optimised program parses");
    assert_eq!(print(&again, false), text);
    let b = body_of(&text, "f");
    (o, b)
}

#[test]
fn a_getter_of_a_bound_global_is_inlined_and_stands_for_its_span() {
    let src = "defun get() return g; end defun;\ndefun f(p) _t1 := get(); _t2 := _t1 + p; return _t2; end defun;\ng := 1;\ny := f(2);\n";
    let (o, on) = inline_body(src, true, None);
    assert!(on.contains("_t2 := g + p;") && !on.contains("get("), "{on}");
    // The copy that replaced the call stands for the getter's `return`.
    let f = o.functions.iter().position(|f| o.name(f.name) == "f").expect("f");
    let ret = o.functions[o.functions.iter().position(|f| o.name(f.name) == "get").expect("get")].body[0].loc;
    assert!((0..o.functions[f].body.len()).any(|i| o.covers.get(f + 1).is_some_and(|c| c.at(i).contains(&ret))));
    let (_, off) = inline_body(src, false, None);
    assert!(off.contains("_t1 := get();"), "{off}");
    // A constant getter too.
    let (_, k) = inline_body("defun get() return 7; end defun;\ndefun f(p) _t1 := get(); _t2 := _t1 + p; return _t2; end defun;\ny := f(2);\n", true, None);
    assert!(k.contains("_t2 := 7 + p;"), "{k}");
}

#[test]
fn a_getter_stays_a_call_where_it_may_fail_or_is_traced() {
    // `g` may be unbound when `get` runs (`f` is called before it is bound).
    let before = "defun get() return g; end defun;\ndefun f(p) _t1 := get(); _t2 := _t1 + p; return _t2; end defun;\ny := f(2);\ng := 1;\nz := f(3);\n";
    assert!(inline_body(before, true, None).1.contains("_t1 := get();"));
    // The traced function's calls are the trace.
    let src = "defun get() return g; end defun;\ndefun f(p) _t1 := get(); _t2 := _t1 + p; return _t2; end defun;\ng := 1;\ny := f(2);\n";
    assert!(inline_body(src, true, Some("get")).1.contains("_t1 := get();"));
    // Parameters, or more than a `return`: not a getter.
    let param = "defun get(q) return g; end defun;\ndefun f(p) _t1 := get(p); _t2 := _t1 + p; return _t2; end defun;\ng := 1;\ny := f(2);\n";
    assert!(inline_body(param, true, None).1.contains("get(p)"));
    let two = "defun get() assert g; return g; end defun;\ndefun f(p) _t1 := get(); _t2 := _t1 + p; return _t2; end defun;\ng := true;\ny := f(2);\n";
    assert!(inline_body(two, true, None).1.contains("_t1 := get();"));
}

#[test]
fn built_in_calls_keep_global_copies_but_set_nth_and_user_calls_end_them() {
    let keep = "defun f(p) _t1 := g; _t3 := null(p); _t2 := _t1 + p; return _t2; end defun;\ng := 1;\ny := f(2);\n";
    assert!(inline_body(keep, true, None).1.contains("_t2 := g + p;"));
    assert!(inline_body(keep, false, None).1.contains("_t1 := g;"));
    let write = "defun f(p) _t1 := g; _t3 := set_nth(0, l, p); _t2 := _t1 + p; return _t2; end defun;\ng := 1;\nl := list(1);\ny := f(2);\n";
    assert!(inline_body(write, true, None).1.contains("_t1 := g;"));
    let user = "defun h() g := 5; return 0; end defun;\ndefun f(p) _t1 := g; _t3 := h(); _t2 := _t1 + p; return _t2; end defun;\ng := 1;\ny := f(2);\n";
    assert!(inline_body(user, true, None).1.contains("_t1 := g;"));
}

/// Function `f` of `src` (one span) optimised with everything, the `numbers` pass on or off.
fn numbers_body(src: &str, numbers: bool) -> String {
    let p = parse("t.ipvl", &one_span(src)).expect("test program parses");
    let o = super::optimize_numbers(&p, true, true, true, numbers, None);
    let text = print(&o, false);
    let again = parse("t.ipvl", &text).expect("optimised program parses");
    assert_eq!(print(&again, false), text);
    body_of(&text, "f")
}

/// A global declared `false` with its flag, then set by a `defvar` (the compiler's form),
/// `f` called after.
const DEFVAR: &str = "g := false;\n_G := false;\nif _G goto b;\ng := 1;\n_G := true;\nb:\n";

#[test]
fn type_checks_of_names_that_only_hold_numbers_go() {
    let f = "defun h() _t1 := g + 1; g := _t1; return 0; end defun;\ndefun f(p) _t1 := check_number(g, \"=\"); _t2 := _t1 == p; assert _t2; _t3 := numberp(g); _t4 := _t3 and true; return _t4; end defun;\n";
    let src = format!("{f}{DEFVAR}y := h();\nz := f(2);\n");
    let on = numbers_body(&src, true);
    assert!(on.contains("_t2 := g == p;") && on.contains("return true;") && !on.contains("numberp"), "{on}");
    let off = numbers_body(&src, false);
    assert!(off.contains("check_number(g, \"=\")") && off.contains("numberp(g)"), "{off}");
    // A private name assigned a number on every path from the entry; on one path only it may
    // be unbound, and `numberp` stays (its `undefined variable`).
    let all =
        "defun f(p) x := 1; if p goto a; x := x + 1; a: _t3 := numberp(x); return _t3; end defun;\ny := f(true);\n";
    assert!(numbers_body(all, true).contains("return true;"), "{}", numbers_body(all, true));
    let some = "defun f(p) if p goto a; x := 1; a: _t3 := numberp(x); return _t3; end defun;\ny := f(true);\n";
    assert!(numbers_body(some, true).contains("numberp(x)"));
    // `check_number` of an unbound name keeps its read (a copy reports the same error).
    let unbound = "defun f(p) _t1 := check_number(x, \"=\"); return _t1; end defun;\ny := f(1);\n";
    assert!(numbers_body(unbound, true).contains("return x;"), "{}", numbers_body(unbound, true));
}

#[test]
fn type_checks_stay_where_a_name_may_hold_another_value() {
    let f = "defun f(p) _t1 := check_number(g, \"=\"); _t2 := _t1 == p; assert _t2; return 0; end defun;\n";
    // A function writes a string to it.
    let h = "defun h() g := \"s\"; return 0; end defun;\n";
    assert!(numbers_body(&format!("{h}{f}{DEFVAR}y := h();\nz := f(2);\n"), true).contains("check_number(g"));
    // `f` runs while `g` still holds its declaration's `false`.
    let early = format!("{f}g := false;\ny := f(2);\ng := 1;\nz := f(3);\n");
    assert!(numbers_body(&early, true).contains("check_number(g"));
    // Set by a call's result (not a getter, which `inline` would make a copy), or a parameter.
    let k = "defun k(q) return q; end defun;\n";
    assert!(numbers_body(&format!("{k}{f}g := k(1);\nz := f(2);\n"), true).contains("check_number(g"));
    let param = "defun f(p) _t1 := check_number(p, \"=\"); return _t1; end defun;\ny := f(1);\n";
    assert!(numbers_body(param, true).contains("check_number(p"));
    // A name drawn as a Boolean.
    let sym = format!("{f}sym g bool;\nz := f(2);\n");
    assert!(numbers_body(&sym, true).contains("check_number(g"));
    let int = format!("{f}sym g int;\nz := f(2);\n");
    assert!(!numbers_body(&int, true).contains("check_number(g"));
}
