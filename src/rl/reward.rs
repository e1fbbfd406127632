//! The reward of the paper's Table II, term by term, with every weight in [`RewardConfig`].
//!
//! Dense terms per 0.35 s step (Δ = s_ego − s_opp of the tracked opponent, wrapped):
//! - progress `w_p · (s_t − s_{t−1}) / 30 m` (about 1 per step at full speed);
//! - velocity `−w_v · |v_target(s) − v| / 10 m/s`, v_target the ego's raceline speed profile;
//! - lateral `−w_lat · (n / 5 m)²`, off inside the interaction zone (the car must leave the
//!   raceline to pass);
//! - gap `w_gap · (Δ_t − Δ_{t−1}) / 10 m`, inside the zone. The paper writes −(s_ego − s_opp);
//!   taken literally as a level it rewards staying behind, and any level term rewards dropping
//!   out of the zone backwards (where it is 0). Its change does neither: it pays for every metre
//!   gained on the car ahead and charges for every metre lost, and sums to the net gain;
//! - closeness `−w_col · D_lat`, inside the zone: D_lat = 1 − |Δn| / 3.5 m (0 beyond) while the
//!   cars overlap longitudinally within 8 m, the paper's lateral-distance collision penalty.
//!
//! Sparse: `+C` on success (the ego 15 m ahead of the opponent: the overtake done with a gap),
//! `−F` on failure (a collision or the ego off the track, which ends the episode). A step on
//! which the planner had no valid trajectory costs `fallback` but does not end the episode:
//! the planner's least-violating fallback keeps the car on its way, and ending the episode
//! would punish the agent for sampling gaps that no weight set avoids.

use serde::{Deserialize, Serialize};

use crate::sim::World;
use crate::sim::zone::in_zone;

/// Weights and constants of the reward.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RewardConfig {
    /// Progress weight w_p.
    pub progress: f64,
    /// Velocity-deviation weight w_v.
    pub velocity: f64,
    /// Lateral-deviation weight w_lat.
    pub lateral: f64,
    /// Gap weight w_gap.
    pub gap: f64,
    /// Closeness (collision) weight w_col.
    pub closeness: f64,
    /// Sparse reward C of a success.
    pub outcome: f64,
    /// Sparse penalty of a failure (collision, off track); larger than C, since the paper's aim
    /// is no collision at all.
    pub failure: f64,
    /// Cost of a step without a valid trajectory.
    pub fallback: f64,
}

impl Default for RewardConfig {
    fn default() -> RewardConfig {
        // Episode returns of a few units: at ten times these, returns of 50-80 made the value
        // loss (about 250) swamp the policy's gradient in the shared encoders, and training
        // drifted into collisions.
        RewardConfig {
            progress: 0.1,
            velocity: 0.02,
            lateral: 0.005,
            gap: 0.1,
            closeness: 0.3,
            outcome: 1.0,
            failure: 5.0,
            fallback: 0.1,
        }
    }
}

/// Progress scale: metres per step at about 86 m/s, m.
const PROGRESS_SCALE_M: f64 = 30.0;
/// Velocity-deviation scale, m/s.
const VELOCITY_SCALE_MPS: f64 = 10.0;
/// Lateral-deviation scale, m.
const LATERAL_SCALE_M: f64 = 5.0;
/// Gap-change scale, m.
const GAP_SCALE_M: f64 = 10.0;
/// Lateral distance below which closeness counts, m.
const CLOSE_LATERAL_M: f64 = 3.5;
/// Longitudinal distance within which closeness counts, m.
const CLOSE_LONGITUDINAL_M: f64 = 8.0;

/// How an episode step ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Still going.
    Running,
    /// Overtake done with a gap.
    Success,
    /// Collision or off track.
    Failure,
}

/// What the reward needs from the step before.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snapshot {
    /// Distance the ego had covered, m.
    pub progress_m: f64,
    /// The tracked opponent's id and Δ = s_ego − s_opp, m.
    pub opponent: Option<(u32, f64)>,
}

/// The reward's terms for one step (already weighted).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RewardTerms {
    /// Progress.
    pub progress: f64,
    /// Velocity deviation (≤ 0).
    pub velocity: f64,
    /// Lateral deviation (≤ 0).
    pub lateral: f64,
    /// Gap change.
    pub gap: f64,
    /// Closeness (≤ 0).
    pub closeness: f64,
    /// Fallback step (≤ 0).
    pub fallback: f64,
    /// Sparse outcome.
    pub outcome: f64,
}

impl RewardTerms {
    /// Sum of the terms.
    pub fn total(&self) -> f64 {
        self.progress
            + self.velocity
            + self.lateral
            + self.gap
            + self.closeness
            + self.fallback
            + self.outcome
    }
}

/// Δ = s_ego − s_opp of car `id` (wrapped into half a lap), if it is still in the world.
pub fn ego_minus(world: &World, id: u32) -> Option<f64> {
    let line = world.setup().ego_reference.line();
    let ego_s = world.ego().state.s;
    world.cars.iter().skip(1).find(|c| c.id == id).map(|c| line.delta_s(c.state.s, ego_s))
}

/// The snapshot of `world` for the next step's reward, tracking opponent `opponent`.
pub fn snapshot(world: &World, opponent: Option<u32>) -> Snapshot {
    Snapshot {
        progress_m: world.ego_progress_m(),
        opponent: opponent.and_then(|id| ego_minus(world, id).map(|d| (id, d))),
    }
}

/// The reward for the step from `before` to `world`; `fallback` says whether the step's plan
/// was a fallback.
pub fn reward(
    config: &RewardConfig,
    before: &Snapshot,
    world: &World,
    fallback: bool,
    outcome: Outcome,
) -> RewardTerms {
    let ego = &world.ego().state;
    let reference = &world.setup().ego_reference;
    let kappa = reference.line().at(ego.s).kappa;
    let v = ego.speed(kappa);
    let v_target = reference.profile().v_at(ego.s);
    let mut terms = RewardTerms {
        progress: config.progress * (world.ego_progress_m() - before.progress_m) / PROGRESS_SCALE_M,
        velocity: -config.velocity * (v_target - v).abs() / VELOCITY_SCALE_MPS,
        fallback: if fallback { -config.fallback } else { 0.0 },
        outcome: match outcome {
            Outcome::Running => 0.0,
            Outcome::Success => config.outcome,
            Outcome::Failure => -config.failure,
        },
        ..RewardTerms::default()
    };
    let now = before.opponent.and_then(|(id, was)| ego_minus(world, id).map(|d| (id, was, d)));
    let zone = now.is_some_and(|(_, was, d)| in_zone(d) || in_zone(was));
    if zone {
        let (id, was, d) = now.expect("zone implies an opponent");
        terms.gap = config.gap * (d - was) / GAP_SCALE_M;
        if let Some(o) = world.cars.iter().find(|c| c.id == id) {
            let dn = (o.state.n - ego.n).abs();
            if d.abs() <= CLOSE_LONGITUDINAL_M {
                terms.closeness = -config.closeness * (1.0 - dn / CLOSE_LATERAL_M).max(0.0);
            }
        }
    } else {
        let n = ego.n / LATERAL_SCALE_M;
        terms.lateral = -config.lateral * n * n;
    }
    terms
}
