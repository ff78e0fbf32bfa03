//! Reporting a violation: where it happened (the current instruction, or a failure's signal
//! site), whether another path or worker reported it already, and the counterexample, stack,
//! trace and globals a report carries.

use super::*;
use crate::engine::state::TraceEvent;

impl<'a> Executor<'a> {
    pub(in crate::engine) fn solver_unknown(&mut self, why: String) {
        if self.cancel.is_cancelled() {
            return;
        }
        self.incomplete(Incomplete::SolverUnknown(why));
    }

    /// A violation that ends the path unconditionally (type errors and the like).
    pub(in crate::engine) fn error(&mut self, st: &State, kind: ViolationKind, message: String) {
        let model = st.model.clone();
        let loc = self.violation_loc(st);
        if !self.was_reported(&(kind, loc)) {
            self.report(st, kind, message, &model, st.pc.conjunction());
        }
        self.end_path(PathEnd::Violated);
    }

    /// Where a violation reported now happened: the site given to `violation_at`, else the
    /// current instruction.
    pub(in crate::engine) fn violation_loc(&self, st: &State) -> Loc {
        match self.site.as_deref().and_then(|s| s.first()) {
            Some(&(f, ip)) => self.prog.body(f)[ip].loc,
            None => self.prog.body(st.func)[st.ip].loc,
        }
    }

    /// [`Self::error`] at `site` (a position and its callers' call sites, innermost first).
    pub(in crate::engine) fn error_at(
        &mut self,
        st: &State,
        kind: ViolationKind,
        message: String,
        site: Vec<(Option<FuncId>, usize)>,
    ) {
        self.site = Some(site);
        self.error(st, kind, message);
        self.site = None;
    }

    /// The current position and the callers' call sites, as `error_at` takes them.
    pub(in crate::engine) fn site_of(st: &State) -> Vec<(Option<FuncId>, usize)> {
        let mut site = vec![(st.func, st.ip)];
        site.extend(st.frames.iter().map(|fr| (fr.func, fr.call_ip)));
        site
    }

    /// Records a violation; false if it had been reported already (by another worker).
    pub(in crate::engine) fn report(
        &mut self,
        st: &State,
        kind: ViolationKind,
        message: String,
        model: &Model,
        condition: Term,
    ) -> bool {
        let prog = self.prog;
        let loc = self.violation_loc(st);
        if !self.claim_report((kind, loc)) {
            return false;
        }
        let fname = |f: Option<FuncId>| match f {
            None => "<top>".to_string(),
            Some(i) => prog.functions[i].display.as_deref().unwrap_or(prog.name(prog.functions[i].name)).to_string(),
        };
        let stack = match &self.site {
            Some(site) => {
                site.iter().map(|&(f, ip)| StackEntry { function: fname(f), loc: prog.body(f)[ip].loc }).collect()
            }
            None => {
                let mut stack = vec![StackEntry { function: fname(st.func), loc }];
                for fr in st.frames.iter() {
                    stack.push(StackEntry { function: fname(fr.func), loc: prog.body(fr.func)[fr.call_ip].loc });
                }
                stack
            }
        };
        let mut cex = Vec::new();
        let mut names: Vec<(Arc<str>, SymType)> = self.syms.clone();
        let mut dynamic: Vec<(Arc<str>, SymType)> = st
            .sym_counts
            .iter()
            .filter(|(k, _)| !names.iter().any(|(n, _)| n == *k))
            .map(|(k, v)| (k.clone(), v.1))
            .collect();
        dynamic.sort();
        names.extend(dynamic);
        for (base, t) in &names {
            let count = st.sym_counts.get(base).map_or(0, |c| c.0).max(1);
            for k in 1..=count {
                let key = sym_key(base, k);
                let v = model.get(&key).cloned().unwrap_or_else(|| Const::default_of(sort_of(*t)));
                cex.push((key, v));
            }
        }
        let mut trace = st.trace.to_vec(model);
        let mut pending: Vec<TraceEvent> =
            st.frames.iter().filter_map(|f| f.traced.clone()).map(|args| TraceEvent { args, result: None }).collect();
        pending.reverse();
        trace.extend(pending);
        for e in &mut trace {
            e.args = e.args.iter().map(|a| concretize(a, model)).collect();
            e.result = e.result.as_ref().map(|r| concretize(r, model));
        }
        // The global variables (the compiler names them `g_…`) under the counterexample.
        let mut globals: Vec<(crate::ipvl::Name, Value)> = st
            .globals
            .bindings()
            .filter(|(n, _)| prog.name(*n).starts_with("g_"))
            .map(|(n, v)| (n, concretize(v, model)))
            .collect();
        globals.sort_by(|a, b| prog.source_name(a.0).cmp(prog.source_name(b.0)));
        self.violations.push(Violation { kind, loc, message, counterexample: cex, stack, trace, condition, globals });
        if self.first {
            self.stop_run();
        }
        true
    }

    // ----- expressions -----
}
