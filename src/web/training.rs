//! PPO training in the browser: the wasm-bindgen face of [`RaceSession`] that the page's train
//! worker drives one update per call (the worker reads pause and stop messages in between).

use wasm_bindgen::prelude::*;

use crate::rl::training::{RaceSession, RaceTraining, training_setups};

/// Most env steps the page trains for (50k is the largest choice; more would take hours).
pub const MAX_STEPS: u64 = 1_000_000;

/// A training run on the shipped training tracks with [`RaceTraining::browser`]'s sizes.
#[wasm_bindgen]
pub struct Training {
    session: RaceSession,
    total_steps: u64,
}

#[wasm_bindgen]
impl Training {
    /// A run of `total_steps` env steps (1..=[`MAX_STEPS`]) from `seed`; builds the three
    /// training tracks' setups (a few seconds). Errors name the field and value.
    #[wasm_bindgen(constructor)]
    pub fn new(total_steps: f64, seed: f64) -> Result<Training, JsError> {
        let steps = whole(total_steps, "steps", 1, MAX_STEPS)?;
        let seed = whole(seed, "seed", 0, u64::from(u32::MAX))?;
        let setups = training_setups().map_err(|e| JsError::new(&e.to_string()))?;
        let session = RaceSession::new(&setups, &RaceTraining::browser(seed, steps))
            .map_err(|e| JsError::new(&e.to_string()))?;
        Ok(Training { session, total_steps: steps })
    }

    /// One PPO update (256 env steps); its log as one JSON line (`UpdateLog::to_json_line`).
    pub fn update(&mut self) -> Result<String, JsError> {
        self.session.update().map(|log| log.to_json_line()).map_err(|e| JsError::new(&e.to_string()))
    }

    /// The policy as it is now, as safetensors checkpoint bytes.
    pub fn checkpoint(&self) -> Result<Vec<u8>, JsError> {
        self.session.checkpoint_bytes().map_err(|e| JsError::new(&e.to_string()))
    }

    /// Env steps taken so far, summed over the envs.
    #[wasm_bindgen(js_name = envSteps)]
    pub fn env_steps(&self) -> f64 {
        self.session.env_steps() as f64
    }

    /// Env steps the run is for.
    #[wasm_bindgen(js_name = totalSteps)]
    pub fn total_steps(&self) -> f64 {
        self.total_steps as f64
    }

    /// True once the run has taken its steps.
    pub fn done(&self) -> bool {
        self.session.done()
    }
}

/// `value` as a whole number within `lo..=hi`, or an error naming `field` and the value.
pub(crate) fn whole(value: f64, field: &str, lo: u64, hi: u64) -> Result<u64, JsError> {
    if value.fract() == 0.0 && value >= lo as f64 && value <= hi as f64 {
        Ok(value as u64)
    } else {
        Err(JsError::new(&format!("{field} is {value}, must be a whole number within {lo}..={hi}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::PolicySelector;
    use wasm_bindgen_test::wasm_bindgen_test;

    const SHIPPED: &[u8] = include_bytes!("../../www/policies/overtake-rl.safetensors");

    fn message(e: JsError) -> String {
        String::from(js_sys::Error::from(JsValue::from(e)).message())
    }

    #[wasm_bindgen_test]
    fn bad_steps_and_bad_policy_bytes_are_errors_naming_them() {
        for steps in [0.0, 1.5, 2e6, f64::NAN] {
            let err = message(Training::new(steps, 1.0).err().unwrap());
            assert!(err.starts_with(&format!("steps is {steps}, must be a whole number")), "{err}");
        }
        assert!(PolicySelector::from_bytes(SHIPPED, "shipped").is_ok());
        let err = PolicySelector::from_bytes(b"not a checkpoint", "bad.safetensors").unwrap_err().to_string();
        assert!(err.starts_with("corrupt checkpoint"), "{err}");
    }

    #[wasm_bindgen_test]
    fn an_update_logs_json_and_the_checkpoint_passes_the_policy_check() {
        let mut training = Training::new(256.0, 1.0).unwrap();
        assert_eq!((training.env_steps(), training.total_steps(), training.done()), (0.0, 256.0, false));
        let log: crate::rl::UpdateLog = serde_json::from_str(&training.update().unwrap()).unwrap();
        assert_eq!((log.update, log.env_steps), (1, 256));
        assert!(training.done());
        assert!(PolicySelector::from_bytes(&training.checkpoint().unwrap(), "trained").is_ok());
    }
}
