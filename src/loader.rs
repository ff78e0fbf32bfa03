//! Where the compiler's files come from: the one loop that resolves `load` ("compile, read
//! the files `load` asks for, compile again"), over a [`FileSource`]. The CLI reads the disk
//! ([`DiskSource`]); a language server puts its open buffers over the disk ([`OverlaySource`]).
//!
//! The compiler itself is pure and confines `load` to the root lexically (`../x` is outside).
//! A source also confines what it reads once symbolic links are resolved, so that a link
//! inside the root pointing out of it is refused with the same error. Only regular files of at
//! most [`MAX_FILE_BYTES`] are read: a FIFO or a device is an error, never a hang.

use crate::compile::{self, Compiler, FileSet, Options, Output};
use std::collections::{BTreeMap, HashSet};
use std::fmt;
use std::io::Read;
use std::path::Path;
use std::sync::Arc;

/// The largest input file read (64 MiB).
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// The most files, and bytes in all, one compilation reads (the plan and what it loads).
pub const MAX_FILES: usize = 10_000;
pub const MAX_TOTAL_BYTES: u64 = 256 << 20;

/// Why a file could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ReadError {
    NotFound,
    /// The file lies outside the root once symbolic links are resolved.
    OutsideRoot,
    /// A directory, FIFO, device or socket (what it is).
    NotRegular(&'static str),
    /// Larger than [`MAX_FILE_BYTES`] (its size, or a lower bound of it).
    TooLarge(u64),
    NotUtf8,
    /// More than [`MAX_FILES`] files or [`MAX_TOTAL_BYTES`] loaded.
    TooMany,
    Io(String),
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::NotFound => write!(f, "no such file"),
            ReadError::OutsideRoot => write!(f, "outside the project root"),
            ReadError::NotRegular(what) => write!(f, "not a regular file ({what})"),
            ReadError::TooLarge(n) => {
                write!(f, "file too large ({n} bytes; the limit is {} MiB)", MAX_FILE_BYTES >> 20)
            }
            ReadError::NotUtf8 => write!(f, "not UTF-8 text"),
            ReadError::TooMany => {
                write!(f, "too much loaded (the limit is {MAX_FILES} files and {} MiB in all)", MAX_TOTAL_BYTES >> 20)
            }
            ReadError::Io(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ReadError {}

/// Reads files by path (as the compiler names them: normalised, relative to the working
/// directory or absolute).
pub trait FileSource {
    /// The text of `path`. With `root`, the file must lie inside that directory once every
    /// symbolic link is resolved ([`ReadError::OutsideRoot`] otherwise).
    fn read(&self, path: &str, root: Option<&str>) -> Result<Arc<str>, ReadError>;
}

/// The file system.
#[derive(Clone, Copy, Debug, Default)]
pub struct DiskSource;

#[cfg(target_os = "linux")]
const O_NONBLOCK: i32 = 0o4000;
#[cfg(all(unix, not(target_os = "linux")))]
const O_NONBLOCK: i32 = 0x0004; // macOS and the BSDs

impl FileSource for DiskSource {
    fn read(&self, path: &str, root: Option<&str>) -> Result<Arc<str>, ReadError> {
        let io = |e: std::io::Error| match e.kind() {
            std::io::ErrorKind::NotFound => ReadError::NotFound,
            _ => ReadError::Io(e.to_string()),
        };
        let real = std::fs::canonicalize(path).map_err(io)?;
        if let Some(root) = root {
            let root = std::fs::canonicalize(if root.is_empty() { "." } else { root })
                .map_err(|e| ReadError::Io(format!("cannot resolve the root `{root}`: {e}")))?;
            if !real.starts_with(&root) {
                return Err(ReadError::OutsideRoot);
            }
        }
        // The type is checked before opening: opening a FIFO for reading blocks.
        check_regular(&std::fs::metadata(&real).map_err(io)?)?;
        let mut opts = std::fs::OpenOptions::new();
        opts.read(true);
        // Should the file be swapped for a FIFO after the check, opening still does not block.
        #[cfg(unix)]
        std::os::unix::fs::OpenOptionsExt::custom_flags(&mut opts, O_NONBLOCK);
        let file = opts.open(&real).map_err(io)?;
        check_regular(&file.metadata().map_err(io)?)?;
        let mut buf = Vec::new();
        file.take(MAX_FILE_BYTES + 1).read_to_end(&mut buf).map_err(io)?;
        if buf.len() as u64 > MAX_FILE_BYTES {
            return Err(ReadError::TooLarge(buf.len() as u64));
        }
        String::from_utf8(buf).map(Arc::from).map_err(|_| ReadError::NotUtf8)
    }
}

/// Only a regular file of at most [`MAX_FILE_BYTES`] passes.
fn check_regular(m: &std::fs::Metadata) -> Result<(), ReadError> {
    let t = m.file_type();
    if t.is_dir() {
        return Err(ReadError::NotRegular("a directory"));
    }
    if !t.is_file() {
        return Err(ReadError::NotRegular(special_kind(&t)));
    }
    if m.len() > MAX_FILE_BYTES {
        return Err(ReadError::TooLarge(m.len()));
    }
    Ok(())
}

#[cfg(unix)]
fn special_kind(t: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() || t.is_block_device() {
        "a device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "a special file"
    }
}

#[cfg(not(unix))]
fn special_kind(_: &std::fs::FileType) -> &'static str {
    "a special file"
}

/// Texts by path (an editor's open buffers) over another source: a buffer, when there is one,
/// replaces the file. Buffers are what the user sees, so they are read whatever the disk holds
/// (the compiler still confines their paths to the root lexically).
#[derive(Clone, Debug, Default)]
pub struct OverlaySource<S> {
    buffers: BTreeMap<String, Arc<str>>,
    pub base: S,
}

impl<S: FileSource> OverlaySource<S> {
    pub fn new(base: S) -> OverlaySource<S> {
        OverlaySource { buffers: BTreeMap::new(), base }
    }
    /// Sets the buffer of `path` (replacing an earlier one).
    pub fn open(&mut self, path: &str, text: &str) {
        self.buffers.insert(compile::normalize(Path::new(path)), Arc::from(text));
    }
    /// Drops the buffer of `path`: the base source's file shows through again.
    pub fn close(&mut self, path: &str) {
        self.buffers.remove(&compile::normalize(Path::new(path)));
    }
}

impl<S: FileSource> FileSource for OverlaySource<S> {
    fn read(&self, path: &str, root: Option<&str>) -> Result<Arc<str>, ReadError> {
        match self.buffers.get(&compile::normalize(Path::new(path))) {
            Some(t) => Ok(t.clone()),
            None => self.base.read(path, root),
        }
    }
}

/// Compiles `plan` with every file it loads read from `source`, confined to the root of
/// `opts` (default: the plan's directory). A file that cannot be read is an error at the
/// `(load …)` form that asked for it (at 1:1 of the plan for the plan itself).
///
/// Files are gathered before compiling: each file read is scanned for its `load` targets,
/// which are read in turn (each path once, up to the compiler's load depth), so the
/// compiler usually runs twice, whatever the length of a `load` chain.
pub fn compile(compiler: &mut Compiler, source: &dyn FileSource, plan: &str, opts: &Options) -> Output {
    let root = compile::root_of(plan, opts);
    let mut files = FileSet::new();
    let mut budget = Budget { files: 0, bytes: 0 };
    let plan_read = source.read(plan, None);
    // (path, its position in the chain of loads: the plan is 1).
    let mut work: std::collections::VecDeque<(String, usize)> = Default::default();
    if let Ok(t) = &plan_read {
        budget.charge(t);
        push_targets(compiler, &mut work, plan, t, 2);
    }
    files.insert_read(plan, plan_read);
    let mut tried: HashSet<String> = HashSet::new();
    tried.insert(compile::normalize(Path::new(plan)));
    loop {
        while let Some((path, depth)) = work.pop_front() {
            if !tried.insert(path.clone()) {
                continue;
            }
            let read = read_within(source, &path, &root, &mut budget);
            if let Ok(t) = &read {
                if depth < compile::MAX_LOAD_DEPTH {
                    push_targets(compiler, &mut work, &path, t, depth + 1);
                }
            }
            files.insert_read(&path, read);
        }
        let out = compiler.compile(&files, plan, opts);
        // What the scan missed (a path normalised differently): read it and compile again.
        // Each round reads at least one new path, so this ends.
        for m in &out.missing {
            if !tried.contains(m) {
                work.push_back((m.clone(), 2));
            }
        }
        if work.is_empty() {
            return out;
        }
    }
}

/// What one compilation has read so far, against [`MAX_FILES`] and [`MAX_TOTAL_BYTES`].
struct Budget {
    files: usize,
    bytes: u64,
}

impl Budget {
    fn charge(&mut self, text: &str) {
        self.files += 1;
        self.bytes += text.len() as u64;
    }
}

fn read_within(source: &dyn FileSource, path: &str, root: &str, budget: &mut Budget) -> Result<Arc<str>, ReadError> {
    if budget.files >= MAX_FILES || budget.bytes > MAX_TOTAL_BYTES {
        return Err(ReadError::TooMany);
    }
    let t = source.read(path, Some(root))?;
    budget.charge(&t);
    if budget.bytes > MAX_TOTAL_BYTES {
        return Err(ReadError::TooMany);
    }
    Ok(t)
}

/// Queues the files `text` (the file `from`) loads, resolved as the compiler resolves them.
/// The compiler's parse cache reads the text, so an unchanged file is not read again and a
/// changed one once (editor7 F7: the language server compiles on every keystroke).
fn push_targets(
    compiler: &mut Compiler,
    work: &mut std::collections::VecDeque<(String, usize)>,
    from: &str,
    text: &str,
    depth: usize,
) {
    let parse = compiler.parse_text(&crate::diag::FileId::normalized(from), text);
    for t in crate::syntax::load_targets(&parse) {
        work.push_back((compile::resolve_load(&compile::normalize(Path::new(from)), &t), depth));
    }
}

#[cfg(test)]
mod tests;
