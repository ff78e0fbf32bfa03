//! Getters inlined (the `inline` fast path, session 8). A function without parameters whose
//! optimised body is one `return` of a constant or of a global bound whenever it runs
//! (`bound.rs`) — the Wumpus model's `env-agent-x` is `return g_agent_x` — costs a call, a
//! frame and a return for one copy. A call `dst := f()` of such a function becomes
//! `dst := operand`:
//!
//! - the value is the one the call returns: the callee's frame binds nothing (no parameters,
//!   one instruction), so its operand is the global, and that global is bound whenever the
//!   callee runs, so also right at the call (nothing runs between the call and the callee's
//!   first instruction); the read cannot fail, and it reads the same state;
//! - the copy stands for the callee's spans (its `return` and what that stood for), so
//!   coverage is the same (the same path condition: a getter never forks);
//! - nothing else observes the call: it cannot fail (`arity` is checked here: no arguments,
//!   no parameters), it is not the traced function (`keep`), and programs that spawn
//!   concurrent branches (whose calls are scheduling points) get no `bound` sets at all.
//!
//! What changes is the call depth the call would have reached (`--max-depth` may cut a path
//! one call later) and the instruction count (`--max-steps` counts what runs, as with every
//! `optimize` pass).

use super::{Expr, FxHashSet, Instr, InstrKind, Loc, Name, Operand, Program};

/// Per function (by index): the operand its calls may be replaced with and the spans the
/// replacement stands for (the callee's `return` and what it covered), if it is a getter.
pub(super) fn getters(
    prog: &Program,
    bound: &[FxHashSet<Name>],
    extra: &[Vec<Vec<Loc>>],
    keep: Option<&str>,
) -> Vec<Option<(Operand, Vec<Loc>)>> {
    prog.functions
        .iter()
        .enumerate()
        .map(|(k, f)| {
            if !f.params.is_empty() || keep.is_some_and(|t| prog.name(f.name) == t) {
                return None;
            }
            let [Instr { kind: InstrKind::Return(o), loc }] = &f.body[..] else { return None };
            let ok = match o {
                Operand::Var(n) => bound.get(k).is_some_and(|b| b.contains(n)),
                _ => true,
            };
            if !ok {
                return None;
            }
            let mut spans = vec![*loc];
            spans.extend(extra.get(k).and_then(|e| e.first()).into_iter().flatten().copied());
            Some((o.clone(), spans))
        })
        .collect()
}

/// Replaces the calls of getters in `body` (`getters`); true if any was. `extra` is the
/// spans each instruction stands for, kept in step.
pub(super) fn inline_calls(
    body: &mut [Instr],
    extra: &mut [Vec<Loc>],
    getters: &[Option<(Operand, Vec<Loc>)>],
) -> bool {
    let mut changed = false;
    for (i, ins) in body.iter_mut().enumerate() {
        let InstrKind::Assign { expr, .. } = &mut ins.kind else { continue };
        let Expr::Call(c) = expr else { continue };
        if !c.args.is_empty() {
            continue;
        }
        let Some(Some((o, spans))) = c.target.and_then(|f| getters.get(f)) else { continue };
        *expr = Expr::Operand(o.clone());
        if let Some(e) = extra.get_mut(i) {
            e.extend(spans.iter().copied());
        }
        changed = true;
    }
    changed
}
