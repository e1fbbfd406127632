//! The multi-car World on the shipped oval: contacts between steps, overtake timing, respawn,
//! validation, campaign rows and determinism; natively and in Node (the shipped tracks are built
//! into the library).

use std::sync::Arc;

use overtake::planner::{self, Detail, PLANNING_STEP_S, PlanRequest, PlannerConfig, Prediction, WeightSet};
use overtake::sim::campaign::{self, CampaignSpec};
use overtake::sim::{
    Car, EgoStart, End, EventKind, Mode, OVERTAKE_AHEAD_M, OpponentKind, OpponentStart, PredictionKind,
    RESPAWN_GAP_RANGE_M, Scenario, Setup, World,
};
use overtake::track::shipped;
use wasm_bindgen_test::wasm_bindgen_test;

fn oval() -> Arc<Setup> {
    let track = shipped::shipped("oval").unwrap().unwrap();
    Arc::new(Setup::new("oval", track, PlannerConfig::default()).unwrap())
}

fn scenario(mode: Mode, opponent: OpponentStart) -> Scenario {
    Scenario {
        track: "oval".to_owned(),
        seed: 7,
        ego: EgoStart { s_m: 0.0, n_m: 0.0, v_mps: None },
        mode,
        opponents: vec![opponent],
        respawn: true,
        distance_m: None,
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn a_fast_car_running_through_a_slow_one_is_caught_between_steps() {
    let setup = oval();
    // An ego blind to others (no proximity or collision cost) 25 m behind a car at 5 m/s: it
    // closes at about 40 m/s, 14 m per step, almost three car lengths.
    let blind = WeightSet { raceline: 1.0, velocity: 1.0, acceleration: 1.0, proximity: 0.0, collision: 0.0 };
    let slow = OpponentStart { kind: OpponentKind::Raceline, gap_m: 25.0, n_m: 0.0, v_mps: Some(5.0) };
    let mut world = World::new(Arc::clone(&setup), &scenario(Mode::Custom(blind), slow)).unwrap();
    let closing = world.cars[0].state.s_dot - world.cars[1].state.s_dot;
    assert!(closing * PLANNING_STEP_S > 2.0 * world.cars[0].length_m, "closing at {closing} m/s");
    world.run();
    assert_eq!(world.end, Some(End::Collision));
    let t = world.metrics.collision_time_s.unwrap();
    let into_step = t - PLANNING_STEP_S * (t / PLANNING_STEP_S).floor();
    assert!(into_step > 1e-9 && into_step < PLANNING_STEP_S - 1e-9, "contact at {t} s, on a step boundary");
    let contact = world.events.iter().find(|e| matches!(e.kind, EventKind::Collision { .. })).unwrap();
    assert_eq!(contact.time_s, t);
    // The cars stay where they touched: their footprints overlap.
    let prints: Vec<_> = world.cars.iter().map(|c| c.footprint(world.setup(), &c.state)).collect();
    assert!(prints[0].overlaps(&prints[1]));
}

#[wasm_bindgen_test(unsupported = test)]
fn overtakes_are_timed_from_the_spawn_and_a_new_opponent_appears_100_m_on() {
    let setup = oval();
    // A slow reactive opponent offset to the left: CD passes it, then meets respawned ones.
    let slow = OpponentStart { kind: OpponentKind::Reactive, gap_m: 30.0, n_m: 2.5, v_mps: Some(25.0) };
    let mut world = World::new(Arc::clone(&setup), &scenario(Mode::Cd, slow)).unwrap();
    world.record_trace();
    world.run();
    assert_eq!(world.end, Some(End::Distance), "{:?}", world.metrics);
    let trace = world.trace.as_ref().unwrap();
    let gap_at = |time: f64, opponent: u32| {
        let ego = trace.iter().find(|r| r.car == 0 && (r.time_s - time).abs() < 1e-9)?;
        let opp = trace.iter().find(|r| r.car == opponent && (r.time_s - time).abs() < 1e-9)?;
        Some(ego.s - opp.s)
    };
    let mut spawned_at = [(1u32, 0.0)].to_vec();
    for event in &world.events {
        match event.kind {
            EventKind::Spawn { car } => {
                spawned_at.push((car, event.time_s));
                // It appears ahead of the ego within the respawn range.
                let gap = -gap_at(event.time_s, car).unwrap();
                assert!((RESPAWN_GAP_RANGE_M.0..=RESPAWN_GAP_RANGE_M.1).contains(&gap), "spawn gap {gap}");
                let previous = spawned_at[spawned_at.len() - 2].0;
                let before = event.time_s - PLANNING_STEP_S;
                assert!(gap_at(before, previous).unwrap() <= 100.0 + 1e-9);
            }
            EventKind::Overtake { car, duration_s } => {
                let spawn = spawned_at.iter().find(|(id, _)| *id == car).unwrap().1;
                assert!((duration_s - (event.time_s - spawn)).abs() < 1e-9);
                // 15 m ahead is first reached within the step ending after the event.
                let step_start = PLANNING_STEP_S * ((event.time_s - 1e-9) / PLANNING_STEP_S).floor();
                assert!(gap_at(step_start, car).unwrap() < OVERTAKE_AHEAD_M);
                if let Some(after) = gap_at(step_start + PLANNING_STEP_S, car) {
                    assert!(after >= OVERTAKE_AHEAD_M);
                }
            }
            _ => {}
        }
    }
    assert!(world.metrics.overtakes() >= 2, "{:?}", world.metrics.overtake_times_s);
    assert!(spawned_at.len() >= 2, "no respawn: {:?}", world.events);
    assert_eq!(world.cars.len(), 2);
}

#[wasm_bindgen_test(unsupported = test)]
fn starts_outside_the_track_or_the_lap_are_rejected_naming_the_field() {
    let setup = oval();
    let ok = OpponentStart { kind: OpponentKind::Reactive, gap_m: 60.0, n_m: 0.0, v_mps: None };
    let mut bad = scenario(Mode::Nr, OpponentStart { n_m: 25.0, ..ok });
    let err = World::new(Arc::clone(&setup), &bad).unwrap_err();
    assert!(err.contains("opponents[0].n_m is 25") && err.contains("room"), "{err}");
    bad = scenario(Mode::Nr, ok);
    bad.ego.s_m = 9000.0;
    assert!(World::new(Arc::clone(&setup), &bad).unwrap_err().contains("ego.s_m is 9000"));
    bad = scenario(Mode::Nr, OpponentStart { v_mps: Some(95.0), ..ok });
    assert!(World::new(Arc::clone(&setup), &bad).unwrap_err().contains("opponents[0].v_mps is 95"));
    bad = scenario(Mode::Nr, ok);
    bad.track = "monza".to_owned();
    assert!(World::new(Arc::clone(&setup), &bad).unwrap_err().contains("track `monza`"));
}

fn small_campaign(threads: usize) -> (CampaignSpec, Vec<Vec<campaign::Outcome>>) {
    let setup = oval();
    let spec = CampaignSpec {
        scenarios: 3,
        seed: 11,
        opponent: OpponentKind::Reactive,
        modes: vec![Mode::Nr, Mode::Cd],
        threads,
    };
    let outcomes = campaign::run(&setup, &spec).unwrap();
    (spec, outcomes)
}

#[test] // threads: native only
#[cfg(not(target_arch = "wasm32"))]
fn campaign_results_do_not_depend_on_the_thread_count() {
    let (_, one) = small_campaign(1);
    let (_, two) = small_campaign(2);
    assert_eq!(one, two);
    // Different scenarios give different runs.
    assert_ne!(one[0][0].digest, one[0][1].digest);
}

#[wasm_bindgen_test(unsupported = test)]
fn campaign_rows_summarise_the_scenarios() {
    let (spec, outcomes) = small_campaign(1);
    for (mode, runs) in spec.modes.iter().zip(&outcomes) {
        let row = campaign::row(mode, runs);
        assert_eq!(row.mode, mode.name());
        assert_eq!(row.scenarios, 3);
        let collisions = runs.iter().filter(|o| o.metrics.collision).count();
        assert_eq!(row.collisions, collisions);
        assert_eq!(row.collision_rate, 100.0 * collisions as f64 / 3.0);
        let times: Vec<f64> = runs.iter().flat_map(|o| o.metrics.overtake_times_s.clone()).collect();
        assert_eq!(row.overtakes, times.len());
        assert_eq!(row.overtakes_per_lap, times.len() as f64 / 3.0);
        if !times.is_empty() {
            let mean = times.iter().sum::<f64>() / times.len() as f64;
            assert!((row.mean_overtake_time_s.unwrap() - mean).abs() < 1e-12);
        }
        assert_eq!(row.fallback_steps, runs.iter().map(|o| o.metrics.fallback_steps).sum::<usize>());
    }
    // Starts spread over the lap: scenario k starts at k/3 of it.
    let setup = oval();
    let third = campaign::scenario(&setup, &spec, Mode::Nr, 1);
    assert!((third.ego.s_m - setup.ego_reference.length() / 3.0).abs() < 1e-9);
    let gap = third.opponents[0].gap_m;
    assert!((campaign::GAP_RANGE_M.0..campaign::GAP_RANGE_M.1).contains(&gap));
}

/// The digest of the paper's scenario on the oval over 600 m (reactive opponent 60 m ahead, NR):
/// pinned so a native run, a Node run and the page must all reproduce it bit for bit. (Session 26's
/// default `response` prediction changed it from 85eed6d36e74c563.)
const OVAL_PAPER_DIGEST: &str = "921e420a142fd9e4";

#[wasm_bindgen_test(unsupported = test)]
fn the_paper_scenario_on_the_oval_has_its_golden_digest() {
    let mut scenario = Scenario::paper("oval", OpponentKind::Reactive, Mode::Nr);
    scenario.distance_m = Some(600.0);
    let mut world = World::new(oval(), &scenario).unwrap();
    world.run();
    assert_eq!(world.end, Some(End::Distance));
    assert_eq!(world.digest(), OVAL_PAPER_DIGEST, "steps {}", world.step);
}

/// The digest of a close pass on the oval over 600 m: CD behind a reactive opponent 20 m ahead,
/// which it overtakes once. The cars come within the collision term's reach, so unlike the
/// paper's scenario (60 m ahead, never that near under NR) this pins the turned footprints of
/// the term (session 25 changed it from 85e9d2c980874ea7, session 26's default `response`
/// prediction from 3782aee8680e4992), natively and in Node.
const OVAL_CLOSE_PASS_DIGEST: &str = "18d666f593e6496c";

#[wasm_bindgen_test(unsupported = test)]
fn a_close_pass_on_the_oval_has_its_golden_digest() {
    let mut scenario = Scenario::paper("oval", OpponentKind::Reactive, Mode::Cd);
    scenario.opponents[0].gap_m = 20.0;
    scenario.distance_m = Some(600.0);
    let mut world = World::new(oval(), &scenario).unwrap();
    world.run();
    assert_eq!((world.end, world.metrics.overtake_times_s.len()), (Some(End::Distance), 1));
    assert_eq!(world.digest(), OVAL_CLOSE_PASS_DIGEST, "steps {}", world.step);
}

/// The ego's braking slack changes the ego's drive alone. A reactive car 12 m behind the ego
/// (a lap less 12 m ahead) has the ego ahead of it all run: with the slack the run is the same
/// to the bit. A car 60 m ahead (the paper's start) changes the run. (Under the ego's
/// `current-plan` prediction, a car 40 m ahead at 30 m/s no longer does: the ego never comes
/// near enough for the slack to change its choice.)
#[wasm_bindgen_test(unsupported = test)]
fn the_braking_slack_is_the_egos_alone() {
    let plain = oval();
    let mut config = PlannerConfig::default();
    config.costs.ego_braking_slack_mps2 = 8.0;
    let slack = Arc::new(Setup::new("oval", plain.track.clone(), config).unwrap());
    let lap = plain.ego_reference.length();
    let digest = |setup: &Arc<Setup>, gap_m: f64, v_mps: Option<f64>| {
        let mut scenario =
            scenario(Mode::Nr, OpponentStart { kind: OpponentKind::Reactive, gap_m, n_m: 0.0, v_mps });
        scenario.respawn = false;
        scenario.distance_m = Some(700.0);
        let mut world = World::new(Arc::clone(setup), &scenario).unwrap();
        world.run();
        let ends = (world.cars[0].state.s, world.cars[1].state.s);
        (world.digest(), ends)
    };
    let (behind_plain, ends) = digest(&plain, lap - 12.0, None);
    assert!(ends.1 - lap < ends.0, "the car behind got ahead: {ends:?}");
    assert_eq!(digest(&slack, lap - 12.0, None).0, behind_plain);
    assert_ne!(digest(&slack, 60.0, None).0, digest(&plain, 60.0, None).0);
}

/// The ego's plan from its current state against `predictions` of the opponents, as the world
/// makes it: (chosen candidate, its total cost).
fn ego_plan_against(setup: &Setup, ego: &Car, predictions: &[Prediction]) -> (usize, f64) {
    let plan = ego_plan(setup, ego, predictions);
    (plan.chosen, plan.candidates.total[plan.chosen])
}

/// The ego's whole plan from its current state against `predictions`, as the world makes it.
fn ego_plan(setup: &Setup, ego: &Car, predictions: &[Prediction]) -> planner::Plan {
    let request = PlanRequest {
        reference: &setup.ego_reference,
        vehicle: &setup.ego_vehicle,
        config: &setup.config,
        start: &ego.state,
        opponents: predictions,
        weights: &ego.weights,
        continuation: ego.continuation.as_ref(),
    };
    planner::plan_detailed(&request, Detail::Choice)
}

/// AG 30 m behind a reactive car on `setup`'s track, for 1500 m with no respawn: the two
/// prediction tests' race.
fn ag_behind_reactive(setup: &Arc<Setup>) -> World {
    let mut scenario = scenario(
        Mode::Ag,
        OpponentStart { kind: OpponentKind::Reactive, gap_m: 30.0, n_m: 0.0, v_mps: None },
    );
    scenario.respawn = false;
    scenario.distance_m = Some(1500.0);
    World::new(Arc::clone(setup), &scenario).unwrap()
}

#[wasm_bindgen_test(unsupported = test)]
fn with_current_plan_the_ego_answers_the_plans_the_opponents_made_this_step() {
    let setup = Arc::new((*oval()).clone().with_prediction(PredictionKind::CurrentPlan));
    let times = setup.config.times();
    let mut world = ag_behind_reactive(&setup);
    let (mut steps, mut stale_differs) = (0, 0);
    while world.end.is_none() {
        let (ego, opponent) = (&world.cars[0], &world.cars[1]);
        let current =
            Prediction::from_states(&opponent.states_at(&times), opponent.length_m, opponent.width_m);
        let stale = opponent.prediction(&times, PredictionKind::LastPlan, &setup.ego_reference);
        let made = ego.plan.as_ref().map(|p| (p.chosen, p.candidates.total[p.chosen])).unwrap();
        let answered = ego_plan_against(&setup, ego, &[current]);
        assert_eq!((made.0, made.1.to_bits()), (answered.0, answered.1.to_bits()), "step {steps}");
        stale_differs += usize::from(ego_plan_against(&setup, ego, &[stale]) != made);
        steps += 1;
        world.step();
    }
    assert!(steps > 50, "only {steps} steps");
    // The test can tell the two predictions apart: the opponent's plan changes between steps.
    assert!(
        stale_differs > 20,
        "the last plans gave the same choice in all but {stale_differs} of {steps} steps"
    );
}

/// With `response`, inside the opponent's interaction zone the ego plans against the
/// opponent's current plan and against its answer to the ego's first plan: the opponent a step
/// along its plan, planning against that plan. The test works the answer out itself; outside
/// the zone the ego plans as with `current-plan`.
#[wasm_bindgen_test(unsupported = test)]
fn with_response_the_ego_also_answers_how_the_opponent_would_answer_its_plan() {
    let setup = Arc::new((*oval()).clone().with_prediction(PredictionKind::Response));
    let times = setup.config.times();
    let later: Vec<f64> = times.iter().map(|t| t + PLANNING_STEP_S).collect();
    let line = setup.ego_reference.line();
    let mut world = ag_behind_reactive(&setup);
    let (mut steps, mut answered, mut answer_mattered) = (0, 0, 0);
    while world.end.is_none() {
        let (ego, opponent) = (&world.cars[0], &world.cars[1]);
        let current =
            Prediction::from_states(&opponent.states_at(&times), opponent.length_m, opponent.width_m);
        let first = ego_plan(&setup, ego, std::slice::from_ref(&current));
        let made = ego.plan.as_ref().map(|p| (p.chosen, p.candidates.total[p.chosen].to_bits())).unwrap();
        let expected = if overtake::sim::zone::in_zone(line.delta_s(opponent.state.s, ego.state.s)) {
            let ego_later: Vec<_> = later.iter().map(|&t| first.state_at(t)).collect();
            // Worked out the long way (a whole copy, advanced), so the world's short way is tested.
            let mut next = opponent.clone();
            next.advance(PLANNING_STEP_S);
            next.replan(
                &setup,
                &[Prediction::from_states(&ego_later, ego.length_m, ego.width_m)],
                Detail::Choice,
            );
            let answer: Vec<_> = (times.iter())
                .map(|&t| {
                    let plan = if t < PLANNING_STEP_S { opponent.plan.as_ref() } else { next.plan.as_ref() };
                    plan.unwrap().state_at(if t < PLANNING_STEP_S { t } else { t - PLANNING_STEP_S })
                })
                .collect();
            let answer = Prediction::from_states(&answer, opponent.length_m, opponent.width_m);
            // The world keeps the answer it planned against, for the page to draw.
            assert_eq!(world.ego_answers(), [(opponent.id, answer.clone())], "step {steps}");
            answered += 1;
            let both = ego_plan_against(&setup, ego, &[current, answer]);
            answer_mattered += usize::from(both != (first.chosen, first.candidates.total[first.chosen]));
            both
        } else {
            assert!(world.ego_answers().is_empty(), "step {steps}");
            (first.chosen, first.candidates.total[first.chosen])
        };
        assert_eq!(made, (expected.0, expected.1.to_bits()), "step {steps}");
        steps += 1;
        world.step();
    }
    assert!(steps > 50 && answered > 20, "{answered} of {steps} steps in the zone");
    // The answers change the ego's choice, so the test can tell the two predictions apart.
    assert!(
        answer_mattered > 5,
        "the answer changed the choice in only {answer_mattered} of {answered} steps"
    );
}

/// `response` is the default prediction (session 26). Under `current-plan`, or against the
/// raceline follower, which never answers, the world keeps no answers (the answers themselves
/// are checked in `with_response_the_ego_also_answers_how_the_opponent_would_answer_its_plan`).
#[wasm_bindgen_test(unsupported = test)]
fn only_a_reactive_car_under_response_leaves_answers() {
    assert_eq!(PredictionKind::default(), PredictionKind::Response);
    let near = |kind| OpponentStart { kind, gap_m: 20.0, n_m: 0.0, v_mps: None };
    let reactive = scenario(Mode::Ag, near(OpponentKind::Reactive));
    assert_eq!(World::new(oval(), &reactive).unwrap().ego_answers().len(), 1);
    let current = Arc::new((*oval()).clone().with_prediction(PredictionKind::CurrentPlan));
    assert!(World::new(current, &reactive).unwrap().ego_answers().is_empty());
    let follower = scenario(Mode::Ag, near(OpponentKind::Raceline));
    assert!(World::new(oval(), &follower).unwrap().ego_answers().is_empty());
}
