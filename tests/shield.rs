//! The lookahead shield (`sim::Shield`) on the shipped oval: a copy of the world played ahead
//! holding a set foresees the run's own contact to the bit, the shield turns a choice that runs
//! into the follower into the next set, and bad horizons are refused by value; natively and in
//! Node.

use std::sync::{Arc, Mutex};

use overtake::planner::WeightSet;
use overtake::sim::{Setup, Shield, WeightSelector, World};
use wasm_bindgen_test::wasm_bindgen_test;

#[path = "support/follower.rs"]
mod follower;
use follower::shipped_setup;
#[path = "support/prefer_cd.rs"]
mod prefer_cd;
use prefer_cd::PreferCd;

/// [`PreferCd`] that, at each step from `from_s` on, records what holding CD for `ahead_s`
/// foresees: (world time, foreseen collision time).
struct Foresight {
    from_s: f64,
    ahead_s: f64,
    seen: Mutex<Vec<(f64, Option<f64>)>>,
}

impl WeightSelector for Foresight {
    fn select(&self, world: &World) -> (usize, WeightSet) {
        let t = world.time_s();
        if t >= self.from_s {
            let foreseen = world.collision_holding(WeightSet::CD, t + self.ahead_s);
            self.seen.lock().unwrap().push((t, foreseen));
        }
        (0, WeightSet::CD)
    }

    fn name(&self) -> &str {
        "foresight"
    }
}

fn oval() -> Arc<Setup> {
    shipped_setup("oval")
}

/// Scenario 18 of the oval's 40-scenario follower campaign (seed 1), where CD runs into the
/// raceline follower after 23.90 s.
fn follower_scenario(setup: &Setup) -> overtake::sim::Scenario {
    follower::follower_scenario(setup, 18)
}

fn run(setup: &Arc<Setup>, selector: Arc<dyn WeightSelector>) -> World {
    let mut world = World::with_selector(Arc::clone(setup), &follower_scenario(setup), selector).unwrap();
    world.run();
    world
}

#[wasm_bindgen_test(unsupported = test)]
fn holding_a_set_foresees_the_runs_own_contact_to_the_bit() {
    let setup = oval();
    let plain = run(&setup, Arc::new(PreferCd));
    let contact_s = plain.metrics.collision_time_s.expect("CD runs into the follower");
    assert!((contact_s - 23.90).abs() < 0.01, "contact at {contact_s} s");
    let foresight =
        Arc::new(Foresight { from_s: contact_s - 3.0, ahead_s: 2.0, seen: Mutex::new(Vec::new()) });
    let watched = run(&setup, foresight.clone());
    assert_eq!(watched.digest(), plain.digest(), "looking ahead changed the run");
    let seen = foresight.seen.lock().unwrap();
    assert_eq!(seen.len(), 9, "steps from 3 s before the contact: {seen:?}");
    for &(t, foreseen) in seen.iter() {
        // Within 2 s of the contact the copy meets it at the same instant; before that, not yet.
        let expected = (t + 2.0 > contact_s).then_some(contact_s);
        assert_eq!(foreseen, expected, "at {t} s");
    }
    assert!(seen.iter().filter(|(_, f)| f.is_some()).count() >= 5);
}

#[wasm_bindgen_test(unsupported = test)]
fn the_shield_turns_a_choice_that_runs_into_the_car_into_the_next_set() {
    let setup = oval();
    let shield = Arc::new(Shield::new(Arc::new(PreferCd), 4.0).unwrap());
    assert_eq!(shield.name(), "prefer-cd + shield 4 s");
    let mut world = World::with_selector(Arc::clone(&setup), &follower_scenario(&setup), shield).unwrap();
    let mut chosen = [0usize; 2];
    while world.end.is_none() {
        chosen[world.selection.unwrap()] += 1;
        world.step();
    }
    assert!(!world.metrics.collision, "shielded run collided at {:?}", world.metrics.collision_time_s);
    assert_eq!(world.metrics.overtake_times_s.len(), 1, "one pass: {:?}", world.metrics.overtake_times_s);
    // NR only where CD would have run into the car: most steps keep the preferred set.
    assert!(chosen[1] >= 1 && chosen[0] > 2 * chosen[1], "CD / NR steps: {chosen:?}");
    // The same run natively and in Node.
    assert_eq!(world.digest(), SHIELDED_DIGEST);
}

/// The digest of the shielded run above.
const SHIELDED_DIGEST: &str = "6195e5afba95e79b";

#[wasm_bindgen_test(unsupported = test)]
fn a_horizon_outside_its_range_is_refused_by_value() {
    for bad in [0.0, -1.0, f64::NAN, 10.5] {
        let err = Shield::new(Arc::new(PreferCd), bad).err().expect("refused");
        assert!(err.contains(&format!("{bad}")) && err.contains("(0, 10]"), "{err}");
    }
    assert_eq!(Shield::new(Arc::new(PreferCd), 10.0).unwrap().horizon_s(), 10.0);
}

/// The shield's rule over a ranking with contact times: the first clear set, else the latest
/// contact (the earlier ranked on a tie); it reads no entry past the first clear one.
#[test]
#[wasm_bindgen_test]
fn the_rule_takes_the_first_clear_set_else_the_latest_contact() {
    use overtake::sim::shield::choose;
    let (nr, ag, cd) = ((0, WeightSet::NR), (1, WeightSet::AG), (2, WeightSet::CD));
    assert_eq!(choose([(cd, Some(3.0)), (nr, None), (ag, None)]), Some(nr));
    assert_eq!(choose([(cd, Some(3.0)), (nr, Some(5.5)), (ag, Some(4.0))]), Some(nr));
    assert_eq!(choose([(cd, Some(5.5)), (nr, Some(5.5)), (ag, Some(4.0))]), Some(cd));
    assert_eq!(choose([]), None);
    let mut read = 0;
    let lazy = [(ag, None), (cd, None)].into_iter().inspect(|_| read += 1);
    assert_eq!(choose(lazy), Some(ag));
    assert_eq!(read, 1);
}
