//! Results that outlive one process: a [`Plan`] of jobs (campaign scenarios and single-car laps),
//! the [`Record`] of each job, shard [`Part`]s that [`merge`] back into the single run's outcome
//! list, and the paper-beside-ours tables of `overtake reproduce` ([`render`]).
//!
//! A single run and any sharding of it produce the same records in the same job order, so every
//! table made from them is the same too.

pub mod paper;
mod part;
mod plan;
mod record;
pub mod render;
mod reproduce;
mod run;
mod runtime;

pub use part::{Merged, PART_FORMAT, PART_VERSION, Part, merge};
pub use plan::{Block, Job, Plan, RL_SHIELD, Work, plan_mode};
pub use record::Record;
pub use reproduce::{ReproduceCounts, reproduce_plan};
pub use run::{run, run_with_progress};
pub use runtime::{PlannerTiming, PolicyTiming, Runtime};
