//! Cost-weight sets: the paper's three behaviours and user-given ones.

use serde::{Deserialize, Serialize};

/// The five cost weights (w_rl, w_v, w_a, w_pr, w_c); each multiplies its cost term.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightSet {
    /// Raceline (lateral) deviation weight.
    pub raceline: f64,
    /// Speed deviation weight.
    pub velocity: f64,
    /// Acceleration-limit use weight.
    pub acceleration: f64,
    /// Opponent proximity weight.
    pub proximity: f64,
    /// Collision-risk weight.
    pub collision: f64,
}

/// Largest weight accepted from a user, so sums stay far from overflow.
pub const MAX_WEIGHT: f64 = 1e12;

impl WeightSet {
    /// Nominal Racing: safety over close overtaking.
    pub const NR: WeightSet =
        WeightSet { raceline: 50.0, velocity: 10.0, acceleration: 500.0, proximity: 1e5, collision: 1e8 };
    /// Aggressive: lower collision-related costs for proactive overtakes.
    pub const AG: WeightSet =
        WeightSet { raceline: 1.0, velocity: 10.0, acceleration: 200.0, proximity: 1e4, collision: 1.0 };
    /// Close Driving: everything low except the collision cost, for close drive-bys.
    pub const CD: WeightSet =
        WeightSet { raceline: 1.0, velocity: 1.0, acceleration: 1.0, proximity: 1.0, collision: 100.0 };

    /// The weights in the paper's order (w_rl, w_v, w_a, w_pr, w_c).
    pub fn as_array(&self) -> [f64; 5] {
        [self.raceline, self.velocity, self.acceleration, self.proximity, self.collision]
    }

    /// A set from five weights in the paper's order; each must be finite and in 0..=1e12.
    pub fn from_array(w: [f64; 5]) -> Result<WeightSet, String> {
        const NAMES: [&str; 5] = ["w_rl", "w_v", "w_a", "w_pr", "w_c"];
        for (name, v) in NAMES.iter().zip(w) {
            if !(v.is_finite() && (0.0..=MAX_WEIGHT).contains(&v)) {
                return Err(format!("weight {name} is {v}, must be within 0..=1e12"));
            }
        }
        Ok(WeightSet { raceline: w[0], velocity: w[1], acceleration: w[2], proximity: w[3], collision: w[4] })
    }

    /// The named preset: `nr`, `ag` or `cd` (any case).
    pub fn preset(name: &str) -> Option<WeightSet> {
        match name.to_ascii_lowercase().as_str() {
            "nr" => Some(WeightSet::NR),
            "ag" => Some(WeightSet::AG),
            "cd" => Some(WeightSet::CD),
            _ => None,
        }
    }
}
