//! Track files are user input (the CLI's `--track`, the page's file picker). `Track::parse`
//! picks racetrack-database CSV, the smoothed 3D CSV or project JSON by content; whatever the
//! bytes, it must return a `TrackError` or a track whose widths, positions and relief are
//! finite everywhere and which saves to project JSON without panicking.
//! Body: `overtake::fuzz_entry::track_csv`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = overtake::fuzz_entry::track_csv(data);
});
