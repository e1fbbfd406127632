//! One shard of a job list: `--shard K/N` runs the jobs whose index is K modulo N, so N machines
//! (a Slurm array, a Kubernetes Indexed Job) split a campaign without talking to each other.

use std::fmt;

use serde::{Deserialize, Serialize};

/// Shard `index` of `count` (0-based, as Slurm's `--array=0-3` and Kubernetes'
/// `JOB_COMPLETION_INDEX` count).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// Which shard, 0..count.
    pub index: usize,
    /// How many shards the jobs are split into, ≥ 1.
    pub count: usize,
}

/// Most shards accepted (more than any campaign has jobs per shard to give).
pub const MAX_SHARDS: usize = 10_000;

impl Shard {
    /// The whole job list: shard 0 of 1.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `K/N` with 0 ≤ K < N ≤ [`MAX_SHARDS`]; the error names the value.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = |why: &str| format!("--shard `{text}` {why}");
        let (k, n) = text.split_once('/').ok_or_else(|| bad("must look like K/N, e.g. 0/4"))?;
        let index: usize = k.trim().parse().map_err(|_| bad("has a K that is not a whole number"))?;
        let count: usize = n.trim().parse().map_err(|_| bad("has an N that is not a whole number"))?;
        if !(1..=MAX_SHARDS).contains(&count) {
            return Err(bad(&format!("needs N within 1..={MAX_SHARDS}")));
        }
        if index >= count {
            return Err(bad(&format!("needs K within 0..={} (shards count from 0)", count - 1)));
        }
        Ok(Shard { index, count })
    }

    /// Whether job `job` (its index in the whole list) belongs to this shard.
    pub fn owns(&self, job: usize) -> bool {
        job % self.count == self.index
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::Shard;

    #[test]
    fn shards_split_the_jobs_once_each() {
        let shards: Vec<Shard> = (0..3).map(|k| Shard::parse(&format!("{k}/3")).unwrap()).collect();
        for job in 0..100 {
            assert_eq!(shards.iter().filter(|s| s.owns(job)).count(), 1, "job {job}");
        }
        assert_eq!((0..100).filter(|&j| shards[1].owns(j)).count(), 33);
        assert!(Shard::ALL.owns(12345));
        assert_eq!(shards[2].to_string(), "2/3");
    }

    #[test]
    fn bad_shards_are_rejected_naming_the_value() {
        for (text, says) in [("3/3", "0..=2"), ("1", "K/N"), ("a/2", "K"), ("0/0", "N within"), ("-1/2", "K")]
        {
            let e = Shard::parse(text).unwrap_err();
            assert!(e.contains(text) && e.contains(says), "{text}: {e}");
        }
    }
}
