//! Distilling the lookahead shield into the policy: the shield (`sim::shield`) knows, from
//! playing the world ahead, which of the policy's choices near a car run into it within its
//! horizon, and which set would have run clear. [`collect`] drives the policy behind the shield
//! on our own tracks and records, every step, the observation, the policy's choice and the
//! shield's; [`fit`] then trains a copy of the policy to take the shield's set where it
//! intervened and to keep its own distribution everywhere else (DAgger with the shield as the
//! expert, Ross et al. 2011), so the bare policy carries part of what the shield foresees.

mod collect;
mod fit;

pub use collect::{Collected, Sample, SetReport, collect, record};
pub use fit::{DistillConfig, EpochLog, fit};
