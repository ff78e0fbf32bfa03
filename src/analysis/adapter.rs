//! The one place `analysis` touches the compiler and the engine, so that their interfaces
//! (the loader's `FileSource`, the engine's observer, `RunResult::reason` as an enum) can
//! change under it with a small edit here.

use super::config::Settings;
use crate::cancel::CancelToken;
use crate::compile::{self, Compiler};
use crate::engine::{self, Progress, RunResult, Strategy};
use crate::ipvl::{Loc, Program};
use crate::loader;
use parking_lot::Mutex;
use rustc_hash::{FxHashMap, FxHasher};
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// Reads a file the open buffers do not have: the loader's source (the LSP layer uses
/// [`crate::loader::DiskSource`], with its confinement and caps; tests a map), shareable
/// with the verification threads.
pub trait FileSource: loader::FileSource + Send + Sync {}
impl<T: loader::FileSource + Send + Sync> FileSource for T {}

/// A `&dyn FileSource` as the base of a [`loader::OverlaySource`].
struct Base<'a>(&'a dyn FileSource);

impl loader::FileSource for Base<'_> {
    fn read(&self, path: &str, root: Option<&str>) -> Result<Arc<str>, loader::ReadError> {
        self.0.read(path, root)
    }
}

/// Records every text read (the context's files, for diagnostics and positions).
struct Recording<'a> {
    inner: loader::OverlaySource<Base<'a>>,
    read: Mutex<Vec<(String, Arc<str>)>>,
}

impl loader::FileSource for Recording<'_> {
    fn read(&self, path: &str, root: Option<&str>) -> Result<Arc<str>, loader::ReadError> {
        let t = self.inner.read(path, root)?;
        self.read.lock().push((compile::normalize(std::path::Path::new(path)), t.clone()));
        Ok(t)
    }
}

/// A compiled context: the program (if it compiled), diagnostics, and every file's text.
pub struct Compiled {
    pub program: Option<Arc<Program>>,
    pub diagnostics: Vec<crate::diag::Diagnostic>,
    /// Every file the compilation read, with the text it read.
    pub texts: Vec<(String, Arc<str>)>,
    pub compiled_forms: usize,
    pub reused_forms: usize,
    /// What `--set` can set in this program (`compile::Output::settable`).
    pub settable: Option<Vec<String>>,
}

/// Compiles `plan` with the loader (the CLI's `load` resolution, root confinement, file
/// caps), over the open `buffers` (path, text, its parse) on top of `source`. `settable` is
/// what the last compile of this context could `--set` (a guess, so that a `seecer.set` name
/// the plan does not define costs no second compile per keystroke).
#[allow(clippy::too_many_arguments)]
pub fn compile_context<'b>(
    compiler: &mut Compiler,
    plan: &str,
    buffers: impl Iterator<Item = (&'b str, &'b str, &'b Arc<crate::syntax::Parse>)>,
    source: &dyn FileSource,
    root: Option<String>,
    settings: &Settings,
    settable: Option<&[String]>,
) -> Compiled {
    // The editor's `seecer.set` is one setting for every plan (editor7 F5): a name this plan
    // does not define (which the CLI's `--set` rejects) is dropped for this plan with an
    // Information diagnostic. The compiler says which names the plan defines; a guess from the
    // last compile that proves wrong compiles once more (the names do not depend on `set`).
    let pick = |names: Option<&[String]>| -> Vec<(String, String)> {
        let defined = |n: &str| names.is_none_or(|s| s.binary_search(&compile::set_target(n)).is_ok());
        settings.set.iter().filter(|(n, _)| defined(n)).cloned().collect()
    };
    let mut opts = compile::Options { root, set: pick(settable) };
    let mut inner = loader::OverlaySource::new(Base(source));
    for (p, t, parse) in buffers {
        inner.open(p, t);
        if t.len() <= super::MAX_COMPILED_BYTES {
            compiler.prime_parse(p, t, parse.clone());
        }
    }
    let src = Recording { inner, read: Mutex::new(Vec::new()) };
    let mut out = loader::compile(compiler, &src, plan, &opts);
    if let Some(names) = out.settable.clone() {
        let right = pick(Some(&names));
        if right != opts.set {
            opts.set = right;
            out = loader::compile(compiler, &src, plan, &opts);
        }
        for (n, _) in settings.set.iter().filter(|(n, _)| !opts.set.iter().any(|(m, _)| m == n)) {
            let lisp = compile::set_target(n).to_lowercase();
            out.diagnostics.push(crate::diag::Diagnostic::whole_file(
                crate::diag::FileId::new(plan),
                crate::diag::Severity::Information,
                format!("seecer.set {n} ignored: this plan defines no `{lisp}`"),
            ));
        }
    }
    let mut texts = src.read.into_inner();
    let mut seen = std::collections::HashSet::new();
    texts.retain(|(p, _)| seen.insert(p.clone()));
    Compiled {
        program: out.program.map(Arc::new),
        diagnostics: out.diagnostics,
        texts,
        compiled_forms: out.compiled_forms,
        reused_forms: out.reused_forms,
        settable: out.settable,
    }
}

/// A hash of the program without positions: equal for programs that only differ in
/// comments, whitespace or where forms sit.
pub fn fingerprint(prog: &Program, settings: &Settings) -> u64 {
    let mut h = FxHasher::default();
    crate::ipvl::print(prog, false).hash(&mut h);
    prog.files.hash(&mut h);
    settings.max_paths.hash(&mut h);
    settings.timeout.to_bits().hash(&mut h);
    settings.max_steps.hash(&mut h);
    h.finish()
}

/// Runs the engine on the calling thread (Z3 lives here), recording with a
/// [`engine::RecordingObserver`] which paths reach each source span, for the hover.
pub fn verify(
    prog: &Program,
    settings: &Settings,
    cancel: &CancelToken,
    progress: Box<dyn FnMut(u64) + Send>,
) -> (RunResult, Option<super::coverage::Coverage>) {
    let mut obs = engine::RecordingObserver::new();
    let mut solver = crate::solver::default_solver(cancel);
    let r = engine::run_observed(prog, options(settings, progress), cancel, &mut solver, Some(&mut obs));
    (r, Some(super::coverage::finish(obs)))
}

/// The engine options the server runs with.
fn options(settings: &Settings, progress: Box<dyn FnMut(u64) + Send>) -> engine::Options {
    let mut progress = progress;
    engine::Options::default()
        .max_paths(settings.max_paths)
        .max_steps(settings.max_steps)
        .timeout(Some(settings.timeout))
        .strategy(Strategy::Dfs)
        .progress(Some(Box::new(move |p: &Progress| progress(p.paths))))
        .trace(Some("perform".to_string()))
}

/// True if the run stopped because it was cancelled (not a bound or the timeout).
pub fn was_cancelled(r: &RunResult) -> bool {
    r.reason == Some(engine::Incomplete::Cancelled)
}

/// Maps the locations of `old` onto those of `new`, two programs with the same fingerprint
/// (instruction for instruction the same, at other positions).
pub fn loc_map(old: &Program, new: &Program) -> LocMap {
    let mut m: FxHashMap<(u32, u32, u32), Loc> = FxHashMap::default();
    let pairs = old.top.iter().zip(&new.top).map(|(a, b)| (a.loc, b.loc));
    let fpairs = old.functions.iter().zip(&new.functions).flat_map(|(f, g)| {
        std::iter::once((f.loc, g.loc)).chain(f.body.iter().zip(&g.body).map(|(a, b)| (a.loc, b.loc)))
    });
    for (a, b) in pairs.chain(fpairs) {
        m.entry((a.file, a.start, a.end)).or_insert(b);
    }
    LocMap(m)
}

/// Old locations → new ones, by (file index, byte range).
pub struct LocMap(FxHashMap<(u32, u32, u32), Loc>);

impl LocMap {
    /// The new location of `l` (itself if no instruction was there).
    pub fn loc(&self, l: Loc) -> Loc {
        self.0.get(&(l.file, l.start, l.end)).copied().unwrap_or(l)
    }
    /// The new byte range of the span `start..end` of file `file` (itself if unknown).
    pub fn span(&self, file: u32, start: u32, end: u32) -> (u32, u32) {
        self.0.get(&(file, start, end)).map_or((start, end), |l| (l.start, l.end))
    }
}
