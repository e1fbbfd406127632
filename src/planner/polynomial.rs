//! Jerk-minimal polynomials in time with closed-form coefficients (Werling et al. 2010):
//! quartic for the longitudinal motion (end position free), quintic for the lateral.

/// A polynomial c0 + c1·t + … + c5·t⁵ (unused high coefficients are zero), t in s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polynomial {
    /// Coefficients, lowest order first.
    pub c: [f64; 6],
}

impl Polynomial {
    /// Quartic from position `x0`, velocity `v0`, acceleration `a0` to velocity `v1` and
    /// acceleration `a1` after `t_end` s (the end position is free).
    pub fn quartic(x0: f64, v0: f64, a0: f64, v1: f64, a1: f64, t_end: f64) -> Polynomial {
        let t = t_end;
        let dv = v1 - v0 - a0 * t;
        let da = a1 - a0;
        let c3 = (3.0 * dv - t * da) / (3.0 * t * t);
        let c4 = (t * da - 2.0 * dv) / (4.0 * t * t * t);
        Polynomial { c: [x0, v0, 0.5 * a0, c3, c4, 0.0] }
    }

    /// Quintic from (`x0`, `v0`, `a0`) to (`x1`, `v1`, `a1`) after `t_end` s.
    pub fn quintic(x0: f64, v0: f64, a0: f64, x1: f64, v1: f64, a1: f64, t_end: f64) -> Polynomial {
        let t = t_end;
        let (t2, t3) = (t * t, t * t * t);
        let h = x1 - x0 - v0 * t - 0.5 * a0 * t2;
        let dv = v1 - v0 - a0 * t;
        let da = a1 - a0;
        let c3 = (20.0 * h - 8.0 * dv * t + da * t2) / (2.0 * t3);
        let c4 = (-30.0 * h + 14.0 * dv * t - 2.0 * da * t2) / (2.0 * t3 * t);
        let c5 = (12.0 * h - 6.0 * dv * t + da * t2) / (2.0 * t3 * t2);
        Polynomial { c: [x0, v0, 0.5 * a0, c3, c4, c5] }
    }

    /// Quintic from position `x0`, velocity `v0`, acceleration `a0` through velocity `v_mid` at
    /// `t_end / 2` to velocity `v1` and acceleration `a1` at `t_end` s (the end position is free).
    /// With the mid and end states of a speed profile it can hold speed and then brake hard
    /// (or the reverse) within one horizon, which no quartic with the same ends can.
    pub fn via_speed(x0: f64, v0: f64, a0: f64, v_mid: f64, v1: f64, a1: f64, t_end: f64) -> Polynomial {
        let t = t_end;
        // In the scaled unknowns U = 3c3·T², W = 4c4·T³, Z = 5c5·T⁴ the three conditions are
        // U/4 + W/8 + Z/16 = dm, U + W + Z = dv and 2U + 3W + 4Z = da·T.
        let dm = v_mid - v0 - a0 * 0.5 * t;
        let dv = v1 - v0 - a0 * t;
        let dat = (a1 - a0) * t;
        let u = 16.0 * dm - 5.0 * dv + dat;
        let w = 14.0 * dv - 3.0 * dat - 32.0 * dm;
        let z = 16.0 * dm - 8.0 * dv + 2.0 * dat;
        let (t2, t3) = (t * t, t * t * t);
        Polynomial { c: [x0, v0, 0.5 * a0, u / (3.0 * t2), w / (4.0 * t3), z / (5.0 * t3 * t)] }
    }

    /// Value, first and second derivative at `t`.
    pub fn eval(&self, t: f64) -> [f64; 3] {
        let c = &self.c;
        let x = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
        let v = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
        let a = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
        [x, v, a]
    }

    /// The same curve with time measured from `tau` (s): `p.shifted(tau).eval(t) == p.eval(t + tau)`
    /// up to rounding (a Taylor shift of the coefficients).
    pub fn shifted(&self, tau: f64) -> Polynomial {
        let mut c = [0.0; 6];
        // Binomial coefficients C(j, k) for j ≤ 5, row by row.
        const BINOMIAL: [[f64; 6]; 6] = [
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 2.0, 1.0, 0.0, 0.0, 0.0],
            [1.0, 3.0, 3.0, 1.0, 0.0, 0.0],
            [1.0, 4.0, 6.0, 4.0, 1.0, 0.0],
            [1.0, 5.0, 10.0, 10.0, 5.0, 1.0],
        ];
        for (k, ck) in c.iter_mut().enumerate() {
            let mut power = 1.0;
            for (row, &cj) in BINOMIAL.iter().zip(&self.c).skip(k) {
                *ck += row[k] * cj * power;
                power *= tau;
            }
        }
        Polynomial { c }
    }

    /// Third derivative (jerk) at `t`.
    pub fn jerk(&self, t: f64) -> f64 {
        6.0 * self.c[3] + t * (24.0 * self.c[4] + t * 60.0 * self.c[5])
    }

    /// ∫₀ᵀ jerk² dt, exact.
    pub fn jerk_squared_integral(&self, t_end: f64) -> f64 {
        let (a, b, c) = (6.0 * self.c[3], 24.0 * self.c[4], 60.0 * self.c[5]);
        let t = t_end;
        a * a * t
            + a * b * t * t
            + (b * b + 2.0 * a * c) * t.powi(3) / 3.0
            + b * c * t.powi(4) / 2.0
            + c * c * t.powi(5) / 5.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn via_speed_meets_its_start_mid_speed_and_end() {
        // Hold about 62 m/s for half the horizon, then brake to 37 m/s at −17.8 m/s².
        let p = Polynomial::via_speed(187.0, 62.4, 2.5, 61.0, 37.0, -17.8, 3.0);
        let [x0, v0, a0] = p.eval(0.0);
        assert_eq!((x0, v0, a0), (187.0, 62.4, 2.5));
        assert!(close(p.eval(1.5)[1], 61.0, 1e-9), "{:?}", p.eval(1.5));
        let [_, v1, a1] = p.eval(3.0);
        assert!(close(v1, 37.0, 1e-9) && close(a1, -17.8, 1e-9), "{v1} {a1}");
        // A quartic with the same ends brakes from the start (60.9 m/s after 1 s); this one is
        // still above its start speed (63.8 m/s).
        let q = Polynomial::quartic(187.0, 62.4, 2.5, 37.0, -17.8, 3.0);
        assert!(p.eval(1.0)[1] > 63.5 && q.eval(1.0)[1] < 61.0, "{:?} vs {:?}", p.eval(1.0), q.eval(1.0));
        // Given the quartic's own mid speed it is that quartic (c5 = 0).
        let r = Polynomial::via_speed(187.0, 62.4, 2.5, q.eval(1.5)[1], 37.0, -17.8, 3.0);
        for (a, b) in r.c.iter().zip(q.c) {
            assert!(close(*a, b, 1e-9), "{:?} vs {:?}", r.c, q.c);
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn quintic_rest_to_rest_golden_values() {
        let p = Polynomial::quintic(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0);
        assert_eq!(p.c, [0.0, 0.0, 0.0, 10.0, -15.0, 6.0]);
        assert!(close(p.jerk_squared_integral(1.0), 720.0, 1e-9));
        let q = Polynomial::quintic(2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 4.0);
        let expected = [2.0, 0.0, 0.0, -0.3125, 0.1171875, -0.01171875];
        for (a, b) in q.c.iter().zip(expected) {
            assert!(close(*a, b, 1e-12));
        }
        assert!(close(q.eval(2.0)[0], 1.0, 1e-12));
        assert!(close(q.jerk_squared_integral(4.0), 2.8125, 1e-9));
        let r = Polynomial::quintic(0.5, 1.0, 0.2, -2.0, 0.0, 0.0, 3.0);
        for (a, b) in r.c.iter().zip([0.5, 1.0, 0.1, -1.692593, 0.792593, -0.102469]) {
            assert!(close(*a, b, 1e-6), "{a} vs {b}");
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn shifted_polynomial_continues_the_same_curve() {
        let p = Polynomial::quintic(0.5, 1.0, 0.2, -2.0, 0.3, 0.1, 3.0);
        let q = p.shifted(0.35);
        for t in [0.0, 0.7, 1.9, 2.65, 3.0] {
            let (a, b) = (q.eval(t), p.eval(t + 0.35));
            for i in 0..3 {
                assert!(close(a[i], b[i], 1e-12), "t {t}, derivative {i}: {} vs {}", a[i], b[i]);
            }
            assert!(close(q.jerk(t), p.jerk(t + 0.35), 1e-12));
        }
        assert_eq!(p.shifted(0.0), p);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn quartic_golden_values_and_end_conditions() {
        let p = Polynomial::quartic(0.0, 85.0, 0.0, 90.0, 0.0, 3.0);
        assert!(close(p.c[3], 0.555556, 1e-6) && close(p.c[4], -0.092593, 1e-6));
        let [s, v, a] = p.eval(3.0);
        assert!(close(s, 262.5, 1e-9) && close(v, 90.0, 1e-12) && close(a, 0.0, 1e-12));
        let q = Polynomial::quartic(0.0, 25.0 / 9.0, 0.0, 25.0 / 3.0, 0.0, 4.0);
        assert!(close(q.eval(4.0)[0], 22.2222, 1e-4));
        assert!(close(q.jerk_squared_integral(4.0), 5.787037, 1e-6));
    }
}
