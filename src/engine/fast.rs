//! The interpreter's fast paths (issue 11), each switchable so that it can be measured on and
//! off in one run (`--fast-paths`, `seecer table --ablation`). Like the solver layers, none of
//! them changes what a run finds; they differ only in what a path costs.

/// Which fast paths are on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FastPaths {
    /// Concrete Booleans and small integers bypass the term interner, and arithmetic and
    /// comparisons on them are done in machine integers (`term::small`).
    pub concrete: bool,
    /// Calls of built-ins are resolved once, when the run starts (a table by IPVL name),
    /// instead of by comparing the callee's name with every built-in's at each call.
    pub resolved: bool,
    /// The program is optimised before the run (`ipvl::opt`: copy propagation, dead
    /// temporaries, jump threading): fewer instructions a path, the same observations.
    pub optimize: bool,
    /// A returning call's frame slots and call-stack node are kept for the next call
    /// (`env::FramePool`, `state::FrameNodes`) instead of freed and allocated again.
    pub frames: bool,
    /// With `optimize`: an instruction of another source span than the next one may go
    /// too, the next one then counting its span for coverage (`ipvl::opt::optimize_with`).
    pub spans: bool,
    /// With `optimize`: in a function, a global bound whenever the function runs (and that no
    /// function unbinds) may be a copy's source too, so `_t := g; x := _t` reads `g` once
    /// (`ipvl::opt::optimize_full`; the compiler copies every global it reads).
    pub globals: bool,
    /// The hottest built-in calls (`null`, `truthy`, `numberp`, `check_number` of a number,
    /// `car`, `cdr`, and `symbol` of a constant name, the compiler's quoted symbols) run
    /// without an argument vector or a look-up by name, a quoted symbol made once per run
    /// (`resolved::Hot`, `interp/hot.rs`); any other case takes the general call.
    pub builtins: bool,
    /// With `optimize` and `globals`: a call of a function without parameters whose body is
    /// `return` of a constant or of a global bound whenever it runs (a getter such as the
    /// Wumpus model's `env-agent-x`) is replaced by that copy (`ipvl::opt::inline`); the copy
    /// stands for the callee's spans, so coverage is the same.
    pub inline: bool,
    /// With `optimize` and `globals`: the type checks (`check_number`, `numberp`) of names
    /// that only ever hold numbers become copies and constants, which the other passes then
    /// fold and drop (`ipvl::opt::numbers`).
    pub numbers: bool,

    /// With `--jobs N`: the other workers start once worker 0 has run
    /// `parallel::HELPER_INSTRUCTIONS` and a state waits for them, not at once, so that a
    /// short run (the first counterexample, the editor's runs) pays no start-up.
    pub lazy_jobs: bool,
    /// Terms that a second thread uses are pinned (`term/handle.rs`): the `--jobs` workers
    /// copy their handles without touching a count both cores write.
    pub share_pin: bool,
}

impl FastPaths {
    pub const NAMES: [&'static str; 11] = [
        "concrete",
        "resolved",
        "optimize",
        "frames",
        "spans",
        "globals",
        "builtins",
        "inline",
        "numbers",
        "lazy-jobs",
        "share-pin",
    ];

    pub fn all() -> FastPaths {
        FastPaths {
            concrete: true,
            resolved: true,
            optimize: true,
            frames: true,
            spans: true,
            globals: true,
            builtins: true,
            inline: true,
            numbers: true,

            lazy_jobs: true,
            share_pin: true,
        }
    }
    pub fn none() -> FastPaths {
        FastPaths {
            concrete: false,
            resolved: false,
            optimize: false,
            frames: false,
            spans: false,
            globals: false,
            builtins: false,
            inline: false,
            numbers: false,

            lazy_jobs: false,
            share_pin: false,
        }
    }

    fn flag(&mut self, name: &str) -> Option<&mut bool> {
        Some(match name {
            "concrete" => &mut self.concrete,
            "resolved" => &mut self.resolved,
            "optimize" => &mut self.optimize,
            "frames" => &mut self.frames,
            "spans" => &mut self.spans,
            "globals" => &mut self.globals,
            "builtins" => &mut self.builtins,
            "inline" => &mut self.inline,
            "numbers" => &mut self.numbers,

            "lazy-jobs" => &mut self.lazy_jobs,
            "share-pin" => &mut self.share_pin,
            _ => return None,
        })
    }

    /// `all`, `none`, or a comma-separated list of names, each optionally prefixed with `-`
    /// (`all,-concrete`); items apply left to right, from `none` (as `--solver-layers`).
    pub fn parse(s: &str) -> Result<FastPaths, String> {
        crate::switches::parse(s, FastPaths::all(), FastPaths::none(), FastPaths::flag, "fast path", &FastPaths::NAMES)
    }

    /// `prog` as the `optimize` fast path runs it, with the passes the others switch on
    /// (`trace`: the traced function, whose calls stay calls).
    pub fn optimized(&self, prog: &crate::ipvl::Program, trace: Option<&str>) -> crate::ipvl::Program {
        crate::ipvl::opt::optimize_numbers(prog, self.spans, self.globals, self.inline, self.numbers, trace)
    }

    /// The names of the paths that are on, comma-separated (`none` if none).
    pub fn describe(&self) -> String {
        let mut c = *self;
        let on: Vec<&str> = FastPaths::NAMES.iter().copied().filter(|n| c.flag(n).is_some_and(|f| *f)).collect();
        if on.is_empty() {
            "none".into()
        } else {
            on.join(",")
        }
    }
}

impl Default for FastPaths {
    /// Every fast path, unless `SEECER_FAST_PATHS` says otherwise ([`FastPaths::parse`]'s
    /// syntax): how a whole differential suite runs with them off.
    fn default() -> FastPaths {
        match std::env::var("SEECER_FAST_PATHS") {
            Ok(s) => FastPaths::parse(&s).unwrap_or_else(|e| panic!("SEECER_FAST_PATHS: {e}")),
            Err(_) => FastPaths::all(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_parse() {
        assert_eq!(FastPaths::parse("all").unwrap(), FastPaths::all());
        assert_eq!(FastPaths::parse("none").unwrap(), FastPaths::none());
        assert_eq!(FastPaths::parse("all,-concrete").unwrap(), FastPaths { concrete: false, ..FastPaths::all() });
        assert_eq!(FastPaths::parse("resolved").unwrap().describe(), "resolved");
        assert!(FastPaths::parse("bogus").unwrap_err().contains("unknown fast path `bogus`"));
    }
}
