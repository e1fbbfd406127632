//! Piecewise-linear interpolation on a closed loop (for widths: never overshoots).

/// Values at increasing knots of a periodic parameter, linearly interpolated between them.
#[derive(Clone, Debug)]
pub struct PeriodicLinear {
    knots: Vec<f64>,
    values: Vec<f64>,
    period: f64,
}

impl PeriodicLinear {
    /// Interpolates `values` at increasing `knots` in `[knots[0], knots[0] + period)`.
    pub fn new(knots: Vec<f64>, values: Vec<f64>, period: f64) -> PeriodicLinear {
        assert!(!knots.is_empty() && knots.len() == values.len());
        PeriodicLinear { knots, values, period }
    }

    /// The value at `t` (any real; wrapped by the period).
    pub fn value(&self, t: f64) -> f64 {
        let t0 = self.knots[0];
        let mut u = super::fmod(t - t0, self.period);
        if u < 0.0 {
            u += self.period;
        }
        let n = self.knots.len();
        let i = self.knots.partition_point(|&k| k - t0 <= u).saturating_sub(1);
        let (a, b) = (self.knots[i] - t0, if i + 1 < n { self.knots[i + 1] - t0 } else { self.period });
        let (va, vb) = (self.values[i], self.values[(i + 1) % n]);
        if b > a { va + (vb - va) * (u - a) / (b - a) } else { va }
    }
}
