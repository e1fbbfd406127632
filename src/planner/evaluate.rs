//! Stages 3 and 4 at one trajectory point: Cartesian conversion, the five hard checks, and the
//! five cost terms, integrated with the trapezoid rule on the time grid by [`super::group`].
//!
//! Per point, with q = 1 − κ·n, n' = ṅ/ṡ, n'' = (n̈ − n'·s̈)/ṡ² and tan χ = n'/q:
//! v = √(q²ṡ² + ṅ²), path curvature κ_p = ((n'' + (κ'n + κn')·tan χ)·cos²χ/q + κ)·cos χ/q,
//! a_x = dv/dt = (qṡ(q̇ṡ + qs̈) + ṅn̈)/v with q̇ = −(κ'ṡn + κṅ), a_y = κ_p·v².
//!
//! Cost terms (unweighted; the weight set multiplies them):
//! - c_rl = n²·t/T: squared offset from the raceline, ramped in so the start (fixed by the
//!   previous plan) is not charged, times [`CostScales::raceline_scale`] = 0.111 (a pull weak
//!   enough that NR leaves the line to pass; 1 before session 12);
//! - c_v = (v − v_ref)², over-speed counted 4× (2× on the difference);
//! - c_a = (u/u_max)⁸ of tyre utilisation u: negligible at moderate use, steep near the limit
//!   (the hard check still rejects u > 1);
//! - c_pr = Σ_opp exp(−k_s·Δs² − k_n·Δn²)·exp(−k_f(t/T)²), Δs wrapped at the lap, with
//!   k_s = 0.012 1/m², k_n = 0.1 1/m² (σ ≈ 6.5 m along, 2.2 m across) and k_f = 4, with |Δn|
//!   capped by the room the road leaves beside the opponent over its next 2.5 s
//!   ([`CostScales::proximity_pinch_s`]): a car alongside on an open straight hardly counts,
//!   one alongside where the road narrows ahead counts as if in line (session 12's defaults;
//!   before, k_n = 0.05 and no pinch);
//! - c_c = Σ_opp 10·(|Δv| + 1 m/s)/max(t, 0.1 s)² at points where the footprints overlap in the
//!   Frenet frame (|Δs| < (L₁+L₂)/2 + margin, |Δn| < (W₁+W₂)/2 + margin; a car ahead that
//!   carries a braking slack also overlaps up to that slack farther ahead, see
//!   [`CostScales::ego_braking_slack_mps2`]): soon and fast is worst.
//!   The factor 10 makes an overlap 0.1 s ahead cost AG (w_c = 1) about as much as a few m/s
//!   of lost speed over the horizon, so AG dodges only at the last moment while CD (w_c = 100)
//!   avoids predicted overlap seconds ahead (calibration runs in the README).

use super::lanes::F;
use super::limits::Limits;
use super::{Check, ReferenceLine, WeightSet};
use crate::vehicle::Vehicle;

/// The scalings inside the cost terms (the paper gives only the weights).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostScales {
    /// Longitudinal decay of the proximity Gaussian k_s, 1/m².
    pub proximity_ks: f64,
    /// Lateral decay of the proximity Gaussian k_n, 1/m².
    pub proximity_kn: f64,
    /// Extra distance added to the footprints for the collision check, m.
    pub collision_margin_m: f64,
    /// Factor on the squared speed excess above the raceline speed.
    pub overspeed_factor: f64,
    /// Fade of the proximity term over the horizon: exp(−k·(t/T)²) with this k.
    pub proximity_fade: f64,
    /// Scale of the collision term, so its weight meets the others' at comparable size.
    pub collision_scale: f64,
    /// Headway speed v_h of the proximity Gaussian, m/s. For an opponent *ahead*, at a station
    /// where the candidate runs at ṡ > v_h, the gap enters the Gaussian as Δs·v_h/ṡ. The term
    /// then measures time headway at speed: 17 m behind a car at 80 m/s counts as 3.2 m would
    /// at v_h = 15 m/s. Infinite (the default) keeps the plain distance Gaussian that every
    /// table in the README was measured with; see the README's simulator calibration for what
    /// 15 m/s does.
    pub proximity_headway_mps: f64,
    /// Factor on the raceline term c_rl (1: n²·t/T as it is; the default is 0.111).
    pub raceline_scale: f64,
    /// Look-ahead τ_p of the proximity term's pinch, s. When positive, the lateral distance the
    /// proximity Gaussian sees beside an opponent is capped by the room the road leaves beside
    /// it on that side anywhere over its next τ_p seconds of travel (its offset held): a car
    /// beside another where the road narrows ahead counts as if in line with it. The default
    /// is 2.5 s; 0 turns the cap off. See [`pinch_room`] and the README's simulator calibration.
    pub proximity_pinch_s: f64,
    /// Factor r on the gap to an opponent *behind*: its Δs enters the proximity Gaussian as
    /// r·Δs. Above 1 a follower weighs less than a car as far ahead, so a planner does not brake
    /// to let a car behind go by (which invites it into the planner's rear). 1 (the default)
    /// keeps the symmetric Gaussian; +∞ ignores followers in this term (the collision term
    /// still sees them). See the README's simulator calibration.
    pub proximity_rear_factor: f64,
    /// Deceleration beyond its prediction that the ego allows every car ahead of it, m/s²: the
    /// ego's collision check sees each opponent as long as the gap such braking would close
    /// (see [`super::Prediction::with_braking_slack`]). Only the ego's predictions carry it, so
    /// opponents drive as before. 0 turns it off.
    pub ego_braking_slack_mps2: f64,
}

impl CostScales {
    /// The longitudinal gap `ds` (m, positive: the opponent is ahead) as the proximity Gaussian
    /// weighs it at a station where the candidate runs at `s_dot` (m/s).
    #[inline]
    pub fn proximity_gap(&self, ds: f64, s_dot: f64) -> f64 {
        if ds > 0.0 && s_dot > self.proximity_headway_mps {
            ds * self.proximity_headway_mps / s_dot
        } else if ds < 0.0 {
            // A factor of 1 leaves ds's bits as they are.
            ds * self.proximity_rear_factor
        } else {
            ds
        }
    }
}

impl Default for CostScales {
    fn default() -> CostScales {
        CostScales {
            proximity_ks: 0.012,
            proximity_kn: 0.1,
            collision_margin_m: 0.5,
            overspeed_factor: 4.0,
            proximity_fade: 4.0,
            collision_scale: 10.0,
            proximity_headway_mps: f64::INFINITY,
            raceline_scale: 0.111,
            proximity_pinch_s: 2.5,
            proximity_rear_factor: 1.0,
            ego_braking_slack_mps2: 0.0,
        }
    }
}

/// Road samples of [`pinch_room`] over its look-ahead (both ends included).
const PINCH_SAMPLES: usize = 5;

/// The room for a car centre left and right of an opponent at arc length `s` (m), offset `n`
/// (m) and speed `v` (m/s): the smallest, over the opponent's next `look_s` seconds at that
/// speed and offset, of the distance from its offset to the left and the right limit of the
/// centre (the edge less `clearance`, m), each at least 0. Both are infinite when `look_s` is
/// not positive, so a cap by them changes nothing.
pub fn pinch_room(
    reference: &ReferenceLine,
    s: f64,
    n: f64,
    v: f64,
    look_s: f64,
    clearance: f64,
) -> (f64, f64) {
    if look_s <= 0.0 {
        return (f64::INFINITY, f64::INFINITY);
    }
    let mut room = (f64::INFINITY, f64::INFINITY);
    for q in 0..PINCH_SAMPLES {
        let road = reference.road(s + v * look_s * q as f64 / (PINCH_SAMPLES - 1) as f64);
        room.0 = room.0.min((road.w_left - clearance - n).max(0.0));
        room.1 = room.1.min((n - (clearance - road.w_right)).max(0.0));
    }
    room
}

/// The five integrated, unweighted cost terms of one candidate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TermCosts {
    /// ∫ c_rl dt, m²·s.
    pub raceline: f64,
    /// ∫ c_v dt, m²/s.
    pub velocity: f64,
    /// ∫ c_a dt, s.
    pub acceleration: f64,
    /// ∫ c_pr dt, s.
    pub proximity: f64,
    /// ∫ c_c dt, m/s².
    pub collision: f64,
}

impl TermCosts {
    /// The terms in the paper's order.
    pub fn as_array(&self) -> [f64; 5] {
        [self.raceline, self.velocity, self.acceleration, self.proximity, self.collision]
    }

    /// Σ wᵢ·Cᵢ.
    pub fn weighted(&self, w: &WeightSet) -> f64 {
        TermCosts::weighted_array(self.as_array(), w.as_array())
    }

    /// Σ wᵢ·Cᵢ of terms and weights in the paper's order, summed in that order (the planner's
    /// pruning relies on computing every total this one way).
    #[inline(always)]
    pub fn weighted_array(terms: [f64; 5], w: [f64; 5]) -> f64 {
        terms.iter().zip(w).map(|(c, w)| c * w).sum()
    }
}

/// Slack of the track-limits check, m: the room to the edges comes from projecting the
/// reference line onto the centreline, good to about a centimetre, and the raceline itself runs
/// exactly at the clearance at its apexes, where a candidate following it must not fail.
pub(super) const TRACK_LIMIT_SLACK_M: f64 = 0.02;

/// Reference-line data at one time point of a longitudinal profile, shared by its group.
#[derive(Clone, Debug)]
pub struct Station {
    /// Time, s.
    pub t: f64,
    /// s, ṡ, s̈ of the longitudinal profile.
    pub lon: [f64; 3],
    /// Reference-line point at s, m.
    pub pos: glam::DVec2,
    /// Left unit normal at s.
    pub normal: glam::DVec2,
    /// Reference curvature κ, 1/m, and dκ/ds, 1/m².
    pub kappa: [f64; 2],
    /// Road data at s.
    pub road: super::RoadPoint,
    /// sin and cos of pitch and bank.
    pub(super) trig: crate::track::AttitudeTrig,
    /// Road-frame rates along the reference.
    pub(super) rates: crate::track::RoadRates,
    /// What the f32 lanes of the planner's group loop read.
    pub(super) lanes: StationLanes,
}

/// A station's values in the lanes' f32 (see [`super::lanes`]), converted once per station.
#[derive(Clone, Copy, Debug)]
pub(super) struct StationLanes {
    /// Time, s.
    pub t: F,
    /// ṡ, m/s.
    pub s_dot: F,
    /// s̈, m/s².
    pub s_ddot: F,
    /// κ, 1/m.
    pub kappa: F,
    /// dκ/ds, 1/m².
    pub dkappa: F,
    /// 1/ṡ, s/m.
    pub inv_s_dot: F,
    /// 1/ṡ², s²/m².
    pub inv_s_dot2: F,
    /// sin and cos of pitch, sin and cos of bank.
    pub trig: [F; 4],
    /// Road-frame roll and pitch rates, rad/m.
    pub rates: [F; 2],
    /// The raceline's speed, m/s.
    pub v_ref: F,
}

impl Station {
    /// The reference data at time `t` of the longitudinal profile `lon`.
    pub fn new(reference: &ReferenceLine, lon: &super::Polynomial, t: f64) -> Station {
        let state = lon.eval(t);
        let p = reference.line().at_fast(state[0]);
        Station::from_parts(reference, t, state, &p, reference.road_wrapped(p.s))
    }

    /// [`Station::new`] at every time of `times` (s), to the bit, handed to `each` with its
    /// index in `times`. The same operations run in passes over up to 32 stations (profile,
    /// line points, road), so the divisions and square roots of neighbouring stations overlap:
    /// made one at a time, each waited on the one before.
    #[inline(always)]
    pub fn many(
        reference: &ReferenceLine,
        lon: &super::Polynomial,
        times: &[f64],
        mut each: impl FnMut(usize, &Station),
    ) {
        const BLOCK: usize = 32;
        if let [t] = *times {
            // Branch and bound prepares one station at a time: no passes to overlap, and the
            // blocks' scratch arrays (5 kB) would only be cleared for nothing.
            return each(0, &Station::new(reference, lon, t));
        }
        for (b, block) in times.chunks(BLOCK).enumerate() {
            let count = block.len();
            let mut states = [[0.0; 3]; BLOCK];
            let mut s = [0.0; BLOCK];
            for ((state, s), &t) in states.iter_mut().zip(&mut s).zip(block) {
                *state = lon.eval(t);
                *s = state[0];
            }
            let mut points = [crate::geometry::LinePoint::default(); BLOCK];
            reference.line().at_fast_many(&s[..count], &mut points[..count]);
            let mut roads = [super::RoadPoint::default(); BLOCK];
            for (road, p) in roads.iter_mut().zip(&points[..count]) {
                *road = reference.road_wrapped(p.s);
            }
            for (k, &t) in block.iter().enumerate() {
                each(b * BLOCK + k, &Station::from_parts(reference, t, states[k], &points[k], roads[k]));
            }
        }
    }

    /// The station at time `t` (s) with profile state `[s, ṡ, s̈]`, reference point `p` at s and
    /// road data `road` there.
    #[inline(always)]
    fn from_parts(
        reference: &ReferenceLine,
        t: f64,
        [s, s_dot, s_ddot]: [f64; 3],
        p: &crate::geometry::LinePoint,
        road: super::RoadPoint,
    ) -> Station {
        let a = &road.attitude;
        let trig = if reference.is_3d() { a.trig() } else { crate::track::AttitudeTrig::FLAT };
        let rates = a.rates_with(&trig, p.kappa);
        Station {
            t,
            lon: [s, s_dot, s_ddot],
            pos: p.pos,
            normal: p.normal(),
            kappa: [p.kappa, p.dkappa],
            lanes: StationLanes::new(t, [s_dot, s_ddot], [p.kappa, p.dkappa], &trig, &rates, road.v_ref),
            rates,
            road,
            trig,
        }
    }
}

impl StationLanes {
    fn new(
        t: f64,
        [s_dot, s_ddot]: [f64; 2],
        [kappa, dkappa]: [f64; 2],
        trig: &crate::track::AttitudeTrig,
        rates: &crate::track::RoadRates,
        v_ref: f64,
    ) -> StationLanes {
        let s_dot = s_dot as F;
        StationLanes {
            t: t as F,
            s_dot,
            s_ddot: s_ddot as F,
            kappa: kappa as F,
            dkappa: dkappa as F,
            inv_s_dot: 1.0 / s_dot,
            inv_s_dot2: 1.0 / (s_dot * s_dot),
            trig: [trig.sin_pitch, trig.cos_pitch, trig.sin_bank, trig.cos_bank].map(|x| x as F),
            rates: [rates.x as F, rates.y as F],
            v_ref: v_ref as F,
        }
    }
}

/// Kinematics of one trajectory point in Cartesian terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointKinematics {
    /// Position, m.
    pub pos: glam::DVec2,
    /// Speed, m/s.
    pub v: f64,
    /// Heading relative to the reference line χ, as (sin χ, cos χ).
    pub chi: [f64; 2],
    /// Path curvature, 1/m.
    pub kappa: f64,
    /// Longitudinal (tangential) acceleration, m/s².
    pub ax: f64,
    /// Lateral (normal) acceleration, m/s².
    pub ay: f64,
    /// Apparent ã_x, ã_y (m/s²) and load factor g̃/g.
    pub apparent: crate::dynamics::Apparent,
}

/// The Cartesian kinematics at `station` with lateral state `[n, ṅ, n̈]`, or the check that
/// makes the point meaningless (ṡ ≤ 0: no progress; 1 − κn ≤ 0: past the centre of curvature).
pub fn kinematics(station: &Station, lat: [f64; 3], vehicle: &Vehicle) -> Result<PointKinematics, Check> {
    if 1.0 - station.kappa[0] * lat[0] <= 0.0 {
        return Err(Check::Curvature);
    }
    if station.lon[1] <= 0.0 {
        return Err(Check::Speed);
    }
    Ok(kinematics_unchecked(station, lat, vehicle))
}

/// [`kinematics`] without its two validity tests (the result is meaningless where they fail),
/// so the group loop can compute every candidate without branching and test afterwards.
#[inline(always)]
pub(super) fn kinematics_unchecked(station: &Station, lat: [f64; 3], vehicle: &Vehicle) -> PointKinematics {
    let [n, n_dot, n_ddot] = lat;
    let [_, s_dot, s_ddot] = station.lon;
    let [kappa, dkappa] = station.kappa;
    // Here, not in the station: the planner's lanes have their own (f32) reciprocals.
    let (inv_s_dot, inv_s_dot2) = (1.0 / s_dot, 1.0 / (s_dot * s_dot));
    let q = 1.0 - kappa * n;
    let n1 = n_dot * inv_s_dot;
    let n2 = (n_ddot - n1 * s_ddot) * inv_s_dot2;
    // With h = √(q² + n'²): cos χ = q/h, sin χ = n'/h and v = ṡ·h, so one square root and one
    // division (of 1/(q·h), giving both 1/q and 1/h) serve the heading, the speed and a_x.
    // f64::sqrt is exactly rounded, as libm's, and a single instruction on wasm32 too.
    let h = (q * q + n1 * n1).sqrt();
    let inv_qh = 1.0 / (q * h);
    let (inv_q, inv_h) = (h * inv_qh, q * inv_qh);
    let tan_chi = n1 * inv_q;
    let cos_chi = q * inv_h;
    let sin_chi = n1 * inv_h;
    let cos2 = cos_chi * cos_chi;
    let kappa_path = ((n2 + (dkappa * n + kappa * n1) * tan_chi) * cos2 * inv_q + kappa) * cos_chi * inv_q;
    let v = s_dot * h;
    let q_dot = -(dkappa * s_dot * n + kappa * n_dot);
    let ax = (q * s_dot * (q_dot * s_dot + q * s_ddot) + n_dot * n_ddot) * (inv_h * inv_s_dot);
    let ay = kappa_path * v * v;
    let motion = crate::dynamics::Motion { v, s_dot, ax, ay, sin_chi, cos_chi };
    let apparent = crate::dynamics::apparent(&motion, &station.trig, &station.rates, vehicle);
    PointKinematics {
        pos: station.pos + station.normal * n,
        v,
        chi: [sin_chi, cos_chi],
        kappa: kappa_path,
        ax,
        ay,
        apparent,
    }
}

/// The first check `point` fails, given its lateral offset `n` (m) and `recovery` (m): how far
/// beyond the clearance the point may still be (see [`recovery_band`]).
pub fn first_failed_check(
    point: &PointKinematics,
    n: f64,
    station: &Station,
    vehicle: &Vehicle,
    recovery: f64,
) -> Option<Check> {
    check_point(point, n, station, vehicle, &Limits::new(vehicle), recovery).err()
}

/// The five checks of `point`; on success its tyre utilisation, which the cost reuses.
fn check_point(
    point: &PointKinematics,
    n: f64,
    station: &Station,
    vehicle: &Vehicle,
    limits: &Limits,
    recovery: f64,
) -> Result<f64, Check> {
    let clearance = vehicle.clearance_m() - TRACK_LIMIT_SLACK_M - recovery;
    if point.kappa.abs() > limits.kappa_max {
        return Err(Check::Curvature);
    }
    if point.v > limits.v_max {
        return Err(Check::Speed);
    }
    let extra = heading_reach(point, vehicle);
    if n + extra > station.road.w_left - clearance || n - extra < clearance - station.road.w_right {
        return Err(Check::TrackLimits);
    }
    if limits.exceeds_engine(point.v, point.apparent.ax) {
        return Err(Check::Engine);
    }
    let u = point_utilisation(point, limits);
    if u > 1.0 { Err(Check::Acceleration) } else { Ok(u) }
}

/// How much further sideways than its half width the footprint reaches at heading χ to the
/// reference line, m: ½L·|sin χ| + ½W·cos χ − ½W (≥ 0). The clearance covers the half width, so
/// this is what a car angled to the line adds at its corners.
pub fn heading_reach(point: &PointKinematics, vehicle: &Vehicle) -> f64 {
    let [sin_chi, cos_chi] = point.chi;
    (0.5 * vehicle.length_m * sin_chi.abs() - 0.5 * vehicle.width_m * (1.0 - cos_chi)).max(0.0)
}

/// How far the lateral offset `n` (m) lies beyond the band `clearance` (m) inside the edges at
/// `road`, m (0 inside).
pub(super) fn track_excess(n: f64, road: &super::RoadPoint, clearance: f64) -> f64 {
    (n - (road.w_left - clearance)).max(clearance - road.w_right - n).max(0.0)
}

/// How far beyond the clearance a candidate may be at time `t` (s) when its start already is
/// (after a fallback, or a start placed there): the start's excess, closing linearly to zero over
/// the horizon `horizon` (s). Without it every candidate would fail at point 0 and the car could
/// never steer back.
pub fn recovery_band(start_excess: f64, t: f64, horizon: f64) -> f64 {
    recovery_band_with(start_excess, recovery_ramp(t, horizon))
}

/// The share of a start's excess over the clearance still allowed at time `t` of the horizon
/// `horizon` (s): 1 at the start, 0 at the end.
pub(super) fn recovery_ramp(t: f64, horizon: f64) -> f64 {
    1.0 - t / horizon
}

/// [`recovery_band`] from the start's excess (m) and the point's [`recovery_ramp`], m.
pub(super) fn recovery_band_with(start_excess: f64, ramp: f64) -> f64 {
    (start_excess * ramp).max(0.0)
}

/// Tyre utilisation of the point's apparent accelerations (1 = on the gg limit).
pub fn utilisation(point: &PointKinematics, vehicle: &Vehicle) -> f64 {
    point_utilisation(point, &Limits::new(vehicle))
}

/// [`utilisation`] with the vehicle's limits prepared.
#[inline]
pub(super) fn point_utilisation(point: &PointKinematics, limits: &Limits) -> f64 {
    limits.utilisation(point.v, point.apparent.load, point.apparent.ax, point.apparent.ay)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::Polynomial;
    use crate::track::shipped;
    use crate::vehicle::Vehicle;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// `Station::many` gives `Station::new`'s bits at every time, across its 32-station blocks,
    /// on a banked track (pitch and bank trig and rates in play) and across the lap's end.
    #[wasm_bindgen_test(unsupported = test)]
    fn many_stations_are_the_single_ones_to_the_bit() {
        let track = shipped::shipped("banked_oval").unwrap().unwrap();
        let reference = ReferenceLine::for_track(&track, &Vehicle::ego_preset()).unwrap();
        let s0 = reference.length() - 150.0;
        let lon = Polynomial::quartic(s0, 70.0, -3.0, 55.0, 0.0, 7.0);
        let times: Vec<f64> = (0..70).map(|k| 0.1 * k as f64).collect();
        let mut many = Vec::new();
        Station::many(&reference, &lon, &times, |k, st| many.push((k, st.clone())));
        assert_eq!(many.len(), times.len());
        assert!(
            many.iter().any(|(_, st)| st.lon[0] > reference.length()),
            "the profile crosses the lap's end"
        );
        for (k, st) in &many {
            let one = Station::new(&reference, &lon, times[*k]);
            assert_eq!(format!("{st:?}"), format!("{one:?}"), "station {k}");
        }
    }
}
