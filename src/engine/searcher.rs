//! Search strategies (KLEE's "searcher"): which waiting state runs next. The executor only
//! pushes states it cannot continue (forks) and pops the next one; nothing else depends on the
//! order, so strategies are swappable.

use super::state::State;

pub trait Searcher: Send {
    fn push(&mut self, s: State);
    fn pop(&mut self) -> Option<State>;
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Depth-first search (the paper's strategy): memory-frugal, and it keeps consecutive solver
/// queries on one path, which the incremental solver exploits.
#[derive(Default)]
pub struct Dfs(Vec<State>);

impl Searcher for Dfs {
    fn push(&mut self, s: State) {
        self.0.push(s)
    }
    fn pop(&mut self) -> Option<State> {
        self.0.pop()
    }
    fn len(&self) -> usize {
        self.0.len()
    }
}

/// Breadth-first search: explores paths in rounds; mostly useful to test that results do not
/// depend on the strategy.
#[derive(Default)]
pub struct Bfs(std::collections::VecDeque<State>);

impl Searcher for Bfs {
    fn push(&mut self, s: State) {
        self.0.push_back(s)
    }
    fn pop(&mut self) -> Option<State> {
        self.0.pop_front()
    }
    fn len(&self) -> usize {
        self.0.len()
    }
}

/// The strategies by name, for the CLI.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Strategy {
    #[default]
    Dfs,
    Bfs,
}

impl Strategy {
    pub fn make(self) -> Box<dyn Searcher> {
        match self {
            Strategy::Dfs => Box::new(Dfs::default()),
            Strategy::Bfs => Box::new(Bfs::default()),
        }
    }
}
