//! The one place `analysis` touches the compiler and the engine, so that their interfaces
//! (the loader's `FileSource`, the engine's observer, `RunResult::reason` as an enum) can
//! change under it with a small edit here.

use super::config::Settings;
use super::coverage::CoverageObserver;
use crate::cancel::CancelToken;
use crate::compile::{self, Compiler, FileSet};
use crate::engine::{self, Progress, RunResult, Strategy};
use crate::ipvl::{Loc, Program};
use rustc_hash::{FxHashMap, FxHasher};
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// Reads a file the open buffers do not have (the LSP layer reads the disk; tests a map).
pub trait FileSource: Send + Sync {
    fn read(&self, path: &str) -> Option<String>;
}

/// A compiled context: the program (if it compiled), diagnostics, and every file's text.
pub struct Compiled {
    pub program: Option<Arc<Program>>,
    pub diagnostics: Vec<compile::Diag>,
    /// Every file the compilation read, with the text it read.
    pub texts: Vec<(String, Arc<str>)>,
    pub compiled_forms: usize,
    pub reused_forms: usize,
}

/// Compiles `plan`, reading files first from `overlay`, then from `source`, until nothing
/// `load`ed is missing (bounded by the number of distinct files asked for).
pub fn compile_context(
    compiler: &mut Compiler,
    plan: &str,
    overlay: &dyn Fn(&str) -> Option<Arc<str>>,
    source: &dyn FileSource,
    root: Option<String>,
    settings: &Settings,
) -> Compiled {
    let opts = compile::Options { root, set: settings.set.clone() };
    let mut files = FileSet::new();
    let mut texts: Vec<(String, Arc<str>)> = Vec::new();
    let read = |p: &str, files: &mut FileSet, texts: &mut Vec<(String, Arc<str>)>| -> bool {
        let t = overlay(p).or_else(|| source.read(p).map(Arc::from));
        match t {
            Some(t) => {
                files.insert(p, &t);
                texts.push((compile::normalize(std::path::Path::new(p)), t));
                true
            }
            None => false,
        }
    };
    read(plan, &mut files, &mut texts);
    let mut tried = std::collections::HashSet::new();
    loop {
        let out = compiler.compile(&files, plan, &opts);
        let mut more = false;
        for m in &out.missing {
            if tried.insert(m.clone()) && read(m, &mut files, &mut texts) {
                more = true;
            }
        }
        if more && tried.len() < 10_000 {
            continue;
        }
        return Compiled {
            program: out.program.map(Arc::new),
            diagnostics: out.diagnostics,
            texts,
            compiled_forms: out.compiled_forms,
            reused_forms: out.reused_forms,
        };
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

/// What the engine's observer saw of one source span: how many explored paths reached it, and
/// their path conditions on reaching it, printed in Lisp syntax (at most [`MAX_CONDITIONS`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SpanCoverage {
    pub file: u32,
    pub start: u32,
    pub end: u32,
    pub paths: u64,
    /// Each shown condition without the constraints common to all kept ones.
    pub conditions: Vec<String>,
    /// The constraints common to every kept condition, when more than one was kept.
    pub common: Option<String>,
    /// Paths under conditions not shown.
    pub more: usize,
}

pub const MAX_CONDITIONS: usize = 4;

/// Per source span, the paths reaching it (for hover).
#[derive(Clone, Debug, Default)]
pub struct Coverage {
    pub spans: Vec<SpanCoverage>,
}

impl Coverage {
    /// The innermost span of `file` containing byte `off`.
    pub fn at(&self, file: u32, off: u32) -> Option<&SpanCoverage> {
        self.spans
            .iter()
            .filter(|s| s.file == file && s.start <= off && off < s.end.max(s.start + 1))
            .min_by_key(|s| s.end - s.start)
    }
}

/// Runs the engine on the calling thread (Z3 lives here), recording with a
/// [`CoverageObserver`] which paths reach each source span, for the hover.
pub fn verify(
    prog: &Program,
    settings: &Settings,
    cancel: &CancelToken,
    progress: Box<dyn FnMut(u64) + Send>,
) -> (RunResult, Option<Coverage>) {
    let mut obs = CoverageObserver::new();
    let mut solver = crate::solver::default_solver(cancel);
    let r = engine::run_observed(prog, options(settings, progress), cancel, &mut solver, Some(&mut obs));
    (r, Some(obs.finish()))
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
pub fn loc_map(old: &Program, new: &Program) -> impl Fn(Loc) -> Loc {
    let mut m: FxHashMap<(u32, u32, u32), Loc> = FxHashMap::default();
    let pairs = old.top.iter().zip(&new.top).map(|(a, b)| (a.loc, b.loc));
    let fpairs = old.functions.iter().zip(&new.functions).flat_map(|(f, g)| {
        std::iter::once((f.loc, g.loc)).chain(f.body.iter().zip(&g.body).map(|(a, b)| (a.loc, b.loc)))
    });
    for (a, b) in pairs.chain(fpairs) {
        m.entry((a.file, a.start, a.end)).or_insert(b);
    }
    move |l| m.get(&(l.file, l.start, l.end)).copied().unwrap_or(l)
}
