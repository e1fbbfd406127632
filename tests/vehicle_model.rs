//! The vehicle file format and its limits; runs natively and in Node.

use overtake::vehicle::{OPPONENT_ACCELERATION_SCALE, Vehicle};
use wasm_bindgen_test::wasm_bindgen_test;

/// The example of the vehicle format, exactly as the format's contract gives it.
const EXAMPLE: &str = r#"{"name": "example", "mass_kg": 1200.0, "length_m": 4.7, "width_m": 2.0,
 "safety_margin_m": 0.2, "v_max_mps": 70.0, "drag_coeff_kg_per_m": 0.75,
 "kappa_max_per_m": 0.12,
 "gg": {"p": 1.0, "ax_max_mps2": 12.0, "ax_min_mps2": -12.0, "ay_max_mps2": 12.0},
 "engine_ax_max_mps2": [[0.0, 5.3], [36.0, 5.3], [72.0, 1.5]]}"#;

#[wasm_bindgen_test(unsupported = test)]
fn the_contract_example_is_accepted_and_means_what_it_says() {
    let v = Vehicle::from_json("example.json", EXAMPLE).unwrap();
    assert_eq!(v.clearance_m(), 1.2);
    assert_eq!(v.engine_ax(18.0), 5.3);
    assert!((v.engine_ax(54.0) - 3.4).abs() < 1e-12, "linear between rows");
    assert_eq!(v.engine_ax(100.0), 1.5, "clamped above the table");
    assert!((v.drag_decel(40.0) - 1.0).abs() < 1e-12, "c·v²/m = 0.75 · 40² / 1200");
    let limits = v.tyre_limits(30.0, 1.0);
    // p = 1: a diamond. Half the lateral limit leaves half the longitudinal one.
    assert!((limits.ax_available(6.0, true) - 6.0).abs() < 1e-12);
    assert!((limits.utilisation(-6.0, 6.0) - 1.0).abs() < 1e-12);
}

#[wasm_bindgen_test(unsupported = test)]
fn unknown_fields_are_named() {
    let text = EXAMPLE.replace("\"mass_kg\"", "\"colour\": \"red\", \"mass_kg\"");
    let err = Vehicle::from_json("v.json", &text).unwrap_err().to_string();
    assert!(err.starts_with("v.json: unknown field `colour`"), "{err}");
    let nested = EXAMPLE.replace("\"p\": 1.0", "\"p\": 1.0, \"mu\": 1.6");
    let err = Vehicle::from_json("v.json", &nested).unwrap_err().to_string();
    assert!(err.contains("unknown field `mu`"), "{err}");
}

#[wasm_bindgen_test(unsupported = test)]
fn bad_values_name_the_field_and_value() {
    for (from, to, needle) in [
        ("\"mass_kg\": 1200.0", "\"mass_kg\": -5.0", "field mass_kg is -5"),
        ("\"ax_min_mps2\": -12.0", "\"ax_min_mps2\": 3.0", "field gg.ax_min_mps2 is 3"),
        ("\"p\": 1.0", "\"p\": 9.0", "field gg.p is 9"),
        ("[36.0, 5.3]", "[0.0, 5.3]", "field engine_ax_max_mps2[1] speed 0"),
        ("[72.0, 1.5]", "[72.0, -1.5]", "field engine_ax_max_mps2[2] value -1.5"),
    ] {
        let text = EXAMPLE.replace(from, to);
        assert_ne!(text, EXAMPLE, "{from}");
        let err = Vehicle::from_json("v.json", &text).unwrap_err().to_string();
        assert!(err.contains(needle), "{err}");
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn presets_match_the_paper_set_up() {
    let ego = Vehicle::ego_preset();
    assert_eq!((ego.mass_kg, ego.length_m, ego.width_m, ego.v_max_mps), (750.0, 4.9, 1.93, 90.0));
    // 357 kW at 90 m/s: P/(m v) = 5.29 m/s² of drive.
    assert!((ego.engine_ax(90.0) - 357_000.0 / (750.0 * 90.0)).abs() < 0.01);
    // Downforce: the data's limits at 90 m/s are 2.43 (lateral, 24.5 vs 10.1) and 2.17 (braking,
    // 31.1 vs 14.3) times those at 10 m/s; the preset's one scale table sits between the two.
    let ratio = ego.tyre_limits(90.0, 1.0).ay / ego.tyre_limits(10.0, 1.0).ay;
    assert!((31.1 / 14.3..24.5 / 10.1).contains(&ratio), "{ratio}");
    let opponent = Vehicle::opponent_preset();
    let scaled = ego.with_acceleration_scale(OPPONENT_ACCELERATION_SCALE, &opponent.name);
    assert_eq!(scaled.gg.speed_scale, opponent.gg.speed_scale);
    for (a, b) in [
        (scaled.gg.ax_max_mps2, opponent.gg.ax_max_mps2),
        (scaled.gg.ax_min_mps2, opponent.gg.ax_min_mps2),
        (scaled.gg.ay_max_mps2, opponent.gg.ay_max_mps2),
    ] {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
    for (a, b) in scaled.engine_ax_max_mps2.iter().zip(&opponent.engine_ax_max_mps2) {
        assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-9, "{a:?} vs {b:?}");
    }
    assert_eq!(
        (opponent.mass_kg, opponent.width_m, opponent.v_max_mps),
        (ego.mass_kg, ego.width_m, ego.v_max_mps)
    );
}
