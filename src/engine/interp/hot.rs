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
use crate::engine::value::{equal, Value};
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
                if let Hot::Eq = h {
                    let plain = |v: &Value| matches!(v, Value::Symbol(_)) || v.is_bool();
                    let b = c.args.get(1)?;
                    let Some(y) = self.operand_ref(st, b) else { return Some(Flow::End) };
                    if !(plain(&x) && plain(&y)) {
                        return None;
                    }
                    let v = Value::Scalar(equal(&x, &y));
                    return Some(self.hot_store(st, dst, is_let, v));
                }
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
        Some(self.hot_store(st, dst, is_let, v))
    }

    #[inline]
    fn hot_store(&mut self, st: &mut State, dst: Name, is_let: bool, v: Value) -> Flow {
        if is_let {
            st.bind(dst, v)
        } else {
            st.assign(dst, v)
        }
        Flow::Next
    }
}
