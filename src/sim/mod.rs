//! The simulator. So far: one car driving laps alone with perfect tracking of its plans.

mod lap;

pub use lap::{LapResult, drive_lap};
