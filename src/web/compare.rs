//! Compare (the paper's Figure 1): a second ego in another mode on the same scenario and seed,
//! stepped beside the race and drawn as a ghost, with its own metrics.
//!
//! The ghost is a whole second [`World`]: its opponents react to the ghost ego, not to the race's,
//! which is what the comparison is about (a reactive opponent yields to one ego and not the other).
//! It follows the race's step count, so a reset, a new scenario or a link rebuilds it at once.

use std::sync::Arc;

use wasm_bindgen::prelude::*;

use super::Sandbox;
use super::policy::RlChoice;
use super::race::{Race, metrics_json, to_js};
use crate::history::drawn_state;
use crate::planner::WeightSet;
use crate::sim::{Mode, World};

/// The comparison ego's world.
pub struct Ghost {
    /// Its mode.
    pub mode: Mode,
    /// Its world: the race's scenario in `mode`.
    pub world: World,
}

impl Ghost {
    /// The race's scenario in `mode` (rl needs `policy`), stepped to the race's step.
    pub fn beside(race: &Race, mode: Mode, policy: Option<&RlChoice>) -> Result<Ghost, String> {
        let mut scenario = race.scenario.clone();
        scenario.mode = mode;
        let setup = Arc::clone(race.world.setup());
        let mut world = match (mode, policy) {
            (Mode::Rl, Some(p)) => World::with_selector(setup, &scenario, p.selector())?,
            (Mode::Rl, None) => return Err("compare: mode rl needs a loaded policy".to_owned()),
            _ => World::new(setup, &scenario)?,
        };
        while world.step < race.world.step && world.end.is_none() {
            world.step();
        }
        Ok(Ghost { mode, world })
    }

    /// Advances one step with the race (nothing once its own run is over).
    pub fn step(&mut self) {
        if self.world.end.is_none() {
            self.world.step();
        }
    }
}

/// The mode a compare selector name stands for: a preset, `rl`, or `custom` weights.
fn mode_named(name: &str, custom: WeightSet) -> Option<Mode> {
    match name {
        "custom" => Some(Mode::Custom(custom)),
        _ => Mode::preset(name),
    }
}

#[wasm_bindgen]
impl Sandbox {
    /// Compares the race with a ghost ego in mode `name` (`nr`, `ag`, `cd`, `rl` or `custom`,
    /// the current slider weights), from the race's start to its current step; "" turns it off.
    /// The error names the mode and nothing changes.
    #[wasm_bindgen(js_name = setCompare)]
    pub fn set_compare(&mut self, name: &str) -> Result<(), JsError> {
        if name.is_empty() {
            self.compare = None;
            if let Some(race) = self.race_mut() {
                race.ghost = None;
            }
            return Ok(());
        }
        let mode = mode_named(name, self.weights).ok_or_else(|| {
            JsError::new(&format!("compare: mode `{name}` must be nr, ag, cd, rl or custom"))
        })?;
        let race = self.race_or_error()?;
        let ghost = Ghost::beside(race, mode, self.rl_choice().as_ref()).map_err(|e| JsError::new(&e))?;
        self.compare = Some(mode);
        if let Some(race) = self.race_mut() {
            race.ghost = Some(ghost);
        }
        Ok(())
    }

    /// The ghost's mode name (`nr`, `ag`, `cd`, `rl`, `custom`), "" when off: cheaper than
    /// [`Sandbox::compare_metrics`] for a caller that wants only the mode (the page's link).
    #[wasm_bindgen(js_name = compareMode)]
    pub fn compare_mode(&self) -> String {
        self.race().and_then(|r| r.ghost.as_ref()).map_or_else(String::new, |g| g.mode.name().to_owned())
    }

    /// The ghost ego's metrics (the fields of `raceMetrics`, plus `mode`); null when off.
    #[wasm_bindgen(js_name = compareMetrics)]
    pub fn compare_metrics(&self) -> JsValue {
        let Some(ghost) = self.race().and_then(|r| r.ghost.as_ref()) else { return JsValue::NULL };
        let mut json = metrics_json(&ghost.world);
        json["mode"] = ghost.mode.name().into();
        to_js(&json)
    }

    /// CSS-pixel centre `[x, y]` of the ghost ego as last drawn (empty when off); the page tests
    /// read the canvas there.
    #[wasm_bindgen(js_name = ghostProbe)]
    pub fn ghost_probe(&self) -> Vec<f64> {
        let (Some(ghost), Some(view)) = (self.race().and_then(|r| r.ghost.as_ref()), self.view()) else {
            return Vec::new();
        };
        let w = &ghost.world;
        let print = w.ego().footprint(w.setup(), &drawn_state(w, w.ego(), self.fraction.get()));
        let p = view.to_px(print.centre) / self.device_pixel_ratio;
        vec![p.x, p.y]
    }

    /// Gives a new race the ghost of the current comparison (dropped if it cannot be built, e.g.
    /// mode rl once no policy is loaded).
    pub(super) fn attach_ghost(&self, race: &mut Race) {
        race.ghost = self.compare.and_then(|mode| Ghost::beside(race, mode, self.rl_choice().as_ref()).ok());
    }
}
