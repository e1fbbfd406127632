//! The fastest speed profile along a closed path under the vehicle's limits: a forward–backward
//! pass with the gg limit, the engine table, drag and v_max, on 3D roads with apparent
//! accelerations (see [`crate::dynamics`]).
//!
//! 1. Each sample's lateral cap: the highest v ≤ v_max with |Ω_z·v² + g·cos μ·sin φ| within the
//!    lateral tyre limit at that speed and load g̃/g = cos μ·cos φ − Ω_y·v²/g (bisection, since
//!    downforce and load make the limit depend on v).
//! 2. From the sample with the lowest cap (where the car must be at its cap), a forward pass
//!    accelerates with what the tyres leave (friction ellipse), capped by the engine, minus drag
//!    and uphill gravity; a backward pass brakes likewise, drag helping. Both wrap once around
//!    the loop; the profile is their minimum.
//! 3. Lap time is ∫ ds / v with the trapezoid rule on 1/v.

use crate::dynamics::{self, Motion};
use crate::geometry::SmoothLoop;
use crate::track::{Attitude, AttitudeTrig, RoadRates, Track};
use crate::vehicle::Vehicle;

/// Bisection steps for a lateral cap (resolution v_max / 2^40).
const CAP_BISECTIONS: usize = 40;

/// One point of the path the profile is computed on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathSample {
    /// Arc length along the path, m.
    pub s: f64,
    /// Distance to the next sample, m.
    pub ds: f64,
    /// Horizontal path curvature, 1/m.
    pub kappa: f64,
    /// Road attitude under the path.
    pub attitude: Attitude,
}

/// Speeds along a closed path.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedProfile {
    /// Arc length of each sample, m.
    pub s: Vec<f64>,
    /// Speed at each sample, m/s.
    pub v: Vec<f64>,
    /// Kinematic longitudinal acceleration from each sample to the next, m/s².
    pub ax: Vec<f64>,
    /// Path length, m.
    pub length: f64,
    /// Time for one lap at these speeds, s.
    pub lap_time_s: f64,
}

impl SpeedProfile {
    /// Speed at arc length `s` (periodic, linear between samples), m/s.
    pub fn v_at(&self, s: f64) -> f64 {
        let s = s.rem_euclid(self.length);
        let i = self.s.partition_point(|&x| x <= s).saturating_sub(1);
        let n = self.s.len();
        let (s0, s1) = (self.s[i], if i + 1 < n { self.s[i + 1] } else { self.length });
        let (v0, v1) = (self.v[i], self.v[(i + 1) % n]);
        v0 + (v1 - v0) * (s - s0) / (s1 - s0)
    }

    /// Lowest speed, m/s.
    pub fn v_min(&self) -> f64 {
        self.v.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Highest speed, m/s.
    pub fn v_max(&self) -> f64 {
        self.v.iter().copied().fold(0.0, f64::max)
    }
}

/// Samples every about `step_m` along `path`; the road attitude comes from `track` at the
/// projection of each sample onto the centreline (the path may be a raceline).
pub fn samples_along(path: &SmoothLoop, track: &Track, step_m: f64) -> Vec<PathSample> {
    let count = ((path.length() / step_m).round() as usize).max(8);
    let ds = path.length() / count as f64;
    let mut hint: Option<f64> = None;
    (0..count)
        .map(|k| {
            let s = k as f64 * ds;
            let p = path.at(s);
            let attitude = if track.is_3d() {
                let foot = track.line().project(p.pos, hint);
                hint = Some(foot.s);
                track.attitude(foot.s)
            } else {
                Attitude::default()
            };
            PathSample { s, ds, kappa: p.kappa, attitude }
        })
        .collect()
}

/// The speed profile of `vehicle` along the closed path `samples`.
pub fn compute(samples: &[PathSample], vehicle: &Vehicle) -> SpeedProfile {
    let n = samples.len();
    let roads: Vec<Road> = samples.iter().map(Road::of).collect();
    let caps: Vec<f64> = roads.iter().map(|r| lateral_cap(r, vehicle)).collect();
    let start = (0..n).fold(0, |best, i| if caps[i] < caps[best] { i } else { best });
    let mut forward = caps.clone();
    for k in 1..=n {
        let (j, i) = ((start + k - 1) % n, (start + k) % n);
        let a = max_accel(&roads[j], forward[j], vehicle);
        forward[i] = caps[i].min(libm::sqrt((forward[j] * forward[j] + 2.0 * a * samples[j].ds).max(0.0)));
    }
    let mut backward = caps.clone();
    for k in 1..=n {
        let (next, i) = ((start + n + 1 - k) % n, (start + n - k) % n);
        let d = max_decel(&roads[i], backward[next], vehicle);
        backward[i] = caps[i].min(libm::sqrt(backward[next] * backward[next] + 2.0 * d * samples[i].ds));
    }
    let v: Vec<f64> = (0..n).map(|i| forward[i].min(backward[i])).collect();
    let ax = (0..n).map(|i| (v[(i + 1) % n].powi(2) - v[i].powi(2)) / (2.0 * samples[i].ds)).collect();
    let lap_time_s = (0..n).map(|i| 2.0 * samples[i].ds / (v[i] + v[(i + 1) % n]).max(1e-9)).sum();
    let length = samples.iter().map(|p| p.ds).sum();
    SpeedProfile { s: samples.iter().map(|p| p.s).collect(), v, ax, length, lap_time_s }
}

/// What a sample's lateral demand depends on besides the speed, computed once per sample
/// rather than at every step of the bisection and the passes.
struct Road {
    trig: AttitudeTrig,
    rates: RoadRates,
}

impl Road {
    fn of(sample: &PathSample) -> Road {
        let trig = sample.attitude.trig();
        Road { rates: sample.attitude.rates_with(&trig, sample.kappa), trig }
    }

    /// Apparent accelerations and load factor when driving along at speed `v` (no kinematic
    /// longitudinal acceleration).
    fn demand(&self, v: f64, vehicle: &Vehicle) -> dynamics::Apparent {
        let ay = self.rates.z * v * v;
        let motion = Motion { v, s_dot: v, ax: 0.0, ay, sin_chi: 0.0, cos_chi: 1.0 };
        dynamics::apparent(&motion, &self.trig, &self.rates, vehicle)
    }
}

fn lateral_cap(road: &Road, vehicle: &Vehicle) -> f64 {
    let fits = |v: f64| {
        let a = road.demand(v, vehicle);
        a.ay.abs() <= vehicle.tyre_limits(v, a.load).ay
    };
    let v_max = vehicle.v_max_mps;
    if fits(v_max) {
        return v_max;
    }
    let (mut lo, mut hi) = (0.0, v_max);
    for _ in 0..CAP_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if fits(mid) { lo = mid } else { hi = mid }
    }
    lo
}

/// Largest kinematic acceleration at speed `v` on `sample`, m/s² (negative when drag and
/// slope exceed what the tyres and engine give).
fn max_accel(road: &Road, v: f64, vehicle: &Vehicle) -> f64 {
    let a = road.demand(v, vehicle);
    let tyre = vehicle.tyre_limits(v, a.load).ax_available(a.ay, true);
    let drive = tyre.min(vehicle.engine_ax(v));
    // a.ax is the apparent ã_x of zero kinematic acceleration: drag plus slope.
    drive - a.ax
}

/// Largest kinematic deceleration (positive) at speed `v` on `sample`, m/s².
fn max_decel(road: &Road, v: f64, vehicle: &Vehicle) -> f64 {
    let a = road.demand(v, vehicle);
    let brake = vehicle.tyre_limits(v, a.load).ax_available(a.ay, false);
    (brake + a.ax).max(0.0)
}
