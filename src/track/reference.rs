//! The planner's reference line: the raceline of a track for a vehicle, as a smooth loop, taken
//! from the track file's cache when it was made for the same clearance, else optimised now.

use glam::DVec2;

use super::Track;
use super::json::RacelineCache;
use super::raceline::{self, Raceline, RacelineError, RacelineOptions};
use crate::geometry::SmoothLoop;
use crate::vehicle::Vehicle;

/// Cached offsets are used when their clearance differs from the vehicle's by less than this, m.
const CLEARANCE_MATCH_M: f64 = 1e-6;

/// Lateral raceline offsets at every loaded point of `track` for `vehicle`, m, and whether they
/// came from the track file's cache.
pub fn raceline_offsets(track: &Track, vehicle: &Vehicle) -> Result<(Vec<f64>, bool), RacelineError> {
    if let Some(cache) = track.raceline_cache()
        && (cache.clearance_m - vehicle.clearance_m()).abs() < CLEARANCE_MATCH_M
    {
        return Ok((cache.offset_m.clone(), true));
    }
    let (offsets, _) = optimised_offsets(track, vehicle)?;
    Ok((offsets, false))
}

/// The raceline optimised now (ignoring any cache) for `vehicle`, as offsets at every loaded
/// point of `track` (m), with the optimiser's result for reporting.
pub fn optimised_offsets(track: &Track, vehicle: &Vehicle) -> Result<(Vec<f64>, Raceline), RacelineError> {
    let line = raceline::min_curvature(track, vehicle.clearance_m(), &RacelineOptions::default())?;
    Ok((track.line().input_s().iter().map(|&s| line.offset_at(s)).collect(), line))
}

/// The cache entry that stores `offsets` (one per loaded point) for `vehicle`.
pub fn cache_for(vehicle: &Vehicle, offsets: Vec<f64>) -> RacelineCache {
    RacelineCache { vehicle: vehicle.name.clone(), clearance_m: vehicle.clearance_m(), offset_m: offsets }
}

/// The raceline through the loaded points shifted by `offsets` along the smooth centreline's
/// normals, as a smooth arc-length loop.
pub fn raceline_loop(track: &Track, offsets: &[f64]) -> SmoothLoop {
    let line = track.line();
    let points: Vec<DVec2> = line
        .input_s()
        .iter()
        .zip(offsets)
        .map(|(&s, &n)| {
            let p = line.at(s);
            p.pos + p.normal() * n
        })
        .collect();
    SmoothLoop::through(&points)
}
