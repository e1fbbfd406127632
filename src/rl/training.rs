//! Training the racing agent: one [`RaceEnv`] per rollout worker over the training tracks, PPO,
//! and a checkpoint that carries the action library.

use std::sync::Arc;

use super::ObsSpec;
use super::checkpoint::Checkpoint;
use super::observation::race_spec;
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

/// The shipped tracks `overtake train` trains on by default, by id.
pub const TRAINING_TRACKS: [&str; 4] = ["training_park", "oval", "banked_oval", "braking_park"];

impl RaceTraining {
    /// The browser's defaults for `total_steps` env steps from `seed`: those of
    /// [`RaceTraining::new`] but 2 environments of 128 steps (256 env steps per update),
    /// minibatches of 128 and one thread: an update takes 1.5–2.5 s in a browser Web Worker on a
    /// 2-core machine, so progress shows every few seconds.
    pub fn browser(seed: u64, total_steps: u64) -> RaceTraining {
        let mut training = RaceTraining::new(seed, total_steps);
        training.envs = 2;
        training.ppo.n_steps = 128;
        training.ppo.minibatch_size = 128;
        training.ppo.threads = 1;
        training
    }
}

/// The setups of the shipped [`TRAINING_TRACKS`] with the default planner grid (the raceline
/// of each is optimised here, once).
pub fn training_setups() -> Result<Vec<Arc<Setup>>, RlError> {
    TRAINING_TRACKS
        .iter()
        .map(|&id| {
            let track = crate::track::shipped::shipped(id)
                .ok_or_else(|| RlError::InvalidConfig(format!("training track `{id}` is not shipped")))?
                .map_err(|e| RlError::InvalidConfig(format!("training track `{id}`: {e}")))?;
            Setup::new(id, track, crate::planner::PlannerConfig::default())
                .map(Arc::new)
                .map_err(|e| RlError::InvalidConfig(format!("training track `{id}`: {e}")))
        })
        .collect()
}

/// A racing training run advanced one PPO update at a time (the browser worker's loop, which
/// must stop between updates to read pause and stop messages).
pub struct RaceSession {
    trainer: Trainer<RaceEnv>,
    training: RaceTraining,
    /// The action library as checkpoint JSON.
    library: String,
}

impl RaceSession {
    /// The envs, policy and optimiser of `training` on `setups` (the training tracks); a bad
    /// config (0 envs, steps or epochs) is an [`RlError::InvalidConfig`] naming it.
    pub fn new(setups: &[Arc<Setup>], training: &RaceTraining) -> Result<RaceSession, RlError> {
        let actions = training.env.library.len();
        let spec = training_spec(training)?;
        let policy = Policy::new(spec, actions, training.policy.clone(), training.ppo.seed)?;
        RaceSession::with_policy(setups, training, policy, library_json(training)?)
    }

    /// As [`RaceSession::new`], but the policy starts from `init`'s weights and network sizes
    /// (a fine-tune; the optimiser starts afresh, and the new checkpoint counts only this run's
    /// env steps). `init` must read the observations of `training.env.obs_version` and carry the
    /// same action library as `training`, or the error names the field and both values.
    pub fn starting_from(
        setups: &[Arc<Setup>],
        training: &RaceTraining,
        init: Checkpoint,
    ) -> Result<RaceSession, RlError> {
        init.check(&training_spec(training)?, training.env.library.len())?;
        let library = library_json(training)?;
        if init.action_library != library {
            return Err(RlError::Mismatch {
                field: "action_library".to_owned(),
                expected: library,
                found: init.action_library,
            });
        }
        RaceSession::with_policy(setups, training, init.policy, library)
    }

    /// The session of `training` on `setups` with `policy`; `library` is `training`'s action
    /// library as checkpoint JSON.
    fn with_policy(
        setups: &[Arc<Setup>],
        training: &RaceTraining,
        policy: Policy,
        library: String,
    ) -> Result<RaceSession, RlError> {
        if training.envs == 0 {
            return Err(RlError::InvalidConfig("envs is 0, must be at least 1".to_owned()));
        }
        let envs = (0..training.envs)
            .map(|_| RaceEnv::new(setups.to_vec(), training.env.clone()))
            .collect::<Result<Vec<_>, String>>()
            .map_err(RlError::InvalidConfig)?;
        let trainer = Trainer::new(envs, policy, training.ppo.clone())?;
        Ok(RaceSession { trainer, training: training.clone(), library })
    }

    /// Environment steps taken so far, summed over envs.
    pub fn env_steps(&self) -> u64 {
        self.trainer.env_steps()
    }

    /// True once `ppo.total_steps` env steps have been taken.
    pub fn done(&self) -> bool {
        self.env_steps() >= self.training.ppo.total_steps
    }

    /// One PPO update (a rollout of `envs × n_steps` env steps, then the epochs); as
    /// [`Trainer::update`], so a session gives the same policy as [`train`].
    pub fn update(&mut self) -> Result<UpdateLog, RlError> {
        self.trainer.update()
    }

    /// The policy as it is now, as checkpoint bytes (the same layout [`train`] returns).
    pub fn checkpoint_bytes(&self) -> Result<Vec<u8>, RlError> {
        Checkpoint::bytes_of(self.trainer.policy(), &self.library, Some(&self.training.ppo), self.env_steps())
    }

    /// Ends the run, returning its checkpoint.
    pub fn into_checkpoint(self) -> Checkpoint {
        let env_steps = self.trainer.env_steps();
        Checkpoint {
            policy: self.trainer.into_policy(),
            action_library: self.library,
            ppo: Some(self.training.ppo),
            env_steps,
        }
    }
}

/// The observation layout `training` reads (its `env.obs_version`).
fn training_spec(training: &RaceTraining) -> Result<ObsSpec, RlError> {
    let version = training.env.obs_version;
    race_spec(version)
        .ok_or_else(|| RlError::InvalidConfig(format!("obs_version {version} is not a racing layout")))
}

/// `training`'s action library as the JSON a checkpoint carries.
fn library_json(training: &RaceTraining) -> Result<String, RlError> {
    serde_json::to_string(&training.env.library)
        .map_err(|e| RlError::InvalidConfig(format!("action library: {e}")))
}

/// Trains on `setups` (the training tracks) and returns the checkpoint; `on_update` sees each
/// update's log line.
pub fn train(
    setups: &[Arc<Setup>],
    training: &RaceTraining,
    mut on_update: impl FnMut(&UpdateLog),
) -> Result<Checkpoint, RlError> {
    let mut session = RaceSession::new(setups, training)?;
    while !session.done() {
        let log = session.update()?;
        on_update(&log);
    }
    Ok(session.into_checkpoint())
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn a_session_saves_its_policy_mid_run_and_the_bytes_load_as_a_selector() {
        let setups = training_setups().unwrap();
        let ids: Vec<&str> = setups.iter().map(|s| s.track_id.as_str()).collect();
        assert_eq!(ids, TRAINING_TRACKS);
        // The evaluation circuits stay unseen in training.
        assert!(ids.iter().all(|id| {
            crate::track::shipped::shipped(id)
                .is_some_and(|t| !t.unwrap().source().starts_with("APPROXIMATE"))
        }));
        // Two tiny updates: what matters is the stepping and the bytes, not the learning.
        let mut training = RaceTraining::browser(5, 64);
        training.ppo.n_steps = 16;
        training.ppo.minibatch_size = 16;
        training.ppo.epochs = 1;
        let mut session = RaceSession::new(&setups, &training).unwrap();
        assert!(!session.done());
        let first = session.update().unwrap();
        assert_eq!((first.update, first.env_steps, session.env_steps()), (1, 32, 32));
        let bytes = session.checkpoint_bytes().unwrap();
        let selector = crate::rl::PolicySelector::from_bytes(&bytes, "mid-run").unwrap();
        assert_eq!(selector.library().len(), training.env.library.len());
        assert_eq!(Checkpoint::from_bytes_unchecked(&bytes).unwrap().env_steps, 32);
        session.update().unwrap();
        assert!(session.done());
        assert_eq!(session.into_checkpoint().env_steps, 64);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_session_started_from_a_checkpoint_has_its_weights_and_rejects_another_library() {
        let setups = training_setups().unwrap();
        let mut training = RaceTraining::browser(5, 32);
        training.ppo.n_steps = 16;
        training.ppo.minibatch_size = 16;
        training.ppo.epochs = 1;
        let mut first = RaceSession::new(&setups, &training).unwrap();
        first.update().unwrap();
        let trained = first.into_checkpoint();
        let weights = |c: &Checkpoint| c.policy.named_params().unwrap();
        // Another seed: fresh weights would differ, so equal ones come from the checkpoint.
        training.ppo.seed = 6;
        let bytes = trained.to_bytes().unwrap();
        let fresh = RaceSession::new(&setups, &training).unwrap().into_checkpoint();
        assert_ne!(weights(&fresh), weights(&trained));
        let tuned =
            RaceSession::starting_from(&setups, &training, Checkpoint::from_bytes_unchecked(&bytes).unwrap())
                .unwrap();
        assert_eq!(tuned.env_steps(), 0);
        assert_eq!(weights(&tuned.into_checkpoint()), weights(&trained));

        let refusal = |training: &RaceTraining| {
            let init = Checkpoint::from_bytes_unchecked(&bytes).unwrap();
            RaceSession::starting_from(&setups, training, init).err().unwrap().to_string()
        };
        training.env.library.truncate(2);
        let err = refusal(&training);
        assert!(err.contains("actions is 3 in the checkpoint, expected 2"), "{err}");
        training.env.library = RaceTraining::browser(5, 32).env.library;
        training.env.library.swap(0, 1);
        let err = refusal(&training);
        assert!(err.contains("action_library is"), "{err}");
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_session_with_no_envs_is_an_error_naming_the_field() {
        let mut training = RaceTraining::browser(5, 64);
        training.envs = 0;
        let err = RaceSession::new(&training_setups().unwrap(), &training).err().unwrap().to_string();
        assert!(err.contains("envs is 0"), "{err}");
    }
}
