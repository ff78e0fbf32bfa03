//! Variables the plan assigns without declaring them (`setq` of a name no `defvar` defines):
//! as in Lisp, they are globals, wherever the assignment runs. IPVL writes a function's
//! assignment to an unbound name into the frame, so assembly binds each such global (and a
//! flag saying whether the plan has assigned it yet) at the start of the program; reads check
//! the flag, so reading one before any assignment is still an `undefined-variable` violation.

use super::{Lower, Val};
use crate::ipvl::{Expr, Name, Operand};

impl Lower<'_> {
    /// The value and assigned-flag globals of the undeclared variable `lisp`.
    pub(super) fn undeclared(&mut self, lisp: &str) -> (Name, Name) {
        let g = self.global_name(lisp);
        let flag = self.name(&format!("_G_{}", super::names::mangle(lisp)));
        if !self.undeclared.contains(&(g, flag)) {
            self.undeclared.push((g, flag));
        }
        (g, flag)
    }

    /// The bound-flag of global `lisp` if it is one whose boundness is tracked (a `defvar`).
    pub(super) fn bound_flag(&mut self, lisp: &str) -> Option<Name> {
        self.g.defvars.contains(lisp).then(|| self.undeclared(lisp).1)
    }

    /// Reads the undeclared variable `lisp`.
    pub(super) fn read_undeclared(&mut self, lisp: &str) -> Val {
        let (g, flag) = self.undeclared(lisp);
        let t = self.tmp();
        let ok = self.label("assigned");
        self.if_goto(Operand::Var(flag), ok);
        // Never bound: reading it is the violation, named as the plan names the variable.
        let unbound = self.name(&format!("_U_{}", super::names::mangle(lisp)));
        self.source(unbound, lisp);
        self.assign(t, Expr::Operand(Operand::Var(unbound)));
        self.place_label(ok);
        self.assign(t, Expr::Operand(Operand::Var(g)));
        Val::of(Operand::Var(t))
    }

    /// Assigns `v` to the undeclared variable `lisp`.
    pub(super) fn write_undeclared(&mut self, lisp: &str, v: Operand) {
        let (g, flag) = self.undeclared(lisp);
        self.assign(g, Expr::Operand(v));
        self.assign(flag, Expr::Operand(Operand::Bool(true)));
    }
}
