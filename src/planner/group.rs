//! The hot loop of a plan: every lateral candidate of one group (one longitudinal profile),
//! evaluated point-major with the formulas of [`super::evaluate`].
//!
//! Point-major (all candidates at point k, then k + 1) lets everything that depends only on the
//! longitudinal profile be computed once per point for the whole group, and keeps each
//! candidate's work independent of its neighbours' so the processor overlaps them. Scratch
//! buffers live in a [`Workspace`] made once per plan, so no group allocates.

use super::evaluate::{self, CostScales, Station, TRACK_LIMIT_SLACK_M, TermCosts};
use super::limits::Limits;
use super::sampling::Group;
use super::{Candidates, Check, Failure, Prediction, ReferenceLine};
use crate::vehicle::Vehicle;

/// A proximity factor below this adds nothing measurable to any cost.
const NEGLIGIBLE: f64 = 1e-12;

/// An opponent's relation to one station that does not depend on the lateral candidate.
#[derive(Clone, Copy, Debug, Default)]
struct Opponent {
    /// exp(−k_s·Δs²)·exp(−4(t/T)²).
    gaussian: f64,
    /// Whether the footprints overlap longitudinally (|Δs| below the summed half lengths plus
    /// the margin), so only the lateral overlap remains to test per candidate.
    overlaps_s: bool,
    /// The opponent's lateral offset, m.
    n: f64,
    /// The opponent's speed, m/s.
    v: f64,
    /// Centre distance across below which the footprints (plus the margin) overlap, m.
    reach_n: f64,
}

/// Per-station values shared by every candidate of a group.
struct Shared {
    /// How far beyond the clearance a candidate may be here, m (see [`evaluate::recovery_band`]).
    recovery: f64,
    /// Largest n inside the clearance, m (the pre-rejection's left bound).
    left: f64,
    /// Smallest n inside the clearance, m.
    right: f64,
    /// The track-limits check's bounds with the recovery band, m: n must lie in [lo, hi].
    hi: f64,
    /// See `hi`.
    lo: f64,
    /// Trapezoid weight of the point, s.
    weight: f64,
    /// max(t, 0.1 s)², s².
    soon2: f64,
}

/// Scratch buffers for evaluating groups, allocated once per plan and reused by every group.
pub struct Workspace {
    stations: Vec<Station>,
    shared: Vec<Shared>,
    /// `opponents[k * count + o]`: opponent o at station k.
    opponents: Vec<Opponent>,
    /// Per candidate of the current group: the first failed check so far.
    failure: Vec<Option<Failure>>,
    /// Per candidate of the current group: the cost integrals so far.
    terms: Vec<TermCosts>,
    /// The vehicle's limits, prepared.
    limits: Limits,
}

impl Workspace {
    /// Empty buffers for `vehicle`.
    pub fn new(vehicle: &Vehicle) -> Workspace {
        Workspace {
            stations: Vec::new(),
            shared: Vec::new(),
            opponents: Vec::new(),
            failure: Vec::new(),
            terms: Vec::new(),
            limits: Limits::new(vehicle),
        }
    }
}

/// `ds` (m) wrapped into [−lap/2, lap/2].
fn wrapped_gap(ds: f64, lap: f64) -> f64 {
    let d = ds % lap;
    if d > 0.5 * lap {
        d - lap
    } else if d < -0.5 * lap {
        d + lap
    } else {
        d
    }
}

/// Everything about the group that does not depend on the lateral candidate, into `ws`.
fn prepare(
    ws: &mut Workspace,
    reference: &ReferenceLine,
    vehicle: &Vehicle,
    times: &[f64],
    group: &Group,
    opponents: &[Prediction],
    scales: &CostScales,
) {
    let horizon = times[times.len() - 1];
    let dt = horizon / (times.len() - 1) as f64;
    let lap = reference.length();
    ws.stations.clear();
    ws.stations.extend(times.iter().map(|&t| Station::new(reference, &group.lon, t)));
    let clearance = vehicle.clearance_m() - TRACK_LIMIT_SLACK_M;
    let start_excess = group.lat.first().map_or(0.0, |lat| {
        let st = &ws.stations[0];
        let n = lat.eval(0.0)[0];
        (n - (st.road.w_left - clearance)).max(clearance - st.road.w_right - n).max(0.0)
    });
    ws.shared.clear();
    ws.opponents.clear();
    let last = times.len() - 1;
    for (k, st) in ws.stations.iter().enumerate() {
        let recovery = evaluate::recovery_band(start_excess, st.t, horizon);
        let band = vehicle.clearance_m() - TRACK_LIMIT_SLACK_M - recovery;
        let soon = st.t.max(0.1);
        ws.shared.push(Shared {
            recovery,
            left: st.road.w_left - clearance,
            right: clearance - st.road.w_right,
            hi: st.road.w_left - band,
            lo: band - st.road.w_right,
            weight: if k == 0 || k == last { 0.5 * dt } else { dt },
            soon2: soon * soon,
        });
        let fade = libm::exp(-scales.proximity_fade * (st.t / horizon) * (st.t / horizon));
        ws.opponents.extend(opponents.iter().map(|opp| {
            let ds = wrapped_gap(opp.s[k] - st.lon[0], lap);
            let reach_s = 0.5 * (vehicle.length_m + opp.length_m) + scales.collision_margin_m;
            Opponent {
                gaussian: libm::exp(-scales.proximity_ks * ds * ds) * fade,
                overlaps_s: ds.abs() < reach_s,
                n: opp.n[k],
                v: opp.v[k],
                reach_n: 0.5 * (vehicle.width_m + opp.width_m) + scales.collision_margin_m,
            }
        }));
    }
}

/// Evaluates every candidate of `group` and appends it to `out`, using `ws` for scratch.
#[allow(clippy::too_many_arguments)] // the plan's inputs, passed through unchanged
pub fn evaluate(
    ws: &mut Workspace,
    reference: &ReferenceLine,
    vehicle: &Vehicle,
    times: &[f64],
    group: &Group,
    opponents: &[Prediction],
    scales: &CostScales,
    out: &mut Candidates,
) {
    prepare(ws, reference, vehicle, times, group, opponents, scales);
    let horizon = times[times.len() - 1];
    let points = times.len();
    let lanes = group.lat.len();
    let first = out.x.len();
    out.x.resize(first + lanes * points, 0.0);
    out.y.resize(first + lanes * points, 0.0);
    ws.failure.clear();
    ws.failure.resize(lanes, None);
    ws.terms.clear();
    ws.terms.resize(lanes, TermCosts::default());
    let count = opponents.len();
    for (k, (st, sh)) in ws.stations.iter().zip(&ws.shared).enumerate() {
        let near = &ws.opponents[k * count..(k + 1) * count];
        for (j, lat) in group.lat.iter().enumerate() {
            let state = lat.eval(st.t);
            let n = state[0];
            out.x[first + j * points + k] = st.pos.x + st.normal.x * n;
            out.y[first + j * points + k] = st.pos.y + st.normal.y * n;
            if ws.failure[j].is_some() {
                continue;
            }
            match point(st, sh, k, state, vehicle, &ws.limits, near, scales, horizon) {
                Ok(costs) => {
                    let terms = &mut ws.terms[j];
                    terms.raceline += costs[0];
                    terms.velocity += costs[1];
                    terms.acceleration += costs[2];
                    terms.proximity += costs[3];
                    terms.collision += costs[4];
                }
                Err(check) => ws.failure[j] = Some(Failure { check, point: k }),
            }
        }
    }
    out.failure.extend_from_slice(&ws.failure);
    out.terms.extend_from_slice(&ws.terms);
    out.total.resize(out.total.len() + lanes, 0.0);
    out.lon.resize(out.lon.len() + lanes, group.lon);
    out.lat.extend_from_slice(&group.lat);
}

/// One point of one candidate: the five checks and, when they pass, the weighted cost
/// increments in [`TermCosts`] order. Point 0 is the start state, fixed by the previous plan:
/// no candidate can change it, so its checks are not held against any of them.
#[allow(clippy::too_many_arguments)] // inlined into the loop; a struct would only rename them
#[inline(always)]
fn point(
    st: &Station,
    sh: &Shared,
    k: usize,
    state: [f64; 3],
    vehicle: &Vehicle,
    limits: &Limits,
    near: &[Opponent],
    scales: &CostScales,
    horizon: f64,
) -> Result<[f64; 5], Check> {
    let n = state[0];
    // The track-limits test needs only n, so it runs before the (costlier) kinematics and
    // rejects off-track candidates cheaply.
    if k > 0 && (n - sh.left).max(sh.right - n).max(0.0) > sh.recovery {
        return Err(Check::TrackLimits);
    }
    let p = evaluate::kinematics(st, state, vehicle)?;
    let corner = evaluate::heading_reach(&p, vehicle);
    let checked = if p.kappa.abs() > limits.kappa_max {
        Err(Check::Curvature)
    } else if p.v > limits.v_max {
        Err(Check::Speed)
    } else if n + corner > sh.hi || n - corner < sh.lo {
        Err(Check::TrackLimits)
    } else if limits.exceeds_engine(p.v, p.apparent.ax) {
        Err(Check::Engine)
    } else {
        Ok(())
    };
    let u = evaluate::point_utilisation(&p, limits);
    match checked {
        Err(check) if k > 0 => return Err(check),
        _ if k > 0 && u > 1.0 => return Err(Check::Acceleration),
        _ => {}
    }
    let w = sh.weight;
    let dv = p.v - st.road.v_ref;
    let c_v = if dv > 0.0 { scales.overspeed_factor * dv * dv } else { dv * dv };
    let u2 = u * u;
    let u8 = u2 * u2 * u2 * u2;
    let (mut c_pr, mut c_c) = (0.0, 0.0);
    for opp in near {
        let dn = opp.n - n;
        if opp.gaussian > NEGLIGIBLE {
            c_pr += opp.gaussian * libm::exp(-scales.proximity_kn * dn * dn);
        }
        if opp.overlaps_s && dn.abs() < opp.reach_n {
            c_c += scales.collision_scale * ((p.v - opp.v).abs() + 1.0) / sh.soon2;
        }
    }
    Ok([w * n * n * st.t / horizon, w * c_v, w * u8, w * c_pr, w * c_c])
}
