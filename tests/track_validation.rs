//! Track files whose edges fold or whose parts overlap are rejected, with the place named.
#![cfg(not(target_arch = "wasm32"))]

use overtake::track::{Location, Track};

/// CSV of a circle of `radius` m with constant half-width `half` m, optionally stretched.
fn ring(radius: f64, half: f64, count: usize, cx: f64) -> Vec<String> {
    (0..count)
        .map(|k| {
            let a = core::f64::consts::TAU * k as f64 / count as f64;
            format!("{:.4},{:.4},{half},{half}", cx + radius * a.cos(), radius * a.sin())
        })
        .collect()
}

/// The error for a track that must be rejected (a Track's Debug output is far too long to print).
fn reject(file: &str, text: &str) -> overtake::track::TrackError {
    match Track::parse(file, text) {
        Ok(track) => panic!("{file} was accepted: {} points, {:.1} m", track.len(), track.length()),
        Err(e) => e,
    }
}

fn csv(rows: &[String]) -> String {
    format!("# x_m,y_m,w_tr_right_m,w_tr_left_m\n{}\n", rows.join("\n"))
}

#[test]
fn width_larger_than_the_corner_radius_is_a_fold() {
    // Anticlockwise circle of 20 m: a 25 m left width folds the inner edge.
    let mut rows = ring(20.0, 5.0, 40, 0.0);
    rows[10] = {
        let a = core::f64::consts::TAU * 10.0 / 40.0;
        format!("{:.4},{:.4},5,25", 20.0 * a.cos(), 20.0 * a.sin())
    };
    let err = reject("fold.csv", &csv(&rows));
    assert!(err.to_string().contains("the left width 25 m exceeds the corner radius 20.0 m"), "{err}");
    assert!(matches!(err.location, Location::Line { line: 2..=14, .. }), "{err}");
}

#[test]
fn two_parts_of_the_track_side_by_side_overlap() {
    // A hairpin-ended loop whose straights run 12 m apart: 5 m half-widths fit, but in the
    // middle 200 m both widen to 6.5 m towards each other, so the road surfaces overlap there.
    let wide = |x: f64| if (150.0..=350.0).contains(&x) { 6.5 } else { 5.0 };
    let mut rows = Vec::new();
    for k in 0..100 {
        let x = k as f64 * 5.0;
        rows.push(format!("{x},0,5,{}", wide(x)));
    }
    for k in 0..12 {
        let a = -core::f64::consts::FRAC_PI_2 + core::f64::consts::PI * k as f64 / 12.0;
        rows.push(format!("{:.4},{:.4},5,5", 500.0 + 6.0 * a.cos(), 6.0 + 6.0 * a.sin()));
    }
    for k in 0..100 {
        let x = 500.0 - k as f64 * 5.0;
        rows.push(format!("{x},12,5,{}", wide(x)));
    }
    for k in 0..12 {
        let a = core::f64::consts::FRAC_PI_2 + core::f64::consts::PI * k as f64 / 12.0;
        rows.push(format!("{:.4},{:.4},5,5", 6.0 * a.cos(), 6.0 + 6.0 * a.sin()));
    }
    let err = reject("overlap.csv", &csv(&rows));
    assert!(err.to_string().contains("two parts of the track overlap"), "{err}");
    // The same loop with 5 m everywhere is a valid (if tight) track.
    let narrow: Vec<String> = rows.iter().map(|r| r.replace(",6.5", ",5")).collect();
    Track::parse("narrow.csv", &csv(&narrow)).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_real_figure_eight_is_accepted_and_a_plain_ring_too() {
    // Lemniscate of Gerono scaled: crosses itself once at the origin, at right angles.
    let rows: Vec<String> = (0..400)
        .map(|k| {
            let t = core::f64::consts::TAU * k as f64 / 400.0;
            format!("{:.4},{:.4},5,5", 300.0 * t.sin(), 300.0 * t.sin() * t.cos())
        })
        .collect();
    let track = Track::parse("eight.csv", &csv(&rows)).unwrap_or_else(|e| panic!("{e}"));
    assert!(track.length() > 1500.0);
    Track::parse("ring.csv", &csv(&ring(100.0, 6.0, 120, 0.0))).unwrap();
}

#[test]
fn extra_csv_column_values_are_named() {
    let mut rows = ring(100.0, 6.0, 60, 0.0);
    rows[4].push_str(",9");
    let err = reject("extra.csv", &csv(&rows));
    assert!(err.to_string().contains("line 6: expected 4 columns, found 5 (extra value `9`)"), "{err}");
}

/// A small closed 3D track in the smoothed format: a circle of 100 m, banked 5°, 2 m steps.
fn smoothed_3d(right_edge: f64) -> String {
    let mut text = String::from(
        "s_m,x_m,y_m,z_m,theta_rad,mu_rad,phi_rad,dtheta_radpm,dmu_radpm,dphi_radpm,w_tr_right_m,w_tr_left_m,omega_x_radpm,omega_y_radpm,omega_z_radpm\n",
    );
    for k in 0..=314 {
        let a = k as f64 * 2.0 / 100.0;
        let bank = -5f64.to_radians();
        text.push_str(&format!(
            "{},{:.4},{:.4},0,{a},0,{bank},0.01,0,0,{right_edge},6,0,0,0.01\n",
            k as f64 * 2.0,
            100.0 * a.sin(),
            100.0 - 100.0 * a.cos()
        ));
    }
    text
}

#[test]
fn the_smoothed_3d_format_loads_and_names_its_errors() {
    let track = Track::parse("ring3d.csv", &smoothed_3d(-6.0)).unwrap_or_else(|e| panic!("{e}"));
    assert!(track.is_3d());
    assert!((track.attitude(100.0).bank.to_degrees() + 5.0).abs() < 1e-6);
    assert!((track.w_right_at(50.0) - 6.0).abs() < 1e-9, "the signed right edge becomes a width");
    // A right edge on the left of the centreline (positive) is refused, with line and column.
    let err = reject("bad3d.csv", &smoothed_3d(1.0));
    assert!(err.to_string().starts_with("bad3d.csv, line 2, column w_tr_right_m: edge at -1 m"), "{err}");
    let header = smoothed_3d(-6.0).replacen("phi_rad", "roll_rad", 1);
    let err = reject("header3d.csv", &header);
    assert!(
        err.to_string()
            .starts_with("header3d.csv, line 1: header is `s_m,x_m,y_m,z_m,theta_rad,mu_rad,roll_rad"),
        "{err}"
    );
}

/// Found by the bad-input tests: a coordinate of 1e300 m made the edge check's spatial hash
/// loop for ever, and a width of 1e300 m its neighbourhood search; both are now refused by
/// value, with the line and column.
#[test]
fn huge_coordinates_or_widths_are_refused_not_hung() {
    let square = |far: &str, width: &str| {
        format!(
            "# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,0,5,5\n{far},0,{width},5\n{far},{far},5,5\n0,{far},5,5\n"
        )
    };
    let err = reject("far.csv", &square("1e300", "5"));
    assert!(err.to_string().contains("line 3, column x_m: coordinate 1e300 m lies beyond"), "{err}");
    let err = reject("wide.csv", &square("100", "1e300"));
    assert!(
        err.to_string().contains("line 3, column w_tr_right_m: width 1e300 m is wider than 100 m"),
        "{err}"
    );
}

/// Found with the fix above: points tens of km apart still filled the spatial hash with
/// millions of 25 m cells per segment (the cells now grow with the longest segment), and a lap of
/// thousands of km took most of a minute to tabulate (laps over 100 km are now refused). The
/// load time of such a track is in the `track_load` bench.
#[test]
fn tracks_of_far_apart_points_are_checked_or_refused() {
    // A diamond with 24 km sides: a 96 km lap, accepted.
    let r = 17_000.0;
    let diamond =
        format!("# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,{},5,5\n{r},0,5,5\n0,{r},5,5\n-{r},0,5,5\n", -r);
    let track = Track::parse("diamond.csv", &diamond).unwrap();
    assert!((track.length() - 96_000.0).abs() < 10_000.0, "{}", track.length());
    let vast = "# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,0,5,5\n900000,0,5,5\n900000,900000,5,5\n0,900000,5,5\n";
    let err = reject("vast.csv", vast);
    assert!(err.to_string().contains("the centreline is 3600 km long; at most 100 km"), "{err}");
}
