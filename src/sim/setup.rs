//! What every scenario on one track shares: the track, both vehicles, their reference lines and
//! the planner grid. Built once (the raceline may need optimising) and shared across scenarios
//! and threads.

use super::car::PredictionKind;
use crate::planner::{PlannerConfig, ReferenceLine};
use crate::track::{Track, reference};
use crate::vehicle::Vehicle;

/// The share of the ego's acceleration limits (tyres and engine) opponents get (the paper's 90 %).
pub const OPPONENT_ACCELERATION_SHARE: f64 = 0.9;

/// Track, vehicles, reference lines and planner grid of a world.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The track's id in scenarios (a shipped id or a file stem).
    pub track_id: String,
    /// The track.
    pub track: Track,
    /// The ego's vehicle.
    pub ego_vehicle: Vehicle,
    /// The opponents' vehicle.
    pub opponent_vehicle: Vehicle,
    /// The ego's reference line: the raceline with the ego's target speed profile.
    pub ego_reference: ReferenceLine,
    /// The same raceline geometry (so every car shares one Frenet frame) with the opponents'
    /// target speed profile.
    pub opponent_reference: ReferenceLine,
    /// Sampling grid of every planning car.
    pub config: PlannerConfig,
    /// How planning cars predict the others.
    pub prediction: PredictionKind,
}

impl Setup {
    /// The setup for `track` (called `track_id` in scenarios) with the ego preset and an
    /// opponent with 90 % of its limits.
    pub fn new(track_id: &str, track: Track, config: PlannerConfig) -> Result<Setup, String> {
        let ego = Vehicle::ego_preset();
        let opponent = ego.with_acceleration_scale(OPPONENT_ACCELERATION_SHARE, "AV-21 opponent (90 %)");
        Setup::with_vehicles(track_id, track, ego, opponent, config)
    }

    /// The setup with the given vehicles.
    pub fn with_vehicles(
        track_id: &str,
        track: Track,
        ego_vehicle: Vehicle,
        opponent_vehicle: Vehicle,
        config: PlannerConfig,
    ) -> Result<Setup, String> {
        config.validate()?;
        let (offsets, _) = reference::raceline_offsets(&track, &ego_vehicle).map_err(|e| e.to_string())?;
        let ego_reference = ReferenceLine::from_offsets(&track, &ego_vehicle, &offsets);
        let opponent_reference = ReferenceLine::from_offsets(&track, &opponent_vehicle, &offsets);
        Ok(Setup {
            track_id: track_id.to_owned(),
            track,
            ego_vehicle,
            opponent_vehicle,
            ego_reference,
            opponent_reference,
            config,
            prediction: PredictionKind::default(),
        })
    }

    /// The same setup with planning cars predicting the others by `prediction`.
    pub fn with_prediction(mut self, prediction: PredictionKind) -> Setup {
        self.prediction = prediction;
        self
    }
}
