//! The page's RL mode: the shipped policy loaded from bytes, what it chose at each step of the
//! race, and the hooks the policy panel reads (chosen set, action probabilities, history).
//!
//! The probabilities shown are computed right after the world selected, on the same state, so
//! the chosen set is their argmax; the world itself keeps only the chosen index.

use std::sync::Arc;

use serde_json::json;
use wasm_bindgen::prelude::*;

use super::Sandbox;
use super::race::to_js;
use crate::rl::PolicySelector;
use crate::sim::{WeightSelector, World, shield};

/// A step's entry in [`PolicyTrace::chosen`] when the ego did not plan in mode rl.
pub const NOT_SELECTED: i32 = -1;

/// The page's mode-rl selector: the loaded policy, behind the lookahead shield when it is on.
#[derive(Clone, Debug)]
pub struct RlChoice {
    /// The policy (its probabilities are what the panel shows).
    pub policy: Arc<PolicySelector>,
    /// The shield's horizon, s, when on (checked by [`shield::check_horizon`]).
    pub shield_s: Option<f64>,
}

impl RlChoice {
    /// The selector the world runs: the policy, shielded over `shield_s` when set.
    pub fn selector(&self) -> Arc<dyn WeightSelector> {
        let inner = Arc::clone(&self.policy) as Arc<dyn WeightSelector>;
        // `Sandbox::set_shield` checked the horizon, so this falls back only in theory.
        shield::shielded(Arc::clone(&inner), self.shield_s).unwrap_or(inner)
    }
}

/// What the policy chose over a race.
#[derive(Clone, Debug, Default)]
pub struct PolicyTrace {
    /// Per step (index = step), the library index the ego's plan was made with, or
    /// [`NOT_SELECTED`].
    pub chosen: Vec<i32>,
    /// The action probabilities of the current step (library order; empty outside mode rl).
    pub probabilities: Vec<f32>,
}

impl PolicyTrace {
    /// Records the current step of `world`, replacing what was recorded for it before (a live
    /// switch re-selects within a step). `policy` is the one that selected, when in mode rl.
    /// Nothing is recorded once the world has ended: no new selection was made.
    pub fn record(&mut self, world: &World, policy: Option<&PolicySelector>) {
        if world.end.is_some() {
            return;
        }
        let (chosen, probabilities) = match (policy, world.selection) {
            (Some(p), Some(index)) => (index as i32, p.probabilities(world)),
            _ => (NOT_SELECTED, Vec::new()),
        };
        self.chosen.truncate(world.step);
        // A step skipped by a caller that stepped the world directly reads as not selected.
        self.chosen.resize(world.step, NOT_SELECTED);
        self.chosen.push(chosen);
        self.probabilities = probabilities;
    }
}

#[wasm_bindgen]
impl Sandbox {
    /// Reads the policy checkpoint `bytes` (labelled `name` in errors) and makes it the policy
    /// of mode rl; a race already in mode rl switches to it. On error (the message names the
    /// file and the field at fault) nothing changes: the policy loaded before, if any, stays,
    /// and so do the mode and the race.
    #[wasm_bindgen(js_name = loadPolicy)]
    pub fn load_policy(&mut self, bytes: &[u8], name: &str) -> Result<(), JsError> {
        let policy = Arc::new(
            PolicySelector::from_bytes(bytes, name).map_err(|e| JsError::new(&format!("{name}: {e}")))?,
        );
        self.policy = Some(policy);
        self.rechoose_rl();
        Ok(())
    }

    /// Puts mode rl's policy behind the lookahead shield over `seconds` (s, in (0, 10]), or
    /// takes it away with 0; a race in mode rl re-plans its current step with it. A bad value
    /// is an error naming it, and nothing changes.
    #[wasm_bindgen(js_name = setShield)]
    pub fn set_shield(&mut self, seconds: f64) -> Result<(), JsError> {
        if seconds == 0.0 {
            self.shield_s = None;
        } else {
            shield::check_horizon(seconds).map_err(|e| JsError::new(&e))?;
            self.shield_s = Some(seconds);
        }
        self.rechoose_rl();
        Ok(())
    }

    /// The policy and shield of mode rl, once a policy is loaded.
    pub(super) fn rl_choice(&self) -> Option<RlChoice> {
        self.policy.as_ref().map(|p| RlChoice { policy: Arc::clone(p), shield_s: self.shield_s })
    }

    /// Hands a race in mode rl the current policy and shield (re-planning its step).
    fn rechoose_rl(&mut self) {
        if let (true, Some(choice)) = (self.rl, self.rl_choice())
            && let Some(race) = self.race_mut()
        {
            race.set_policy(choice);
        }
    }

    /// `{name, library, active, selection, probabilities, shield_s}`: the loaded policy's file
    /// name and set names (`name` "" and `library` empty without one), whether the ego is in
    /// mode rl, the library index of the current step's set (null outside mode rl), the action
    /// probabilities at this step (library order; empty outside mode rl) and the shield's
    /// horizon in s (null when off; with it on, the set may not be the most probable one).
    #[wasm_bindgen(js_name = policyState)]
    pub fn policy_state(&self) -> JsValue {
        let policy = self.policy.as_deref();
        let race = self.race().filter(|_| self.rl);
        to_js(&json!({
            "name": policy.map_or("", |p| crate::sim::WeightSelector::name(p)),
            "library": policy.map_or(Vec::new(), |p| p.library().iter().map(|a| a.name.clone()).collect()),
            "active": self.rl,
            "selection": race.and_then(|r| r.world.selection),
            "probabilities": race.map_or(&[][..], |r| &r.policy_trace.probabilities[..]),
            "shield_s": self.shield_s,
        }))
    }

    /// Per step of the race so far, the library index the ego planned with (−1 where it was
    /// not in mode rl); empty without a race.
    #[wasm_bindgen(js_name = policyHistory)]
    pub fn policy_history(&self) -> Vec<i32> {
        self.race().map_or(Vec::new(), |r| r.policy_trace.chosen.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::super::race::Race;
    use super::*;
    use crate::planner::{PlannerConfig, WeightSet};
    use crate::sim::{Mode, OpponentKind, Scenario, Setup};
    use crate::track::shipped;
    use wasm_bindgen_test::wasm_bindgen_test;

    const SHIPPED: &[u8] = include_bytes!("../../www/policies/overtake-rl.safetensors");

    fn oval() -> Arc<Setup> {
        let track = shipped::shipped("oval").unwrap().unwrap();
        Arc::new(Setup::new("oval", track, PlannerConfig::default()).unwrap())
    }

    fn assert_argmax(race: &Race) {
        let p = &race.policy_trace.probabilities;
        assert!((p.iter().sum::<f32>() - 1.0).abs() < 1e-5, "{p:?}");
        let best = (0..p.len()).max_by(|&a, &b| p[a].total_cmp(&p[b]).then(b.cmp(&a))).unwrap();
        assert_eq!(race.world.selection, Some(best));
        assert_eq!(race.policy_trace.chosen.last().copied(), Some(best as i32));
    }

    #[wasm_bindgen_test]
    fn a_race_records_the_policy_choice_of_every_step_and_leaves_rl_on_a_weight_change() {
        let setup = oval();
        let scenario = Scenario::paper("oval", OpponentKind::Reactive, Mode::Rl);
        let err = Race::new(Arc::clone(&setup), scenario.clone(), None).err().unwrap();
        assert!(err.contains("no policy"), "{err}");
        let policy = RlChoice {
            policy: Arc::new(PolicySelector::from_bytes(SHIPPED, "shipped").unwrap()),
            shield_s: None,
        };
        let mut race = Race::new(setup, scenario, Some(policy.clone())).unwrap();
        assert_argmax(&race);
        for _ in 0..3 {
            race.step();
        }
        assert_eq!(race.policy_trace.chosen.len(), 4);
        assert_argmax(&race);
        race.set_ego_weights(WeightSet::CD);
        assert_eq!((race.scenario.mode, race.world.selection), (Mode::Cd, None));
        assert_eq!(
            race.policy_trace.chosen,
            race.policy_trace.chosen[..3].iter().copied().chain([-1]).collect::<Vec<_>>()
        );
        assert!(race.policy_trace.probabilities.is_empty());
        race.set_policy(policy);
        assert_eq!(race.scenario.mode, Mode::Rl);
        assert_eq!(race.policy_trace.chosen.len(), 4);
        assert_argmax(&race);
    }

    #[wasm_bindgen_test]
    fn the_rl_choice_runs_the_policy_behind_the_shield_only_when_it_is_on() {
        let policy = Arc::new(PolicySelector::from_bytes(SHIPPED, "shipped").unwrap());
        let bare = RlChoice { policy: Arc::clone(&policy), shield_s: None };
        assert_eq!(bare.selector().name(), "shipped");
        let shielded = RlChoice { policy, shield_s: Some(4.0) };
        assert_eq!(shielded.selector().name(), "shipped + shield 4 s");
    }

    #[wasm_bindgen_test]
    fn bad_policy_bytes_are_errors_naming_the_problem() {
        let err = PolicySelector::from_bytes(b"not a checkpoint", "bad").unwrap_err().to_string();
        assert!(err.starts_with("corrupt checkpoint"), "{err}");
        for bytes in [&b""[..], &SHIPPED[..SHIPPED.len() / 2], &SHIPPED[..100]] {
            assert!(PolicySelector::from_bytes(bytes, "bad").is_err());
        }
    }
}
