//! The per-point arithmetic of [`super::evaluate`] for up to [`LANES`] lateral candidates at
//! once, as fixed-size arrays with one straight-line loop per stage: LLVM turns each loop into
//! f64x2 SIMD (SSE2 natively, simd128 on wasm32). Every lane does the same IEEE operations in
//! the same order as the scalar formulas (no FMA, `f64::sqrt` is exactly rounded like
//! `libm::sqrt`), so results are bit-identical to them and across targets.

use super::Polynomial;
use super::evaluate::Station;
use crate::dynamics::MIN_LOAD_FACTOR;
use crate::vehicle::{G_MPS2, Vehicle};

/// Lateral candidates evaluated together; a group's 15 to 17 are split into chunks of this many.
/// Eight beat sixteen by 8 to 10 % natively and in Node wasm (fewer values live per stage, so
/// fewer spills), and four was slower again (session 4, alternating runs); the lanes do the same
/// operations whatever the width, so results are bit-identical.
pub const LANES: usize = 8;

/// One value per lane.
pub type Lanes = [f64; LANES];

/// [`f64::max`] to the bit (a NaN loses to a number). On wasm32 `f64::max` is a call to libm's
/// `fmax` (wasm's own `f64.max` returns NaN when either is NaN), and a call in a lane loop keeps
/// it scalar, so there it is [`fmax_select`]; natively `f64::max` is already a few vector
/// instructions (the select measured 3–4 % slower on the 1200-candidate cycle).
#[inline(always)]
pub fn max(a: f64, b: f64) -> f64 {
    if cfg!(target_arch = "wasm32") { fmax_select(a, b) } else { a.max(b) }
}

/// libm's `fmax` as compares and a select, which vectorise.
#[inline(always)]
fn fmax_select(a: f64, b: f64) -> f64 {
    if a >= b || b.is_nan() { a } else { b }
}

/// Up to [`LANES`] lateral polynomials, coefficient-major, so one coefficient of every lane
/// sits in one array.
pub struct Coefficients {
    c: [Lanes; 6],
}

impl Coefficients {
    /// The polynomials of `lat` (1 to [`LANES`] of them); unused lanes repeat the first, so they
    /// compute ordinary numbers that are then ignored.
    pub fn new(lat: &[Polynomial]) -> Coefficients {
        Coefficients::from_lanes(|i| lat.get(i).unwrap_or(&lat[0]))
    }

    /// The polynomials `lat[j]` for each j of `lanes` (1 to [`LANES`] indices), in that order;
    /// unused lanes repeat the first, as with [`Coefficients::new`].
    pub fn select(lat: &[Polynomial], lanes: &[usize]) -> Coefficients {
        Coefficients::from_lanes(|i| &lat[*lanes.get(i).unwrap_or(&lanes[0])])
    }

    fn from_lanes<'a>(lane: impl Fn(usize) -> &'a Polynomial) -> Coefficients {
        let mut c = [[0.0; LANES]; 6];
        for i in 0..LANES {
            for (row, &ci) in c.iter_mut().zip(&lane(i).c) {
                row[i] = ci;
            }
        }
        Coefficients { c }
    }

    /// n of every lane at `t`, the same bits as the first of [`Coefficients::eval`].
    #[inline(always)]
    pub fn value(&self, t: f64) -> Lanes {
        let [c0, c1, c2, c3, c4, c5] = &self.c;
        std::array::from_fn(|i| c0[i] + t * (c1[i] + t * (c2[i] + t * (c3[i] + t * (c4[i] + t * c5[i])))))
    }

    /// ṅ of every lane at `t`, the same bits as the second of [`Coefficients::eval`].
    #[inline(always)]
    pub fn rate(&self, t: f64) -> Lanes {
        let [_, c1, c2, c3, c4, c5] = &self.c;
        std::array::from_fn(|i| {
            c1[i] + t * (2.0 * c2[i] + t * (3.0 * c3[i] + t * (4.0 * c4[i] + t * 5.0 * c5[i])))
        })
    }

    /// n, ṅ, n̈ of every lane at `t`, as [`Polynomial::eval`] computes them.
    #[inline(always)]
    pub fn eval(&self, t: f64) -> [Lanes; 3] {
        let [_, _, c2, c3, c4, c5] = &self.c;
        let a =
            std::array::from_fn(|i| 2.0 * c2[i] + t * (6.0 * c3[i] + t * (12.0 * c4[i] + t * 20.0 * c5[i])));
        [self.value(t), self.rate(t), a]
    }
}

/// q = 1 − κn, n' = ṅ/ṡ and the path's stretch h = √(q² + n'²) over the reference (speed is
/// ṡ·h), from the reference curvature `kappa` (1/m), 1/ṡ `inv_s_dot` (s/m), n (m) and ṅ (m/s).
/// One function for [`kinematics`] and the planner's speed-only pass, which must agree to the bit.
#[inline(always)]
pub fn stretch(kappa: f64, inv_s_dot: f64, n: f64, n_dot: f64) -> [f64; 3] {
    let q = 1.0 - kappa * n;
    let n1 = n_dot * inv_s_dot;
    [q, n1, (q * q + n1 * n1).sqrt()]
}

/// [`super::PointKinematics`] (the parts the checks and costs use) for every lane, plus q.
pub struct LaneKinematics {
    /// 1 − κn: the point is meaningless where it is ≤ 0.
    pub q: Lanes,
    /// Speed, m/s.
    pub v: Lanes,
    /// sin χ.
    pub sin_chi: Lanes,
    /// cos χ.
    pub cos_chi: Lanes,
    /// Path curvature, 1/m.
    pub kappa: Lanes,
    /// Apparent ã_x, m/s².
    pub ax: Lanes,
    /// Apparent ã_y, m/s².
    pub ay: Lanes,
    /// Apparent load factor g̃/g.
    pub load: Lanes,
}

/// The kinematics of [`super::evaluate::kinematics_unchecked`] and the apparent accelerations
/// of [`crate::dynamics::apparent`] for every lane at `st` (meaningless where q ≤ 0 or ṡ ≤ 0,
/// which the caller tests).
#[inline(always)]
pub fn kinematics(st: &Station, lat: &[Lanes; 3], vehicle: &Vehicle) -> LaneKinematics {
    let [n, n_dot, n_ddot] = lat;
    let [_, s_dot, s_ddot] = st.lon;
    let [kappa, dkappa] = st.kappa;
    let [inv_s_dot, inv_s_dot2] = st.inv_s_dot;
    let trig = &st.trig;
    let (sm, cm, sp, cp) = (trig.sin_pitch, trig.cos_pitch, trig.sin_bank, trig.cos_bank);
    let (rx, ry) = (st.rates.x, st.rates.y);
    let (drag, mass) = (vehicle.drag_coeff_kg_per_m, vehicle.mass_kg);
    // Separate arrays, not one zeroed struct: LLVM cleared the whole struct with a memset call
    // at every point before overwriting it.
    let [mut q_out, mut v_out, mut sin_out, mut cos_out] = [[0.0; LANES]; 4];
    let [mut kappa_out, mut ax_out, mut ay_out, mut load_out] = [[0.0; LANES]; 4];
    for i in 0..LANES {
        let (n, n_dot, n_ddot) = (n[i], n_dot[i], n_ddot[i]);
        let [q, n1, h] = stretch(kappa, inv_s_dot, n, n_dot);
        let n2 = (n_ddot - n1 * s_ddot) * inv_s_dot2;
        let inv_qh = 1.0 / (q * h);
        let (inv_q, inv_h) = (h * inv_qh, q * inv_qh);
        let tan_chi = n1 * inv_q;
        let cos_chi = q * inv_h;
        let sin_chi = n1 * inv_h;
        let cos2 = cos_chi * cos_chi;
        let kappa_path =
            ((n2 + (dkappa * n + kappa * n1) * tan_chi) * cos2 * inv_q + kappa) * cos_chi * inv_q;
        let v = s_dot * h;
        let q_dot = -(dkappa * s_dot * n + kappa * n_dot);
        let ax = (q * s_dot * (q_dot * s_dot + q * s_ddot) + n_dot * n_ddot) * (inv_h * inv_s_dot);
        let ay = kappa_path * v * v;
        let (sc, cc) = (sin_chi, cos_chi);
        let drag_decel = drag * v * v / mass;
        let vertical = G_MPS2 * cm * cp - (-rx * sc + ry * cc) * s_dot * v;
        q_out[i] = q;
        v_out[i] = v;
        sin_out[i] = sin_chi;
        cos_out[i] = cos_chi;
        kappa_out[i] = kappa_path;
        ax_out[i] = ax + drag_decel + G_MPS2 * (-sm * cc + cm * sp * sc);
        ay_out[i] = ay + G_MPS2 * (sm * sc + cm * sp * cc);
        load_out[i] = max(vertical / G_MPS2, MIN_LOAD_FACTOR);
    }
    LaneKinematics {
        q: q_out,
        v: v_out,
        sin_chi: sin_out,
        cos_chi: cos_out,
        kappa: kappa_out,
        ax: ax_out,
        ay: ay_out,
        load: load_out,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{ReferenceLine, kinematics as scalar_kinematics};
    use crate::rng::Rng;
    use crate::track::shipped;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// The select is libm's `fmax` to the bit on every target (NaNs and signed zeros included),
    /// and `max` is `f64::max` to the bit (on wasm32, where it is the select, that is the `fmax`
    /// `f64::max` calls). `f64::max` leaves the sign of max(+0, −0) open, so there `max` is
    /// compared by value.
    #[wasm_bindgen_test(unsupported = test)]
    fn max_is_f64_max_bit_for_bit() {
        let same = |x: f64, y: f64| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan());
        let values = [0.0, -0.0, 1e-300, -2.5, 3.0, 0.2, 1e300, f64::INFINITY, f64::NEG_INFINITY, f64::NAN];
        for &a in &values {
            for &b in &values {
                let (select, fmax) = (fmax_select(a, b), libm::fmax(a, b));
                assert!(same(select, fmax), "select({a}, {b}) = {select}, fmax {fmax}");
                let (got, want) = (max(a, b), a.max(b));
                if a == 0.0 && b == 0.0 {
                    assert_eq!(got, want);
                } else {
                    assert!(same(got, want), "max({a}, {b}): {got} vs {want}");
                }
            }
        }
    }

    /// The lane loop repeats the scalar formulas for vectorisation; they must agree to the bit,
    /// on a banked track so the apparent-acceleration terms are exercised too.
    #[wasm_bindgen_test(unsupported = test)]
    fn lanes_match_the_scalar_kinematics_bit_for_bit() {
        let track = shipped::shipped("banked_oval").unwrap().unwrap();
        let vehicle = Vehicle::ego_preset();
        let reference = ReferenceLine::for_track(&track, &vehicle).unwrap();
        let mut rng = Rng::new(3);
        for _ in 0..20 {
            let s0 = rng.uniform(0.0, reference.length());
            let lon =
                Polynomial::quartic(s0, rng.uniform(20.0, 80.0), rng.uniform(-10.0, 5.0), 50.0, 0.0, 3.0);
            let st = Station::new(&reference, &lon, rng.uniform(0.1, 3.0));
            let lat: Vec<Polynomial> = (0..LANES)
                .map(|_| {
                    Polynomial::quintic(
                        rng.uniform(-3.0, 3.0),
                        rng.uniform(-2.0, 2.0),
                        0.0,
                        rng.uniform(-4.0, 4.0),
                        0.0,
                        0.0,
                        3.0,
                    )
                })
                .collect();
            let lanes = kinematics(&st, &Coefficients::new(&lat).eval(st.t), &vehicle);
            for (i, p) in lat.iter().enumerate() {
                let state = p.eval(st.t);
                assert_eq!(Coefficients::new(&lat).eval(st.t).map(|l| l[i]), state);
                let k = scalar_kinematics(&st, state, &vehicle).unwrap();
                let got = [
                    lanes.v[i],
                    lanes.sin_chi[i],
                    lanes.cos_chi[i],
                    lanes.kappa[i],
                    lanes.ax[i],
                    lanes.ay[i],
                    lanes.load[i],
                ];
                let want = [k.v, k.chi[0], k.chi[1], k.kappa, k.apparent.ax, k.apparent.ay, k.apparent.load];
                assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "lane {i}: {got:?} vs {want:?}");
            }
        }
    }
}
