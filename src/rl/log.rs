//! The per-update training record, written as one JSON line each.

use std::io::Write;

use serde::{Deserialize, Serialize};

/// Statistics of one PPO update (a rollout plus the optimisation epochs on it). Episode
/// statistics are over the episodes that ended during this update's rollout (`None` if none did).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UpdateLog {
    /// 1-based update index.
    pub update: u64,
    /// Environment steps so far, summed over envs.
    pub env_steps: u64,
    /// Episodes that ended during this rollout.
    pub episodes: usize,
    /// Mean undiscounted return of those episodes.
    pub mean_return: Option<f32>,
    /// Mean return of the most recent `return_window` episodes (any update), as SB3's ep_rew_mean.
    pub recent_return: Option<f32>,
    /// Mean length of those episodes, steps.
    pub mean_length: Option<f32>,
    /// Fraction of those episodes flagged `success`.
    pub success_rate: Option<f32>,
    /// Fraction of those episodes flagged `collision`.
    pub collision_rate: Option<f32>,
    /// Fraction of this rollout's steps whose chosen action a training shield replaced (0
    /// without one; `train --shield-penalty`).
    #[serde(default)]
    pub shield_rate: f32,
    /// Mean policy entropy over the minibatches, nats.
    pub entropy: f32,
    /// Mean approximate KL(old ‖ new) over the minibatches.
    pub approx_kl: f32,
    /// Mean fraction of clipped ratios over the minibatches.
    pub clip_fraction: f32,
    /// Mean clipped-surrogate loss over the minibatches.
    pub policy_loss: f32,
    /// Mean value loss over the minibatches.
    pub value_loss: f32,
    /// Mean total PPO loss (surrogate + vf_coef·value − ent_coef·entropy) over the minibatches
    /// of the update's first epoch.
    pub loss_first_epoch: f32,
    /// The same over its last epoch: below `loss_first_epoch` when the update fits its batch.
    pub loss_last_epoch: f32,
    /// Adam learning rate used in this update.
    pub learning_rate: f64,
    /// Wall-clock seconds since training started (the only field that differs between runs).
    pub wall_s: f64,
}

impl UpdateLog {
    /// The record as one line of JSON, without the trailing newline.
    pub fn to_json_line(&self) -> String {
        // A struct of numbers and options always serialises.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Writes the record as one JSON line, newline-terminated.
    pub fn write_json_line(&self, out: &mut dyn Write) -> std::io::Result<()> {
        writeln!(out, "{}", self.to_json_line())
    }
}
