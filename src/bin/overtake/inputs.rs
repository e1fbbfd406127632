//! Loading the inputs several subcommands share (track, vehicle, raceline) with errors that
//! name the flag and the file.

use std::path::Path;

use overtake::geometry::SmoothLoop;
use overtake::planner::WeightSet;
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

/// Five comma-separated weights `w_rl,w_v,w_a,w_pr,w_c` (`--weights`).
pub fn weights(list: &str, command: &str) -> Result<WeightSet, Failure> {
    let values: Vec<&str> = list.split(',').map(str::trim).collect();
    if values.len() != 5 {
        return Err(Failure::usage(format!(
            "{command}: --weights `{list}` needs 5 comma-separated numbers (w_rl,w_v,w_a,w_pr,w_c)"
        )));
    }
    let mut w = [0.0; 5];
    for (slot, text) in w.iter_mut().zip(&values) {
        *slot = text
            .parse()
            .map_err(|_| Failure::usage(format!("{command}: --weights value `{text}` is not a number")))?;
    }
    WeightSet::from_array(w).map_err(|e| Failure::usage(format!("{command}: --weights: {e}")))
}
