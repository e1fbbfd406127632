//! Discrete curvature of a closed polyline and its linearisation in lateral offsets.

use glam::DVec2;

/// Signed curvature of the circle through `a`, `b`, `c` (Menger curvature), 1/m, positive when
/// the polyline turns left at `b`. Zero for coincident points.
pub fn menger(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    let denom = a.distance(b) * b.distance(c) * a.distance(c);
    if denom > 0.0 { 2.0 * (b - a).perp_dot(c - b) / denom } else { 0.0 }
}

/// Menger curvature at every vertex of the closed polyline `p`, 1/m.
pub fn menger_all(p: &[DVec2]) -> Vec<f64> {
    let n = p.len();
    (0..n).map(|i| menger(p[(i + n - 1) % n], p[i], p[(i + 1) % n])).collect()
}

/// Menger curvature of three points and its gradient with respect to each of them.
pub struct MengerGradient {
    /// Curvature, 1/m.
    pub kappa: f64,
    /// ∂κ/∂a, 1/m².
    pub da: DVec2,
    /// ∂κ/∂b, 1/m².
    pub db: DVec2,
    /// ∂κ/∂c, 1/m².
    pub dc: DVec2,
}

/// κ = 2·(u × v) / (|u|·|v|·|w|) with u = b − a, v = c − b, w = c − a, and its gradient:
/// ∂κ = 2·∂(u × v)/D − κ·∂D/D with D the product of the three side lengths.
/// Coincident points give zero curvature and gradient (the caller rejects them earlier).
pub fn menger_gradient(a: DVec2, b: DVec2, c: DVec2) -> MengerGradient {
    let (u, v, w) = (b - a, c - b, c - a);
    let (uu, vv, ww) = (u.length_squared(), v.length_squared(), w.length_squared());
    let d = (uu * vv * ww).sqrt();
    if d.is_nan() || d <= 0.0 {
        return MengerGradient { kappa: 0.0, da: DVec2::ZERO, db: DVec2::ZERO, dc: DVec2::ZERO };
    }
    let kappa = 2.0 * u.perp_dot(v) / d;
    // ∂(u × v)/∂a = v⊥, /∂b = −w⊥, /∂c = u⊥ (x⊥ = x rotated +90°).
    // ∂D/D: ∂a = −u/|u|² − w/|w|², ∂b = u/|u|² − v/|v|², ∂c = v/|v|² + w/|w|².
    let (ru, rv, rw) = (u / uu, v / vv, w / ww);
    MengerGradient {
        kappa,
        da: 2.0 * v.perp() / d + kappa * (ru + rw),
        db: -2.0 * w.perp() / d - kappa * (ru - rv),
        dc: 2.0 * u.perp() / d - kappa * (rv + rw),
    }
}

/// x², written out: `powi` may be computed differently on native and wasm targets.
fn square(x: f64) -> f64 {
    x * x
}

/// Local spacing at vertex `b`: the mean of the two neighbouring step lengths, m.
fn spacing(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    0.5 * (a.distance(b) + b.distance(c))
}

/// The discrete bending energy Σ κ_i²·h_i of the closed polyline `p` (a sum approximating
/// ∫κ² ds along it), 1/m.
pub fn energy(p: &[DVec2]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, b, c) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
            let kappa = menger(a, b, c);
            kappa * kappa * spacing(a, b, c)
        })
        .sum()
}

/// A cyclic tridiagonal linear model `value + A δ`: row i of A is
/// `sub[i]·δ_{i−1} + diag[i]·δ_i + sup[i]·δ_{i+1}`.
pub struct Rows {
    /// Coefficient of δ_{i−1}.
    pub sub: Vec<f64>,
    /// Coefficient of δ_i.
    pub diag: Vec<f64>,
    /// Coefficient of δ_{i+1}.
    pub sup: Vec<f64>,
    /// The value at δ = 0.
    pub value: Vec<f64>,
}

impl Rows {
    fn zeros(n: usize) -> Rows {
        Rows { sub: vec![0.0; n], diag: vec![0.0; n], sup: vec![0.0; n], value: vec![0.0; n] }
    }

    /// value + A δ.
    pub fn predict(&self, delta: &[f64]) -> Vec<f64> {
        let n = delta.len();
        (0..n)
            .map(|i| {
                self.value[i]
                    + self.sub[i] * delta[(i + n - 1) % n]
                    + self.diag[i] * delta[i]
                    + self.sup[i] * delta[(i + 1) % n]
            })
            .collect()
    }

    /// Upper cyclic diagonals of AᵀA: entry `[k][j]` is (AᵀA)[j][(j + k) mod n].
    pub fn normal_matrix(&self) -> Vec<Vec<f64>> {
        let n = self.value.len();
        let (a_m, a_0, a_p) = (&self.sub, &self.diag, &self.sup);
        let next = |j: usize| (j + 1) % n;
        let main =
            (0..n).map(|j| square(a_m[next(j)]) + square(a_0[j]) + square(a_p[(j + n - 1) % n])).collect();
        let first = (0..n).map(|j| a_0[j] * a_p[j] + a_m[next(j)] * a_0[next(j)]).collect();
        let second = (0..n).map(|j| a_m[next(j)] * a_p[next(j)]).collect();
        vec![main, first, second]
    }

    /// Aᵀ v.
    pub fn transpose_times(&self, v: &[f64]) -> Vec<f64> {
        let n = v.len();
        let (prev, next) = (|j: usize| (j + n - 1) % n, |j: usize| (j + 1) % n);
        (0..n)
            .map(|j| self.sup[prev(j)] * v[prev(j)] + self.diag[j] * v[j] + self.sub[next(j)] * v[next(j)])
            .collect()
    }
}

/// The curvature and the energy residuals of a polyline, linearised in moves δ_i of its
/// points along fixed directions d_i.
pub struct Linearisation {
    /// κ_i ≈ κ_i(0) + (A δ)_i, 1/m (coefficients 1/m²).
    pub kappa: Rows,
    /// r_i = √h_i·κ_i ≈ r_i(0) + (B δ)_i, 1/√m, so that Σ r_i² is the bending energy.
    pub residual: Rows,
}

impl Linearisation {
    /// Linearises at δ = 0 the Menger curvature κ_i and the residual √h_i·κ_i (h_i the mean
    /// of the two neighbouring steps) of the points `reference_i + δ_i·directions_i`. The
    /// values are exact at δ = 0, so after a step the error of the prediction measures the
    /// linearisation alone.
    ///
    /// The Jacobians are exact, including how the spacing changes with δ. The simpler model
    /// (p_{i+1} − 2p_i + p_{i−1})·m̂_i / h_i² with h_i held at the reference gets the κ²·δ term
    /// with the wrong sign: on a ring it predicts that moving inwards *lowers* the curvature,
    /// which would pull the raceline to the inside of every long corner. Its second-difference
    /// part is the dominant part of the exact Jacobian.
    pub fn around(reference: &[DVec2], directions: &[DVec2]) -> Linearisation {
        let n = reference.len();
        let mut lin = Linearisation { kappa: Rows::zeros(n), residual: Rows::zeros(n) };
        for i in 0..n {
            let (prev, next) = ((i + n - 1) % n, (i + 1) % n);
            let (a, b, c) = (reference[prev], reference[i], reference[next]);
            let g = menger_gradient(a, b, c);
            let (du, dv) = ((b - a).normalize_or_zero(), (c - b).normalize_or_zero());
            // ∂h/∂a = −û/2, ∂h/∂b = (û − v̂)/2, ∂h/∂c = v̂/2.
            let (ha, hb, hc) = (-0.5 * du, 0.5 * (du - dv), 0.5 * dv);
            let root_h = spacing(a, b, c).sqrt();
            // ∂(√h·κ) = √h·∂κ + κ·∂h / (2√h).
            let k_over = g.kappa / (2.0 * root_h);
            let (da, db, dc) = (directions[prev], directions[i], directions[next]);
            lin.kappa.value[i] = g.kappa;
            lin.kappa.sub[i] = g.da.dot(da);
            lin.kappa.diag[i] = g.db.dot(db);
            lin.kappa.sup[i] = g.dc.dot(dc);
            lin.residual.value[i] = root_h * g.kappa;
            lin.residual.sub[i] = (root_h * g.da + k_over * ha).dot(da);
            lin.residual.diag[i] = (root_h * g.db + k_over * hb).dot(db);
            lin.residual.sup[i] = (root_h * g.dc + k_over * hc).dot(dc);
        }
        lin
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // the dense reference code reads best with indices
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn ring(radius: f64, n: usize) -> Vec<DVec2> {
        (0..n)
            .map(|k| {
                let a = core::f64::consts::TAU * k as f64 / n as f64;
                DVec2::new(radius * libm::cos(a), radius * libm::sin(a))
            })
            .collect()
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn menger_curvature_of_a_ring_is_one_over_the_radius() {
        for k in menger_all(&ring(40.0, 30)) {
            assert!((k - 1.0 / 40.0).abs() < 1e-14);
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn menger_gradient_matches_finite_differences() {
        let pts = [DVec2::new(0.0, 0.0), DVec2::new(3.1, 0.4), DVec2::new(5.8, 1.9)];
        let g = menger_gradient(pts[0], pts[1], pts[2]);
        let grads = [g.da, g.db, g.dc];
        let eps = 1e-6;
        for (k, grad) in grads.iter().enumerate() {
            for axis in [DVec2::X, DVec2::Y] {
                let mut plus = pts;
                let mut minus = pts;
                plus[k] += axis * eps;
                minus[k] -= axis * eps;
                let fd =
                    (menger(plus[0], plus[1], plus[2]) - menger(minus[0], minus[1], minus[2])) / (2.0 * eps);
                assert!((fd - grad.dot(axis)).abs() < 1e-8, "point {k}: {fd} vs {}", grad.dot(axis));
            }
        }
    }

    /// An irregular closed polyline and irregular move directions.
    fn wobbly() -> (Vec<DVec2>, Vec<DVec2>) {
        let n = 11;
        let points = (0..n)
            .map(|k| {
                let a = core::f64::consts::TAU * k as f64 / n as f64;
                let r = 30.0 + 4.0 * libm::sin(3.0 * a) + 0.7 * k as f64 % 3.0;
                DVec2::new(r * libm::cos(a), r * libm::sin(a))
            })
            .collect();
        let directions = (0..n)
            .map(|k| DVec2::new(libm::cos(0.4 * k as f64 + 1.0), libm::sin(0.4 * k as f64 + 1.0)))
            .collect();
        (points, directions)
    }

    fn moved(points: &[DVec2], directions: &[DVec2], delta: &[f64]) -> Vec<DVec2> {
        points.iter().zip(directions).zip(delta).map(|((p, d), t)| *p + *d * *t).collect()
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn both_jacobians_match_finite_differences() {
        let (points, directions) = wobbly();
        let n = points.len();
        let lin = Linearisation::around(&points, &directions);
        let residuals = |p: &[DVec2]| -> Vec<f64> {
            (0..n)
                .map(|i| {
                    let (a, b, c) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
                    spacing(a, b, c).sqrt() * menger(a, b, c)
                })
                .collect()
        };
        let eps = 1e-6;
        for j in 0..n {
            let mut delta = vec![0.0; n];
            delta[j] = eps;
            let plus = moved(&points, &directions, &delta);
            delta[j] = -eps;
            let minus = moved(&points, &directions, &delta);
            delta[j] = 1.0;
            let (k_col, r_col) = (lin.kappa.predict(&delta), lin.residual.predict(&delta));
            let (kp, km) = (menger_all(&plus), menger_all(&minus));
            let (rp, rm) = (residuals(&plus), residuals(&minus));
            for i in 0..n {
                let fd_k = (kp[i] - km[i]) / (2.0 * eps);
                let fd_r = (rp[i] - rm[i]) / (2.0 * eps);
                assert!((fd_k - (k_col[i] - lin.kappa.value[i])).abs() < 1e-8, "κ row {i} column {j}");
                assert!((fd_r - (r_col[i] - lin.residual.value[i])).abs() < 1e-8, "r row {i} column {j}");
            }
        }
        let energy_sum: f64 = lin.residual.value.iter().map(|r| r * r).sum();
        assert!((energy_sum - energy(&points)).abs() < 1e-14);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_small_move_is_predicted_and_the_normal_matrix_matches_a_dense_product() {
        let reference = ring(40.0, 30);
        let inwards: Vec<DVec2> = reference.iter().map(|p| -p.normalize()).collect();
        let lin = Linearisation::around(&reference, &inwards);
        // Moving every point 1 mm inwards: radius 39.999 m.
        let predicted = lin.kappa.predict(&vec![1e-3; 30]);
        assert!((predicted[7] - 1.0 / 39.999).abs() < 1e-9, "{}", predicted[7]);
        let (points, directions) = wobbly();
        let rows = Linearisation::around(&points, &directions).residual;
        let n = points.len();
        let a = |i: usize, j: usize| match (j + n - i) % n {
            0 => rows.diag[i],
            1 => rows.sup[i],
            d if d == n - 1 => rows.sub[i],
            _ => 0.0,
        };
        let h = rows.normal_matrix();
        let v: Vec<f64> = (0..n).map(|i| libm::sin(i as f64)).collect();
        let atv = rows.transpose_times(&v);
        for j in 0..n {
            for k in 0..3 {
                let dense: f64 = (0..n).map(|i| a(i, j) * a(i, (j + k) % n)).sum();
                assert!((dense - h[k][j]).abs() < 1e-15, "({j},{k})");
            }
            let dense: f64 = (0..n).map(|i| a(i, j) * v[i]).sum();
            assert!((dense - atv[j]).abs() < 1e-15, "Aᵀv row {j}");
        }
    }
}
