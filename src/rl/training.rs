//! Training the racing agent: one [`RaceEnv`] per rollout worker over the training tracks, PPO,
//! and a checkpoint that carries the action library.

use std::sync::Arc;

use super::checkpoint::Checkpoint;
use super::observation::RACE_SPEC;
use super::race_env::{RaceEnv, RaceEnvConfig};
use super::{Policy, PolicyConfig, PpoConfig, RlError, Trainer, UpdateLog};
use crate::sim::Setup;

/// Everything a racing training run needs besides its tracks.
#[derive(Clone, Debug, PartialEq)]
pub struct RaceTraining {
    /// Episodes, library and reward.
    pub env: RaceEnvConfig,
    /// PPO hyper-parameters (seed and total steps included).
    pub ppo: PpoConfig,
    /// Network sizes.
    pub policy: PolicyConfig,
    /// Parallel environments.
    pub envs: usize,
}

impl RaceTraining {
    /// The defaults for `total_steps` environment steps from `seed`: 8 environments of 256 steps
    /// per rollout (2048 steps, about 12 min of racing, per update), minibatches of 256, 4 epochs,
    /// Adam at 3e-4 annealed to 0, γ 0.99 (a 35 s horizon), λ 0.95, clip 0.2, entropy 0.01.
    pub fn new(seed: u64, total_steps: u64) -> RaceTraining {
        RaceTraining {
            env: RaceEnvConfig::default(),
            ppo: PpoConfig {
                seed,
                total_steps,
                n_steps: 256,
                minibatch_size: 256,
                epochs: 4,
                learning_rate: 3e-4,
                anneal_lr: true,
                ent_coef: 0.01,
                ..PpoConfig::default()
            },
            policy: PolicyConfig::default(),
            envs: 8,
        }
    }
}

/// Trains on `setups` (the training tracks) and returns the checkpoint; `on_update` sees each
/// update's log line.
pub fn train(
    setups: &[Arc<Setup>],
    training: &RaceTraining,
    on_update: impl FnMut(&UpdateLog),
) -> Result<Checkpoint, RlError> {
    if training.envs == 0 {
        return Err(RlError::InvalidConfig("envs is 0, must be at least 1".to_owned()));
    }
    let envs = (0..training.envs)
        .map(|_| RaceEnv::new(setups.to_vec(), training.env.clone()))
        .collect::<Result<Vec<_>, String>>()
        .map_err(RlError::InvalidConfig)?;
    let actions = training.env.library.len();
    let policy = Policy::new(RACE_SPEC, actions, training.policy.clone(), training.ppo.seed)?;
    let mut trainer = Trainer::new(envs, policy, training.ppo.clone())?;
    trainer.train(on_update)?;
    let env_steps = trainer.env_steps();
    let library = serde_json::to_string(&training.env.library)
        .map_err(|e| RlError::InvalidConfig(format!("action library: {e}")))?;
    Ok(Checkpoint {
        policy: trainer.into_policy(),
        action_library: library,
        ppo: Some(training.ppo.clone()),
        env_steps,
    })
}
