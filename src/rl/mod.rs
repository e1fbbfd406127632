//! The generic reinforcement-learning core: an environment trait, an actor-critic policy with
//! separate ego / opponent / track encoders, PPO training, safetensors checkpoints and CartPole as
//! the sanity anchor. Nothing here knows about racing; the racing environment implements [`Env`].

pub mod cartpole;
pub mod checkpoint;
mod clock;
pub mod env;
pub mod error;
mod fast;
pub mod gae;
mod init;
pub mod log;
pub mod loss;
pub mod policy;
pub mod ppo;
mod rollout;
pub mod spec;
pub mod synthetic;

pub use checkpoint::Checkpoint;
pub use env::{Env, StepInfo, Transition};
pub use error::RlError;
pub use log::UpdateLog;
pub use policy::{Activation, Policy, PolicyConfig};
pub use ppo::{PpoConfig, Trainer};
pub use spec::ObsSpec;
