//! Opening a shared page link: its scenario part (the `v1.` link that `overtake run --link`
//! replays, see [`link::scenario_part`]) rebuilds the race on the loaded track, in the link's
//! mode. The page's own options after `&` (view, time cursor) are read by `www/share.js`.

use std::sync::Arc;

use wasm_bindgen::prelude::*;

use super::Sandbox;
use super::race::Race;
use crate::sim::{Mode, link};

#[wasm_bindgen]
impl Sandbox {
    /// The track id the scenario of page link `text` names (a shipped track's id, or the stem of
    /// an opened file); the error names the link field at fault.
    #[wasm_bindgen(js_name = linkTrack)]
    pub fn link_track(text: &str) -> Result<String, JsError> {
        let scenario = link::decode(link::scenario_part(text)).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(scenario.track)
    }

    /// The loaded track's id in scenario links ("" with no track).
    #[wasm_bindgen(js_name = trackId)]
    pub fn track_id(&self) -> String {
        self.race().map(|r| r.scenario.track.clone()).unwrap_or_default()
    }

    /// Rebuilds the race from the scenario of page link `text`, which must name the loaded
    /// track, and uses its mode from then on; returns that mode's selector name (`nr`, `ag`,
    /// `cd`, `custom` or `rl`). On error (the message names the field) nothing changes.
    #[wasm_bindgen(js_name = openLink)]
    pub fn open_link(&mut self, text: &str) -> Result<String, JsError> {
        let scenario = link::decode(link::scenario_part(text)).map_err(|e| JsError::new(&e.to_string()))?;
        let race = self.race_or_error()?;
        if scenario.track != race.scenario.track {
            return Err(JsError::new(&format!(
                "link field `t`: track `{}` is not the loaded track `{}`",
                scenario.track, race.scenario.track
            )));
        }
        let setup = Arc::clone(race.world.setup());
        let mode = scenario.mode;
        let new =
            Race::new(setup, scenario, self.rl_choice()).map_err(|e| JsError::new(&format!("link: {e}")))?;
        match mode {
            Mode::Rl => self.rl = true,
            other => {
                self.rl = false;
                self.weights = other.weights();
            }
        }
        self.set_race(new);
        Ok(mode.name().to_owned())
    }
}
