//! A seeded replay buffer for the off-policy learners (DQN-style,
//! distributional, soft actor-critic): a ring of the last `capacity` items,
//! sampled uniformly with replacement from the stream it is handed, so a
//! training run's batches are a function of its seed alone.

use crate::rng::below;
use rand_core::Rng;

/// The last `capacity` items pushed, oldest overwritten first.
#[derive(Debug, Clone)]
pub struct Replay<T> {
    capacity: usize,
    items: Vec<T>,
    next: usize,
}

impl<T> Replay<T> {
    /// An empty buffer of at most `capacity` items (at least 1).
    pub fn new(capacity: usize) -> Self {
        let capacity = capacity.max(1);
        Replay {
            capacity,
            items: Vec::with_capacity(capacity.min(1 << 20)),
            next: 0,
        }
    }
    /// Stores `item`, overwriting the oldest one when full.
    pub fn push(&mut self, item: T) {
        if self.items.len() < self.capacity {
            self.items.push(item);
        } else {
            self.items[self.next] = item;
        }
        self.next = (self.next + 1) % self.capacity;
    }
    /// Items stored.
    pub fn len(&self) -> usize {
        self.items.len()
    }
    /// True if nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }
    /// The most items it keeps.
    pub fn capacity(&self) -> usize {
        self.capacity
    }
    /// `batch` indices drawn uniformly with replacement (one draw each, in
    /// order) into `out`; nothing if the buffer is empty.
    pub fn sample_indices<R: Rng + ?Sized>(&self, rng: &mut R, batch: usize, out: &mut Vec<usize>) {
        out.clear();
        if self.items.is_empty() {
            return;
        }
        out.extend((0..batch).map(|_| below(rng, self.items.len())));
    }
    /// The item at a sampled index.
    pub fn get(&self, i: usize) -> &T {
        &self.items[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::ChaCha8Rng;
    use rand_core::SeedableRng;

    #[test]
    fn the_ring_keeps_the_last_capacity_items() {
        let mut r = Replay::new(3);
        for x in 0..7 {
            r.push(x);
        }
        assert_eq!(r.len(), 3);
        let mut kept: Vec<i32> = (0..3).map(|i| *r.get(i)).collect();
        kept.sort();
        assert_eq!(kept, vec![4, 5, 6]);
    }

    #[test]
    fn sampling_is_deterministic_and_uniform() {
        let mut r = Replay::new(10);
        for x in 0..10 {
            r.push(x);
        }
        let (mut a, mut b) = (Vec::new(), Vec::new());
        r.sample_indices(&mut ChaCha8Rng::seed_from_u64(3), 50, &mut a);
        r.sample_indices(&mut ChaCha8Rng::seed_from_u64(3), 50, &mut b);
        assert_eq!(a, b);
        r.sample_indices(&mut ChaCha8Rng::seed_from_u64(4), 50, &mut b);
        assert_ne!(a, b);
        // chi-square over 10 cells, 9 degrees of freedom: P(> 27.9) = 0.001
        let n = 100_000;
        r.sample_indices(&mut ChaCha8Rng::seed_from_u64(5), n, &mut a);
        let mut counts = [0usize; 10];
        a.iter().for_each(|&i| counts[i] += 1);
        let e = n as f64 / 10.0;
        let chi2: f64 = counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
        assert!(chi2 < 27.9, "chi2 {chi2}, counts {counts:?}");
        let empty: Replay<u8> = Replay::new(4);
        empty.sample_indices(&mut ChaCha8Rng::seed_from_u64(5), 8, &mut a);
        assert!(a.is_empty());
    }
}
