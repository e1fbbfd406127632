//! ADMM for [`BoxQp`]: split x = z with z in the box. Each iteration solves with the fixed
//! matrix H + ρI (one cyclic banded Cholesky factorisation per QP, O(n) per solve), clamps
//! and updates the scaled dual.

use super::banded_cholesky::{CyclicBandCholesky, FactorError};
use super::qp::BoxQp;

/// Stop when both the primal residual |x − z| and the change of z per iteration (the dual
/// residual divided by ρ) are below this everywhere, m.
const RESIDUAL_TOL_M: f64 = 1e-6;
/// Over-relaxation factor: 1 is plain ADMM; 1.6 is the usual faster choice (as in OSQP).
const RELAXATION: f64 = 1.6;

/// Runs at most `max_iterations` iterations with penalty `rho` from z = 0 and the scaled dual
/// `u` (a warm start, updated in place). Returns z, which is always inside the box.
pub fn run(qp: &BoxQp, rho: f64, u: &mut [f64], max_iterations: usize) -> Result<Vec<f64>, FactorError> {
    let n = qp.len();
    let mut shifted: Vec<Vec<f64>> = qp.hessian.to_vec();
    shifted[0].iter_mut().for_each(|d| *d += rho);
    let factor = CyclicBandCholesky::new(&shifted)?;
    let mut z: Vec<f64> = (0..n).map(|i| qp.project(i, 0.0)).collect();
    let mut x = vec![0.0; n];
    for _ in 0..max_iterations {
        if step(qp, &factor, rho, &mut x, &mut z, u) {
            break;
        }
    }
    Ok(z)
}

/// One relaxed ADMM iteration; true when the residuals are below [`RESIDUAL_TOL_M`].
fn step(
    qp: &BoxQp,
    factor: &CyclicBandCholesky,
    rho: f64,
    x: &mut [f64],
    z: &mut [f64],
    u: &mut [f64],
) -> bool {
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
