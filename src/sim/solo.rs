//! One car on its own: the state it is in, the plan it follows, and the weights it plans with.
//! Shared by the single-car lap and the page's live view.

use crate::planner::{self, FrenetState, PLANNING_STEP_S, Plan, PlannerConfig, ReferenceLine, WeightSet};
use crate::vehicle::Vehicle;

/// A car driving alone with perfect tracking of its plans.
#[derive(Clone, Debug)]
pub struct SoloCar {
    /// The planner's reference line.
    pub reference: ReferenceLine,
    /// The car.
    pub vehicle: Vehicle,
    /// Sampling grid.
    pub config: PlannerConfig,
    /// Weights the next plan uses.
    pub weights: WeightSet,
    /// State at the start of the current step.
    pub state: FrenetState,
    /// The plan made from `state`.
    pub plan: Plan,
    /// The previous plan's trajectory from `state` on (none before the first step).
    pub continuation: Option<planner::Continuation>,
    /// Steps advanced so far.
    pub steps: usize,
}

impl SoloCar {
    /// A car at arc length `s` (m) on the raceline at the raceline's target speed, planned once.
    pub fn new(
        reference: ReferenceLine,
        vehicle: Vehicle,
        config: PlannerConfig,
        weights: WeightSet,
        s: f64,
    ) -> SoloCar {
        let state = FrenetState { s, s_dot: reference.road(s).v_ref, ..FrenetState::default() };
        let plan = planner::plan(&reference, &vehicle, &config, &state, &[], &weights);
        SoloCar { reference, vehicle, config, weights, state, plan, continuation: None, steps: 0 }
    }

    /// Plans the current step again (after a weight change).
    pub fn replan(&mut self) {
        self.plan = planner::plan_continuing(
            &self.reference,
            &self.vehicle,
            &self.config,
            &self.state,
            &[],
            &self.weights,
            self.continuation.as_ref(),
        );
    }

    /// Moves 0.35 s along the current plan and plans the next step.
    pub fn advance(&mut self) {
        self.state = self.plan.state_at(PLANNING_STEP_S);
        self.continuation = Some(self.plan.continuation(PLANNING_STEP_S));
        self.steps += 1;
        self.replan();
    }

    /// Simulated time since the start, s.
    pub fn time_s(&self) -> f64 {
        self.steps as f64 * PLANNING_STEP_S
    }
}
