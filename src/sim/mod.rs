//! The simulator: cars on a track, advanced 0.35 s per step along their plans (perfect tracking).

mod lap;
pub mod link;
pub mod scenario;
mod solo;

pub use lap::{LapResult, drive_lap};
pub use link::LinkError;
pub use scenario::{EgoStart, Mode, OpponentKind, OpponentStart, Scenario};
pub use solo::SoloCar;
