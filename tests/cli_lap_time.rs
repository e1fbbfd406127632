//! `overtake lap-time` and `overtake raceline`: the JSON contract, caching, and bad input.
#![cfg(not(target_arch = "wasm32"))] // spawns the binary: native only

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_overtake");

fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(BIN).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn lap_json(args: &[&str]) -> serde_json::Value {
    let (code, stdout, stderr) = run(args);
    assert_eq!(code, Some(0), "{args:?}: {stderr}");
    serde_json::from_str(stdout.trim()).unwrap_or_else(|e| panic!("{args:?}: {e}: {stdout}"))
}

#[test]
fn lap_time_json_has_the_contract_fields_and_the_raceline_is_faster() {
    let race = lap_json(&["lap-time", "--track", "tracks/monza.json", "--json"]);
    let centre = lap_json(&["lap-time", "--track", "tracks/monza.json", "--line", "centerline", "--json"]);
    for field in ["lap_time_s", "length_m", "v_min_mps", "v_max_mps", "compute_ms"] {
        assert!(race[field].as_f64().is_some(), "missing {field}: {race}");
    }
    let (t_race, t_centre) = (race["lap_time_s"].as_f64().unwrap(), centre["lap_time_s"].as_f64().unwrap());
    assert!(t_race < t_centre, "raceline {t_race} s vs centreline {t_centre} s");
    // The approximate Monza is 5.79 km; its raceline cuts the corners.
    let length = race["length_m"].as_f64().unwrap();
    assert!((5700.0..5793.0).contains(&length), "{length}");
    assert!(race["v_max_mps"].as_f64().unwrap() <= 90.0);
    assert_eq!(race["vehicle"], "AV-21 ego");
}

#[test]
fn the_opponent_preset_is_slower() {
    let ego = lap_json(&["lap-time", "--track", "tracks/yas_marina.json", "--json"]);
    let opp = lap_json(&[
        "lap-time",
        "--track",
        "tracks/yas_marina.json",
        "--vehicle",
        "vehicles/av21-opponent.json",
        "--json",
    ]);
    let (a, b) = (ego["lap_time_s"].as_f64().unwrap(), opp["lap_time_s"].as_f64().unwrap());
    // 90 % of the acceleration limits: "a marginally slower lap time" in the paper's words.
    assert!(b > a && b < 1.1 * a, "ego {a} s, opponent {b} s");
}

#[test]
fn raceline_writes_a_track_file_that_caches_it() {
    let out = std::env::temp_dir().join(format!("overtake-raceline-{}.json", std::process::id()));
    let out_s = out.to_str().unwrap();
    let (code, stdout, stderr) = run(&["raceline", "--track", "tracks/oval.json", "--out", out_s]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.contains("Oval: raceline"), "{stdout}");
    let track = overtake::track::Track::load(Path::new(&out)).unwrap();
    let cache = track.raceline_cache().expect("the written file caches the raceline");
    assert_eq!(cache.offset_m.len(), track.len());
    // The min-curvature line of an oval swings out on the straights' ends and in at the apexes.
    let spread = cache.offset_m.iter().fold(0.0f64, |m, n| m.max(n.abs()));
    assert!(spread > 4.0 && spread < 7.0 - 1.165 + 1e-3, "largest offset {spread}");
    std::fs::remove_file(out).unwrap();
}

#[test]
fn bad_input_exits_with_code_two_and_one_line() {
    let bad_vehicle = std::env::temp_dir().join(format!("overtake-bad-vehicle-{}.json", std::process::id()));
    std::fs::write(&bad_vehicle, r#"{"name": "x", "wheels": 4}"#).unwrap();
    let bad_vehicle = bad_vehicle.to_str().unwrap().to_owned();
    for (args, needle) in [
        (vec!["lap-time"], "--track FILE is required"),
        (vec!["lap-time", "--track", "nope.csv"], "cannot read the file"),
        (vec!["lap-time", "--track", "tracks/oval.json", "--line", "diagonal"], "--line `diagonal`"),
        (
            vec!["lap-time", "--track", "tracks/oval.json", "--vehicle", &bad_vehicle],
            "unknown field `wheels`",
        ),
        (vec!["lap-time", "--track", "tracks/index.json"], "tracks/index.json"),
        (vec!["raceline", "--track", "tracks/oval.json"], "--out FILE.json is required"),
        (vec!["lap-time", "--track", "tracks/oval.json", "--speed", "3"], "unknown option `--speed`"),
    ] {
        let (code, _, stderr) = run(&args);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    }
}
