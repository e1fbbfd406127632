//! The RL behaviour selector of the paper's Section II-B. The generic core: an environment
//! trait, an actor-critic policy with separate ego / opponent / track encoders, PPO training,
//! safetensors checkpoints and CartPole as the sanity anchor. The racing part: the environment
//! over the World, its observation and reward, training on the project's tracks, and the trained
//! policy as the World's weight selector, and distilling the lookahead shield into it.

pub mod braking;
pub mod cartpole;
pub mod checkpoint;
mod clock;
pub mod distill;
pub mod env;
pub mod error;
mod fast;
pub mod gae;
mod init;
pub mod log;
pub mod loss;
pub mod observation;
pub mod policy;
pub mod ppo;
pub mod race_env;
pub mod reward;
mod rollout;
pub mod selector;
mod sorted_header;
pub mod spec;
pub mod synthetic;
pub mod training;
pub mod validation;

pub use checkpoint::Checkpoint;
pub use env::{Env, StepInfo, Transition};
pub use error::RlError;
pub use log::UpdateLog;
pub use policy::{Activation, Policy, PolicyConfig};
pub use ppo::{PpoConfig, Trainer};
pub use selector::PolicySelector;
pub use spec::ObsSpec;
