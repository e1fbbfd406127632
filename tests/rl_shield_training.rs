//! The training shield (`rl::race_env::TrainingShield`) on the shipped oval: between steps, a
//! copy of the driven world foresees the run's own contact to the bit; an agent that always
//! picks CD runs into the raceline follower, and behind the shield it runs clear, with the
//! penalty charged on exactly the steps the shield replaced; bad shields are refused by value;
//! natively and in Node.

use std::sync::Arc;

use overtake::planner::WeightSet;
use overtake::rl::Env;
use overtake::rl::race_env::{RaceEnv, RaceEnvConfig, TrainingShield};
use overtake::sim::{End, Setup, World};
use wasm_bindgen_test::wasm_bindgen_test;

#[path = "support/follower.rs"]
mod follower;
use follower::shipped_setup;

/// Scenario 18 of the oval's 40-scenario follower campaign (seed 1), where CD held from the
/// start runs into the raceline follower after 23.90 s (`tests/shield.rs`).
fn scenario(setup: &Setup) -> overtake::sim::Scenario {
    follower::follower_scenario(setup, 18)
}

/// CD's index in the paper library (NR, AG, CD).
const CD: usize = 2;

fn env(setup: &Arc<Setup>, shield: Option<TrainingShield>) -> RaceEnv {
    let config = RaceEnvConfig { shield, ..RaceEnvConfig::default() };
    let mut env = RaceEnv::new(vec![Arc::clone(setup)], config).unwrap();
    env.reset_to(0, &scenario(setup)).unwrap();
    env
}

#[wasm_bindgen_test(unsupported = test)]
fn a_copy_of_the_driven_world_foresees_its_own_contact_to_the_bit() {
    let setup = shipped_setup("oval");
    let mut world = World::driven(Arc::clone(&setup), &scenario(&setup)).unwrap();
    let mut seen = Vec::new();
    while world.end.is_none() {
        world.set_ego_weights(WeightSet::CD);
        let t = world.time_s();
        if t >= 20.9 {
            seen.push((t, world.collision_holding_planned(t + 2.0)));
        }
        world.step();
    }
    let contact_s = world.metrics.collision_time_s.expect("CD runs into the follower");
    assert!((contact_s - 23.90).abs() < 0.01, "contact at {contact_s} s");
    assert_eq!(seen.len(), 9, "steps from 3 s before the contact: {seen:?}");
    for &(t, foreseen) in &seen {
        // Within 2 s of the contact the copy meets it at the same instant; before that, not yet.
        assert_eq!(foreseen, (t + 2.0 > contact_s).then_some(contact_s), "at {t} s");
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn behind_the_training_shield_cd_runs_clear_and_pays_for_each_replaced_step() {
    let setup = shipped_setup("oval");
    let mut bare = env(&setup, None);
    let mut bare_steps = 0;
    let collided = loop {
        let tr = bare.step(CD);
        bare_steps += 1;
        assert!(!tr.info.shielded, "no shield, nothing replaced");
        if tr.done() {
            break tr.info.collision;
        }
    };
    assert!(collided && bare_steps == 69, "bare CD ended after {bare_steps} steps, collision {collided}");

    let penalty = 3.0;
    let mut shielded = env(&setup, Some(TrainingShield { horizon_s: 4.0, penalty }));
    let (mut replaced, mut steps) = (0, 0);
    loop {
        let tr = shielded.step(CD);
        steps += 1;
        let charged = if tr.info.shielded { penalty } else { 0.0 };
        assert_eq!(tr.reward, (shielded.last_terms.total() - charged) as f32, "step {steps}");
        replaced += usize::from(tr.info.shielded);
        assert!(!tr.info.collision, "shielded CD collided at step {steps}");
        if tr.done() {
            break;
        }
    }
    // The scenario's distance (a lap of the oval) ends the episode, not a contact.
    let end = shielded.world().unwrap().end;
    assert!(end == Some(End::Distance) && steps > bare_steps, "ended {end:?} after {steps} steps");
    // Only the steps that would have run into the car: most keep CD.
    assert_eq!(replaced, 1, "{replaced} of {steps} steps replaced");
}

#[wasm_bindgen_test(unsupported = test)]
fn a_bad_training_shield_is_refused_by_value() {
    let setup = shipped_setup("oval");
    let refused = |shield: TrainingShield| {
        let config = RaceEnvConfig { shield: Some(shield), ..RaceEnvConfig::default() };
        RaceEnv::new(vec![Arc::clone(&setup)], config).err().expect("refused")
    };
    let err = refused(TrainingShield { horizon_s: 0.0, penalty: 1.0 });
    assert!(err.contains("shield") && err.contains("0 s") && err.contains("(0, 10]"), "{err}");
    for bad in [-1.0, f64::NAN] {
        let err = refused(TrainingShield { horizon_s: 4.0, penalty: bad });
        assert!(err.contains("penalty") && err.contains(&format!("{bad}")), "{err}");
    }
}
