//! A box-constrained convex QP, min ½xᵀHx + gᵀx subject to lo ≤ x ≤ hi, with a cyclic
//! pentadiagonal `H`: ADMM ([`super::admm`]) finished by projected Newton steps
//! ([`super::polish`]).
//!
//! Why a finish: H = BᵀB of a discrete curvature operator is very ill-conditioned. Its
//! eigenvalues run from ~0.1 (sample-to-sample zig-zags) down to ~1e-10 (an offset that
//! changes slowly along an 800 m straight), and ADMM at any fixed ρ contracts the slow modes by
//! only about 1 − 2·√(λ_min/λ_max) ≈ 1 − 1e-4 per iteration: reaching 1e-6 m from metres takes
//! ~10⁵ iterations, and the iterate after 5000 is still millimetres to decimetres off, which
//! after re-linearisation moved the final raceline by up to 3 m on the reference circuits.
//! ADMM does find the active bounds early, so a few hundred iterations are run for that, and
//! projected Newton steps (whose linear algebra is the same banded factorisation) remove every
//! mode at once and land on the optimum.

use super::banded_cholesky::{CyclicBandCholesky, FactorError};
use super::{admm, polish};

/// The QP data. `lo ≤ 0 ≤ hi` is required (zero is where ADMM starts).
pub struct BoxQp<'a> {
    /// Upper cyclic diagonals of H: `hessian[k][i] = H[i][(i + k) mod n]`, k = 0..=2.
    pub hessian: &'a [Vec<f64>],
    /// Linear term g.
    pub gradient: &'a [f64],
    /// Lower bounds, m.
    pub lo: &'a [f64],
    /// Upper bounds, m.
    pub hi: &'a [f64],
}

/// Solves the QP: at most `admm_iterations` ADMM iterations with penalty `rho`, warm-started
/// with the scaled dual `u` (updated in place for the next QP), then the Newton finish.
/// The answer is always inside the box.
pub fn solve(qp: &BoxQp, rho: f64, u: &mut [f64], admm_iterations: usize) -> Result<Vec<f64>, FactorError> {
    let start = admm::run(qp, rho, u, admm_iterations)?;
    polish::projected_newton(qp, &start)
}

impl BoxQp<'_> {
    /// Number of variables.
    pub fn len(&self) -> usize {
        self.gradient.len()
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

    /// The gradient H x + g.
    pub fn gradient_at(&self, x: &[f64]) -> Vec<f64> {
        let mut out = self.hessian_times(x);
        out.iter_mut().zip(self.gradient).for_each(|(o, g)| *o += g);
        out
    }

    /// ½xᵀHx + gᵀx, from x and its gradient.
    pub fn objective(&self, x: &[f64], grad: &[f64]) -> f64 {
        x.iter().zip(grad).zip(self.gradient).map(|((x, d), g)| 0.5 * x * (d + g)).sum()
    }

    /// `v` moved into the bounds of variable `i` (max/min: unlike clamp they never panic).
    pub fn project(&self, i: usize, v: f64) -> f64 {
        v.max(self.lo[i]).min(self.hi[i])
    }

    /// Solves H_FF y_F = r_F on the variables not `held`, with y = 0 on the held ones. Held rows
    /// and columns become identity rows scaled like H's diagonal, so the matrix stays cyclic
    /// banded, SPD and well scaled. A tiny ridge is added only when the free block is
    /// numerically singular (few bounds held on a lap whose rigid motions barely bend it).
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

    /// A small curvature-like QP: H = DᵀD + 1e-6·I with D the cyclic second difference (so H is
    /// cyclic pentadiagonal and nearly singular), pulled towards a bumpy target, with bounds
    /// that hold some of the variables.
    fn sample_qp(n: usize) -> (Vec<Vec<f64>>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let hessian = vec![vec![6.0 + 1e-6; n], vec![-4.0; n], vec![1.0; n]];
        let target: Vec<f64> =
            (0..n).map(|i| 3.0 * libm::sin(0.37 * i as f64) + libm::cos(1.3 * i as f64)).collect();
        let unbounded = BoxQp { hessian: &hessian, gradient: &vec![0.0; n], lo: &[], hi: &[] };
        let gradient: Vec<f64> = unbounded.hessian_times(&target).iter().map(|v| -v).collect();
        let lo = (0..n).map(|i| -1.0 - 0.5 * libm::sin(0.1 * i as f64)).collect();
        let hi = (0..n).map(|i| 1.5 + 0.5 * libm::cos(0.2 * i as f64)).collect();
        (hessian, gradient, lo, hi)
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn admm_and_newton_reach_the_kkt_point() {
        let n = 24;
        let (hessian, gradient, lo, hi) = sample_qp(n);
        let qp = BoxQp { hessian: &hessian, gradient: &gradient, lo: &lo, hi: &hi };
        for admm_iterations in [0, 20, 300] {
            let x = solve(&qp, 0.1, &mut vec![0.0; n], admm_iterations).unwrap();
            let grad = qp.gradient_at(&x);
            let held = (0..n).filter(|&i| x[i] <= lo[i] || x[i] >= hi[i]).count();
            assert!((4..=n - 4).contains(&held), "{held} bounds held: a poor test case");
            for i in 0..n {
                let (x, g) = (x[i], grad[i]);
                assert!(x >= lo[i] && x <= hi[i]);
                // KKT: zero gradient when free, pushing outwards when at a bound.
                let ok = if x <= lo[i] {
                    g >= -1e-12
                } else if x >= hi[i] {
                    g <= 1e-12
                } else {
                    g.abs() < 1e-10
                };
                assert!(
                    ok,
                    "{admm_iterations} ADMM iterations, row {i}: x {x} in [{}, {}], gradient {g}",
                    lo[i], hi[i]
                );
            }
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn admm_alone_stays_feasible_and_approaches_the_optimum() {
        let n = 24;
        let (hessian, gradient, lo, hi) = sample_qp(n);
        let qp = BoxQp { hessian: &hessian, gradient: &gradient, lo: &lo, hi: &hi };
        let exact = solve(&qp, 0.1, &mut vec![0.0; n], 0).unwrap();
        let z = admm::run(&qp, 1.0, &mut vec![0.0; n], 5000).unwrap();
        for i in 0..n {
            assert!(z[i] >= lo[i] && z[i] <= hi[i]);
            assert!((z[i] - exact[i]).abs() < 1e-5, "row {i}: {} vs {}", z[i], exact[i]);
        }
    }
}
