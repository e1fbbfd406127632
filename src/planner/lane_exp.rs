//! `libm::exp` for every lane of a [`Lanes`] array at once, bit for bit.
//!
//! libm's exp (FreeBSD's e_exp.c) is scalar with branches, so the proximity cost, which needs
//! one per candidate point and opponent, could not vectorise. Here its branches become selects
//! and its float-to-integer steps exact float tricks, so every lane does the same IEEE
//! operations in the same order as libm (no FMA) and gets the same bits, natively and in wasm.
//! Lanes outside the range where those tricks are exact (|x| ≥ 708, NaN) are recomputed with
//! libm itself.

use super::lanes::{LANES, Lanes};

// libm's constants, by their bits (as libm lists them).
const LN2HI: f64 = f64::from_bits(0x3fe62e42_fee00000);
const LN2LO: f64 = f64::from_bits(0x3dea39ef_35793c76);
const INVLN2: f64 = f64::from_bits(0x3ff71547_652b82fe);
const P1: f64 = f64::from_bits(0x3fc55555_5555553e);
const P2: f64 = f64::from_bits(0xbf66c16c_16bebd93);
const P3: f64 = f64::from_bits(0x3f11566a_af25de2c);
const P4: f64 = f64::from_bits(0xbebbbd41_c5d26bf1);
const P5: f64 = f64::from_bits(0x3e663769_72bea4d0);

/// libm compares the high word of |x|; for non-negative doubles the bit order is the numeric
/// order, so `high word > h` is `|x| ≥` the double whose high word is h + 1 and low word 0.
const fn above_high_word(h: u64) -> f64 {
    f64::from_bits((h + 1) << 32)
}

/// |x| > 0.5·ln 2: reduce by k = ±1 or more.
const REDUCE: f64 = above_high_word(0x3fd62e42);
/// |x| ≥ 1.5·ln 2: k = trunc(x/ln 2 ± 0.5).
const REDUCE_FAR: f64 = above_high_word(0x3ff0a2b2 - 1);
/// |x| > 2⁻²⁸ (below it exp(x) = 1 + x).
const NOT_TINY: f64 = above_high_word(0x3e300000);
/// Below this |x| the result and 2^k are normal numbers (k within [−1022, 1022]) and libm takes
/// none of its overflow or underflow paths.
const FAST_LIMIT: f64 = 708.0;
/// 1.5·2⁵²: adding and subtracting it rounds a double of magnitude below 2⁵¹ to an integer.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// 2⁵² + 1023: adding it to an integer k in [−1022, 1023] puts k + 1023 in the low mantissa bits.
const EXPONENT: f64 = 4_503_599_627_371_519.0;

/// `libm::exp` of every lane, bit-identical to it for every input.
#[inline(always)]
pub fn exp(x: &Lanes) -> Lanes {
    let mut out = [0.0; LANES];
    let mut rare = false;
    for i in 0..LANES {
        let x = x[i];
        let ax = x.abs();
        rare |= ax.is_nan() | (ax >= FAST_LIMIT);
        let negative = x < 0.0;
        // k = (INVLN2·x ± 0.5) as i32, truncated toward zero, done in floats.
        let v = INVLN2 * x + if negative { -0.5 } else { 0.5 };
        let nearest = (v + ROUND) - ROUND;
        let far_k = if v >= 0.0 {
            if nearest > v { nearest - 1.0 } else { nearest }
        } else if nearest < v {
            nearest + 1.0
        } else {
            nearest
        };
        let near_k = if negative { -1.0 } else { 1.0 };
        let reduce = ax >= REDUCE;
        let k = if ax >= REDUCE_FAR {
            far_k
        } else if reduce {
            near_k
        } else {
            0.0
        };
        let hi = if reduce { x - k * LN2HI } else { x };
        let lo = if reduce { k * LN2LO } else { 0.0 };
        let r = if reduce { hi - lo } else { x };
        let xx = r * r;
        let c = r - xx * (P1 + xx * (P2 + xx * (P3 + xx * (P4 + xx * P5))));
        let y = 1.0 + (r * c / (2.0 - c) - lo + hi);
        // scalbn(y, k) for k in range is exactly y·2^k; k = 0 multiplies by 1.
        let scale = f64::from_bits((k + EXPONENT).to_bits() << 52);
        out[i] = if ax >= NOT_TINY { y * scale } else { 1.0 + x };
    }
    if rare {
        for (o, &x) in out.iter_mut().zip(x) {
            if x.is_nan() || x.abs() >= FAST_LIMIT {
                *o = libm::exp(x);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn check(values: &[f64]) {
        for chunk in values.chunks(LANES) {
            let mut lanes = [0.0; LANES];
            lanes[..chunk.len()].copy_from_slice(chunk);
            let got = exp(&lanes);
            for (g, &x) in got.iter().zip(&lanes) {
                let want = libm::exp(x);
                assert!(
                    g.to_bits() == want.to_bits() || (g.is_nan() && want.is_nan()),
                    "exp({x:e}) = {g:e}, libm {want:e}"
                );
            }
        }
    }

    /// Every branch of libm's exp and both sides of every threshold give libm's bits.
    #[wasm_bindgen_test(unsupported = test)]
    fn lanes_match_libm_exp_bit_for_bit() {
        let mut values = vec![0.0, -0.0, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, f64::MIN_POSITIVE];
        for edge in [REDUCE, REDUCE_FAR, NOT_TINY, FAST_LIMIT, 708.396_418_532_264_1, 709.78, 745.13] {
            for x in [edge, edge.next_down(), edge.next_up()] {
                values.extend([x, -x]);
            }
        }
        let mut rng = Rng::new(11);
        for _ in 0..20_000 {
            values.push(rng.uniform(-50.0, 1.0));
            values.push(rng.uniform(-750.0, 750.0));
            values.push(rng.uniform(-1.2, 1.2));
            values.push(rng.uniform(-1e-7, 1e-7));
        }
        // Points where x/ln 2 ± 0.5 lands on or next to an integer: the truncation's edges.
        for k in -1030..=1030 {
            let x = (f64::from(k) - 0.5) / INVLN2;
            values.extend([x, x.next_down(), x.next_up()]);
        }
        check(&values);
    }
}
