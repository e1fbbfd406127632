//! Experimental: Mehrotra predictor–corrector interior point for BoxQp.

use super::banded_cholesky::{CyclicBandCholesky, FactorError};
use super::qp::BoxQp;

pub struct Interior {
    pub x: Vec<f64>,
    pub iterations: usize,
    pub converged: bool,
}

fn max_step(v: &[f64], dv: &[f64]) -> f64 {
    let mut a: f64 = 1.0;
    for (x, d) in v.iter().zip(dv) {
        if *d < 0.0 {
            a = a.min(-x / d);
        }
    }
    a
}

pub fn solve(qp: &BoxQp, max_iterations: usize) -> Result<Interior, FactorError> {
    let n = qp.len();
    let scale = qp.hessian[0].iter().sum::<f64>() / n as f64;
    let fixed: Vec<bool> = (0..n).map(|i| qp.hi[i] - qp.lo[i] < 1e-9).collect();
    let mut x: Vec<f64> = (0..n).map(|i| 0.5 * (qp.lo[i] + qp.hi[i])).collect();
    let mut s: Vec<f64> = (0..n).map(|i| if fixed[i] { 1.0 } else { x[i] - qp.lo[i] }).collect();
    let mut t: Vec<f64> = (0..n).map(|i| if fixed[i] { 1.0 } else { qp.hi[i] - x[i] }).collect();
    let g_inf = qp.gradient.iter().fold(0.0f64, |m, g| m.max(g.abs()));
    let y0 = g_inf.max(scale * 1e-3);
    let mut y = vec![y0; n];
    let mut w = vec![y0; n];
    let free = (0..n).filter(|&i| !fixed[i]).count().max(1) as f64;
    for it in 1..=max_iterations {
        let grad = qp.gradient_at(&x);
        let rd: Vec<f64> = (0..n).map(|i| if fixed[i] { 0.0 } else { grad[i] - y[i] + w[i] }).collect();
        let rl: Vec<f64> = (0..n).map(|i| if fixed[i] { 0.0 } else { x[i] - s[i] - qp.lo[i] }).collect();
        let ru: Vec<f64> = (0..n).map(|i| if fixed[i] { 0.0 } else { x[i] + t[i] - qp.hi[i] }).collect();
        let mu = (0..n).filter(|&i| !fixed[i]).map(|i| s[i] * y[i] + t[i] * w[i]).sum::<f64>() / (2.0 * free);
        let rd_inf = rd.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        let rp_inf = rl.iter().chain(&ru).fold(0.0f64, |m, r| m.max(r.abs()));
        if std::env::var("IP").is_ok() {
            eprintln!("IP {it} mu {mu:e} rd {rd_inf:e} rp {rp_inf:e}");
        }
        if mu < 1e-13 * scale && rd_inf < 1e-11 * scale && rp_inf < 1e-9 {
            return Ok(Interior { x: (0..n).map(|i| qp.project(i, x[i])).collect(), iterations: it, converged: true });
        }
        let mut diag = qp.hessian.to_vec();
        for i in 0..n {
            if fixed[i] {
                diag[0][i] = scale;
                diag[1][i] = 0.0;
                diag[2][i] = 0.0;
                diag[1][(i + n - 1) % n] = 0.0;
                diag[2][(i + n - 2) % n] = 0.0;
            } else {
                diag[0][i] += y[i] / s[i] + w[i] / t[i];
            }
        }
        let factor = CyclicBandCholesky::new(&diag)?;
        // Steps for complementarity targets rsy = s∘y − target, rtw = t∘w − target.
        let direction = |rsy: &[f64], rtw: &[f64]| {
            let mut dx: Vec<f64> = (0..n)
                .map(|i| {
                    if fixed[i] {
                        0.0
                    } else {
                        -rd[i] - (rsy[i] + y[i] * rl[i]) / s[i] + (rtw[i] - w[i] * ru[i]) / t[i]
                    }
                })
                .collect();
            factor.solve_in_place(&mut dx);
            let ds: Vec<f64> = (0..n).map(|i| if fixed[i] { 0.0 } else { dx[i] + rl[i] }).collect();
            let dt: Vec<f64> = (0..n).map(|i| if fixed[i] { 0.0 } else { -dx[i] - ru[i] }).collect();
            let dy: Vec<f64> = (0..n).map(|i| if fixed[i] { 0.0 } else { (-rsy[i] - y[i] * ds[i]) / s[i] }).collect();
            let dw: Vec<f64> = (0..n).map(|i| if fixed[i] { 0.0 } else { (-rtw[i] - w[i] * dt[i]) / t[i] }).collect();
            (dx, ds, dt, dy, dw)
        };
        let rsy: Vec<f64> = (0..n).map(|i| s[i] * y[i]).collect();
        let rtw: Vec<f64> = (0..n).map(|i| t[i] * w[i]).collect();
        let (_, ds, dt, dy, dw) = direction(&rsy, &rtw);
        let ap = max_step(&s, &ds).min(max_step(&t, &dt));
        let ad = max_step(&y, &dy).min(max_step(&w, &dw));
        let mu_aff = (0..n)
            .filter(|&i| !fixed[i])
            .map(|i| (s[i] + ap * ds[i]) * (y[i] + ad * dy[i]) + (t[i] + ap * dt[i]) * (w[i] + ad * dw[i]))
            .sum::<f64>()
            / (2.0 * free);
        let sigma = (mu_aff / mu).powi(3).min(1.0);
        let rsy: Vec<f64> = (0..n).map(|i| s[i] * y[i] + ds[i] * dy[i] - sigma * mu).collect();
        let rtw: Vec<f64> = (0..n).map(|i| t[i] * w[i] + dt[i] * dw[i] - sigma * mu).collect();
        let (dx, ds, dt, dy, dw) = direction(&rsy, &rtw);
        let ap = (0.995 * max_step(&s, &ds).min(max_step(&t, &dt))).min(1.0);
        let ad = (0.995 * max_step(&y, &dy).min(max_step(&w, &dw))).min(1.0);
        for i in 0..n {
            x[i] += ap * dx[i];
            s[i] += ap * ds[i];
            t[i] += ap * dt[i];
            y[i] += ad * dy[i];
            w[i] += ad * dw[i];
        }
    }
    Ok(Interior { x: (0..n).map(|i| qp.project(i, x[i])).collect(), iterations: max_iterations, converged: false })
}
