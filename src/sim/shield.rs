//! A lookahead shield over a weight selector (mode `rl`): before the ego takes the selector's
//! choice near an opponent, the shield plays the world forward with the ego holding that set,
//! and takes the next preferred set instead if the choice runs into a car within the horizon.
//!
//! Every contact the shipped RL selector has left is a selection error that holding one set of
//! the library avoids from 0.7–4.9 s before (the README's "A lookahead shield over the policy"),
//! so a check of each choice against the next seconds catches what the policy's one-step view
//! misses. Its model of the other cars is the simulator's own: the one the `response`
//! prediction already plans a reactive car's answer with, played on for the whole horizon.

use std::sync::Arc;

use super::World;
use super::selector::WeightSelector;
use crate::planner::WeightSet;

/// The default horizon, s: past the 3.85 s from which holding CD avoids the Yas Marina
/// follower contact, and under the 4.9 s of the earliest escape on the 25 circuits.
pub const DEFAULT_HORIZON_S: f64 = 4.0;

/// The longest horizon a shield takes, s (each step near a car plays up to 3 × horizon / 0.35 s
/// steps ahead).
pub const MAX_HORIZON_S: f64 = 10.0;

/// How far ahead of the ego an opponent makes the shield look (m of arc length): a car closing at
/// 20 m/s covers it within the default horizon.
pub const WATCH_AHEAD_M: f64 = 80.0;

/// How far behind the ego an opponent makes the shield look (m): a passed car can still run
/// into the ego from there.
pub const WATCH_BEHIND_M: f64 = 30.0;

/// A selector whose choices near an opponent are checked by playing the world ahead.
pub struct Shield {
    inner: Arc<dyn WeightSelector>,
    horizon_s: f64,
    name: String,
}

impl Shield {
    /// `inner` shielded over `horizon_s` (s, in (0, [`MAX_HORIZON_S`]]); an error names the
    /// value otherwise.
    pub fn new(inner: Arc<dyn WeightSelector>, horizon_s: f64) -> Result<Shield, String> {
        check_horizon(horizon_s)?;
        let name = format!("{} + shield {horizon_s} s", inner.name());
        Ok(Shield { inner, horizon_s, name })
    }

    /// The horizon the shield looks over, s.
    pub fn horizon_s(&self) -> f64 {
        self.horizon_s
    }
}

/// `inner` behind the shield over `horizon_s` (s) when given, `inner` itself otherwise: the one
/// place every caller (CLI, page, evaluation, results) makes its mode-rl selector. An error
/// names a horizon outside (0, [`MAX_HORIZON_S`]].
pub fn shielded(
    inner: Arc<dyn WeightSelector>,
    horizon_s: Option<f64>,
) -> Result<Arc<dyn WeightSelector>, String> {
    match horizon_s {
        Some(h) => Ok(Arc::new(Shield::new(inner, h)?)),
        None => Ok(inner),
    }
}

/// Checks a shield horizon (s): in (0, [`MAX_HORIZON_S`]], else an error naming the value.
pub fn check_horizon(horizon_s: f64) -> Result<(), String> {
    if horizon_s > 0.0 && horizon_s <= MAX_HORIZON_S {
        Ok(())
    } else {
        Err(format!("shield horizon {horizon_s} s must be in (0, {MAX_HORIZON_S}]"))
    }
}

/// Whether any opponent is within [`WATCH_AHEAD_M`] ahead of the ego or [`WATCH_BEHIND_M`]
/// behind it: where a shield looks.
pub fn opponent_near(world: &World) -> bool {
    let line = world.setup().ego_reference.line();
    let ego_s = world.ego().state.s;
    world.cars.iter().skip(1).any(|car| {
        let ahead_m = line.delta_s(ego_s, car.state.s);
        (-WATCH_BEHIND_M..=WATCH_AHEAD_M).contains(&ahead_m)
    })
}

/// A set the inner selector ranked, and when the world played on with the ego holding it first
/// touches a car (s of world time; `None`: it runs clear over the horizon).
pub type Assessed = ((usize, WeightSet), Option<f64>);

/// The shield's rule over a ranking whose contact times come in order: the first set that runs
/// clear, or, when none does, the one whose contact comes latest (the earlier ranked on a tie).
/// It stops reading at the first clear set, so a lazy iterator plays no set after it. `None`
/// only for an empty ranking.
pub fn choose(assessed: impl IntoIterator<Item = Assessed>) -> Option<(usize, WeightSet)> {
    let mut latest: Option<((usize, WeightSet), f64)> = None;
    for (choice, contact) in assessed {
        match contact {
            None => return Some(choice),
            Some(t) if latest.is_none_or(|(_, best)| t > best) => latest = Some((choice, t)),
            Some(_) => {}
        }
    }
    latest.map(|(choice, _)| choice)
}

impl Shield {
    /// Every set of the inner ranking with its contact time over the horizon, all of them played
    /// (the shield itself stops at the first clear one); `None` when no opponent is near, where
    /// the shield does not look.
    pub fn assess(&self, world: &World) -> Option<Vec<Assessed>> {
        if !opponent_near(world) {
            return None;
        }
        let until_s = world.time_s() + self.horizon_s;
        Some(
            self.inner
                .ranked(world)
                .into_iter()
                .map(|choice| (choice, world.collision_holding(choice.1, until_s)))
                .collect(),
        )
    }
}

impl WeightSelector for Shield {
    /// The inner selector's choice, unless an opponent is near and holding it collides within
    /// the horizon: then the first set of the inner ranking that runs clear, or, when none
    /// does, the one whose contact comes latest (the earlier ranked on a tie).
    fn select(&self, world: &World) -> (usize, WeightSet) {
        if !opponent_near(world) {
            return self.inner.select(world);
        }
        let ranked = self.inner.ranked(world);
        let until_s = world.time_s() + self.horizon_s;
        let played = ranked.iter().map(|&choice| (choice, world.collision_holding(choice.1, until_s)));
        choose(played).unwrap_or(ranked[0])
    }

    fn name(&self) -> &str {
        &self.name
    }
}
