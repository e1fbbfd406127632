//! Projected Newton steps (Bertsekas 1982) for [`BoxQp`]: Newton on the free variables,
//! scaled gradient steps on those pressed against a bound, and an Armijo search along the
//! projection arc. Every iterate is inside the box and lowers the objective, and once the
//! active bounds are found a single step lands on the optimum.

use super::qp::BoxQp;

/// Newton steps at most.
const MAX_STEPS: usize = 60;
/// Converged when a full step moves no variable by more than this, m.
const STEP_TOL_M: f64 = 1e-9;
/// Largest band next to a bound in which a pushing gradient holds a variable, m.
const NEAR_BOUND_M: f64 = 1e-3;
/// Armijo fraction of the predicted decrease that a step must achieve.
const ARMIJO: f64 = 1e-4;
/// Step halvings at most per line search.
const MAX_HALVINGS: usize = 60;

/// Where the Newton steps stopped.
pub struct Polished {
    /// The final iterate, inside the box, m.
    pub x: Vec<f64>,
    /// Steps taken.
    pub steps: usize,
    /// Whether the last full step was below [`STEP_TOL_M`].
    pub converged: bool,
}

/// Projected Newton from `start` (projected into the box first).
pub fn projected_newton(qp: &BoxQp, start: &[f64]) -> Polished {
    let n = qp.len();
    let mut x: Vec<f64> = (0..n).map(|i| qp.project(i, start[i])).collect();
    let mut grad = qp.gradient_at(&x);
    let mut f = qp.objective(&x, &grad);
    for step in 1..=MAX_STEPS {
        let held = held_variables(qp, &x, &grad);
        let Ok(direction) = newton_direction(qp, &x, &grad, &held) else {
            return Polished { x, steps: step, converged: false };
        };
        let full_move = (0..n).map(|i| (qp.project(i, x[i] + direction[i]) - x[i]).abs()).fold(0.0, f64::max);
        if full_move < STEP_TOL_M {
            return Polished { x, steps: step, converged: true };
        }
        let Some((next, f_next)) = line_search(qp, &x, &grad, f, &direction, &held) else {
            // No decrease left to find in floating point: as good as it gets.
            return Polished { x, steps: step, converged: false };
        };
        if std::env::var("PN").is_ok() {
            let nheld = held.iter().filter(|h| **h).count();
            let at_bound = (0..n).filter(|&i| next[i] <= qp.lo[i] || next[i] >= qp.hi[i]).count();
            eprintln!("PN {step} held {nheld} at_bound {at_bound} full_move {full_move:e} f {f_next:e} df {:e}", f - f_next);
        }
        x = next;
        f = f_next;
        grad = qp.gradient_at(&x);
    }
    Polished { x, steps: MAX_STEPS, converged: false }
}

/// Held variables go straight onto the bound they are pressed against; the free ones take
/// the Newton step of the face that leaves, d_F = −H_FF⁻¹(∇_F + H_FA·d_A), so that once the
/// held set is right a single full step reaches the optimum.
fn newton_direction(
    qp: &BoxQp,
    x: &[f64],
    grad: &[f64],
    held: &[bool],
) -> Result<Vec<f64>, super::banded_cholesky::FactorError> {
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

/// Variables at (or within ε of) a bound whose gradient pushes them against it. ε shrinks with
/// the projected-gradient residual so the set is exact near the optimum.
fn held_variables(qp: &BoxQp, x: &[f64], grad: &[f64]) -> Vec<bool> {
    let n = x.len();
    let residual =
        (0..n).map(|i| (x[i] - qp.project(i, x[i] - grad[i] / qp.hessian[0][i])).abs()).fold(0.0, f64::max);
    let eps = residual.min(NEAR_BOUND_M);
    (0..n).map(|i| (x[i] <= qp.lo[i] + eps && grad[i] > 0.0) || (x[i] >= qp.hi[i] - eps && grad[i] < 0.0)).collect()
}

/// Armijo backtracking along x(τ) = P(x + τ·d); returns the accepted point and its objective.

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
        let predicted: f64 = (0..n)
            .map(|i| if held[i] { grad[i] * (x[i] - trial[i]) } else { -tau * grad[i] * direction[i] })
            .sum();
        let f_trial = qp.objective(&trial, &qp.gradient_at(&trial));
        if f - f_trial >= ARMIJO * predicted && f_trial < f {
            return Some((trial, f_trial));
        }
        tau *= 0.5;
    }
    None
}

/// Which bound, if any, a variable is held at by [`active_set`].
#[derive(Clone, Copy, Debug, PartialEq)]
enum Hold {
    Free,
    Lower,
    Upper,
}

/// Primal–dual active-set (block pivoting) steps from the bounds `z` touches: hold those
/// variables at their bounds, solve the rest exactly, release held ones the gradient no
/// longer presses and hold free ones that left the box. Returns the exact optimum when the
/// held set repeats within `max_steps`, with the steps used.
pub fn active_set(qp: &BoxQp, z: &[f64], max_steps: usize) -> (Option<Vec<f64>>, usize) {
    let n = qp.len();
    let mut hold: Vec<Hold> = (0..n)
        .map(|i| {
            if z[i] <= qp.lo[i] {
                Hold::Lower
            } else if z[i] >= qp.hi[i] {
                Hold::Upper
            } else {
                Hold::Free
            }
        })
        .collect();
    for step in 1..=max_steps {
        let at_bound: Vec<f64> = (0..n)
            .map(|i| match hold[i] {
                Hold::Free => 0.0,
                Hold::Lower => qp.lo[i],
                Hold::Upper => qp.hi[i],
            })
            .collect();
        let held: Vec<bool> = hold.iter().map(|h| *h != Hold::Free).collect();
        let coupling = qp.gradient_at(&at_bound);
        let Ok(free) = qp.solve_free(&held, &coupling.iter().map(|c| -c).collect::<Vec<f64>>()) else {
            return (None, step);
        };
        let x: Vec<f64> = (0..n).map(|i| if held[i] { at_bound[i] } else { free[i] }).collect();
        let grad = qp.gradient_at(&x);
        let next: Vec<Hold> = (0..n)
            .map(|i| match hold[i] {
                Hold::Lower if grad[i] > 0.0 => Hold::Lower,
                Hold::Upper if grad[i] < 0.0 => Hold::Upper,
                Hold::Free if x[i] < qp.lo[i] => Hold::Lower,
                Hold::Free if x[i] > qp.hi[i] => Hold::Upper,
                _ => Hold::Free,
            })
            .collect();
        if std::env::var("PD").is_ok() {
            let changes = next.iter().zip(&hold).filter(|(a, b)| a != b).count();
            eprintln!("PD {step} changes {changes}");
        }
        if next == hold {
            return (Some(x), step);
        }
        hold = next;
    }
    (None, max_steps)
}
