//! The project's own tracks, built into the library so a scenario link naming one replays
//! anywhere (command line, Node, browser) from the same bytes.

use super::{Track, TrackError};

/// Id and JSON text of every shipped track (the files in `tracks/`).
pub const SHIPPED: [(&str, &str); 6] = [
    ("yas_marina", include_str!("../../tracks/yas_marina.json")),
    ("monza", include_str!("../../tracks/monza.json")),
    ("training_park", include_str!("../../tracks/training_park.json")),
    ("braking_park", include_str!("../../tracks/braking_park.json")),
    ("banked_oval", include_str!("../../tracks/banked_oval.json")),
    ("oval", include_str!("../../tracks/oval.json")),
];

/// The shipped track `id` (`None` if there is no such track).
pub fn shipped(id: &str) -> Option<Result<Track, TrackError>> {
    SHIPPED
        .iter()
        .find(|(name, _)| *name == id)
        .map(|(name, text)| Track::parse(&format!("tracks/{name}.json"), text))
}

/// The ids of the shipped tracks, comma-separated (for error messages).
pub fn shipped_ids() -> String {
    SHIPPED.iter().map(|(id, _)| *id).collect::<Vec<_>>().join(", ")
}

/// A track id for a file: its stem with anything but ASCII letters, digits, `_` and `-`
/// replaced by `_` (e.g. `../tracks/YasMarina.csv` → `YasMarina`).
pub fn id_from_path(path: &str) -> String {
    let file = path.rsplit(['/', '\\']).next().unwrap_or(path);
    let stem = file.rsplit_once('.').map_or(file, |(stem, _)| stem);
    let id: String =
        stem.chars().take(64).map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' }).collect();
    if id.is_empty() { "track".to_owned() } else { id }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn every_shipped_track_loads_and_ids_come_from_file_stems() {
        for (id, _) in SHIPPED {
            let track = shipped(id).unwrap().unwrap();
            assert!(track.length() > 1000.0, "{id}: {} m", track.length());
        }
        assert!(shipped("nowhere").is_none());
        assert_eq!(id_from_path("../shared/tracks-reference/tracks/YasMarina.csv"), "YasMarina");
        assert_eq!(id_from_path("tracks/yas_marina.json"), "yas_marina");
        assert_eq!(id_from_path("C:\\t\\my track.v2.csv"), "my_track_v2");
        assert_eq!(id_from_path(".csv"), "track");
    }
}
