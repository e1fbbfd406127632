//! The RL behaviour selector of the paper's Section II-B: the environment over the World, its
//! observation and reward, and (with the policy and PPO) the agent that picks a cost-weight set
//! every 0.35 s.

mod env;
pub mod observation;
pub mod race_env;
pub mod reward;
mod spec;

pub use env::{Env, StepInfo, Transition};
pub use spec::ObsSpec;
