//! The per-point arithmetic of [`super::evaluate`] for up to [`LANES`] lateral candidates at
//! once, as fixed-size arrays of f32 with one straight-line loop per stage: LLVM turns each loop
//! into SIMD (AVX2 or AVX-512 natively where present, simd128 on wasm32). f32 lanes do twice the
//! work per instruction of f64 ones; a trajectory point needs nothing like f64's precision (its
//! offsets are good to a few µm, its accelerations to 1e-7 relative; the track check keeps 2 cm
//! of slack). Every lane does the same IEEE operations in the same order on every target (no FMA;
//! square roots and divisions are exactly rounded), so results are bit-identical across targets.
//! The reference-line stations, the polynomials and the positions drawn stay f64.

use super::Polynomial;
use super::evaluate::StationLanes;
use crate::dynamics::MIN_LOAD_FACTOR;
use crate::vehicle::{G_MPS2, Vehicle};

/// Lateral candidates evaluated together: a group's 15 fit one chunk (16 or 17 take two). In
/// f32 sixteen lanes fill one AVX-512 register and four simd128 ones, and halve the per-chunk
/// work (station values, checks, branches) against eight; with f64 lanes eight had beaten
/// sixteen (session 4). The lanes do the same operations whatever the width, so a plan's
/// candidates are bit-identical with any width.
pub const LANES: usize = 16;

/// The lanes' number type.
pub type F = f32;

/// One value per lane.
pub type Lanes = [F; LANES];

/// The array of `f(i)` for every lane i. `std::array::from_fn` is not always inlined at 16
/// lanes, and a call inside the group loop, compiled for wider registers than its callee, costs
/// more than the arithmetic it holds.
#[inline(always)]
pub fn each<T: Copy + Default>(f: impl Fn(usize) -> T) -> [T; LANES] {
    let mut out = [T::default(); LANES];
    for (i, o) in out.iter_mut().enumerate() {
        *o = f(i);
    }
    out
}

/// Whether `f(i)` holds for any lane i, testing every lane (no early exit), so the tests
/// vectorise into one compare and mask test instead of a chain of scalar compares and branches.
#[inline(always)]
pub fn any(f: impl Fn(usize) -> bool) -> bool {
    (0..LANES).fold(false, |found, i| found | f(i))
}

/// The larger of `a` and `b` (`b` if either is NaN) as a compare and a select, which vectorise
/// on every target (on wasm32 `f32::max` is a call).
#[inline(always)]
pub fn max(a: F, b: F) -> F {
    if a > b { a } else { b }
}

/// All ones where `b` holds, else 0: a mask for [`select`], as wide as the f32 lanes.
#[inline(always)]
pub fn mask(b: bool) -> u32 {
    0u32.wrapping_sub(u32::from(b))
}

/// `a` where `mask` is all ones, `b` where it is 0 (no other masks), as bitwise operations:
/// LLVM vectorises them on every target, where a plain `if` can stay a scalar branch per lane.
#[inline(always)]
pub fn select(mask: u32, a: F, b: F) -> F {
    F::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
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
                row[i] = ci as F;
            }
        }
        Coefficients { c }
    }

    /// n of every lane at `t`, the same bits as the first of [`Coefficients::eval`].
    #[inline(always)]
    pub fn value(&self, t: F) -> Lanes {
        let [c0, c1, c2, c3, c4, c5] = &self.c;
        each(|i| c0[i] + t * (c1[i] + t * (c2[i] + t * (c3[i] + t * (c4[i] + t * c5[i])))))
    }

    /// ṅ of every lane at `t`, the same bits as the second of [`Coefficients::eval`].
    #[inline(always)]
    pub fn rate(&self, t: F) -> Lanes {
        let [_, c1, c2, c3, c4, c5] = &self.c;
        each(|i| c1[i] + t * (2.0 * c2[i] + t * (3.0 * c3[i] + t * (4.0 * c4[i] + t * 5.0 * c5[i]))))
    }

    /// n, ṅ, n̈ of every lane at `t`, as [`Polynomial::eval`] computes them (in f32).
    #[inline(always)]
    pub fn eval(&self, t: F) -> [Lanes; 3] {
        let [_, _, c2, c3, c4, c5] = &self.c;
        let a = each(|i| 2.0 * c2[i] + t * (6.0 * c3[i] + t * (12.0 * c4[i] + t * 20.0 * c5[i])));
        [self.value(t), self.rate(t), a]
    }
}

/// q = 1 − κn, n' = ṅ/ṡ and the path's stretch h = √(q² + n'²) over the reference (speed is
/// ṡ·h), from the reference curvature `kappa` (1/m), 1/ṡ `inv_s_dot` (s/m), n (m) and ṅ (m/s).
/// One function for [`kinematics`] and the planner's speed-only pass, which must agree to the bit.
#[inline(always)]
pub fn stretch(kappa: F, inv_s_dot: F, n: F, n_dot: F) -> [F; 3] {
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
/// of [`crate::dynamics::apparent`] for every lane at the station `l`, in f32 (meaningless where q ≤ 0 or
/// ṡ ≤ 0, which the caller tests).
#[inline(always)]
pub fn kinematics(l: &StationLanes, lat: &[Lanes; 3], vehicle: &Vehicle) -> LaneKinematics {
    let [n, n_dot, n_ddot] = lat;
    let (s_dot, s_ddot, kappa, dkappa) = (l.s_dot, l.s_ddot, l.kappa, l.dkappa);
    let (inv_s_dot, inv_s_dot2) = (l.inv_s_dot, l.inv_s_dot2);
    let [sm, cm, sp, cp] = l.trig;
    let [rx, ry] = l.rates;
    let (drag, mass) = (vehicle.drag_coeff_kg_per_m as F, vehicle.mass_kg as F);
    let g = G_MPS2 as F;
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
        let vertical = g * cm * cp - (-rx * sc + ry * cc) * s_dot * v;
        q_out[i] = q;
        v_out[i] = v;
        sin_out[i] = sin_chi;
        cos_out[i] = cos_chi;
        kappa_out[i] = kappa_path;
        ax_out[i] = ax + drag_decel + g * (-sm * cc + cm * sp * sc);
        ay_out[i] = ay + g * (sm * sc + cm * sp * cc);
        load_out[i] = max(vertical / g, MIN_LOAD_FACTOR as F);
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
    use crate::planner::{ReferenceLine, Station, kinematics as scalar_kinematics};
    use crate::rng::Rng;
    use crate::track::shipped;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// `max` is the larger of two numbers, and the second where either is NaN.
    #[wasm_bindgen_test(unsupported = test)]
    fn max_takes_the_larger_and_the_second_on_nan() {
        let values = [0.0, 1e-30, -2.5, 3.0, 0.2, 1e30, F::INFINITY, F::NEG_INFINITY];
        for &a in &values {
            for &b in &values {
                assert_eq!(max(a, b), a.max(b), "max({a}, {b})");
            }
            assert!(max(a, F::NAN).is_nan());
            assert_eq!(max(F::NAN, a), a);
        }
    }

    /// The f32 lanes agree with the f64 scalar formulas to f32 precision, on a banked track so
    /// the apparent-acceleration terms are exercised too: each quantity within 2e-5 of the
    /// scalar value relative to its scale (n and ṅ within a few µm, µm/s).
    #[wasm_bindgen_test(unsupported = test)]
    fn lanes_match_the_scalar_kinematics_to_f32_precision() {
        let track = shipped::shipped("banked_oval").unwrap().unwrap();
        let vehicle = Vehicle::ego_preset();
        let reference = ReferenceLine::for_track(&track, &vehicle).unwrap();
        let mut rng = Rng::new(3);
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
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
            let state_lanes = Coefficients::new(&lat).eval(st.t as F);
            let lanes = kinematics(&st.lanes, &state_lanes, &vehicle);
            for (i, p) in lat.iter().enumerate() {
                let state = p.eval(st.t);
                let k = scalar_kinematics(&st, state, &vehicle).unwrap();
                let got = [
                    state_lanes[0][i],
                    state_lanes[1][i],
                    state_lanes[2][i],
                    lanes.v[i],
                    lanes.sin_chi[i],
                    lanes.cos_chi[i],
                    lanes.kappa[i],
                    lanes.ax[i],
                    lanes.ay[i],
                    lanes.load[i],
                ];
                let want = [
                    state[0],
                    state[1],
                    state[2],
                    k.v,
                    k.chi[0],
                    k.chi[1],
                    k.kappa,
                    k.apparent.ax,
                    k.apparent.ay,
                    k.apparent.load,
                ];
                // Scales: m, m/s, m/s², m/s, 1, 1, 1/m (a 100 m radius), m/s² (three times).
                let scale = [10.0, 10.0, 10.0, 80.0, 1.0, 1.0, 0.01, 10.0, 10.0, 1.0];
                for j in 0..got.len() {
                    let error = (f64::from(got[j]) - want[j]).abs() / scale[j];
                    assert!(error < 2e-5, "lane {i}, quantity {j}: {} vs {}", got[j], want[j]);
                    worst = worst.max(error);
                }
            }
        }
        // And not exactly the f64 values: the lanes do compute in f32.
        assert!(worst > 1e-9, "worst relative error {worst:e}");
    }
}
