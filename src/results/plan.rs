//! What a results run computes: blocks of jobs, numbered across the blocks so that shards can
//! split them by index.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::sim::campaign::{self, CampaignSpec};
use crate::sim::{EgoStart, Mode, OpponentKind, Scenario, Setup, shield};

/// The mode name of the RL policy behind the lookahead shield over [`Plan::shield_s`]: a row of
/// its own beside the bare policy's `rl` (the shield is not the paper's method).
pub const RL_SHIELD: &str = "rl-shield";

/// The ego mode a plan's mode name runs, and whether behind the shield; `None` for a name that
/// is neither a preset nor [`RL_SHIELD`].
pub fn plan_mode(name: &str) -> Option<(Mode, bool)> {
    if name == RL_SHIELD { Some((Mode::Rl, true)) } else { Mode::preset(name).map(|m| (m, false)) }
}

/// The whole computation of one `campaign` or `reproduce` invocation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The command that made it (`campaign` or `reproduce`); `merge` renders its output.
    pub command: String,
    /// The blocks, in output order.
    pub blocks: Vec<Block>,
    /// Identity of the inputs: track id → hash of its file, and `policy` → hash of the
    /// checkpoint, so that parts made from other files are never merged.
    pub inputs: BTreeMap<String, String>,
    /// Options that shape the output but not the jobs (e.g. `quick` → "true", `tracks` → DIR).
    pub options: BTreeMap<String, String>,
    /// Every scenario and lap shortened to this distance, m (`None`: one lap, the paper's rule).
    pub distance_m: Option<f64>,
    /// The lookahead shield's horizon for the [`RL_SHIELD`] rows, s (`None`: no such rows).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shield_s: Option<f64>,
}

/// A group of jobs on one track.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Block {
    /// Stable name, e.g. `table1-raceline` or `generalisation-Spa`.
    pub name: String,
    /// Track id (as in scenario links).
    pub track: String,
    /// What runs on it.
    pub work: Work,
}

/// The jobs of a block.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Work {
    /// [`campaign::scenario`] `0..scenarios` for each mode, mode-major (as `overtake campaign`).
    Campaign {
        /// Opponent kind name (`raceline` or `reactive`).
        opponent: String,
        /// Mode names (`nr`, `ag`, `cd`, `rl`, [`RL_SHIELD`]).
        modes: Vec<String>,
        /// Scenarios per mode.
        scenarios: usize,
        /// Seed of the scenario draws.
        seed: u64,
    },
    /// One single-car lap from s = 0 per mode (the paper's Table III).
    Laps {
        /// Mode names.
        modes: Vec<String>,
    },
}

/// One job: block `block`'s scenario `index` in mode `mode`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Job {
    /// Index of the block in [`Plan::blocks`].
    pub block: usize,
    /// The ego mode.
    pub mode: Mode,
    /// Whether mode rl runs behind the shield ([`RL_SHIELD`]).
    pub shielded: bool,
    /// Scenario index within the mode (0 for a lap).
    pub index: usize,
}

impl Work {
    /// The mode names of the block.
    pub fn mode_names(&self) -> &[String] {
        match self {
            Work::Campaign { modes, .. } | Work::Laps { modes } => modes,
        }
    }

    /// Jobs per mode.
    pub fn per_mode(&self) -> usize {
        match self {
            Work::Campaign { scenarios, .. } => *scenarios,
            Work::Laps { .. } => 1,
        }
    }

    /// How many jobs the block has: one per mode and scenario (or lap).
    pub fn job_count(&self) -> usize {
        self.mode_names().len() * self.per_mode()
    }

    /// The campaign's opponent kind (`None` for laps or an unknown name).
    pub fn opponent(&self) -> Option<OpponentKind> {
        match self {
            Work::Campaign { opponent, .. } => OpponentKind::from_name(opponent),
            Work::Laps { .. } => None,
        }
    }
}

impl Plan {
    /// Checks every name and count; the error names the block and the field.
    pub fn validate(&self) -> Result<(), String> {
        if let Some(d) = self.distance_m
            && !(d.is_finite() && d > 0.0)
        {
            return Err(format!("plan: distance_m {d} must be a positive number of metres"));
        }
        if let Some(h) = self.shield_s {
            shield::check_horizon(h).map_err(|e| format!("plan: shield_s: {e}"))?;
        }
        for b in &self.blocks {
            for m in b.work.mode_names() {
                match plan_mode(m) {
                    None => {
                        return Err(format!(
                            "plan block {}: mode `{m}` must be nr, ag, cd, rl or {RL_SHIELD}",
                            b.name
                        ));
                    }
                    Some((_, true)) if self.shield_s.is_none() => {
                        return Err(format!("plan block {}: mode `{m}` needs the plan's shield_s", b.name));
                    }
                    Some(_) => {}
                }
            }
            if let Work::Campaign { opponent, scenarios, .. } = &b.work {
                if OpponentKind::from_name(opponent).is_none() {
                    return Err(format!(
                        "plan block {}: opponent `{opponent}` must be raceline or reactive",
                        b.name
                    ));
                }
                if *scenarios == 0 {
                    return Err(format!("plan block {}: scenarios must be at least 1", b.name));
                }
            }
        }
        Ok(())
    }

    /// Every job, in order; a job's position is its index for sharding.
    pub fn jobs(&self) -> Vec<Job> {
        let mut jobs = Vec::new();
        for (block, b) in self.blocks.iter().enumerate() {
            for name in b.work.mode_names() {
                let (mode, shielded) = plan_mode(name).unwrap_or((Mode::Nr, false));
                jobs.extend((0..b.work.per_mode()).map(|index| Job { block, mode, shielded, index }));
            }
        }
        jobs
    }

    /// How many jobs the plan has.
    pub fn job_count(&self) -> usize {
        self.blocks.iter().map(|b| b.work.job_count()).sum()
    }

    /// The range of job indices of each block.
    pub fn block_ranges(&self) -> Vec<std::ops::Range<usize>> {
        let mut start = 0;
        self.blocks
            .iter()
            .map(|b| {
                let end = start + b.work.job_count();
                let range = start..end;
                start = end;
                range
            })
            .collect()
    }

    /// Whether any job runs in mode `rl` or [`RL_SHIELD`] (and so needs a policy).
    pub fn needs_policy(&self) -> bool {
        let rl = |m: &String| plan_mode(m).is_some_and(|(mode, _)| mode == Mode::Rl);
        self.blocks.iter().any(|b| b.work.mode_names().iter().any(rl))
    }

    /// The scenario of `job` on `setup` (the job's block's track).
    pub fn scenario(&self, setup: &Setup, job: &Job) -> Scenario {
        let mut sc = match &self.blocks[job.block].work {
            work @ Work::Campaign { scenarios, seed, .. } => {
                let spec = CampaignSpec {
                    scenarios: *scenarios,
                    seed: *seed,
                    opponent: work.opponent().unwrap_or(OpponentKind::Reactive),
                    modes: vec![job.mode],
                    threads: 1,
                };
                campaign::scenario(setup, &spec, job.mode, job.index)
            }
            Work::Laps { .. } => Scenario {
                track: setup.track_id.clone(),
                seed: 0,
                ego: EgoStart { s_m: 0.0, n_m: 0.0, v_mps: None },
                mode: job.mode,
                opponents: Vec::new(),
                respawn: false,
                distance_m: None,
            },
        };
        sc.distance_m = self.distance_m.or(sc.distance_m);
        sc
    }
}
