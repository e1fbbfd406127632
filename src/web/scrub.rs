//! The hooks of the page's scrub bar and history plots: what is recorded, which step is on
//! show, moving the cursor, the plotted series, and where the ego is drawn.

use serde_json::json;
use wasm_bindgen::prelude::*;

use super::Sandbox;
use super::race::to_js;
use crate::history::{Frame, MAX_FRAMES};

/// `{step, time_s, ego: {s, n, v}}` of `frame` (m, m, m/s), as the scrub hooks report it.
fn frame_state(frame: &Frame) -> JsValue {
    let ego = &frame.ego().state;
    to_js(&json!({
        "step": frame.step,
        "time_s": frame.time_s(),
        "ego": { "s": ego.s, "n": ego.n, "v": ego.speed_on_straight() },
    }))
}

#[wasm_bindgen]
impl Sandbox {
    /// `{length, first, last, cursor, live, max, bytes}`: frames kept, the oldest and newest
    /// (live) step, the step on show, whether it is the live one, the bound on frames kept and
    /// their approximate size in bytes; null without a race.
    #[wasm_bindgen(js_name = historyInfo)]
    pub fn history_info(&self) -> JsValue {
        let Some(race) = self.race() else { return JsValue::NULL };
        let h = &race.history;
        let replay = race.replay();
        to_js(&json!({
            "length": h.len(),
            "first": h.first_step(),
            "last": h.last_step(),
            "cursor": replay.map_or(h.last_step(), |f| f.step),
            "live": replay.is_none(),
            "max": MAX_FRAMES,
            "bytes": h.approx_bytes(),
        }))
    }

    /// Shows recorded step `step` (clamped to the history; the live step or later: live
    /// again) and returns what is shown, `{step, time_s, ego: {s, n, v}}`; null without a
    /// race. Nothing is simulated: the world and its digest stay as they are.
    #[wasm_bindgen(js_name = scrubTo)]
    pub fn scrub_to(&mut self, step: f64) -> JsValue {
        let Some(race) = self.race_mut() else { return JsValue::NULL };
        // A negative or NaN step from the page means the oldest; `as` saturates both to 0.
        race.history.scrub_to(step as usize);
        race.history.shown().map_or(JsValue::NULL, frame_state)
    }

    /// The plotted series from step `from` on: 7 values per kept step, `[time_s, n_ego,
    /// n_opp, gap_m, v_ego, v_opp, set]` (m, m/s; gap s_opp − s_ego to the nearest opponent;
    /// set 0 NR, 1 AG, 2 CD, 3 custom; the opponent's values NaN without one).
    #[wasm_bindgen(js_name = historySeries)]
    pub fn history_series(&self, from: usize) -> Vec<f64> {
        self.race().map_or(Vec::new(), |r| r.history.series(from))
    }

    /// CSS-pixel centre `[x, y]` of the ego as last drawn (live at the fraction drawn, or at
    /// the replayed step); empty without a race.
    #[wasm_bindgen(js_name = egoProbe)]
    pub fn ego_probe(&self) -> Vec<f64> {
        let (Some(race), Some(view)) = (self.race(), self.view()) else { return Vec::new() };
        let setup = race.world.setup();
        let centre = match race.replay() {
            Some(frame) => super::render_replay::footprint(setup, frame.ego()).centre,
            None => {
                let ego = race.world.ego();
                ego.footprint(setup, &race.drawn_state(ego, self.fraction.get())).centre
            }
        };
        let p = view.to_px(centre) / self.device_pixel_ratio;
        vec![p.x, p.y]
    }
}
