//! What the server reports of a verification, as typed values (the LSP layer serialises
//! them): the `seecer/verificationResult` answer and the `seecer/status` of an entry.

use super::text::Range;
use super::{Analysis, Context, VerifyMode, VerifyResult};
use crate::compile;
use crate::engine::{self, RunResult, Violation};
use crate::ipvl::Program;
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

/// A verification's verdict as the server reports it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Verified,
    Violated,
    /// A bound, the timeout or the solver stopped it.
    Unknown,
    /// The plan does not compile, the verifier failed, or the document is unknown.
    Error,
    /// Verification is off, or the file is no entry and no open entry loads it.
    Off,
}

impl Verdict {
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Verified => "verified",
            Verdict::Violated => "violated",
            Verdict::Unknown => "unknown",
            Verdict::Error => "error",
            Verdict::Off => "off",
        }
    }
}

impl From<engine::Verdict> for Verdict {
    fn from(v: engine::Verdict) -> Verdict {
        match v {
            engine::Verdict::Verified => Verdict::Verified,
            engine::Verdict::Violated => Verdict::Violated,
            engine::Verdict::Unknown => Verdict::Unknown,
        }
    }
}

/// One violation of a result, with what locates it in the editor.
#[derive(Clone)]
pub struct ViolationReport {
    pub program: Arc<Program>,
    run: Arc<RunResult>,
    index: usize,
    /// The file of the violated form (normalised path).
    pub path: String,
    /// Its range in that file (the file's start if the context did not read it).
    pub range: Range,
}

impl ViolationReport {
    pub fn violation(&self) -> &Violation {
        &self.run.violations[self.index]
    }
}

/// The answer of `seecer/verificationResult` (notes/lsp-contract.md).
#[derive(Clone)]
pub struct VerificationReport {
    /// The entry whose result this is (or the file asked about, when there is none).
    pub path: String,
    pub version: Option<i32>,
    pub verdict: Verdict,
    pub paths: u64,
    pub time: Duration,
    pub reused: bool,
    pub reason: Option<String>,
    /// `Some` when a run produced the result.
    pub vacuous: Option<bool>,
    /// The result of an older version (onSave mode before a save).
    pub stale: bool,
    pub violations: Vec<ViolationReport>,
}

impl VerificationReport {
    /// A report without a run (nothing verified): `verdict` and why.
    fn without_run(path: &str, version: Option<i32>, verdict: Verdict, reason: Option<&str>) -> Self {
        VerificationReport {
            path: path.to_string(),
            version,
            verdict,
            paths: 0,
            time: Duration::ZERO,
            reused: false,
            reason: reason.map(str::to_string),
            vacuous: None,
            stale: false,
            violations: Vec::new(),
        }
    }

    fn of_run(root: &str, version: Option<i32>, r: &VerifyResult, c: &Context, enc: super::Encoding) -> Self {
        let run = &r.run;
        let violations = (0..run.violations.len())
            .map(|index| {
                let v = &run.violations[index];
                let path = compile::normalize(Path::new(r.program.file(v.loc)));
                let range = c
                    .texts
                    .get(&path)
                    .map(|t| t.range(v.loc.start as usize, v.loc.end as usize, enc))
                    .unwrap_or_default();
                ViolationReport { program: r.program.clone(), run: run.clone(), index, path, range }
            })
            .collect();
        VerificationReport {
            path: root.to_string(),
            version,
            verdict: run.verdict.into(),
            paths: run.paths,
            time: run.time,
            reused: r.reused,
            reason: run.reason.as_ref().map(|r| r.to_string()),
            vacuous: Some(run.vacuous),
            stale: false,
            violations,
        }
    }
}

/// The state of an entry for status bars.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Verifying,
    Verified,
    Violated,
    Incomplete,
    Stale,
    Error,
    Off,
}

impl State {
    pub fn as_str(self) -> &'static str {
        match self {
            State::Verifying => "verifying",
            State::Verified => "verified",
            State::Violated => "violated",
            State::Incomplete => "incomplete",
            State::Stale => "stale",
            State::Error => "error",
            State::Off => "off",
        }
    }
}

/// `seecer/status` of an entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Status {
    pub path: String,
    pub version: Option<i32>,
    pub state: State,
    pub paths: u64,
    pub violations: usize,
    pub message: String,
}

impl Analysis {
    /// The entries, for status displays.
    pub fn entries(&self) -> Vec<String> {
        self.contexts.iter().filter(|(_, c)| c.entry).map(|(r, _)| r.clone()).collect()
    }

    /// The context whose result speaks for `path`: its own, or the first entry loading it.
    pub(super) fn context_for(&self, path: &str) -> Option<(&String, &Context)> {
        let path = compile::normalize(Path::new(path));
        if let Some((r, c)) = self.contexts.get_key_value(&path) {
            if c.entry {
                return Some((r, c));
            }
        }
        self.contexts.iter().find(|(_, c)| c.entry && c.texts.contains_key(&path))
    }

    /// `seecer/status` of an entry.
    pub fn status(&self, entry: &str) -> Option<Status> {
        let c = self.contexts.get(entry)?;
        let name = Path::new(entry).file_name().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
        let version = self.docs.get(entry).map(|d| d.version);
        let (state, paths, violations, message) = if let Some(j) = &c.job {
            (State::Verifying, j.paths, 0, format!("Verifying {name}: {} paths", j.paths))
        } else if self.settings.verify == VerifyMode::Off && !c.forced {
            (State::Off, 0, 0, format!("{name}: verification off"))
        } else if c.compiled.as_ref().is_some_and(|x| x.program.is_none()) {
            (State::Error, 0, 0, format!("{name}: does not compile"))
        } else if let Some(r) = &c.result {
            let nv = r.run.violations.len();
            let st = if r.gen != c.gen {
                State::Stale
            } else if nv > 0 {
                State::Violated
            } else if r.run.reason.is_some() {
                State::Incomplete
            } else {
                State::Verified
            };
            (st, r.run.paths, nv, format!("{name}: {}, {} paths, {nv} violations", st.as_str(), r.run.paths))
        } else {
            (State::Stale, 0, 0, format!("{name}: waiting"))
        };
        Some(Status { path: entry.to_string(), version, state, paths, violations, message })
    }

    /// `seecer/verificationResult`, once the latest version's verification is done: `None`
    /// while it is pending.
    pub fn verification_result(&self, path: &str) -> Option<VerificationReport> {
        let p = compile::normalize(Path::new(path));
        let Some((root, c)) = self.context_for(&p) else {
            let (verdict, reason) = if self.docs.contains_key(&p) {
                (Verdict::Off, "not an entry: no open plan runs this file")
            } else {
                (Verdict::Error, "unknown document")
            };
            return Some(VerificationReport::without_run(&p, None, verdict, Some(reason)));
        };
        let version = self.docs.get(root).map(|d| d.version);
        let base =
            |verdict, reason: Option<&str>| Some(VerificationReport::without_run(root, version, verdict, reason));
        if c.dirty {
            return None;
        }
        if c.compiled.as_ref().is_some_and(|x| x.program.is_none()) {
            return base(Verdict::Error, Some("the plan does not compile"));
        }
        if self.settings.verify == VerifyMode::Off && !c.forced {
            return base(Verdict::Off, None);
        }
        if let Some((g, m)) = &c.failure {
            if *g == c.gen && c.job.is_none() && c.due.is_none() {
                return base(Verdict::Error, Some(m));
            }
        }
        match &c.result {
            Some(r) if r.gen == c.gen && c.job.is_none() => {
                Some(VerificationReport::of_run(root, version, r, c, self.encoding))
            }
            _ if c.job.is_some() || c.due.is_some() => None,
            Some(r) => {
                // onSave mode, not saved since the edit: the latest result, marked stale.
                let mut v = VerificationReport::of_run(root, version, r, c, self.encoding);
                v.stale = true;
                Some(v)
            }
            None => base(Verdict::Unknown, Some("not verified yet (verification runs on save)")),
        }
    }
}
