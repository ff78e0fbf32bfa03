//! A persistent singly linked list (newest first): pushing shares the old list, so a path
//! condition's per-variable indexes cost one cell per entry however often the path forks.

use std::sync::Arc;

pub struct List<T>(Option<Arc<Cell<T>>>);

struct Cell<T> {
    head: T,
    tail: List<T>,
}

impl<T> Clone for List<T> {
    fn clone(&self) -> Self {
        List(self.0.clone())
    }
}

impl<T> Default for List<T> {
    fn default() -> Self {
        List(None)
    }
}

impl<T> List<T> {
    /// `x` in front of `self` (which is shared, not copied).
    pub fn push(&self, x: T) -> List<T> {
        List(Some(Arc::new(Cell { head: x, tail: self.clone() })))
    }

    /// The entries, newest first.
    pub fn iter(&self) -> impl Iterator<Item = &T> {
        let mut cur = &self.0;
        std::iter::from_fn(move || {
            let c = cur.as_ref()?;
            cur = &c.tail.0;
            Some(&c.head)
        })
    }
}

impl<T> Drop for Cell<T> {
    // Unlink iteratively: a long list would otherwise drop recursively.
    fn drop(&mut self) {
        let mut next = self.tail.0.take();
        while let Some(c) = next {
            match Arc::try_unwrap(c) {
                Ok(mut cell) => next = cell.tail.0.take(),
                Err(_) => break,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::List;

    #[test]
    fn pushes_share_and_long_lists_drop_without_recursion() {
        let a = List::default().push(1).push(2);
        let b = a.push(3);
        assert_eq!(a.iter().copied().collect::<Vec<_>>(), [2, 1]);
        assert_eq!(b.iter().copied().collect::<Vec<_>>(), [3, 2, 1]);
        let mut l = List::default();
        for i in 0..1_000_000u32 {
            l = l.push(i);
        }
        assert_eq!(l.iter().count(), 1_000_000);
        drop(l);
    }
}
