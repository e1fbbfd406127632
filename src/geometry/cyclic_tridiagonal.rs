//! Solver for cyclic (periodic) tridiagonal linear systems.

/// Solves `A x = d` where row `i` of `A` is `sub[i]·x[i-1] + diag[i]·x[i] + sup[i]·x[i+1]`
/// with indices taken modulo `n` (so `sub[0]` couples to `x[n-1]`, `sup[n-1]` to `x[0]`).
///
/// Thomas algorithm plus a Sherman–Morrison correction for the two corner entries; O(n).
/// Needs `n >= 3` and a diagonally dominant matrix (true for every spline system here).
pub fn solve(sub: &[f64], diag: &[f64], sup: &[f64], d: &[f64]) -> Vec<f64> {
    let n = diag.len();
    assert!(n >= 3 && sub.len() == n && sup.len() == n && d.len() == n, "cyclic system needs n >= 3");
    let gamma = -diag[0];
    let mut b = diag.to_vec();
    b[0] -= gamma;
    b[n - 1] -= sub[0] * sup[n - 1] / gamma;
    let y = thomas(sub, &b, sup, d);
    let mut u = vec![0.0; n];
    u[0] = gamma;
    u[n - 1] = sup[n - 1];
    let z = thomas(sub, &b, sup, &u);
    let v_last = sub[0] / gamma;
    let factor = (y[0] + v_last * y[n - 1]) / (1.0 + z[0] + v_last * z[n - 1]);
    y.iter().zip(&z).map(|(yi, zi)| yi - factor * zi).collect()
}

/// Plain tridiagonal solve ignoring `sub[0]` and `sup[n-1]`.
fn thomas(sub: &[f64], diag: &[f64], sup: &[f64], d: &[f64]) -> Vec<f64> {
    let n = diag.len();
    let mut c_prime = vec![0.0; n];
    let mut x = vec![0.0; n];
    c_prime[0] = sup[0] / diag[0];
    x[0] = d[0] / diag[0];
    for i in 1..n {
        let m = diag[i] - sub[i] * c_prime[i - 1];
        c_prime[i] = if i + 1 < n { sup[i] / m } else { 0.0 };
        x[i] = (d[i] - sub[i] * x[i - 1]) / m;
    }
    for i in (0..n - 1).rev() {
        x[i] -= c_prime[i] * x[i + 1];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn matches_a_dense_check_of_the_residual() {
        let n = 7;
        let sub: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * i as f64).collect();
        let sup: Vec<f64> = (0..n).map(|i| 0.5 - 0.05 * i as f64).collect();
        let diag: Vec<f64> = (0..n).map(|i| 4.0 + 0.3 * i as f64).collect();
        let d: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let x = solve(&sub, &diag, &sup, &d);
        for i in 0..n {
            let r = sub[i] * x[(i + n - 1) % n] + diag[i] * x[i] + sup[i] * x[(i + 1) % n] - d[i];
            assert!(r.abs() < 1e-12, "row {i} residual {r}");
        }
    }
}
