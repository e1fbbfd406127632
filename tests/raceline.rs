//! Native tests of the minimum-curvature raceline on the real circuits in
//! ../shared/tracks-reference (skipped where that folder is absent) and on synthetic tracks.
#![cfg(not(target_arch = "wasm32"))] // reads files: native only

mod common;

use glam::DVec2;
use overtake::geometry::SmoothLoop;
use overtake::track::raceline::{RacelineError, RacelineOptions, min_curvature};
use overtake::track::{Track, speed_profile};
use overtake::vehicle::Vehicle;

/// Distance the car centre keeps from each edge in these tests, m.
const CLEARANCE_M: f64 = 1.2;

/// Signed three-point circle curvature at every vertex of a closed polyline, 1/m.
fn menger(points: &[DVec2]) -> Vec<f64> {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b, c) = (points[(i + n - 1) % n], points[i], points[(i + 1) % n]);
            2.0 * (b - a).perp_dot(c - b) / (a.distance(b) * b.distance(c) * a.distance(c))
        })
        .collect()
}

/// Σ κ_i²·h_i (h_i the mean of the neighbouring steps): the discrete ∫κ² ds, 1/m.
fn curvature_energy(points: &[DVec2]) -> f64 {
    let n = points.len();
    let kappa = menger(points);
    (0..n)
        .map(|i| {
            let h =
                0.5 * (points[(i + n - 1) % n].distance(points[i]) + points[i].distance(points[(i + 1) % n]));
            kappa[i] * kappa[i] * h
        })
        .sum()
}

fn closed_length(points: &[DVec2]) -> f64 {
    (0..points.len()).map(|i| points[i].distance(points[(i + 1) % points.len()])).sum()
}

/// Text of a racetrack-database CSV with constant widths through `points`.
fn csv(points: &[DVec2], w_right: f64, w_left: f64) -> String {
    let mut text = String::from("# x_m,y_m,w_tr_right_m,w_tr_left_m\n");
    for p in points {
        text.push_str(&format!("{},{},{w_right},{w_left}\n", p.x, p.y));
    }
    text
}

fn ring(radius: f64, count: usize) -> Vec<DVec2> {
    (0..count)
        .map(|k| {
            let a = core::f64::consts::TAU * k as f64 / count as f64;
            DVec2::new(radius * libm::cos(a), radius * libm::sin(a))
        })
        .collect()
}

#[test]
fn every_reference_circuit_gets_a_feasible_raceline_with_less_curvature() {
    let Some(files) = common::reference_circuits() else { return };
    assert_eq!(files.len(), 25, "the reference folder holds 25 circuits");
    let options = RacelineOptions::default();
    let mut shorter = 0;
    let ego = Vehicle::ego_preset();
    for path in &files {
        let track = Track::load(path).unwrap_or_else(|e| panic!("{e}"));
        let name = track.name().to_owned();
        let raceline = min_curvature(&track, CLEARANCE_M, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
        let line = track.line();
        let points = raceline.points(&track);
        for (i, (&s, &n)) in raceline.s_m.iter().zip(&raceline.offset_m).enumerate() {
            let (lo, hi) = (CLEARANCE_M - track.w_right_at(s), track.w_left_at(s) - CLEARANCE_M);
            assert!((lo..=hi).contains(&n), "{name}: offset {n} at s = {s} outside [{lo}, {hi}]");
            let f = line.project(points[i], Some(s));
            let (lo, hi) =
                (CLEARANCE_M - track.w_right_at(f.s) - 0.01, track.w_left_at(f.s) - CLEARANCE_M + 0.01);
            assert!(
                (lo..=hi).contains(&f.n),
                "{name}: point {i} projects to n = {} at s = {} outside [{lo}, {hi}]",
                f.n,
                f.s
            );
        }
        let centre: Vec<DVec2> = raceline.s_m.iter().map(|&s| line.position(s)).collect();
        let (e_centre, e_race) = (curvature_energy(&centre), curvature_energy(&points));
        let (l_centre, l_race) = (closed_length(&centre), closed_length(&points));
        println!(
            "{name:>14}: {} samples, {} iterations, curvature error {:.1e} 1/m, ∫κ² {e_centre:.4} -> {e_race:.4} 1/m, \
             length {l_centre:.1} -> {l_race:.1} m",
            points.len(),
            raceline.iterations,
            raceline.curvature_error_per_m
        );
        assert!(e_race < e_centre, "{name}: ∫κ² {e_race} not below the centreline's {e_centre}");
        shorter += usize::from(l_race < l_centre);
        // And it is faster for the ego car than its centreline.
        let lap = |path: &SmoothLoop| {
            speed_profile::compute(&speed_profile::samples_along(path, &track, 2.0), &ego).lap_time_s
        };
        let (t_centre, t_race) = (lap(line), lap(&SmoothLoop::through(&points)));
        println!("{name:>14}: lap {t_centre:.2} s on the centreline, {t_race:.2} s on the raceline");
        assert!(
            t_race < t_centre,
            "{name}: raceline lap {t_race} s not faster than the centreline's {t_centre} s"
        );
    }
    println!("raceline shorter than the centreline on {shorter} of {} circuits", files.len());
    assert!(2 * shorter > files.len(), "shorter on only {shorter} circuits");
}

#[test]
fn a_ring_gets_a_constant_offset_at_the_outer_clearance() {
    // Radius 100 m, 10 m wide, a point about every 5 m, anticlockwise: the outside is on the right.
    let (radius, half_width) = (100.0, 5.0);
    let track = Track::parse("ring.csv", &csv(&ring(radius, 126), half_width, half_width)).unwrap();
    let raceline = min_curvature(&track, CLEARANCE_M, &RacelineOptions::default()).unwrap();
    let outer = -(half_width - CLEARANCE_M);
    for (&s, &n) in raceline.s_m.iter().zip(&raceline.offset_m) {
        assert!((n - outer).abs() < 0.01, "offset {n} at s = {s}, expected {outer}");
    }
    let kappa = menger(&raceline.points(&track));
    let expected = 1.0 / (radius + half_width - CLEARANCE_M);
    assert!(kappa.iter().all(|k| (k - expected).abs() < 1e-4), "{kappa:?}");
    println!(
        "ring: {} iterations, curvature error {:.1e}",
        raceline.iterations, raceline.curvature_error_per_m
    );
}

#[test]
fn a_track_narrower_than_twice_the_clearance_is_rejected() {
    let track = Track::parse("narrow.csv", &csv(&ring(100.0, 126), 1.1, 1.1)).unwrap();
    let err = min_curvature(&track, CLEARANCE_M, &RacelineOptions::default()).unwrap_err();
    assert!(matches!(err, RacelineError::TooNarrow { .. }), "{err}");
    let message = err.to_string();
    assert!(message.contains("s = 0.0 m") && message.contains("1.1 m left + 1.1 m right"), "{message}");
}
