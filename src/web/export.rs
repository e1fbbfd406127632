//! Data out: the race's state trace as CSV or JSON, the same text `overtake run --trace` writes
//! for the same link (one row per car per step, from the start to the current step).

use wasm_bindgen::prelude::*;

use super::Sandbox;
use crate::sim::trace;

#[wasm_bindgen]
impl Sandbox {
    /// The race's trace so far as CSV ("" without a race).
    #[wasm_bindgen(js_name = traceCsv)]
    pub fn trace_csv(&self) -> String {
        self.race().and_then(|r| r.world.trace.as_deref()).map(trace::to_csv).unwrap_or_default()
    }

    /// The race's trace so far as JSON ("" without a race).
    #[wasm_bindgen(js_name = traceJson)]
    pub fn trace_json(&self) -> String {
        self.race().and_then(|r| r.world.trace.as_deref()).map(trace::to_json).unwrap_or_default()
    }
}
