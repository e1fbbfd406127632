//! Geometry and loader tests that run natively and, via wasm-bindgen-test, in Node.
//! They read only the project's own tracks (compiled in), so they run on a fresh clone too.

use glam::DVec2;
use overtake::track::{Location, Track};
use wasm_bindgen_test::wasm_bindgen_test;

const OVAL: &str = include_str!("../tracks/oval.json");

/// Analytic length of the oval layout: two 400 m straights and two half circles of 120 m.
fn oval_length_m() -> f64 {
    2.0 * 400.0 + 2.0 * core::f64::consts::PI * 120.0
}

#[wasm_bindgen_test(unsupported = test)]
fn oval_length_matches_its_layout() {
    let track = Track::parse("tracks/oval.json", OVAL).unwrap();
    assert_eq!(track.name(), "Oval");
    // 5 m chords on a 120 m radius are shorter than the arc by about θ²/24 ≈ 7e-5 of it.
    let err = track.length() - oval_length_m();
    assert!((-0.1..0.0).contains(&err), "length error {err} m");
}

#[wasm_bindgen_test(unsupported = test)]
fn oval_edges_sit_half_a_width_from_the_centreline() {
    let track = Track::parse("tracks/oval.json", OVAL).unwrap();
    let (left, right) = (track.left_edge(), track.right_edge());
    for (i, &c) in track.centerline().points().iter().enumerate() {
        assert!((left[i].distance(c) - 7.0).abs() < 1e-9);
        assert!((right[i].distance(c) - 7.0).abs() < 1e-9);
    }
    // Anticlockwise: the left edge is the inner one, so it encloses less area.
    let centre = DVec2::new(200.0, 120.0);
    let mean = |pts: &[DVec2]| pts.iter().map(|p| p.distance(centre)).sum::<f64>() / pts.len() as f64;
    assert!(mean(&left) < mean(&right));
    assert!(track.centerline().signed_area() > 0.0);
}

#[wasm_bindgen_test(unsupported = test)]
fn start_line_spans_the_track_at_point_zero() {
    let track = Track::parse("tracks/oval.json", OVAL).unwrap();
    let (a, b) = track.start_line();
    assert!((a.distance(b) - 14.0).abs() < 1e-9);
    assert!(((a + b) * 0.5).length() < 1e-9);
    // The oval starts heading +x, so the line runs across it along y (tilted by the arc
    // that ends at point 0, since vertex normals average both neighbours).
    assert!((a.x - b.x).abs() < 0.2, "{a:?} {b:?}");
}

#[wasm_bindgen_test(unsupported = test)]
fn csv_and_json_of_the_same_points_give_the_same_track() {
    let json = Track::parse("tracks/oval.json", OVAL).unwrap();
    let mut csv = String::from("# x_m,y_m,w_tr_right_m,w_tr_left_m\n");
    for (i, p) in json.centerline().points().iter().enumerate() {
        csv.push_str(&format!("{},{},{},{}\n", p.x, p.y, json.w_right()[i], json.w_left()[i]));
    }
    let from_csv = Track::parse("oval.csv", &csv).unwrap();
    assert_eq!(from_csv.length(), json.length());
    assert_eq!(from_csv.bounds(), json.bounds());
}

#[wasm_bindgen_test(unsupported = test)]
fn json_with_a_negative_width_names_point_and_column() {
    let bad = OVAL.replacen("[5.000, 0.000, 7.000, 7.000]", "[5.000, 0.000, 7.000, -7.000]", 1);
    let err = Track::parse("neg.json", &bad).unwrap_err();
    assert_eq!(err.location, Location::Point { index: 1, column: Some("w_tr_left_m".into()) });
    assert!(err.to_string().starts_with("neg.json, points[1], column w_tr_left_m: width -7"), "{err}");
}

#[wasm_bindgen_test(unsupported = test)]
fn json_with_an_unknown_field_or_version_is_rejected() {
    let extra = OVAL.replacen("\"version\": 1,", "\"version\": 1, \"colour\": \"red\",", 1);
    let err = Track::parse("extra.json", &extra).unwrap_err();
    assert!(err.to_string().contains("unknown field `colour`"), "{err}");
    let future = OVAL.replacen("\"version\": 1,", "\"version\": 7,", 1);
    let err = Track::parse("future.json", &future).unwrap_err();
    assert!(err.to_string().contains("field version is 7"), "{err}");
}

#[wasm_bindgen_test(unsupported = test)]
fn json_syntax_error_names_the_line() {
    let broken = OVAL.replacen("[10.000, 0.000, 7.000, 7.000],", "[10.000, 0.000, 7.000 7.000],", 1);
    let err = Track::parse("broken.json", &broken).unwrap_err();
    let Location::Line { line, .. } = err.location else { panic!("{err}") };
    assert_eq!(line, 10, "{err}");
}

/// Proves this file really ran under Node: only there is `process.versions.node` defined.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen_test]
fn runs_in_node() {
    let global = js_sys::global();
    let process = js_sys::Reflect::get(&global, &"process".into()).unwrap();
    let versions = js_sys::Reflect::get(&process, &"versions".into()).unwrap();
    let node = js_sys::Reflect::get(&versions, &"node".into()).unwrap();
    let version = node.as_string().expect("process.versions.node is a string in Node");
    assert!(version.split('.').next().unwrap().parse::<u32>().unwrap() >= 18, "node {version}");
}
