//! The world-step timing situation shared by the criterion benchmark (`benches/world.rs`) and
//! the wasm one (`scripts/bench-wasm`), so both time the same steps.

use std::sync::Arc;

use super::{Mode, OpponentKind, OpponentStart, Scenario, Setup, WeightSelector, World};
use crate::planner::fixture;

/// Steps the world has taken when it is timed: both cars have previous plans by then (the
/// steady state), and the ego is near enough to the car ahead for the shield to look ahead.
pub const WARM_STEPS: usize = 10;

/// The ego `WARM_STEPS` steps into a race from s = [`fixture::EGO_START_M`],
/// [`fixture::OPPONENT_GAP_M`] behind a reactive opponent, on `setup`'s track in `mode`
/// (`selector` chooses its weights in mode rl). Errors are [`World::for_mode`]'s.
pub fn behind_reactive(
    setup: Arc<Setup>,
    mode: Mode,
    selector: Option<&Arc<dyn WeightSelector>>,
) -> Result<World, String> {
    let mut scenario = Scenario::paper(&setup.track_id, OpponentKind::Reactive, mode);
    scenario.ego.s_m = fixture::EGO_START_M;
    scenario.opponents = vec![OpponentStart {
        kind: OpponentKind::Reactive,
        gap_m: fixture::OPPONENT_GAP_M,
        n_m: 0.0,
        v_mps: None,
    }];
    let mut world = World::for_mode(setup, &scenario, selector)?;
    for _ in 0..WARM_STEPS {
        world.step();
    }
    Ok(world)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::PlannerConfig;
    use crate::sim::shield::WATCH_AHEAD_M;
    use crate::track::shipped;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn the_timed_world_is_warm_and_within_the_shields_watch() {
        let track = shipped::shipped("yas_marina").unwrap().unwrap();
        let setup = Arc::new(Setup::new("yas_marina", track, PlannerConfig::default()).unwrap());
        let world = behind_reactive(Arc::clone(&setup), Mode::Nr, None).unwrap();
        assert_eq!(world.step, WARM_STEPS);
        assert!(world.end.is_none());
        let line = setup.ego_reference.line();
        let ahead_m = line.delta_s(world.ego().state.s, world.cars[1].state.s);
        // The shield looks ahead only with a car this near, so the shielded step does its work.
        assert!(ahead_m > 5.0 && ahead_m < WATCH_AHEAD_M, "opponent {ahead_m} m ahead");
        let err = behind_reactive(setup, Mode::Rl, None).err().unwrap();
        assert!(err.contains("mode rl"), "{err}");
    }
}
