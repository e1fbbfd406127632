//! Nominal Racing drives a whole lap of every reference circuit without leaving the track
//! (reads ../shared/tracks-reference: skipped where absent), and `overtake lap` keeps its contract.
#![cfg(not(target_arch = "wasm32"))] // reads files and spawns the binary: native only

use std::process::Command;

use std::sync::Arc;

use overtake::planner::{PlannerConfig, WeightSet};
use overtake::sim;
use overtake::track::Track;

mod common;

#[test]
fn nominal_racing_laps_every_reference_circuit_on_track() {
    let Some(paths) = common::reference_circuits() else { return };
    assert_eq!(paths.len(), 25);
    let mut off_track = Vec::new();
    for path in paths {
        let track = Track::load(&path).unwrap();
        let config = PlannerConfig { relative: true, ..PlannerConfig::default() };
        let setup = Arc::new(sim::Setup::new("circuit", track, config).unwrap());
        let (track, reference) = (&setup.track, &setup.ego_reference);
        let lap = sim::drive_lap(&setup, &WeightSet::NR).unwrap();
        println!(
            "{:>14}: lap {:.2} s (raceline profile {:.2} s), {} steps, {} fallback",
            track.name(),
            lap.lap_time_s,
            reference.profile().lap_time_s,
            lap.steps,
            lap.fallback_steps
        );
        assert!(lap.finished, "{}: lap not finished", track.name());
        if lap.off_track_steps > 0 {
            off_track.push(track.name().to_owned());
        }
        // Slower than the target profile (which already keeps 5 % headroom), but not absurdly.
        assert!(
            lap.lap_time_s > reference.profile().lap_time_s
                && lap.lap_time_s < 1.4 * reference.profile().lap_time_s
        );
    }
    assert!(off_track.is_empty(), "circuits with off-track steps: {off_track:?}");
}

#[test]
fn lap_cli_prints_the_contract_fields() {
    let out = Command::new(env!("CARGO_BIN_EXE_overtake"))
        .args(["lap", "--track", "tracks/oval.json", "--mode", "cd", "--json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for field in ["lap_time_s", "steps", "fallback_steps", "off_track_steps"] {
        assert!(json[field].is_number(), "{field} missing: {json}");
    }
    let steps = json["steps"].as_u64().unwrap() as f64;
    let lap = json["lap_time_s"].as_f64().unwrap();
    assert!(lap <= steps * 0.35 && lap > (steps - 1.0) * 0.35, "lap {lap} s in {steps} steps");
    for (args, needle) in [
        (vec!["lap", "--track", "tracks/oval.json"], "--mode nr|ag|cd|custom is required"),
        (vec!["lap", "--track", "tracks/oval.json", "--mode", "fast"], "--mode `fast`"),
        (vec!["lap", "--track", "tracks/oval.json", "--mode", "custom", "--weights", "1,2,3"], "needs 5"),
        (
            vec!["lap", "--track", "tracks/oval.json", "--mode", "custom", "--weights", "1,2,3,4,-5"],
            "w_c is -5",
        ),
        (vec!["bench", "planner", "--grid", "15by40"], "--grid `15by40`"),
        (vec!["bench", "planner", "--grid", "1x40"], "need at least 2x2"),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_overtake"))
            .args(&args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn bench_planner_json_has_the_contract_fields() {
    let out = Command::new(env!("CARGO_BIN_EXE_overtake"))
        .args(["bench", "planner", "--relative", "--runs", "3", "--json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["candidates"], 1200);
    assert_eq!(json["points_per_candidate"], 30);
    assert_eq!(json["runs"], 3);
    assert!(json["cycle_us_median"].as_f64().unwrap() > 0.0);
}
