//! The Table I campaign in the browser: the wasm-bindgen face of [`Evaluation`] that the
//! page's evaluation worker runs one scenario per call, so it can report "scenario i of N".

use std::sync::Arc;

use wasm_bindgen::prelude::*;

use super::training::whole;
use crate::planner::PlannerConfig;
use crate::rl::PolicySelector;
use crate::sim::campaign::CampaignSpec;
use crate::sim::evaluation::{Evaluation, MAX_SCENARIOS};
use crate::sim::{Mode, OpponentKind, Setup, WeightSelector, shield};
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
    /// empty without `rl`) chooses the weights in mode `rl`, behind the lookahead shield over
    /// `shield_s` seconds when that is given and not 0 (in (0, 10], mode `rl` only; as
    /// `overtake campaign --shield`). Errors name the field and value.
    #[wasm_bindgen(constructor)]
    #[allow(clippy::too_many_arguments)] // one per field of the worker's message, as JS passes them
    pub fn new(
        track: &str,
        scenarios: f64,
        seed: f64,
        opponent: &str,
        modes: &str,
        policy: &[u8],
        policy_name: &str,
        shield_s: Option<f64>,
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
        let shield_s = shield_s.filter(|&s| s != 0.0);
        let with_rl = modes.contains(&Mode::Rl);
        if let (Some(seconds), false) = (shield_s, with_rl) {
            return Err(JsError::new(&format!(
                "shield is {seconds} but modes has no rl, the only mode it shields"
            )));
        }
        let selector: Option<Arc<dyn WeightSelector>> = if with_rl {
            let policy = PolicySelector::from_bytes(policy, policy_name)
                .map_err(|e| JsError::new(&format!("policy {policy_name}: {e}")))?;
            let shielded = shield::shielded(Arc::new(policy), shield_s);
            Some(
                shielded
                    .map_err(|e| JsError::new(&format!("shield is {}: {e}", shield_s.unwrap_or_default())))?,
            )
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

    /// The name of the selector mode rl runs with: the policy's file name, with ` + shield S s`
    /// behind the shield; "" without mode rl.
    #[wasm_bindgen(js_name = selectorName)]
    pub fn selector_name(&self) -> String {
        self.evaluation.selector_name().unwrap_or_default().to_owned()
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{Shield, campaign};
    use wasm_bindgen_test::wasm_bindgen_test;

    const SHIPPED: &[u8] = include_bytes!("../../www/policies/overtake-rl.safetensors");

    fn message(e: JsError) -> String {
        String::from(js_sys::Error::from(JsValue::from(e)).message())
    }

    fn new(track: &str, n: f64, opponent: &str, modes: &str, policy: &[u8]) -> Result<WebEvaluation, String> {
        WebEvaluation::new(track, n, 1.0, opponent, modes, policy, "p.safetensors", None).map_err(message)
    }

    /// The JSON rows of one oval scenario per mode in `modes` against `opponent`, run natively by
    /// `campaign::run_with` with `selector`: what the wasm face must give.
    fn native_rows(opponent: OpponentKind, modes: Vec<Mode>, selector: Arc<dyn WeightSelector>) -> String {
        let track = shipped::shipped("oval").unwrap().unwrap();
        let setup = Arc::new(Setup::new("oval", track, PlannerConfig::default()).unwrap());
        let spec = CampaignSpec { scenarios: 1, seed: 1, opponent, modes, threads: 1 };
        let outcomes = campaign::run_with(&setup, &spec, Some(&selector)).unwrap();
        let rows: Vec<_> = spec.modes.iter().zip(&outcomes).map(|(m, o)| campaign::row(m, o)).collect();
        serde_json::to_string(&rows).unwrap()
    }

    #[wasm_bindgen_test]
    fn bad_input_is_an_error_naming_the_field_and_value() {
        for (args, expected) in [
            (
                ("oval", 0.0, "reactive", "nr", &b""[..]),
                "scenarios is 0, must be a whole number within 1..=1000",
            ),
            (("oval", 2.5, "reactive", "nr", &b""[..]), "scenarios is 2.5"),
            (("oval", 2.0, "nobody", "nr", &b""[..]), "opponent is `nobody`"),
            (("oval", 2.0, "reactive", "nr,xx", &b""[..]), "modes entry `xx`"),
            (("oval", 2.0, "reactive", "", &b""[..]), "modes is empty"),
            (("oval", 2.0, "reactive", "rl", &b"junk"[..]), "policy p.safetensors: corrupt checkpoint"),
            (("nowhere", 2.0, "reactive", "nr", &b""[..]), "track `nowhere` is not a shipped track"),
        ] {
            let (track, n, opponent, modes, policy) = args;
            let err = new(track, n, opponent, modes, policy).err().unwrap();
            assert!(err.starts_with(expected), "{err}");
        }
        for (shield_s, modes, expected) in [
            (12.0, "rl", "shield is 12: shield horizon 12 s must be in (0, 10]"),
            (-1.0, "rl", "shield is -1: shield horizon -1 s must be in (0, 10]"),
            (f64::NAN, "rl", "shield is NaN: shield horizon NaN s must be in (0, 10]"),
            (4.0, "nr,cd", "shield is 4 but modes has no rl"),
        ] {
            let made = WebEvaluation::new("oval", 1.0, 1.0, "raceline", modes, SHIPPED, "p", Some(shield_s));
            let err = made.map(|_| ()).map_err(message).unwrap_err();
            assert!(err.starts_with(expected), "{err}");
        }
    }

    #[wasm_bindgen_test]
    fn a_shielded_evaluation_gives_the_shielded_campaign_rows() {
        let mut evaluation = WebEvaluation::new("oval", 1.0, 1.0, "reactive", "rl", SHIPPED, "p", Some(4.0))
            .map_err(message)
            .unwrap();
        assert_eq!(evaluation.selector_name(), "p + shield 4 s");
        while evaluation.run_next().unwrap() {}
        let policy: Arc<dyn WeightSelector> = Arc::new(PolicySelector::from_bytes(SHIPPED, "p").unwrap());
        let shielded: Arc<dyn WeightSelector> = Arc::new(Shield::new(Arc::clone(&policy), 4.0).unwrap());
        assert_eq!(evaluation.rows(), native_rows(OpponentKind::Reactive, vec![Mode::Rl], shielded));
        // 0 is off, as in `Sandbox.setShield`: the bare policy's rows.
        let mut bare = WebEvaluation::new("oval", 1.0, 1.0, "reactive", "rl", SHIPPED, "p", Some(0.0))
            .map_err(message)
            .unwrap();
        assert_eq!(bare.selector_name(), "p");
        while bare.run_next().unwrap() {}
        assert_eq!(bare.rows(), native_rows(OpponentKind::Reactive, vec![Mode::Rl], policy));
    }

    #[wasm_bindgen_test]
    fn the_rows_are_the_campaign_rows_as_json() {
        let mut evaluation = new("oval", 1.0, "raceline", "nr,rl", SHIPPED).unwrap();
        assert_eq!((evaluation.done(), evaluation.total()), (0, 2));
        assert_eq!(evaluation.selector_name(), "p.safetensors");
        while evaluation.run_next().unwrap() {}
        let selector: Arc<dyn WeightSelector> = Arc::new(PolicySelector::from_bytes(SHIPPED, "p").unwrap());
        assert_eq!(
            evaluation.rows(),
            native_rows(OpponentKind::Raceline, vec![Mode::Nr, Mode::Rl], selector)
        );
    }
}
