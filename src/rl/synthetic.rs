//! A synthetic environment of any observation spec, for timing the policy and PPO at the racing
//! sizes without the simulator: uniform random observations in [-1, 1], reward +obs[0] for
//! action 0 and −obs[0] otherwise (so there is something to learn), truncated after 200 steps.

use super::env::{Env, StepInfo, Transition};
use super::spec::ObsSpec;
use crate::rng::Rng;

/// Steps per synthetic episode.
pub const EPISODE_STEPS: usize = 200;

/// The racing agent's expected layout (ego 7, opponent 4, track 6 × 32) as a default.
pub const RACING_SPEC: ObsSpec =
    ObsSpec { version: 1, ego: 7, opponent: 4, track_channels: 6, track_points: 32 };

/// Random observations of a fixed spec with a given action count.
#[derive(Clone, Debug)]
pub struct SyntheticEnv {
    spec: ObsSpec,
    actions: usize,
    rng: Rng,
    obs: Vec<f32>,
    steps: usize,
}

impl SyntheticEnv {
    /// An env of `spec` with `actions` actions.
    pub fn new(spec: ObsSpec, actions: usize) -> SyntheticEnv {
        SyntheticEnv { spec, actions, rng: Rng::new(0), obs: Vec::new(), steps: 0 }
    }

    fn draw(&mut self) -> Vec<f32> {
        self.obs = (0..self.spec.len()).map(|_| self.rng.uniform(-1.0, 1.0) as f32).collect();
        self.obs.clone()
    }
}

impl Env for SyntheticEnv {
    fn spec(&self) -> ObsSpec {
        self.spec
    }

    fn actions(&self) -> usize {
        self.actions
    }

    fn reset(&mut self, seed: u64) -> Vec<f32> {
        self.rng = Rng::new(seed);
        self.steps = 0;
        self.draw()
    }

    fn step(&mut self, action: usize) -> Transition {
        let first = self.obs.first().copied().unwrap_or(0.0);
        let reward = if action == 0 { first } else { -first };
        self.steps += 1;
        let truncated = self.steps >= EPISODE_STEPS;
        Transition { obs: self.draw(), reward, terminated: false, truncated, info: StepInfo::default() }
    }
}
