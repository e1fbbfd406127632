//! How badly an infeasible candidate violates the hard checks, for choosing the fallback when
//! no candidate passes them all. The fast evaluation stops at a candidate's first failed check;
//! this slow path, run only on such steps, measures every point.
//!
//! The least-violating candidate is the one whose footprint stays inside the track (excess
//! beyond the clearance, m, smallest first), then the one with the smallest worst relative
//! excess over any dynamic limit (curvature, speed, engine, gg), then the cheapest. Ranking by
//! magnitude rather than by how long a candidate stays feasible keeps a car that is a hair over
//! the gg limit on the trajectory it was following, instead of picking one that is feasible for
//! longer and then far over the limit.

use super::evaluate::{TRACK_LIMIT_SLACK_M, point_utilisation, track_excess};
use super::limits::Limits;
use super::{Candidates, Polynomial, ReferenceLine, Station, WeightSet, kinematics, recovery_band};
use crate::vehicle::Vehicle;

/// The worst violations of one candidate over its points (point 0, the fixed start, excluded).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Violation {
    /// Largest distance beyond the track limits with the car's clearance (after any recovery
    /// band), m; 0 when inside everywhere.
    pub track_m: f64,
    /// Largest relative excess over a dynamic limit: |κ|/κ_max − 1, v/v_max − 1,
    /// (ã_x − a_x,eng)/a_x,eng, u − 1; 0 when within all, infinite where the Frenet frame breaks
    /// down (no progress, or past the centre of curvature).
    pub dynamic: f64,
}

/// The violations of candidate `c` of `candidates`, planned on `reference` at `times` (s).
pub fn of_candidate(
    reference: &ReferenceLine,
    vehicle: &Vehicle,
    times: &[f64],
    candidates: &Candidates,
    c: usize,
) -> Violation {
    let stations: Vec<Station> =
        times.iter().map(|&t| Station::new(reference, &candidates.lon[c], t)).collect();
    let worst = along(&stations, vehicle, &Limits::new(vehicle), &candidates.lat[c], None);
    worst.expect("with no bound to beat, every point is measured")
}

impl Violation {
    /// Whether every candidate whose worst violations so far are `self` ranks after one with
    /// `best` whatever its remaining points and its cost: the maxima only grow.
    fn ranks_after(&self, best: &Violation) -> bool {
        self.track_m > best.track_m || (self.track_m == best.track_m && self.dynamic > best.dynamic)
    }
}

/// The violations of the lateral motion `lat` over `stations` (its longitudinal profile's
/// reference data at the plan's times), with `vehicle`'s `limits` prepared; `None` as soon as
/// the points so far show it ranks after `bound`.
fn along(
    stations: &[Station],
    vehicle: &Vehicle,
    limits: &Limits,
    lat: &Polynomial,
    bound: Option<&Violation>,
) -> Option<Violation> {
    let horizon = stations[stations.len() - 1].t;
    let clearance = vehicle.clearance_m() - TRACK_LIMIT_SLACK_M;
    let start_excess = track_excess(lat.eval(0.0)[0], &stations[0].road, clearance);
    let mut worst = Violation::default();
    for st in &stations[1..] {
        let state = lat.eval(st.t);
        let track = track_excess(state[0], &st.road, clearance) - recovery_band(start_excess, st.t, horizon);
        worst.track_m = worst.track_m.max(track);
        let Ok(point) = kinematics(st, state, vehicle) else {
            worst.dynamic = f64::INFINITY;
            continue;
        };
        let engine = vehicle.engine_ax(point.v);
        let relative = [
            point.kappa.abs() / vehicle.kappa_max_per_m - 1.0,
            point.v / vehicle.v_max_mps - 1.0,
            (point.apparent.ax - engine) / engine.max(1e-3),
            point_utilisation(&point, limits) - 1.0,
        ];
        worst.dynamic = relative.iter().fold(worst.dynamic, |w, &r| w.max(r));
        if bound.is_some_and(|best| worst.ranks_after(best)) {
            return None;
        }
    }
    Some(worst)
}

/// The least-violating candidate (lowest index on ties, for determinism).
pub fn least_violating(
    reference: &ReferenceLine,
    vehicle: &Vehicle,
    times: &[f64],
    candidates: &Candidates,
    weights: &WeightSet,
) -> usize {
    let limits = Limits::new(vehicle);
    // Candidates of one longitudinal profile are stored together: its stations serve them all.
    let mut stations: Vec<Station> = Vec::new();
    // Branch and bound: a candidate stops measuring once its violations so far rank it after the
    // best one's, which only ever stops candidates that could not have been picked.
    let mut best: Option<(usize, Violation, f64)> = None;
    for c in 0..candidates.count {
        if c == 0 || candidates.lon[c] != candidates.lon[c - 1] {
            stations = times.iter().map(|&t| Station::new(reference, &candidates.lon[c], t)).collect();
        }
        let Some(v) = along(&stations, vehicle, &limits, &candidates.lat[c], best.as_ref().map(|b| &b.1))
        else {
            continue;
        };
        let cost = candidates.terms[c].weighted(weights);
        let better = best.as_ref().is_none_or(|(_, b, b_cost)| {
            (v.track_m, v.dynamic, cost).partial_cmp(&(b.track_m, b.dynamic, *b_cost))
                == Some(std::cmp::Ordering::Less)
        });
        if better {
            best = Some((c, v, cost));
        }
    }
    best.map_or(0, |(c, ..)| c)
}
