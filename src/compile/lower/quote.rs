//! Quoted and backquoted data (`'x`, `` `(a ,b) ``): literals built from the form's text.
//!
//! A quoted list is built with `quote_list`, whose cells are marked as a literal's (writing one
//! is `unsupported`: modifying a constant is undefined in Lisp). A backquote allocates as
//! SBCL's expansion does: a part without unquotes is a literal (`` `(,a b c) `` is
//! `(list* a '(b c))`, `` `((1 2) ,a) `` is `(list '(1 2) a)`), the rest is fresh, and a `,@`
//! at the end shares its list (`` `(x ,@y) `` is `(list* 'x y)`); an earlier `,@` is copied.

use super::*;

impl Lower<'_> {
    pub(super) fn quoted(&mut self, q: &Form) -> R<Val> {
        match q.kind() {
            FormKind::Atom(Atom::Symbol(s)) => {
                if let Err(m) = crate::compile::packages::plan_symbol(&s) {
                    return self.err(q, m);
                }
                // Each `#:x` is a symbol of its own, which seecer's symbols (names) cannot be.
                if s.uninterned {
                    return self.err(q, "uninterned symbols (`#:x`) in data are not in the verifiable subset yet");
                }
                if s.name == "NIL" && !s.keyword {
                    return Ok(Val::nil());
                }
                if s.name == "T" && !s.keyword {
                    return Ok(Val::of(Operand::Bool(true)));
                }
                let text = if s.keyword { format!(":{}", s.name) } else { s.name.clone() };
                Ok(Val::of(self.symbol_value(&text)))
            }
            FormKind::List => {
                let items = q.items();
                if items.iter().any(|i| i.kind() == FormKind::Atom(Atom::Dot)) {
                    return self.err(q, "dotted lists are not in the verifiable subset yet");
                }
                let mut ops = Vec::new();
                for i in &items {
                    ops.push(self.quoted(i)?.op);
                }
                if ops.is_empty() {
                    return Ok(Val::nil());
                }
                Ok(Val::of(self.call_builtin("quote_list", ops)))
            }
            // `'x` and `#'f` in data are the lists `(quote x)` and `(function f)`.
            FormKind::Prefixed(k @ (SyntaxKind::QUOTE | SyntaxKind::FUNCTION)) => {
                let inner = q.items().into_iter().next();
                match inner {
                    Some(x) => {
                        let head = self.symbol_value(if k == SyntaxKind::QUOTE { "QUOTE" } else { "FUNCTION" });
                        let v = self.quoted(&x)?;
                        Ok(Val::of(self.call_builtin("quote_list", vec![head, v.op])))
                    }
                    None => self.err(q, "expected a form"),
                }
            }
            // SBCL reads them as its own internal objects (`sb-int:quasiquote`, comma
            // structures), which seecer does not model; a comma outside a backquote does not read.
            FormKind::Prefixed(SyntaxKind::QUASIQUOTE) => {
                self.err(q, "a backquote inside quoted data is not in the verifiable subset yet")
            }
            FormKind::Prefixed(SyntaxKind::UNQUOTE | SyntaxKind::UNQUOTE_SPLICING) => {
                self.err(q, "a comma is only allowed inside a backquote")
            }
            _ => self.expr(q),
        }
    }

    /// Backquote: `(a ,b ,@c)` builds a list; unquoted parts are evaluated.
    pub(super) fn quasi(&mut self, q: &Form) -> R<Val> {
        if !has_unquote(q) {
            return self.quoted(q);
        }
        match q.kind() {
            FormKind::List => {
                let mut parts: Vec<Operand> = Vec::new(); // lists to append
                let mut run: Vec<Operand> = Vec::new();
                let items = q.items();
                // The items after the last one with an unquote are a literal tail.
                let cut = items.iter().rposition(has_unquote).map_or(0, |k| k + 1);
                let (items, tail) = items.split_at(cut);
                for i in items {
                    match i.kind() {
                        FormKind::Prefixed(SyntaxKind::UNQUOTE) => {
                            let inner = i.items().into_iter().next();
                            let Some(x) = inner else { return self.err(i, "expected a form after `,`") };
                            let v = self.expr(&x)?;
                            let v = self.spill(v);
                            run.push(v.op);
                        }
                        FormKind::Prefixed(SyntaxKind::UNQUOTE_SPLICING) => {
                            let inner = i.items().into_iter().next();
                            let Some(x) = inner else { return self.err(i, "expected a form after `,@`") };
                            if !run.is_empty() {
                                let l = self.call_builtin("list", std::mem::take(&mut run));
                                parts.push(l);
                            }
                            let v = self.expr(&x)?;
                            let v = self.spill(v);
                            parts.push(v.op);
                        }
                        FormKind::Atom(Atom::Dot) => {
                            return self.err(i, "dotted lists are not in the verifiable subset yet")
                        }
                        _ => {
                            let v = self.quasi(i)?;
                            run.push(v.op);
                        }
                    }
                }
                if !run.is_empty() {
                    let l = self.call_builtin("list", run);
                    parts.push(l);
                }
                if !tail.is_empty() {
                    if tail.iter().any(|i| i.kind() == FormKind::Atom(Atom::Dot)) {
                        return self.err(q, "dotted lists are not in the verifiable subset yet");
                    }
                    let mut ops = Vec::new();
                    for i in tail {
                        ops.push(self.quoted(i)?.op);
                    }
                    parts.push(self.call_builtin("quote_list", ops));
                }
                Ok(Val::of(match parts.len() {
                    0 => Operand::Bool(false),
                    1 => parts.remove(0),
                    _ => self.call_builtin("append", parts),
                }))
            }
            // `',x` inside a backquote is `(list 'quote x)`, `#',x` `(list 'function x)`: fresh.
            FormKind::Prefixed(k @ (SyntaxKind::QUOTE | SyntaxKind::FUNCTION)) => match q.items().into_iter().next() {
                Some(x) => {
                    let head = self.symbol_value(if k == SyntaxKind::QUOTE { "QUOTE" } else { "FUNCTION" });
                    let v = self.quasi(&x)?;
                    Ok(Val::of(self.call_builtin("list", vec![head, v.op])))
                }
                None => self.err(q, "expected a form"),
            },
            FormKind::Prefixed(SyntaxKind::QUASIQUOTE) => {
                self.err(q, "a backquote inside a backquote is not in the verifiable subset yet")
            }
            // `` `,x `` is `x`.
            FormKind::Prefixed(SyntaxKind::UNQUOTE) => match q.items().into_iter().next() {
                Some(x) => self.expr(&x),
                None => self.err(q, "expected a form after `,`"),
            },
            _ => self.quoted(q),
        }
    }
}

/// Whether a backquoted form holds a `,` or `,@` (at any depth): if not, it is a literal.
fn has_unquote(f: &Form) -> bool {
    let mut todo = vec![f.clone()];
    while let Some(f) = todo.pop() {
        match f.kind() {
            FormKind::Prefixed(SyntaxKind::UNQUOTE | SyntaxKind::UNQUOTE_SPLICING) => return true,
            FormKind::List | FormKind::Prefixed(_) => todo.extend(f.items()),
            _ => {}
        }
    }
    false
}
