//! The environment interface PPO trains on.

use super::ObsSpec;

/// How an episode ended, meaningful on its last transition.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepInfo {
    /// The episode's goal was reached.
    pub success: bool,
    /// The episode ended in a collision.
    pub collision: bool,
}

/// One environment step's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Transition {
    /// The observation after the step (the last one of the episode when it ended).
    pub obs: Vec<f32>,
    /// Reward of the step.
    pub reward: f32,
    /// The episode ended in a terminal state (no bootstrapping).
    pub terminated: bool,
    /// The episode was cut short (bootstrap from `obs`).
    pub truncated: bool,
    /// Outcome flags.
    pub info: StepInfo,
}

/// A discrete-action environment.
pub trait Env: Send {
    /// The observation's shape.
    fn spec(&self) -> ObsSpec;
    /// Number of discrete actions.
    fn actions(&self) -> usize;
    /// Starts an episode drawn from `seed`; returns the first observation.
    fn reset(&mut self, seed: u64) -> Vec<f32>;
    /// Takes `action` (an index below [`Env::actions`]).
    fn step(&mut self, action: usize) -> Transition;
}
