//! Braking zones of a reference line: where the raceline speed starts to fall a long way. The
//! RL policy's contacts on unseen circuits sit where a car ahead brakes for a corner (README,
//! RL evaluation); training episodes can start just before such places
//! ([`super::race_env::RaceEnvConfig::braking_starts`]) so the policy meets them more often
//! than once a lap.

use crate::planner::ReferenceLine;

/// Spacing of the samples of the speed profile, m.
const SAMPLE_M: f64 = 2.0;
/// How far past a speed peak the drop is measured, m.
const LOOK_AHEAD_M: f64 = 300.0;
/// Peaks closer than this to the last zone found belong to it, m.
const MIN_SPACING_M: f64 = 50.0;

/// Arc lengths (m, in [0, lap length), increasing) of the peaks of the raceline speed v_ref(s)
/// from which it falls by at least `min_drop` m/s within the next 300 m: the points where the
/// raceline starts braking for a corner.
pub fn braking_zones(reference: &ReferenceLine, min_drop: f64) -> Vec<f64> {
    let length = reference.length();
    let count = (length / SAMPLE_M).ceil().max(3.0) as usize;
    let step = length / count as f64;
    let v: Vec<f64> = (0..count).map(|i| reference.road(i as f64 * step).v_ref).collect();
    let at = |i: usize| v[i % count];
    let ahead = (LOOK_AHEAD_M / step).round() as usize;
    let mut zones: Vec<f64> = Vec::new();
    for i in 0..count {
        // A peak: not below the sample before, above the one after (a plateau counts once, at its end).
        let peak = at(i + count - 1) <= at(i) && at(i) > at(i + 1);
        if !peak {
            continue;
        }
        let lowest = (1..=ahead).map(|k| at(i + k)).fold(f64::INFINITY, f64::min);
        let s = i as f64 * step;
        if at(i) - lowest >= min_drop && zones.last().is_none_or(|&last| s - last >= MIN_SPACING_M) {
            zones.push(s);
        }
    }
    // The lap closes: a zone just before the line and one just after it are the same.
    if zones.len() > 1 && zones[0] + length - zones[zones.len() - 1] < MIN_SPACING_M {
        zones.remove(0);
    }
    zones
}
