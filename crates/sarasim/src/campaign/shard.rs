//! Shards: splitting a campaign's run indices 0..N over M machines.
//!
//! Shard K of M (1-based, as on the command line `--shard K/M`) owns the contiguous block
//! [⌊(K−1)N/M⌋, ⌊KN/M⌋). Blocks cover 0..N exactly once and differ in size by at most one, and
//! since run i depends on (seed, i) alone, merging the shards' rows in index order gives the
//! single-machine result.

use std::fmt;
use std::ops::Range;
use std::str::FromStr;

/// Shard K of M, 1 ≤ K ≤ M.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard's number, 1-based.
    pub index: u64,
    /// The number of shards.
    pub count: u64,
}

impl Shard {
    /// The whole campaign as one shard.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// The run indices this shard owns out of `runs`.
    pub fn range(&self, runs: u64) -> Range<u64> {
        let lo = (u128::from(self.index - 1) * u128::from(runs) / u128::from(self.count)) as u64;
        let hi = (u128::from(self.index) * u128::from(runs) / u128::from(self.count)) as u64;
        lo..hi
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// A malformed `K/M`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("invalid shard '{0}': expected K/M with 1 <= K <= M, e.g. 2/3")]
pub struct BadShard(pub String);

impl FromStr for Shard {
    type Err = BadShard;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || BadShard(s.to_owned());
        let (k, m) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = k.trim().parse().map_err(|_| bad())?;
        let count: u64 = m.trim().parse().map_err(|_| bad())?;
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_runs_exactly() {
        for runs in [0u64, 1, 2, 7, 10, 1001] {
            for count in 1..=7u64 {
                let mut next = 0;
                for index in 1..=count {
                    let r = Shard { index, count }.range(runs);
                    assert_eq!(r.start, next);
                    assert!(r.end - r.start <= runs / count + 1);
                    next = r.end;
                }
                assert_eq!(next, runs);
            }
        }
    }

    #[test]
    fn shard_parsing_rejects_nonsense() {
        assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", ""] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
