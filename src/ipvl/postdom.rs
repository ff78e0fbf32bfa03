//! Immediate post-dominators of a function body's instructions, for state merging: two
//! states that forked at a branch can only meet again where every path from the branch
//! passes, and the first such place is the branch's immediate post-dominator.
//!
//! The control-flow graph has one node per instruction and a virtual exit (`Return`, and
//! falling off the end of the body): `goto` has its target as successor, `if` its target and
//! the next instruction, every other instruction the next one (a call returns to it; an
//! instruction that can end the path, a failing `assert`, ends it, which is not a way to
//! the join). The algorithm is Cooper, Harvey and Kennedy's ("A Simple, Fast Dominance
//! Algorithm") on the reversed graph, rooted at the exit.

use super::{Instr, InstrKind};

/// The successors of instruction `i` of a body of `n` instructions; `n` is the exit.
fn successors<L>(body: &[Instr<L>], i: usize) -> [Option<usize>; 2] {
    let n = body.len();
    let clamp = |t: usize| Some(t.min(n));
    match &body[i].kind {
        InstrKind::Goto { target, .. } => [clamp(*target), None],
        InstrKind::If { target, .. } => [clamp(*target), clamp(i + 1)],
        InstrKind::Return(_) => [Some(n), None],
        _ => [clamp(i + 1), None],
    }
}

/// For each instruction, its immediate post-dominator: `Some(j)` with `j` an instruction
/// index, or `None` when it is the exit or the instruction cannot reach the exit (an
/// endless loop).
pub fn immediate_post_dominators<L>(body: &[Instr<L>]) -> Vec<Option<usize>> {
    let n = body.len();
    let exit = n;
    // Edges of the reversed graph: from a node to its forward predecessors.
    let mut preds: Vec<Vec<usize>> = vec![Vec::new(); n + 1];
    for i in 0..n {
        for s in successors(body, i).into_iter().flatten() {
            preds[s].push(i);
        }
    }
    // Postorder of the reversed graph from the exit (iterative DFS).
    const UNSEEN: usize = usize::MAX;
    let mut order = vec![UNSEEN; n + 1];
    let mut post: Vec<usize> = Vec::with_capacity(n + 1);
    let mut visited = vec![false; n + 1];
    let mut stack: Vec<(usize, usize)> = vec![(exit, 0)];
    visited[exit] = true;
    while let Some(&mut (v, ref mut k)) = stack.last_mut() {
        if let Some(&p) = preds[v].get(*k) {
            *k += 1;
            if !visited[p] {
                visited[p] = true;
                stack.push((p, 0));
            }
        } else {
            order[v] = post.len();
            post.push(v);
            stack.pop();
        }
    }
    let mut idom = vec![UNSEEN; n + 1];
    idom[exit] = exit;
    let intersect = |idom: &[usize], mut a: usize, mut b: usize| {
        while a != b {
            while order[a] < order[b] {
                a = idom[a];
            }
            while order[b] < order[a] {
                b = idom[b];
            }
        }
        a
    };
    // Each pass walks the reverse postorder once; the fixpoint is reached in a few passes
    // (at most the loop nesting depth plus two), so `n + 2` bounds the loop.
    for _ in 0..n + 2 {
        let mut changed = false;
        for &v in post.iter().rev() {
            if v == exit {
                continue;
            }
            // The reversed graph's predecessors of `v` are its forward successors.
            let mut new = UNSEEN;
            for s in successors(body, v).into_iter().flatten() {
                if idom[s] == UNSEEN {
                    continue;
                }
                new = if new == UNSEEN { s } else { intersect(&idom, s, new) };
            }
            if new != UNSEEN && idom[v] != new {
                idom[v] = new;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    (0..n).map(|i| if idom[i] == UNSEEN || idom[i] == exit { None } else { Some(idom[i]) }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ipvl::parse;

    fn ipdoms(src: &str) -> Vec<Option<usize>> {
        let prog = parse("t.ipvl", src).unwrap_or_else(|e| panic!("{e:?}"));
        immediate_post_dominators(&prog.top)
    }

    /// A brute-force oracle: `j` post-dominates `i` iff removing `j` disconnects `i` from
    /// the exit; the immediate one is the post-dominator every other strict one post-dominates.
    fn brute(body: &[Instr]) -> Vec<Option<usize>> {
        let n = body.len();
        let reaches_exit = |from: usize, without: Option<usize>| {
            let mut seen = vec![false; n + 1];
            let mut todo = vec![from];
            while let Some(v) = todo.pop() {
                if v == n {
                    return true;
                }
                if seen[v] || Some(v) == without {
                    continue;
                }
                seen[v] = true;
                todo.extend(successors(body, v).into_iter().flatten());
            }
            false
        };
        (0..n)
            .map(|i| {
                if !reaches_exit(i, None) {
                    return None;
                }
                let strict: Vec<usize> = (0..n).filter(|&j| j != i && !reaches_exit(i, Some(j))).collect();
                // The immediate one: every other strict post-dominator post-dominates it.
                strict.iter().copied().find(|&d| strict.iter().all(|&o| o == d || !reaches_exit(d, Some(o))))
            })
            .collect()
    }

    #[test]
    fn diamond_joins_after_both_sides() {
        let src = "sym x int;\nc := x < 0;\nif c goto a;\ny := 1;\ngoto b;\na:\ny := 2;\nb:\nz := y;\n";
        let prog = parse("t.ipvl", src).unwrap();
        let d = immediate_post_dominators(&prog.top);
        let if_ix = prog.top.iter().position(|i| matches!(i.kind, InstrKind::If { .. })).unwrap();
        let b = prog.top.iter().rposition(|i| matches!(i.kind, InstrKind::Label(_))).unwrap();
        assert_eq!(d[if_ix], Some(b));
        assert_eq!(d, brute(&prog.top));
    }

    #[test]
    fn loops_returns_and_endless_loops_match_brute_force() {
        let srcs = [
            "sym n int;\ni := 0;\nl:\nc := i < n;\nif c goto body;\ngoto out;\nbody:\ni := i + 1;\ngoto l;\nout:\nr := i;\n",
            "sym x int;\nc := x < 0;\nif c goto a;\nreturn 1;\na:\ny := 2;\n",
            "sym x int;\nc := x < 0;\nif c goto a;\nl:\ngoto l;\na:\ny := 2;\n",
            "sym x int;\nc := x < 0;\nif c goto a;\nd := x < 5;\nif d goto a;\ny := 1;\na:\ny := 3;\n",
        ];
        for s in srcs {
            let prog = parse("t.ipvl", s).unwrap_or_else(|e| panic!("{s}: {e:?}"));
            assert_eq!(immediate_post_dominators(&prog.top), brute(&prog.top), "{s}");
        }
        // Straight-line code post-dominates forward to the exit: no instruction joins.
        assert_eq!(ipdoms("x := 1;\ny := 2;\n"), vec![Some(1), None]);
        // Post-dominance counts only paths that reach the exit: a side that loops forever
        // does not stop the other side's next instruction from being the join.
        let d = ipdoms("sym c bool;\nif c goto l;\nx := 1;\nreturn 0;\nl:\ngoto l;\n");
        assert_eq!(d[1], Some(2));
        assert_eq!(d[4], None);
    }

    #[test]
    fn random_bodies_match_brute_force() {
        // Small random control-flow graphs of gotos, ifs and returns.
        let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = |m: u64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % m
        };
        for _ in 0..300 {
            let n = 2 + next(10) as usize;
            let mut src = String::from("sym c bool;\n");
            for i in 0..n {
                src.push_str(&format!("l{i}:\n"));
                match next(5) {
                    0 => src.push_str(&format!("if c goto l{};\n", next(n as u64))),
                    1 => src.push_str(&format!("goto l{};\n", next(n as u64))),
                    2 => src.push_str("return 0;\n"),
                    _ => src.push_str("x := 1;\n"),
                }
            }
            let prog = parse("t.ipvl", &src).unwrap_or_else(|e| panic!("{src}: {e:?}"));
            assert_eq!(immediate_post_dominators(&prog.top), brute(&prog.top), "{src}");
        }
    }
}
