//! ADMM for [`BoxQp`]: split x = z with z in the box. Each iteration is a linear solve with the
//! fixed matrix H + ρI (factorised once per QP, O(n) per solve), a clamp and a dual update.

use super::banded_cholesky::{CyclicBandCholesky, FactorError};
use super::qp::BoxQp;

/// ADMM stops when both the primal residual |x − z| and the change of z per iteration are
/// below this, m.
const RESIDUAL_TOL_M: f64 = 1e-6;
/// Over-relaxation factor (1 is plain ADMM; 1.5–1.8 is the usual faster choice).
const RELAXATION: f64 = 1.6;

/// Where ADMM stopped.
pub struct AdmmResult {
    /// The clamped iterate, inside the box, m.
    pub z: Vec<f64>,
    /// Iterations used.
    pub iterations: usize,
}

/// Runs at most `max_iterations` iterations with penalty `rho` from z = 0 and the scaled dual
/// `u` (a warm start, updated in place).
pub fn run(qp: &BoxQp, rho: f64, u: &mut [f64], max_iterations: usize, z0: &[f64]) -> Result<AdmmResult, FactorError> {
    let n = qp.len();
    let mut shifted: Vec<Vec<f64>> = qp.hessian.to_vec();
    shifted[0].iter_mut().for_each(|d| *d += rho);
    let factor = CyclicBandCholesky::new(&shifted)?;
    let mut z: Vec<f64> = z0.to_vec();
    let mut x = vec![0.0; n];
    for iteration in 1..=max_iterations {
        if step(qp, &factor, rho, &mut x, &mut z, u) {
            return Ok(AdmmResult { z, iterations: iteration });
        }
    }
    Ok(AdmmResult { z, iterations: max_iterations })
}

/// One relaxed ADMM iteration; true when the residuals are below [`RESIDUAL_TOL_M`].
fn step(qp: &BoxQp, factor: &CyclicBandCholesky, rho: f64, x: &mut [f64], z: &mut [f64], u: &mut [f64]) -> bool {
    for i in 0..x.len() {
        x[i] = rho * (z[i] - u[i]) - qp.gradient[i];
    }
    factor.solve_in_place(x);
    let (mut primal, mut change) = (0.0_f64, 0.0_f64);
    for i in 0..x.len() {
        let relaxed = RELAXATION * x[i] + (1.0 - RELAXATION) * z[i];
        let z_new = qp.project(i, relaxed + u[i]);
        u[i] += relaxed - z_new;
        primal = primal.max((x[i] - z_new).abs());
        change = change.max((z_new - z[i]).abs());
        z[i] = z_new;
    }
    primal < RESIDUAL_TOL_M && change < RESIDUAL_TOL_M
}
