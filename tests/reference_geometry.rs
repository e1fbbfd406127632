//! Spline and Frenet accuracy on the real circuits of ../shared/tracks-reference, and the 3D
//! track files. Where ../shared is absent (a fresh clone) each test prints SKIP and passes.
#![cfg(not(target_arch = "wasm32"))] // reads files: native only

use overtake::geometry::Frenet;
use overtake::track::Track;

mod common;

fn circuits() -> Vec<Track> {
    let Some(paths) = common::reference_circuits() else { return Vec::new() };
    paths.iter().map(|p| Track::load(p).unwrap()).collect()
}

#[test]
fn smooth_line_passes_within_a_millimetre_of_every_input_point() {
    for track in circuits() {
        let line = track.line();
        for (i, &p) in track.centerline().points().iter().enumerate() {
            let s = line.input_s()[i];
            let err = line.position(s).distance(p);
            assert!(err < 1e-3, "{}: point {i} is {err} m off the line", track.name());
        }
        // Arc length parameterisation: 1 m along s is 1 m along the curve.
        for k in 0..200 {
            let s = k as f64 * line.length() / 200.0;
            let speed = line.position(s + 0.05).distance(line.position(s - 0.05)) / 0.1;
            assert!((speed - 1.0).abs() < 1e-4, "{}: |dr/ds| = {speed} at {s}", track.name());
        }
    }
}

#[test]
fn frenet_round_trip_is_below_a_millimetre_on_every_circuit() {
    for track in circuits() {
        let line = track.line();
        let mut worst: f64 = 0.0;
        let mut singular = 0;
        let steps = (line.length() / 3.7) as usize;
        for k in 0..steps {
            let s = k as f64 * 3.7;
            let kappa = line.at(s).kappa;
            for n in [-0.9 * track.w_right_at(s), 0.0, 0.9 * track.w_left_at(s)] {
                // Inside a corner tighter than |n| the Frenet frame itself is singular (1 − κn ≤ 0
                // puts the point past the centre of curvature): no projection can round-trip.
                if kappa * n > 0.8 {
                    singular += 1;
                    continue;
                }
                let p = line.to_cartesian(Frenet { s, n });
                // The hint is a previous step's s: a few metres behind, across the seam too.
                let back = line.project(p, Some(s - 4.0));
                let err = line.delta_s(s, back.s).abs().max((back.n - n).abs());
                worst = worst.max(err);
            }
        }
        assert!(worst < 1e-3, "{}: worst round-trip error {worst} m", track.name());
        assert!(
            singular * 200 <= steps * 3,
            "{}: {singular} points inside the centre of curvature",
            track.name()
        );
    }
}

#[test]
fn curvature_of_the_real_circuits_is_plausible() {
    for track in circuits() {
        let line = track.line();
        let max_kappa =
            (0..(line.length() as usize)).map(|k| line.at(k as f64).kappa.abs()).fold(0.0, f64::max);
        // Tightest corners have radii from about 6 m (a kink in Shanghai's data) to 180 m (the IMS oval).
        assert!((0.004..0.2).contains(&max_kappa), "{}: max curvature {max_kappa}", track.name());
        // A closed loop turns by ±2π: ∫κ ds.
        let total: f64 = (0..(line.length() as usize * 2)).map(|k| line.at(k as f64 * 0.5).kappa * 0.5).sum();
        let turns = total / core::f64::consts::TAU;
        // Suzuka's figure-eight crosses itself, so its total turning is zero.
        let expected = if track.name() == "Suzuka" { 0.0 } else { turns.round() };
        assert!(expected.abs() <= 1.0 && (turns - expected).abs() < 0.01, "{}: {turns} turns", track.name());
    }
}

#[test]
fn three_d_tracks_load_with_banking_and_slope() {
    let Some(dir) = common::reference("3d/sampling_based_3D_local_planning") else { return };
    let lvms = Track::load(&dir.join("lvms_3d_smoothed.csv")).unwrap();
    let mpcb = Track::load(&dir.join("mpcb_3d_smoothed.csv")).unwrap();
    assert!(lvms.is_3d() && mpcb.is_3d());
    // Lengths of the horizontal projection: within 2.5 % of the 3D lengths (2471.8, 6249.9 m).
    assert!((lvms.length() / 2471.8 - 1.0).abs() < 0.025, "lvms {}", lvms.length());
    assert!((mpcb.length() / 6249.9 - 1.0).abs() < 0.025, "mpcb {}", mpcb.length());
    let banks: Vec<f64> = (0..2400).map(|k| lvms.attitude(k as f64).bank.to_degrees()).collect();
    let (lo, hi) = banks.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!((-20.5..-19.0).contains(&lo) && (-7.0..-5.0).contains(&hi), "LVMS banking {lo}..{hi}°");
    let z: Vec<f64> = (0..6000).map(|k| mpcb.attitude(k as f64).z).collect();
    let (zl, zh) = z.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!((zh - zl - 175.4).abs() < 5.0, "Bathurst elevation range {}", zh - zl);
}
