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

use std::sync::Arc;

use super::observation::{RACE_SPEC, observe};
use super::reward::{Outcome, RewardConfig, RewardTerms, Snapshot, reward, snapshot};
use super::{Env, ObsSpec, StepInfo, Transition};
use crate::planner::WeightSet;
use crate::rng::Rng;
use crate::sim::campaign::scenario_at;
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
}

impl Default for RaceEnvConfig {
    fn default() -> RaceEnvConfig {
        RaceEnvConfig {
            library: paper_library(),
            reward: RewardConfig::default(),
            max_steps: 150,
            respawn: false,
        }
    }
}

/// The environment; [`Env::reset`] must come before the first [`Env::step`].
pub struct RaceEnv {
    setups: Vec<Arc<Setup>>,
    config: RaceEnvConfig,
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
        Ok(RaceEnv {
            setups,
            config,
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
        let obs = observe(&world);
        self.world = Some(world);
        obs
    }

    /// The episode's world for `seed`.
    fn draw(&self, seed: u64) -> World {
        let mut rng = Rng::new(seed);
        let setup = &self.setups[(rng.next_u64() % self.setups.len() as u64) as usize];
        let kind = if rng.next_f64() < 0.5 { OpponentKind::Raceline } else { OpponentKind::Reactive };
        let s = rng.uniform(0.0, setup.ego_reference.length());
        let mut scenario = scenario_at(setup, s, kind, Mode::Nr, &mut rng);
        scenario.respawn = self.config.respawn;
        // A drawn start lies within the room by construction, so this cannot fail for a
        // validated track; fall back to the start line if it ever does.
        World::driven(Arc::clone(setup), &scenario).unwrap_or_else(|_| {
            scenario.ego.s_m = 0.0;
            World::driven(Arc::clone(setup), &scenario).expect("a start on the raceline at s = 0")
        })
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
        RACE_SPEC
    }

    fn actions(&self) -> usize {
        self.config.library.len()
    }

    fn reset(&mut self, seed: u64) -> Vec<f32> {
        let world = self.draw(seed);
        self.start(world)
    }

    fn step(&mut self, action: usize) -> Transition {
        let weights = self.config.library[action.min(self.config.library.len() - 1)].weights;
        let mut world = self.world.take().expect("reset before step");
        world.set_ego_weights(weights);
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
        let transition = Transition {
            obs: observe(&world),
            reward: terms.total() as f32,
            terminated,
            truncated,
            info: StepInfo { success: self.overtakes > 0, collision: world.end == Some(End::Collision) },
        };
        self.world = Some(world);
        transition
    }
}
