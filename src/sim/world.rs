//! The multi-car world of the paper's Section III: an ego and opponents on a track. One step is
//! 0.35 s: every car has planned from its own state, then all advance 0.35 s along their chosen
//! trajectories (perfect tracking), checked for contact and track limits at sub-steps of at most
//! 0.05 s, and plan again.

use std::sync::Arc;

use super::car::{Car, PredictionKind, Role};
use super::collision::{Footprint, off_track_excess};
use super::digest::Digest;
use super::metrics::Metrics;
use super::scenario::{Mode, OpponentKind, OpponentStart, Scenario};
use super::selector::WeightSelector;
use super::setup::Setup;
use super::trace::TraceRow;
use super::zone::in_zone;
use crate::planner::{Detail, FrenetState, PLANNING_STEP_S, Prediction, ReferenceLine, WeightSet};
use crate::rng::Rng;
use crate::vehicle::Vehicle;

/// Longest interval between two contact checks, s.
pub const MAX_SUB_STEP_S: f64 = 0.05;
/// Largest relative displacement of two nearby cars between contact checks, m: well under a
/// car's width, so no contact can be stepped over.
const MAX_RELATIVE_DISPLACEMENT_M: f64 = 0.5;
/// The ego is past an opponent once this far ahead of it, m (the paper's overtake completion).
pub const OVERTAKE_AHEAD_M: f64 = 15.0;
/// A new opponent appears once the ego is this far ahead of the current one, m.
pub const RESPAWN_AHEAD_M: f64 = 100.0;
/// Where a respawned opponent appears ahead of the ego, m (drawn from the scenario's seed).
pub const RESPAWN_GAP_RANGE_M: (f64, f64) = (30.0, 80.0);
/// Its lateral offset from the raceline, m (drawn from the seed; clamped by [`spawn_offset`]).
pub const RESPAWN_OFFSET_RANGE_M: (f64, f64) = (-1.5, 1.5);
/// A scenario still running after this many steps ends (a car that stopped).
pub const MAX_STEPS: usize = 4000;

/// Something that happened between two steps.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// Simulated time, s.
    pub time_s: f64,
    /// What happened.
    pub kind: EventKind,
}

/// The kinds of [`Event`].
#[derive(Clone, Debug, PartialEq)]
pub enum EventKind {
    /// Two footprints overlapped: the cars' ids and centres (m).
    Collision {
        /// The two cars.
        cars: [u32; 2],
        /// Their centres at contact, m.
        positions: [[f64; 2]; 2],
    },
    /// A footprint left the track (first sub-step of a step on which it was outside).
    OffTrack {
        /// The car.
        car: u32,
        /// Its centre, m.
        position: [f64; 2],
        /// How far beyond the edge, m.
        excess_m: f64,
    },
    /// The ego got 15 m ahead of an opponent.
    Overtake {
        /// The opponent.
        car: u32,
        /// Seconds since the scenario start or the opponent's spawn.
        duration_s: f64,
    },
    /// A new opponent appeared ahead.
    Spawn {
        /// The new car.
        car: u32,
    },
}

/// Why a scenario ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    /// The ego covered the scenario's distance.
    Distance,
    /// Two cars touched.
    Collision,
    /// The step limit passed ([`MAX_STEPS`] unless [`World::set_step_limit`] changed it).
    StepLimit,
}

impl End {
    /// `distance`, `collision` or `step_limit`.
    pub fn name(self) -> &'static str {
        match self {
            End::Distance => "distance",
            End::Collision => "collision",
            End::StepLimit => "step_limit",
        }
    }
}

/// The world: cars, time, what happened, and the running metrics and digest.
#[derive(Clone, Debug)]
pub struct World {
    setup: Arc<Setup>,
    scenario: Scenario,
    /// The cars; `cars[0]` is the ego.
    pub cars: Vec<Car>,
    /// Steps taken.
    pub step: usize,
    /// Everything that happened so far.
    pub events: Vec<Event>,
    /// The ego's metrics so far.
    pub metrics: Metrics,
    /// Set once the scenario is over.
    pub end: Option<End>,
    /// The state trace, when recording (see [`World::record_trace`]).
    pub trace: Option<Vec<TraceRow>>,
    /// The index in the selector's library of the set the ego's current plan was made with
    /// (mode `rl`).
    pub selection: Option<usize>,
    rng: Rng,
    digest: Digest,
    next_id: u32,
    distance_m: f64,
    ego_start_s: f64,
    selector: Option<Arc<dyn WeightSelector>>,
    /// The caller plans the ego before each step ([`World::driven`]).
    driven: bool,
    ego_planned: bool,
    /// Steps after which the scenario ends ([`End::StepLimit`]).
    step_limit: usize,
    /// How far the ego's candidates are worked out (see [`World::show_candidates`]).
    ego_detail: Detail,
    /// The answers the ego's current plan was also made against (see [`World::ego_answers`]).
    ego_answers: Vec<(u32, Prediction)>,
}

impl World {
    /// The world of `scenario` on `setup`'s track, with every car planned once. Errors name the
    /// scenario field (a start outside the track's room, a speed above the car's maximum; mode
    /// `rl` without a selector).
    pub fn new(setup: Arc<Setup>, scenario: &Scenario) -> Result<World, String> {
        if scenario.mode == Mode::Rl {
            return Err("mode is rl, but no policy was given to select the weights".to_owned());
        }
        World::build(setup, scenario, None, false)
    }

    /// As [`World::new`], with `selector` choosing the ego's weights at every step (mode `rl`;
    /// any other mode's weights are replaced by the selector's too).
    pub fn with_selector(
        setup: Arc<Setup>,
        scenario: &Scenario,
        selector: Arc<dyn WeightSelector>,
    ) -> Result<World, String> {
        World::build(setup, scenario, Some(selector), false)
    }

    /// The world of `scenario`, with `selector` choosing the ego's weights when its mode is `rl`
    /// (an error names the mode when there is none) and ignored in every other mode.
    pub fn for_mode(
        setup: Arc<Setup>,
        scenario: &Scenario,
        selector: Option<&Arc<dyn WeightSelector>>,
    ) -> Result<World, String> {
        match (scenario.mode, selector) {
            (Mode::Rl, Some(selector)) => World::with_selector(setup, scenario, Arc::clone(selector)),
            (Mode::Rl, None) => Err("mode rl needs a policy to select the weights".to_owned()),
            _ => World::new(setup, scenario),
        }
    }

    /// As [`World::new`], but the caller gives the ego's weights before every step with
    /// [`World::set_ego_weights`] (an RL environment's action); a step without it keeps the last ones.
    /// The opponents are planned; the ego is not yet.
    pub fn driven(setup: Arc<Setup>, scenario: &Scenario) -> Result<World, String> {
        World::build(setup, scenario, None, true)
    }

    fn build(
        setup: Arc<Setup>,
        scenario: &Scenario,
        selector: Option<Arc<dyn WeightSelector>>,
        driven: bool,
    ) -> Result<World, String> {
        scenario.validate()?;
        if scenario.track != setup.track_id {
            return Err(format!(
                "track `{}` does not match the loaded track `{}`",
                scenario.track, setup.track_id
            ));
        }
        let reference = &setup.ego_reference;
        let length = reference.length();
        let ego_s = scenario.ego.s_m;
        if ego_s >= length {
            return Err(format!("ego.s_m is {ego_s}, must be below the lap length {length:.1} m"));
        }
        let ego_state = start_state(&setup, Role::Ego, ego_s, scenario.ego.n_m, scenario.ego.v_mps, "ego")?;
        let mut world = World {
            cars: vec![Car::new(0, Role::Ego, &setup.ego_vehicle, ego_state, scenario.mode.weights(), 0.0)],
            scenario: scenario.clone(),
            step: 0,
            events: Vec::new(),
            metrics: Metrics::default(),
            end: None,
            trace: None,
            rng: Rng::new(scenario.seed),
            digest: Digest::new(),
            next_id: 1,
            distance_m: scenario.distance_m.unwrap_or(length),
            ego_start_s: ego_s,
            selection: None,
            selector,
            driven,
            ego_planned: false,
            step_limit: MAX_STEPS,
            ego_detail: Detail::Choice,
            ego_answers: Vec::new(),
            setup,
        };
        for (i, o) in scenario.opponents.iter().enumerate() {
            world.add_opponent(o, &format!("opponents[{i}]"))?;
        }
        world.replan_all();
        world.hash_state();
        Ok(world)
    }

    /// Starts recording the state trace (the current step's rows included).
    pub fn record_trace(&mut self) {
        if self.trace.is_none() {
            self.trace = Some(Vec::new());
            self.push_trace_rows();
        }
    }

    /// The shared track, vehicles and reference lines.
    pub fn setup(&self) -> &Arc<Setup> {
        &self.setup
    }

    /// The scenario this world runs.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.step as f64 * PLANNING_STEP_S
    }

    /// The digest of the state trace so far (16 hex digits).
    pub fn digest(&self) -> String {
        self.digest.hex()
    }

    /// The ego.
    pub fn ego(&self) -> &Car {
        &self.cars[0]
    }

    /// Distance the ego has covered, m.
    pub fn ego_progress_m(&self) -> f64 {
        self.cars[0].state.s - self.ego_start_s
    }

    /// The scenario's distance, m.
    pub fn distance_m(&self) -> f64 {
        self.distance_m
    }

    /// Ends the scenario after `steps` steps instead of [`MAX_STEPS`] (at least 1): a run of
    /// several laps needs more than one lap's allowance. Not part of the scenario, so links and
    /// digests of every scenario that keeps the default are unchanged.
    pub fn set_step_limit(&mut self, steps: usize) {
        self.step_limit = steps.max(1);
    }

    /// The step after which the scenario ends.
    pub fn step_limit(&self) -> usize {
        self.step_limit
    }

    /// With `true`, the ego's plans work out every candidate ([`Detail::Full`]) so its whole
    /// fan can be drawn and explained, and its current plan is made again that way; with
    /// `false` (the default) every car plans with [`Detail::Choice`], which stops hopeless
    /// candidates early. The chosen trajectories, and so the run and its digest, are the same
    /// either way.
    pub fn show_candidates(&mut self, on: bool) {
        self.ego_detail = if on { Detail::Full } else { Detail::Choice };
        if on && self.cars[0].plan.is_some() {
            self.plan_ego();
        }
    }

    /// Uses `weights` for the ego from now on and plans its current step again (in a
    /// [`World::driven`] world: the caller's action for the coming step).
    pub fn set_ego_weights(&mut self, weights: WeightSet) {
        self.cars[0].weights = weights;
        self.plan_ego();
        self.ego_planned = true;
    }

    /// Hands the ego's weights to `selector` from now on (it picks the current step's set at
    /// once and the ego re-plans with it), or with `None` takes them back: the ego keeps the
    /// last selected weights until [`World::set_ego_weights`] and `selection` is cleared. The
    /// page switches a running race into and out of mode `rl` this way.
    pub fn set_selector(&mut self, selector: Option<Arc<dyn WeightSelector>>) {
        self.selector = selector;
        match self.selector.as_ref().map(|s| s.select(self)) {
            Some((index, weights)) => {
                self.selection = Some(index);
                self.set_ego_weights(weights);
            }
            None => self.selection = None,
        }
    }

    /// Advances 0.35 s (nothing once the scenario is over).
    pub fn step(&mut self) {
        if self.end.is_some() {
            return;
        }
        if self.driven && !self.ego_planned {
            self.set_ego_weights(self.cars[0].weights);
        }
        self.metrics.fallback_steps +=
            usize::from(self.cars[0].plan.as_ref().is_some_and(|p| p.fallback.is_some()));
        let collided = self.move_cars();
        self.step += 1;
        self.metrics.steps = self.step;
        if collided {
            self.end = Some(End::Collision);
        } else if self.metrics.lap_time_s.is_some() {
            self.end = Some(End::Distance);
        } else if self.step >= self.step_limit {
            self.end = Some(End::StepLimit);
        }
        if self.end.is_none() {
            self.respawn();
            self.replan_all();
        }
        self.hash_state();
    }

    /// Runs to the end of the scenario.
    pub fn run(&mut self) {
        while self.end.is_none() {
            self.step();
        }
    }

    /// Moves every car along its plan through the step, checking contacts, track limits,
    /// overtakes and the distance at sub-steps; returns whether two cars touched. On contact the
    /// cars stay where they touched.
    fn move_cars(&mut self) -> bool {
        let sub_steps = self.sub_steps();
        let h = PLANNING_STEP_S / sub_steps as f64;
        let t0 = self.time_s();
        let mut off_track = vec![false; self.cars.len()];
        let mut previous_progress = self.ego_progress_m();
        let times: Vec<f64> = (1..=sub_steps).map(|j| h * j as f64).collect();
        let paths: Vec<Vec<FrenetState>> = self.cars.iter().map(|c| c.states_at(&times)).collect();
        for (j, &t) in times.iter().enumerate() {
            let states: Vec<FrenetState> = paths.iter().map(|p| p[j]).collect();
            let prints: Vec<Footprint> =
                self.cars.iter().zip(&states).map(|(c, st)| c.footprint(&self.setup, st)).collect();
            for (i, car) in self.cars.iter().enumerate() {
                let excess =
                    off_track_excess(car.reference(&self.setup), &states[i], car.length_m, car.width_m);
                if excess > 0.0 && !off_track[i] {
                    off_track[i] = true;
                    let p = prints[i].centre;
                    self.events.push(Event {
                        time_s: t0 + t,
                        kind: EventKind::OffTrack { car: car.id, position: [p.x, p.y], excess_m: excess },
                    });
                }
            }
            for i in 1..self.cars.len() {
                let gap = prints[0].centre.distance(prints[i].centre);
                self.metrics.min_gap_m = self.metrics.min_gap_m.min(gap);
                let car = &mut self.cars[i];
                if !car.overtaken && states[0].s - states[i].s >= OVERTAKE_AHEAD_M {
                    car.overtaken = true;
                    let duration_s = t0 + t - car.spawned_at_s;
                    self.metrics.overtake_times_s.push(duration_s);
                    self.events.push(Event {
                        time_s: t0 + t,
                        kind: EventKind::Overtake { car: car.id, duration_s },
                    });
                }
            }
            let progress = states[0].s - self.ego_start_s;
            if self.metrics.lap_time_s.is_none() && progress >= self.distance_m {
                // Linear within the sub-step (≤ 0.05 s): the error is far below the step.
                let f = (self.distance_m - previous_progress) / (progress - previous_progress);
                self.metrics.lap_time_s = Some(t0 + t - h + h * f);
            }
            previous_progress = progress;
            if let Some((a, b)) = first_contact(&prints) {
                let (pa, pb) = (prints[a].centre, prints[b].centre);
                self.events.push(Event {
                    time_s: t0 + t,
                    kind: EventKind::Collision {
                        cars: [self.cars[a].id, self.cars[b].id],
                        positions: [[pa.x, pa.y], [pb.x, pb.y]],
                    },
                });
                self.metrics.collision = true;
                self.metrics.collision_time_s = Some(t0 + t);
                for (car, st) in self.cars.iter_mut().zip(states) {
                    car.state = st;
                }
                self.metrics.off_track_steps += usize::from(off_track[0]);
                return true;
            }
        }
        self.metrics.off_track_steps += usize::from(off_track[0]);
        for car in &mut self.cars {
            car.advance(PLANNING_STEP_S);
        }
        false
    }

    /// Sub-steps for this step: at least 0.35 / 0.05, more when two cars that could meet close
    /// fast, so neither moves more than 0.5 m relative to the other between checks.
    fn sub_steps(&self) -> usize {
        let minimum = (PLANNING_STEP_S / MAX_SUB_STEP_S).ceil() as usize;
        let mut needed = minimum;
        for (i, a) in self.cars.iter().enumerate() {
            for b in &self.cars[i + 1..] {
                let (sa, sb) = (&a.state, &b.state);
                let reach = a.radius() + b.radius() + (sa.s_dot.abs() + sb.s_dot.abs()) * PLANNING_STEP_S;
                if self.setup.ego_reference.line().delta_s(sa.s, sb.s).abs() > reach {
                    continue;
                }
                let relative = (sa.s_dot - sb.s_dot).abs() + (sa.n_dot - sb.n_dot).abs();
                let n = (relative * PLANNING_STEP_S / MAX_RELATIVE_DISPLACEMENT_M).ceil() as usize;
                needed = needed.max(n);
            }
        }
        needed
    }

    /// Replaces every opponent the ego is more than 100 m ahead of (when respawn is on) with a
    /// new one ahead of the ego, of the same kind.
    fn respawn(&mut self) {
        if !self.scenario.respawn {
            return;
        }
        let ego_s = self.cars[0].state.s;
        let mut i = 1;
        while i < self.cars.len() {
            if ego_s - self.cars[i].state.s > RESPAWN_AHEAD_M {
                let kind = match self.cars[i].role {
                    Role::Opponent(kind) => kind,
                    Role::Ego => OpponentKind::Raceline,
                };
                self.cars.remove(i);
                let gap_m = self.rng.uniform(RESPAWN_GAP_RANGE_M.0, RESPAWN_GAP_RANGE_M.1);
                let drawn = self.rng.uniform(RESPAWN_OFFSET_RANGE_M.0, RESPAWN_OFFSET_RANGE_M.1);
                let (reference, vehicle) = (&self.setup.opponent_reference, &self.setup.opponent_vehicle);
                let n_m = spawn_offset(reference, vehicle, ego_s + gap_m, drawn);
                let spec = OpponentStart { kind, gap_m, n_m, v_mps: None };
                // A respawn starts within the room by construction (the offset is clamped there).
                if self.add_opponent(&spec, "respawn").is_ok() {
                    let id = self.cars.last().map_or(0, |c| c.id);
                    self.events.push(Event { time_s: self.time_s(), kind: EventKind::Spawn { car: id } });
                }
            } else {
                i += 1;
            }
        }
    }

    /// Adds an opponent `spec.gap_m` ahead of the ego; `field` names it in errors.
    fn add_opponent(&mut self, spec: &OpponentStart, field: &str) -> Result<(), String> {
        let s = self.cars[0].state.s + spec.gap_m;
        let role = Role::Opponent(spec.kind);
        let state = start_state(&self.setup, role, s, spec.n_m, spec.v_mps, field)?;
        let vehicle = &self.setup.opponent_vehicle;
        let car = Car::new(self.next_id, role, vehicle, state, WeightSet::NR, self.time_s());
        self.next_id += 1;
        self.cars.push(car);
        Ok(())
    }

    /// Every other car as car `index` predicts it.
    fn predictions_for(&self, index: usize) -> Vec<Prediction> {
        let times = self.setup.config.times();
        let reference = self.cars[index].reference(&self.setup);
        // Only the ego leaves room for a car ahead braking harder than predicted.
        let slack = if index == 0 { self.setup.config.costs.ego_braking_slack_mps2 } else { 0.0 };
        // Opponents plan before the ego, so only the ego can see plans made at this step.
        let kind = match self.setup.prediction.per_car() {
            PredictionKind::CurrentPlan if index != 0 => PredictionKind::LastPlan,
            kind => kind,
        };
        self.cars
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != index)
            .map(|(_, other)| other.prediction(&times, kind, reference).with_braking_slack(&times, slack))
            .collect()
    }

    /// Plans every planning car from the current states (all see the same snapshot); a
    /// selector first picks the ego's weights, and a driven world leaves the ego to its caller.
    fn replan_all(&mut self) {
        let predictions = self.opponent_predictions();
        if let Some((index, weights)) = self.selector.as_ref().map(|s| s.select(self)) {
            self.selection = Some(index);
            self.cars[0].weights = weights;
        }
        self.plan_selected(&predictions);
    }

    /// What each opponent plans against, from the step's snapshot (nothing for a follower,
    /// which ignores the others).
    fn opponent_predictions(&self) -> Vec<Vec<Prediction>> {
        (1..self.cars.len())
            .map(|i| if self.cars[i].reactive() { self.predictions_for(i) } else { Vec::new() })
            .collect()
    }

    /// The rest of [`World::replan_all`] once the ego's weights are chosen: the opponents plan
    /// against `predictions` (theirs, from the step's snapshot), then the ego.
    fn plan_selected(&mut self, predictions: &[Vec<Prediction>]) {
        let setup = Arc::clone(&self.setup);
        for (car, predictions) in self.cars.iter_mut().skip(1).zip(predictions) {
            car.replan(&setup, predictions, Detail::Choice);
        }
        // The ego plans last: with `CurrentPlan` it predicts the plans just made.
        if !self.driven {
            self.plan_ego();
        }
        self.ego_planned = !self.driven;
    }

    /// While a selector chooses (inside a step's planning, as [`WeightSelector::select`] sees
    /// the world): a copy of the world that goes on from here as if the selector had returned
    /// `weights` and the ego held them from then on, run until `until_s` (s, world time) or its
    /// end. Returns the copy's collision time (s), or `None` if it ran clear. The copy has no
    /// selector and draws its respawns from its own copy of the world's generator, so it is the
    /// world's own future under that choice, to the bit.
    pub fn collision_holding(&self, weights: WeightSet, until_s: f64) -> Option<f64> {
        let mut world = self.lookahead_copy();
        world.cars[0].weights = weights;
        let predictions = world.opponent_predictions();
        world.plan_selected(&predictions);
        world.contact_until(until_s)
    }

    /// In a driven world whose ego has planned this step ([`World::set_ego_weights`], before
    /// [`World::step`]): a copy that goes on from here with the ego holding its current weights,
    /// run until `until_s` (s, world time) or its end. Returns the copy's collision time (s), or
    /// `None` if it ran clear. As [`World::collision_holding`], the copy is the world's own
    /// future under that choice, to the bit; this is the check the training shield
    /// (`rl::race_env`) makes between steps, where `collision_holding` is the one a selector
    /// makes inside a step's planning.
    pub fn collision_holding_planned(&self, until_s: f64) -> Option<f64> {
        self.lookahead_copy().contact_until(until_s)
    }

    /// A copy to look ahead in: no selector (the ego holds its weights), no selection or trace,
    /// and the ego planning as a choice, whatever detail the page asked of this world.
    fn lookahead_copy(&self) -> World {
        let mut world = self.clone();
        world.selector = None;
        world.selection = None;
        world.trace = None;
        world.ego_detail = Detail::Choice;
        world
    }

    /// Steps until `until_s` (s, world time) or the end; the collision time if it collided.
    fn contact_until(mut self, until_s: f64) -> Option<f64> {
        while self.end.is_none() && self.time_s() < until_s - 1e-9 {
            self.step();
        }
        self.metrics.collision_time_s.filter(|_| self.metrics.collision)
    }

    /// Plans the ego's current step against the others' predictions; with
    /// [`PredictionKind::Response`], then again against those and the answers of the reactive
    /// opponents near it to the plan it made first.
    fn plan_ego(&mut self) {
        let setup = Arc::clone(&self.setup);
        let mut predictions = self.predictions_for(0);
        self.cars[0].replan(&setup, &predictions, self.ego_detail);
        self.ego_answers.clear();
        if setup.prediction == PredictionKind::Response {
            self.ego_answers = self.answers_to_ego();
            if !self.ego_answers.is_empty() {
                predictions.extend(self.ego_answers.iter().map(|(_, answer)| answer.clone()));
                self.cars[0].replan(&setup, &predictions, self.ego_detail);
            }
        }
    }

    /// Under [`PredictionKind::Response`], each reactive opponent's predicted answer to the
    /// ego's first plan of this step, which the ego's current plan was made against besides the
    /// opponents' current plans: (the opponent's [`Car::id`], its answer over the planner's
    /// times). Empty under the other predictions, and when no reactive opponent is in the ego's
    /// interaction zone.
    pub fn ego_answers(&self) -> &[(u32, Prediction)] {
        &self.ego_answers
    }

    /// How each reactive opponent in the ego's interaction zone would plan at the next step if
    /// the ego kept its current plan: from its state a step along its own current plan, against
    /// the ego's and the others' plans from there, as each would see them as last plans then.
    /// Each answer is over the ego's times: the opponent's current plan for the first step,
    /// then the answer.
    fn answers_to_ego(&self) -> Vec<(u32, Prediction)> {
        let times = self.setup.config.times();
        let later: Vec<f64> = times.iter().map(|t| t + PLANNING_STEP_S).collect();
        let line = self.setup.ego_reference.line();
        let ego_s = self.cars[0].state.s;
        let mut answers = Vec::new();
        for (i, car) in self.cars.iter().enumerate().skip(1) {
            let Some(plan) = car.plan.as_ref() else { continue };
            if !car.reactive() || !in_zone(line.delta_s(car.state.s, ego_s)) {
                continue;
            }
            let others: Vec<Prediction> = (self.cars.iter().enumerate())
                .filter(|&(j, _)| j != i)
                .map(|(_, other)| {
                    Prediction::from_states(&other.states_at(&later), other.length_m, other.width_m)
                })
                .collect();
            let mut next = car.a_step_on(PLANNING_STEP_S);
            next.replan(&self.setup, &others, Detail::Choice);
            let Some(answer) = next.plan.as_ref() else { continue };
            let states: Vec<FrenetState> = times
                .iter()
                .map(|&t| {
                    if t < PLANNING_STEP_S { plan.state_at(t) } else { answer.state_at(t - PLANNING_STEP_S) }
                })
                .collect();
            answers.push((car.id, Prediction::from_states(&states, car.length_m, car.width_m)));
        }
        answers
    }

    /// Adds every car's row at the current step to the trace.
    fn push_trace_rows(&mut self) {
        let time_s = self.time_s();
        let rows: Vec<TraceRow> = self
            .cars
            .iter()
            .map(|car| {
                let st = &car.state;
                let print = car.footprint(&self.setup, st);
                let kappa = car.reference(&self.setup).line().at(st.s).kappa;
                let (terms, total, fallback) = match &car.plan {
                    Some(p) => (
                        p.candidates.terms[p.chosen].as_array(),
                        p.candidates.total[p.chosen],
                        p.fallback.is_some(),
                    ),
                    None => ([0.0; 5], 0.0, false),
                };
                TraceRow {
                    time_s,
                    car: car.id,
                    role: match car.role {
                        Role::Ego => "ego",
                        Role::Opponent(kind) => kind.name(),
                    },
                    s: st.s,
                    n: st.n,
                    x: print.centre.x,
                    y: print.centre.y,
                    heading: libm::atan2(print.forward.y, print.forward.x),
                    v: st.speed(kappa),
                    a: st.s_ddot,
                    mode: mode_name(&car.weights),
                    terms,
                    total,
                    fallback,
                }
            })
            .collect();
        if let Some(trace) = &mut self.trace {
            trace.extend(rows);
        }
    }

    /// Adds the current state of every car to the digest (and the trace when recording).
    fn hash_state(&mut self) {
        if self.trace.is_some() {
            self.push_trace_rows();
        }
        self.digest.write_u64(self.step as u64);
        for car in &self.cars {
            self.digest.write_u64(u64::from(car.id));
            let st = &car.state;
            for x in [st.s, st.s_dot, st.s_ddot, st.n, st.n_dot, st.n_ddot] {
                self.digest.write_f64(x);
            }
            self.digest.write_u64(car.plan.as_ref().map_or(u64::MAX, |p| p.chosen as u64));
        }
    }
}

/// The preset name of `weights`, or `custom`.
fn mode_name(weights: &WeightSet) -> &'static str {
    [(WeightSet::NR, "nr"), (WeightSet::AG, "ag"), (WeightSet::CD, "cd")]
        .iter()
        .find(|(w, _)| w == weights)
        .map_or("custom", |(_, name)| name)
}

/// The first pair of overlapping footprints (lowest indices first), if any.
fn first_contact(prints: &[Footprint]) -> Option<(usize, usize)> {
    for (i, a) in prints.iter().enumerate() {
        for (j, b) in prints.iter().enumerate().skip(i + 1) {
            if a.centre.distance(b.centre) <= a.radius() + b.radius() && a.overlaps(b) {
                return Some((i, j));
            }
        }
    }
    None
}

/// A car's start state at arc length `s`: offset `n` (must lie within the room at s) and speed
/// `v` (default: its reference's target speed there).
fn start_state(
    setup: &Setup,
    role: Role,
    s: f64,
    n: f64,
    v: Option<f64>,
    field: &str,
) -> Result<FrenetState, String> {
    let (reference, vehicle) = match role {
        Role::Ego => (&setup.ego_reference, &setup.ego_vehicle),
        Role::Opponent(_) => (&setup.opponent_reference, &setup.opponent_vehicle),
    };
    let road = reference.road(s);
    let half = 0.5 * vehicle.width_m;
    let (lo, hi) = (half - road.w_right, road.w_left - half);
    if !(lo..=hi).contains(&n) {
        return Err(format!(
            "{field}.n_m is {n}, outside the track's room {lo:.2}..={hi:.2} m at s = {:.1} m",
            reference.line().wrap(s)
        ));
    }
    let default_speed = v.is_none();
    let v = v.unwrap_or_else(|| spawn_speed(reference, s));
    if v > vehicle.v_max_mps {
        return Err(format!("{field}.v_mps is {v}, above the car's maximum {} m/s", vehicle.v_max_mps));
    }
    // A car starts doing what its speed asks for: at its default speed on the profile, it
    // brakes as the profile does in a braking zone, and accelerates as it does unless a braking
    // zone comes within the horizon; otherwise it brakes as hard as it must to meet the profile
    // ahead (at most [`SPAWN_BRAKING_MPS2`], which a default speed never needs more than).
    // Started at zero acceleration in a braking zone, or at full acceleration just before one,
    // no quartic sheds the speed the profile sheds in the first second, and every candidate of
    // the car's first plan fails the gg check.
    let need = start_braking(reference, s, v);
    let s_ddot = if default_speed && v == road.v_ref && (road.a_ref <= 0.0 || need == 0.0) {
        road.a_ref
    } else {
        -need.min(SPAWN_BRAKING_MPS2)
    };
    Ok(FrenetState { s, s_dot: v.max(0.1), s_ddot, n, ..FrenetState::default() })
}

/// Deceleration a car starting at its default speed needs at most to meet its speed profile
/// over its first plan's horizon, m/s²: about a third of a racing car's braking, so its first
/// plan's quartics have room to brake and turn in at once.
const SPAWN_BRAKING_MPS2: f64 = 5.0;
/// How far ahead [`spawn_speed`] looks, s of travel (the planner's horizon).
const SPAWN_SPEED_LOOK_S: f64 = 3.0;

/// The default start speed at arc length `s` (m) on `reference`, m/s: its target speed there,
/// or less just before a braking zone, so that braking at [`SPAWN_BRAKING_MPS2`] meets the
/// profile everywhere over the next [`SPAWN_SPEED_LOOK_S`]. A car spawned at full target speed
/// at the top of a braking zone must brake at the limit at once, which no candidate starting
/// from rest acceleration does: its first plans all fail the gg check.
pub fn spawn_speed(reference: &ReferenceLine, s: f64) -> f64 {
    let v_here = reference.road(s).v_ref;
    distances_ahead(v_here * SPAWN_SPEED_LOOK_S).fold(v_here, |v, d| {
        let v_there = reference.road(s + d).v_ref;
        v.min(libm::sqrt(v_there * v_there + 2.0 * SPAWN_BRAKING_MPS2 * d))
    })
}

/// The deceleration (m/s², ≥ 0) a car at arc length `s` (m) and speed `v` (m/s) on `reference`
/// needs to meet the target speed everywhere over the next [`SPAWN_SPEED_LOOK_S`] of travel.
pub fn start_braking(reference: &ReferenceLine, s: f64, v: f64) -> f64 {
    distances_ahead(v.max(0.0) * SPAWN_SPEED_LOOK_S).skip(1).fold(0.0, |need: f64, d| {
        let there = reference.road(s + d).v_ref;
        need.max((v * v - there * there) / (2.0 * d))
    })
}

/// Distances from 0 to `span` (m, both included), evenly spaced at most [`SPAWN_SAMPLE_STEP_M`]
/// apart: where the start-state rules read the road ahead.
fn distances_ahead(span: f64) -> impl Iterator<Item = f64> {
    let samples = (span / SPAWN_SAMPLE_STEP_M).ceil() as usize + 1;
    (0..samples).map(move |q| span * q as f64 / (samples - 1).max(1) as f64)
}

/// How far ahead a spawn offset must stay inside the planner's band, s of travel: the first
/// plan's candidates cannot move sideways much sooner than that.
const SPAWN_ROOM_LOOK_S: f64 = 1.0;
/// Extra distance from the planner's band kept by a spawn offset, m (also covers the road's
/// narrowing between two of [`spawn_offset`]'s samples).
const SPAWN_ROOM_MARGIN_M: f64 = 0.05;
/// Largest spacing of the road samples of the start-state rules, m.
const SPAWN_SAMPLE_STEP_M: f64 = 2.0;

/// `n` (m) clamped to where a car of `vehicle` starting at arc length `s` (m) at its default
/// speed ([`spawn_speed`]) has room for its planner's track limits over its next
/// [`SPAWN_ROOM_LOOK_S`]: the narrowest room on either side, less the car's clearance and a
/// small margin. 0 (the reference line) where there is no such room.
pub fn spawn_offset(reference: &ReferenceLine, vehicle: &Vehicle, s: f64, n: f64) -> f64 {
    let reach = vehicle.clearance_m() + SPAWN_ROOM_MARGIN_M;
    let span = spawn_speed(reference, s).max(0.0) * SPAWN_ROOM_LOOK_S;
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for d in distances_ahead(span) {
        let road = reference.road(s + d);
        lo = lo.max(reach - road.w_right);
        hi = hi.min(road.w_left - reach);
    }
    if lo < hi { n.clamp(lo, hi) } else { 0.0 }
}
