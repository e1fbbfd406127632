//! Opponent predictions on the planner's time grid (predict-then-plan).

use super::{FrenetState, ReferenceLine};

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

    /// Speed-profile prediction: along the current lateral offset at the current speed scaled by
    /// the reference's speed profile, v(s) = v₀·v_ref(s)/v_ref(s₀) (the ratio kept within
    /// 0.5–2), so an opponent is expected to brake and accelerate where the raceline does
    /// without knowing its plan. Integrated by the midpoint rule between the time points.
    pub fn along_profile(
        state: &FrenetState,
        times: &[f64],
        reference: &ReferenceLine,
        length_m: f64,
        width_m: f64,
    ) -> Prediction {
        let v0 = state.s_dot.max(0.0);
        let share = v0 / reference.road(state.s).v_ref.max(1.0);
        let speed = |s: f64| share * reference.road(s).v_ref;
        let (mut s, mut t_prev) = (state.s, times.first().copied().unwrap_or(0.0));
        let mut out =
            Prediction { s: Vec::new(), n: vec![state.n; times.len()], v: Vec::new(), length_m, width_m };
        for &t in times {
            let dt = t - t_prev;
            if dt > 0.0 {
                let v_mid = speed(s + 0.5 * dt * speed(s).clamp(0.5 * v0, 2.0 * v0));
                s += dt * v_mid.clamp(0.5 * v0, 2.0 * v0);
            }
            t_prev = t;
            out.s.push(s);
            out.v.push(speed(s).clamp(0.5 * v0, 2.0 * v0));
        }
        out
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
