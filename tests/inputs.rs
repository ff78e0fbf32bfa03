//! Bad and hostile input end to end: `load` confinement (symlinks, special files, size cap),
//! deeply nested input, one diagnostic per reader problem, and `--set` validation.

use seecer::compile::{Compiler, FileSet, Options};
use seecer::syntax::MAX_NESTING;

/// Compiles `text` as `plan.lisp` on a thread with `stack` bytes of stack.
fn compile_on(stack: usize, text: String) -> Vec<String> {
    std::thread::Builder::new()
        .stack_size(stack)
        .spawn(move || {
            let mut fs = FileSet::new();
            fs.insert("plan.lisp", &text);
            let out = Compiler::new().compile(&fs, "plan.lisp", &Options::default());
            out.errors().map(|d| d.to_string()).collect()
        })
        .unwrap()
        .join()
        .expect("no stack overflow")
}

/// Nesting up to the reader's limit compiles (the compiler's walk and quasiquote recurse once
/// per level) on a 4 MiB stack, half a main thread's; one level more is one reader error.
#[test]
fn nesting_at_the_limit_compiles_on_a_small_stack() {
    let d = MAX_NESTING - 2;
    let nest = |d: usize, open: &str, inner: &str, close: &str| format!("{}{inner}{}", open.repeat(d), close.repeat(d));
    for text in [
        format!("(defvar *x* 0)\n{}", nest(d, "(progn ", "(setq *x* 1)", ")")),
        nest(d, "(+ 1 ", "1", ")"),
        nest(d, "(if t ", "1", " 2)"),
        nest(d, "(let ((y 1)) ", "y", ")"),
        format!("(print '{})", nest(d, "(", "a", ")")),
        format!("(print `{})", nest(d, "(", "a", ")")),
        // Four levels a step: list, unquote, list, backquote.
        format!("(print `{})", nest(d / 4, "(x ,(car `", "(1)", "))")),
    ] {
        let errs = compile_on(4 << 20, text.clone());
        assert!(errs.is_empty(), "{}: {errs:?}", &text[..20]);
    }
    let too_deep = [
        nest(MAX_NESTING + 1, "(progn ", "1", ")"),
        format!("(print `{})", nest(d / 2, "(x ,(car `", "(1)", "))")),
        nest(MAX_NESTING + 1, "'", "x", ""),
    ];
    for text in too_deep {
        let errs = compile_on(4 << 20, text.clone());
        assert_eq!(errs.len(), 1, "{errs:?}");
        assert!(errs[0].ends_with(&format!("error: nesting deeper than {MAX_NESTING}")), "{errs:?}");
    }
}
