//! The shipped tracks are reproducible: each `tracks/<name>.json` is exactly what
//! `overtake author` makes from `tracks/layouts/<name>.json`, and `tracks/index.json` lists them.
#![cfg(not(target_arch = "wasm32"))] // reads files and spawns processes: native only

use std::path::Path;

use overtake::track::{Track, builder, json};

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
        assert_eq!(text, json::to_string(&track), "{} is stale: re-run overtake author", committed.display());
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
