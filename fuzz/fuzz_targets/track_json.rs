//! The project's own track format (`tracks/*.json`, also what the page saves and loads), read by
//! `track::json::parse` straight through serde: bad structure, out-of-range values and a cached
//! raceline that does not fit the points must be `TrackError`s naming the field, never panics.
//! Body: `overtake::fuzz_entry::track_json`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = overtake::fuzz_entry::track_json(data);
});
