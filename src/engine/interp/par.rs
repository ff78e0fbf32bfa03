//! The interpreter's side of `par`, `pursue` and `try-all`: the compiler's `par_spawn`, a
//! branch function's return, and what a scheduling decision means for the running state
//! (the decisions themselves are `engine::sched`'s).

use super::{Executor, Flow};
use crate::engine::observer::PathEnd;
use crate::engine::state::State;
use crate::engine::value::Value;
use crate::engine::ViolationKind;
use crate::ipvl::InstrKind;
use crate::term::Const;

impl<'a> Executor<'a> {
    /// `par_spawn(kind, k)`, and `par_join()`: the outermost form's is never executed (the
    /// scheduler resumes after it), a nested form's runs when its resumed spawner is picked.
    pub(super) fn par_builtin(&mut self, st: &mut State, name: &str, args: &[Value]) -> Flow {
        use crate::engine::sched::{self, Kind};
        if name == "par_join" && args.is_empty() {
            return match sched::join(st, self.par) {
                Ok(r) => {
                    self.assign_result(st, r);
                    Flow::Next
                }
                Err(act) => self.sched_flow(st, act).unwrap_or(Flow::Stay),
            };
        }
        let parsed = match args {
            [Value::Scalar(k), Value::Scalar(n)] if name == "par_spawn" => match (k.as_const(), n.as_const()) {
                (Some(Const::Int(k)), Some(Const::Int(n))) => {
                    use num::ToPrimitive;
                    k.to_i64().and_then(Kind::from_code).zip(n.to_usize())
                }
                _ => None,
            },
            _ => None,
        };
        let Some((kind, k)) = parsed else {
            self.error(st, ViolationKind::TypeError, format!("`{name}` is the compiler's: bad arguments"));
            return Flow::End;
        };
        if st.ip + k + 1 >= self.prog.body(st.func).len() {
            self.error(st, ViolationKind::TypeError, "`par_spawn` needs its branch calls and join after it".into());
            return Flow::End;
        }
        self.flush_reads(st);
        let act = sched::spawn(st, kind, k, self.par, &mut self.par_seen, self.unwinding_name);
        self.sched_flow(st, act).unwrap_or(Flow::Stay)
    }

    /// The flow for a scheduler's action; `None` to go on with the instruction.
    pub(super) fn sched_flow(&mut self, st: &mut State, act: crate::engine::sched::Act) -> Option<Flow> {
        use crate::engine::sched::Act;
        match act {
            Act::Proceed => None,
            Act::Switched => Some(Flow::Stay),
            Act::Fork(b) => Some(Flow::Fork(b)),
            Act::Unsupported(m) => {
                self.error(st, ViolationKind::Unsupported, m.to_string());
                Some(Flow::End)
            }
            // Not a path of its own: an equal state goes on elsewhere.
            Act::Merged => {
                self.stats.interleavings_pruned += 1;
                self.end = Some(PathEnd::Cut);
                Some(Flow::End)
            }
        }
    }

    /// A task's branch function returned `v` (the frame is popped, `st` is at its call).
    pub(super) fn task_end(&mut self, st: &mut State, v: Value) -> Flow {
        use crate::engine::sched::Outcome;
        let mut outcome = Outcome::Value(v);
        if let Some([fl, tag, val]) = self.throw_names {
            if st.globals.get(fl).and_then(|x| x.scalar()).and_then(|t| t.as_bool()) == Some(true) {
                let get = |n| st.globals.get(n).cloned().unwrap_or_else(Value::nil);
                outcome = Outcome::Thrown(get(tag), get(val));
                crate::engine::sched::note_write(st, fl);
                st.globals.set(fl, Value::bool(false));
            }
        }
        self.flush_reads(st);
        let (act, joined) = crate::engine::sched::task_end(st, outcome, self.par, &mut self.par_seen);
        if let Some(r) = joined {
            // The plan is back at the outermost form's join: its destination gets the result.
            self.assign_result(st, r);
            st.ip += 1;
            return Flow::Stay;
        }
        self.sched_flow(st, act).unwrap_or(Flow::Stay)
    }

    /// The join at `st.ip` receives `r`.
    fn assign_result(&mut self, st: &mut State, r: Value) {
        if let InstrKind::Assign { dst, is_let, .. } = &self.prog.body(st.func)[st.ip].kind {
            if *is_let {
                st.bind(*dst, r)
            } else {
                st.assign(*dst, r)
            }
        }
    }
}
