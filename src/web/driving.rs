//! The page's live planner: stepping the race, changing the ego's weights (re-planning the
//! current step), and reading the ego's candidates for the hover breakdown.

use glam::DVec2;
use wasm_bindgen::prelude::*;

use super::Sandbox;
use crate::planner::{Check, Plan, WeightSet};

/// How close (CSS px) the pointer must be to a candidate's drawn points to pick it.
const PICK_RADIUS_CSS_PX: f64 = 8.0;

#[wasm_bindgen]
impl Sandbox {
    /// Advances the race one planning step (0.35 s) and plans the next (nothing once it is over).
    pub fn step(&mut self) {
        if let Some(race) = self.race_mut() {
            race.step();
        }
    }

    /// Uses the preset `name` (nr, ag or cd), or the loaded policy (rl), and re-plans the
    /// current step; later races start in that mode. Mode rl without a policy is an error and
    /// nothing changes.
    #[wasm_bindgen(js_name = setMode)]
    pub fn set_mode(&mut self, name: &str) -> Result<(), JsError> {
        if name == "rl" {
            let policy = self.rl_choice().ok_or_else(|| JsError::new("mode rl: no policy is loaded"))?;
            self.rl = true;
            if let Some(race) = self.race_mut() {
                race.set_policy(policy);
            }
            return Ok(());
        }
        let weights = WeightSet::preset(name)
            .ok_or_else(|| JsError::new(&format!("mode `{name}` must be nr, ag, cd or rl")))?;
        self.apply_weights(weights);
        Ok(())
    }

    /// Uses the five weights `[w_rl, w_v, w_a, w_pr, w_c]` and re-plans the current step; the
    /// error names the weight at fault and nothing changes.
    #[wasm_bindgen(js_name = setWeights)]
    pub fn set_weights(&mut self, weights: Vec<f64>) -> Result<(), JsError> {
        let array: [f64; 5] = weights
            .try_into()
            .map_err(|w: Vec<f64>| JsError::new(&format!("weights: expected 5 values, got {}", w.len())))?;
        let set = WeightSet::from_array(array).map_err(|e| JsError::new(&e))?;
        self.apply_weights(set);
        Ok(())
    }

    /// The weights in use, `[w_rl, w_v, w_a, w_pr, w_c]`: in mode rl the set the policy chose
    /// for the current step.
    pub fn weights(&self) -> Vec<f64> {
        let chosen = self.race().filter(|_| self.rl).map(|r| r.world.ego().weights);
        chosen.unwrap_or(self.weights).as_array().to_vec()
    }

    /// Shows infeasible candidates in grey (else hides them).
    #[wasm_bindgen(js_name = setShowInfeasible)]
    pub fn set_show_infeasible(&mut self, show: bool) {
        self.show_infeasible = show;
    }

    /// Camera follows the car (`true`) or shows the whole track.
    #[wasm_bindgen(js_name = setFollow)]
    pub fn set_follow(&mut self, follow: bool) {
        self.follow = follow;
    }

    /// `[time_s, steps, s_m, n_m, v_mps, candidates, feasible, fallback (0/1)]` of the ego now.
    #[wasm_bindgen(js_name = carStatus)]
    pub fn car_status(&self) -> Vec<f64> {
        let (Some(race), Some(plan)) = (self.race(), self.ego_plan()) else { return Vec::new() };
        let state = &race.world.ego().state;
        vec![
            race.world.time_s(),
            race.world.step as f64,
            state.s,
            state.n,
            state.speed_on_straight(),
            plan.candidates.count as f64,
            plan.feasible() as f64,
            f64::from(u8::from(plan.fallback.is_some())),
        ]
    }

    /// Index of the ego's chosen candidate (−1 without a race).
    #[wasm_bindgen(js_name = chosenCandidate)]
    pub fn chosen_candidate(&self) -> i32 {
        self.ego_plan().map_or(-1, |p| p.chosen as i32)
    }

    /// The ego's chosen trajectory's points `[x0, y0, x1, y1, ...]`, m.
    #[wasm_bindgen(js_name = chosenTrajectory)]
    pub fn chosen_trajectory(&self) -> Vec<f64> {
        let Some(plan) = self.ego_plan() else { return Vec::new() };
        let c = &plan.candidates;
        let range = plan.chosen * c.points..(plan.chosen + 1) * c.points;
        range.flat_map(|i| [c.x[i], c.y[i]]).collect()
    }

    /// The drawn candidate of the ego under the CSS-pixel point (`x`, `y`), within 8 px, or −1:
    /// the chosen trajectory when it is in reach (it is drawn on top), else the nearest. None
    /// (−1) while a recorded step is replayed: its fan is not drawn.
    #[wasm_bindgen(js_name = candidateAt)]
    pub fn candidate_at(&self, x: f64, y: f64) -> i32 {
        if self.race().is_some_and(|r| r.replay().is_some()) {
            return -1;
        }
        let (Some(plan), Some(view)) = (self.ego_plan(), self.view()) else { return -1 };
        let target = DVec2::new(x, y) * self.device_pixel_ratio;
        let reach2 = (PICK_RADIUS_CSS_PX * self.device_pixel_ratio).powi(2);
        let c = &plan.candidates;
        let distance2 = |i: usize| {
            (0..c.points)
                .map(|k| {
                    view.to_px(DVec2::new(c.x[i * c.points + k], c.y[i * c.points + k]))
                        .distance_squared(target)
                })
                .fold(f64::INFINITY, f64::min)
        };
        if distance2(plan.chosen) <= reach2 {
            return plan.chosen as i32;
        }
        let mut best = (reach2, -1);
        for i in (0..c.count).filter(|&i| c.failure[i].is_none() || self.show_infeasible) {
            let d = distance2(i);
            if d < best.0 {
                best = (d, i as i32);
            }
        }
        best.1
    }

    /// Candidate `index`: `[w·c_rl, w·c_v, w·c_a, w·c_pr, w·c_c, total, feasible (0/1),
    /// failed check (0-4, −1 none), failed point]`; empty for an unknown index.
    #[wasm_bindgen(js_name = candidateInfo)]
    pub fn candidate_info(&self, index: usize) -> Vec<f64> {
        let Some(plan) = self.ego_plan() else { return Vec::new() };
        let c = &plan.candidates;
        if index >= c.count {
            return Vec::new();
        }
        let w = plan.weights.as_array();
        let mut out: Vec<f64> = c.terms[index].as_array().iter().zip(w).map(|(t, w)| t * w).collect();
        let (check, point) = match c.failure[index] {
            Some(f) => {
                (Check::ALL.iter().position(|x| *x == f.check).map_or(-1.0, |p| p as f64), f.point as f64)
            }
            None => (-1.0, -1.0),
        };
        out.extend([c.total[index], f64::from(u8::from(c.failure[index].is_none())), check, point]);
        out
    }

    /// Device-pixel position `[x, y]` of point `point` of candidate `index` as drawn.
    #[wasm_bindgen(js_name = candidatePointPx)]
    pub fn candidate_point_px(&self, index: usize, point: usize) -> Vec<f64> {
        let (Some(plan), Some(view)) = (self.ego_plan(), self.view()) else { return Vec::new() };
        let c = &plan.candidates;
        if index >= c.count || point >= c.points {
            return Vec::new();
        }
        let p = view.to_px(DVec2::new(c.x[index * c.points + point], c.y[index * c.points + point]));
        vec![p.x, p.y]
    }
}

impl Sandbox {
    /// Uses `weights` for the ego (leaving mode rl) now and in later races.
    pub(super) fn apply_weights(&mut self, weights: WeightSet) {
        self.rl = false;
        self.weights = weights;
        if let Some(race) = self.race_mut() {
            race.set_ego_weights(weights);
        }
    }

    /// The ego's current plan.
    fn ego_plan(&self) -> Option<&Plan> {
        self.ego().and_then(|c| c.plan.as_ref())
    }
}
