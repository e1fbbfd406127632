//! Loading the inputs several subcommands share (track, vehicle, raceline) with errors that
//! name the flag and the file.

use std::path::Path;

use overtake::geometry::SmoothLoop;
use overtake::track::{Track, reference};
use overtake::vehicle::Vehicle;

use crate::args::Parsed;
use crate::failure::Failure;

/// The track given with `--track FILE` (required).
pub fn track(parsed: &Parsed, command: &str) -> Result<Track, Failure> {
    let path = parsed
        .value("track")
        .ok_or_else(|| Failure::usage(format!("{command}: --track FILE is required")))?;
    Track::load(Path::new(path)).map_err(|e| Failure::usage(format!("{command}: --track: {e}")))
}

/// The vehicle given with `--vehicle FILE`, or the shipped ego preset.
pub fn vehicle(parsed: &Parsed, command: &str) -> Result<Vehicle, Failure> {
    match parsed.value("vehicle") {
        None => Ok(Vehicle::ego_preset()),
        Some(path) => {
            Vehicle::load(Path::new(path)).map_err(|e| Failure::usage(format!("{command}: --vehicle: {e}")))
        }
    }
}

/// Raceline offsets per loaded point (cached or computed now) and whether they were cached.
pub fn raceline_offsets(
    track: &Track,
    vehicle: &Vehicle,
    command: &str,
) -> Result<(Vec<f64>, bool), Failure> {
    reference::raceline_offsets(track, vehicle)
        .map_err(|e| Failure::usage(format!("{command}: raceline of {}: {e}", track.name())))
}

/// The raceline of `track` for `vehicle` as a smooth loop.
pub fn raceline_path(track: &Track, vehicle: &Vehicle, command: &str) -> Result<SmoothLoop, Failure> {
    let (offsets, _) = raceline_offsets(track, vehicle, command)?;
    Ok(reference::raceline_loop(track, &offsets))
}
