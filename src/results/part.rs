//! A shard's partial results as a JSON file, and merging the parts of all shards back into the
//! outcome list of the single run.

use serde::{Deserialize, Serialize};

use super::{Plan, Record, Runtime};
use crate::sim::Shard;
use crate::sim::campaign::Outcome;

/// The `format` field of every part file.
pub const PART_FORMAT: &str = "overtake-part";
/// The part file version this build writes and reads.
pub const PART_VERSION: u32 = 1;

/// One shard's results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Part {
    /// Always [`PART_FORMAT`].
    pub format: String,
    /// Always [`PART_VERSION`].
    pub version: u32,
    /// The whole plan (every shard carries it, so merge can check they belong together).
    pub plan: Plan,
    /// Which shard this is.
    pub shard: Shard,
    /// The records of the jobs this shard owns, in job order.
    pub records: Vec<Record>,
    /// Runtime figures (measured by shard 0 of `reproduce` only).
    pub runtime: Option<Runtime>,
    /// Wall time of this shard, s.
    pub wall_s: f64,
    /// Worker threads this shard ran on.
    pub threads: usize,
}

/// All shards merged.
#[derive(Clone, Debug, PartialEq)]
pub struct Merged {
    /// The plan.
    pub plan: Plan,
    /// Every job's outcome, in job order.
    pub outcomes: Vec<Outcome>,
    /// Runtime figures, if any part had them.
    pub runtime: Option<Runtime>,
    /// Wall time summed over the shards, s.
    pub wall_s: f64,
    /// The largest wall time of one shard, s (the elapsed time when they ran side by side).
    pub longest_shard_s: f64,
    /// Number of shards.
    pub shards: usize,
    /// Worker threads per shard (the largest).
    pub threads: usize,
}

impl Part {
    /// Shard `shard`'s part of `plan` in the current format.
    pub fn new(
        plan: Plan,
        shard: Shard,
        records: Vec<Record>,
        runtime: Option<Runtime>,
        wall_s: f64,
        threads: usize,
    ) -> Part {
        Part {
            format: PART_FORMAT.to_owned(),
            version: PART_VERSION,
            plan,
            shard,
            records,
            runtime,
            wall_s,
            threads,
        }
    }

    /// The part as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// Parses and checks a part file (`file` names it in errors): format, version, and that its
    /// records are exactly the jobs its shard owns.
    pub fn from_json(file: &str, text: &str) -> Result<Part, String> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| format!("{file}: not a JSON part file: {e}"))?;
        match value.get("format").and_then(|f| f.as_str()) {
            Some(PART_FORMAT) => {}
            Some(other) => return Err(format!("{file}: format `{other}` is not `{PART_FORMAT}`")),
            None => return Err(format!("{file}: no `format` field: not an overtake part file")),
        }
        // The version before the rest: a newer file's fields may not parse here at all.
        match value.get("version").and_then(serde_json::Value::as_u64) {
            Some(v) if v == u64::from(PART_VERSION) => {}
            Some(v) => {
                return Err(format!("{file}: version {v} is not {PART_VERSION} (made by another build)"));
            }
            None => return Err(format!("{file}: no `version` field")),
        }
        let part: Part = serde_json::from_value(value).map_err(|e| format!("{file}: {e}"))?;
        if part.shard.count == 0 || part.shard.index >= part.shard.count {
            return Err(format!("{file}: shard {} is not a valid K/N", part.shard));
        }
        part.plan.validate().map_err(|e| format!("{file}: {e}"))?;
        let owned: Vec<usize> = (0..part.plan.job_count()).filter(|&j| part.shard.owns(j)).collect();
        let got: Vec<usize> = part.records.iter().map(|r| r.job).collect();
        if got != owned {
            let missing = owned.iter().find(|j| !got.contains(j));
            let extra = got.iter().find(|j| !owned.contains(j));
            return Err(match (missing, extra) {
                (_, Some(j)) => {
                    format!("{file}: record for job {j}, which shard {} does not own", part.shard)
                }
                (Some(j), None) => format!("{file}: job {j} of shard {} has no record", part.shard),
                (None, None) => format!("{file}: records are not in job order or repeat a job"),
            });
        }
        Ok(part)
    }
}

/// Merges the parts of every shard (`(file name, part)`, in any order) into the single run's
/// outcomes. Errors name the file: a part of another plan, a shard given twice or missing.
pub fn merge(parts: &[(String, Part)]) -> Result<Merged, String> {
    let Some((first_file, first)) = parts.first() else {
        return Err("merge: give at least one part file".to_owned());
    };
    let count = first.shard.count;
    let mut by_shard: Vec<Option<&(String, Part)>> = vec![None; count];
    for entry in parts {
        let (file, part) = entry;
        if part.plan != first.plan {
            return Err(format!(
                "merge: {file} is a part of another run than {first_file} (other command, inputs or options)"
            ));
        }
        if part.shard.count != count {
            return Err(format!(
                "merge: {file} is shard {} but {first_file} is of {count} shards",
                part.shard
            ));
        }
        if let Some((other, _)) = by_shard[part.shard.index] {
            return Err(format!("merge: shard {} is given twice ({other} and {file})", part.shard));
        }
        by_shard[part.shard.index] = Some(entry);
    }
    if let Some(k) = by_shard.iter().position(Option::is_none) {
        return Err(format!("merge: shard {k}/{count} is missing"));
    }
    let present: Vec<&Part> = by_shard.into_iter().flatten().map(|(_, p)| p).collect();
    let jobs = first.plan.job_count();
    // Records are in job order and exactly the owned jobs (checked on load), so each shard's
    // next record is the next job it owns.
    let mut next = vec![0_usize; count];
    let outcomes: Vec<Outcome> = (0..jobs)
        .map(|j| {
            let k = j % count;
            let record = present[k].records.get(next[k]).filter(|r| r.job == j);
            next[k] += 1;
            record.map(Record::outcome)
        })
        .collect::<Option<_>>()
        .ok_or_else(|| "merge: a part lacks a record of its own shard".to_owned())?;
    Ok(Merged {
        plan: first.plan.clone(),
        outcomes,
        runtime: present.iter().find_map(|p| p.runtime.clone()),
        wall_s: present.iter().map(|p| p.wall_s).sum(),
        longest_shard_s: present.iter().map(|p| p.wall_s).fold(0.0, f64::max),
        shards: count,
        threads: present.iter().map(|p| p.threads).max().unwrap_or(1),
    })
}

impl Merged {
    /// The unsharded run's result in the same form.
    pub fn single(
        plan: Plan,
        records: &[Record],
        runtime: Option<Runtime>,
        wall_s: f64,
        threads: usize,
    ) -> Merged {
        Merged {
            plan,
            outcomes: records.iter().map(Record::outcome).collect(),
            runtime,
            wall_s,
            longest_shard_s: wall_s,
            shards: 1,
            threads,
        }
    }

    /// The outcomes of block `block`, mode `mode_index` (job order within the block).
    pub fn block_mode(&self, block: usize, mode_index: usize) -> &[Outcome] {
        let range = self.plan.block_ranges()[block].clone();
        let per = self.plan.blocks[block].work.per_mode();
        let start = range.start + mode_index * per;
        self.outcomes.get(start..start + per).unwrap_or(&[])
    }
}
