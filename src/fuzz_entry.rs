//! The bodies of the fuzz targets in `fuzz/` (cargo-fuzz), shared with the native test
//! `tests/fuzz_seeds.rs` so the seed corpus and every minimised crash are replayed on each test
//! run through exactly the calls the fuzzer makes.
//!
//! Each function takes raw bytes and returns `Ok` when the input was accepted, or the error
//! message the loader gave; it panics only when a loader panics or a property it checks fails,
//! which is what the fuzzer reports as a crash. Text inputs are converted with
//! [`String::from_utf8_lossy`]: the CLI and the page hand the loaders valid UTF-8 only, and a
//! lossy conversion keeps every mutated byte string useful as text (a broken sequence becomes
//! U+FFFD, a multi-byte character the parsers must slice around) instead of discarding it.

use crate::rl::PolicySelector;
use crate::rl::checkpoint::Checkpoint;
use crate::sim::link;
use crate::track::{Track, json};
use crate::vehicle::Vehicle;

/// The file label the track targets pass; its stem becomes a CSV track's name.
pub const TRACK_CSV_FILE: &str = "fuzz.csv";

/// The file label the JSON targets pass.
pub const JSON_FILE: &str = "fuzz.json";

/// `link_decoder`: [`link::decode`] on the text, and for every link that decodes, the
/// round trip `decode(encode(s))` gives back `s` exactly (compared by its `Debug` text, so
/// `-0.0` and `0.0` differ) and re-encodes to the same link. Errors are formatted, so a
/// `Display` that slices a quoted value badly shows up too.
pub fn link_decoder(data: &[u8]) -> Result<(), String> {
    let text = String::from_utf8_lossy(data);
    let scenario = link::decode(&text).map_err(|e| e.to_string())?;
    let encoded = link::encode(&scenario);
    let again =
        link::decode(&encoded).unwrap_or_else(|e| panic!("`{encoded}` from `{text}` does not decode: {e}"));
    assert_eq!(format!("{again:?}"), format!("{scenario:?}"), "round trip of `{text}` via `{encoded}`");
    assert_eq!(link::encode(&again), encoded, "re-encoding `{encoded}`");
    Ok(())
}

/// `track_csv`: [`Track::parse`] with a `.csv` label (it picks racetrack-database CSV, the
/// smoothed 3D CSV or project JSON by content), then the checks of [`accepted_track`].
pub fn track_csv(data: &[u8]) -> Result<(), String> {
    let text = String::from_utf8_lossy(data);
    let track = Track::parse(TRACK_CSV_FILE, &text).map_err(|e| e.to_string())?;
    accepted_track(&track);
    Ok(())
}

/// `track_json`: [`json::parse`] (the project format), then the checks of [`accepted_track`].
pub fn track_json(data: &[u8]) -> Result<(), String> {
    let text = String::from_utf8_lossy(data);
    let track = json::parse(JSON_FILE, &text).map_err(|e| e.to_string())?;
    accepted_track(&track);
    Ok(())
}

/// What every loaded track must allow without panicking: queries at and between its points
/// (widths, position, attitude) return finite values, and it serialises to project JSON that
/// parses again.
pub fn accepted_track(track: &Track) {
    let length = track.length();
    assert!(length.is_finite() && length > 0.0, "length {length}");
    let line = track.line();
    for k in 0..=16 {
        let s = length * k as f64 / 16.0;
        let p = line.at(s);
        let (w_left, w_right) = (track.w_left_at(s), track.w_right_at(s));
        let z = track.attitude(s).z;
        assert!(
            p.pos.is_finite() && w_left.is_finite() && w_right.is_finite() && z.is_finite(),
            "at s = {s}: pos {:?}, w_left {w_left}, w_right {w_right}, z {z}",
            p.pos
        );
    }
    let saved = json::to_string(track);
    // The file rounds to mm, so points closer than that may merge: only an error, never a panic.
    let _ = json::parse(JSON_FILE, &saved);
}

/// `vehicle_json`: [`Vehicle::from_json`], and for an accepted vehicle, its tyre and engine
/// limits over a range of speeds and loads are finite and non-negative.
pub fn vehicle_json(data: &[u8]) -> Result<(), String> {
    let text = String::from_utf8_lossy(data);
    let vehicle = Vehicle::from_json(JSON_FILE, &text).map_err(|e| e.to_string())?;
    for v in [0.0, 1.0, 10.0, 50.0, vehicle.v_max_mps, 2.0 * vehicle.v_max_mps] {
        let engine = vehicle.engine_ax(v);
        let drag = vehicle.drag_decel(v);
        let tyres = vehicle.tyre_limits(v, 1.0);
        let limits = [engine, drag, tyres.ax_forward, tyres.ax_braking, tyres.ay];
        assert!(limits.iter().all(|x| x.is_finite() && *x >= 0.0), "at {v} m/s: {limits:?}");
        let _ = tyres.ax_available(0.5 * tyres.ay, true);
    }
    assert!(vehicle.clearance_m().is_finite());
    Ok(())
}

/// `checkpoint`: [`Checkpoint::from_bytes_unchecked`] and [`PolicySelector::from_bytes`] (the
/// CLI's and page's path). An accepted checkpoint picks an action within its count on a zero
/// observation, gives probabilities summing to 1 whenever its logits are finite (finite weights
/// may still overflow f32 in a deep enough network), and saves to bytes that load again.
pub fn checkpoint(data: &[u8]) -> Result<(), String> {
    let selector = PolicySelector::from_bytes(data, "fuzz");
    let checkpoint = Checkpoint::from_bytes_unchecked(data).map_err(|e| e.to_string())?;
    let policy = &checkpoint.policy;
    let obs = vec![0.0; policy.spec().len()];
    assert!(policy.greedy(&obs) < policy.actions());
    if policy.logits(&obs).iter().all(|l| l.is_finite()) {
        let probabilities = policy.probabilities(&obs);
        let sum: f32 = probabilities.iter().sum();
        assert_eq!(probabilities.len(), policy.actions());
        assert!(probabilities.iter().all(|p| p.is_finite()) && (sum - 1.0).abs() < 1e-3, "{probabilities:?}");
    }
    let bytes = checkpoint.to_bytes().map_err(|e| format!("saving an accepted checkpoint: {e}"))?;
    let again = Checkpoint::from_bytes_unchecked(&bytes).unwrap_or_else(|e| panic!("saved checkpoint: {e}"));
    assert_eq!(again.policy.actions(), policy.actions());
    selector.map(|_| ()).map_err(|e| e.to_string())
}
