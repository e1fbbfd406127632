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
    /// |sin χ| of the opponent's heading χ to the reference line at each time point (empty: 0,
    /// heading along the line). Turned by χ, a car reaches ½w·cos χ + ½l·|sin χ| across the
    /// line and ½l·cos χ + ½w·|sin χ| along it: at χ = 10° that is 0.4 m farther across than
    /// its half width, which a check with the half width alone misses.
    pub sin_heading: Vec<f64>,
    /// How far short of `s` the car may be at each time point, m (≥ 0; empty: nowhere): the
    /// room a planner leaves for it braking harder than predicted
    /// (see [`Prediction::with_braking_slack`]).
    pub s_slack: Vec<f64>,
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
            sin_heading: Vec::new(),
            s_slack: Vec::new(),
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
        let mut out = Prediction {
            s: Vec::new(),
            n: vec![state.n; times.len()],
            v: Vec::new(),
            length_m,
            width_m,
            sin_heading: Vec::new(),
            s_slack: Vec::new(),
        };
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

    /// A prediction that follows the opponent's own planned states at the time points, turned
    /// by their headings to the line (tan χ = ṅ/ṡ: the line taken as straight across the car,
    /// as for its speed).
    pub fn from_states(states: &[FrenetState], length_m: f64, width_m: f64) -> Prediction {
        Prediction {
            s: states.iter().map(|p| p.s).collect(),
            n: states.iter().map(|p| p.n).collect(),
            v: states.iter().map(FrenetState::speed_on_straight).collect(),
            length_m,
            width_m,
            sin_heading: states.iter().map(sin_heading).collect(),
            s_slack: Vec::new(),
        }
    }

    /// The same prediction with room for the car to brake `decel_mps2` (m/s²) harder than
    /// predicted from now on: at time `t` (s, the entries of `times`) it may be up to
    /// ½·decel·t² short of its predicted arc length, but never behind where it is now. A planner
    /// behind it then counts as overlap a gap that such braking would close. 0 leaves it as is.
    pub fn with_braking_slack(mut self, times: &[f64], decel_mps2: f64) -> Prediction {
        if decel_mps2 > 0.0 {
            let s0 = self.s.first().copied().unwrap_or(0.0);
            self.s_slack = times
                .iter()
                .zip(&self.s)
                .map(|(&t, &s)| (0.5 * decel_mps2 * t * t).min((s - s0).max(0.0)))
                .collect();
        }
        self
    }

    /// Half the car's extent across the line at time point `k`, turned by its heading, m.
    pub fn half_across_at(&self, k: usize) -> f64 {
        let (sin, cos) = self.heading_at(k);
        0.5 * self.width_m * cos + 0.5 * self.length_m * sin
    }

    /// Half the car's extent along the line at time point `k`, turned by its heading, m.
    pub fn half_along_at(&self, k: usize) -> f64 {
        let (sin, cos) = self.heading_at(k);
        0.5 * self.length_m * cos + 0.5 * self.width_m * sin
    }

    /// (|sin χ|, cos χ) at time point `k`.
    fn heading_at(&self, k: usize) -> (f64, f64) {
        let sin = self.sin_heading.get(k).copied().unwrap_or(0.0).clamp(0.0, 1.0);
        (sin, (1.0 - sin * sin).sqrt())
    }

    /// The slack at time point `k`, m (0 where none is set).
    pub fn slack_at(&self, k: usize) -> f64 {
        self.s_slack.get(k).copied().unwrap_or(0.0)
    }
}

/// |sin χ| of the heading of a car in `state` to the line, tan χ = ṅ/ṡ (0 when it is not moving).
fn sin_heading(state: &FrenetState) -> f64 {
    let h = libm::hypot(state.s_dot, state.n_dot);
    if h > 0.0 && h.is_finite() { state.n_dot.abs() / h } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ahead(s_dot: f64) -> (Vec<f64>, Prediction) {
        let times: Vec<f64> = (0..7).map(|k| 0.5 * k as f64).collect();
        let state = FrenetState { s: 200.0, s_dot, ..FrenetState::default() };
        let prediction = Prediction::constant_speed(&state, &times, 4.9, 1.93);
        (times, prediction)
    }

    #[test]
    fn braking_slack_is_half_a_t_squared_up_to_the_distance_travelled() {
        let (times, plain) = ahead(30.0);
        let slack = plain.clone().with_braking_slack(&times, 4.0);
        // ½·4·t² at t = 0, 0.5, …, 3 s: well inside the 30 m/s car's travel.
        assert_eq!(slack.s_slack, vec![0.0, 0.5, 2.0, 4.5, 8.0, 12.5, 18.0]);
        assert_eq!((slack.s.clone(), slack.n.clone(), slack.v.clone()), (plain.s.clone(), plain.n, plain.v));
        assert_eq!(slack.slack_at(3), 4.5);
        // A car at 2 m/s can fall no farther back than where it is now.
        let (times, slow) = ahead(2.0);
        let slack = slow.with_braking_slack(&times, 4.0);
        assert_eq!(slack.s_slack, vec![0.0, 0.5, 2.0, 3.0, 4.0, 5.0, 6.0]);
    }

    #[test]
    fn no_braking_slack_leaves_the_prediction_as_it_was() {
        let (times, plain) = ahead(30.0);
        let same = plain.clone().with_braking_slack(&times, 0.0);
        assert_eq!(same, plain);
        assert!(same.s_slack.is_empty());
        assert_eq!(same.slack_at(5), 0.0);
    }
}
