//! The `builtins` fast path (issue 11): the hottest built-in calls run here, their arguments
//! read in place (no argument vector, no clone of each) and the built-in known from the
//! instruction (`resolved::HotCalls`), not looked up by name. Each computes what the general
//! call (`calls.rs`, `builtins.rs`) computes; a case that would report a violation (a
//! non-number given to `check_number`, a non-list to `car`) is left to the general call,
//! which evaluates the operands again and reports it, so violations are the general path's.

use super::{Executor, Flow};
use crate::engine::builtins::car_cdr;
use crate::engine::resolved::Hot;
use crate::engine::state::State;
use crate::engine::value::Value;
use crate::ipvl::{Call, Name};
use crate::term::Term;

impl<'a> Executor<'a> {
    /// Runs hot call `h` (instruction `dst := c`); `None` if the general call must run it.
    #[inline]
    pub(super) fn hot_call(&mut self, st: &mut State, h: &Hot, c: &Call, dst: Name, is_let: bool) -> Option<Flow> {
        let v = match h {
            Hot::Const(v) => v.clone(),
            _ => {
                // Every decoded call has its argument first (`HotCalls::new`).
                let a = c.args.first()?;
                let Some(x) = self.operand_ref(st, a) else {
                    // An undefined variable, reported as the general call would.
                    return Some(Flow::End);
                };
                match h {
                    Hot::Null => Value::Scalar(Term::not(&x.truthy())),
                    Hot::Truthy => Value::Scalar(x.truthy()),
                    Hot::Numberp => Value::bool(x.is_number()),
                    Hot::CheckNumber if x.is_number() && x.scalar().is_some() => x.into_value(),
                    Hot::Car | Hot::Cdr => match x.list_items() {
                        Some(items) => car_cdr(matches!(h, Hot::Car), items, &x),
                        None => return None,
                    },
                    _ => return None,
                }
            }
        };
        if is_let {
            st.bind(dst, v)
        } else {
            st.assign(dst, v)
        }
        Some(Flow::Next)
    }
}
