//! End-state sampling: end speeds × lateral end offsets, each set including the raceline's own
//! value, and the polynomials that reach them; plus the pace groups that follow the raceline's
//! speed profile through the horizon.

use super::{Continuation, FrenetState, PlannerConfig, Polynomial, ReferenceLine};
use crate::vehicle::Vehicle;

/// The relative set's end speeds run from this much below the raceline's speed at T, m/s…
const RELATIVE_BELOW_MPS: f64 = 12.0;
/// …to this much above it, m/s.
const RELATIVE_ABOVE_MPS: f64 = 6.0;

/// Shares of the raceline's speed profile the pace groups follow (see [`PlannerConfig::pace`]).
pub const PACE_FACTORS: &[f64] = &[1.0, 0.97, 0.94];

/// Speed and acceleration at `t_end / 2` and `t_end` (s) of a car that starts at `s0` (m) and
/// drives `factor` times the raceline's speed profile (its acceleration then scales with
/// factor², as a = v·dv/ds).
fn profile_pace(reference: &ReferenceLine, s0: f64, factor: f64, t_end: f64) -> [(f64, f64); 2] {
    const STEPS: usize = 12;
    let h = t_end / STEPS as f64;
    let speed = |s: f64| factor * reference.road(s).v_ref;
    let mut s = s0;
    let mut out = [(0.0, 0.0); 2];
    for k in 1..=STEPS {
        // Midpoint (RK2) step of ds/dt = factor·v_ref(s).
        let mid = s + 0.5 * h * speed(s);
        s += h * speed(mid);
        if k == STEPS / 2 || k == STEPS {
            let road = reference.road(s);
            out[usize::from(k == STEPS)] = (factor * road.v_ref, factor * factor * road.a_ref);
        }
    }
    out
}

/// Candidates sharing one longitudinal profile (so the reference line is queried once per
/// time point for all of them).
#[derive(Clone, Debug)]
pub struct Group {
    /// s(t).
    pub lon: Polynomial,
    /// n(t) of each candidate of the group.
    pub lat: Vec<Polynomial>,
}

/// `count` evenly spaced values from `lo` to `hi` (both included); `lo` alone for count 1.
fn linspace(lo: f64, hi: f64, count: usize) -> impl Iterator<Item = f64> {
    let last = count.saturating_sub(1).max(1) as f64;
    (0..count).map(move |k| lo + (hi - lo) * k as f64 / last)
}

/// The sampled end states from `start`, grouped by longitudinal profile; with a `continuation`
/// of the previous plan, one more group follows its speed profile.
pub fn end_states(
    reference: &ReferenceLine,
    vehicle: &Vehicle,
    config: &PlannerConfig,
    start: &FrenetState,
    continuation: Option<&Continuation>,
) -> Vec<Group> {
    let t = config.horizon_s;
    let v0 = start.s_dot.max(config.v_end_min_mps);
    // The raceline's speed where a car at the raceline's pace would be at T.
    let v_ref_end = reference.road(start.s + 0.5 * (v0 + reference.road(start.s).v_ref) * t).v_ref;
    let v_hi = (1.2 * v0.max(v_ref_end)).min(vehicle.v_max_mps);
    let mut speeds: Vec<f64> = linspace(config.v_end_min_mps, v_hi, config.speed_samples - 1).collect();
    speeds.push(v_ref_end.min(vehicle.v_max_mps));
    if config.relative {
        let clamp = |v: f64| v.clamp(config.v_end_min_mps, vehicle.v_max_mps);
        speeds.extend(
            linspace(v_ref_end - RELATIVE_BELOW_MPS, v_ref_end + RELATIVE_ABOVE_MPS, config.speed_samples)
                .map(clamp),
        );
    }
    let mut groups: Vec<Group> = speeds
        .iter()
        .map(|&v_end| {
            // End acceleration: the raceline's where the candidate ends, scaled down for end speeds
            // below the raceline's there, so a profile can hold its speed and brake late (or keep
            // accelerating) the way the raceline does, instead of settling early.
            let settle = Polynomial::quartic(start.s, start.s_dot, start.s_ddot, v_end, 0.0, t);
            let ref_end = reference.road(settle.eval(t)[0]);
            let a_end = ref_end.a_ref * (v_end / ref_end.v_ref.max(1.0)).clamp(0.0, 1.0);
            let lon = Polynomial::quartic(start.s, start.s_dot, start.s_ddot, v_end, a_end, t);
            let lat = lateral_set(reference, vehicle, config, start, &lon, v_end);
            Group { lon, lat }
        })
        .collect();
    if config.pace {
        for &factor in PACE_FACTORS {
            let [(v_mid, _), (v_end, a_end)] = profile_pace(reference, start.s, factor, t);
            let lon = Polynomial::via_speed(start.s, start.s_dot, start.s_ddot, v_mid, v_end, a_end, t);
            let lat = lateral_set(reference, vehicle, config, start, &lon, v_end);
            groups.push(Group { lon, lat });
        }
    }
    if let Some(previous) = continuation {
        // The previous plan's own speed profile, with the same lateral ends plus its own lateral
        // motion: without it, a car braking at the limit into a corner can find that no sampled
        // quartic (different end speed and acceleration, hence a different jerk) stays inside the
        // gg limit, although the profile it is following still does.
        let v_end = previous.lon.eval(t)[1].max(config.v_end_min_mps);
        let mut lat = lateral_set(reference, vehicle, config, start, &previous.lon, v_end);
        lat.push(previous.lat);
        groups.push(Group { lon: previous.lon, lat });
    }
    groups
}

/// The lateral candidates of the longitudinal profile `lon` (end speed `v_end`, m/s): end
/// offsets spread across the clearance where `lon` ends, plus the raceline's own (n = 0).
fn lateral_set(
    reference: &ReferenceLine,
    vehicle: &Vehicle,
    config: &PlannerConfig,
    start: &FrenetState,
    lon: &Polynomial,
    v_end: f64,
) -> Vec<Polynomial> {
    let t = config.horizon_s;
    let clearance = vehicle.clearance_m();
    let s_end = lon.eval(t)[0];
    let road = reference.road(s_end);
    let (n_min, n_max) = (clearance - road.w_right, road.w_left - clearance);
    let (slope_left, slope_right) = reference.room_slopes(s_end);
    let kappa = reference.line().at(s_end).kappa;
    let mut offsets: Vec<f64> = if n_min < n_max {
        linspace(n_min, n_max, config.lateral_samples - 1).collect()
    } else {
        vec![0.0; config.lateral_samples - 1]
    };
    offsets.push(0.0);
    offsets
        .iter()
        .map(|&n_end| {
            // End heading: the raceline's (dn/ds = 0) at n = 0, blending linearly into the edge's
            // own direction (from the smoothed room tables) at the edges.
            let edge_slope = if n_end >= 0.0 {
                if n_max > 0.0 { slope_left * n_end / n_max } else { 0.0 }
            } else if n_min < 0.0 {
                -slope_right * n_end / n_min
            } else {
                0.0
            };
            let n_dot_end = v_end * edge_slope * (1.0 - kappa * n_end);
            Polynomial::quintic(start.n, start.n_dot, start.n_ddot, n_end, n_dot_end, 0.0, t)
        })
        .collect()
}
