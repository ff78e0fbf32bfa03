//! Calls and returns: arguments, built-ins, a user function's new frame, and the return
//! into the caller's frame.

use super::{Executor, Flow};
use crate::engine::observer::PathEnd;
use crate::engine::state::{Env, Frame, State, TraceEvent};
use crate::engine::value::Value;
use crate::engine::{Incomplete, ViolationKind};
use crate::ipvl::{Call, InstrKind};
use std::sync::Arc;

impl<'a> Executor<'a> {
    pub(super) fn call(&mut self, st: &mut State, c: &Call) -> Flow {
        let prog = self.prog;
        // The argument vector is reused from call to call (emptied after each: no value is
        // held longer than the call), so a call allocates none.
        let mut args = std::mem::take(&mut self.args);
        for a in &c.args {
            let Some(v) = self.operand(st, a) else {
                return Flow::End;
            };
            args.push(v);
        }
        let Some(f) = c.target else {
            let found = if let Some(r) = &self.resolved {
                // Resolved when the run started: an index, no string comparison.
                match r.builtin(c.func) {
                    Some(name @ ("par_spawn" | "par_join")) => return self.par_builtin(st, name, &args),
                    Some(name) => Some(self.builtin_body(st, name, &args)),
                    None => None,
                }
            } else {
                let name = prog.name(c.func);
                if name == "par_spawn" || name == "par_join" {
                    return self.par_builtin(st, name, &args);
                }
                self.builtin(st, name, &args)
            };
            args.clear();
            self.args = args;
            return match found {
                // Not a built-in (`builtin` answers `Some` for every name in `BUILTINS`).
                None => {
                    let shown = prog.source_name(c.func);
                    self.error(st, ViolationKind::UnknownFunction, format!("call of unknown function `{shown}`"));
                    Flow::End
                }
                // A built-in whose argument check failed has reported its violation.
                Some(None) => Flow::End,
                Some(Some(v)) => {
                    if let InstrKind::Assign { dst, is_let, .. } = &prog.body(st.func)[st.ip].kind {
                        if *is_let {
                            st.bind(*dst, v)
                        } else {
                            st.assign(*dst, v)
                        }
                    }
                    Flow::Next
                }
            };
        };
        if st.sched.is_some() {
            self.flush_reads(st);
            let act = crate::engine::sched::at_call(st, Some(f) == self.perform_fn, self.par, &mut self.par_seen);
            if let Some(flow) = self.sched_flow(st, act) {
                return flow;
            }
        }
        let func = &prog.functions[f];
        if func.params.len() != args.len() {
            // A compiled function's IPVL parameters (supplied flags, captured variables) are not
            // its source parameters: name it as the plan does, without counts that would mislead.
            let message = match &func.display {
                Some(d) => format!("`{d}` was called with the wrong number of arguments"),
                None => format!(
                    "`{}` takes {} argument{} but was called with {}",
                    prog.name(func.name),
                    func.params.len(),
                    if func.params.len() == 1 { "" } else { "s" },
                    args.len()
                ),
            };
            self.error(st, ViolationKind::Arity, message);
            return Flow::End;
        }
        if st.depth >= self.max_depth {
            self.incomplete(Incomplete::MaxDepth(self.max_depth));
            return Flow::End;
        }
        let traced: Option<Arc<[Value]>> = (self.trace_fn == Some(f)).then(|| args.to_vec().into());
        let mut env = match self.layouts.get(f) {
            Some(l) if self.fast.frames => Env::for_call(l.clone(), &mut self.frame_pool, f),
            Some(l) => Env::with_layout(l.clone()),
            None => Env::default(),
        };
        for (p, v) in func.params.iter().zip(args.drain(..)) {
            env.push(*p, v);
        }
        self.args = args;
        let caller = Frame { func: st.func, call_ip: st.ip, env: std::mem::replace(&mut st.env, env), traced };
        if self.fast.frames {
            st.frames.push_reusing(caller, &mut self.frame_nodes);
        } else {
            st.frames = st.frames.push(caller);
        }
        st.func = Some(f);
        st.ip = 0;
        st.depth += 1;
        Flow::Stay
    }

    pub(super) fn do_return(&mut self, st: &mut State, v: Value) -> Flow {
        let popped =
            if self.fast.frames { st.frames.pop_reusing(&mut self.frame_nodes) } else { st.frames.pop_owned() };
        let Some(frame) = popped else {
            self.end_path(PathEnd::Finished);
            return Flow::End;
        };
        if let Some(args) = frame.traced {
            st.trace = st.trace.push(TraceEvent { args, result: Some(v.clone()) });
        }
        let callee = std::mem::replace(&mut st.func, frame.func);
        let env = std::mem::replace(&mut st.env, frame.env);
        if let (Some(f), true) = (callee, self.fast.frames) {
            env.recycle(&mut self.frame_pool, f);
        }
        st.ip = frame.call_ip;
        st.depth -= 1;
        if st.sched.as_ref().is_some_and(|s| s.task_base_depth() == st.depth) {
            return self.task_end(st, v);
        }
        if let InstrKind::Assign { dst, is_let, .. } = &self.prog.body(st.func)[st.ip].kind {
            if *is_let {
                st.bind(*dst, v)
            } else {
                st.assign(*dst, v)
            }
        }
        st.ip += 1;
        Flow::Stay
    }
}
