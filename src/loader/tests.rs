use super::*;
use std::cell::RefCell;

/// Files in memory, with errors where wanted; counts reads.
#[derive(Default)]
struct Mem {
    files: BTreeMap<String, Result<String, ReadError>>,
    reads: RefCell<Vec<String>>,
}

impl Mem {
    fn with(files: &[(&str, Result<&str, ReadError>)]) -> Mem {
        let files = files.iter().map(|(p, r)| (p.to_string(), r.clone().map(String::from))).collect();
        Mem { files, reads: RefCell::default() }
    }
}

impl FileSource for Mem {
    fn read(&self, path: &str, _root: Option<&str>) -> Result<Arc<str>, ReadError> {
        self.reads.borrow_mut().push(path.to_string());
        match self.files.get(path) {
            Some(Ok(t)) => Ok(Arc::from(t.as_str())),
            Some(Err(e)) => Err(e.clone()),
            None => Err(ReadError::NotFound),
        }
    }
}

fn run(src: &dyn FileSource, plan: &str) -> Output {
    compile(&mut Compiler::new(), src, plan, &Options::default())
}

fn errors(out: &Output) -> Vec<String> {
    out.errors().map(|d| d.to_string()).collect()
}

#[test]
fn a_chain_of_loads_reads_each_file_once() {
    let m = Mem::with(&[
        ("p/plan.lisp", Ok("(load \"a.lisp\")\n(load \"sub/b.lisp\")\n(assert (= (f) 3))\n")),
        ("p/a.lisp", Ok("(load \"sub/b.lisp\")\n(defun g () 1)\n")),
        ("p/sub/b.lisp", Ok("(load \"c.lisp\")\n(defun f () (+ (g) (h)))\n")),
        ("p/sub/c.lisp", Ok("(defun h () 2)\n")),
    ]);
    let out = run(&m, "p/plan.lisp");
    assert!(out.program.is_some(), "{:?}", out.diagnostics);
    let mut reads = m.reads.borrow().clone();
    reads.sort();
    assert_eq!(reads, vec!["p/a.lisp", "p/plan.lisp", "p/sub/b.lisp", "p/sub/c.lisp"]);
}

#[test]
fn read_errors_are_reported_at_the_load_form() {
    let cases = [
        (ReadError::NotFound, "cannot load `x.lisp`: no such file `x.lisp`"),
        (ReadError::OutsideRoot, "`x.lisp` is outside the project root `.`"),
        (
            ReadError::TooLarge(70 << 20),
            "cannot load `x.lisp` (`x.lisp`): file too large (73400320 bytes; the limit is 64 MiB)",
        ),
        (ReadError::NotRegular("a FIFO"), "cannot load `x.lisp` (`x.lisp`): not a regular file (a FIFO)"),
        (ReadError::NotUtf8, "not UTF-8 text"),
    ];
    for (err, want) in cases {
        let m = Mem::with(&[("plan.lisp", Ok("(defun f () 1)\n  (load \"x.lisp\")\n")), ("x.lisp", Err(err))]);
        let out = run(&m, "plan.lisp");
        assert_eq!(errors(&out).len(), 1, "{:?}", out.diagnostics);
        let e = out.errors().next().unwrap();
        assert!(e.message.contains(want), "{e}");
        assert_eq!((e.file.as_str(), e.line, e.col), ("plan.lisp", 2, 3));
        assert!(out.missing.is_empty());
    }
}

#[test]
fn the_plan_itself_gets_the_same_checks() {
    let m = Mem::with(&[("plan.lisp", Err(ReadError::TooLarge(1 << 30)))]);
    let e = errors(&run(&m, "plan.lisp"));
    assert_eq!(
        e,
        vec!["plan.lisp:1:1: error: cannot read `plan.lisp`: file too large (1073741824 bytes; the limit is 64 MiB)"]
    );
}

/// A source with endless files: `fN.lisp` loads `f(N+1).lisp`, or loads every one of 20 others.
struct Endless {
    wide: bool,
    reads: RefCell<usize>,
}

impl FileSource for Endless {
    fn read(&self, path: &str, _root: Option<&str>) -> Result<Arc<str>, ReadError> {
        *self.reads.borrow_mut() += 1;
        let n: u64 = path.trim_start_matches('f').trim_end_matches(".lisp").parse().map_err(|_| ReadError::NotFound)?;
        let text = if self.wide {
            (1..=20).map(|k| format!("(load \"f{}.lisp\")\n", n * 20 + k)).collect::<String>()
        } else {
            format!("(load \"f{}.lisp\")\n", n + 1)
        };
        Ok(Arc::from(text))
    }
}

#[test]
fn endless_loads_end_with_one_error() {
    let src = Endless { wide: false, reads: RefCell::new(0) };
    let out = run(&src, "f0.lisp");
    let e = errors(&out);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].contains(&format!("`load`s nested deeper than {}", compile::MAX_LOAD_DEPTH)), "{e:?}");
    assert_eq!(*src.reads.borrow(), compile::MAX_LOAD_DEPTH);

    let src = Endless { wide: true, reads: RefCell::new(0) };
    let out = run(&src, "f0.lisp");
    assert!(out.program.is_none());
    assert!(errors(&out).iter().all(|e| e.contains("too much loaded")), "{:?}", &errors(&out)[..3]);
    assert_eq!(*src.reads.borrow(), MAX_FILES);
}

#[test]
fn overlay_buffers_replace_files_until_closed() {
    let base =
        Mem::with(&[("plan.lisp", Ok("(load \"m.lisp\")\n(assert (= (f) 1))\n")), ("m.lisp", Ok("(defun f () 1)\n"))]);
    let mut o = OverlaySource::new(base);
    let verdict = |o: &OverlaySource<Mem>| {
        let p = run(o, "plan.lisp").program.expect("compiles");
        crate::engine::run(&p, crate::engine::Options::default(), &crate::cancel::CancelToken::new()).verdict
    };
    assert_eq!(verdict(&o), crate::engine::Verdict::Verified);
    o.open("./m.lisp", "(defun f () 2)\n");
    assert_eq!(verdict(&o), crate::engine::Verdict::Violated);
    o.close("m.lisp");
    assert_eq!(verdict(&o), crate::engine::Verdict::Verified);
    // A buffer for a file that does not exist on the base.
    o.open("n.lisp", "(defun f () 1)\n");
    o.open("plan.lisp", "(load \"n.lisp\")\n(assert (= (f) 1))\n");
    assert_eq!(verdict(&o), crate::engine::Verdict::Verified);
}
