//! Projected Newton steps (Bertsekas 1982) for [`BoxQp`]: variables pressed against a bound
//! are held on it, the others take the Newton step of the remaining face, and an Armijo search
//! along the projection arc keeps every iterate in the box and lowers the objective. Once the
//! held set is right a single full step lands on the optimum.

use super::banded_cholesky::FactorError;
use super::qp::BoxQp;

/// Newton steps at most; ADMM's start usually needs 2–30, a cold start up to ~200.
const MAX_STEPS: usize = 200;
/// Converged when a full step would move no variable by more than this, m.
const STEP_TOL_M: f64 = 1e-9;
/// Widest band next to a bound inside which a pushing gradient holds a variable, m.
const NEAR_BOUND_M: f64 = 1e-3;
/// Fraction of the predicted decrease a step must achieve.
const ARMIJO: f64 = 1e-4;
/// Step halvings at most per line search.
const MAX_HALVINGS: usize = 60;

/// Projected Newton from `start` (moved into the box first). Returns the last iterate, which
/// is the optimum unless [`MAX_STEPS`] ran out or rounding left no decrease to find.
pub fn projected_newton(qp: &BoxQp, start: &[f64]) -> Result<Vec<f64>, FactorError> {
    let n = qp.len();
    let mut x: Vec<f64> = (0..n).map(|i| qp.project(i, start[i])).collect();
    let mut grad = qp.gradient_at(&x);
    let mut f = qp.objective(&x, &grad);
    for _ in 0..MAX_STEPS {
        let held = held_variables(qp, &x, &grad);
        let direction = newton_direction(qp, &x, &grad, &held)?;
        let full_move = (0..n).map(|i| (qp.project(i, x[i] + direction[i]) - x[i]).abs()).fold(0.0, f64::max);
        if full_move < STEP_TOL_M {
            break;
        }
        let Some((next, f_next)) = line_search(qp, &x, &grad, f, &direction, &held) else { break };
        x = next;
        f = f_next;
        grad = qp.gradient_at(&x);
    }
    Ok(x)
}

/// Variables at (or within ε of) a bound whose gradient presses them against it. ε shrinks with
/// the projected-gradient residual so that the set is exact near the optimum.
fn held_variables(qp: &BoxQp, x: &[f64], grad: &[f64]) -> Vec<bool> {
    let n = x.len();
    let residual =
        (0..n).map(|i| (x[i] - qp.project(i, x[i] - grad[i] / qp.hessian[0][i])).abs()).fold(0.0, f64::max);
    let eps = residual.min(NEAR_BOUND_M);
    (0..n)
        .map(|i| (x[i] <= qp.lo[i] + eps && grad[i] > 0.0) || (x[i] >= qp.hi[i] - eps && grad[i] < 0.0))
        .collect()
}

/// Held variables go straight onto their bound; the free ones take the Newton step of the face
/// that leaves, d_F = −H_FF⁻¹(∇_F + H_FA·d_A).
fn newton_direction(qp: &BoxQp, x: &[f64], grad: &[f64], held: &[bool]) -> Result<Vec<f64>, FactorError> {
    let n = x.len();
    let onto_bound: Vec<f64> = (0..n)
        .map(|i| match held[i] {
            true if grad[i] > 0.0 => qp.lo[i] - x[i],
            true => qp.hi[i] - x[i],
            false => 0.0,
        })
        .collect();
    let coupling = qp.hessian_times(&onto_bound);
    let rhs: Vec<f64> = (0..n).map(|i| -(grad[i] + coupling[i])).collect();
    let mut direction = qp.solve_free(held, &rhs)?;
    for i in (0..n).filter(|&i| held[i]) {
        direction[i] = onto_bound[i];
    }
    Ok(direction)
}

/// Armijo backtracking along x(τ) = P(x + τ·d); the accepted point and its objective, or `None`
/// when no step lowers the objective.
fn line_search(
    qp: &BoxQp,
    x: &[f64],
    grad: &[f64],
    f: f64,
    direction: &[f64],
    held: &[bool],
) -> Option<(Vec<f64>, f64)> {
    let n = x.len();
    let mut tau = 1.0;
    for _ in 0..MAX_HALVINGS {
        let trial: Vec<f64> = (0..n).map(|i| qp.project(i, x[i] + tau * direction[i])).collect();
        // Bertsekas' predicted decrease: the Newton model on free variables, the gradient
        // times the actual move on held ones.
        let predicted: f64 = (0..n)
            .map(|i| if held[i] { grad[i] * (x[i] - trial[i]) } else { -tau * grad[i] * direction[i] })
            .sum();
        let f_trial = qp.objective(&trial, &qp.gradient_at(&trial));
        if f_trial < f && f - f_trial >= ARMIJO * predicted {
            return Some((trial, f_trial));
        }
        tau *= 0.5;
    }
    None
}
