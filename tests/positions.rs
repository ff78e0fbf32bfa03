//! Positions and file identities: every instruction of a compiled plan has an absolute
//! position consistent with its file's text (no placeholder `0:0` left from the relative
//! positions of the compiler's fragments), and a file's `FileId` is its path, whatever the
//! order in which files are loaded.

use seecer::compile::{Compiler, FileSet, Options};
use seecer::diag::{FileId, LineIndex};
use seecer::ipvl::{Loc, Program};

fn plans() -> Vec<String> {
    let mut v = Vec::new();
    for dir in ["tests/cpl", "examples/cpl", "examples/wumpus"] {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "lisp") {
                v.push(p.to_string_lossy().into_owned());
            }
        }
    }
    v.sort();
    v
}

/// Checks `loc` against the text of its file: a 1-based line and column that are where its
/// byte range starts, and a range inside the file.
fn check(
    prog: &Program,
    loc: Loc,
    texts: &mut std::collections::HashMap<String, (String, LineIndex)>,
) -> Result<(), String> {
    let Some(id) = prog.file_id(loc) else { return Err(format!("{loc:?}: no such file index")) };
    let (text, index) = texts.entry(id.to_string()).or_insert_with(|| {
        let t = std::fs::read_to_string(id.as_str()).unwrap();
        let ix = LineIndex::new(&t);
        (t, ix)
    });
    if loc.line == 0 || loc.col == 0 {
        return Err(format!("{id}: {loc:?}: a placeholder position"));
    }
    if loc.start > loc.end || loc.end as usize > text.len() {
        return Err(format!("{id}: {loc:?}: range outside the file"));
    }
    if index.line_col(text, loc.start as usize) != (loc.line, loc.col) {
        return Err(format!("{id}: {loc:?}: line and column are not where the range starts"));
    }
    Ok(())
}

#[test]
fn every_compiled_instruction_has_an_absolute_position_in_its_file() {
    let mut checked = 0;
    let mut failures = Vec::new();
    let mut texts = Default::default();
    for plan in plans() {
        let out =
            seecer::loader::compile(&mut Compiler::new(), &seecer::loader::DiskSource, &plan, &Options::default());
        let Some(prog) = out.program else { continue };
        let locs = prog
            .top
            .iter()
            .map(|i| i.loc)
            .chain(prog.functions.iter().flat_map(|f| std::iter::once(f.loc).chain(f.body.iter().map(|i| i.loc))));
        for loc in locs {
            checked += 1;
            if let Err(e) = check(&prog, loc, &mut texts) {
                failures.push(format!("{plan}: {e}"));
            }
        }
        // Compile diagnostics (warnings, hints) are where their range is, too.
        for d in &out.diagnostics {
            let text = std::fs::read_to_string(d.file.as_str()).unwrap();
            let at = LineIndex::new(&text).line_col(&text, d.span().start);
            if at != (d.line, d.col) || d.span().end > text.len() {
                failures.push(format!("{plan}: {d}: range {:?} is at {at:?}", d.range));
            }
        }
    }
    assert!(checked > 10_000, "only {checked} instructions checked");
    failures.truncate(20);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

const A: &str = "(defun fa () 1)\n";
const B: &str = ";; b\n(defun fb () (+ (fa) 1))\n";
const B_BAD: &str = ";; b\n(defun fb () (throw 'a))\n";

/// A plan loading `a.lisp` and `b.lisp` in the given order, the files inserted in that order.
fn compile_in_order(first: &str, b: &str) -> (FileSet, seecer::compile::Output) {
    let (x, y) = if first == "a" { ("a", "b") } else { ("b", "a") };
    let plan = format!("(load \"lib/{x}.lisp\")\n(load \"lib/{y}.lisp\")\n(assert (= (fb) 2))\n");
    let mut fs = FileSet::new();
    let text = |n: &str| if n == "a" { A } else { b };
    fs.insert(&format!("p/./lib/{x}.lisp"), text(x));
    fs.insert(&format!("p/lib/../lib/{y}.lisp"), text(y));
    fs.insert("p/plan.lisp", &plan);
    let out = Compiler::new().compile(&fs, "p/plan.lisp", &Options::default());
    (fs, out)
}

#[test]
fn file_ids_do_not_depend_on_load_order() {
    let b = FileId::new("p/lib/b.lisp");
    for first in ["a", "b"] {
        let (fs, out) = compile_in_order(first, B_BAD);
        assert_eq!(fs.id("p/lib/./b.lisp"), Some(b.clone()));
        let e: Vec<_> = out.errors().collect();
        assert_eq!(e.len(), 1, "{e:?}");
        assert_eq!(e[0].file, b, "loading {first} first");
        // The id resolves to the right file's text, and the range to the offending form.
        let src = fs.source(&e[0].file).unwrap();
        assert_eq!(&src.text[e[0].span()], "(throw 'a)");
        assert_eq!((e[0].line, e[0].col), (2, 14));

        let (fs, out) = compile_in_order(first, B);
        let prog = out.program.unwrap_or_else(|| panic!("{:?}", out.diagnostics));
        let mut ids: Vec<&FileId> = prog.files.iter().collect();
        ids.sort();
        assert_eq!(ids, vec!["p/lib/a.lisp", "p/lib/b.lisp", "p/plan.lisp"]);
        for f in &prog.functions {
            let id = prog.file_id(f.loc).unwrap();
            let text = &fs.source(id).unwrap().text;
            let def = &text[f.loc.start as usize..f.loc.end as usize];
            let name = f.display.as_deref().unwrap_or("?");
            assert!(def.starts_with(&format!("(defun {name} ")), "{name} at {id}: {def:?}");
        }
    }
}

/// A violation as a `Diagnostic`: at the violated form of its file, `kind: message`, with the
/// call stack as related places at the calls, each in its own file.
#[test]
fn a_violation_is_a_diagnostic_with_its_stack() {
    let lib = ";; lib\n(defun check (x)\n  (assert (> x 0)))\n";
    let plan = "(load \"lib.lisp\")\n(defun run (y) (check y))\n(run (sym-int \"n\"))\n";
    let mut fs = FileSet::new();
    fs.insert("p/lib.lisp", lib);
    fs.insert("p/plan.lisp", plan);
    let out = Compiler::new().compile(&fs, "p/plan.lisp", &Options::default());
    let prog = out.program.unwrap_or_else(|| panic!("{:?}", out.diagnostics));
    let r = seecer::engine::run(&prog, seecer::engine::Options::default(), &seecer::cancel::CancelToken::new());
    assert_eq!(r.violations.len(), 1);
    let v = &r.violations[0];
    let d = v.diagnostic(&prog);
    assert_eq!(d.file, "p/lib.lisp");
    assert_eq!(&lib[d.span()], "(assert (> x 0))");
    assert_eq!((d.line, d.col), (v.loc.line, v.loc.col));
    assert_eq!(d.to_string(), format!("p/lib.lisp:3:3: error: assert: {}", v.message));
    let related: Vec<(String, &str, &str)> = d
        .related
        .iter()
        .map(|r| {
            let text = fs.source(&r.file).unwrap().text.clone();
            let at = text[usize::from(r.range.start())..usize::from(r.range.end())].to_string();
            (at, r.file.as_str(), r.message.as_str())
        })
        .collect();
    assert_eq!(
        related,
        vec![
            ("(assert (> x 0))".to_string(), "p/lib.lisp", "in check"),
            ("(check y)".to_string(), "p/plan.lisp", "in run"),
            ("(run (sym-int \"n\"))".to_string(), "p/plan.lisp", "in <top>"),
        ]
    );
}

/// A lexer error is at the character the lexer cannot go on from, not an empty range.
#[test]
fn ipvl_lexer_errors_have_the_offending_character_as_range() {
    for (text, at) in [("x := 1;\ny := @;\n", "@"), ("x := \"abc\n", "\""), ("y := ü;\n", "ü")] {
        let errs = seecer::ipvl::parse("l.ipvl", text).err().unwrap();
        assert_eq!(errs.len(), 1, "{errs:?}");
        assert_eq!(&text[errs[0].span()], at, "{text:?}: {errs:?}");
        assert_eq!(errs[0].line, text[..errs[0].span().start].matches('\n').count() as u32 + 1);
    }
}

/// IPVL parse errors are diagnostics of the file, each at the offending token's range.
#[test]
fn ipvl_errors_are_diagnostics_at_the_offending_token() {
    let text = "x := 1;\ny := := 2;\ngoto nowhere;\nz := 3 +;\n";
    let errs = seecer::ipvl::parse("dir/bad.ipvl", text).err().unwrap();
    let got: Vec<(String, u32, u32, &str)> =
        errs.iter().map(|d| (d.to_string(), d.line, d.col, &text[d.span()])).collect();
    assert_eq!(got.len(), 3, "{got:?}");
    for ((shown, line, col, _), d) in got.iter().zip(&errs) {
        assert!(shown.starts_with(&format!("dir/bad.ipvl:{line}:{col}: error: ")), "{shown}");
        assert_eq!(d.file, "dir/bad.ipvl");
    }
    let at: Vec<(u32, &str)> = got.iter().map(|g| (g.1, g.3)).collect();
    assert!(at.contains(&(2, ":=")), "{got:?}");
    assert!(at.contains(&(3, "nowhere")), "{got:?}");
    assert!(at.contains(&(4, ";")), "{got:?}");
}
