//! The environment interface PPO trains against (CartPole here, the racing scenario elsewhere).

use super::spec::ObsSpec;

/// Episode outcome flags; meaningful on the step that ends an episode (terminated or truncated).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepInfo {
    /// The episode reached its goal (e.g. an overtake completed with a safe gap).
    pub success: bool,
    /// The episode ended in a collision.
    pub collision: bool,
    /// This step's chosen action was replaced by a training shield (meaningful every step; the
    /// racing environment's [`super::race_env::TrainingShield`], false elsewhere).
    pub shielded: bool,
}

/// What one environment step returns.
#[derive(Clone, Debug, PartialEq)]
pub struct Transition {
    /// The observation after the step, laid out as the env's [`ObsSpec`] says. On the last step
    /// of an episode this is the final observation (truncation bootstraps its value).
    pub obs: Vec<f32>,
    /// The step's reward.
    pub reward: f32,
    /// The episode ended in a terminal state: its value is zero, nothing is bootstrapped.
    pub terminated: bool,
    /// The episode was cut short (time limit): the final state's value is bootstrapped.
    pub truncated: bool,
    /// Outcome flags of the episode.
    pub info: StepInfo,
}

impl Transition {
    /// The episode is over (terminated or truncated); the trainer resets the env.
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}

/// A discrete-action environment. `Send` so rollouts can run one env per thread.
pub trait Env: Send {
    /// The observation layout (the same for every step and episode).
    fn spec(&self) -> ObsSpec;
    /// The number of discrete actions (e.g. cost-weight sets in the library).
    fn actions(&self) -> usize;
    /// Starts a new episode whose randomness is fixed by `seed`; returns the first observation.
    fn reset(&mut self, seed: u64) -> Vec<f32>;
    /// Applies `action` (< [`Env::actions`]) and advances one step.
    fn step(&mut self, action: usize) -> Transition;
}
