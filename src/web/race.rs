//! The page's race: the multi-car [`World`] behind the view, the scenario it runs, and the
//! hooks that read or rebuild it (state, metrics, link, scenario form).
//!
//! The scenario is kept beside the world because the page changes the ego's weights live: the
//! world re-plans its current step, while the scenario's mode follows the selector so that a
//! reset, `runToEnd` and the link replay from the start with the weights now selected. In mode
//! rl the race also keeps the policy (a reset needs it) and what it chose at every step. Every
//! step is recorded in the race's [`History`], which the scrub bar replays (see `crate::history`).

use std::sync::Arc;

use serde_json::json;
use wasm_bindgen::prelude::*;

use super::compare::Ghost;
use super::policy::{PolicyTrace, RlChoice};
use super::{Sandbox, render_race};
use crate::history::{self, Frame, History};
use crate::planner::{FrenetState, WeightSet};
use crate::sim::{Car, Mode, OpponentKind, OpponentStart, Scenario, Setup, World, link};

/// The world on the current track and the scenario it was built from.
pub struct Race {
    /// The scenario a reset starts again (its mode follows the page's weights).
    pub scenario: Scenario,
    /// The running world.
    pub world: World,
    /// The policy (and shield) selecting the ego's weights while the scenario's mode is rl.
    policy: Option<RlChoice>,
    /// What the policy chose at each step, and its probabilities now.
    pub policy_trace: PolicyTrace,
    /// Every step so far, as drawn, and the step on show.
    pub history: History,
    /// The comparison ego stepped beside it, if any.
    pub ghost: Option<Ghost>,
}

impl Race {
    /// The race of `scenario` on `setup`, with `policy` selecting the ego's weights when the
    /// mode is rl (ignored otherwise); the error names the scenario field at fault, or says
    /// that mode rl has no policy.
    pub fn new(setup: Arc<Setup>, scenario: Scenario, policy: Option<RlChoice>) -> Result<Race, String> {
        let policy = match (scenario.mode, policy) {
            (Mode::Rl, Some(p)) => Some(p),
            (Mode::Rl, None) => return Err("mode rl: no policy is loaded".to_owned()),
            _ => None,
        };
        let mut world = match &policy {
            Some(p) => World::with_selector(setup, &scenario, p.selector())?,
            None => World::new(setup, &scenario)?,
        };
        // For the trace export (a lap is about 450 steps of one row per car: ~100 kB).
        world.record_trace();
        // The page draws and explains the ego's whole fan.
        world.show_candidates(true);
        let mut race = Race {
            scenario,
            world,
            policy,
            policy_trace: PolicyTrace::default(),
            history: History::default(),
            ghost: None,
        };
        race.record_selection();
        Ok(race)
    }

    /// The default race on `setup`: the paper's scenario (ego at s = 0, one reactive opponent
    /// 60 m ahead on the raceline, respawn on) with the ego in `mode` (rl needs `policy`).
    pub fn paper(setup: Arc<Setup>, mode: Mode, policy: Option<RlChoice>) -> Result<Race, String> {
        let scenario = Scenario::paper(&setup.track_id, OpponentKind::Reactive, mode);
        Race::new(setup, scenario, policy)
    }

    /// Advances one step (nothing once over) and records the policy's choice for the next.
    pub fn step(&mut self) {
        self.world.step();
        if let Some(ghost) = &mut self.ghost {
            ghost.step();
        }
        self.record_selection();
    }

    /// Hands the ego's weights to `policy` now (re-planning its current step) and for later
    /// resets (mode rl).
    pub fn set_policy(&mut self, policy: RlChoice) {
        self.scenario.mode = Mode::Rl;
        self.world.set_selector(Some(policy.selector()));
        self.policy = Some(policy);
        self.record_selection();
    }

    /// Records the current step (after a step or a re-plan; the view goes live).
    fn record_selection(&mut self) {
        self.policy_trace.record(&self.world, self.policy.as_ref().map(|c| &*c.policy));
        self.history.record(&self.world);
    }

    /// The recorded frame shown instead of the live step, while scrubbed back.
    pub fn replay(&self) -> Option<&Frame> {
        self.history.replay()
    }

    /// Car `car`'s state as drawn `fraction` (0..1) of the way through the current step. Once
    /// the run is over the cars stay where it ended (on contact, where they touched), which is
    /// their state, not a point along their last plans.
    pub fn drawn_state(&self, car: &Car, fraction: f64) -> FrenetState {
        history::drawn_state(&self.world, car, fraction)
    }

    /// Uses `weights` for the ego now (re-planning its current step) and for later resets,
    /// leaving mode rl if the race was in it.
    pub fn set_ego_weights(&mut self, weights: WeightSet) {
        if self.policy.take().is_some() {
            self.world.set_selector(None);
        }
        self.scenario.mode = mode_of(weights);
        self.world.set_ego_weights(weights);
        self.record_selection();
    }
}

/// Arc-length gap s_opp − s_ego (m) in `world` to the opponent nearest along the track, if
/// any. Every car's s counts on from the start (no wrap at the lap), so the difference is the gap.
pub fn nearest_gap_m(world: &World) -> Option<f64> {
    let ego_s = world.ego().state.s;
    world.cars[1..].iter().map(|c| c.state.s - ego_s).min_by(|a, b| a.abs().total_cmp(&b.abs()))
}

/// The ego's metrics in `world` as the page shows them (see `Sandbox::race_metrics`).
pub fn metrics_json(w: &World) -> serde_json::Value {
    let m = &w.metrics;
    json!({
        "time_s": w.time_s(),
        "step": w.step,
        "gap_m": nearest_gap_m(w),
        "opponents": w.cars.len() - 1,
        "overtakes": m.overtakes(),
        "overtake_times_s": m.overtake_times_s,
        "collision": m.collision,
        "collision_time_s": m.collision_time_s,
        "fallback_steps": m.fallback_steps,
        "off_track_steps": m.off_track_steps,
        "lap_time_s": m.lap_time_s,
        "min_gap_m": m.min_gap_m.is_finite().then_some(m.min_gap_m),
        "end": w.end.map(|e| e.name()),
        "digest": w.digest(),
    })
}

/// The scenario mode of `weights`: a preset when they equal one, else custom.
pub fn mode_of(weights: WeightSet) -> Mode {
    [Mode::Nr, Mode::Ag, Mode::Cd]
        .into_iter()
        .find(|m| m.weights() == weights)
        .unwrap_or(Mode::Custom(weights))
}

/// `scenario` with the page form's opponent `kind` (`raceline`, `reactive` or `none`), start
/// `gap` (m), lateral `offset` (m) and `seed` (text as typed). Errors name the form field.
pub fn scenario_from_form(
    scenario: &Scenario,
    kind: &str,
    gap: &str,
    offset: &str,
    seed: &str,
) -> Result<Scenario, String> {
    let kind = match kind {
        "none" => None,
        name => Some(
            OpponentKind::from_name(name)
                .ok_or_else(|| format!("opponent: `{name}` must be raceline, reactive or none"))?,
        ),
    };
    let number = |field: &str, text: &str| {
        text.trim().parse::<f64>().map_err(|_| format!("{field}: `{text}` is not a number of metres"))
    };
    let (gap_m, n_m) = (number("gap", gap)?, number("offset", offset)?);
    let seed = seed
        .trim()
        .parse::<u64>()
        .map_err(|_| format!("seed: `{seed}` must be a whole number from 0 to {}", u64::MAX))?;
    let opponents = kind.map(|kind| OpponentStart { kind, gap_m, n_m, v_mps: None }).into_iter().collect();
    let out = Scenario { seed, opponents, ..scenario.clone() };
    out.validate().map_err(|e| name_form_field(&e))?;
    Ok(out)
}

/// Prefixes a scenario or world error with the page form field it is about (`gap`, `offset`),
/// so the banner names what to correct.
pub fn name_form_field(message: &str) -> String {
    if message.starts_with("opponents[0].gap_m") {
        format!("gap: {message}")
    } else if message.starts_with("opponents[0].n_m") {
        format!("offset: {message}")
    } else {
        message.to_owned()
    }
}

/// A JSON value as a JavaScript object (serde_json's text always parses).
pub fn to_js(value: &serde_json::Value) -> JsValue {
    js_sys::JSON::parse(&value.to_string()).unwrap_or(JsValue::NULL)
}

#[wasm_bindgen]
impl Sandbox {
    /// `{step, time_s, digest, end}` of the race (`end`: null while running, else `distance`,
    /// `collision` or `step_limit`); null without a race (a track with no raceline).
    #[wasm_bindgen(js_name = raceState)]
    pub fn race_state(&self) -> JsValue {
        let Some(race) = self.race() else { return JsValue::NULL };
        let w = &race.world;
        to_js(&json!({
            "step": w.step,
            "time_s": w.time_s(),
            "digest": w.digest(),
            "end": w.end.map(|e| e.name()),
        }))
    }

    /// The ego's metrics so far: `time_s`, `step`, `gap_m` (s_opp − s_ego to the nearest
    /// opponent, m, null with none), `opponents`, `overtakes`, `overtake_times_s`, `collision`,
    /// `collision_time_s`, `fallback_steps`, `off_track_steps`, `lap_time_s`, `min_gap_m`
    /// (null with no opponent yet), `end`, `digest` (of the run so far); null without a race.
    #[wasm_bindgen(js_name = raceMetrics)]
    pub fn race_metrics(&self) -> JsValue {
        let Some(race) = self.race() else { return JsValue::NULL };
        to_js(&metrics_json(&race.world))
    }

    /// The scenario as the page form shows it: `{kind, gap, offset, seed}` (kind `raceline`,
    /// `reactive` or `none`; gap and offset in m; seed as decimal text, as u64 exceeds a JS
    /// number); null without a race.
    #[wasm_bindgen(js_name = scenarioForm)]
    pub fn scenario_form(&self) -> JsValue {
        let Some(race) = self.race() else { return JsValue::NULL };
        let s = &race.scenario;
        let first = s.opponents.first();
        to_js(&json!({
            "kind": first.map_or("none", |o| o.kind.name()),
            "gap": first.map_or(60.0, |o| o.gap_m),
            "offset": first.map_or(0.0, |o| o.n_m),
            "seed": s.seed.to_string(),
        }))
    }

    /// The current scenario as a `v1.` link (what `overtake run --link` replays); "" without a
    /// race.
    #[wasm_bindgen(js_name = scenarioLink)]
    pub fn scenario_link(&self) -> String {
        self.race().map(|r| link::encode(&r.scenario)).unwrap_or_default()
    }

    /// Rebuilds the race with the form's opponent `kind`, `gap` (m), `offset` (m) and `seed`.
    /// On error (the message names the field) the running race is left as it was.
    #[wasm_bindgen(js_name = setScenario)]
    pub fn set_scenario(&mut self, kind: &str, gap: &str, offset: &str, seed: &str) -> Result<(), JsError> {
        let race = self.race_or_error()?;
        let scenario =
            scenario_from_form(&race.scenario, kind, gap, offset, seed).map_err(|e| JsError::new(&e))?;
        let setup = Arc::clone(race.world.setup());
        let new = Race::new(setup, scenario, race.policy.clone())
            .map_err(|e| JsError::new(&name_form_field(&e)))?;
        self.set_race(new);
        Ok(())
    }

    /// Starts the current scenario again from its start.
    #[wasm_bindgen(js_name = resetRace)]
    pub fn reset_race(&mut self) -> Result<(), JsError> {
        let race = self.race_or_error()?;
        let new = Race::new(Arc::clone(race.world.setup()), race.scenario.clone(), race.policy.clone())
            .map_err(|e| JsError::new(&e))?;
        self.set_race(new);
        Ok(())
    }

    /// Advances the race by up to `count` steps (stopping at its end); returns whether it is
    /// over (false without a race: there is nothing to end).
    #[wasm_bindgen(js_name = stepRace)]
    pub fn step_race(&mut self, count: usize) -> bool {
        let Some(race) = self.race_mut() else { return false };
        for _ in 0..count {
            if race.world.end.is_some() {
                break;
            }
            race.step();
        }
        race.world.end.is_some()
    }

    /// CSS-pixel centres `[x0, y0, x1, y1, ...]` of the opponents as last drawn; the page
    /// tests read the canvas there.
    #[wasm_bindgen(js_name = opponentProbe)]
    pub fn opponent_probe(&self) -> Vec<f64> {
        let (Some(race), Some(view)) = (self.race(), self.view()) else { return Vec::new() };
        let setup = race.world.setup();
        let fraction = self.fraction.get();
        race.world.cars[1..]
            .iter()
            .flat_map(|car| {
                let print = car.footprint(setup, &race.drawn_state(car, fraction));
                let p = view.to_px(print.centre) / self.device_pixel_ratio;
                [p.x, p.y]
            })
            .collect()
    }

    /// CSS-pixel centre and radius `[x, y, r, ...]` of each collision marker as drawn; the
    /// page tests read the canvas on the ring.
    #[wasm_bindgen(js_name = collisionProbe)]
    pub fn collision_probe(&self) -> Vec<f64> {
        let (Some(race), Some(view)) = (self.race(), self.view()) else { return Vec::new() };
        render_race::collision_marks(race, &view, self.device_pixel_ratio)
            .into_iter()
            .flat_map(|(centre, r)| {
                let dpr = self.device_pixel_ratio;
                [centre.x / dpr, centre.y / dpr, r / dpr]
            })
            .collect()
    }
}

impl Sandbox {
    pub(super) fn race_or_error(&self) -> Result<&Race, JsError> {
        self.race().ok_or_else(|| {
            let why = self.raceline_problem();
            JsError::new(&if why.is_empty() {
                "no track loaded".to_owned()
            } else {
                format!("no race: {why}")
            })
        })
    }

    pub(super) fn set_race(&mut self, mut race: Race) {
        self.attach_ghost(&mut race);
        if let Some(loaded) = self.loaded.as_mut() {
            loaded.race = Some(race);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test]
    fn the_form_builds_a_scenario_and_names_bad_fields() {
        let base = Scenario::paper("oval", OpponentKind::Reactive, Mode::Nr);
        let s = scenario_from_form(&base, "raceline", "80", "-1.5", "7").unwrap();
        assert_eq!(s.seed, 7);
        assert_eq!(
            s.opponents,
            vec![OpponentStart { kind: OpponentKind::Raceline, gap_m: 80.0, n_m: -1.5, v_mps: None }]
        );
        assert!(scenario_from_form(&base, "none", "60", "0", "1").unwrap().opponents.is_empty());
        let err = |k, g, o, s| scenario_from_form(&base, k, g, o, s).unwrap_err();
        assert!(err("reactive", "5000", "0", "1").starts_with("gap: opponents[0].gap_m is 5000"));
        assert!(err("reactive", "abc", "0", "1").starts_with("gap: `abc`"));
        assert!(err("reactive", "60", "40", "1").starts_with("offset: opponents[0].n_m is 40"));
        assert!(err("reactive", "60", "0", "-1").starts_with("seed: `-1`"));
        assert!(err("fast", "60", "0", "1").starts_with("opponent: `fast`"));
        assert_eq!(mode_of(WeightSet::CD), Mode::Cd);
    }
}
