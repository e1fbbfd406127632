//! Apparent accelerations: what the tyres must provide on a 3D road, after Lovato & Massaro's
//! definition used by the paper's checks.
//!
//! With kinematic accelerations (a_x, a_y) in the road plane, heading χ relative to the road,
//! pitch μ (positive downhill), banking φ (positive left edge up) and road rates Ω:
//! - ã_x = a_x + drag(v) + g·(−sin μ·cos χ + cos μ·sin φ·sin χ)
//! - ã_y = a_y + g·(sin μ·sin χ + cos μ·sin φ·cos χ)
//! - g̃ = g·cos μ·cos φ − (−Ω_x·sin χ + Ω_y·cos χ)·ṡ·v, floored at 5 % of g
//!
//! Drag is part of ã_x because the tyres (driven by the engine) must overcome it; the terms in
//! the lateral offset's rate (ẇ in the road model) and the centre-of-gravity height are
//! neglected, as in the planner this follows.

use crate::track::{AttitudeTrig, RoadRates};
use crate::vehicle::{G_MPS2, Vehicle};

/// Smallest apparent vertical load factor used, so limits never vanish over a crest.
pub(crate) const MIN_LOAD_FACTOR: f64 = 0.05;

/// Apparent accelerations and load at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Apparent {
    /// Longitudinal tyre acceleration ã_x, m/s².
    pub ax: f64,
    /// Lateral tyre acceleration ã_y, m/s².
    pub ay: f64,
    /// Apparent vertical load factor g̃/g (1 on flat road).
    pub load: f64,
}

/// The motion at one point, in the road frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Speed, m/s.
    pub v: f64,
    /// Progress rate along the reference line ṡ, m/s.
    pub s_dot: f64,
    /// Kinematic longitudinal acceleration, m/s².
    pub ax: f64,
    /// Kinematic lateral acceleration (positive left), m/s².
    pub ay: f64,
    /// sin χ of the heading χ relative to the road.
    pub sin_chi: f64,
    /// cos χ.
    pub cos_chi: f64,
}

/// The apparent accelerations for `motion` on a road with attitude sines and cosines `trig`
/// and road-frame `rates`.
pub fn apparent(motion: &Motion, trig: &AttitudeTrig, rates: &RoadRates, vehicle: &Vehicle) -> Apparent {
    let (sm, cm, sp, cp) = (trig.sin_pitch, trig.cos_pitch, trig.sin_bank, trig.cos_bank);
    let (sc, cc) = (motion.sin_chi, motion.cos_chi);
    let ax = motion.ax + vehicle.drag_decel(motion.v) + G_MPS2 * (-sm * cc + cm * sp * sc);
    let ay = motion.ay + G_MPS2 * (sm * sc + cm * sp * cc);
    let vertical = G_MPS2 * cm * cp - (-rates.x * sc + rates.y * cc) * motion.s_dot * motion.v;
    Apparent { ax, ay, load: (vertical / G_MPS2).max(MIN_LOAD_FACTOR) }
}
