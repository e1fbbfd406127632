//! Opponent predictions on the planner's time grid (predict-then-plan).

use super::FrenetState;

/// An opponent's predicted Frenet positions and speeds at the planner's time points.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// Arc length along the ego's reference line at each time point, m (not wrapped).
    pub s: Vec<f64>,
    /// Lateral offset at each time point, m.
    pub n: Vec<f64>,
    /// Speed at each time point, m/s.
    pub v: Vec<f64>,
    /// Opponent length, m.
    pub length_m: f64,
    /// Opponent width, m.
    pub width_m: f64,
}

impl Prediction {
    /// The paper's prediction: constant speed along the current lateral offset.
    pub fn constant_speed(state: &FrenetState, times: &[f64], length_m: f64, width_m: f64) -> Prediction {
        let v = state.s_dot.max(0.0);
        Prediction {
            s: times.iter().map(|t| state.s + v * t).collect(),
            n: vec![state.n; times.len()],
            v: vec![v; times.len()],
            length_m,
            width_m,
        }
    }

    /// A prediction that follows the opponent's own planned states at the time points.
    pub fn from_states(states: &[FrenetState], length_m: f64, width_m: f64) -> Prediction {
        Prediction {
            s: states.iter().map(|p| p.s).collect(),
            n: states.iter().map(|p| p.n).collect(),
            v: states.iter().map(FrenetState::speed_on_straight).collect(),
            length_m,
            width_m,
        }
    }
}
