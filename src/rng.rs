//! Every random number of a run, and where it comes from.
//!
//! A result must not depend on the thread count, on scheduling, or on which
//! other cells ran. So no generator is shared: each random stream is a ChaCha8
//! generator whose 256-bit key is derived from `(seed, cell, purpose)` and
//! whose 64-bit stream number is the episode (or epoch) index:
//!
//! ```text
//! key word k (k = 0..4) = mix(mix(mix(seed ^ K0) ^ cell) ^ (purpose << 8 | k))
//! stream                = index
//! ```
//!
//! where `mix` is the SplitMix64 finaliser and `K0 = 0x9E3779B97F4A7C15`.
//! `cell` is [`cell_key`] of the cell's sweep assignment (its text, such as
//! `robots.count=3,failure.predeployment=0.1`), so a cell's numbers do not
//! change when other cells are added to a sweep. Draws are turned into
//! numbers by integer arithmetic only ([`unit_f64`], [`below`], [`Bernoulli`]),
//! so a stream means the same on every platform.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// What a stream is used for; each purpose has its own key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// Target start and motion in one evaluation episode.
    Target = 1,
    /// Robot failures in one evaluation episode.
    Failure = 2,
    /// A stochastic policy's choices in one evaluation episode.
    Policy = 3,
    /// Training episodes of a learner (stream = epoch).
    Training = 4,
    /// Parameter initialisation and planning (stream = a sub-purpose index).
    Setup = 5,
    /// Test-time exploration (`evaluation.epsilon`) in one evaluation
    /// episode, apart from the policy's own stream so that `epsilon = 0`
    /// leaves every other draw as it was.
    Exploration = 6,
}

/// The SplitMix64 finaliser: a bijective 64-bit mix.
#[inline]
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A 64-bit FNV-1a hash of a cell's assignment text, mixed.
pub fn cell_key(assignment: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in assignment.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01B3);
    }
    mix(h)
}

/// The key of `(seed, cell, purpose)`.
pub fn key(seed: u64, cell: u64, purpose: Purpose) -> [u8; 32] {
    let mut out = [0u8; 32];
    let base = mix(mix(seed ^ 0x9E37_79B9_7F4A_7C15) ^ cell);
    for k in 0..4u64 {
        let w = mix(base ^ ((purpose as u64) << 8 | k));
        out[k as usize * 8..k as usize * 8 + 8].copy_from_slice(&w.to_le_bytes());
    }
    out
}

/// The generator of `(seed, cell, purpose, index)`.
pub fn stream(seed: u64, cell: u64, purpose: Purpose, index: u64) -> ChaCha8Rng {
    StreamFactory::new(seed, cell, purpose).get(index)
}

/// Makes the streams of one `(seed, cell, purpose)` cheaply (the key is derived once).
#[derive(Debug, Clone)]
pub struct StreamFactory {
    key: [u8; 32],
}

impl StreamFactory {
    /// The factory of `(seed, cell, purpose)`.
    pub fn new(seed: u64, cell: u64, purpose: Purpose) -> Self {
        StreamFactory {
            key: key(seed, cell, purpose),
        }
    }
    /// The generator for one index.
    #[inline]
    pub fn get(&self, index: u64) -> ChaCha8Rng {
        let mut r = ChaCha8Rng::from_seed(self.key);
        r.set_stream(index);
        r
    }
}

/// A uniform float in `[0, 1)` with 53 random bits.
#[inline]
pub fn unit_f64<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A uniform integer in `0..n` (`n > 0`), by a 64x64 -> 128-bit multiply
/// (bias below `n / 2^64`).
#[inline]
pub fn below<R: Rng + ?Sized>(rng: &mut R, n: usize) -> usize {
    debug_assert!(n > 0);
    ((rng.next_u64() as u128 * n as u128) >> 64) as usize
}

/// A coin with a fixed success probability, drawn with one `u64` compare.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bernoulli {
    /// `None`: never; `Some(u64::MAX)` with `always`: always.
    threshold: u64,
    always: bool,
}

impl Bernoulli {
    /// A coin that lands true with probability `p` (clamped to `[0, 1]`).
    pub fn new(p: f64) -> Self {
        if p >= 1.0 {
            Bernoulli {
                threshold: u64::MAX,
                always: true,
            }
        } else if p <= 0.0 || p.is_nan() {
            Bernoulli {
                threshold: 0,
                always: false,
            }
        } else {
            // p * 2^64, exact for the 53-bit mantissa.
            Bernoulli {
                threshold: (p * 18_446_744_073_709_551_616.0) as u64,
                always: false,
            }
        }
    }
    /// True if the coin can never land true.
    pub fn is_never(&self) -> bool {
        !self.always && self.threshold == 0
    }
    /// One toss.
    #[inline]
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> bool {
        self.always || rng.next_u64() < self.threshold
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_by_every_coordinate_and_repeat_exactly() {
        let a = stream(1, 2, Purpose::Target, 3).next_u64();
        assert_eq!(a, stream(1, 2, Purpose::Target, 3).next_u64());
        for other in [
            stream(9, 2, Purpose::Target, 3),
            stream(1, 9, Purpose::Target, 3),
            stream(1, 2, Purpose::Failure, 3),
            stream(1, 2, Purpose::Target, 9),
        ] {
            let mut o = other;
            assert_ne!(a, o.next_u64());
        }
    }

    #[test]
    fn bernoulli_frequencies_match() {
        let mut r = stream(0, 0, Purpose::Setup, 0);
        for p in [0.0, 0.04, 0.5, 1.0] {
            let b = Bernoulli::new(p);
            let hits = (0..200_000).filter(|_| b.sample(&mut r)).count() as f64 / 200_000.0;
            assert!((hits - p).abs() < 0.005, "p {p} got {hits}");
        }
    }

    #[test]
    fn below_and_unit_stay_in_range() {
        let mut r = stream(0, 0, Purpose::Setup, 1);
        let mut counts = [0usize; 3];
        for _ in 0..30_000 {
            counts[below(&mut r, 3)] += 1;
            let u = unit_f64(&mut r);
            assert!((0.0..1.0).contains(&u));
        }
        assert!(
            counts.iter().all(|&c| (9_000..11_000).contains(&c)),
            "{counts:?}"
        );
    }
}
