//! The simulator. So far: one car driving laps alone with perfect tracking of its plans.

mod lap;
mod solo;

pub use lap::{LapResult, drive_lap};
pub use solo::SoloCar;
