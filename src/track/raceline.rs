//! Minimum-curvature raceline: the closed path inside the track, less a clearance from each
//! edge, with the least bending energy ∫κ² ds, as lateral offsets from the centreline.
//!
//! The centreline is sampled every `step_m`; each sample may move along its own centreline
//! normal within its bounds. The bending energy of the moved polyline is Σ r_i² with
//! r_i = √h_i·κ_i (κ_i the three-point circle curvature, h_i the local spacing); the residuals
//! are linearised in the offset changes δ, r ≈ r₀ + B δ with B cyclic tridiagonal
//! ([`curvature`]), and ‖r₀ + B δ‖² is minimised over the box of bounds ([`qp`]): ADMM whose
//! x-update is a cyclic banded Cholesky solve with H + ρI ([`banded_cholesky`]), finished by
//! projected Newton steps ([`polish`]). The path is re-linearised around the result
//! (Gauss–Newton, halving a step that does not lower the true energy) until the predicted and
//! the actual curvature agree. Every step is O(N) in time and memory.

mod admm;
mod banded_cholesky;
mod curvature;
mod polish;
mod qp;

use std::fmt;

use glam::DVec2;

use super::Track;
use crate::geometry::Frenet;
use curvature::{Linearisation, Rows};
use qp::BoxQp;

/// Fewest samples a lap may have (the cyclic band of the QP must not wrap onto itself).
const MIN_SAMPLES: usize = 8;
/// Most samples a lap may have, so a tiny step cannot exhaust memory (10 000 km at 1 cm).
const MAX_SAMPLES: usize = 1_000_000;
/// ADMM penalty ρ as a fraction of the mean diagonal of H. The diagonal is set by
/// sample-to-sample zig-zags, ~10⁹ times stiffer than the slow offset modes; a ρ well below
/// it lets ADMM settle the corner-scale modes (and so the active bounds) in a few hundred
/// iterations.
const RHO_PER_DIAGONAL: f64 = 1e-3;
/// ADMM iterations per QP before the Newton finish (see [`qp`] for why not thousands).
const ADMM_ITERATIONS: usize = 300;
/// A step must achieve this fraction of the energy decrease its model predicts.
const ARMIJO: f64 = 1e-4;
/// Step halvings at most when a full step does not lower the energy.
const MAX_HALVINGS: usize = 10;

/// Options of the optimisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RacelineOptions {
    /// Sample spacing along the centreline, m (default 3).
    pub step_m: f64,
    /// Most re-linearisations (QP solves), at least 1 (default 12).
    pub max_iterations: usize,
    /// Stop when the largest |predicted − actual| curvature of the new path is below this,
    /// 1/m (default 1e-4).
    pub tolerance_per_m: f64,
}

impl Default for RacelineOptions {
    fn default() -> RacelineOptions {
        RacelineOptions { step_m: 3.0, max_iterations: 12, tolerance_per_m: 1e-4 }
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
    /// Largest |predicted − actual| curvature over the samples after the last step, 1/m: how
    /// far the last linearisation was from the path it produced (small once converged).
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
        if count == 0 || self.length_m.is_nan() || self.length_m <= 0.0 || !s.is_finite() {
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
/// Each iteration linearises the energy residuals around the current path and solves the box
/// QP for the offset change; a step that does not lower the true energy is halved (up to
/// [`MAX_HALVINGS`] times) until it does. Stops after a full step whose curvature prediction
/// is within `tolerance_per_m` everywhere, when no step lowers the energy any more, or after
/// `max_iterations` linearisations. Errors: invalid options or clearance, a lap too short or
/// long for the step, a sample where the track is narrower than twice the clearance, or a
/// numerical breakdown; each names the offending value.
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
            // Not even a small fraction of the step lowers the energy: the optimum to rounding
            // (the step is tiny) or a model too poor to follow (its error says which).
            error = curvature_error(&lin.kappa, &step, &samples.path(&samples.clamp(&alpha, &step, 1.0)));
            break;
        };
        error = curvature_error(&lin.kappa, &accepted.delta, &samples.path(&accepted.alpha));
        alpha = accepted.alpha;
        energy = accepted.energy;
        if accepted.tau == 1.0 && error < options.tolerance_per_m {
            break;
        }
    }
    Ok(Raceline {
        s_m: samples.s,
        offset_m: alpha,
        length_m: track.length(),
        iterations,
        curvature_error_per_m: error,
    })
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
    if options.tolerance_per_m.is_nan() || options.tolerance_per_m <= 0.0 {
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

    /// α + τ·δ kept inside the bounds (it is already, up to rounding), m.
    fn clamp(&self, alpha: &[f64], delta: &[f64], tau: f64) -> Vec<f64> {
        (0..alpha.len()).map(|i| (alpha[i] + tau * delta[i]).max(self.lo[i]).min(self.hi[i])).collect()
    }
}

/// The ADMM dual carried from one QP to the next as a warm start, with the ρ it is scaled by.
struct Dual {
    u: Vec<f64>,
    rho: Option<f64>,
}

/// One QP: the change δ of the offsets minimising the linearised energy ‖r₀ + B δ‖² within the
/// bounds shifted by the current offsets `alpha`.
fn solve_step(
    samples: &Samples,
    residual: &Rows,
    alpha: &[f64],
    dual: &mut Dual,
) -> Result<Vec<f64>, RacelineError> {
    let n = alpha.len();
    let hessian = residual.normal_matrix();
    let gradient = residual.transpose_times(&residual.value);
    let rho = RHO_PER_DIAGONAL * hessian[0].iter().sum::<f64>() / n as f64;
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
    let step = qp::solve(&qp, rho, &mut dual.u, ADMM_ITERATIONS).map_err(|e| RacelineError::Numerical {
        message: format!("the QP matrix cannot be factorised: {e:?}"),
    })?;
    if step.iter().all(|d| d.is_finite()) {
        Ok(step)
    } else {
        Err(RacelineError::Numerical { message: "the QP step is not finite".to_owned() })
    }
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
fn line_search(
    samples: &Samples,
    residual: &Rows,
    alpha: &[f64],
    step: &[f64],
    energy: f64,
) -> Option<Accepted> {
    let mut tau = 1.0;
    for _ in 0..=MAX_HALVINGS {
        let delta: Vec<f64> = step.iter().map(|d| tau * d).collect();
        let trial = samples.clamp(alpha, step, tau);
        let predicted = energy - residual.predict(&delta).iter().map(|r| r * r).sum::<f64>();
        let trial_energy = curvature::energy(&samples.path(&trial));
        if trial_energy < energy && energy - trial_energy >= ARMIJO * predicted {
            return Some(Accepted { tau, delta, alpha: trial, energy: trial_energy });
        }
        tau *= 0.5;
    }
    None
}

/// Largest |κ₀ + A δ − κ(new path)| over the samples, 1/m.
fn curvature_error(kappa: &Rows, delta: &[f64], path: &[DVec2]) -> f64 {
    let predicted = kappa.predict(delta);
    let actual = curvature::menger_all(path);
    predicted.iter().zip(&actual).map(|(p, a)| (p - a).abs()).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// A stadium (two 200 m straights joined by half circles of radius 50 m), anticlockwise,
    /// 12 m wide, a point about every 5 m, as racetrack-database CSV text.
    fn stadium_csv() -> String {
        let (straight, radius) = (200.0, 50.0);
        let mut text = String::from("# x_m,y_m,w_tr_right_m,w_tr_left_m\n");
        let mut push = |p: DVec2| text.push_str(&format!("{},{},6,6\n", p.x, p.y));
        for k in 0..40 {
            push(DVec2::new(-straight / 2.0 + straight * k as f64 / 40.0, -radius));
        }
        for k in 0..31 {
            let a = -core::f64::consts::FRAC_PI_2 + core::f64::consts::PI * k as f64 / 31.0;
            push(DVec2::new(straight / 2.0 + radius * libm::cos(a), radius * libm::sin(a)));
        }
        for k in 0..40 {
            push(DVec2::new(straight / 2.0 - straight * k as f64 / 40.0, radius));
        }
        for k in 0..31 {
            let a = core::f64::consts::FRAC_PI_2 + core::f64::consts::PI * k as f64 / 31.0;
            push(DVec2::new(-straight / 2.0 + radius * libm::cos(a), radius * libm::sin(a)));
        }
        text
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_stadium_gets_a_feasible_symmetric_raceline_with_less_bending() {
        let track = Track::parse("stadium.csv", &stadium_csv()).unwrap();
        let clearance = 1.2;
        let raceline = min_curvature(&track, clearance, &RacelineOptions::default()).unwrap();
        assert_eq!(raceline.s_m.len(), libm::round(track.length() / 3.0) as usize);
        for (&s, &n) in raceline.s_m.iter().zip(&raceline.offset_m) {
            assert!(
                n >= clearance - track.w_right_at(s) && n <= track.w_left_at(s) - clearance,
                "{n} at {s}"
            );
        }
        let centre: Vec<DVec2> = raceline.s_m.iter().map(|&s| track.line().position(s)).collect();
        let points = raceline.points(&track);
        assert!(curvature::energy(&points) < 0.9 * curvature::energy(&centre));
        assert!(raceline.curvature_error_per_m < 1e-4, "{}", raceline.curvature_error_per_m);
        // The stadium is symmetric under a half turn, which maps s to s + L/2: so is the line.
        let half = raceline.s_m.len() / 2;
        for i in 0..half {
            let (a, b) = (raceline.offset_m[i], raceline.offset_m[i + half]);
            assert!((a - b).abs() < 1e-3, "offsets {a} and {b} half a lap apart");
        }
        // Like a ring's, the line is pushed outwards (right): along the straights onto the
        // outer clearance, through the half circles inwards but not all the way.
        let mid_straight = raceline.offset_at(100.0);
        assert!(
            (mid_straight - (clearance - 6.0)).abs() < 1e-4,
            "offset {mid_straight} halfway along a straight"
        );
        assert!(raceline.offset_m.iter().all(|&n| n < 0.0));
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn offsets_interpolate_linearly_and_wrap_around_the_lap() {
        let raceline = Raceline {
            s_m: vec![0.0, 1.0, 2.0, 3.0],
            offset_m: vec![0.0, 1.0, 3.0, -1.0],
            length_m: 4.0,
            iterations: 1,
            curvature_error_per_m: 0.0,
        };
        assert_eq!(raceline.offset_at(1.5), 2.0);
        assert_eq!(raceline.offset_at(3.5), -0.5);
        assert_eq!(raceline.offset_at(-0.5), -0.5);
        assert_eq!(raceline.offset_at(9.0), 1.0);
        assert_eq!(raceline.offset_at(f64::NAN), 0.0);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn bad_options_are_errors_that_name_the_value() {
        let track = Track::parse("stadium.csv", &stadium_csv()).unwrap();
        let options = RacelineOptions::default();
        let cases = [
            (min_curvature(&track, -1.0, &options), "clearance_m = -1"),
            (min_curvature(&track, 1.0, &RacelineOptions { step_m: 0.0, ..options }), "step_m = 0"),
            (min_curvature(&track, 1.0, &RacelineOptions { step_m: 500.0, ..options }), "500 m step"),
            (min_curvature(&track, 1.0, &RacelineOptions { max_iterations: 0, ..options }), "max_iterations"),
            (min_curvature(&track, 1.0, &RacelineOptions { tolerance_per_m: f64::NAN, ..options }), "NaN"),
            (min_curvature(&track, 6.5, &options), "clearance of 6.5 m"),
        ];
        for (result, needle) in cases {
            let message = result.unwrap_err().to_string();
            assert!(message.contains(needle), "`{message}` should mention `{needle}`");
        }
    }
}
