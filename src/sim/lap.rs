//! One car, one lap from s = 0: every 0.35 s it plans from the state its previous plan reached
//! (perfect tracking makes the car sit exactly on it) and advances along the chosen trajectory.

use super::SoloCar;
use crate::planner::{PLANNING_STEP_S, Plan, PlannerConfig, ReferenceLine, WeightSet};
use crate::vehicle::Vehicle;

/// Sub-steps at which the footprint is checked against the track edges, s.
const EDGE_CHECK_STEP_S: f64 = 0.05;
/// A lap not finished after this many steps is abandoned (e.g. a car that stopped).
const MAX_STEPS: usize = 4000;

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

/// Drives one lap of `reference` with `weights`, starting at s = 0 on the raceline at the
/// raceline's speed.
pub fn drive_lap(
    reference: &ReferenceLine,
    vehicle: &Vehicle,
    config: &PlannerConfig,
    weights: &WeightSet,
) -> LapResult {
    let length = reference.length();
    let mut car = SoloCar::new(reference.clone(), vehicle.clone(), *config, *weights, 0.0);
    let (mut fallback_steps, mut off_track_steps) = (0, 0);
    for step in 1..=MAX_STEPS {
        fallback_steps += usize::from(car.plan.fallback.is_some());
        off_track_steps += usize::from(leaves_track(reference, vehicle, &car.plan));
        if car.plan.state_at(PLANNING_STEP_S).s >= length {
            let t = crossing_time(&car.plan, length);
            let lap_time_s = (step - 1) as f64 * PLANNING_STEP_S + t;
            return LapResult { lap_time_s, steps: step, fallback_steps, off_track_steps, finished: true };
        }
        car.advance();
    }
    LapResult { lap_time_s: f64::NAN, steps: MAX_STEPS, fallback_steps, off_track_steps, finished: false }
}

/// Whether the footprint (half width to each side) leaves the track during the step.
fn leaves_track(reference: &ReferenceLine, vehicle: &Vehicle, plan: &Plan) -> bool {
    let sub_steps = (PLANNING_STEP_S / EDGE_CHECK_STEP_S).ceil() as usize;
    (0..=sub_steps).any(|k| {
        let st = plan.state_at(PLANNING_STEP_S * k as f64 / sub_steps as f64);
        let road = reference.road(st.s);
        let half = 0.5 * vehicle.width_m;
        st.n + half > road.w_left || st.n - half < -road.w_right
    })
}

/// The time within the step at which the chosen trajectory reaches arc length `target`, s.
fn crossing_time(plan: &Plan, target: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, PLANNING_STEP_S);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if plan.state_at(mid).s < target { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}
