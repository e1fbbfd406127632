//! The racing environment over the World: each step the agent picks a weight set from the
//! library, the ego plans its 0.35 s step with it, and every car advances.
//!
//! An episode is one opponent ahead of the ego (replaced by a new one once passed, with
//! [`RaceEnvConfig::respawn`]), drawn from the seed: a track of the training
//! set, the opponent's kind (non-reactive or reactive, half each), the ego's start anywhere on
//! the lap, the gap (20–80 m) and lateral offset (±2 m) as in the evaluation campaign. The
//! overtake succeeds once the ego is 15 m ahead of the opponent (rewarded then, once; the episode
//! goes on); a collision or the ego off the track is a failure and ends the episode (terminal);
//! otherwise it is truncated after [`RaceEnvConfig::max_steps`].
//!
//! With a [`TrainingShield`] every step near an opponent plays the chosen set ahead first, as the
//! evaluation's lookahead shield does; a choice that runs into a car is charged a penalty and
//! replaced by a set that runs clear, so the agent learns of the danger at the step it chose it,
//! and the episode goes on (shielded RL with punishment, after Alshiekh et al. 2018).

use std::sync::Arc;

use super::braking::braking_zones;
use super::observation::{OBS_VERSION, RACE_SPECS, observe_as, race_spec};
use super::reward::{Outcome, RewardConfig, RewardTerms, Snapshot, reward, snapshot};
use super::{Env, ObsSpec, StepInfo, Transition};
use crate::planner::WeightSet;
use crate::rng::Rng;
use crate::sim::campaign::scenario_at;
use crate::sim::shield::{check_horizon, choose, opponent_near};
use crate::sim::{End, EventKind, Mode, OVERTAKE_AHEAD_M, OpponentKind, Scenario, Setup, World};

/// A named weight set the agent can pick.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Action {
    /// Short name (`nr`, `ag`, `cd`, …).
    pub name: String,
    /// The weights.
    pub weights: WeightSet,
}

/// The paper's library: NR, AG, CD.
pub fn paper_library() -> Vec<Action> {
    [("nr", WeightSet::NR), ("ag", WeightSet::AG), ("cd", WeightSet::CD)]
        .into_iter()
        .map(|(name, weights)| Action { name: name.to_owned(), weights })
        .collect()
}

/// Episode settings.
#[derive(Clone, Debug, PartialEq)]
pub struct RaceEnvConfig {
    /// The weight sets the actions index.
    pub library: Vec<Action>,
    /// Reward weights.
    pub reward: RewardConfig,
    /// Steps before truncation (0.35 s each).
    pub max_steps: usize,
    /// Replace an opponent the ego is 100 m ahead of with a new one ahead, as the evaluation's
    /// scenarios do, so one episode holds several encounters; each overtake is rewarded.
    pub respawn: bool,
    /// Share of episodes (0–1) whose ego starts 80–300 m before a braking zone of the track
    /// ([`super::braking::braking_zones`], a drop of at least [`BRAKING_DROP_MPS`]) instead of
    /// anywhere on the lap, so the opponent ahead brakes for a corner early in the episode.
    pub braking_starts: f64,
    /// The observation layout's version (one of [`RACE_SPECS`]; default [`OBS_VERSION`]).
    pub obs_version: u32,
    /// A lookahead shield over the agent's choices in training (`None`: off, the default).
    pub shield: Option<TrainingShield>,
}

/// The training shield: near an opponent (as [`crate::sim::shield::opponent_near`] says) the
/// chosen set is held in a copy of the world for `horizon_s`; if that copy touches a car, the
/// step's reward loses `penalty` and the ego takes the first other set of the library (in library
/// order) that runs clear, or the one whose contact comes latest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrainingShield {
    /// How far ahead a choice is played, s (in (0, [`crate::sim::shield::MAX_HORIZON_S`]]).
    pub horizon_s: f64,
    /// Reward taken off a step whose chosen set runs into a car (≥ 0, in reward units: the
    /// failure penalty's).
    pub penalty: f64,
}

/// The raceline speed drop (m/s) that makes a braking zone for [`RaceEnvConfig::braking_starts`].
pub const BRAKING_DROP_MPS: f64 = 10.0;
/// Distance of a braking start before its zone, m (drawn uniformly).
const BRAKING_LEAD_M: (f64, f64) = (80.0, 300.0);

impl Default for RaceEnvConfig {
    fn default() -> RaceEnvConfig {
        RaceEnvConfig {
            library: paper_library(),
            reward: RewardConfig::default(),
            max_steps: 150,
            respawn: false,
            braking_starts: 0.0,
            obs_version: OBS_VERSION,
            shield: None,
        }
    }
}

/// The environment; [`Env::reset`] must come before the first [`Env::step`].
pub struct RaceEnv {
    setups: Vec<Arc<Setup>>,
    /// Each setup's braking zones (empty unless braking starts are on), m.
    zones: Vec<Vec<f64>>,
    config: RaceEnvConfig,
    /// The layout of `config.obs_version`.
    spec: ObsSpec,
    world: Option<World>,
    before: Snapshot,
    opponent: Option<u32>,
    steps: usize,
    /// The current opponent's overtake has been rewarded.
    passed: bool,
    /// Overtakes rewarded this episode.
    overtakes: usize,
    /// The last step's reward terms (for logs and tests).
    pub last_terms: RewardTerms,
}

impl RaceEnv {
    /// An environment over the tracks of `setups` (at least one).
    pub fn new(setups: Vec<Arc<Setup>>, config: RaceEnvConfig) -> Result<RaceEnv, String> {
        if setups.is_empty() {
            return Err("the training set has no track".to_owned());
        }
        if config.library.is_empty() {
            return Err("the action library is empty".to_owned());
        }
        if !(0.0..=1.0).contains(&config.braking_starts) {
            return Err(format!("braking_starts is {}, expected a share in 0–1", config.braking_starts));
        }
        if let Some(shield) = config.shield {
            check_horizon(shield.horizon_s).map_err(|e| format!("shield: {e}"))?;
            if !(shield.penalty.is_finite() && shield.penalty >= 0.0) {
                return Err(format!("shield penalty is {}, expected a number ≥ 0", shield.penalty));
            }
        }
        let spec = race_spec(config.obs_version).ok_or_else(|| {
            let known: Vec<String> = RACE_SPECS.iter().map(|s| s.version.to_string()).collect();
            format!("obs_version is {}, expected one of {}", config.obs_version, known.join(", "))
        })?;
        let zones = setups
            .iter()
            .map(|setup| match config.braking_starts > 0.0 {
                true => braking_zones(&setup.ego_reference, BRAKING_DROP_MPS),
                false => Vec::new(),
            })
            .collect();
        Ok(RaceEnv {
            setups,
            zones,
            config,
            spec,
            world: None,
            before: Snapshot { progress_m: 0.0, opponent: None },
            opponent: None,
            steps: 0,
            passed: false,
            overtakes: 0,
            last_terms: RewardTerms::default(),
        })
    }

    /// Overtakes rewarded in this episode so far.
    pub fn overtakes(&self) -> usize {
        self.overtakes
    }

    /// The current world (after a reset).
    pub fn world(&self) -> Option<&World> {
        self.world.as_ref()
    }

    /// Starts an episode of a given `scenario` on the `track`-th training setup (instead of one
    /// drawn from a seed); errors name the scenario field.
    pub fn reset_to(&mut self, track: usize, scenario: &Scenario) -> Result<Vec<f32>, String> {
        let setup = self.setups.get(track).ok_or_else(|| {
            format!("track index {track} is outside the {} training tracks", self.setups.len())
        })?;
        let world = World::driven(Arc::clone(setup), scenario)?;
        Ok(self.start(world))
    }

    fn start(&mut self, world: World) -> Vec<f32> {
        self.opponent = world.cars.get(1).map(|c| c.id);
        self.before = snapshot(&world, self.opponent);
        self.steps = 0;
        self.passed = false;
        self.overtakes = 0;
        let obs = observe_as(&world, &self.spec);
        self.world = Some(world);
        obs
    }

    /// The episode's world for `seed`.
    fn draw(&self, seed: u64) -> World {
        let mut rng = Rng::new(seed);
        let index = (rng.next_u64() % self.setups.len() as u64) as usize;
        let setup = &self.setups[index];
        let kind = if rng.next_f64() < 0.5 { OpponentKind::Raceline } else { OpponentKind::Reactive };
        let length = setup.ego_reference.length();
        let mut s = rng.uniform(0.0, length);
        // Drawn only with braking starts on (else there are no zones), so the default episodes
        // stay those of before.
        let zones = &self.zones[index];
        if !zones.is_empty() && rng.next_f64() < self.config.braking_starts {
            let zone = zones[(rng.next_u64() % zones.len() as u64) as usize];
            s = (zone - rng.uniform(BRAKING_LEAD_M.0, BRAKING_LEAD_M.1)).rem_euclid(length);
        }
        let mut scenario = scenario_at(setup, s, kind, Mode::Nr, &mut rng);
        scenario.respawn = self.config.respawn;
        // A drawn start lies within the room by construction, so this cannot fail for a
        // validated track; fall back to the start line if it ever does.
        World::driven(Arc::clone(setup), &scenario).unwrap_or_else(|_| {
            scenario.ego.s_m = 0.0;
            World::driven(Arc::clone(setup), &scenario).expect("a start on the raceline at s = 0")
        })
    }

    /// The training shield's check of the step's choice `chosen` (the ego has planned with it):
    /// whether holding it runs into a car within `horizon_s`; if it does, the ego re-plans
    /// with the set [`choose`] takes over the library (`chosen` first, then library order).
    fn shield(&self, world: &mut World, chosen: usize, horizon_s: f64) -> bool {
        let until_s = world.time_s() + horizon_s;
        let Some(contact) = world.collision_holding_planned(until_s) else { return false };
        let library = &self.config.library;
        let first = ((chosen, library[chosen].weights), Some(contact));
        let others = (0..library.len()).filter(|&i| i != chosen).map(|i| {
            world.set_ego_weights(library[i].weights);
            ((i, library[i].weights), world.collision_holding_planned(until_s))
        });
        let pick = choose(std::iter::once(first).chain(others)).map_or(chosen, |(i, _)| i);
        world.set_ego_weights(library[pick].weights);
        true
    }

    fn outcome(&self, world: &World, events_before: usize) -> Outcome {
        let failed = world.end == Some(End::Collision)
            || world.events[events_before..]
                .iter()
                .any(|e| matches!(e.kind, EventKind::OffTrack { car: 0, .. }));
        let passed = !self.passed
            && self
                .opponent
                .and_then(|id| super::reward::ego_minus(world, id))
                .is_some_and(|d| d >= OVERTAKE_AHEAD_M);
        if failed {
            Outcome::Failure
        } else if passed {
            Outcome::Success
        } else {
            Outcome::Running
        }
    }
}

impl Env for RaceEnv {
    fn spec(&self) -> ObsSpec {
        self.spec
    }

    fn actions(&self) -> usize {
        self.config.library.len()
    }

    fn reset(&mut self, seed: u64) -> Vec<f32> {
        let world = self.draw(seed);
        self.start(world)
    }

    fn step(&mut self, action: usize) -> Transition {
        let chosen = action.min(self.config.library.len() - 1);
        let mut world = self.world.take().expect("reset before step");
        world.set_ego_weights(self.config.library[chosen].weights);
        let shielded = match self.config.shield {
            Some(shield) if opponent_near(&world) => self.shield(&mut world, chosen, shield.horizon_s),
            _ => false,
        };
        let fallback = world.ego().plan.as_ref().is_some_and(|p| p.fallback.is_some());
        let events_before = world.events.len();
        world.step();
        self.steps += 1;
        let outcome = self.outcome(&world, events_before);
        self.passed |= outcome == Outcome::Success;
        self.overtakes += usize::from(outcome == Outcome::Success);
        let terms = reward(&self.config.reward, &self.before, &world, fallback, outcome);
        // A respawn replaces the opponent (new id) only once the ego is 100 m past it, long
        // after its overtake was rewarded: the new one is the next encounter, to be rewarded
        // on its own. The step of the swap pays no gap term (the old car is gone).
        let current = world.cars.get(1).map(|c| c.id);
        if current != self.opponent {
            self.opponent = current;
            self.passed = false;
        }
        self.before = snapshot(&world, self.opponent);
        self.last_terms = terms;
        // The overtake's reward is paid once, when it completes, and the episode goes on to its
        // step limit. Ending it there as a terminal state would charge the agent the future
        // progress it forgoes by overtaking; ending it as a truncation leaves the value of the
        // states after an overtake (never visited in training) to extrapolation, and a first run
        // learned to overvalue them and drive into collisions.
        let terminated = outcome == Outcome::Failure;
        let truncated = !terminated && (self.steps >= self.config.max_steps || world.end.is_some());
        let penalty = self.config.shield.filter(|_| shielded).map_or(0.0, |s| s.penalty);
        let transition = Transition {
            obs: observe_as(&world, &self.spec),
            reward: (terms.total() - penalty) as f32,
            terminated,
            truncated,
            info: StepInfo {
                success: self.overtakes > 0,
                collision: world.end == Some(End::Collision),
                shielded,
            },
        };
        self.world = Some(world);
        transition
    }
}
