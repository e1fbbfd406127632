//! A planning-cycle fixture for timing the wasm build (in Node, `scripts/bench-wasm`): the same
//! set-up as `overtake bench planner`, with the clock on the JavaScript side.

use wasm_bindgen::prelude::*;

use crate::planner::{self, FrenetState, PlannerConfig, Prediction, ReferenceLine, WeightSet, fixture};
use crate::track::Track;
use crate::vehicle::Vehicle;

/// One planning situation, ready to be planned again and again.
#[wasm_bindgen]
pub struct PlannerBench {
    reference: ReferenceLine,
    vehicle: Vehicle,
    config: PlannerConfig,
    ego: FrenetState,
    prediction: Prediction,
}

#[wasm_bindgen]
impl PlannerBench {
    /// The situation on the track `text` (any track format) with the `lateral` × `speed` grid,
    /// doubled by the relative set when `relative`.
    #[wasm_bindgen(constructor)]
    pub fn new(text: &str, lateral: usize, speed: usize, relative: bool) -> Result<PlannerBench, JsError> {
        let track = Track::parse("bench track", text).map_err(|e| JsError::new(&e.to_string()))?;
        let vehicle = Vehicle::ego_preset();
        let reference = ReferenceLine::for_track(&track, &vehicle).map_err(|e| JsError::new(&e))?;
        let config = PlannerConfig {
            lateral_samples: lateral,
            speed_samples: speed,
            relative,
            // The grid alone, as the native `bench planner` without `--pace`.
            pace: false,
            ..PlannerConfig::default()
        };
        config.validate().map_err(|e| JsError::new(&e))?;
        let (ego, prediction) = fixture::one_opponent_ahead(&reference, &vehicle, &config);
        Ok(PlannerBench { reference, vehicle, config, ego, prediction })
    }

    /// Plans once; returns the number of feasible candidates (so the work cannot be skipped).
    pub fn cycle(&self) -> usize {
        let plan = planner::plan(
            &self.reference,
            &self.vehicle,
            &self.config,
            &self.ego,
            std::slice::from_ref(&self.prediction),
            &WeightSet::NR,
        );
        plan.feasible()
    }

    /// Candidates per cycle.
    pub fn candidates(&self) -> usize {
        self.config.candidates()
    }
}
