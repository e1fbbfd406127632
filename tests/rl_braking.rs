//! Braking zones of a reference line and training episodes that start before them: the zones
//! of the shipped tracks and of the real Monza (read from ../shared/tracks-reference, skipped
//! where absent), and where a braking start puts the ego; natively and in Node.

#[cfg(not(target_arch = "wasm32"))] // reads ../shared: native only
mod common;

use std::sync::Arc;

use overtake::planner::PlannerConfig;
use overtake::rl::Env;
use overtake::rl::braking::braking_zones;
use overtake::rl::race_env::{BRAKING_DROP_MPS, RaceEnv, RaceEnvConfig};
use overtake::sim::Setup;
use overtake::track::shipped;
use wasm_bindgen_test::wasm_bindgen_test;

fn setup(id: &str) -> Arc<Setup> {
    let track = shipped::shipped(id).unwrap().unwrap();
    Arc::new(Setup::new(id, track, PlannerConfig::default()).unwrap())
}

/// The lowest raceline speed within 300 m past `s`, m/s.
fn lowest_after(setup: &Setup, s: f64) -> f64 {
    (0..=150).map(|k| setup.ego_reference.road(s + 2.0 * k as f64).v_ref).fold(f64::INFINITY, f64::min)
}

#[wasm_bindgen_test(unsupported = test)]
fn the_oval_brakes_at_the_end_of_each_straight_and_the_banked_oval_never() {
    let oval = setup("oval");
    let zones = braking_zones(&oval.ego_reference, BRAKING_DROP_MPS);
    assert_eq!(zones.len(), 2, "{zones:?}");
    // The two ends are the same corner mirrored: half a lap apart.
    let half = oval.ego_reference.length() / 2.0;
    assert!((zones[1] - zones[0] - half).abs() < 10.0, "{zones:?}, half lap {half} m");
    for &s in &zones {
        let (peak, low) = (oval.ego_reference.road(s).v_ref, lowest_after(&oval, s));
        assert!(peak - low >= BRAKING_DROP_MPS, "at {s} m: {peak} -> {low} m/s");
    }
    let banked = setup("banked_oval");
    assert_eq!(braking_zones(&banked.ego_reference, BRAKING_DROP_MPS), Vec::<f64>::new());
}

#[wasm_bindgen_test(unsupported = test)]
fn every_zone_of_the_training_tracks_is_a_speed_peak_before_a_large_drop() {
    for (id, expected) in [("training_park", 9), ("braking_park", 6)] {
        let setup = setup(id);
        let zones = braking_zones(&setup.ego_reference, BRAKING_DROP_MPS);
        assert_eq!(zones.len(), expected, "{id}: {zones:?}");
        assert!(zones.windows(2).all(|w| w[1] - w[0] >= 50.0), "{id}: {zones:?}");
        for &s in &zones {
            let v = |x: f64| setup.ego_reference.road(x).v_ref;
            assert!(v(s) >= v(s - 4.0) && v(s) >= v(s + 4.0), "{id} at {s} m is no peak");
            assert!(v(s) - lowest_after(&setup, s) >= BRAKING_DROP_MPS, "{id} at {s} m");
        }
        // A larger drop keeps only some of the zones.
        assert!(braking_zones(&setup.ego_reference, 40.0).len() < expected, "{id}");
    }
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn monza_brakes_for_its_chicanes_and_corners() {
    let Some(circuits) = common::reference_circuits() else { return };
    let monza = circuits.iter().find(|p| p.ends_with("Monza.csv")).expect("Monza.csv among the circuits");
    let track = overtake::track::Track::load(monza).unwrap();
    let setup = Setup::new("Monza", track, PlannerConfig::default()).unwrap();
    let zones = braking_zones(&setup.ego_reference, BRAKING_DROP_MPS);
    // Rettifilo, Roggia, the two Lesmos, Ascari (its entry and its two later kinks) and
    // Parabolica: 8 zones, the Roggia's within 100 m of 1.96 km (the README's contacts lie
    // in that chicane, at 2.155 km).
    assert_eq!(zones.len(), 8, "{zones:?}");
    assert!(zones.iter().any(|&s| (s - 1964.0).abs() < 100.0), "{zones:?}");
    let roggia = zones.iter().copied().find(|&s| (s - 1964.0).abs() < 100.0).unwrap();
    assert!(setup.ego_reference.road(roggia).v_ref - lowest_after(&setup, roggia) > 50.0);
}

#[wasm_bindgen_test(unsupported = test)]
fn with_braking_starts_every_episode_starts_80_to_300_m_before_a_zone() {
    let track = setup("braking_park");
    let zones = braking_zones(&track.ego_reference, BRAKING_DROP_MPS);
    let length = track.ego_reference.length();
    let config = RaceEnvConfig { braking_starts: 1.0, ..RaceEnvConfig::default() };
    let mut env = RaceEnv::new(vec![Arc::clone(&track)], config).unwrap();
    let mut plain = RaceEnv::new(vec![Arc::clone(&track)], RaceEnvConfig::default()).unwrap();
    let mut anywhere = 0;
    for seed in 0..16 {
        env.reset(seed);
        let s = env.world().unwrap().ego().state.s.rem_euclid(length);
        let lead = zones.iter().map(|&z| (z - s).rem_euclid(length)).fold(f64::INFINITY, f64::min);
        assert!((80.0 - 1e-6..=300.0 + 1e-6).contains(&lead), "seed {seed}: {lead} m before the next zone");
        plain.reset(seed);
        let s = plain.world().unwrap().ego().state.s.rem_euclid(length);
        let lead = zones.iter().map(|&z| (z - s).rem_euclid(length)).fold(f64::INFINITY, f64::min);
        anywhere += usize::from(!(80.0..=300.0).contains(&lead));
    }
    // The zones' lead windows cover 6 × 220 m of the 4.5 km lap: most plain starts lie outside.
    assert!(anywhere >= 6, "only {anywhere} of 16 plain starts lie outside a window");
}

#[wasm_bindgen_test(unsupported = test)]
fn a_braking_share_outside_zero_to_one_is_refused_by_name() {
    for share in [-0.1, 1.5, f64::NAN] {
        let config = RaceEnvConfig { braking_starts: share, ..RaceEnvConfig::default() };
        let Err(e) = RaceEnv::new(vec![setup("oval")], config) else { panic!("{share} accepted") };
        assert!(e.contains("braking_starts") && e.contains(&share.to_string()), "{e}");
    }
}
