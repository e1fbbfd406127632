//! Minimum-curvature raceline: the closed path inside the track (less a clearance from each
//! edge) with the least total squared curvature, as lateral offsets from the centreline.
//!
//! The centreline is sampled every `step_m`; each sample may move along its centreline normal
//! within its bounds. The discrete (Menger, three-point circle) curvature κ_i of the moved
//! polyline is linearised around the current path, κ ≈ A δ + b with A cyclic tridiagonal, and
//! Σ κ_i² is minimised over the box by ADMM ([`admm`]), whose linear systems are cyclic
//! pentadiagonal and solved by a cyclic banded Cholesky factor ([`banded_cholesky`]). The path
//! is then re-linearised around the result until the predicted and the actual curvature agree.
//! Every step is O(N) in time and memory.

mod admm;
mod banded_cholesky;
mod curvature;
mod interior;
mod polish;
mod qp;

use std::fmt;

use glam::DVec2;

use super::Track;
use crate::geometry::Frenet;
use qp::BoxQp;
use curvature::{Linearisation, Rows};

/// Fewest samples a lap may have (the cyclic band of the QP must not wrap onto itself).
const MIN_SAMPLES: usize = 8;
/// Most samples a lap may have, so a tiny step cannot exhaust memory (10 000 km at 1 cm).
const MAX_SAMPLES: usize = 1_000_000;
/// ADMM penalty ρ as a fraction of the mean diagonal of H. The diagonal is set by
/// sample-to-sample zig-zags; the corner-scale offset modes that decide the raceline are far
/// stiffer against ρ than against that diagonal, so ρ must be small against it for ADMM to
/// move them quickly.
fn rho_per_diagonal() -> f64 { std::env::var("RHO").ok().and_then(|v| v.parse().ok()).unwrap_or(1e-3) }
/// ADMM iterations per QP before the projected Newton finish (see [`qp`]).
fn admm_iterations() -> usize { std::env::var("ADMM").ok().and_then(|v| v.parse().ok()).unwrap_or(300) }
/// A step must achieve this fraction of the energy decrease its model predicts.
const ARMIJO: f64 = 1e-4;
/// Step halvings at most when a full step does not lower the energy.
const MAX_HALVINGS: usize = 10;

/// Options of the optimisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RacelineOptions {
    /// Sample spacing along the centreline, m (default 3).
    pub step_m: f64,
    /// Most re-linearisations (QP solves), at least 1 (default 6).
    pub max_iterations: usize,
    /// Stop when the largest |predicted − actual| curvature of the new path is below this,
    /// 1/m (default 1e-4).
    pub tolerance_per_m: f64,
}

impl Default for RacelineOptions {
    fn default() -> RacelineOptions {
        RacelineOptions { step_m: 3.0, max_iterations: 6, tolerance_per_m: 1e-4 }
    }
}

/// The result: lateral offsets from the centreline at evenly spaced centreline arc lengths.
#[derive(Clone, Debug, PartialEq)]
pub struct Raceline {
    /// Centreline arc length of each sample, m, evenly spaced from 0 over the lap.
    pub s_m: Vec<f64>,
    /// Offset of the raceline from the centreline along its left normal at each sample, m
    /// (positive to the left).
    pub offset_m: Vec<f64>,
    /// Lap length of the centreline the samples span, m.
    pub length_m: f64,
    /// Number of linearisations (QP solves) used.
    pub iterations: usize,
    /// Largest |predicted − actual| curvature after the last solve, 1/m.
    pub curvature_error_per_m: f64,
}

impl Raceline {
    /// Cartesian points of the raceline (one per sample), m.
    pub fn points(&self, track: &Track) -> Vec<DVec2> {
        let line = track.line();
        self.s_m.iter().zip(&self.offset_m).map(|(&s, &n)| line.to_cartesian(Frenet { s, n })).collect()
    }

    /// Offset at any centreline arc length `s` (any real, wrapped by the lap), by periodic
    /// linear interpolation between the samples, m. Zero for an empty raceline.
    pub fn offset_at(&self, s: f64) -> f64 {
        let count = self.offset_m.len();
        if count == 0 || !(self.length_m > 0.0) || !s.is_finite() {
            return 0.0;
        }
        let step = self.length_m / count as f64;
        let u = (s % self.length_m + self.length_m) % self.length_m / step;
        let i = (libm::floor(u) as usize).min(count - 1);
        let t = (u - i as f64).clamp(0.0, 1.0);
        self.offset_m[i] * (1.0 - t) + self.offset_m[(i + 1) % count] * t
    }
}

/// Why no raceline could be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum RacelineError {
    /// An option or the clearance is out of range.
    InvalidOption {
        /// Name of the option.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What is expected.
        expected: &'static str,
    },
    /// The lap gives too few or too many samples at the chosen step.
    SampleCount {
        /// Lap length, m.
        length_m: f64,
        /// Sample step, m.
        step_m: f64,
        /// Samples that step gives.
        samples: f64,
    },
    /// The track is narrower than twice the clearance at a sample.
    TooNarrow {
        /// Centreline arc length of the sample, m.
        s_m: f64,
        /// Left width there, m.
        w_left_m: f64,
        /// Right width there, m.
        w_right_m: f64,
        /// Requested clearance from each edge, m.
        clearance_m: f64,
    },
    /// The optimisation broke down numerically (degenerate geometry).
    Numerical {
        /// What went wrong, naming the value.
        message: String,
    },
}

impl fmt::Display for RacelineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RacelineError::InvalidOption { name, value, expected } => {
                write!(f, "raceline option {name} = {value} is invalid: expected {expected}")
            }
            RacelineError::SampleCount { length_m, step_m, samples } => write!(
                f,
                "a {length_m} m lap at a {step_m} m step gives {samples} samples; \
                 {MIN_SAMPLES} to {MAX_SAMPLES} are needed"
            ),
            RacelineError::TooNarrow { s_m, w_left_m, w_right_m, clearance_m } => write!(
                f,
                "the track is too narrow at s = {s_m:.1} m: widths {w_left_m} m left + {w_right_m} m right \
                 leave no room for a clearance of {clearance_m} m from each edge"
            ),
            RacelineError::Numerical { message } => write!(f, "raceline optimisation failed: {message}"),
        }
    }
}

impl std::error::Error for RacelineError {}

/// The minimum-curvature raceline of `track` keeping the car centre `clearance_m` (m) from
/// each edge.
///
/// Minimises the discrete bending energy Σ κ_i²·h_i (≈ ∫κ² ds of the raceline, κ_i the
/// three-point circle curvature and h_i the local spacing of the raceline polyline) by
/// Gauss–Newton: each iteration linearises the residuals √h_i·κ_i in the offset changes and
/// solves the box QP; a step that does not lower the true energy is halved until it does.
/// Stops when a full step's curvature prediction is within `tolerance_per_m` everywhere, or
/// after `max_iterations`.
pub fn min_curvature(
    track: &Track,
    clearance_m: f64,
    options: &RacelineOptions,
) -> Result<Raceline, RacelineError> {
    check_options(clearance_m, options)?;
    let samples = Samples::new(track, clearance_m, options.step_m)?;
    let n = samples.s.len();
    let mut alpha = vec![0.0; n];
    let mut energy = curvature::energy(&samples.path(&alpha));
    let mut dual = Dual { u: vec![0.0; n], rho: None };
    let mut error = f64::INFINITY;
    let mut iterations = 0;
    while iterations < options.max_iterations {
        iterations += 1;
        let lin = Linearisation::around(&samples.path(&alpha), &samples.normal);
        let step = solve_step(&samples, &lin.residual, &alpha, &mut dual)?;
        let Some(accepted) = line_search(&samples, &lin.residual, &alpha, &step, energy) else {
            // Even tiny steps no longer lower the energy: the optimum to rounding.
            error = 0.0;
            break;
        };
        error = curvature_error(&lin.kappa, &accepted.delta, &samples.path(&accepted.alpha));
        eprintln!("DEBUG GN it {iterations} tau {} energy {} err {error:e}", accepted.tau, accepted.energy);
        alpha = accepted.alpha;
        energy = accepted.energy;
        if accepted.tau == 1.0 && error < options.tolerance_per_m {
            break;
        }
    }
    Ok(Raceline { s_m: samples.s, offset_m: alpha, length_m: track.length(), iterations, curvature_error_per_m: error })
}

fn check_options(clearance_m: f64, options: &RacelineOptions) -> Result<(), RacelineError> {
    let invalid = |name, value, expected| Err(RacelineError::InvalidOption { name, value, expected });
    if !(clearance_m >= 0.0 && clearance_m.is_finite()) {
        return invalid("clearance_m", clearance_m, "a finite distance ≥ 0 m");
    }
    if !(options.step_m > 0.0 && options.step_m.is_finite()) {
        return invalid("step_m", options.step_m, "a finite step > 0 m");
    }
    if options.max_iterations == 0 {
        return invalid("max_iterations", 0.0, "at least 1");
    }
    if !(options.tolerance_per_m > 0.0) {
        return invalid("tolerance_per_m", options.tolerance_per_m, "a curvature > 0 1/m");
    }
    Ok(())
}

/// The centreline samples: arc length, point, left normal and offset bounds.
struct Samples {
    s: Vec<f64>,
    center: Vec<DVec2>,
    normal: Vec<DVec2>,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Samples {
    fn new(track: &Track, clearance_m: f64, step_m: f64) -> Result<Samples, RacelineError> {
        let length = track.length();
        let count = libm::round(length / step_m);
        if !(count >= MIN_SAMPLES as f64 && count <= MAX_SAMPLES as f64) {
            return Err(RacelineError::SampleCount { length_m: length, step_m, samples: count });
        }
        let count = count as usize;
        let mut samples = Samples {
            s: Vec::with_capacity(count),
            center: Vec::with_capacity(count),
            normal: Vec::with_capacity(count),
            lo: Vec::with_capacity(count),
            hi: Vec::with_capacity(count),
        };
        for i in 0..count {
            let s = length * i as f64 / count as f64;
            let (w_left, w_right) = (track.w_left_at(s), track.w_right_at(s));
            let (lo, hi) = (clearance_m - w_right, w_left - clearance_m);
            if lo > hi {
                return Err(RacelineError::TooNarrow {
                    s_m: s,
                    w_left_m: w_left,
                    w_right_m: w_right,
                    clearance_m,
                });
            }
            let p = track.line().at(s);
            samples.s.push(s);
            samples.center.push(p.pos);
            samples.normal.push(p.normal());
            samples.lo.push(lo);
            samples.hi.push(hi);
        }
        Ok(samples)
    }

    /// The points at offsets `alpha` along the centreline normals, m.
    fn path(&self, alpha: &[f64]) -> Vec<DVec2> {
        self.center.iter().zip(&self.normal).zip(alpha).map(|((c, m), a)| *c + *m * *a).collect()
    }
}

/// The ADMM dual carried from one QP to the next as a warm start, with the ρ it is scaled by.
struct Dual {
    u: Vec<f64>,
    rho: Option<f64>,
}

/// One QP: the change δ of the offsets minimising the linearised energy ‖r + B δ‖² within the
/// bounds shifted by the current offsets `alpha`.
fn solve_step(samples: &Samples, residual: &Rows, alpha: &[f64], dual: &mut Dual) -> Result<Vec<f64>, RacelineError> {
    let n = alpha.len();
    let hessian = residual.normal_matrix();
    let gradient = residual.transpose_times(&residual.value);
    let rho = rho_per_diagonal() * hessian[0].iter().sum::<f64>() / n as f64;
    if !(rho > 0.0 && rho.is_finite()) {
        return Err(RacelineError::Numerical { message: format!("the ADMM penalty came out as {rho}") });
    }
    // The scaled dual is y/ρ: rescale the warm start when ρ changes.
    if let Some(previous) = dual.rho {
        dual.u.iter_mut().for_each(|u| *u *= previous / rho);
    }
    dual.rho = Some(rho);
    let lo: Vec<f64> = (0..n).map(|i| samples.lo[i] - alpha[i]).collect();
    let hi: Vec<f64> = (0..n).map(|i| samples.hi[i] - alpha[i]).collect();
    let qp = BoxQp { hessian: &hessian, gradient: &gradient, lo: &lo, hi: &hi };
    let solution = qp::solve(&qp, rho, &mut dual.u, admm_iterations()).map_err(|e| RacelineError::Numerical {
        message: format!("the QP matrix cannot be factorised: {e:?}"),
    })?;
    eprintln!("DEBUG admm {} newton {} conv {}", solution.admm_iterations, solution.newton_steps, solution.converged);
    Ok(solution.x)
}

/// A step accepted by [`line_search`].
struct Accepted {
    /// Fraction of the QP step taken.
    tau: f64,
    /// The change of the offsets taken, m.
    delta: Vec<f64>,
    /// The new offsets, m.
    alpha: Vec<f64>,
    /// Their bending energy, 1/m.
    energy: f64,
}

/// The largest of τ = 1, ½, ¼, … for which α + τδ lowers the energy by at least [`ARMIJO`]
/// times the decrease the linear model predicts for it; `None` when none does.
fn line_search(samples: &Samples, residual: &Rows, alpha: &[f64], step: &[f64], energy: f64) -> Option<Accepted> {
    let mut tau = 1.0;
    for _ in 0..=MAX_HALVINGS {
        let delta: Vec<f64> = step.iter().map(|d| tau * d).collect();
        let trial: Vec<f64> =
            (0..alpha.len()).map(|i| (alpha[i] + delta[i]).max(samples.lo[i]).min(samples.hi[i])).collect();
        let predicted = energy - residual.predict(&delta).iter().map(|r| r * r).sum::<f64>();
        let trial_energy = curvature::energy(&samples.path(&trial));
        if trial_energy < energy && energy - trial_energy >= ARMIJO * predicted {
            return Some(Accepted { tau, delta, alpha: trial, energy: trial_energy });
        }
        tau *= 0.5;
    }
    None
}

/// Largest |κ(0) + A δ − κ(new path)|, 1/m.
fn curvature_error(kappa: &Rows, delta: &[f64], path: &[DVec2]) -> f64 {
    let predicted = kappa.predict(delta);
    let actual = curvature::menger_all(path);
    let r = predicted.iter().zip(&actual).map(|(p, a)| (p - a).abs()).fold(0.0, f64::max);
    let at = (0..path.len()).find(|&i| (predicted[i] - actual[i]).abs() == r).unwrap();
    eprintln!("DEBUG worst at {at}: pred {} act {} delta {:?}", predicted[at], actual[at], &delta[at.saturating_sub(2)..(at + 3).min(path.len())]);
    r
}
