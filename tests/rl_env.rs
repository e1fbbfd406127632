//! The RL environment over the World: observation bounds, reward terms on hand-built
//! transitions, determinism, and the driven and selector worlds against the plain one; natively
//! and in Node (the shipped tracks are built into the library).

use std::sync::Arc;

use overtake::planner::{PlannerConfig, WeightSet};
use overtake::rl::observation::{
    DETECTION_RANGE_M, RACE_SPEC, RACE_SPEC_V2, RACE_SPECS, observe, observe_as,
};
use overtake::rl::race_env::{RaceEnv, RaceEnvConfig};
use overtake::rl::reward::{Outcome, RewardConfig, Snapshot, reward};
use overtake::rl::{Env, ObsSpec};
use overtake::rng::Rng;
use overtake::sim::{EgoStart, Mode, OpponentKind, OpponentStart, Scenario, Setup, WeightSelector, World};
use overtake::track::shipped;
use wasm_bindgen_test::wasm_bindgen_test;

fn setup(id: &str) -> Arc<Setup> {
    let track = shipped::shipped(id).unwrap().unwrap();
    Arc::new(Setup::new(id, track, PlannerConfig::default()).unwrap())
}

fn scenario(track: &str, mode: Mode, ego: EgoStart, opponents: Vec<OpponentStart>) -> Scenario {
    Scenario { track: track.to_owned(), seed: 3, ego, mode, opponents, respawn: false, distance_m: None }
}

fn opponent(gap_m: f64, n_m: f64) -> OpponentStart {
    OpponentStart { kind: OpponentKind::Reactive, gap_m, n_m, v_mps: None }
}

#[wasm_bindgen_test(unsupported = test)]
fn every_observation_of_random_states_lies_in_minus_one_to_one() {
    let mut rng = Rng::new(11);
    let mut presences = [0usize; 2];
    for id in ["oval", "banked_oval", "training_park"] {
        let setup = setup(id);
        let length = setup.ego_reference.length();
        for _ in 0..12 {
            let s = rng.uniform(0.0, length);
            let road = setup.ego_reference.road(s);
            let n = rng.uniform(-0.8, 0.8) * (road.w_right.min(road.w_left) - 1.5).max(0.0);
            let v = rng.uniform(5.0, 85.0);
            let gap = rng.uniform(0.0, 250.0);
            let opponents = if gap < 8.0 { Vec::new() } else { vec![opponent(gap, 0.0)] };
            let ego = EgoStart { s_m: s, n_m: n, v_mps: Some(v) };
            let mut world = World::new(Arc::clone(&setup), &scenario(id, Mode::Ag, ego, opponents)).unwrap();
            for _ in 0..(rng.next_u64() % 4) {
                world.step();
            }
            for spec in RACE_SPECS {
                let obs = observe_as(&world, &spec);
                assert_eq!(obs.len(), spec.len());
                for (i, x) in obs.iter().enumerate() {
                    assert!(
                        x.is_finite() && (-1.0..=1.0).contains(x),
                        "{id} v{} feature {i} = {x}",
                        spec.version
                    );
                }
            }
            let obs = observe(&world);
            let present = obs[RACE_SPEC.ego + 3];
            let near = world.cars.len() > 1
                && world
                    .setup()
                    .ego_reference
                    .line()
                    .delta_s(world.cars[0].state.s, world.cars[1].state.s)
                    .abs()
                    <= DETECTION_RANGE_M;
            assert_eq!(present, if near { 1.0 } else { -1.0 }, "{id}: presence flag");
            presences[usize::from(near)] += 1;
        }
    }
    assert!(presences[0] > 3 && presences[1] > 3, "both cases drawn: {presences:?}");
}

#[wasm_bindgen_test(unsupported = test)]
fn the_observation_reads_the_opponent_ahead_and_the_track_ahead() {
    let setup = setup("oval");
    let ego = EgoStart { s_m: 0.0, n_m: 0.0, v_mps: Some(40.0) };
    let world =
        World::new(Arc::clone(&setup), &scenario("oval", Mode::Nr, ego, vec![opponent(40.0, 1.0)])).unwrap();
    let obs = observe(&world);
    let o = RACE_SPEC.ego;
    // 40 m ahead at a 100 m scale, 1 m to the left at a 20 m scale.
    assert!((obs[o] - 0.4).abs() < 1e-6, "s_rel {}", obs[o]);
    assert!((obs[o + 1] - 0.05).abs() < 1e-6, "n_rel {}", obs[o + 1]);
    // v = 40 m/s of 90: 2·40/90 − 1.
    assert!((obs[3] - (80.0 / 90.0 - 1.0) as f32).abs() < 1e-6, "v {}", obs[3]);
    // From the start line the oval's raceline bends left (κ ≈ 0.004 1/m, over 0.02 of the scale)
    // and then runs straight: the curvature channel holds both over 320 m, and the heading
    // change to the next point is about the curvature times 10 m.
    let t = RACE_SPEC.ego + RACE_SPEC.opponent;
    let k = RACE_SPEC.track_points;
    let curvature = &obs[t + 2 * k..t + 3 * k];
    let turn = &obs[t + 3 * k..t + 4 * k];
    assert!(curvature[0] > 0.02 && curvature.iter().any(|c| c.abs() < 1e-3), "{curvature:?}");
    for (c, h) in curvature.iter().zip(turn) {
        assert!((c * 0.05 * 10.0 - h * 0.2).abs() < 0.01, "κ {c} vs turn {h}");
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn version_2_is_version_1_with_the_opponents_lateral_speed_and_acceleration() {
    let setup = setup("oval");
    let ego = EgoStart { s_m: 0.0, n_m: 0.0, v_mps: Some(40.0) };
    // Started 2 m off its line, the opponent steers back: its ṅ is not 0 a few steps on.
    let mut world =
        World::new(Arc::clone(&setup), &scenario("oval", Mode::Nr, ego, vec![opponent(40.0, 2.0)])).unwrap();
    for _ in 0..3 {
        world.step();
    }
    let (v1, v2) = (observe(&world), observe_as(&world, &RACE_SPEC_V2));
    assert_eq!((v1.len(), v2.len()), (RACE_SPEC.len(), RACE_SPEC.len() + 2));
    let o = RACE_SPEC.ego + RACE_SPEC.opponent;
    let mut without = v2.clone();
    without.drain(o..o + 2);
    assert_eq!(without, v1, "every other value is version 1's");
    let car = &world.cars[1].state;
    assert!(car.n_dot.abs() > 0.05, "the opponent moves sideways: ṅ {}", car.n_dot);
    assert_eq!(v2[o], (car.n_dot / 5.0).clamp(-1.0, 1.0) as f32, "ṅ at 5 m/s");
    assert_eq!(v2[o + 1], (car.s_ddot / 25.0).clamp(-1.0, 1.0) as f32, "s̈ at 25 m/s²");
    // Without an opponent in range both read 0.
    let alone = World::new(Arc::clone(&setup), &scenario("oval", Mode::Nr, ego, Vec::new())).unwrap();
    assert_eq!(observe_as(&alone, &RACE_SPEC_V2)[o..o + 2], [0.0, 0.0]);
}

#[wasm_bindgen_test(unsupported = test)]
fn an_environment_observes_in_the_layout_of_its_version() {
    let config = RaceEnvConfig { obs_version: 2, ..RaceEnvConfig::default() };
    let mut env = RaceEnv::new(vec![setup("oval")], config).unwrap();
    assert_eq!(env.spec(), RACE_SPEC_V2);
    let first = env.reset(4);
    assert_eq!(first, observe_as(env.world().unwrap(), &RACE_SPEC_V2));
    assert_eq!(env.step(0).obs.len(), RACE_SPEC_V2.len());
    let config = RaceEnvConfig { obs_version: 9, ..RaceEnvConfig::default() };
    let err = RaceEnv::new(vec![setup("oval")], config).err().unwrap();
    assert_eq!(err, "obs_version is 9, expected one of 1, 2");
}

fn reward_world(gap_m: f64, n_ego: f64) -> World {
    let setup = setup("oval");
    let ego = EgoStart { s_m: 100.0, n_m: n_ego, v_mps: Some(30.0) };
    World::new(setup, &scenario("oval", Mode::Nr, ego, vec![opponent(gap_m, 0.0)])).unwrap()
}

#[wasm_bindgen_test(unsupported = test)]
fn inside_the_zone_the_gap_and_closeness_count_and_the_lateral_term_is_off() {
    let config = RewardConfig::default();
    // 7 m behind (inside the zone, within 8 m), 1 m to the side of the opponent.
    let world = reward_world(7.0, 1.0);
    let id = world.cars[1].id;
    let before = Snapshot { progress_m: world.ego_progress_m() - 15.0, opponent: Some((id, -9.0)) };
    let terms = reward(&config, &before, &world, false, Outcome::Running);
    assert!((terms.progress - config.progress * 15.0 / 30.0).abs() < 1e-12, "{terms:?}");
    // Δ went from −9 to −7 m: +2 m closed, at a 10 m scale.
    assert!((terms.gap - config.gap * 0.2).abs() < 1e-9, "{terms:?}");
    assert!((terms.closeness - -config.closeness * (1.0 - 1.0 / 3.5)).abs() < 1e-9, "{terms:?}");
    assert_eq!(terms.lateral, 0.0);
    let v_target = world.setup().ego_reference.profile().v_at(100.0);
    let expected = -config.velocity * (v_target - 30.0).abs() / 10.0;
    assert!(terms.velocity < 0.0 && (terms.velocity - expected).abs() < 0.01 * config.velocity * 10.0);
    assert_eq!(terms.outcome, 0.0);
}

#[wasm_bindgen_test(unsupported = test)]
fn outside_the_zone_only_lateral_progress_and_velocity_count() {
    let config = RewardConfig::default();
    // 200 m behind: outside the zone (50 m behind to 20 m ahead), 2 m off the raceline.
    let world = reward_world(200.0, 2.0);
    let id = world.cars[1].id;
    let before = Snapshot { progress_m: world.ego_progress_m(), opponent: Some((id, -203.0)) };
    let terms = reward(&config, &before, &world, true, Outcome::Failure);
    assert_eq!(terms.gap, 0.0);
    assert_eq!(terms.closeness, 0.0);
    assert!((terms.lateral - -config.lateral * (2.0f64 / 5.0).powi(2)).abs() < 1e-12, "{terms:?}");
    assert_eq!(terms.progress, 0.0);
    assert_eq!(terms.fallback, -config.fallback);
    assert_eq!(terms.outcome, -config.failure);
    let sum = terms.progress + terms.velocity + terms.lateral + terms.fallback + terms.outcome;
    assert!((terms.total() - sum).abs() < 1e-12);
    let success = reward(&config, &before, &world, false, Outcome::Success);
    assert_eq!(success.outcome, config.outcome);
}

fn env() -> RaceEnv {
    RaceEnv::new(vec![setup("oval"), setup("training_park")], RaceEnvConfig::default()).unwrap()
}

#[wasm_bindgen_test(unsupported = test)]
fn an_episode_replays_exactly_from_its_seed() {
    let run = |seed: u64| {
        let mut env = env();
        let mut trace = vec![env.reset(seed)];
        let mut rewards = Vec::new();
        for k in 0..12 {
            let t = env.step(k % 3);
            rewards.push(t.reward.to_bits());
            trace.push(t.obs);
            if t.terminated || t.truncated {
                break;
            }
        }
        (trace, rewards)
    };
    let a = run(5);
    assert_eq!(a, run(5));
    assert_ne!(a.0[0], run(6).0[0], "another seed draws another start");
    assert_eq!(
        env().spec(),
        ObsSpec { version: 1, ego: 7, opponent: 4, track_channels: 6, track_points: 32 }
    );
    assert_eq!(env().actions(), 3);
}

#[wasm_bindgen_test(unsupported = test)]
fn a_driven_world_given_nr_each_step_drives_as_the_nr_mode() {
    let setup = setup("oval");
    let ego = EgoStart { s_m: 0.0, n_m: 0.0, v_mps: None };
    let sc = scenario("oval", Mode::Nr, ego, vec![opponent(40.0, 1.0)]);
    let mut plain = World::new(Arc::clone(&setup), &sc).unwrap();
    let mut driven = World::driven(Arc::clone(&setup), &sc).unwrap();
    for _ in 0..30 {
        plain.step();
        driven.set_ego_weights(WeightSet::NR);
        driven.step();
    }
    for (a, b) in plain.cars.iter().zip(&driven.cars) {
        assert_eq!(a.state, b.state);
    }
    assert_eq!(plain.metrics, driven.metrics);
}

#[derive(Debug)]
struct Always(usize, WeightSet);

impl WeightSelector for Always {
    fn select(&self, _: &World) -> (usize, WeightSet) {
        (self.0, self.1)
    }
    fn name(&self) -> &str {
        "always"
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn a_selector_world_drives_with_the_selected_weights() {
    let setup = setup("oval");
    let ego = EgoStart { s_m: 0.0, n_m: 0.0, v_mps: None };
    let rl = scenario("oval", Mode::Rl, ego, vec![opponent(40.0, 1.0)]);
    let err = World::new(Arc::clone(&setup), &rl).unwrap_err();
    assert!(err.contains("mode is rl"), "{err}");
    let mut selected =
        World::with_selector(Arc::clone(&setup), &rl, Arc::new(Always(1, WeightSet::AG))).unwrap();
    let mut ag =
        World::new(Arc::clone(&setup), &scenario("oval", Mode::Ag, ego, vec![opponent(40.0, 1.0)])).unwrap();
    for _ in 0..20 {
        selected.step();
        ag.step();
    }
    assert_eq!(selected.selection, Some(1));
    assert_eq!(selected.ego().weights, WeightSet::AG);
    assert_eq!(selected.ego().state, ag.ego().state);
}

#[wasm_bindgen_test(unsupported = test)]
fn a_completed_overtake_is_rewarded_once_and_the_episode_goes_on() {
    let mut env = env();
    // A slow reactive car 30 m ahead, offset to the left: CD passes it.
    let slow = OpponentStart { kind: OpponentKind::Reactive, gap_m: 30.0, n_m: 2.5, v_mps: Some(25.0) };
    let ego = EgoStart { s_m: 0.0, n_m: 0.0, v_mps: None };
    env.reset_to(0, &scenario("oval", Mode::Nr, ego, vec![slow])).unwrap();
    let mut rewarded = Vec::new();
    let mut last = None;
    for k in 0..200 {
        let t = env.step(2);
        if env.last_terms.outcome != 0.0 {
            rewarded.push((k, env.last_terms.outcome));
        }
        if t.terminated || t.truncated {
            last = Some((k, t));
            break;
        }
    }
    let (k, last) = last.expect("the episode ended");
    assert_eq!(rewarded.len(), 1, "{rewarded:?}");
    assert_eq!(rewarded[0].1, RewardConfig::default().outcome);
    // The episode runs on past the overtake (here to the end of the oval's lap), flagged a
    // success.
    assert!(rewarded[0].0 + 10 < k, "{rewarded:?}, ended at {k}");
    assert_eq!(env.world().unwrap().end, Some(overtake::sim::End::Distance));
    assert!(last.info.success && !last.info.collision, "{:?}", last.info);
    assert!(last.truncated && !last.terminated);
    let err = env.reset_to(5, &scenario("oval", Mode::Nr, ego, vec![])).unwrap_err();
    assert!(err.contains("track index 5"), "{err}");
}

#[wasm_bindgen_test(unsupported = test)]
fn a_running_world_hands_its_weights_to_a_selector_and_takes_them_back() {
    let setup = setup("oval");
    let ego = EgoStart { s_m: 0.0, n_m: 0.0, v_mps: None };
    let nr = scenario("oval", Mode::Nr, ego, vec![opponent(40.0, 1.0)]);
    let mut world = World::new(Arc::clone(&setup), &nr).unwrap();
    for _ in 0..5 {
        world.step();
    }
    // The switch re-plans the current step with the selected set, as a weight change does.
    let mut by_hand = world.clone();
    world.set_selector(Some(Arc::new(Always(2, WeightSet::CD))));
    by_hand.set_ego_weights(WeightSet::CD);
    assert_eq!(world.selection, Some(2));
    assert_eq!(world.ego().plan.as_ref().map(|p| p.chosen), by_hand.ego().plan.as_ref().map(|p| p.chosen));
    for _ in 0..10 {
        world.step();
        by_hand.step();
    }
    assert_eq!(world.ego().state, by_hand.ego().state);
    assert_eq!(world.digest(), by_hand.digest());
    // Taken back: no selection, the last set stays until the caller gives new weights.
    world.set_selector(None);
    assert_eq!(world.selection, None);
    assert_eq!(world.ego().weights, WeightSet::CD);
    world.set_ego_weights(WeightSet::NR);
    world.step();
    assert_eq!((world.selection, world.ego().weights), (None, WeightSet::NR));
}

#[wasm_bindgen_test(unsupported = test)]
fn with_respawn_the_next_opponent_is_a_new_encounter_rewarded_on_its_own() {
    let config = RaceEnvConfig { respawn: true, max_steps: 400, ..RaceEnvConfig::default() };
    let mut env = RaceEnv::new(vec![setup("oval")], config).unwrap();
    let slow = OpponentStart { kind: OpponentKind::Reactive, gap_m: 30.0, n_m: 2.5, v_mps: Some(25.0) };
    let ego = EgoStart { s_m: 0.0, n_m: 0.0, v_mps: None };
    let mut sc = scenario("oval", Mode::Nr, ego, vec![slow]);
    sc.respawn = true;
    sc.distance_m = Some(2000.0);
    env.reset_to(0, &sc).unwrap();
    let first = env.world().unwrap().cars[1].id;
    let mut swap = None;
    for k in 0..400 {
        let t = env.step(2);
        assert!(!t.terminated, "step {k}: {:?}", t.info);
        let world = env.world().unwrap();
        let spawned = world.events.iter().any(|e| matches!(e.kind, overtake::sim::EventKind::Spawn { .. }));
        if spawned {
            swap = Some((k, t, env.last_terms));
            break;
        }
    }
    let (k, t, terms) = swap.expect("the ego got 100 m past the first opponent");
    let world = env.world().unwrap();
    assert_ne!(world.cars[1].id, first, "a new car replaced the first");
    // The first overtake was rewarded once; the swap's step pays no gap term (the car it was
    // measured against is gone) and keeps the episode a success.
    assert_eq!(env.overtakes(), 1, "at step {k}");
    assert_eq!(terms.gap, 0.0, "{terms:?}");
    assert!(t.info.success && !t.truncated, "{:?}", t.info);
    // From the next step the gap to the new car counts: it spawns 30–80 m ahead, inside the
    // 50 m zone or entering it as the ego closes.
    let mut gap_paid = false;
    for _ in 0..40 {
        let t = env.step(0);
        gap_paid |= env.last_terms.gap != 0.0;
        if t.terminated || t.truncated {
            break;
        }
    }
    assert!(gap_paid, "the new opponent's gap never counted");
}
