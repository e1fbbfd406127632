//! Native tests of the track loaders on the real circuits in ../shared/tracks-reference and on
//! malformed input. The reference data is not part of the project: where ../shared is absent
//! (a fresh clone), those tests say so and pass without checking.
#![cfg(not(target_arch = "wasm32"))] // reads files and spawns processes: native only

use overtake::track::{Location, Track};

mod common;

/// Official lap lengths (km) from the reference README, for the centreline-length check.
const OFFICIAL_KM: [(&str, f64); 3] = [("Monza", 5.793), ("YasMarina", 5.554), ("Spa", 7.004)];

#[test]
fn every_reference_circuit_loads_with_plausible_geometry() {
    let Some(files) = common::reference_circuits() else { return };
    assert_eq!(files.len(), 25, "the reference folder holds 25 circuits");
    for path in files {
        let track = Track::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let name = track.name().to_owned();
        assert!(track.len() >= 400, "{name}: {} points", track.len());
        // Every circuit is 2.2–7.1 km and sampled about every 5 m (README table).
        assert!((2200.0..7100.0).contains(&track.length()), "{name}: {} m", track.length());
        let mean_step = track.length() / track.len() as f64;
        assert!((4.5..5.5).contains(&mean_step), "{name}: mean step {mean_step}");
        for (w_r, w_l) in track.w_right().iter().zip(track.w_left()) {
            assert!(w_r + w_l > 7.0, "{name}: width {w_r} + {w_l}");
        }
        if let Some((_, km)) = OFFICIAL_KM.iter().find(|(n, _)| *n == name) {
            let rel = (track.length() / 1000.0 - km) / km;
            assert!(rel.abs() < 0.0025, "{name}: length off official by {:.3} %", rel * 100.0);
        }
    }
}

#[test]
fn driving_direction_matches_the_real_circuits() {
    let Some(files) = common::reference_circuits() else { return };
    let area = |name: &str| {
        let path = files.iter().find(|p| p.file_stem().is_some_and(|s| s == name)).expect(name);
        Track::load(path).unwrap().centerline().signed_area()
    };
    assert!(area("Monza") < 0.0, "Monza runs clockwise");
    assert!(area("YasMarina") > 0.0, "Yas Marina runs anticlockwise");
}

const GOOD_HEADER: &str = "# x_m,y_m,w_tr_right_m,w_tr_left_m\n";

fn square_rows() -> Vec<&'static str> {
    vec!["0,0,5,5", "100,0,5,5", "100,100,5,5", "0,100,5,5", "-50,50,5,5"]
}

fn csv_with(rows: &[&str]) -> String {
    let mut text = GOOD_HEADER.to_owned();
    for r in rows {
        text.push_str(r);
        text.push('\n');
    }
    text
}

fn line_error(text: &str) -> (usize, Option<String>, String) {
    let err = Track::parse("bad.csv", text).expect_err("must be rejected");
    let message = err.to_string();
    match err.location {
        Location::Line { line, column } => (line, column, message),
        other => panic!("expected a line location, got {other:?} ({message})"),
    }
}

#[test]
fn missing_column_names_the_line_and_the_column() {
    let mut rows = square_rows();
    rows[2] = "100,100,5";
    let (line, _, msg) = line_error(&csv_with(&rows));
    assert_eq!(line, 4); // header is line 1
    assert!(msg.contains("expected 4 columns, found 3") && msg.contains("w_tr_left_m"), "{msg}");
}

#[test]
fn nan_names_the_line_and_the_column() {
    let mut rows = square_rows();
    rows[1] = "100,NaN,5,5";
    let (line, column, msg) = line_error(&csv_with(&rows));
    assert_eq!((line, column.as_deref()), (3, Some("y_m")));
    assert!(msg.contains("not a finite number"), "{msg}");
}

#[test]
fn text_in_a_number_cell_is_quoted_in_the_error() {
    let mut rows = square_rows();
    rows[0] = "0,zero,5,5";
    let (line, column, msg) = line_error(&csv_with(&rows));
    assert_eq!((line, column.as_deref()), (2, Some("y_m")));
    assert!(msg.contains("`zero`"), "{msg}");
}

#[test]
fn negative_width_names_the_line_and_the_column() {
    let mut rows = square_rows();
    rows[3] = "0,100,5,-1.5";
    let (line, column, msg) = line_error(&csv_with(&rows));
    assert_eq!((line, column.as_deref()), (5, Some("w_tr_left_m")));
    assert!(msg.contains("-1.5"), "{msg}");
}

/// Found by the `track_csv` fuzz target (fuzz/regressions/track_csv/point_1e100_m_away_exhausts_memory):
/// one coordinate of 7.8e100 m made the edge check's spatial hash fill billions of cells.
#[test]
fn track_csv_with_a_point_1e100_m_away_is_rejected_naming_the_column() {
    let mut rows = square_rows();
    rows[2] = "7.8e100,100,5,5";
    let (line, column, msg) = line_error(&csv_with(&rows));
    assert_eq!((line, column.as_deref()), (4, Some("x_m")));
    assert!(msg.contains("coordinate 7.8e100 m lies beyond ±1e6 m"), "{msg}");
}

/// The same input's second cost: each 1.4e101 m segment was resampled every metre. Found while
/// fixing the case above; a lap's length is now bounded before anything that grows with it.
#[test]
fn track_csv_longer_than_100_km_is_rejected_naming_its_length() {
    let text = csv_with(&["0,-1e6,5,5", "1e6,0,5,5", "0,1e6,5,5", "-1e6,0,5,5"]);
    let err = Track::parse("diamond.csv", &text).expect_err("a 5657 km lap");
    assert!(err.to_string().contains("the centreline is 5657 km long; at most 100 km is accepted"), "{err}");
}

/// Within the bound, long segments load: a diamond with 21 km sides once filled 600 × 600
/// edge-check hash cells per segment; the cells now grow with the longest segment (its load time
/// is in the `track_load` bench).
#[test]
fn track_csv_with_21_km_straights_loads() {
    let text = csv_with(&["0,-15000,5,5", "15000,0,5,5", "0,15000,5,5", "-15000,0,5,5"]);
    let track = Track::parse("diamond.csv", &text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(track.len(), 4);
    // The smooth loop through the corners: between the diamond (84.9 km) and its circle (94.2 km).
    assert!((84_000.0..95_000.0).contains(&track.length()), "{}", track.length());
}

#[test]
fn zero_width_is_rejected() {
    let mut rows = square_rows();
    rows[0] = "0,0,0,5";
    let (line, column, _) = line_error(&csv_with(&rows));
    assert_eq!((line, column.as_deref()), (2, Some("w_tr_right_m")));
}

#[test]
fn fewer_than_four_points_is_rejected() {
    let err = Track::parse("tiny.csv", &csv_with(&square_rows()[..3])).expect_err("3 points");
    assert_eq!(err.location, Location::File);
    assert!(err.to_string().contains("has 3 centreline points, at least 4"), "{err}");
}

#[test]
fn duplicate_consecutive_point_names_its_line() {
    let mut rows = square_rows();
    rows.insert(2, "100,0,6,6");
    let (line, _, msg) = line_error(&csv_with(&rows));
    assert_eq!(line, 4);
    assert!(msg.contains("repeats the previous point"), "{msg}");
}

#[test]
fn header_missing_a_column_is_rejected_on_line_one() {
    let text = "# x_m,y_m,w_tr_right_m\n0,0,5\n";
    let (line, column, _) = line_error(text);
    assert_eq!((line, column.as_deref()), (1, Some("w_tr_left_m")));
}

#[test]
fn a_loop_stored_closed_is_opened() {
    let mut rows = square_rows();
    rows.push("0,0,5,5");
    let track = Track::parse("closed.csv", &csv_with(&rows)).unwrap();
    assert_eq!(track.len(), 5);
    assert_eq!(track.name(), "closed");
}
