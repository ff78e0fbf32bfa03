//! A violation as the one [`Diagnostic`] type (the language server shows it so; the CLI's
//! report prints violations in its own `file:line:col: kind: message` form).

use super::Violation;
use crate::diag::{Diagnostic, FileId, Related, Severity};
use crate::ipvl::{Loc, Program};

impl Violation {
    /// An error at the violated form of `prog` (the program the violation was found in),
    /// `kind: message`, with each call stack entry (innermost first) as a related place
    /// `in FUNCTION`, at the call.
    pub fn diagnostic(&self, prog: &Program) -> Diagnostic {
        let l = self.loc;
        let message = format!("{}: {}", self.kind.as_str(), self.message);
        let related = self
            .stack
            .iter()
            .map(|e| Related {
                file: file_of(prog, e.loc),
                range: e.loc.range(),
                message: format!("in {}", e.function),
            })
            .collect();
        Diagnostic::at(file_of(prog, l), l.range(), l.line, l.col, Severity::Error, message).with_related(related)
    }
}

/// The id of `loc`'s file (every location of a parsed or compiled program names one).
fn file_of(prog: &Program, loc: Loc) -> FileId {
    prog.file_id(loc).cloned().unwrap_or_else(|| FileId::new("?"))
}
