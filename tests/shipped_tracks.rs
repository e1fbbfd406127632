//! The shipped tracks are reproducible: each `tracks/<name>.json` is exactly what
//! `overtake author` makes from `tracks/layouts/<name>.json`, and `tracks/index.json` lists them.
#![cfg(not(target_arch = "wasm32"))] // reads files and spawns processes: native only

use std::path::Path;

use overtake::track::raceline::{self, RacelineOptions};
use overtake::track::{Track, builder, json};
use overtake::vehicle::Vehicle;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn every_layout_rebuilds_its_committed_track_byte_for_byte() {
    let layouts = std::fs::read_dir(root().join("tracks/layouts")).unwrap();
    let mut count = 0;
    for entry in layouts {
        let path = entry.unwrap().path();
        let layout: builder::Layout = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let (track, closure) = builder::build(&path.display().to_string(), &layout).unwrap();
        assert!(
            (closure.angle_scale - 1.0).abs() < 0.03,
            "{}: angle scale {}",
            path.display(),
            closure.angle_scale
        );
        let committed = root().join("tracks").join(path.file_name().unwrap());
        let text = std::fs::read_to_string(&committed).unwrap();
        // The committed file may carry a cached raceline after the geometry (`overtake raceline`).
        let geometry = match text.split_once(",\n  \"raceline\": ") {
            Some((head, _)) => format!("{head}\n}}\n"),
            None => text.clone(),
        };
        assert_eq!(
            geometry,
            json::to_string(&track),
            "{} is stale: re-run overtake author",
            committed.display()
        );
        count += 1;
    }
    assert!(count >= 2, "at least the oval and one circuit ship");
}

#[test]
fn index_lists_only_loadable_tracks() {
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root().join("tracks/index.json")).unwrap()).unwrap();
    let entries = index["tracks"].as_array().unwrap();
    assert!(entries.len() >= 2);
    for entry in entries {
        let file = entry["file"].as_str().unwrap();
        let track = Track::load(&root().join("tracks").join(file)).unwrap();
        assert_eq!(track.name(), entry["name"].as_str().unwrap());
    }
}

#[test]
fn the_banked_oval_is_faster_through_its_turns_than_the_same_oval_flat() {
    let path = root().join("tracks/layouts/banked_oval.json");
    let mut layout: builder::Layout = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let (banked, _) = builder::build("banked", &layout).unwrap();
    for segment in &mut layout.segments {
        segment.bank_deg = None;
    }
    let (flat, _) = builder::build("flat", &layout).unwrap();
    assert!(banked.is_3d() && !flat.is_3d());
    let vehicle = overtake::vehicle::Vehicle::ego_preset();
    let profile = |track: &Track| {
        let samples = overtake::track::speed_profile::samples_along(track.line(), track, 2.0);
        overtake::track::speed_profile::compute(&samples, &vehicle)
    };
    let (b, f) = (profile(&banked), profile(&flat));
    // 20° banking on a 200 m turn: gravity carries g·sin 20° of the lateral load and the
    // centripetal part presses the car into the road.
    assert!(b.v_min() > 1.1 * f.v_min(), "banked {} vs flat {} m/s", b.v_min(), f.v_min());
    assert!(b.lap_time_s < f.lap_time_s);
}

#[test]
fn approximate_circuits_are_within_two_percent_of_the_real_lengths() {
    for (file, official_m) in [("yas_marina.json", 5554.0), ("monza.json", 5793.0)] {
        let track = Track::load(&root().join("tracks").join(file)).unwrap();
        let rel = track.length() / official_m - 1.0;
        assert!(rel.abs() < 0.02, "{file}: {:.1} m is {:+.2} % off", track.length(), rel * 100.0);
        assert!(track.source().starts_with("APPROXIMATE"), "{file} must say it is approximate");
    }
}

#[test]
fn every_shipped_track_caches_the_raceline_the_optimiser_gives_for_the_ego() {
    let ego = Vehicle::ego_preset();
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root().join("tracks/index.json")).unwrap()).unwrap();
    for entry in index["tracks"].as_array().unwrap() {
        let file = entry["file"].as_str().unwrap();
        let track = Track::load(&root().join("tracks").join(file)).unwrap();
        let cache = track.raceline_cache().unwrap_or_else(|| panic!("{file} has no cached raceline"));
        assert_eq!(cache.clearance_m, ego.clearance_m(), "{file}: cached for another car");
        let fresh = raceline::min_curvature(&track, ego.clearance_m(), &RacelineOptions::default()).unwrap();
        for (i, &s) in track.line().input_s().iter().enumerate() {
            let drift = (fresh.offset_at(s) - cache.offset_m[i]).abs();
            // Offsets are stored to the millimetre.
            assert!(
                drift < 2e-3,
                "{file}: point {i} cached {} vs fresh {}",
                cache.offset_m[i],
                fresh.offset_at(s)
            );
        }
    }
}
