//! Terms in Lisp syntax over `sym` names, e.g. `(and (= wumpus-x 1) (not (= gold-y 0)))`.
//!
//! Path conditions are DAGs whose tree can be exponentially larger than the DAG (a loop
//! `x := x + x` doubles it each round), so printing shares: a compound subterm used more than
//! once is bound once in a `let*` (`%1`, `%2`, … in dependency order), nested `and`/`or` are
//! flattened, and the text stops at a size bound with `…`. Every walk is iterative with its
//! own stack, so a term of any depth prints in time linear in its DAG, and output is bounded.

use super::{Const, Kind, Op, Sort, Term};
use rustc_hash::FxHashMap;
use std::fmt::Write;

/// The default bound on printed characters (`Display` uses it).
pub const DEFAULT_MAX_CHARS: usize = 4096;

impl Term {
    /// Lisp syntax with shared subterms in a `let*`, at most about `max_chars` characters
    /// (longer text is cut and ends with `…`).
    pub fn to_lisp(&self, max_chars: usize) -> String {
        let shared = shared_nodes(self);
        let mut out = Out { s: String::new(), max: max_chars, cut: false };
        if shared.is_empty() {
            render(self, &FxHashMap::default(), None, &mut out);
        } else {
            let names: FxHashMap<u64, usize> = shared.iter().enumerate().map(|(i, t)| (t.id(), i + 1)).collect();
            let shared: Vec<Term> = shared.into_iter().cloned().collect();
            out.push("(let* (");
            for (i, t) in shared.iter().enumerate() {
                if out.cut {
                    break;
                }
                if i > 0 {
                    out.push(" ");
                }
                out.push(&format!("(%{} ", i + 1));
                render(t, &names, Some(t.id()), &mut out);
                out.push(")");
            }
            out.push(") ");
            render(self, &names, None, &mut out);
            out.push(")");
        }
        if out.cut {
            out.s.push('…');
        }
        out.s
    }
}

struct Out {
    s: String,
    max: usize,
    cut: bool,
}

impl Out {
    fn push(&mut self, text: &str) {
        if self.cut {
            return;
        }
        if self.s.len() + text.len() > self.max {
            // Cut at a character boundary.
            let mut room = self.max.saturating_sub(self.s.len());
            while room > 0 && !text.is_char_boundary(room) {
                room -= 1;
            }
            self.s.push_str(&text[..room]);
            self.cut = true;
        } else {
            self.s.push_str(text);
        }
    }
}

fn args(t: &Term) -> &[Term] {
    match t.kind() {
        Kind::App(_, a) => a,
        _ => &[],
    }
}

/// Compound subterms with more than one parent in the DAG of `root`, children before
/// parents (so each `let*` binding refers only to earlier ones).
fn shared_nodes(root: &Term) -> Vec<&Term> {
    let mut parents: FxHashMap<u64, u32> = FxHashMap::default();
    let mut seen = rustc_hash::FxHashSet::default();
    let mut order: Vec<&Term> = Vec::new();
    // Post-order over distinct nodes: (node, children pushed?). A node is expanded once, and
    // its marker sits below everything reachable from it that is not yet finished.
    let mut stack: Vec<(&Term, bool)> = vec![(root, false)];
    while let Some((t, expanded)) = stack.pop() {
        if expanded {
            order.push(t);
            continue;
        }
        if !seen.insert(t.id()) {
            continue;
        }
        stack.push((t, true));
        for a in args(t).iter().rev() {
            if matches!(a.kind(), Kind::App(..)) {
                *parents.entry(a.id()).or_insert(0) += 1;
                if !seen.contains(&a.id()) {
                    stack.push((a, false));
                }
            }
        }
    }
    order.retain(|t| parents.get(&t.id()).copied().unwrap_or(0) > 1);
    order
}

fn op_name(op: Op, arg_sort: Sort) -> &'static str {
    match op {
        Op::Not => "not",
        Op::And => "and",
        Op::Or => "or",
        Op::Ite => "if",
        Op::Eq => match arg_sort {
            Sort::Int | Sort::Real => "=",
            Sort::Bool => "eq",
            Sort::Str => "string=",
        },
        Op::Lt => "<",
        Op::Le => "<=",
        Op::Add => "+",
        Op::Sub | Op::Neg => "-",
        Op::Mul => "*",
        Op::Div => "/",
        Op::FloorDiv | Op::Floor => "floor",
        Op::FloorMod => "mod",
        Op::ToReal => "float",
        // The Lisp functions these string operators stand for.
        Op::StrConcat => "concatenate-string",
        Op::StrLen => "length",
        Op::StrLt => "string<",
        Op::StrPrefix => "string-prefix-p",
        Op::IntToDec => "princ-to-string",
    }
}

fn constant(c: &Const, out: &mut Out) {
    match c {
        Const::Bool(true) => out.push("t"),
        Const::Bool(false) => out.push("nil"),
        Const::Str(s) => {
            let mut q = String::with_capacity(s.len() + 2);
            q.push('"');
            for ch in s.chars() {
                if ch == '"' || ch == '\\' {
                    q.push('\\');
                }
                q.push(ch);
            }
            q.push('"');
            out.push(&q);
        }
        c => {
            let mut s = String::new();
            let _ = write!(s, "{c}");
            out.push(&s);
        }
    }
}

enum Item<'a> {
    Term(&'a Term),
    Text(&'static str),
}

/// Prints `t`, naming shared subterms (except `own`, the binding being defined).
fn render(t: &Term, names: &FxHashMap<u64, usize>, own: Option<u64>, out: &mut Out) {
    let mut stack = vec![Item::Term(t)];
    while let Some(item) = stack.pop() {
        if out.cut {
            return;
        }
        let t = match item {
            Item::Text(s) => {
                out.push(s);
                continue;
            }
            Item::Term(t) => t,
        };
        if Some(t.id()) != own {
            if let Some(n) = names.get(&t.id()) {
                out.push(&format!("%{n}"));
                continue;
            }
        }
        match t.kind() {
            Kind::Const(c) => constant(c, out),
            Kind::Var(n) => out.push(n),
            Kind::App(op, a) => {
                out.push("(");
                out.push(op_name(*op, a[0].sort()));
                // Flatten unshared nested `and`/`or` of the same operator.
                let mut flat: Vec<&Term> = Vec::new();
                if matches!(op, Op::And | Op::Or) {
                    let mut todo: Vec<&Term> = a.iter().rev().collect();
                    while let Some(x) = todo.pop() {
                        match x.kind() {
                            Kind::App(o2, b) if o2 == op && !names.contains_key(&x.id()) => {
                                todo.extend(b.iter().rev());
                            }
                            _ => flat.push(x),
                        }
                    }
                } else {
                    flat.extend(a.iter());
                }
                stack.push(Item::Text(")"));
                for x in flat.into_iter().rev() {
                    stack.push(Item::Term(x));
                    stack.push(Item::Text(" "));
                }
            }
        }
    }
}
