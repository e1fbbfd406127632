//! One car, one lap from s = 0: the World with the ego alone, so a lap and a race share every
//! rule (perfect tracking, track limits at sub-steps, fallback counting).

use std::sync::Arc;

use super::scenario::{EgoStart, Mode, Scenario};
use super::{End, Setup, World};
use crate::planner::WeightSet;

/// Outcome of a single-car lap.
#[derive(Clone, Debug, PartialEq)]
pub struct LapResult {
    /// Time to cover one lap of the reference line from s = 0, s (NaN if not finished).
    pub lap_time_s: f64,
    /// Planning steps taken.
    pub steps: usize,
    /// Steps whose plan had no feasible candidate.
    pub fallback_steps: usize,
    /// Steps during which the car's footprint left the track at some sub-step.
    pub off_track_steps: usize,
    /// Whether the lap was completed.
    pub finished: bool,
}

/// Drives one lap of `setup`'s track with `weights`, starting at s = 0 on the raceline at the
/// raceline's target speed.
pub fn drive_lap(setup: &Arc<Setup>, weights: &WeightSet) -> Result<LapResult, String> {
    let scenario = Scenario {
        track: setup.track_id.clone(),
        seed: 0,
        ego: EgoStart { s_m: 0.0, n_m: 0.0, v_mps: None },
        mode: Mode::Custom(*weights),
        opponents: Vec::new(),
        respawn: false,
        distance_m: None,
    };
    let mut world = World::new(Arc::clone(setup), &scenario)?;
    world.run();
    let m = &world.metrics;
    Ok(LapResult {
        lap_time_s: m.lap_time_s.unwrap_or(f64::NAN),
        steps: m.steps,
        fallback_steps: m.fallback_steps,
        off_track_steps: m.off_track_steps,
        finished: world.end == Some(End::Distance),
    })
}
