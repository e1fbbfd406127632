//! Where and how opponents appear on the shipped Yas Marina: the default start speed leaves
//! room to brake into the profile, the spawn offset keeps the planner's track band over the
//! first second, and a car started that way plans its first step without a fallback, all
//! around the lap. Natively and in Node (the shipped tracks are built into the library).

use std::sync::Arc;

use overtake::planner::PlannerConfig;
use overtake::sim::{
    EgoStart, Mode, OpponentKind, OpponentStart, Scenario, Setup, World, spawn_offset, spawn_speed,
    start_braking,
};
use overtake::track::shipped;
use wasm_bindgen_test::wasm_bindgen_test;

fn yas_marina() -> Arc<Setup> {
    let track = shipped::shipped("yas_marina").unwrap().unwrap();
    Arc::new(Setup::new("yas_marina", track, PlannerConfig::default()).unwrap())
}

/// Stations every 25 m around the lap, m.
fn stations(setup: &Setup) -> Vec<f64> {
    let length = setup.opponent_reference.length();
    (0..(length / 25.0) as usize).map(|i| 25.0 * i as f64).collect()
}

#[wasm_bindgen_test(unsupported = test)]
fn the_default_start_speed_can_brake_into_the_profile_at_5_m_per_s2() {
    let setup = yas_marina();
    let reference = &setup.opponent_reference;
    let mut slowed = 0;
    for s in stations(&setup) {
        let v_ref = reference.road(s).v_ref;
        let v = spawn_speed(reference, s);
        assert!(v <= v_ref && v > 0.0, "s {s}: {v} m/s against the profile's {v_ref}");
        // Checked every metre over the horizon, finer than the function's own 2 m samples.
        for d in (0..=(3.0 * v_ref) as usize).map(|d| d as f64) {
            let there = reference.road(s + d).v_ref;
            let reachable = (there * there + 2.0 * 5.0 * d).sqrt();
            assert!(v <= reachable + 0.3, "s {s}: {v} m/s cannot brake to {there} m/s in {d} m");
        }
        let need = start_braking(reference, s, v);
        // Both sample the road every 2 m or less, at different points: a little slack.
        assert!(need <= 5.05, "s {s}: {need} m/s²");
        if v < v_ref - 1.0 {
            slowed += 1;
            // Where it is slowed, the profile's own speed would need harder braking than that.
            assert!(start_braking(reference, s, v_ref) > 5.0, "s {s}");
        }
    }
    // The lap has braking zones, so some starts are slowed and most are not.
    let total = stations(&setup).len();
    assert!(slowed >= 10 && slowed < total / 2, "{slowed} of {total} starts slowed");
}

#[wasm_bindgen_test(unsupported = test)]
fn a_spawn_offset_keeps_the_planners_band_for_a_second() {
    let setup = yas_marina();
    let (reference, vehicle) = (&setup.opponent_reference, &setup.opponent_vehicle);
    let reach = vehicle.clearance_m();
    let mut clamped = 0;
    for s in stations(&setup) {
        let v = spawn_speed(reference, s);
        for drawn in [-2.0, -1.0, 0.0, 1.0, 2.0] {
            let n = spawn_offset(reference, vehicle, s, drawn);
            if n != drawn {
                clamped += 1;
            }
            for d in (0..=v as usize).map(|d| d as f64) {
                let road = reference.road(s + d);
                assert!(
                    n <= road.w_left - reach && n >= reach - road.w_right,
                    "s {s}, drawn {drawn}: n {n} leaves the band {:.3}..{:.3} {d} m on",
                    reach - road.w_right,
                    road.w_left - reach
                );
            }
        }
    }
    // The raceline runs near the edges at the apexes: ±2 m offsets there get pulled in.
    assert!(clamped > 20, "{clamped} offsets clamped");
}

#[wasm_bindgen_test(unsupported = test)]
fn a_car_started_at_its_default_speed_plans_its_first_step_without_a_fallback() {
    let setup = yas_marina();
    let (reference, vehicle) = (&setup.opponent_reference, &setup.opponent_vehicle);
    let length = reference.length();
    let mut braking = 0;
    for s in stations(&setup) {
        let gap = 40.0;
        if reference.road(s + gap).a_ref < -5.0 {
            braking += 1;
        }
        let n = spawn_offset(reference, vehicle, s + gap, 0.0);
        let scenario = Scenario {
            track: "yas_marina".to_owned(),
            seed: 3,
            ego: EgoStart { s_m: s, n_m: 0.0, v_mps: Some(10.0) },
            mode: Mode::Nr,
            opponents: vec![OpponentStart { kind: OpponentKind::Raceline, gap_m: gap, n_m: n, v_mps: None }],
            respawn: false,
            distance_m: Some(length),
        };
        let mut world = World::new(Arc::clone(&setup), &scenario).unwrap();
        world.step();
        let plan = world.cars[1].plan.as_ref().unwrap();
        assert!(plan.fallback.is_none(), "s {:.0}: the opponent's first plan fell back", s + gap);
    }
    assert!(braking >= 10, "{braking} starts in a braking zone");
}
