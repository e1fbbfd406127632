//! The soak test's short variant (issue 8): the project's own tracks × every mode, alone and with
//! a reactive opponent, half a lap each, with no panic and every state finite; the reference
//! circuits for a few steps each where they exist; and the checks themselves must fire: a NaN in a
//! car's state or plan is found, a panicking run is caught and reported, a broken file is a failed
//! row. Native only (threads, panics caught, the binary spawned).
#![cfg(not(target_arch = "wasm32"))]

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;

use overtake::planner::{PlannerConfig, WeightSet};
use overtake::rl::PolicySelector;
use overtake::sim::soak::{self, Company, RunReport, SoakReport, SoakSpec};
use overtake::sim::{End, Mode, Setup, WeightSelector, World, finite};
use overtake::track::shipped;

const ALL_MODES: [Mode; 4] = [Mode::Nr, Mode::Ag, Mode::Cd, Mode::Rl];

fn shipped_policy() -> Arc<dyn WeightSelector> {
    let bytes = include_bytes!("../www/policies/overtake-rl.safetensors");
    Arc::new(PolicySelector::from_bytes(bytes, "overtake-rl.safetensors").unwrap())
}

fn spec(laps: f64, threads: usize) -> SoakSpec {
    SoakSpec { laps, modes: ALL_MODES.to_vec(), threads }
}

fn oval() -> Arc<Setup> {
    Arc::new(
        Setup::new("oval", shipped::shipped("oval").unwrap().unwrap(), PlannerConfig::default()).unwrap(),
    )
}

/// A fresh folder under the system's temp dir holding `files` (name, contents).
fn folder(name: &str, files: &[(&str, &[u8])]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("overtake-soak-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (file, bytes) in files {
        std::fs::write(dir.join(file), bytes).unwrap();
    }
    dir
}

/// Every count is consistent with the run's steps and end.
fn assert_consistent(r: &RunReport) {
    let what = format!("{} {} {}", r.track, r.mode, r.opponent);
    assert!(r.steps > 0, "{what}: no step");
    assert!(r.fallback_steps <= r.steps && r.off_track_steps <= r.steps, "{what}: {r:?}");
    assert_eq!(r.collision, r.end.as_deref() == Some(End::Collision.name()), "{what}: {r:?}");
    assert!(!(r.collision && r.opponent == Company::Alone.name()), "{what}: a collision alone");
    assert!(r.wall_s.is_finite() && r.wall_s >= 0.0, "{what}");
}

/// No problem at all, and the runs in track × mode × company order.
fn assert_clean(report: &SoakReport, files: &[PathBuf], modes: usize) {
    assert!(report.failed.is_empty(), "{:?}", report.failed);
    assert_eq!(report.runs.len(), files.len() * modes * 2);
    for r in &report.runs {
        assert_eq!((&r.panic, &r.non_finite, &r.error), (&None, &None, &None), "{r:?}");
        assert_consistent(r);
    }
    assert_eq!(report.problems(), 0);
    let names: Vec<String> = files.iter().map(|f| f.file_name().unwrap().to_string_lossy().into()).collect();
    for (i, r) in report.runs.iter().enumerate() {
        assert_eq!(r.track, names[i / (modes * 2)]);
        assert_eq!(r.opponent, Company::ALL[i % 2].name());
    }
}

#[test]
fn the_shipped_tracks_in_every_mode_give_no_panic_and_no_non_finite_state() {
    let files =
        overtake::track::folder::track_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks")).unwrap();
    assert_eq!(files.len(), 6, "tracks/index.json is the page's list, not a track: {files:?}");
    // Half a lap: about 7 s on one thread in the debug profile (a whole lap is 16 s).
    let report = soak::soak(&files, &spec(0.5, 1), Some(&shipped_policy()));
    assert_clean(&report, &files, ALL_MODES.len());
    assert!(report.runs.iter().all(|r| r.end.as_deref() != Some(End::StepLimit.name())));
}

#[test]
fn the_reference_circuits_in_every_mode_give_no_panic_and_no_non_finite_state() {
    let Some(files) = common::reference_circuits() else { return };
    // A twentieth of a lap (115-350 m): every circuit's raceline and first steps, 10 s in debug.
    let report = soak::soak(&files, &spec(0.05, 1), Some(&shipped_policy()));
    assert_clean(&report, &files, ALL_MODES.len());
}

#[test]
fn soak_results_do_not_depend_on_the_thread_count() {
    let files = vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/oval.json")];
    let strip = |mut r: SoakReport| {
        r.runs.iter_mut().for_each(|run| run.wall_s = 0.0);
        r
    };
    let one = strip(soak::soak(&files, &spec(0.2, 1), Some(&shipped_policy())));
    let two = strip(soak::soak(&files, &spec(0.2, 2), Some(&shipped_policy())));
    assert_eq!(one, two);
}

#[test]
fn a_nan_in_a_car_state_or_plan_is_detected() {
    let setup = oval();
    let sc = soak::scenario(&setup, Mode::Nr, Company::Reactive, 1.0);
    let mut world = World::new(Arc::clone(&setup), &sc).unwrap();
    world.step();
    assert_eq!(finite::non_finite(&world), None);
    let mut nan_state = world.clone();
    nan_state.cars[1].state.n = f64::NAN;
    let found = finite::non_finite(&nan_state).expect("a NaN offset must be found");
    assert!(found.contains("car 1 (reactive): state.n is NaN"), "{found}");
    let mut infinite_speed = world.clone();
    infinite_speed.cars[0].state.s_dot = f64::INFINITY;
    let found = finite::car_non_finite(&setup, &infinite_speed.cars[0]).unwrap();
    assert!(found.contains("state.s_dot is inf"), "{found}");
    // A plan whose chosen trajectory has a NaN coefficient: every point is NaN (NaN·0 is NaN).
    let mut nan_plan = world.clone();
    let plan = nan_plan.cars[0].plan.as_mut().unwrap();
    let chosen = plan.chosen;
    plan.candidates.lat[chosen].c[3] = f64::NAN;
    let found = finite::non_finite(&nan_plan).unwrap();
    assert!(found.contains("car 0 (ego): plan point 0.n is NaN"), "{found}");
    let mut bad_point = world.clone();
    let plan = bad_point.cars[0].plan.as_mut().unwrap();
    let k = plan.chosen * plan.candidates.points + 4;
    plan.candidates.y[k] = f64::NEG_INFINITY;
    assert!(finite::non_finite(&bad_point).unwrap().contains("plan point 4 y is -inf"));
}

/// A selector that panics on its third call: mode `rl` then panics mid-run.
struct Exploding(std::sync::atomic::AtomicUsize);

impl WeightSelector for Exploding {
    fn select(&self, _: &World) -> (usize, WeightSet) {
        if self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed) >= 2 {
            panic!("selector exploded");
        }
        (0, WeightSet::NR)
    }

    fn name(&self) -> &str {
        "exploding"
    }
}

#[test]
fn a_panicking_run_is_caught_reported_and_the_soak_goes_on() {
    let setup = oval();
    let exploding: Arc<dyn WeightSelector> = Arc::new(Exploding(0.into()));
    let r = soak::run("oval.json", &setup, Mode::Rl, Company::Alone, 0.2, Some(&exploding));
    assert_eq!(r.panic.as_deref(), Some("selector exploded"));
    assert!(r.is_problem() && r.end.is_none());
    assert!(r.steps >= 1, "the counts up to the panic are kept: {r:?}");
    // On worker threads the other runs still finish.
    let files = vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/oval.json")];
    let exploding: Arc<dyn WeightSelector> = Arc::new(Exploding(0.into()));
    let report = soak::soak(&files, &spec(0.2, 2), Some(&exploding));
    assert_eq!(report.runs.len(), 8);
    let panics = report.runs.iter().filter(|r| r.panic.is_some()).count();
    assert!((1..=2).contains(&panics), "{:?}", report.runs);
    assert!(report.runs.iter().filter(|r| r.mode != "rl").all(|r| !r.is_problem() && r.end.is_some()));
    assert_eq!(report.problems(), panics);
}

#[test]
fn a_broken_file_is_a_failed_row_and_an_rl_run_without_policy_an_error() {
    let oval_json = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/oval.json")).unwrap();
    let dir = folder(
        "broken",
        &[
            ("a_broken.csv", b"# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,0,5,5\n1,nan,5,5\n"),
            ("oval.json", &oval_json),
            ("notes.txt", b"not a track, not listed"),
        ],
    );
    let files = overtake::track::folder::track_files(&dir).unwrap();
    assert_eq!(files.len(), 2, "{files:?}");
    let report =
        soak::soak(&files, &SoakSpec { laps: 0.2, modes: vec![Mode::Nr, Mode::Rl], threads: 1 }, None);
    assert_eq!(report.failed.len(), 1);
    assert_eq!(report.failed[0].track, "a_broken.csv");
    assert!(report.failed[0].error.contains("a_broken.csv"), "{}", report.failed[0].error);
    assert_eq!(report.runs.len(), 4, "the soak went on with oval.json");
    for r in &report.runs {
        assert_eq!(r.error.is_some(), r.mode == "rl", "{r:?}");
    }
    assert_eq!(report.problems(), 3);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_of_several_laps_covers_them_past_one_laps_step_allowance() {
    let setup = oval();
    let mut sc = soak::scenario(&setup, Mode::Nr, Company::Alone, 2.0);
    assert_eq!(sc.distance_m, Some(2.0 * setup.ego_reference.length()));
    // With a limit below two laps' steps the world stops at it and says so ...
    let mut world = World::new(Arc::clone(&setup), &sc).unwrap();
    world.set_step_limit(100);
    world.run();
    assert_eq!((world.end, world.step), (Some(End::StepLimit), 100));
    // ... and the soak's run covers both laps.
    let r = soak::run("oval.json", &setup, Mode::Nr, Company::Alone, 2.0, None);
    assert_eq!(r.end.as_deref(), Some("distance"), "{r:?}");
    assert!(r.steps > 150, "{r:?}");
    // One lap is the default distance, as in `overtake run`.
    sc = soak::scenario(&setup, Mode::Nr, Company::Alone, 1.0);
    assert_eq!(sc.distance_m, None);
}

#[test]
fn the_cli_prints_every_run_and_exits_1_on_a_problem() {
    let oval_json = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/oval.json")).unwrap();
    let dir = folder("cli", &[("oval.json", &oval_json)]);
    let run = |dir: &Path| {
        Command::new(env!("CARGO_BIN_EXE_overtake"))
            .args(["soak", "--tracks", dir.to_str().unwrap(), "--laps", "0.2", "--threads", "2", "--json"])
            .output()
            .unwrap()
    };
    let out = run(&dir);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["problems"], 0);
    let runs = json["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 8);
    for r in runs {
        for field in ["steps", "fallback_steps", "off_track_steps", "laps", "wall_s"] {
            assert!(r[field].is_number(), "{field}: {r}");
        }
        for field in ["track", "mode", "opponent"] {
            assert!(r[field].is_string(), "{field}: {r}");
        }
        assert!(r["collision"].is_boolean() && r["non_finite"].is_null() && r["panic"].is_null(), "{r}");
    }
    std::fs::write(dir.join("broken.json"), b"{\"format\": \"overtake-track\"").unwrap();
    let out = run(&dir);
    assert_eq!(out.status.code(), Some(1));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["problems"], 1);
    assert_eq!(json["failed"][0]["track"], "broken.json");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.lines().count() == 1 && err.contains("1 problems"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
