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
    /// The last cycle's candidate buffers, which the next cycle reuses (as the simulator does).
    spent: planner::Candidates,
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
        Ok(PlannerBench {
            reference,
            vehicle,
            config,
            ego,
            prediction,
            spent: planner::Candidates::default(),
        })
    }

    /// Plans once; returns the number of feasible candidates (so the work cannot be skipped).
    pub fn cycle(&mut self) -> usize {
        let request = planner::PlanRequest {
            reference: &self.reference,
            vehicle: &self.vehicle,
            config: &self.config,
            start: &self.ego,
            opponents: std::slice::from_ref(&self.prediction),
            weights: &WeightSet::NR,
            continuation: None,
        };
        let spent = std::mem::take(&mut self.spent);
        let plan = planner::plan_reusing(&request, planner::Detail::Full, spent);
        let feasible = plan.feasible();
        self.spent = plan.candidates;
        feasible
    }

    /// Candidates per cycle.
    pub fn candidates(&self) -> usize {
        self.config.candidates()
    }
}

/// A PPO fixture at the racing agent's default sizes (ego 7, opponent 4, track 6 × 32, five
/// actions) on the synthetic env, for timing one update and one batch-1 inference in wasm.
#[wasm_bindgen]
pub struct PpoBench {
    trainer: crate::rl::Trainer<crate::rl::synthetic::SyntheticEnv>,
    obs: Vec<f32>,
}

#[wasm_bindgen]
impl PpoBench {
    /// `envs` synthetic envs stepping `n_steps` each per update (other settings: PPO defaults).
    #[wasm_bindgen(constructor)]
    pub fn new(envs: usize, n_steps: usize) -> Result<PpoBench, JsError> {
        use crate::rl::synthetic::{RACING_SPEC, SyntheticEnv};
        use crate::rl::{Policy, PolicyConfig, PpoConfig, Trainer};
        let err = |e: crate::rl::RlError| JsError::new(&e.to_string());
        let policy = Policy::new(RACING_SPEC, 5, PolicyConfig::default(), 1).map_err(err)?;
        let envs = (0..envs).map(|_| SyntheticEnv::new(RACING_SPEC, 5)).collect();
        let trainer =
            Trainer::new(envs, policy, PpoConfig { n_steps, ..PpoConfig::default() }).map_err(err)?;
        let obs = (0..RACING_SPEC.len()).map(|i| ((i as f32) * 0.37).sin()).collect();
        Ok(PpoBench { trainer, obs })
    }

    /// One PPO update; returns its mean entropy (so the work cannot be skipped).
    pub fn update(&mut self) -> Result<f32, JsError> {
        self.trainer.update().map(|log| log.entropy).map_err(|e| JsError::new(&e.to_string()))
    }

    /// One batch-1 greedy action on the plain-Rust path.
    pub fn infer(&self) -> usize {
        self.trainer.policy().greedy(&self.obs)
    }
}

/// One world step in mode rl with a policy, as `benches/world.rs` times it natively:
/// the ego 10 steps into a race 30 m behind a reactive opponent on the shipped Yas Marina,
/// bare or behind the lookahead shield.
#[wasm_bindgen]
pub struct WorldBench {
    warm: crate::sim::World,
}

#[wasm_bindgen]
impl WorldBench {
    /// The situation with the policy checkpoint `policy` (the bench passes the shipped one),
    /// behind the shield over `shield_s` seconds when that is above 0 (in (0, 10]; an error
    /// names it otherwise).
    #[wasm_bindgen(constructor)]
    pub fn new(policy: &[u8], shield_s: f64) -> Result<WorldBench, JsError> {
        use std::sync::Arc;

        use crate::rl::PolicySelector;
        use crate::sim::{Mode, Setup, WeightSelector, bench_fixture, shield};
        let err = |e: String| JsError::new(&e);
        let track = crate::track::shipped::shipped("yas_marina")
            .ok_or_else(|| JsError::new("yas_marina is not shipped"))?
            .map_err(|e| JsError::new(&e.to_string()))?;
        let setup = Arc::new(Setup::new("yas_marina", track, PlannerConfig::default()).map_err(err)?);
        let policy: Arc<dyn WeightSelector> = Arc::new(
            PolicySelector::from_bytes(policy, "policy")
                .map_err(|e| JsError::new(&format!("policy: {e}")))?,
        );
        let selector = shield::shielded(policy, (shield_s > 0.0).then_some(shield_s)).map_err(err)?;
        let warm = bench_fixture::behind_reactive(setup, Mode::Rl, Some(&selector)).map_err(err)?;
        Ok(WorldBench { warm })
    }

    /// Steps a copy of the warm world once; returns the ego's arc length after it, m (so the work
    /// cannot be skipped). The copy is the caller's to time apart: see [`WorldBench::copy_only`].
    pub fn step(&self) -> f64 {
        let mut world = self.warm.clone();
        world.step();
        world.ego().state.s
    }

    /// Copies the warm world without stepping it (the part of [`WorldBench::step`] that is not
    /// the step), m as there.
    #[wasm_bindgen(js_name = copyOnly)]
    pub fn copy_only(&self) -> f64 {
        self.warm.clone().ego().state.s
    }
}
