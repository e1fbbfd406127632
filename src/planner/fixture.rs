//! The standard timing situation shared by `overtake bench planner`, the criterion benchmark
//! and the wasm benchmark, so all three time the same work.

use super::{FrenetState, PlannerConfig, Prediction, ReferenceLine};
use crate::vehicle::Vehicle;

/// Where the ego starts, m.
pub const EGO_START_M: f64 = 500.0;
/// Gap to the opponent ahead, m.
pub const OPPONENT_GAP_M: f64 = 30.0;
/// The opponent's speed as a share of the ego's.
pub const OPPONENT_SPEED_SHARE: f64 = 0.8;

/// The ego on the raceline at s = 500 m at its target speed, and the constant-speed prediction
/// of a same-sized opponent 30 m ahead at 80 % of that speed.
pub fn one_opponent_ahead(
    reference: &ReferenceLine,
    vehicle: &Vehicle,
    config: &PlannerConfig,
) -> (FrenetState, Prediction) {
    let v = reference.road(EGO_START_M).v_ref;
    let ego = FrenetState { s: EGO_START_M, s_dot: v, ..FrenetState::default() };
    let opponent = FrenetState {
        s: EGO_START_M + OPPONENT_GAP_M,
        s_dot: OPPONENT_SPEED_SHARE * v,
        ..FrenetState::default()
    };
    (ego, Prediction::constant_speed(&opponent, &config.times(), vehicle.length_m, vehicle.width_m))
}
