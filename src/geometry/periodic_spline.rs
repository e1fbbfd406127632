//! Periodic cubic interpolating splines (C², closed loops) on possibly uneven knots.

use super::cyclic_tridiagonal;

/// A periodic cubic spline through `(t_i, y_i)` with period `period`: value and its first three
/// derivatives at any `t`, wrapped into `[t_0, t_0 + period)`.
#[derive(Clone, Debug)]
pub struct PeriodicSpline {
    knots: Vec<f64>,
    period: f64,
    /// Per interval: y, first, second/2 and third/6 derivative at its left knot.
    coeffs: Vec<[f64; 4]>,
    /// Knot spacing when the knots are evenly spaced (O(1) interval lookup), else `None`.
    uniform_step: Option<f64>,
}

/// A spline value with its derivatives with respect to the parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SplinePoint {
    /// Value.
    pub value: f64,
    /// First derivative.
    pub d1: f64,
    /// Second derivative.
    pub d2: f64,
    /// Third derivative (constant on each interval).
    pub d3: f64,
}

impl PeriodicSpline {
    /// Interpolates `values` at increasing `knots` (`knots[0]` ≤ … < `knots[0] + period`).
    /// Needs at least 3 knots.
    pub fn new(knots: Vec<f64>, values: &[f64], period: f64) -> PeriodicSpline {
        let n = knots.len();
        assert!(n >= 3 && values.len() == n, "a periodic spline needs 3 or more knots");
        let h: Vec<f64> = (0..n)
            .map(|i| if i + 1 < n { knots[i + 1] - knots[i] } else { knots[0] + period - knots[n - 1] })
            .collect();
        let slope = |i: usize| (values[(i + 1) % n] - values[i]) / h[i];
        let sub: Vec<f64> = (0..n).map(|i| h[(i + n - 1) % n]).collect();
        let sup = h.clone();
        let diag: Vec<f64> = (0..n).map(|i| 2.0 * (h[(i + n - 1) % n] + h[i])).collect();
        let rhs: Vec<f64> = (0..n).map(|i| 6.0 * (slope(i) - slope((i + n - 1) % n))).collect();
        let m = cyclic_tridiagonal::solve(&sub, &diag, &sup, &rhs);
        let coeffs = (0..n)
            .map(|i| {
                let (m0, m1) = (m[i], m[(i + 1) % n]);
                [values[i], slope(i) - h[i] * (2.0 * m0 + m1) / 6.0, m0 * 0.5, (m1 - m0) / (6.0 * h[i])]
            })
            .collect();
        let mean = period / n as f64;
        let uniform = h.iter().all(|&hi| (hi - mean).abs() <= 1e-9 * mean);
        PeriodicSpline { knots, period, coeffs, uniform_step: uniform.then_some(mean) }
    }

    /// The period of the parameter.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Value and derivatives at `t` (any real; wrapped by the period).
    pub fn eval(&self, t: f64) -> SplinePoint {
        let (i, a) = self.locate(t);
        self.eval_in(i, a)
    }

    /// [`PeriodicSpline::eval`] in interval `i` at offset `a` into it, as
    /// [`PeriodicSpline::locate_wrapped`] gives them: splines on the same knots (the two
    /// coordinates of a loop) share one lookup.
    #[inline]
    pub(crate) fn eval_in(&self, i: usize, a: f64) -> SplinePoint {
        let [c0, c1, c2, c3] = self.coeffs[i];
        SplinePoint {
            value: c0 + a * (c1 + a * (c2 + a * c3)),
            d1: c1 + a * (2.0 * c2 + 3.0 * a * c3),
            d2: 2.0 * c2 + 6.0 * a * c3,
            d3: 6.0 * c3,
        }
    }

    /// The interval index of `t`, the offset into that interval, and `t − t₀` wrapped into
    /// `[0, period)` (for a spline whose first knot is 0: `t` wrapped, so one remainder serves
    /// the lookup and the caller's own wrap).
    #[inline]
    pub(crate) fn locate_wrapped(&self, t: f64) -> (usize, f64, f64) {
        let t0 = self.knots[0];
        let mut u = super::fmod(t - t0, self.period);
        if u < 0.0 {
            u += self.period;
        }
        let n = self.knots.len();
        let i = match self.uniform_step {
            Some(step) => ((u / step) as usize).min(n - 1),
            None => self.knots.partition_point(|&k| k - t0 <= u).saturating_sub(1),
        };
        (i, u - (self.knots[i] - t0), u)
    }

    /// Value only at `t`.
    pub fn value(&self, t: f64) -> f64 {
        let (i, a) = self.locate(t);
        let [c0, c1, c2, c3] = self.coeffs[i];
        c0 + a * (c1 + a * (c2 + a * c3))
    }

    /// Interval index and offset into it for parameter `t`.
    fn locate(&self, t: f64) -> (usize, f64) {
        let (i, a, _) = self.locate_wrapped(t);
        (i, a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn interpolates_a_sine_with_small_error_and_right_derivatives() {
        let n = 64;
        let period = core::f64::consts::TAU;
        let knots: Vec<f64> = (0..n).map(|i| period * i as f64 / n as f64).collect();
        let values: Vec<f64> = knots.iter().map(|t| t.sin()).collect();
        let spline = PeriodicSpline::new(knots.clone(), &values, period);
        for k in 0..1000 {
            let t = -3.0 + 0.0123 * k as f64;
            let p = spline.eval(t);
            assert!((p.value - t.sin()).abs() < 1e-6, "value at {t}");
            assert!((p.d1 - t.cos()).abs() < 1e-4, "slope at {t}");
            assert!((p.d2 + t.sin()).abs() < 1e-2, "second derivative at {t}");
        }
        assert_eq!(spline.eval(knots[5]).value, values[5]);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn uneven_knots_pass_through_every_point() {
        let knots = vec![0.0, 0.7, 1.1, 2.9, 3.4, 5.0];
        let values = vec![1.0, -2.0, 0.5, 3.0, 0.0, -1.0];
        let spline = PeriodicSpline::new(knots.clone(), &values, 6.5);
        for (t, y) in knots.iter().zip(&values) {
            assert!((spline.value(*t) - y).abs() < 1e-12);
            assert!((spline.value(*t + 6.5) - y).abs() < 1e-9, "wraps by the period");
        }
    }
}
