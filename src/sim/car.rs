//! One car of the world: its role, its state, and how it moves through a step.

use super::collision::Footprint;
use super::scenario::OpponentKind;
use super::setup::Setup;
use crate::planner::{
    self, Continuation, Detail, FrenetState, Plan, PlanRequest, Prediction, ReferenceLine, WeightSet,
};
use crate::vehicle::Vehicle;

/// How planning cars predict the others.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PredictionKind {
    /// Constant speed along the current lateral offset.
    ConstantSpeed,
    /// The current speed scaled by the raceline's speed profile, along the current offset (see
    /// [`Prediction::along_profile`]).
    SpeedProfile,
    /// The rest of the other car's last plan, extrapolated by its polynomials past that plan's
    /// horizon (the paper's "fixed future path" of an opponent): one step old for the ego.
    LastPlan,
    /// The plan the other car has made at this step, from the same snapshot (its last plan
    /// until it has made one). The world gives it to the ego alone: opponents plan first
    /// (against the ego's last plan) and predict as with `LastPlan`, so the ego answers the
    /// move they make now instead of the one they made a step ago.
    CurrentPlan,
    /// `CurrentPlan`, and also how each reactive opponent in the ego's interaction zone would
    /// answer the ego's plan at the next step: the world plans that answer (from the opponent's
    /// state a step along its current plan, against the ego's plan) and the ego plans again
    /// against both. Opponents predict as with `LastPlan`. The default: a reactive car that
    /// moves across into the ego's path when the ego closes on it is foreseen a step before it
    /// moves, which `CurrentPlan` cannot see (the README's "Response as the default (session
    /// 26)" has the figures).
    #[default]
    Response,
}

impl PredictionKind {
    /// Every kind, in the order of [`PredictionKind::name`]'s list.
    pub const ALL: [PredictionKind; 5] = [
        PredictionKind::ConstantSpeed,
        PredictionKind::SpeedProfile,
        PredictionKind::LastPlan,
        PredictionKind::CurrentPlan,
        PredictionKind::Response,
    ];

    /// Its name on the command line and in JSON (`last-plan`, ...).
    pub fn name(self) -> &'static str {
        match self {
            PredictionKind::ConstantSpeed => "constant-speed",
            PredictionKind::SpeedProfile => "speed-profile",
            PredictionKind::LastPlan => "last-plan",
            PredictionKind::CurrentPlan => "current-plan",
            PredictionKind::Response => "response",
        }
    }

    /// How it predicts each car: `Response` predicts every car as `CurrentPlan` does (its
    /// answers are planned by the world on top); every other kind is itself.
    pub(crate) fn per_car(self) -> PredictionKind {
        match self {
            PredictionKind::Response => PredictionKind::CurrentPlan,
            kind => kind,
        }
    }

    /// The kind called `name`, or an error naming it and the known names.
    pub fn from_name(name: &str) -> Result<PredictionKind, String> {
        PredictionKind::ALL.into_iter().find(|k| k.name() == name).ok_or_else(|| {
            let names: Vec<&str> = PredictionKind::ALL.iter().map(|k| k.name()).collect();
            format!("prediction `{name}` must be one of {}", names.join(", "))
        })
    }
}

/// What a car is in the scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// The car under test.
    Ego,
    /// An opponent of the given kind.
    Opponent(OpponentKind),
}

/// A car in the world.
#[derive(Clone, Debug)]
pub struct Car {
    /// Unique within a run: 0 is the ego, opponents count up in order of appearance.
    pub id: u32,
    /// Ego or opponent.
    pub role: Role,
    /// State at the start of the current step (Frenet frame of the ego's reference line, whose
    /// geometry every car shares).
    pub state: FrenetState,
    /// The plan made from `state` (planning cars only).
    pub plan: Option<Plan>,
    /// The previous plan's rest from `state` on.
    pub continuation: Option<Continuation>,
    /// Weights it plans with.
    pub weights: WeightSet,
    /// When it appeared, s.
    pub spawned_at_s: f64,
    /// Whether the ego has got 15 m ahead of it.
    pub overtaken: bool,
    /// Footprint length, m.
    pub length_m: f64,
    /// Footprint width, m.
    pub width_m: f64,
}

impl Car {
    /// A car with `vehicle`'s footprint in `state`, planning with `weights`.
    pub fn new(
        id: u32,
        role: Role,
        vehicle: &Vehicle,
        state: FrenetState,
        weights: WeightSet,
        spawned_at_s: f64,
    ) -> Car {
        Car {
            id,
            role,
            state,
            plan: None,
            continuation: None,
            weights,
            spawned_at_s,
            overtaken: false,
            length_m: vehicle.length_m,
            width_m: vehicle.width_m,
        }
    }

    /// Whether it plans against the other cars (the ego and reactive opponents) or ignores them
    /// (non-reactive opponents: they follow the raceline and speed profile alone).
    pub fn reactive(&self) -> bool {
        self.role != Role::Opponent(OpponentKind::Raceline)
    }

    /// Its reference line (the ego's, or the same geometry with the opponent's speed profile).
    pub fn reference<'a>(&self, setup: &'a Setup) -> &'a ReferenceLine {
        match self.role {
            Role::Ego => &setup.ego_reference,
            Role::Opponent(_) => &setup.opponent_reference,
        }
    }

    /// Its vehicle model.
    pub fn vehicle<'a>(&self, setup: &'a Setup) -> &'a Vehicle {
        match self.role {
            Role::Ego => &setup.ego_vehicle,
            Role::Opponent(_) => &setup.opponent_vehicle,
        }
    }

    /// Its states at times `times` (s) into the current step, along its plan (extrapolated by
    /// the polynomials past the plan's horizon).
    pub fn states_at(&self, times: &[f64]) -> Vec<FrenetState> {
        match &self.plan {
            Some(plan) => times.iter().map(|&t| plan.state_at(t)).collect(),
            None => vec![self.state; times.len()],
        }
    }

    /// How another car, planning on `reference`, predicts it over `times` (s from now).
    pub fn prediction(&self, times: &[f64], kind: PredictionKind, reference: &ReferenceLine) -> Prediction {
        match (kind.per_car(), &self.continuation) {
            (PredictionKind::SpeedProfile, _) => {
                Prediction::along_profile(&self.state, times, reference, self.length_m, self.width_m)
            }
            (PredictionKind::CurrentPlan, _) if self.plan.is_some() => {
                Prediction::from_states(&self.states_at(times), self.length_m, self.width_m)
            }
            (PredictionKind::LastPlan | PredictionKind::CurrentPlan, Some(c)) => {
                let states: Vec<FrenetState> =
                    times.iter().map(|&t| FrenetState::along(&c.lon, &c.lat, t)).collect();
                Prediction::from_states(&states, self.length_m, self.width_m)
            }
            // Before its first step a car has no last plan yet.
            _ => Prediction::constant_speed(&self.state, times, self.length_m, self.width_m),
        }
    }

    /// Its footprint in `state`.
    pub fn footprint(&self, setup: &Setup, state: &FrenetState) -> Footprint {
        Footprint::of(self.reference(setup), state, self.length_m, self.width_m)
    }

    /// Radius of the circle holding its footprint, m.
    pub fn radius(&self) -> f64 {
        libm::hypot(0.5 * self.length_m, 0.5 * self.width_m)
    }

    /// Plans the current step against `predictions` (ignored by a non-reactive car), working
    /// out its candidates as far as `detail` asks.
    pub fn replan(&mut self, setup: &Setup, predictions: &[Prediction], detail: Detail) {
        let predictions = if self.reactive() { predictions } else { &[] };
        let request = PlanRequest {
            reference: self.reference(setup),
            vehicle: self.vehicle(setup),
            config: &setup.config,
            start: &self.state,
            opponents: predictions,
            weights: &self.weights,
            continuation: self.continuation.as_ref(),
        };
        // The last plan is replaced: its buffers take the new one's points.
        let spent = self.plan.take().map(|plan| plan.candidates).unwrap_or_default();
        self.plan = Some(planner::plan_reusing(&request, detail, spent));
    }

    /// A copy of it `dt` s along its plan, yet to plan that step: what [`Car::advance`] leaves,
    /// without copying the plan's candidate buffers (about 0.6 MB at 1200 candidates).
    pub fn a_step_on(&self, dt: f64) -> Car {
        let (state, continuation) = self.after(dt);
        Car { state, plan: None, continuation, ..*self }
    }

    /// Moves `dt` s along its plan.
    pub fn advance(&mut self, dt: f64) {
        (self.state, self.continuation) = self.after(dt);
    }

    /// Its state and continuation `dt` s along its plan (as they are, without a plan).
    fn after(&self, dt: f64) -> (FrenetState, Option<Continuation>) {
        match &self.plan {
            Some(plan) => (plan.state_at(dt), Some(plan.continuation(dt))),
            None => (self.state, self.continuation),
        }
    }
}
