//! Proximal policy optimisation (Schulman et al. 2017) for discrete actions: rollouts from several
//! envs, GAE(λ), clipped surrogate, value loss, entropy bonus, Adam, minibatch epochs and global
//! gradient-norm clipping. Deterministic for a seed and independent of the rollout thread count.

use std::collections::VecDeque;

use candle_core::{Device, Tensor};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use serde::{Deserialize, Serialize};

use super::clock::now_s;
use super::env::Env;
use super::error::RlError;
use super::gae::{gae, normalize};
use super::log::UpdateLog;
use super::loss::{Batch, log_prob_entropy, ppo_loss};
use super::policy::Policy;
use super::rollout::{Episode, Worker, collect};
use crate::rng::Rng;

/// PPO hyper-parameters. The defaults are Stable-Baselines3's (the paper trains with SB3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PpoConfig {
    /// Seed of the action sampling, env resets and minibatch shuffles (default 0).
    pub seed: u64,
    /// Environment steps (over all envs) that [`Trainer::train`] runs for (default 1,000,000).
    pub total_steps: u64,
    /// Steps per env per rollout (default 2048).
    pub n_steps: usize,
    /// Samples per minibatch (default 64).
    pub minibatch_size: usize,
    /// Passes over each rollout (default 10).
    pub epochs: usize,
    /// Adam learning rate (default 3e-4).
    pub learning_rate: f64,
    /// Anneal the learning rate linearly to 0 over `total_steps` (default false).
    pub anneal_lr: bool,
    /// Discount factor γ per step (default 0.99).
    pub gamma: f32,
    /// GAE λ (default 0.95).
    pub gae_lambda: f32,
    /// Surrogate clip range ε (default 0.2).
    pub clip_range: f32,
    /// Value clip range around the rollout's values; `None` (default): unclipped value loss.
    pub clip_range_vf: Option<f32>,
    /// Normalise advantages per minibatch (default true).
    pub normalize_advantage: bool,
    /// Entropy bonus coefficient (default 0.0).
    pub ent_coef: f32,
    /// Value-loss coefficient (default 0.5).
    pub vf_coef: f32,
    /// Clip the global gradient norm to this (default 0.5).
    pub max_grad_norm: f32,
    /// Rollout threads; 0 (default): one per core, at most one per env. Results do not depend on
    /// it, so a checkpoint does not store it (its bytes must not depend on the machine).
    #[serde(skip)]
    pub threads: usize,
    /// Episodes averaged in [`UpdateLog::recent_return`] (default 100).
    pub return_window: usize,
}

impl Default for PpoConfig {
    fn default() -> Self {
        PpoConfig {
            seed: 0,
            total_steps: 1_000_000,
            n_steps: 2048,
            minibatch_size: 64,
            epochs: 10,
            learning_rate: 3e-4,
            anneal_lr: false,
            gamma: 0.99,
            gae_lambda: 0.95,
            clip_range: 0.2,
            clip_range_vf: None,
            normalize_advantage: true,
            ent_coef: 0.0,
            vf_coef: 0.5,
            max_grad_norm: 0.5,
            threads: 0,
            return_window: 100,
        }
    }
}

/// A PPO run: the envs, the policy, the optimiser state and the episode history.
pub struct Trainer<E: Env> {
    workers: Vec<Worker<E>>,
    policy: Policy,
    optimizer: AdamW,
    config: PpoConfig,
    /// Minibatch shuffling.
    rng: Rng,
    env_steps: u64,
    updates: u64,
    recent: VecDeque<f32>,
    start_s: f64,
}

impl<E: Env> Trainer<E> {
    /// A run over `envs` (which must all match the policy's spec and action count); resets each
    /// env once with a seed from its own stream of `config.seed`.
    pub fn new(envs: Vec<E>, policy: Policy, config: PpoConfig) -> Result<Trainer<E>, RlError> {
        if envs.is_empty() || config.n_steps == 0 || config.minibatch_size == 0 || config.epochs == 0 {
            return Err(RlError::InvalidConfig(
                "need at least one env, step, minibatch sample and epoch".into(),
            ));
        }
        for (i, env) in envs.iter().enumerate() {
            if env.spec() != policy.spec() || env.actions() != policy.actions() {
                return Err(RlError::InvalidConfig(format!(
                    "env {i} has spec {:?} and {} actions, the policy {:?} and {}",
                    env.spec(),
                    env.actions(),
                    policy.spec(),
                    policy.actions()
                )));
            }
        }
        let workers = envs
            .into_iter()
            .enumerate()
            .map(|(i, env)| Worker::new(env, Rng::stream(config.seed, i as u64)))
            .collect();
        let params = ParamsAdamW { lr: config.learning_rate, weight_decay: 0.0, ..ParamsAdamW::default() };
        let optimizer = AdamW::new(policy.vars(), params)?;
        let rng = Rng::stream(config.seed, u64::MAX);
        Ok(Trainer {
            workers,
            policy,
            optimizer,
            config,
            rng,
            env_steps: 0,
            updates: 0,
            recent: VecDeque::new(),
            start_s: now_s(),
        })
    }

    /// The policy being trained.
    pub fn policy(&self) -> &Policy {
        &self.policy
    }

    /// Ends the run, returning the trained policy.
    pub fn into_policy(self) -> Policy {
        self.policy
    }

    /// The hyper-parameters.
    pub fn config(&self) -> &PpoConfig {
        &self.config
    }

    /// Environment steps taken so far (all envs).
    pub fn env_steps(&self) -> u64 {
        self.env_steps
    }

    /// Updates until `config.total_steps` env steps are reached, reporting each update.
    pub fn train(&mut self, mut on_update: impl FnMut(&UpdateLog)) -> Result<(), RlError> {
        while self.env_steps < self.config.total_steps {
            let log = self.update()?;
            on_update(&log);
        }
        Ok(())
    }

    fn threads(&self) -> usize {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let wanted = if self.config.threads == 0 { cores } else { self.config.threads };
        wanted.min(self.workers.len())
    }

    /// One PPO update: a rollout of `n_steps` per env, then `epochs` passes of minibatch Adam.
    pub fn update(&mut self) -> Result<UpdateLog, RlError> {
        let c = self.config.clone();
        let threads = self.threads();
        let segments = collect(&mut self.workers, self.policy.fast(), c.n_steps, threads);
        let (n_envs, t_len, obs_len) = (segments.len(), c.n_steps, self.policy.spec().len());
        let batch = n_envs * t_len;
        self.env_steps += batch as u64;
        self.updates += 1;

        // One batched forward over the rollout's observations plus the bootstrap observations
        // (truncation finals, then each env's last): old log-probs and values in one go.
        let mut rows: Vec<f32> = Vec::with_capacity((batch + 2 * n_envs) * obs_len);
        let mut actions: Vec<u32> = Vec::with_capacity(batch);
        for s in &segments {
            rows.extend_from_slice(&s.obs);
            actions.extend_from_slice(&s.actions);
        }
        for s in &segments {
            s.final_obs.iter().for_each(|(_, o)| rows.extend_from_slice(o));
        }
        for s in &segments {
            rows.extend_from_slice(&s.last_obs);
        }
        let n_rows = rows.len() / obs_len;
        let obs_all = Tensor::from_vec(rows, (n_rows, obs_len), &Device::Cpu)?;
        let (logits, values) = self.policy.forward(&obs_all)?;
        let actions_t = Tensor::from_slice(&actions, batch, &Device::Cpu)?;
        let (old_logp, _) = log_prob_entropy(&logits.detach().narrow(0, 0, batch)?, &actions_t)?;
        let old_logp: Vec<f32> = old_logp.to_vec1()?;
        let values: Vec<f32> = values.detach().to_vec1()?;

        // GAE per env.
        let (mut adv, mut returns) = (Vec::with_capacity(batch), Vec::with_capacity(batch));
        let mut extra = batch;
        let last_base = n_rows - n_envs;
        for (e, s) in segments.iter().enumerate() {
            let v = &values[e * t_len..(e + 1) * t_len];
            let mut next: Vec<f32> =
                (0..t_len).map(|t| if t + 1 < t_len { v[t + 1] } else { values[last_base + e] }).collect();
            for (t, _) in &s.final_obs {
                next[*t] = values[extra];
                extra += 1;
            }
            let (a, r) = gae(&s.rewards, v, &next, &s.terminated, &s.done, c.gamma, c.gae_lambda);
            adv.extend(a);
            returns.extend(r);
        }
        let old_values = &values[..batch];

        let lr = if c.anneal_lr {
            let total_updates = c.total_steps.div_ceil(batch as u64).max(1);
            c.learning_rate * (1.0 - (self.updates - 1) as f64 / total_updates as f64).max(0.0)
        } else {
            c.learning_rate
        };
        self.optimizer.set_learning_rate(lr);

        let mb = c.minibatch_size.min(batch);
        let mut stats = [0.0f64; 5];
        let mut n_mb = 0usize;
        // Mean total loss of each epoch's minibatches: the first epoch sees the rollout's
        // policy, the last one the policy after fitting it, so the fall between them shows
        // that the update learns from its batch.
        let (mut first_loss, mut last_loss) = (None, 0.0f32);
        let mut order: Vec<usize> = (0..batch).collect();
        let obs_flat: Vec<f32> = segments.iter().flat_map(|s| s.obs.iter().copied()).collect();
        for _ in 0..c.epochs {
            shuffle(&mut order, &mut self.rng);
            let (mut epoch_sum, mut epoch_mb) = (0.0f64, 0usize);
            for idx in order.chunks(mb) {
                let k = idx.len();
                let mut o = Vec::with_capacity(k * obs_len);
                idx.iter().for_each(|&i| o.extend_from_slice(&obs_flat[i * obs_len..(i + 1) * obs_len]));
                let pick = |xs: &[f32]| idx.iter().map(|&i| xs[i]).collect::<Vec<f32>>();
                let mut a = pick(&adv);
                if c.normalize_advantage {
                    normalize(&mut a);
                }
                let dev = &Device::Cpu;
                let (logits, value) = self.policy.forward(&Tensor::from_vec(o, (k, obs_len), dev)?)?;
                let acts: Vec<u32> = idx.iter().map(|&i| actions[i]).collect();
                let parts = ppo_loss(
                    &Batch {
                        logits: &logits,
                        value: &value,
                        actions: &Tensor::from_vec(acts, k, dev)?,
                        old_logp: &Tensor::from_vec(pick(&old_logp), k, dev)?,
                        old_value: &Tensor::from_vec(pick(old_values), k, dev)?,
                        adv: &Tensor::from_vec(a, k, dev)?,
                        returns: &Tensor::from_vec(pick(&returns), k, dev)?,
                    },
                    c.clip_range,
                    c.clip_range_vf,
                    c.vf_coef,
                    c.ent_coef,
                )?;
                epoch_sum += f64::from(parts.total.to_scalar::<f32>()?);
                epoch_mb += 1;
                let mut grads = parts.total.backward()?;
                clip_grad_norm(&mut grads, &self.policy.vars(), c.max_grad_norm)?;
                self.optimizer.step(&grads)?;
                for (s, v) in stats.iter_mut().zip([
                    parts.policy,
                    parts.value,
                    parts.entropy,
                    parts.approx_kl,
                    parts.clip_fraction,
                ]) {
                    *s += v as f64;
                }
                n_mb += 1;
            }
            last_loss = (epoch_sum / epoch_mb.max(1) as f64) as f32;
            first_loss.get_or_insert(last_loss);
        }
        self.policy.refresh()?;

        let episodes: Vec<Episode> = segments.iter().flat_map(|s| s.episodes.iter().copied()).collect();
        for ep in &episodes {
            self.recent.push_back(ep.ret);
            if self.recent.len() > c.return_window.max(1) {
                self.recent.pop_front();
            }
        }
        let mean = |f: &dyn Fn(&Episode) -> f32| {
            (!episodes.is_empty()).then(|| episodes.iter().map(f).sum::<f32>() / episodes.len() as f32)
        };
        let m = |i: usize| (stats[i] / n_mb as f64) as f32;
        Ok(UpdateLog {
            update: self.updates,
            env_steps: self.env_steps,
            episodes: episodes.len(),
            mean_return: mean(&|e| e.ret),
            recent_return: (!self.recent.is_empty())
                .then(|| self.recent.iter().sum::<f32>() / self.recent.len() as f32),
            mean_length: mean(&|e| e.len as f32),
            success_rate: mean(&|e| f32::from(u8::from(e.success))),
            collision_rate: mean(&|e| f32::from(u8::from(e.collision))),
            shield_rate: segments.iter().map(|s| s.shielded).sum::<usize>() as f32 / batch as f32,
            policy_loss: m(0),
            value_loss: m(1),
            entropy: m(2),
            approx_kl: m(3),
            clip_fraction: m(4),
            loss_first_epoch: first_loss.unwrap_or(0.0),
            loss_last_epoch: last_loss,
            learning_rate: lr,
            wall_s: now_s() - self.start_s,
        })
    }
}

/// Fisher–Yates shuffle with the project RNG.
pub(crate) fn shuffle(xs: &mut [usize], rng: &mut Rng) {
    for i in (1..xs.len()).rev() {
        let j = rng.below(i as u64 + 1) as usize;
        xs.swap(i, j);
    }
}

/// Scales every gradient by `max_norm / ‖g‖` when the global norm over all of them exceeds it.
pub(crate) fn clip_grad_norm(
    grads: &mut candle_core::backprop::GradStore,
    vars: &[candle_core::Var],
    max_norm: f32,
) -> Result<f32, RlError> {
    let mut sq = 0.0f64;
    for v in vars {
        if let Some(g) = grads.get(v.as_tensor()) {
            sq += g.sqr()?.sum_all()?.to_scalar::<f32>()? as f64;
        }
    }
    let norm = sq.sqrt() as f32;
    if norm > max_norm && norm.is_finite() {
        let scale = (max_norm / (norm + 1e-6)) as f64;
        for v in vars {
            if let Some(g) = grads.remove(v.as_tensor()) {
                grads.insert(v.as_tensor(), (g * scale)?);
            }
        }
    }
    Ok(norm)
}

/// The hyper-parameters the CartPole sanity check uses (RL Baselines3 Zoo's tuned CartPole-v1
/// PPO, with 8 envs): 100,000 steps, rollouts of 32 steps per env, minibatches of 256,
/// 20 epochs, γ 0.98, λ 0.8, learning rate 1e-3 annealed to 0.
pub fn cartpole_config(seed: u64) -> PpoConfig {
    PpoConfig {
        seed,
        total_steps: 100_000,
        n_steps: 32,
        minibatch_size: 256,
        epochs: 20,
        learning_rate: 1e-3,
        anneal_lr: true,
        gamma: 0.98,
        gae_lambda: 0.8,
        return_window: 20,
        ..PpoConfig::default()
    }
}

/// The network the CartPole sanity check uses: the ego MLP 64-64 and 64-wide heads, tanh.
pub fn cartpole_policy_config() -> super::policy::PolicyConfig {
    super::policy::PolicyConfig {
        head_hidden: vec![64],
        activation: super::policy::Activation::Tanh,
        ..super::policy::PolicyConfig::default()
    }
}
