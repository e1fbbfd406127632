//! The simulator: cars on a track, advanced 0.35 s per step along their plans (perfect tracking).

pub mod bench_fixture;
pub mod campaign;
mod car;
pub mod collision;
pub mod confidence;
mod digest;
pub mod evaluation;
pub mod finite;
mod lap;
pub mod link;
mod metrics;
pub mod pool;
pub mod scenario;
mod selector;
mod setup;
pub mod shard;
pub mod shield;
// Catches panics per run and needs worker threads: native only.
#[cfg(not(target_arch = "wasm32"))]
pub mod soak;
pub mod trace;
mod world;
pub mod zone;

pub use car::{Car, PredictionKind, Role};
pub use digest::Digest;
pub use lap::{LapResult, drive_lap};
pub use link::LinkError;
pub use metrics::Metrics;
pub use scenario::{EgoStart, Mode, OpponentKind, OpponentStart, Scenario};
pub use selector::WeightSelector;
pub use setup::{OPPONENT_ACCELERATION_SHARE, Setup};
pub use shard::Shard;
pub use shield::Shield;
pub use world::{
    End, Event, EventKind, MAX_STEPS, MAX_SUB_STEP_S, OVERTAKE_AHEAD_M, RESPAWN_AHEAD_M, RESPAWN_GAP_RANGE_M,
    RESPAWN_OFFSET_RANGE_M, World, spawn_offset, spawn_speed, start_braking,
};
