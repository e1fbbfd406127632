//! The forward–backward speed profile against closed forms; runs natively and in Node.

use overtake::track::speed_profile::{self, PathSample};
use overtake::track::{Attitude, Track};
use overtake::vehicle::Vehicle;
use wasm_bindgen_test::wasm_bindgen_test;

/// Constant limits (no downforce table), no drag, a strong engine: closed forms apply.
fn simple_car(drag: f64) -> Vehicle {
    let text = format!(
        r#"{{"name": "simple", "mass_kg": 1000.0, "length_m": 4.0, "width_m": 2.0,
        "safety_margin_m": 0.0, "v_max_mps": 80.0, "drag_coeff_kg_per_m": {drag},
        "kappa_max_per_m": 0.5,
        "gg": {{"p": 2.0, "ax_max_mps2": 10.0, "ax_min_mps2": -10.0, "ay_max_mps2": 10.0}},
        "engine_ax_max_mps2": [[0.0, 50.0]]}}"#
    );
    Vehicle::from_json("simple.json", &text).unwrap()
}

fn circle_track(radius: f64) -> Track {
    let mut csv = String::from("# x_m,y_m,w_tr_right_m,w_tr_left_m\n");
    for k in 0..360 {
        let a = core::f64::consts::TAU * k as f64 / 360.0;
        csv.push_str(&format!("{},{},5,5\n", radius * a.cos(), radius * a.sin()));
    }
    Track::parse("circle.csv", &csv).unwrap()
}

#[wasm_bindgen_test(unsupported = test)]
fn circle_speed_is_the_lateral_cap() {
    let car = simple_car(0.0);
    for radius in [40.0, 150.0] {
        let track = circle_track(radius);
        let samples = speed_profile::samples_along(track.line(), &track, 2.0);
        let profile = speed_profile::compute(&samples, &car);
        let expected = (10.0 * radius).sqrt();
        for v in &profile.v {
            assert!((v / expected - 1.0).abs() < 1e-3, "R {radius}: {v} vs {expected}");
        }
        let lap = core::f64::consts::TAU * radius / expected;
        assert!((profile.lap_time_s / lap - 1.0).abs() < 1e-3);
    }
}

/// A straight "loop" of flat samples with one very tight corner at sample 0, so the car must
/// slow to nearly zero there and the passes are pure acceleration and braking.
fn straight_with_hairpin(length: f64, ds: f64) -> Vec<PathSample> {
    let n = (length / ds) as usize;
    (0..n)
        .map(|i| PathSample {
            s: i as f64 * ds,
            ds,
            kappa: if i == 0 { 10.0 } else { 0.0 },
            attitude: Attitude::default(),
        })
        .collect()
}

#[wasm_bindgen_test(unsupported = test)]
fn braking_and_acceleration_follow_constant_deceleration_closed_forms() {
    let car = simple_car(0.0);
    let samples = straight_with_hairpin(2000.0, 1.0);
    let profile = speed_profile::compute(&samples, &car);
    let v0 = profile.v[0]; // sqrt(10 m/s² · 0.1 m) = 1 m/s at the hairpin
    assert!((v0 - 1.0).abs() < 1e-6);
    let n = samples.len();
    for d in [10usize, 100, 250] {
        // Braking into sample 0 from d metres before it: v² = v0² + 2·a·d.
        let braking = profile.v[n - d];
        assert!((braking - (v0 * v0 + 20.0 * d as f64).sqrt()).abs() < 1e-6, "{d} m before: {braking}");
        // Accelerating away with the same (tyre-limited) 10 m/s², from sample 1: on the hairpin
        // sample itself the tyres are at their lateral limit and leave nothing to accelerate.
        let accel = profile.v[d];
        assert!((accel - (v0 * v0 + 20.0 * (d - 1) as f64).sqrt()).abs() < 1e-4, "{d} m after: {accel}");
    }
    // Top speed 80 m/s: reached 319.95 m after the hairpin, held to 319.95 m before the next one.
    assert_eq!(profile.v[1000], 80.0);
}

#[wasm_bindgen_test(unsupported = test)]
fn drag_lowers_the_straight_line_speed_and_lengthens_the_lap() {
    let samples = straight_with_hairpin(2000.0, 1.0);
    let clean = speed_profile::compute(&samples, &simple_car(0.0));
    let draggy = speed_profile::compute(&samples, &simple_car(3.0));
    // With drag c = 3 kg/m the net forward acceleration 10 − 3v²/1000 vanishes at 57.7 m/s.
    assert!(draggy.v_max() < 57.8 && draggy.v_max() > 50.0, "{}", draggy.v_max());
    assert!(draggy.lap_time_s > clean.lap_time_s);
}

#[wasm_bindgen_test(unsupported = test)]
fn a_banked_turn_is_faster_than_the_same_turn_flat() {
    let car = simple_car(0.0);
    let turn = |bank_deg: f64| {
        let attitude = Attitude { bank: (-bank_deg).to_radians(), ..Attitude::default() };
        let samples: Vec<PathSample> =
            (0..300).map(|i| PathSample { s: i as f64, ds: 1.0, kappa: 1.0 / 100.0, attitude }).collect();
        speed_profile::compute(&samples, &car).v_min()
    };
    let flat = turn(0.0);
    let banked = turn(20.0);
    assert!((flat - 31.6228).abs() < 1e-3, "flat {flat}");
    // Outside edge 20° up on a left turn: gravity takes g·sin 20° of the lateral demand and the
    // load rises by the centripetal part pressing into the road.
    assert!(banked > 1.25 * flat, "banked {banked} vs flat {flat}");
}
