//! In-process tests of the analysis core, without LSP: files come from a map.

use super::*;
use crate::term::Const;
use std::sync::mpsc::{channel, Receiver};
use std::time::Duration;

struct Mem(HashMap<String, String>);

impl crate::loader::FileSource for Mem {
    fn read(&self, path: &str, _root: Option<&str>) -> Result<Arc<str>, crate::loader::ReadError> {
        self.0.get(path).map(|t| Arc::from(t.as_str())).ok_or(crate::loader::ReadError::NotFound)
    }
}

const MODEL: &str = "(defparameter *limit* 3)\n(defvar *x* (sym-int 'x 0 5))\n\n(defun step-it (n)\n  \"Checks N against the limit.\"\n  (assert (<= n *limit*) () \"n is over the limit\")\n  n)\n";
const PLAN: &str = "(load \"model.lisp\")\n\n(defun run ()\n  (step-it *x*))\n\n(run)\n";

fn setup(files: &[(&str, &str)]) -> (Analysis, Receiver<Event>) {
    let m: HashMap<String, String> = files.iter().map(|(p, t)| (p.to_string(), t.to_string())).collect();
    let (tx, rx) = channel();
    let tx = parking_lot::Mutex::new(tx);
    let notify: Notify = Arc::new(move |e| {
        let _ = tx.lock().send(e);
    });
    let mut a = Analysis::new(Arc::new(Mem(m)), notify);
    a.set_client_settings(Settings { debounce_ms: 0, ..Settings::default() });
    (a, rx)
}

/// Runs due verifications and feeds their reports back until none is running.
fn settle(a: &mut Analysis, rx: &Receiver<Event>) {
    a.update(Instant::now());
    a.start_due(Instant::now() + Duration::from_secs(3600));
    while a.contexts.values().any(|c| c.job.is_some()) {
        let e = rx.recv_timeout(Duration::from_secs(60)).expect("a worker report");
        a.on_event(e, Instant::now());
    }
}

fn errors(a: &Analysis, p: &str) -> Vec<EditorDiagnostic> {
    a.diagnostics(p).into_iter().filter(|d| d.severity == Severity::Error).collect()
}

#[test]
fn a_violation_in_a_loaded_model_lands_in_both_files_and_goes_stale_on_edit() {
    let (mut a, rx) = setup(&[("w/model.lisp", MODEL)]);
    a.open("w/plan.lisp", PLAN, 1);
    settle(&mut a, &rx);
    let r = a.verification_result("w/plan.lisp").expect("done");
    assert_eq!(r.verdict, Verdict::Violated);
    assert_eq!(r.violations[0].violation().counterexample, vec![("x".to_string(), Const::Int(4.into()))]);
    assert_eq!(
        (r.violations[0].path.as_str(), r.violations[0].range.start),
        ("w/model.lisp", Pos { line: 5, character: 2 })
    );
    let m = errors(&a, "w/model.lisp");
    assert_eq!(m.len(), 1);
    assert_eq!(m[0].message, "assert: n is over the limit");
    assert_eq!(m[0].range.start, Pos { line: 5, character: 2 });
    assert_eq!(m[0].related.len(), 3, "{:?}", m[0].related);
    let p = errors(&a, "w/plan.lisp");
    assert_eq!(p.len(), 1);
    assert!(p[0].message.starts_with("violates assert at model.lisp:6:3"), "{}", p[0].message);
    assert_eq!(p[0].range.start, Pos { line: 3, character: 2 }, "the call in `run`");
    // An edit that changes the IPVL: until the new result, the old one is stale.
    assert!(a.change("w/plan.lisp", 2, &[Edit { range: None, text: PLAN.replace("(run)\n", "(run)\n(run)\n") }]));
    a.update(Instant::now());
    assert!(a.verification_result("w/plan.lisp").is_none(), "pending");
    assert!(errors(&a, "w/model.lisp")[0].message.ends_with(" (stale)"));
    settle(&mut a, &rx);
    let r = a.verification_result("w/plan.lisp").expect("done");
    assert_eq!(r.version, Some(2));
    assert!(!r.reused);
    assert!(!errors(&a, "w/model.lisp")[0].message.ends_with(" (stale)"));
    // The model is not an entry and, loaded by the open plan, no context of its own.
    a.open("w/model.lisp", MODEL, 1);
    a.update(Instant::now());
    assert_eq!(a.entries(), vec!["w/plan.lisp".to_string()]);
    assert!(!a.contexts.contains_key("w/model.lisp"));
    // Fix the model in its buffer: the plan verifies.
    a.change("w/model.lisp", 2, &[Edit { range: None, text: MODEL.replace("*limit* 3", "*limit* 5") }]);
    settle(&mut a, &rx);
    assert_eq!(a.verification_result("w/plan.lisp").unwrap().verdict, Verdict::Verified);
    assert!(errors(&a, "w/model.lisp").is_empty() && errors(&a, "w/plan.lisp").is_empty());
}

#[test]
fn whitespace_and_comments_reuse_the_result_at_the_new_positions() {
    let (mut a, rx) = setup(&[("w/model.lisp", MODEL)]);
    a.open("w/plan.lisp", PLAN, 1);
    settle(&mut a, &rx);
    a.change("w/plan.lisp", 2, &[Edit { range: None, text: format!(";; hello\n\n{PLAN}") }]);
    a.update(Instant::now());
    assert!(a.next_deadline().is_none(), "nothing to verify");
    let r = a.verification_result("w/plan.lisp").expect("no wait");
    assert!(r.reused);
    assert_eq!(r.version, Some(2));
    let p = errors(&a, "w/plan.lisp");
    assert_eq!(p[0].range.start, Pos { line: 5, character: 2 }, "moved down two lines");
    assert!(!p[0].message.ends_with("(stale)"));
}

/// Every method takes a path as the others do: `version` normalises it too.
#[test]
fn version_normalises_its_path() {
    let (mut a, _rx) = setup(&[]);
    a.open("w/plan.lisp", PLAN, 4);
    assert_eq!(a.version("w/./lib/../plan.lisp"), Some(4));
    assert_eq!(a.version("w/plan.lisp"), Some(4));
    assert_eq!(a.version("w/other.lisp"), None);
}

#[test]
fn the_counterexample_pins_a_replayable_world() {
    let (mut a, rx) = setup(&[("w/model.lisp", MODEL)]);
    a.open("w/plan.lisp", PLAN, 1);
    settle(&mut a, &rx);
    let t = a.counterexample_as_test("w/plan.lisp", 0, None).unwrap();
    let t = t.as_str();
    assert!(t.contains(";; set: x=4"), "{t}");
    // Replay: the pinned program has no symbolic input left and fails at the same place.
    let sets: Vec<(String, String)> = t
        .lines()
        .filter_map(|l| l.strip_prefix(";; set: "))
        .filter_map(|l| l.split_once('=').map(|(k, v)| (k.to_string(), v.to_string())))
        .collect();
    let mut files = compile::FileSet::new();
    files.insert("w/plan.lisp", PLAN);
    files.insert("w/model.lisp", MODEL);
    let out = Compiler::new().compile(&files, "w/plan.lisp", &compile::Options { root: None, set: sets });
    let prog = out.program.expect("compiles");
    let r = crate::engine::run(&prog, crate::engine::Options::default(), &CancelToken::new());
    assert_eq!(r.verdict, crate::engine::Verdict::Violated);
    assert_eq!(r.violations[0].loc.line, 6);
    assert!(r.violations[0].counterexample.is_empty());
    let show = a.show_counterexample("w/plan.lisp", 0, Some(Some(1))).unwrap();
    // An index from the result of another version is refused, not answered with another violation.
    let stale = a.show_counterexample("w/plan.lisp", 0, Some(Some(7)));
    assert_eq!(stale.err(), Some(CexError::Stale { asked: Some(7), now: Some(1) }));
    assert_eq!(a.counterexample_as_test("w/plan.lisp", 9, None).err(), Some(CexError::NoSuchViolation));
    assert_eq!(show.world, vec![("x".to_string(), Const::Int(4.into()))]);
    assert!(show.wumpus.is_none(), "a generic world");
    // The globals at the violation, and the same as the concrete replay has them there.
    let mut state = show.state.clone();
    state.sort();
    assert_eq!(state, vec![("*limit*".to_string(), "3".to_string()), ("*x*".to_string(), "4".to_string())]);
    assert_eq!(cex::state(&prog, &r.violations[0]), show.state);
    assert!(show.text.contains("model.lisp:6:3: assert: n is over the limit"));
}

#[test]
fn closing_drops_results_and_redefinitions_warn() {
    let (mut a, rx) = setup(&[("w/model.lisp", MODEL)]);
    a.open("w/plan.lisp", &format!("{PLAN}(defparameter *limit* 10)\n"), 1);
    settle(&mut a, &rx);
    let w: Vec<EditorDiagnostic> =
        a.diagnostics("w/plan.lisp").into_iter().filter(|d| d.severity == Severity::Warning).collect();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].message.contains("`*limit*` is already defined in `model.lisp`"));
    assert_eq!(w[0].range.start.line, 6);
    a.close("w/plan.lisp");
    a.update(Instant::now());
    assert!(a.contexts.is_empty());
    assert!(a.diagnostics("w/model.lisp").is_empty());
    assert!(a.involved_files().is_empty());
}

#[test]
fn hover_shows_signatures_docstrings_and_violations() {
    let (mut a, rx) = setup(&[("w/model.lisp", MODEL)]);
    a.open("w/plan.lisp", PLAN, 1);
    settle(&mut a, &rx);
    // Over `step-it` in the plan: its signature and docstring from the model, and the
    // violation on whose path the call lies.
    let (_, parts) = a.hover("w/plan.lisp", Pos { line: 3, character: 4 }).unwrap();
    assert_eq!(parts[0], HoverPart::Code("(defun step-it (n))".into()));
    assert_eq!(parts[1], HoverPart::Text("Checks N against the limit.".into()));
    assert!(parts.iter().any(|p| matches!(p, HoverPart::Text(t) if t.contains("on the failing path of **assert**"))));
    assert!(parts.contains(&HoverPart::Code("x = 4".into())));
    // The failing path's condition, and the paths reaching the call with their conditions.
    assert!(parts.contains(&HoverPart::Text("on the path where:".into())), "{parts:?}");
    assert!(parts.iter().any(|p| matches!(p, HoverPart::Text(t) if t.starts_with("reached on "))), "{parts:?}");
    assert!(a.hover("w/plan.lisp", Pos { line: 1, character: 0 }).is_none());
    assert!(a.hover("w/nope.lisp", Pos { line: 0, character: 0 }).is_none());
    // Symbols and definitions across the loaded file.
    let s = a.symbols("w/plan.lisp");
    assert_eq!(s.len(), 1);
    assert_eq!(s[0].detail, "(run)");
    let d = a.definition("w/plan.lisp", Pos { line: 3, character: 4 });
    assert_eq!(
        d,
        vec![(
            "w/model.lisp".to_string(),
            Range { start: Pos { line: 3, character: 7 }, end: Pos { line: 3, character: 14 } }
        )]
    );
}

#[test]
fn verify_off_and_bounds_are_reported() {
    let (mut a, rx) = setup(&[("w/model.lisp", MODEL)]);
    a.set_client_settings(Settings { max_paths: Some(1), debounce_ms: 0, ..Settings::default() });
    let plan = "(defvar *y* (sym-int 'y 0 9))\n(if (> *y* 4) (assert (> *y* 0)) (assert (>= *y* 0)))\n";
    a.open("w/p.lisp", plan, 1);
    settle(&mut a, &rx);
    let r = a.verification_result("w/p.lisp").unwrap();
    assert_eq!(r.verdict, Verdict::Unknown);
    let info: Vec<EditorDiagnostic> =
        a.diagnostics("w/p.lisp").into_iter().filter(|d| d.severity == Severity::Information).collect();
    assert_eq!(info.len(), 1);
    assert!(info[0].message.starts_with("verification incomplete: max-paths"), "{}", info[0].message);
    assert!(info[0].message.ends_with("1 paths explored"));
    assert_eq!(info[0].range.start, Pos { line: 0, character: 0 });
    a.set_client_settings(Settings { max_paths: Some(1), verify: VerifyMode::Off, ..Settings::default() });
    a.update(Instant::now());
    assert_eq!(a.verification_result("w/p.lisp").unwrap().verdict, Verdict::Off);
    // With verification off, "verify now" still verifies (editor7 F12).
    assert_eq!(a.status("w/p.lisp").unwrap().state, State::Off);
    a.verify_now("w/p.lisp", Instant::now());
    settle(&mut a, &rx);
    assert_eq!(a.verification_result("w/p.lisp").unwrap().verdict, Verdict::Unknown);
    assert_eq!(a.status("w/p.lisp").unwrap().state, State::Incomplete);
}

#[test]
fn on_save_mode_verifies_only_on_save() {
    let (mut a, rx) = setup(&[("w/model.lisp", MODEL)]);
    a.set_client_settings(Settings { verify: VerifyMode::OnSave, debounce_ms: 0, ..Settings::default() });
    a.open("w/plan.lisp", PLAN, 1);
    a.update(Instant::now());
    // A plan just opened is verified once (editor7 F12: else no result until a save).
    assert!(a.next_deadline().is_some(), "verified on open");
    settle(&mut a, &rx);
    assert_eq!(a.verification_result("w/plan.lisp").unwrap().verdict, Verdict::Violated);
    a.update(Instant::now());
    assert!(a.next_deadline().is_none(), "once");
    a.save("w/plan.lisp", Instant::now());
    assert!(a.next_deadline().is_some());
    settle(&mut a, &rx);
    assert_eq!(a.verification_result("w/plan.lisp").unwrap().verdict, Verdict::Violated);
    // An edit does not verify; the result is shown stale until the next save.
    a.change("w/plan.lisp", 2, &[Edit { range: None, text: PLAN.replace("(run)\n", "(run)\n(run)\n") }]);
    a.update(Instant::now());
    assert!(a.next_deadline().is_none());
    let r = a.verification_result("w/plan.lisp").unwrap();
    assert!(r.stale);
    assert!(errors(&a, "w/plan.lisp")[0].message.ends_with("(stale)"));
}

#[test]
fn a_model_that_runs_code_is_an_entry_only_while_no_open_plan_loads_it() {
    let model = format!("{MODEL}(assume (>= *x* 0))\n");
    let (mut a, rx) = setup(&[("w/model.lisp", &model)]);
    a.open("w/model.lisp", &model, 1);
    a.open("w/plan.lisp", PLAN, 1);
    settle(&mut a, &rx);
    assert_eq!(a.entries(), vec!["w/plan.lisp".to_string()]);
    assert_eq!(a.verification_result("w/model.lisp").unwrap().path, "w/plan.lisp");
    a.close("w/plan.lisp");
    settle(&mut a, &rx);
    assert_eq!(a.entries(), vec!["w/model.lisp".to_string()]);
    assert_eq!(a.verification_result("w/model.lisp").unwrap().verdict, Verdict::Verified);
}

const FORM_PLAN: &str = "(defvar *k* 1)\n\n(defun run ()\n  (let ((y (+ *k* 0)))\n    (setq y (+ y 0))\n    (assert (= y 2) () \"y is not 2\")))\n\n(run)\n";
const ASSERT: &str = "(assert (= y 2) () \"y is not 2\")";

/// One range edit: start (line, column), end, replacement.
type E = ((u32, u32), (u32, u32), &'static str);

/// The oracle: `edits` applied to an ASCII text by line and column, independently of `Text`.
fn edited(text: &str, edits: &[E]) -> String {
    let mut t = text.to_string();
    for &((l1, c1), (l2, c2), ins) in edits {
        let at = |l: u32, c: u32| t.split_inclusive('\n').take(l as usize).map(str::len).sum::<usize>() + c as usize;
        let (s, e) = (at(l1, c1), at(l2, c2));
        t.replace_range(s..e, ins);
    }
    t
}

/// Where `needle` is in `text`, as the editor's range (ASCII: columns are bytes).
fn place(text: &str, needle: &str) -> Range {
    let o = text.find(needle).expect("the diagnosed text is still there");
    let pos = |o: usize| {
        let before = &text[..o];
        let line = before.matches('\n').count() as u32;
        Pos { line, character: (o - before.rfind('\n').map_or(0, |n| n + 1)) as u32 }
    };
    Range { start: pos(o), end: pos(o + needle.len()) }
}

#[test]
fn stale_diagnostics_follow_the_diagnosed_text_through_edits_of_earlier_lines() {
    let cases: [(&str, Vec<E>); 6] = [
        ("insert on an earlier line of the form", vec![((4, 4), (4, 4), "(+ 1 2) ")]),
        ("delete on an earlier line of the form", vec![((4, 4), (4, 20), "")]),
        ("insert with newlines", vec![((4, 4), (4, 4), "(setq y (* y 1))\n    (setq y (- y 0))\n    ")]),
        ("delete a newline", vec![((3, 22), (4, 4), " ")]),
        (
            "several changes in one didChange",
            vec![((4, 4), (4, 20), "(setq y (* y 1))"), ((0, 12), (0, 13), "12"), ((3, 2), (3, 2), "\n  ")],
        ),
        ("delete then insert the same", vec![((4, 4), (4, 6), ""), ((4, 4), (4, 4), "(s")]),
    ];
    for (what, edits) in cases {
        let (mut a, rx) = setup(&[]);
        a.open("w/plan.lisp", FORM_PLAN, 1);
        settle(&mut a, &rx);
        let before = errors(&a, "w/plan.lisp");
        assert_eq!(before.len(), 1, "{before:?}");
        assert_eq!(before[0].range, place(FORM_PLAN, ASSERT));
        let want = edited(FORM_PLAN, &edits);
        let es: Vec<Edit> = edits
            .iter()
            .map(|&((l1, c1), (l2, c2), t)| Edit {
                range: Some(Range { start: Pos { line: l1, character: c1 }, end: Pos { line: l2, character: c2 } }),
                text: t.to_string(),
            })
            .collect();
        assert!(a.change("w/plan.lisp", 2, &es));
        assert_eq!(a.document_text("w/plan.lisp").map(|(_, t)| t), Some(want.clone()), "{what}");
        a.update(Instant::now());
        let after = errors(&a, "w/plan.lisp");
        assert_eq!(after.len(), 1, "{what}: {after:?}");
        assert_eq!(after[0].range, place(&want, ASSERT), "{what}");
        let code_changed = ["insert on", "delete on", "insert with", "several"].iter().any(|p| what.starts_with(p));
        assert_eq!(after[0].message.ends_with("(stale)"), code_changed, "{what}: {}", after[0].message);
    }
}

#[test]
fn moved_offsets_keep_a_pure_insertion_outside_the_range() {
    let old: Vec<(String, Arc<str>)> = vec![("f".into(), Arc::from("ab(x)cd"))];
    let new: Vec<(String, Arc<str>)> = vec![("f".into(), Arc::from("ab(x)ZZcd"))];
    let m = diagnostics::Moved::new(&old, &new);
    // A range ending where text was inserted does not grow; one starting there moves.
    assert_eq!(m.offset("f", 5, true), 5);
    assert_eq!(m.offset("f", 5, false), 7);
    assert_eq!(m.offset("f", 2, false), 2);
    assert_eq!(m.offset("other", 9, false), 9);
}

#[test]
fn a_client_set_of_a_global_the_plan_does_not_define_is_ignored_with_a_note() {
    let (mut a, rx) = setup(&[]);
    let set = vec![("world-size".to_string(), "4".to_string()), ("k".to_string(), "2".to_string())];
    a.set_client_settings(Settings { debounce_ms: 0, set, ..Settings::default() });
    a.open("w/plan.lisp", FORM_PLAN, 1);
    settle(&mut a, &rx);
    // `*k*` is set (so the assert holds), `world-size` is not the plan's and only noted.
    assert_eq!(a.verification_result("w/plan.lisp").expect("done").verdict, Verdict::Verified);
    let d = a.diagnostics("w/plan.lisp");
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0].severity, Severity::Information);
    assert_eq!(d[0].message, "seecer.set world-size ignored: this plan defines no `*world-size*`");
}

/// editor7 F5 at depth: which names `seecer.set` may set comes from the compiler
/// (`Output::settable`), not from its error text; a name the plan comes to define is set
/// from then on, and one it stops defining is dropped again.
#[test]
fn the_names_a_plan_can_set_follow_its_definitions() {
    let (mut a, rx) = setup(&[]);
    let set = vec![("n".to_string(), "2".to_string())];
    a.set_client_settings(Settings { debounce_ms: 0, set, ..Settings::default() });
    let without = "(defvar *k* 2)\n(assert (= *k* 2))\n";
    a.open("w/p.lisp", without, 1);
    settle(&mut a, &rx);
    assert_eq!(a.verification_result("w/p.lisp").unwrap().verdict, Verdict::Verified);
    let notes = |a: &Analysis| -> Vec<String> { a.diagnostics("w/p.lisp").into_iter().map(|d| d.message).collect() };
    assert_eq!(notes(&a), vec!["seecer.set n ignored: this plan defines no `*n*`".to_string()]);
    // Now the plan defines `*n*`: the setting applies (the assert holds only with n = 2).
    let with = "(defvar *n* 0)\n(assert (= *n* 2))\n";
    a.change("w/p.lisp", 2, &[Edit { range: None, text: with.into() }]);
    settle(&mut a, &rx);
    assert_eq!(a.verification_result("w/p.lisp").unwrap().verdict, Verdict::Verified);
    assert!(notes(&a).is_empty(), "{:?}", notes(&a));
    // And back: no `*n*`, no error, the note again.
    a.change("w/p.lisp", 3, &[Edit { range: None, text: without.into() }]);
    settle(&mut a, &rx);
    assert_eq!(a.verification_result("w/p.lisp").unwrap().verdict, Verdict::Verified);
    assert_eq!(notes(&a).len(), 1);
    // The compiler itself says what `--set` can set.
    let mut files = crate::compile::FileSet::new();
    files.insert("w/q.lisp", "(defvar *a* 1)\n(defparameter b 2)\n(declaim (special *c*))\n(defun f () 1)\n");
    let out = Compiler::new().compile(&files, "w/q.lisp", &compile::Options::default());
    let names = out.settable.expect("read");
    assert!(names.contains(&"*A*".to_string()) && names.contains(&"*C*".to_string()), "{names:?}");
    assert!(!names.iter().any(|n| n.contains('F')), "{names:?}");
}

/// editor7 F12: right after "verify now" on unchanged text the counterexample commands still
/// answer from the last result (before, the result was dropped: "no such violation").
#[test]
fn verify_now_keeps_serving_the_last_result_until_the_new_one() {
    let (mut a, rx) = setup(&[("w/model.lisp", MODEL)]);
    a.open("w/plan.lisp", PLAN, 1);
    settle(&mut a, &rx);
    assert!(a.show_counterexample("w/plan.lisp", 0, Some(Some(1))).is_ok());
    a.verify_now("w/plan.lisp", Instant::now());
    a.update(Instant::now());
    assert!(a.verification_result("w/plan.lisp").is_none(), "waits for the run asked for");
    let c = a.show_counterexample("w/plan.lisp", 0, Some(Some(1)));
    assert!(c.is_ok(), "{:?}", c.err());
    assert!(a.counterexample_as_test("w/plan.lisp", 0, Some(Some(1))).is_ok());
    settle(&mut a, &rx);
    let r = a.verification_result("w/plan.lisp").expect("done");
    assert_eq!(r.verdict, Verdict::Violated);
    assert!(a.show_counterexample("w/plan.lisp", 0, Some(Some(1))).is_ok());
}

/// editor7 F12: a `seecer.toml` whose `entries` names a file that does not exist is said at
/// 1:1 of the plan, as its other mistakes are, instead of verification silently off.
#[test]
fn a_missing_entry_of_seecer_toml_is_reported_at_the_plan() {
    let (mut a, rx) =
        setup(&[("/w/seecer.toml", "entries = [\"nope.lisp\", \"plan.lisp\"]\n"), ("/w/model.lisp", MODEL)]);
    a.set_root(Some("/w".into()));
    a.open("/w/plan.lisp", PLAN, 1);
    settle(&mut a, &rx);
    let warn: Vec<EditorDiagnostic> =
        a.diagnostics("/w/plan.lisp").into_iter().filter(|d| d.severity == Severity::Warning).collect();
    assert_eq!(warn.len(), 1, "{warn:?}");
    assert_eq!(warn[0].message, "seecer.toml: entries: no such file `nope.lisp`");
    assert_eq!(warn[0].range, Range::default());
    // Opening it (a new, unsaved plan) is enough.
    a.open("/w/nope.lisp", "(assert t)\n", 1);
    settle(&mut a, &rx);
    assert!(a.diagnostics("/w/plan.lisp").iter().all(|d| d.severity != Severity::Warning));
}
