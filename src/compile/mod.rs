//! The CPL → IPVL compiler (paper §III-C2, Listing 1 → Listing 7).
//!
//! Pure: files come in as (path, text) pairs in a [`FileSet`], nothing here reads the disk.
//! Incremental: each top-level form is compiled on its own into a fragment, cached by the
//! form's text and by what it depends on (the signatures and special-ness of the symbols it
//! mentions, and a `--set` override of the variable it defines). Fragments hold positions
//! relative to the form, so a form that only moved in its file is not recompiled. Assembly
//! then concatenates fragments in execution order into one [`Program`] whose instructions
//! carry the file, line, column and byte range of the Lisp form they came from.

pub mod cl_vars;
mod conditions;
mod declarations;
mod dispatch;
mod forms;
mod lower;
pub mod names;
mod packages;
mod set;
pub mod subset;

pub use crate::syntax::ast::head_name;
pub use lower::{Globals, Signature};
pub use set::parse_set;

pub use crate::diag::{normalize, Diagnostic, Severity};

use crate::diag::{range, FileId, SourceFile, TextRange};
use crate::ipvl::{Call, Expr, Function, Instr, InstrKind, Loc, Name, Operand, Program};
use crate::loader::ReadError;
use crate::syntax::ast::{AstForm, DefGlobal, Defun, GlobalKind, Load};
use crate::syntax::{self, Form, SyntaxKind};
pub(crate) use lower::FormSpan;
use lower::{lambda_list, Frag, Lower};
use rustc_hash::{FxHashMap, FxHashSet, FxHasher};
use std::collections::BTreeMap;
use std::hash::{Hash, Hasher};
use std::path::Path;
use std::sync::Arc;

/// The files a compilation may read, by [`FileId`] (the path as the plan names it,
/// normalised), each with its text and line index, and the files that could not be read,
/// with why (reported at the `load` that names them).
#[derive(Clone, Debug, Default)]
pub struct FileSet {
    files: BTreeMap<FileId, Result<Arc<SourceFile>, ReadError>>,
}

impl FileSet {
    pub fn new() -> FileSet {
        FileSet::default()
    }
    pub fn insert(&mut self, path: &str, text: &str) -> FileId {
        self.insert_read(path, Ok(Arc::from(text)))
    }
    /// Records the outcome of reading `path` (see [`crate::loader`]); its id.
    pub fn insert_read(&mut self, path: &str, read: Result<Arc<str>, ReadError>) -> FileId {
        let id = FileId::normalized(path);
        self.files.insert(id.clone(), read.map(|t| Arc::new(SourceFile::new(id.clone(), t))));
        id
    }
    /// The id `path` has in this set, if it was tried.
    pub fn id(&self, path: &str) -> Option<FileId> {
        self.files.get_key_value(normalize(Path::new(path)).as_str()).map(|(k, _)| k.clone())
    }
    /// The text of `path`, if it was read.
    pub fn get(&self, path: &str) -> Option<&Arc<str>> {
        self.source_of(path).map(|s| &s.text)
    }
    /// The text and line index of the file `id`, if it was read.
    pub fn source(&self, id: &FileId) -> Option<&Arc<SourceFile>> {
        self.files.get(id).and_then(|r| r.as_ref().ok())
    }
    fn source_of(&self, path: &str) -> Option<&Arc<SourceFile>> {
        self.files.get(normalize(Path::new(path)).as_str()).and_then(|r| r.as_ref().ok())
    }
    /// The outcome of reading `path`, if it was tried.
    pub fn read_result(&self, path: &str) -> Option<Result<&Arc<SourceFile>, &ReadError>> {
        self.files.get(normalize(Path::new(path)).as_str()).map(|r| r.as_ref())
    }
}

/// The path `load` resolves `target` to, relative to the loading file's directory.
pub fn resolve_load(from: &str, target: &str) -> String {
    let dir = Path::new(from).parent().unwrap_or(Path::new(""));
    normalize(&dir.join(target))
}

/// How deep `load`s may nest (a file loading a file loading …): deeper is an error at the
/// `load`, so that expansion (which recurses per file) stays bounded.
pub const MAX_LOAD_DEPTH: usize = 100;

/// The directory `load` is confined to: `opts.root`, or else the plan's directory.
pub fn root_of(plan: &str, opts: &Options) -> String {
    match &opts.root {
        Some(r) => normalize(Path::new(r)),
        None => normalize(Path::new(&normalize(Path::new(plan))).parent().unwrap_or(Path::new(""))),
    }
}

#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Files outside this directory cannot be loaded (default: the plan's directory).
    pub root: Option<String>,
    /// `--set NAME=VALUE`: the initial value of `*NAME*`.
    pub set: Vec<(String, String)>,
}

/// The result of a compilation.
#[derive(Clone, Debug, Default)]
pub struct Output {
    /// `None` if there were errors.
    pub program: Option<Program>,
    pub diagnostics: Vec<Diagnostic>,
    /// Files a `load` asked for that the [`FileSet`] does not have.
    pub missing: Vec<String>,
    /// Top-level forms compiled this time (the rest came from the cache).
    pub compiled_forms: usize,
    pub reused_forms: usize,
    /// The globals the program defines (`defvar`, `defparameter`, `defconstant`, proclaimed
    /// specials), as [`set_target`] names them, sorted: what `--set` can set. `None` if the
    /// plan could not be read. The language server drops an editor's `seecer.set` name that
    /// is not here (one setting for every plan), where the CLI's `--set` is an error.
    pub settable: Option<Vec<String>>,
}

/// The global `--set NAME=…` sets: `*NAME*` in upper case (earmuffs optional).
pub fn set_target(name: &str) -> String {
    format!("*{}*", name.trim_matches('*').to_uppercase())
}

impl Output {
    pub fn errors(&self) -> impl Iterator<Item = &Diagnostic> {
        self.diagnostics.iter().filter(|d| d.severity == Severity::Error)
    }
}

/// A compiler with a cache of compiled forms; keep one per editor session or CLI run.
#[derive(Default)]
pub struct Compiler {
    parses: FxHashMap<FileId, (u64, Arc<syntax::Parse>)>,
    cache: FxHashMap<u64, Arc<Frag>>,
    /// Per top-level form's text, what the whole-program passes need of it ([`Facts`]).
    facts: FxHashMap<u64, Arc<Facts>>,
    /// Per (form text, the program's specials), `local_special_errors` (relative ranges).
    special_errors: FxHashMap<(u64, u64), Arc<FormErrors>>,
}

/// Errors found in one form: byte ranges relative to its start, messages.
type FormErrors = Vec<(TextRange, String)>;

/// What the whole-program passes need of one top-level form that depends on its text alone,
/// cached by that text, so that an edit of one form of a large file walks that form only
/// instead of every form (editor7 F7: ~0.13 ms a form per keystroke).
struct Facts {
    /// The names of the symbols it contains, sorted, once each (`mentions`, `form_key`).
    syms: Vec<String>,
    /// Type declaration and package-lock errors, at byte ranges relative to the form's start.
    errors: Vec<(TextRange, String)>,
}

impl Facts {
    fn of(f: &Form) -> Facts {
        let mut syms: Vec<String> = Vec::new();
        if let rowan::NodeOrToken::Node(n) = f.syntax() {
            for t in n.descendants_with_tokens().filter_map(|e| e.into_token()) {
                if t.kind() == SyntaxKind::ATOM {
                    if let Some(syntax::Atom::Symbol(s)) = syntax::classify(t.text()) {
                        syms.push(s.name);
                    }
                }
            }
        }
        syms.sort();
        syms.dedup();
        let base = f.range().start();
        let errors = declarations::type_declaration_errors(f)
            .into_iter()
            .chain(cl_vars::errors(f))
            .map(|(r, m)| (relative(r, base), m))
            .collect();
        Facts { syms, errors }
    }

    /// Whether the form contains the symbol `name` (in any package): [`mentions`].
    fn mentions(&self, name: &str) -> bool {
        self.syms.binary_search_by(|s| s.as_str().cmp(name)).is_ok()
    }
}

/// `r` (inside a form starting at `base`) relative to `base`.
fn relative(r: TextRange, base: syntax::TextSize) -> TextRange {
    TextRange::new(r.start().checked_sub(base).unwrap_or_default(), r.end().checked_sub(base).unwrap_or_default())
}

/// A top-level form to compile, with its file.
struct Item {
    file: u32,
    form: Form,
    /// The reader reported an error inside it: it is not compiled, so that each reader
    /// problem is reported once (by the reader), not again by the compiler.
    broken: bool,
}

impl Compiler {
    pub fn new() -> Compiler {
        Compiler::default()
    }

    fn parse(&mut self, file: &SourceFile) -> Arc<syntax::Parse> {
        self.parse_text(&file.id, &file.text)
    }

    /// `text` (the file `id`) read, from the cache if it was read before: the loader scans a
    /// file for its `load`s with the parse the compiler then uses.
    pub fn parse_text(&mut self, id: &FileId, text: &str) -> Arc<syntax::Parse> {
        let h = hash_of(text);
        if let Some((hh, p)) = self.parses.get(id) {
            if *hh == h {
                return p.clone();
            }
        }
        let p = Arc::new(syntax::parse_file(id, text));
        self.parses.insert(id.clone(), (h, p.clone()));
        p
    }

    /// The hash of `f`'s text and its [`Facts`], from the cache when the text was seen.
    fn facts_of(&mut self, f: &Form) -> (u64, Arc<Facts>) {
        let text = hash_of(&f.text());
        let fx = self.facts.entry(text).or_insert_with(|| Arc::new(Facts::of(f))).clone();
        (text, fx)
    }

    /// Hands the compiler a parse of `text` (the file `path`) made elsewhere, e.g. by the
    /// language server for the buffer it holds, so that compiling does not read it again.
    /// `parse` must be `syntax::parse_file` of `text` under the id `path` normalises to.
    pub fn prime_parse(&mut self, path: &str, text: &str, parse: Arc<syntax::Parse>) {
        let id = FileId::normalized(path);
        if self.parses.get(&id).is_some_and(|(_, p)| Arc::ptr_eq(p, &parse)) {
            return;
        }
        self.parses.insert(id, (hash_of(text), parse));
    }

    /// Compiles the plan `plan` (a path in `files`) and everything it loads.
    pub fn compile(&mut self, files: &FileSet, plan: &str, opts: &Options) -> Output {
        let root = root_of(plan, opts);
        let plan = normalize(Path::new(plan));
        let mut st = Assembly {
            files: Vec::new(),
            ids: FxHashMap::default(),
            diags: Vec::new(),
            missing: Vec::new(),
            items: Vec::new(),
        };
        let source = match files.read_result(&plan) {
            Some(Ok(t)) => t.clone(),
            other => {
                let why = match other {
                    Some(Err(e)) => format!(": {e}"),
                    _ => String::new(),
                };
                let msg = format!("cannot read `{plan}`{why}");
                st.diags.push(Diagnostic::whole_file(FileId::new(&plan), Severity::Error, msg));
                if other.is_none() {
                    st.missing.push(plan);
                }
                return st.output(None, 0, 0);
            }
        };
        let mut stack = Vec::new();
        self.expand(files, source, &root, &mut stack, &mut st);

        // What the program defines.
        let mut g = Globals::default();
        // Common Lisp's integer constants: binding or assigning one is an error (`cl_vars`).
        g.constants.extend(cl_vars::INT_CONSTANTS.iter().map(|(n, _)| n.to_string()));
        let mut diags = Vec::new();
        let mut defconstants: FxHashMap<String, Option<Form>> = FxHashMap::default();
        let facts: Vec<(u64, Arc<Facts>)> = st.items.iter().map(|it| self.facts_of(&it.form)).collect();
        for (it, (_, fx)) in st.items.iter().zip(&facts) {
            let f = &it.form;
            // A `return-from`/`return` from a local function to a block around it is a throw to
            // that block (see `lower/control.rs`).
            g.throws |= fx.mentions("THROW")
                || ((fx.mentions("FLET") || fx.mentions("LABELS"))
                    && (fx.mentions("RETURN-FROM") || fx.mentions("RETURN")));
            // A failure handler makes `fail` (and `error`) throw to it (`lower/failures.rs`).
            g.handles |= conditions::HANDLER_FORMS.iter().any(|h| fx.mentions(h));
            // CRAM runs `top-level`'s and a CRAM function's body in threads too.
            g.par |= ["PAR", "PURSUE", "TRY-ALL", "TOP-LEVEL", "DEF-CRAM-FUNCTION", "DEF-TOP-LEVEL-CRAM-FUNCTION"]
                .iter()
                .any(|h| fx.mentions(h));
            if !f.is_list() {
                continue;
            }
            for name in declarations::proclaimed_specials(f) {
                // Special everywhere, unbound until assigned, as after `(defvar x)`.
                g.defvars.insert(name.clone());
                g.specials.insert(name);
            }
            if head_class(f) == Some(forms::Class::DefineCondition) {
                if let Ok(d) = conditions::parse(f) {
                    g.conditions.insert(d.name.clone(), d);
                }
                continue;
            }
            if let Some(d) = DefGlobal::cast(f.clone()) {
                if let Some(s) = d.name_symbol() {
                    if d.kind() != GlobalKind::Defconstant && defconstants.contains_key(&s.name) {
                        // SBCL: "Cannot proclaim a CONSTANT variable SPECIAL".
                        let msg = format!(
                            "cannot define `{}` by `{}`: it is a constant (`defconstant`)",
                            s.name.to_lowercase(),
                            d.kind().keyword()
                        );
                        diags.push((it.file, f.range(), msg));
                    }
                    match d.kind() {
                        GlobalKind::Defvar => g.defvars.insert(s.name.clone()),
                        GlobalKind::Defconstant => {
                            let value = f.items().get(2).cloned();
                            if let Some(old) = defconstants.insert(s.name.clone(), value.clone()) {
                                if !cl_vars::same_eql_literal(old.as_ref(), value.as_ref()) {
                                    // SBCL: `defconstant-uneql` (a value not `eql` to the old one).
                                    let msg = format!("`{}` is defined again by `defconstant` with a value that may not be `eql` to its first one", s.name.to_lowercase());
                                    diags.push((it.file, f.range(), msg));
                                }
                            }
                            g.constants.insert(s.name.clone())
                        }
                        GlobalKind::Defparameter => false,
                    };
                    g.specials.insert(s.name);
                }
            } else if let Some(d) =
                Defun::cast(f.clone()).filter(|_| head_class(f) == Some(forms::Class::DefineFunction))
            {
                if let (Some(s), Some(params)) = (d.name_symbol(), d.lambda_list()) {
                    if let Ok(ll) = lambda_list(&params) {
                        let sig = ll.signature(names::function(&s.name));
                        if g.functions.get(&s.name).is_some_and(|old| *old != sig) {
                            // Callers are compiled against one argument layout.
                            let msg = format!(
                                "`{}` is defined again with a different lambda list: redefining a function with other parameters is not in the verifiable subset yet",
                                s.name.to_lowercase()
                            );
                            diags.push((it.file, f.range(), msg));
                        }
                        g.functions.insert(s.name.clone(), sig);
                    }
                }
            }
        }
        g.throws |= g.handles;
        // The specials as a set, independent of their order (the key of `special_errors`).
        let specials_key = g.specials.iter().fold(0u64, |h, s| h.wrapping_add(hash_of(s)));
        let mut live_specials = FxHashSet::default();
        for (it, (text, fx)) in st.items.iter().zip(&facts) {
            let base = it.form.range().start();
            let key = (*text, specials_key);
            live_specials.insert(key);
            let local = match self.special_errors.get(&key) {
                Some(e) => e.clone(),
                None => {
                    let e: Vec<(TextRange, String)> = declarations::local_special_errors(&it.form, &g.specials)
                        .into_iter()
                        .map(|(r, m)| (relative(r, base), m))
                        .collect();
                    let e = Arc::new(e);
                    self.special_errors.insert(key, e.clone());
                    e
                }
            };
            for (range, msg) in local.iter().chain(&fx.errors) {
                diags.push((it.file, *range + base, msg.clone()));
            }
        }
        self.special_errors.retain(|k, _| live_specials.contains(k));
        let live_facts: FxHashSet<u64> = facts.iter().map(|(t, _)| *t).collect();
        self.facts.retain(|k, _| live_facts.contains(k));
        for (file, range, msg) in diags {
            st.diag(file, range, Severity::Error, msg);
        }
        let mut settable: Vec<String> = g.specials.iter().cloned().collect();
        settable.sort();
        for (name, value) in &opts.set {
            let lisp = set_target(name);
            if !g.specials.contains(&lisp) {
                // About the plan as a whole (file 0): at its start.
                st.diag(
                    0,
                    TextRange::default(),
                    Severity::Error,
                    format!("--set {name}: the plan defines no `{}`", lisp.to_lowercase()),
                );
            }
            g.overrides.insert(lisp, value.clone());
        }

        // Compile (or reuse) each form.
        let mut frags = Vec::new();
        let (mut compiled, mut reused) = (0, 0);
        let items = std::mem::take(&mut st.items);
        let keys: Vec<u64> = items
            .iter()
            .zip(&facts)
            .map(|(it, (text, fx))| form_key(&st.files[it.file as usize].id, *text, &fx.syms, &g))
            .collect();
        for (it, &key) in items.iter().zip(&keys) {
            if it.broken {
                continue;
            }
            let frag = match self.cache.get(&key) {
                Some(f) => {
                    reused += 1;
                    f.clone()
                }
                None => {
                    compiled += 1;
                    let base = u32::from(it.form.range().start());
                    let mut lw = Lower::new(&g, base, &format!("top_{:08x}", key as u32));
                    let ok = lw.top_form(&it.form).is_ok();
                    let f = Arc::new(lw.finish(!ok));
                    self.cache.insert(key, f.clone());
                    f
                }
            };
            frags.push((it.file, u32::from(it.form.range().start()), frag));
        }
        // Keep the cache to what the current program uses.
        let live: rustc_hash::FxHashSet<u64> = keys.into_iter().collect();
        self.cache.retain(|k, _| live.contains(k));

        let mut failed = false;
        for (file, base, frag) in &frags {
            failed |= frag.failed;
            for d in &frag.diags {
                st.diag(*file, d.span.absolute(*base), d.severity, d.message.clone());
            }
        }
        if st.diags.iter().any(Diagnostic::is_error) {
            failed = true;
        }
        let program = if failed {
            None
        } else {
            let (prog, early) = st.assemble(&frags);
            for (loc, name) in early {
                let msg = format!(
                    "`{name}` is called here before its `defun` runs: an `unknown-function` violation if this call is reached"
                );
                st.diag(loc.file, range(loc.start, loc.end), Severity::Warning, msg);
            }
            Some(prog)
        };
        let mut out = st.output(program, compiled, reused);
        out.settable = Some(settable);
        out
    }

    /// Appends the top-level forms of `path` to `st.items`, expanding `(load …)` in place.
    fn expand(
        &mut self,
        files: &FileSet,
        file: Arc<SourceFile>,
        root: &str,
        stack: &mut Vec<String>,
        st: &mut Assembly,
    ) {
        let parse = self.parse(&file);
        let path = file.id.as_str();
        let id = st.file_id(&file);
        st.diags.extend(parse.errors.iter().cloned());
        stack.push(path.to_string());
        let mut error_starts: Vec<u32> = parse.errors.iter().map(|e| e.range.start().into()).collect();
        error_starts.sort_unstable();
        for f in parse.forms() {
            let (start, end) = (u32::from(f.range().start()), u32::from(f.range().end()));
            let at = f.range();
            let first_after = error_starts.partition_point(|&s| s < start);
            if error_starts.get(first_after).is_some_and(|&s| s < end) {
                st.items.push(Item { file: id, form: f, broken: true });
                continue;
            }
            if head_class(&f) == Some(forms::Class::Load) {
                let load = Load::cast(f.clone());
                let target = match load.as_ref().and_then(|l| l.path().filter(|_| f.items().len() == 2)) {
                    Some(s) => s,
                    _ => {
                        st.diag(id, at, Severity::Error, "`load` takes one literal file name".into());
                        continue;
                    }
                };
                let resolved = resolve_load(path, &target);
                if !within(&resolved, root) {
                    st.diag(id, at, Severity::Error, format!("`{target}` is outside the project root `{root}`"));
                    continue;
                }
                if stack.len() >= MAX_LOAD_DEPTH {
                    st.diag(id, at, Severity::Error, format!("`load`s nested deeper than {MAX_LOAD_DEPTH} files"));
                    continue;
                }
                if stack.contains(&resolved) {
                    st.diag(id, at, Severity::Error, format!("load cycle: `{resolved}` is already being loaded"));
                    continue;
                }
                let outside = format!("`{target}` is outside the project root `{root}`");
                match files.read_result(&resolved) {
                    Some(Ok(t)) => self.expand(files, t.clone(), root, stack, st),
                    Some(Err(ReadError::OutsideRoot)) => st.diag(id, at, Severity::Error, outside),
                    Some(Err(ReadError::NotFound)) | None => {
                        st.diag(id, at, Severity::Error, format!("cannot load `{target}`: no such file `{resolved}`"));
                        if files.read_result(&resolved).is_none() {
                            st.missing.push(resolved);
                        }
                    }
                    Some(Err(e)) => {
                        st.diag(id, at, Severity::Error, format!("cannot load `{target}` (`{resolved}`): {e}"))
                    }
                }
                continue;
            }
            st.items.push(Item { file: id, form: f, broken: false });
        }
        stack.pop();
    }
}

/// The [`forms`] class of a list form's head.
fn head_class(f: &Form) -> Option<forms::Class> {
    head_name(f).and_then(|h| forms::class(&h))
}

/// Whether the normalised `path` is `root` or under it (`..` only leads a normalised path).
fn within(path: &str, root: &str) -> bool {
    let up = |p: &Path| p.components().next() == Some(std::path::Component::ParentDir);
    if root == "." {
        return !up(Path::new(path)) && !path.starts_with('/');
    }
    Path::new(path).strip_prefix(root).is_ok_and(|rest| !up(rest))
}

fn hash_of<T: Hash + ?Sized>(t: &T) -> u64 {
    let mut h = FxHasher::default();
    t.hash(&mut h);
    h.finish()
}

/// The cache key of a form: its file and text (`text`, its hash), plus what its compilation
/// depends on (through `syms`, the symbols it contains: [`Facts`]).
fn form_key(file: &str, text: u64, syms: &[String], g: &Globals) -> u64 {
    let mut h = FxHasher::default();
    file.hash(&mut h);
    text.hash(&mut h);
    g.throws.hash(&mut h);
    g.handles.hash(&mut h);
    g.par.hash(&mut h);
    for s in syms {
        g.conditions.get(s).hash(&mut h);
        conditions::ancestors(&g.conditions, s).hash(&mut h);
        conditions::reader(&g.conditions, s).hash(&mut h);
        s.hash(&mut h);
        g.specials.contains(s).hash(&mut h);
        g.defvars.contains(s).hash(&mut h);
        g.constants.contains(s).hash(&mut h);
        g.functions.get(s).hash(&mut h);
        g.overrides.get(s).hash(&mut h);
    }
    h.finish()
}

/// Whether `f` contains the symbol `name` (in any package).
pub(crate) fn mentions(f: &Form, name: &str) -> bool {
    let rowan::NodeOrToken::Node(n) = f.syntax() else { return false };
    n.descendants_with_tokens().filter_map(|e| e.into_token()).any(|t| {
        t.kind() == SyntaxKind::ATOM
            && matches!(syntax::classify(t.text()), Some(syntax::Atom::Symbol(s)) if s.name == name)
    })
}

struct Assembly {
    /// The files read, in the order met; an instruction's `Loc::file` indexes this (and
    /// `Program::files`, which holds their ids).
    files: Vec<Arc<SourceFile>>,
    ids: FxHashMap<FileId, u32>,
    diags: Vec<Diagnostic>,
    missing: Vec<String>,
    items: Vec<Item>,
}

impl Assembly {
    fn file_id(&mut self, file: &Arc<SourceFile>) -> u32 {
        if let Some(&i) = self.ids.get(&file.id) {
            return i;
        }
        let i = self.files.len() as u32;
        self.ids.insert(file.id.clone(), i);
        self.files.push(file.clone());
        i
    }

    /// A diagnostic at byte range `range` of the file `file` (an index into `files`).
    fn diag(&mut self, file: u32, range: TextRange, sev: Severity, msg: String) {
        let d = self.files[file as usize].diagnostic(range, sev, msg);
        self.diags.push(d);
    }

    fn output(mut self, program: Option<Program>, compiled: usize, reused: usize) -> Output {
        // Two checks may find the same fault (a symbol that does not read is an error in the
        // form walk and where the symbol is compiled): say it once.
        let mut seen = FxHashSet::default();
        self.diags.retain(|d| seen.insert((d.file.clone(), d.range, d.message.clone())));
        Output {
            program,
            diagnostics: self.diags,
            missing: self.missing,
            compiled_forms: compiled,
            reused_forms: reused,
            settable: None,
        }
    }

    /// Concatenates fragments into a program.
    /// Also returns the top-level calls that run before any definition of their function.
    fn assemble(&self, frags: &[(u32, u32, Arc<Frag>)]) -> (Program, Vec<(Loc, String)>) {
        let mut prog = Program { files: self.files.iter().map(|f| f.id.clone()).collect(), ..Program::default() };
        let mut names = dispatch::Interner::default();
        let mut origins = dispatch::Origins::default();
        let mut prologues: Vec<usize> = Vec::new();
        // Undeclared globals exist from the start (unassigned), so that a function's `setq`
        // reaches them (see `lower/undeclared.rs`).
        let mut seen = rustc_hash::FxHashSet::default();
        for (_, _, frag) in frags {
            for (g, flag) in &frag.undeclared {
                let g = names.intern(&mut prog, &frag.names[g.0 as usize]);
                let flag = names.intern(&mut prog, &frag.names[flag.0 as usize]);
                if seen.insert(g) {
                    for n in [g, flag] {
                        let kind =
                            InstrKind::Assign { dst: n, expr: Expr::Operand(Operand::Bool(false)), is_let: false };
                        prog.top.push(Instr { kind, loc: Loc::start_of(0) });
                    }
                }
            }
        }
        // Cell stores (`lower/cells.rs`: the empty list, before any binding allocates) and the
        // flag that a plan runs (`lower/par.rs`).
        for (_, _, frag) in frags {
            for c in &frag.nil_globals {
                let c = names.intern(&mut prog, &frag.names[c.0 as usize]);
                if seen.insert(c) {
                    let kind = InstrKind::Assign { dst: c, expr: Expr::Operand(Operand::Bool(false)), is_let: false };
                    prog.top.push(Instr { kind, loc: Loc::start_of(0) });
                }
            }
        }
        for (k, (file, base, frag)) in frags.iter().enumerate() {
            let map: Vec<Name> = frag.names.iter().map(|s| names.intern(&mut prog, s)).collect();
            for (n, lisp) in &frag.sources {
                prog.source_names.entry(map[n.0 as usize]).or_insert_with(|| lisp.clone());
            }
            // Top-level labels share one scope: give each fragment's its own prefix.
            let label_map: Vec<Name> =
                frag.names.iter().map(|s| names.intern(&mut prog, &format!("f{k}_{s}"))).collect();
            // Positions relative to the form become absolute.
            let at = |s: FormSpan| {
                let r = s.absolute(*base);
                let (line, col) = self.files[*file as usize].line_col(usize::from(r.start()));
                Loc { file: *file, line, col, start: r.start().into(), end: r.end().into() }
            };
            // Function names already taken by an earlier fragment: each definition is its own
            // IPVL function (see `dispatch.rs`), and lifted local functions keep unique names.
            let mut rename: FxHashMap<Name, Name> = FxHashMap::default();
            for func in &frag.functions {
                let n = map[func.name.0 as usize];
                if origins.defs.contains_key(&n) || origins.locals.contains_key(&n) {
                    let fresh = {
                        let base = prog.names[n.0 as usize].clone();
                        names.unused(&mut prog, &base)
                    };
                    rename.insert(n, fresh);
                }
            }
            let defun_name = frag.defun.map(|i| map[frag.functions[i].name.0 as usize]);
            let local_rename = |i: &mut Instr| {
                if let InstrKind::Call(c) | InstrKind::Assign { expr: Expr::Call(c), .. } = &mut i.kind {
                    if Some(c.func) != defun_name {
                        if let Some(r) = rename.get(&c.func) {
                            c.func = *r;
                        }
                    }
                }
            };
            origins.top_start.push(prog.top.len());
            let offset = prog.top.len();
            for ins in &frag.top {
                let mut i = Instr { kind: ins.kind.clone(), loc: at(ins.loc) };
                remap(&mut i, &map, Some(&label_map), offset);
                local_rename(&mut i);
                prog.top.push(i);
            }
            for (fi, func) in frag.functions.iter().enumerate() {
                let prologue = frag.prologues.get(fi).copied().unwrap_or(0);
                let mut body = Vec::with_capacity(func.body.len());
                for ins in &func.body {
                    let mut i = Instr { kind: ins.kind.clone(), loc: at(ins.loc) };
                    remap(&mut i, &map, None, 0);
                    local_rename(&mut i);
                    body.push(i);
                }
                let loc = at(func.loc);
                let name = map[func.name.0 as usize];
                let f = Function {
                    name: rename.get(&name).copied().unwrap_or(name),
                    display: func.display.clone(),
                    params: func.params.iter().map(|p| map[p.0 as usize]).collect(),
                    body,
                    loc,
                };
                let id = prog.functions.len();
                if frag.defun == Some(fi) {
                    origins.defs.entry(name).or_default().push((k, id));
                } else {
                    origins.locals.insert(f.name, id);
                }
                if let Some(s) = prog.source_names.get(&name).cloned() {
                    prog.source_names.insert(f.name, s);
                }
                origins.function_frag.push((k, frag.defun.is_some()));
                prog.functions.push(f);
                prologues.push(prologue);
            }
        }
        // A function's prologue declares its locals so that none of them falls back to a
        // top-level binding; only names the top level binds need it.
        let mut top_bound = rustc_hash::FxHashSet::default();
        for ins in &prog.top {
            match &ins.kind {
                InstrKind::Assign { dst, .. } | InstrKind::Sym(dst, _, _) => {
                    top_bound.insert(*dst);
                }
                _ => {}
            }
        }
        for (f, &p) in prog.functions.iter_mut().zip(&prologues) {
            let p = p.min(f.body.len());
            let keep: Vec<bool> = f.body[..p]
                .iter()
                .map(|i| matches!(&i.kind, InstrKind::Assign { dst, .. } if top_bound.contains(dst)))
                .collect();
            let removed = keep.iter().filter(|k| !**k).count();
            if removed == 0 {
                continue;
            }
            let mut body = Vec::with_capacity(f.body.len() - removed);
            for (i, ins) in f.body.drain(..).enumerate() {
                if i < p && !keep[i] {
                    continue;
                }
                body.push(ins);
            }
            // Jump targets all lie after the prologue.
            for ins in &mut body {
                match &mut ins.kind {
                    InstrKind::If { target, .. } | InstrKind::Goto { target, .. } => *target -= removed,
                    _ => {}
                }
            }
            f.body = body;
        }
        let early = dispatch::resolve(&mut prog, &origins, &mut names);
        (prog, early)
    }
}

/// Renames a fragment instruction's names into the program's; labels of top-level code get
/// `labels` and jump targets move by `offset`.
fn remap(i: &mut Instr, map: &[Name], labels: Option<&[Name]>, offset: usize) {
    let m = |n: &mut Name| *n = map[n.0 as usize];
    let lab = |n: &mut Name| *n = labels.map_or(map[n.0 as usize], |l| l[n.0 as usize]);
    let op = |o: &mut Operand| {
        if let Operand::Var(n) = o {
            *n = map[n.0 as usize];
        }
    };
    let call = |c: &mut Call| {
        c.func = map[c.func.0 as usize];
        for a in &mut c.args {
            if let Operand::Var(n) = a {
                *n = map[n.0 as usize];
            }
        }
    };
    match &mut i.kind {
        InstrKind::Label(l) => lab(l),
        InstrKind::Assign { dst, expr, .. } => {
            m(dst);
            match expr {
                Expr::Operand(o) | Expr::Unary(_, o) => op(o),
                Expr::Binary(_, a, b) => {
                    op(a);
                    op(b);
                }
                Expr::Call(c) => call(c),
            }
        }
        InstrKind::Unlet(n) => m(n),
        InstrKind::Sym(n, _, d) => {
            m(n);
            if let Some(o) = d {
                op(o);
            }
        }
        InstrKind::If { cond, label, target } => {
            op(cond);
            lab(label);
            *target += offset;
        }
        InstrKind::Goto { label, target } => {
            lab(label);
            *target += offset;
        }
        InstrKind::Assume(o) | InstrKind::Assert(o, _) | InstrKind::Return(o) => op(o),
        InstrKind::Call(c) => call(c),
    }
}

#[cfg(test)]
mod tests;
