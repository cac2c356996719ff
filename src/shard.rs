//! Shards of a sweep: `--shard I/K` runs the cells whose index `i` has
//! `i mod K = I`, a deterministic subset that does not depend on the
//! machine, the task id's meaning elsewhere, or the other shards.
//!
//! A cell's random streams come from its own sweep assignment (see
//! [`crate::rng`]), never from the shard, so shards run anywhere and merge
//! into the same bytes as one run of the whole sweep.

use std::fmt;
use std::str::FromStr;

/// Shard `index` of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// `I`, in `0..count`.
    pub index: usize,
    /// `K`, at least 1.
    pub count: usize,
}

impl Shard {
    /// True if cell `cell` belongs to this shard.
    pub fn contains(&self, cell: usize) -> bool {
        cell % self.count == self.index
    }
}

impl FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("`{s}`: expected I/K with 0 <= I < K, such as 0/4");
        let (i, k) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = k.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_partition_the_cells() {
        let s: Shard = "1/4".parse().unwrap();
        assert_eq!(s.to_string(), "1/4");
        let mine: Vec<usize> = (0..12).filter(|&i| s.contains(i)).collect();
        assert_eq!(mine, [1, 5, 9]);
        for bad in ["4/4", "1", "a/2", "0/0", "-1/3", "1/2/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        let all: usize = (0..3)
            .map(|i| {
                (0..10)
                    .filter(|&c| Shard { index: i, count: 3 }.contains(c))
                    .count()
            })
            .sum();
        assert_eq!(all, 10);
    }
}
