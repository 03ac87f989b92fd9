//! `--shard I/N`: a deterministic slice of a run's items, as cargo-nextest's `--partition
//! count:I/N` — item `k` (in the run's fixed order) belongs to shard `k mod N + 1`, so the N
//! shards are disjoint, cover every item, and differ in size by at most one.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Shard `index` (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub(crate) index: u64,
    pub(crate) count: u64,
}

impl Shard {
    /// Parse `I/N` with `1 ≤ I ≤ N`.
    pub fn parse(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard {s:?}: expected I/N with 1 ≤ I ≤ N, e.g. 2/4");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<u64>().map_err(|_| bad())?,
            n.trim().parse::<u64>().map_err(|_| bad())?,
        );
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether item `k` (0-based, in the run's order) is this shard's.
    pub fn includes(self, k: u64) -> bool {
        k % self.count == self.index - 1
    }

    /// The items of `v` that are this shard's, in order.
    pub fn slice<T>(self, v: Vec<T>) -> Vec<T> {
        v.into_iter()
            .enumerate()
            .filter(|(k, _)| self.includes(*k as u64))
            .map(|(_, x)| x)
            .collect()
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
    fn shards_are_disjoint_cover_every_item_and_differ_by_at_most_one() {
        for n in 1..=5u64 {
            let mut seen = [0; 23];
            let mut sizes = Vec::new();
            for i in 1..=n {
                let s = Shard::parse(&format!("{i}/{n}")).unwrap();
                let part = s.slice((0..23).collect());
                sizes.push(part.len());
                for k in part {
                    seen[k] += 1;
                }
            }
            assert!(seen.iter().all(|&c| c == 1));
            assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1);
        }
    }

    #[test]
    fn malformed_shards_are_refused() {
        for s in ["0/3", "4/3", "1", "a/2", "1/0", "-1/2"] {
            assert!(Shard::parse(s).unwrap_err().contains(s), "{s}");
        }
    }
}
