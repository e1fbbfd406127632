//! A box-constrained convex QP, min ½xᵀHx + gᵀx subject to lo ≤ x ≤ hi, with a cyclic
//! pentadiagonal `H`, solved by ADMM ([`super::admm`]) and finished by projected Newton steps
//! ([`super::polish`]).
//!
//! Why two stages: H = AᵀA of a discrete curvature operator has eigenvalues spread over about
//! ten orders of magnitude (sample-to-sample zig-zags against offsets that vary slowly along a
//! long straight). ADMM finds the active bounds within a few hundred iterations but then
//! creeps along the slow modes at a rate of about λ/ρ per iteration, so it would need tens of
//! thousands of iterations for millimetres. A Newton step on the free variables removes every
//! mode at once, and a few projected Newton steps from the ADMM point reach the exact optimum.

use super::banded_cholesky::{CyclicBandCholesky, FactorError};
use super::{admm, polish};

/// The QP data: the upper cyclic diagonals of `H` (see [`CyclicBandCholesky::new`]), the
/// linear term and the bounds. Needs `lo ≤ 0 ≤ hi` (zero is the ADMM start).
pub struct BoxQp<'a> {
    /// `hessian[k][i] = H[i][(i + k) mod n]`, k = 0..=2.
    pub hessian: &'a [Vec<f64>],
    /// Linear term g.
    pub gradient: &'a [f64],
    /// Lower bounds, m.
    pub lo: &'a [f64],
    /// Upper bounds, m.
    pub hi: &'a [f64],
}

/// Outcome of [`solve`].
#[derive(Clone, Debug)]
pub struct BoxQpSolution {
    /// The solution, inside the box, m.
    pub x: Vec<f64>,
    /// ADMM iterations used.
    pub admm_iterations: usize,
    /// Projected Newton steps used.
    pub newton_steps: usize,
    /// Whether the last Newton step moved less than the tolerance (the optimum is reached).
    pub converged: bool,
}

/// Solves the QP: at most `admm_iterations` ADMM iterations with penalty `rho` from z = 0 and
/// the warm-started scaled dual `u` (updated in place), then projected Newton steps.
pub fn solve(qp: &BoxQp, rho: f64, u: &mut [f64], admm_iterations: usize) -> Result<BoxQpSolution, FactorError> {
    if std::env::var("IPM").is_ok() {
        let r = super::interior::solve(qp, 100)?;
        return Ok(BoxQpSolution { x: r.x, admm_iterations: 0, newton_steps: r.iterations, converged: r.converged });
    }
    let chunk: usize = std::env::var("CHUNK").ok().and_then(|v| v.parse().ok()).unwrap_or(100);
    let pd_steps: usize = std::env::var("PDSTEPS").ok().and_then(|v| v.parse().ok()).unwrap_or(5);
    let mut z: Vec<f64> = (0..qp.len()).map(|i| qp.project(i, 0.0)).collect();
    let mut done = 0;
    let mut pd_total = 0;
    while done < admm_iterations {
        let start = admm::run(qp, rho, u, chunk.min(admm_iterations - done), &z)?;
        done += start.iterations;
        z = start.z;
        let (exact, steps) = polish::active_set(qp, &z, pd_steps);
        pd_total += steps;
        if let Some(x) = exact {
            return Ok(BoxQpSolution { x, admm_iterations: done, newton_steps: pd_total, converged: true });
        }
    }
    let polished = polish::projected_newton(qp, &z);
    Ok(BoxQpSolution {
        x: polished.x,
        admm_iterations: done,
        newton_steps: 1000 + polished.steps,
        converged: polished.converged,
    })
}

impl BoxQp<'_> {
    /// Number of variables.
    pub fn len(&self) -> usize {
        self.gradient.len()
    }

    /// H x + g.
    pub fn gradient_at(&self, x: &[f64]) -> Vec<f64> {
        let mut out = self.hessian_times(x);
        out.iter_mut().zip(self.gradient).for_each(|(o, g)| *o += g);
        out
    }

    /// H x.
    pub fn hessian_times(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        let mut out = vec![0.0; n];
        for (k, diagonal) in self.hessian.iter().enumerate() {
            for i in 0..n {
                let j = (i + k) % n;
                out[i] += diagonal[i] * x[j];
                if k > 0 {
                    out[j] += diagonal[i] * x[i];
                }
            }
        }
        out
    }

    /// ½xᵀHx + gᵀx, from x and its gradient H x + g.
    pub fn objective(&self, x: &[f64], grad: &[f64]) -> f64 {
        x.iter().zip(grad).zip(self.gradient).map(|((x, d), g)| 0.5 * x * (d + g)).sum()
    }

    /// `v` moved into the box (max/min: unlike clamp they never panic).
    pub fn project(&self, i: usize, v: f64) -> f64 {
        v.max(self.lo[i]).min(self.hi[i])
    }

    /// Solves H_FF y_F = r_F on the variables not `held`, with y = 0 on the held ones: held
    /// rows and columns become identity rows scaled like H's diagonal, so the matrix stays
    /// cyclic banded, SPD and well scaled. A tiny ridge is added only if the free block is
    /// numerically singular (no bound held on a lap whose offsets barely change curvature).
    pub fn solve_free(&self, held: &[bool], rhs: &[f64]) -> Result<Vec<f64>, FactorError> {
        let n = held.len();
        let scale = self.hessian[0].iter().sum::<f64>() / n as f64;
        let mut diagonals = self.hessian.to_vec();
        for (k, diagonal) in diagonals.iter_mut().enumerate() {
            for (i, entry) in diagonal.iter_mut().enumerate() {
                if held[i] || held[(i + k) % n] {
                    *entry = if k == 0 { scale } else { 0.0 };
                }
            }
        }
        let mut ridge = 0.0;
        let factor = loop {
            match CyclicBandCholesky::new(&diagonals) {
                Ok(f) => break f,
                Err(FactorError::NotPositiveDefinite { .. }) if ridge < 1e-6 * scale => {
                    let more = if ridge == 0.0 { 1e-12 * scale } else { 99.0 * ridge };
                    diagonals[0].iter_mut().zip(held).filter(|(_, h)| !**h).for_each(|(d, _)| *d += more);
                    ridge += more;
                }
                Err(e) => return Err(e),
            }
        };
        let mut y: Vec<f64> = rhs.iter().zip(held).map(|(r, &h)| if h { 0.0 } else { *r }).collect();
        factor.solve_in_place(&mut y);
        Ok(y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// A small curvature-like QP: H = DᵀD + 1e-6·I with D the cyclic second difference, pulled
    /// towards a bumpy target, with some bounds active.
    fn sample_qp(n: usize) -> (Vec<Vec<f64>>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let hessian = vec![vec![6.0 + 1e-6; n], vec![-4.0; n], vec![1.0; n]];
        let target: Vec<f64> = (0..n).map(|i| 3.0 * libm::sin(0.37 * i as f64) + libm::cos(1.3 * i as f64)).collect();
        let qp = BoxQp { hessian: &hessian, gradient: &vec![0.0; n], lo: &vec![-1.0; n], hi: &vec![1.0; n] };
        let gradient: Vec<f64> = qp.gradient_at(&target).iter().map(|v| -v).collect();
        let lo = (0..n).map(|i| -1.0 - 0.5 * libm::sin(0.1 * i as f64)).collect();
        let hi = (0..n).map(|i| 1.5 + 0.5 * libm::cos(0.2 * i as f64)).collect();
        (hessian, gradient, lo, hi)
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn admm_plus_newton_reaches_the_optimum() {
        let n = 24;
        let (hessian, gradient, lo, hi) = sample_qp(n);
        let qp = BoxQp { hessian: &hessian, gradient: &gradient, lo: &lo, hi: &hi };
        let solution = solve(&qp, 0.1, &mut vec![0.0; n], 200).unwrap();
        assert!(solution.converged);
        let grad = qp.gradient_at(&solution.x);
        let active = (0..n).filter(|&i| solution.x[i] <= lo[i] || solution.x[i] >= hi[i]).count();
        assert!(active >= 4 && active <= n - 4, "{active} active bounds: a poor test case");
        for i in 0..n {
            let (x, g) = (solution.x[i], grad[i]);
            assert!(x >= lo[i] && x <= hi[i]);
            // KKT: zero gradient when free, pushing outwards when held.
            let ok = if x <= lo[i] { g >= -1e-12 } else if x >= hi[i] { g <= 1e-12 } else { g.abs() < 1e-10 };
            assert!(ok, "row {i}: x {x} in [{}, {}], gradient {g}", lo[i], hi[i]);
        }
    }
}
