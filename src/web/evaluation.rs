//! The Table I campaign in the browser: the wasm-bindgen face of [`Evaluation`] that the
//! page's evaluation worker runs one scenario per call, so it can report "scenario i of N".

use std::sync::Arc;

use wasm_bindgen::prelude::*;

use super::training::whole;
use crate::planner::PlannerConfig;
use crate::rl::PolicySelector;
use crate::sim::campaign::CampaignSpec;
use crate::sim::evaluation::{Evaluation, MAX_SCENARIOS};
use crate::sim::{Mode, OpponentKind, Setup, WeightSelector};
use crate::track::shipped;

/// A campaign on one shipped track.
#[wasm_bindgen(js_name = Evaluation)]
pub struct WebEvaluation {
    evaluation: Evaluation,
}

#[wasm_bindgen(js_class = Evaluation)]
impl WebEvaluation {
    /// A campaign of `scenarios` per mode (1..=1000) from `seed` on the shipped track `track`
    /// (its id, e.g. `oval`) against `opponent` (`reactive` or `raceline`) for the
    /// comma-separated `modes` (`nr`, `ag`, `cd`, `rl`); `policy` (checkpoint bytes, may be
    /// empty without `rl`) chooses the weights in mode `rl`. Errors name the field and value.
    #[wasm_bindgen(constructor)]
    pub fn new(
        track: &str,
        scenarios: f64,
        seed: f64,
        opponent: &str,
        modes: &str,
        policy: &[u8],
        policy_name: &str,
    ) -> Result<WebEvaluation, JsError> {
        let scenarios = whole(scenarios, "scenarios", 1, MAX_SCENARIOS as u64)? as usize;
        let seed = whole(seed, "seed", 0, u64::from(u32::MAX))?;
        let opponent = OpponentKind::from_name(opponent).ok_or_else(|| {
            JsError::new(&format!("opponent is `{opponent}`, must be reactive or raceline"))
        })?;
        let modes = modes
            .split(',')
            .filter(|m| !m.trim().is_empty())
            .map(|m| {
                Mode::preset(m.trim())
                    .ok_or_else(|| JsError::new(&format!("modes entry `{m}` must be nr, ag, cd or rl")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let selector: Option<Arc<dyn WeightSelector>> = if modes.contains(&Mode::Rl) {
            let selector = PolicySelector::from_bytes(policy, policy_name)
                .map_err(|e| JsError::new(&format!("policy {policy_name}: {e}")))?;
            Some(Arc::new(selector))
        } else {
            None
        };
        let parsed = shipped::shipped(track).ok_or_else(|| {
            JsError::new(&format!("track `{track}` is not a shipped track ({})", shipped::shipped_ids()))
        })?;
        let parsed = parsed.map_err(|e| JsError::new(&format!("track `{track}`: {e}")))?;
        let setup = Setup::new(track, parsed, PlannerConfig::default())
            .map_err(|e| JsError::new(&format!("track `{track}`: {e}")))?;
        let spec = CampaignSpec { scenarios, seed, opponent, modes, threads: 1 };
        let evaluation = Evaluation::new(Arc::new(setup), spec, selector).map_err(|e| JsError::new(&e))?;
        Ok(WebEvaluation { evaluation })
    }

    /// Runs the next scenario; false when none was left.
    #[wasm_bindgen(js_name = runNext)]
    pub fn run_next(&mut self) -> Result<bool, JsError> {
        self.evaluation.run_next().map_err(|e| JsError::new(&e))
    }

    /// Scenarios run so far.
    pub fn done(&self) -> usize {
        self.evaluation.done()
    }

    /// Scenarios in all (modes × scenarios per mode).
    pub fn total(&self) -> usize {
        self.evaluation.total()
    }

    /// The rows of the finished modes as a JSON array, the fields of `overtake campaign --json`.
    pub fn rows(&self) -> String {
        // Rows are numbers, strings and options: they always serialise.
        serde_json::to_string(&self.evaluation.rows()).unwrap_or_default()
    }
}
