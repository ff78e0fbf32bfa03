//! Non-local exits across forms and functions: `catch`/`throw` and `unwind-protect`.
//!
//! A `throw` sets three top-level IPVL variables (`_throwing`, `_throw_tag`, `_throw_val`)
//! and jumps to the innermost *handler* of its function: a `catch` (which compares the tag
//! and either takes the value or passes the throw on) or an `unwind-protect` (which runs its
//! cleanup forms with the throw suspended and then passes it on). With no handler left, a
//! function undoes its bindings and returns, and every call of a plan function in a program
//! that throws is followed by a test of `_throwing` that continues the propagation in the
//! caller; at top level an uncaught throw is a violation of kind `error` (SBCL's
//! `control-error`). The flag and the tests exist only in programs that mention `throw`
//! (`Globals::throws`), so other plans pay nothing.
//!
//! `return-from`/`return` through an `unwind-protect` run its cleanup forms too (a
//! `Cleanup::Forms` on the cleanup stack names its one cleanup block and exit selector). A
//! violation ends its path at once: no cleanup runs after it, which cannot hide a violation
//! (the path is already violated).

use super::{Cleanup, Lower, Val, R};
use crate::ipvl::{BinOp, Expr, InstrKind, Name, Operand, UnOp};
use crate::syntax::Form;
use std::sync::Arc;

/// A place a throw in flight jumps to: a `catch` or `unwind-protect` of the current body.
pub(super) struct Handler {
    pub(super) label: Name,
    /// The cleanups the handler itself keeps (those above it are undone before the jump).
    pub(super) cleanup_depth: usize,
}

const THROWING: &str = "_throwing";
const TAG: &str = "_throw_tag";
const VALUE: &str = "_throw_val";

impl Lower<'_> {
    /// At the start of every top-level form of a program that throws: no throw is in flight
    /// (this also defines the flag before any function can read it).
    pub(super) fn init_throw_state(&mut self) {
        if self.g.throws {
            // All three, so that a function's assignment reaches the top-level binding.
            for v in [THROWING, TAG, VALUE] {
                let t = self.name(v);
                self.assign(t, Expr::Operand(Operand::Bool(false)));
            }
        }
        self.init_failure_state();
    }

    /// After a call of a plan function: if a throw is in flight, continue it here.
    pub(super) fn after_call(&mut self) {
        if !self.g.throws {
            return;
        }
        let t = self.name(THROWING);
        let n = self.tmp();
        self.assign(n, Expr::Unary(UnOp::Not, Operand::Var(t)));
        let cont = self.label("nothrow");
        self.if_goto(Operand::Var(n), cont);
        self.propagate();
        self.place_label(cont);
    }

    /// Jumps to the innermost handler, undoing the bindings between here and there; with no
    /// handler, leaves the function (or, at top level, reports the uncaught throw).
    pub(super) fn propagate(&mut self) {
        let depth = self.body.handlers.last().map_or(0, |h| h.cleanup_depth);
        let pending: Vec<Cleanup> = self.body.cleanups[depth.min(self.body.cleanups.len())..].to_vec();
        for c in pending.iter().rev() {
            self.emit_cleanup(c);
        }
        match self.body.handlers.last() {
            Some(h) if self.body.thread_edges.contains(&h.label) => self.leave_thread(),
            Some(h) => {
                let l = h.label;
                self.goto(l);
            }
            None if self.body.branch => self.leave_branch(),
            None if self.body.in_fn => self.emit(InstrKind::Return(Operand::Bool(false))),
            None => {
                let tag = self.name(TAG);
                let msg = Operand::Str("throw to tag ~s: no catch is waiting".into());
                let _ = self.call_builtin("error", vec![msg, Operand::Var(tag)]);
            }
        }
    }

    /// A throw leaves a branch of `par`, `pursue` or `try-all`. A plan failure (or a Lisp
    /// error a handler takes) goes on to the spawner, which re-raises it at the join, as CRAM
    /// hands a failed child's condition to its parent. Any other throw found no catch in the
    /// branch: CRAM's branch is a thread, so a `catch` around the concurrent form (in the
    /// spawner's thread) cannot take it, and SBCL signals the control error "attempt to THROW
    /// to a tag that does not exist" — the uncaught-throw `error`, which, as any Lisp error of
    /// a branch, a handler around the form may take.
    fn leave_branch(&mut self) {
        let ret = self.label("branchfailure");
        let (msg, tag) = self.throw_leaves_thread(ret);
        // The error's own throw (to a handler) leaves the branch by a plain return; the
        // branch's bindings are undone already (by the caller, `propagate`).
        let cleanups = std::mem::take(&mut self.body.cleanups);
        self.body.branch = false;
        self.lisp_error_args(vec![msg, Operand::Var(tag)]);
        self.body.branch = true;
        self.body.cleanups = cleanups;
        self.place_label(ret);
        self.emit(InstrKind::Return(Operand::Bool(false)));
    }

    /// A throw in flight reaches a thread's edge: a plan failure (when handlers exist) jumps
    /// to `failure`; any other throw stops (the flag is cleared) and becomes the uncaught-throw
    /// error, whose format control and tag operand this returns for the caller to signal.
    fn throw_leaves_thread(&mut self, failure: Name) -> (Operand, Name) {
        if self.g.handles {
            let own = self.fail_tag();
            let tn = self.name(TAG);
            let hit = self.call_builtin("eql", vec![own, Operand::Var(tn)]);
            self.if_goto(hit, failure);
        }
        let tag = self.tmp();
        let tn = self.name(TAG);
        self.assign(tag, Expr::Operand(Operand::Var(tn)));
        let fl = self.name(THROWING);
        self.assign(fl, Expr::Operand(Operand::Bool(false)));
        (Operand::Str("throw to tag ~s: no catch is waiting".into()), tag)
    }

    /// Marks the edge of a CRAM thread compiled in place (`top-level`'s body, see
    /// `lower/par.rs`): a throw that reaches it leaves the thread ([`Lower::leave_thread`]).
    /// Its handler's label is never placed: `propagate` handles the edge at the throw (so a
    /// violation is reported there).
    pub(super) fn push_thread_edge(&mut self) {
        let edge = self.label("threadedge");
        self.body.handlers.push(Handler { label: edge, cleanup_depth: self.body.cleanups.len() });
        self.body.thread_edges.push(edge);
    }

    pub(super) fn pop_thread_edge(&mut self) {
        self.body.handlers.pop();
        self.body.thread_edges.pop();
    }

    /// A throw reaches the edge of a CRAM thread run in place (the bindings inside it are
    /// undone already, by `propagate`): as for a branch ([`Lower::leave_branch`]), a plan
    /// failure (or a Lisp error a handler takes) goes on outward, as CRAM hands the thread's
    /// failure to the caller; any other throw found no catch in the thread, and a `catch`
    /// outside is in the caller's thread: SBCL's control error "attempt to THROW to a tag
    /// that does not exist", a Lisp error of the thread, which a handler outside may take.
    fn leave_thread(&mut self) {
        let Some(edge) = self.body.handlers.pop() else { return };
        let mark = self.body.thread_edges.pop();
        let inside = self.body.cleanups.split_off(edge.cleanup_depth.min(self.body.cleanups.len()));
        let pass = self.label("threadpass");
        let (msg, tag) = self.throw_leaves_thread(pass);
        self.lisp_error_args(vec![msg, Operand::Var(tag)]);
        self.place_label(pass);
        self.propagate();
        self.body.cleanups.extend(inside);
        self.body.handlers.push(edge);
        self.body.thread_edges.extend(mark);
    }

    /// Starts a throw of `value` to `tag` (evaluated operands) and jumps to the innermost
    /// handler.
    pub(super) fn throw_to(&mut self, tag: Operand, value: Operand) {
        let (tn, vn, fl) = (self.name(TAG), self.name(VALUE), self.name(THROWING));
        self.assign(tn, Expr::Operand(tag));
        self.assign(vn, Expr::Operand(value));
        self.assign(fl, Expr::Operand(Operand::Bool(true)));
        self.propagate();
    }

    /// Makes the next throw in this body land at a new label (for a block with a tag); the
    /// caller pops the handler after the block's body and places the landing with
    /// [`Lower::block_landing`].
    pub(super) fn push_block_handler(&mut self) -> Name {
        let land = self.label("blockthrow");
        self.body.handlers.push(Handler { label: land, cleanup_depth: self.body.cleanups.len() });
        land
    }

    /// The landing of a block's handler: a throw to the block's `tag` ends the throw with its
    /// value in `result` (falling through to the block's end, placed next); any other throw
    /// passes on.
    pub(super) fn block_landing(&mut self, land: Name, tag: &Arc<str>, result: Name) {
        self.place_label(land);
        let own = self.block_tag(tag);
        self.take_throw_to(own, result, "blockcaught");
    }

    /// At a handler's landing: if the throw in flight is to `own` (compared by the `eq`
    /// built-in, as Lisp compares tags: identity), end it with its value in `result`;
    /// otherwise pass it on.
    fn take_throw_to(&mut self, own: Operand, result: Name, hint: &str) {
        let tn = self.name(TAG);
        let hit = self.call_builtin("eq", vec![own, Operand::Var(tn)]);
        let take = self.label(hint);
        self.if_goto(hit, take);
        self.propagate();
        self.place_label(take);
        let (vn, fl) = (self.name(VALUE), self.name(THROWING));
        self.assign(fl, Expr::Operand(Operand::Bool(false)));
        self.assign(result, Expr::Operand(Operand::Var(vn)));
    }

    /// A block's throw tag as a symbol no plan spells, so that `eq` against a plan's own
    /// tags (lists, strings) is a plain `false`, never an identity question.
    pub(super) fn block_tag(&mut self, tag: &Arc<str>) -> Operand {
        self.call_builtin("symbol", vec![Operand::Str(tag.clone())])
    }

    /// `(throw tag value)`.
    pub(super) fn throw_form(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let [tag, value] = self.n_args::<2>(f, args)?;
        let t = self.expr(&tag)?;
        let t = self.spill_var(t);
        let v = self.expr(&value)?;
        let (tn, vn, fl) = (self.name(TAG), self.name(VALUE), self.name(THROWING));
        self.assign(tn, Expr::Operand(t.op));
        self.assign(vn, Expr::Operand(v.op));
        self.assign(fl, Expr::Operand(Operand::Bool(true)));
        self.propagate();
        Ok(Val::nil())
    }

    /// `(catch tag body…)`: the tag is evaluated; a throw to a tag `eq` to it (the `eq`
    /// built-in: lists and strings by identity, an `unsupported` violation where seecer cannot
    /// tell, e.g. equal bignums) ends the body with the thrown value.
    pub(super) fn catch_form(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let Some((tag, body)) = args.split_first() else { return self.err(f, "`catch` needs a tag") };
        let t = self.expr(tag)?;
        let t = self.spill(t);
        let result = self.tmp();
        let land = self.label("catch");
        let end = self.label("endcatch");
        self.body.handlers.push(Handler { label: land, cleanup_depth: self.body.cleanups.len() });
        let v = self.progn(body);
        self.body.handlers.pop();
        let v = v?;
        self.assign(result, Expr::Operand(v.op));
        self.goto(end);
        self.place_label(land);
        self.take_throw_to(t.op, result, "caught");
        self.place_label(end);
        Ok(Val::of(Operand::Var(result)))
    }

    /// `(unwind-protect protected cleanup…)`: the cleanup forms run when the protected form
    /// ends normally, by `return-from`/`return`, or by a `throw` through it. They are lowered
    /// once, as a block every exit reaches by a jump after storing in a selector which exit it
    /// is (0 normal, 1 a throw, `k + 2` the `k`-th block left by `return-from`); a dispatch
    /// after them continues that exit. Code size is thus linear in the nesting.
    pub(super) fn unwind_protect(&mut self, f: &Form, args: &[Form]) -> R<Val> {
        let Some((protected, cleanup)) = args.split_first() else {
            return self.err(f, "`unwind-protect` needs a form");
        };
        let land = self.label("unwind");
        let label = self.label("cleanup");
        let end = self.label("endunwind");
        let selector = self.tmp();
        // Counted for `with-failure-handling` (see `lower/par.rs`, BETWEEN): entered here,
        // left at the cleanup, which every exit passes.
        let between = self.g.handles.then(|| {
            let n = self.name(super::BETWEEN);
            let saved = self.tmp();
            self.assign(saved, Expr::Operand(Operand::Var(n)));
            let more = self.binop(BinOp::Add, Operand::Var(saved), Operand::Int(1.into()));
            self.assign(n, Expr::Operand(more));
            (n, saved)
        });
        // In programs with concurrent forms: the running task's count of pending cleanups,
        // which the scheduler keeps per task (`engine::sched::Pos::unwinding`).
        let unwinding = self.g.par.then(|| {
            let n = self.name(super::par::UNWINDING);
            let saved = self.tmp();
            self.assign(saved, Expr::Operand(Operand::Var(n)));
            let more = self.binop(BinOp::Add, Operand::Var(saved), Operand::Int(1.into()));
            self.assign(n, Expr::Operand(more));
            (n, saved)
        });
        let slot = self.body.unwind_exits.len();
        self.body.unwind_exits.push(Vec::new());
        self.body.cleanups.push(Cleanup::Forms { label, selector, slot });
        self.body.handlers.push(Handler { label: land, cleanup_depth: self.body.cleanups.len() });
        let v = self.expr(protected);
        self.body.handlers.pop();
        self.body.cleanups.pop();
        let v = self.spill_var(v?);
        self.assign(selector, Expr::Operand(Operand::Int(0.into())));
        self.goto(label);
        // A throw in flight: run the cleanup with the throw suspended, then pass it on.
        self.place_label(land);
        let (tn, vn, fl) = (self.name(TAG), self.name(VALUE), self.name(THROWING));
        let (st, sv) = (self.tmp(), self.tmp());
        self.assign(st, Expr::Operand(Operand::Var(tn)));
        self.assign(sv, Expr::Operand(Operand::Var(vn)));
        self.assign(fl, Expr::Operand(Operand::Bool(false)));
        self.assign(selector, Expr::Operand(Operand::Int(1.into())));
        self.place_label(label);
        for (n, saved) in between.into_iter().chain(unwinding) {
            self.assign(n, Expr::Operand(Operand::Var(saved)));
        }
        self.progn(cleanup)?;
        let exits = std::mem::take(&mut self.body.unwind_exits[slot]);
        let normal = self.binop(BinOp::Eq, Operand::Var(selector), Operand::Int(0.into()));
        self.if_goto(normal, end);
        let mut targets = Vec::with_capacity(exits.len());
        for k in 0..exits.len() {
            let go = self.label("unwindexit");
            let hit = self.binop(BinOp::Eq, Operand::Var(selector), Operand::Int((k + 2).into()));
            self.if_goto(hit, go);
            targets.push(go);
        }
        self.assign(tn, Expr::Operand(Operand::Var(st)));
        self.assign(vn, Expr::Operand(Operand::Var(sv)));
        self.assign(fl, Expr::Operand(Operand::Bool(true)));
        self.propagate();
        // The `return-from`s through it continue outward from here.
        let top = self.body.cleanups.len();
        for (go, bi) in targets.into_iter().zip(exits) {
            self.place_label(go);
            self.leave_to_block(bi, top);
        }
        self.place_label(end);
        Ok(v)
    }
}
