//! Shipped-track setups and follower campaign scenarios for the shield and distillation tests.
//! Included with `#[path = "support/follower.rs"] mod follower;` by the test files that use it.

use std::sync::Arc;

use overtake::planner::PlannerConfig;
use overtake::sim::campaign::{self, CampaignSpec};
use overtake::sim::{Mode, OpponentKind, Scenario, Setup};

/// The setup of the shipped track `id` with the default planner.
pub fn shipped_setup(id: &str) -> Arc<Setup> {
    let track = overtake::track::shipped::shipped(id).unwrap().unwrap();
    Arc::new(Setup::new(id, track, PlannerConfig::default()).unwrap())
}

/// Scenario `index` of a 40-scenario campaign against the raceline follower on `setup`, seed 1,
/// mode rl.
pub fn follower_scenario(setup: &Setup, index: usize) -> Scenario {
    let spec = CampaignSpec {
        scenarios: 40,
        seed: 1,
        opponent: OpponentKind::Raceline,
        modes: vec![Mode::Rl],
        threads: 1,
    };
    campaign::scenario(setup, &spec, Mode::Rl, index)
}
