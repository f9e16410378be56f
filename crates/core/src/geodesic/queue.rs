//! A radix heap: the priority queue of the exact and the direction method's propagation.
//!
//! Keys never drop below the last popped one (children are never closer than their parent;
//! a rare key below it is raised to it), which is all a radix heap needs. Items are bucketed by the highest bit in which their key
//! differs from the last popped key, so a push is O(1) and each item moves down at most
//! 64 times over its life: far fewer cache misses than a binary heap of millions of entries.

/// Non-negative `f64` keys compare like their bit patterns as `u64`.
fn bits(key: f64) -> u64 {
    key.max(0.0).to_bits()
}

/// A monotone min-priority queue of `(key, item)` pairs.
pub(crate) struct RadixQueue<T> {
    buckets: Vec<Vec<(u64, T)>>,
    scratch: Vec<(u64, T)>,
    last: u64,
    len: usize,
}

impl<T: Copy> Default for RadixQueue<T> {
    fn default() -> Self {
        RadixQueue {
            buckets: (0..65).map(|_| Vec::new()).collect(),
            scratch: Vec::new(),
            last: 0,
            len: 0,
        }
    }
}

impl<T: Copy> RadixQueue<T> {
    /// Empties the queue, keeping its memory.
    pub fn clear(&mut self) {
        for b in &mut self.buckets {
            b.clear();
        }
        self.last = 0;
        self.len = 0;
    }

    /// Number of items queued.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Adds an item; a key below the last popped one (rounding) is raised to it. Returns
    /// the key the item will be popped with.
    pub fn push(&mut self, key: f64, item: T) -> f64 {
        let k = bits(key).max(self.last);
        self.buckets[bucket(k ^ self.last)].push((k, item));
        self.len += 1;
        f64::from_bits(k)
    }

    /// Removes an item with the smallest key.
    pub fn pop(&mut self) -> Option<(f64, T)> {
        if self.len == 0 {
            return None;
        }
        if self.buckets[0].is_empty() {
            self.redistribute();
        }
        let (k, item) = self.buckets[0].pop()?;
        self.len -= 1;
        Some((f64::from_bits(k), item))
    }

    /// Moves the first non-empty bucket down around its smallest key.
    fn redistribute(&mut self) {
        let i = (1..self.buckets.len())
            .find(|&i| !self.buckets[i].is_empty())
            .expect("a non-empty queue has a non-empty bucket");
        std::mem::swap(&mut self.buckets[i], &mut self.scratch);
        self.last = self
            .scratch
            .iter()
            .map(|&(k, _)| k)
            .min()
            .unwrap_or(self.last);
        for &(k, item) in &self.scratch {
            self.buckets[bucket(k ^ self.last)].push((k, item));
        }
        self.scratch.clear();
    }
}

/// Bucket of a key differing from the last popped one in `diff`: 0 for equal keys, else
/// one more than the index of the highest differing bit.
fn bucket(diff: u64) -> usize {
    (64 - diff.leading_zeros()) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_key_order() {
        let mut q = RadixQueue::default();
        let keys = [3.5, 0.25, 7.0, 0.25, 1e-9, 2.0, 1e6];
        for (i, &k) in keys.iter().enumerate() {
            q.push(k, i);
        }
        let mut last = 0.0;
        let mut n = 0;
        while let Some((k, i)) = q.pop() {
            assert!(k >= last && keys.get(i).map_or(k == 1.5, |&x| x == k));
            last = k;
            n += 1;
            if n == 3 {
                q.push(1.5, 99); // pushes between pops stay ordered
            }
        }
        assert_eq!(n, keys.len() + 1);
    }
}
