//! The racing agent end to end: a checkpoint as the World's weight selector (greedy over its
//! library, errors that name the field), a short training run on the shipped training tracks that
//! lowers its loss and repeats exactly whatever the thread count; natively and in Node.

use std::sync::Arc;

use overtake::planner::PlannerConfig;
use overtake::rl::observation::{RACE_SPEC, RACE_SPEC_V2, observe, observe_as};
use overtake::rl::race_env::paper_library;
use overtake::rl::training::{self, RaceSession, RaceTraining};
use overtake::rl::{Checkpoint, ObsSpec, Policy, PolicyConfig, PolicySelector};
use overtake::sim::{EgoStart, Mode, OpponentKind, OpponentStart, Scenario, Setup, WeightSelector, World};
use overtake::track::shipped;
use wasm_bindgen_test::wasm_bindgen_test;

fn setup(id: &str) -> Arc<Setup> {
    Arc::new(Setup::new(id, shipped::shipped(id).unwrap().unwrap(), PlannerConfig::default()).unwrap())
}

fn checkpoint_bytes(spec: ObsSpec, library: &str, seed: u64) -> Vec<u8> {
    let policy = Policy::new(spec, 3, PolicyConfig::default(), seed).unwrap();
    Checkpoint { policy, action_library: library.to_owned(), ppo: None, env_steps: 0 }.to_bytes().unwrap()
}

fn library_json() -> String {
    serde_json::to_string(&paper_library()).unwrap()
}

fn rl_scenario() -> Scenario {
    Scenario {
        track: "oval".to_owned(),
        seed: 2,
        ego: EgoStart { s_m: 0.0, n_m: 0.0, v_mps: None },
        mode: Mode::Rl,
        opponents: vec![OpponentStart { kind: OpponentKind::Reactive, gap_m: 40.0, n_m: 1.0, v_mps: None }],
        respawn: true,
        distance_m: Some(600.0),
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn a_checkpoint_selects_the_most_probable_set_and_replays_exactly() {
    let bytes = checkpoint_bytes(RACE_SPEC, &library_json(), 4);
    let selector = Arc::new(PolicySelector::from_bytes(&bytes, "test policy").unwrap());
    assert_eq!(selector.library().iter().map(|a| a.name.as_str()).collect::<Vec<_>>(), ["nr", "ag", "cd"]);
    let setup = setup("oval");
    let mut world = World::with_selector(Arc::clone(&setup), &rl_scenario(), selector.clone()).unwrap();
    for _ in 0..5 {
        world.step();
    }
    let p = selector.probabilities(&world);
    assert!((p.iter().sum::<f32>() - 1.0).abs() < 1e-5, "{p:?}");
    let best = (0..3).max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap();
    let (index, weights) = selector.select(&world);
    assert_eq!(index, best);
    assert_eq!(weights, paper_library()[best].weights);
    assert_eq!(observe(&world).len(), RACE_SPEC.len());
    let run = || {
        let mut w = World::with_selector(Arc::clone(&setup), &rl_scenario(), selector.clone()).unwrap();
        w.run();
        (w.digest(), w.metrics.clone())
    };
    assert_eq!(run(), run());
}

#[wasm_bindgen_test(unsupported = test)]
fn a_checkpoint_that_does_not_fit_is_refused_by_name() {
    let cartpole = ObsSpec { version: 1, ego: 4, opponent: 0, track_channels: 0, track_points: 0 };
    let err = PolicySelector::from_bytes(&checkpoint_bytes(cartpole, &library_json(), 1), "p").unwrap_err();
    assert!(err.to_string().contains("obs_spec.ego is 4 in the checkpoint, expected 7"), "{err}");
    let two = serde_json::to_string(&paper_library()[..2]).unwrap();
    let err = PolicySelector::from_bytes(&checkpoint_bytes(RACE_SPEC, &two, 1), "p").unwrap_err();
    assert!(err.to_string().contains("action_library"), "{err}");
    let err = PolicySelector::from_bytes(&checkpoint_bytes(RACE_SPEC, "not json", 1), "p").unwrap_err();
    assert!(err.to_string().contains("action_library is not a list"), "{err}");
    let err = PolicySelector::from_bytes(b"\x08\0\0\0\0\0\0\0{}garbage", "p").unwrap_err();
    assert!(err.to_string().contains("corrupt"), "{err}");
}

#[wasm_bindgen_test(unsupported = test)]
fn a_version_2_checkpoint_reads_version_2_observations_and_an_unknown_version_is_refused() {
    let bytes = checkpoint_bytes(RACE_SPEC_V2, &library_json(), 5);
    let selector = Arc::new(PolicySelector::from_bytes(&bytes, "v2").unwrap());
    let mut world = World::with_selector(setup("oval"), &rl_scenario(), selector.clone()).unwrap();
    for _ in 0..4 {
        world.step();
    }
    let policy = Checkpoint::from_bytes_unchecked(&bytes).unwrap().policy;
    assert_eq!(selector.probabilities(&world), policy.probabilities(&observe_as(&world, &RACE_SPEC_V2)));
    let v3 = ObsSpec { version: 3, ..RACE_SPEC_V2 };
    let err = PolicySelector::from_bytes(&checkpoint_bytes(v3, &library_json(), 1), "p").unwrap_err();
    assert!(
        err.to_string().contains("obs_spec.version is 3 in the checkpoint, expected one of [1, 2]"),
        "{err}"
    );
    // Version 2 with version 1's opponent block is not a layout this build observes.
    let short = ObsSpec { opponent: 4, ..RACE_SPEC_V2 };
    let err = PolicySelector::from_bytes(&checkpoint_bytes(short, &library_json(), 1), "p").unwrap_err();
    assert!(err.to_string().contains("obs_spec.opponent is 4 in the checkpoint, expected 6"), "{err}");
}

#[wasm_bindgen_test(unsupported = test)]
fn a_training_session_builds_the_policy_of_its_observation_version() {
    let setups = [setup("oval")];
    let mut training = RaceTraining::new(3, 256);
    training.env.obs_version = 2;
    let session = RaceSession::new(&setups, &training).unwrap();
    assert_eq!(session.into_checkpoint().policy.spec(), RACE_SPEC_V2);
    // A version 1 checkpoint cannot start a version 2 run, nor can an unknown version start one.
    let v1 = Checkpoint::from_bytes_unchecked(&checkpoint_bytes(RACE_SPEC, &library_json(), 1)).unwrap();
    let err = RaceSession::starting_from(&setups, &training, v1).err().unwrap();
    assert!(err.to_string().contains("obs_spec.version is 1 in the checkpoint, expected 2"), "{err}");
    training.env.obs_version = 7;
    let err = RaceSession::new(&setups, &training).err().unwrap();
    assert!(err.to_string().contains("obs_version 7"), "{err}");
}

#[wasm_bindgen_test(unsupported = test)]
fn a_short_training_run_lowers_its_loss_and_repeats_whatever_the_thread_count() {
    let setups = [setup("oval"), setup("training_park")];
    let mut training = RaceTraining::new(3, 256);
    training.envs = 2;
    training.ppo.n_steps = 64;
    training.ppo.minibatch_size = 64;
    training.ppo.threads = 1;
    let mut logs = Vec::new();
    let a = training::train(&setups, &training, |log| logs.push(log.clone())).unwrap();
    assert_eq!(a.env_steps, 256);
    assert_eq!(logs.len(), 2);
    assert!(logs.iter().all(|l| l.entropy > 0.0 && l.entropy <= 3f32.ln() + 1e-5), "{logs:?}");
    // Four epochs over each rollout: the last one's loss is clearly below the first one's.
    for l in &logs {
        let (first, last) = (l.loss_first_epoch, l.loss_last_epoch);
        assert!(last < first - 0.05 * first.abs().max(0.1), "update {}: loss {first} -> {last}", l.update);
    }
    training.ppo.threads = 2;
    let mut again = Vec::new();
    let b = training::train(&setups, &training, |log| again.push(log.clone())).unwrap();
    assert_eq!(a.policy.named_params().unwrap(), b.policy.named_params().unwrap(), "thread count changed it");
    // The files too, byte for byte, so a retrained policy has the shipped file's hash.
    assert_eq!(a.to_bytes().unwrap(), b.to_bytes().unwrap());
    let strip = |l: &overtake::rl::UpdateLog| overtake::rl::UpdateLog { wall_s: 0.0, ..l.clone() };
    assert_eq!(logs.iter().map(strip).collect::<Vec<_>>(), again.iter().map(strip).collect::<Vec<_>>());
    let library: Vec<overtake::rl::race_env::Action> = serde_json::from_str(&a.action_library).unwrap();
    assert_eq!(library, paper_library());
}
