//! e^x for every lane of a [`Lanes`] array at once, in f32, the same bits on every target.
//!
//! The proximity cost needs one exponential per candidate point and opponent; a library call
//! would keep that loop scalar. Here it is Cephes' `expf` as straight-line selects and float
//! tricks: x = k·ln 2 + r with |r| ≤ ½ln 2, e^r by a degree-7 polynomial (about 1 ulp), 2^k put
//! into the exponent bits. Only IEEE operations in a fixed order (no FMA), so natively and in
//! wasm every lane gets the same bits.

use super::lanes::{F, LANES, Lanes};

const LOG2E: F = std::f32::consts::LOG2_E;
/// ln 2 in two parts, the first with few enough bits that k·LN2_HI is exact for |k| ≤ 127.
const LN2_HI: F = 0.693_359_4;
const LN2_LO: F = -2.121_944_4e-4;
/// Cephes' minimax coefficients of (e^r − 1 − r)/r² − …, highest power first.
const P: [F; 6] = [1.987_569_1e-4, 1.398_199_9e-3, 8.333_452e-3, 4.166_579_6e-2, 1.666_666_5e-1, 0.5];
/// 1.5·2²³: adding it rounds a float of magnitude below 2²² to an integer k and leaves k in
/// the low mantissa bits.
const ROUND: F = 12_582_912.0;
/// Results stay normal f32 numbers in [e^LOW, e^HIGH]; arguments are clamped there.
const LOW: F = -87.0;
/// See [`LOW`].
const HIGH: F = 88.0;

/// e^x of every lane (x clamped to [−87, 88]; NaN gives NaN), within 2 ulp of the exact value.
#[inline(always)]
pub fn exp(x: &Lanes) -> Lanes {
    let mut out = [0.0; LANES];
    for i in 0..LANES {
        let x = x[i];
        let x = if x < LOW { LOW } else { x };
        let x = if x > HIGH { HIGH } else { x };
        let big = x * LOG2E + ROUND;
        let k = big - ROUND;
        let r = (x - k * LN2_HI) - k * LN2_LO;
        let rr = r * r;
        let poly = ((((P[0] * r + P[1]) * r + P[2]) * r + P[3]) * r + P[4]) * r + P[5];
        let y = poly * rr + r + 1.0;
        // 2^k: k + 127 shifted into the exponent field (k is in [−126, 127] after the clamp).
        let biased = big.to_bits().wrapping_sub(ROUND.to_bits()).wrapping_add(127);
        out[i] = y * F::from_bits(biased << 23);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn check(values: &[F]) -> f64 {
        let mut worst: f64 = 0.0;
        for chunk in values.chunks(LANES) {
            let mut lanes = [0.0; LANES];
            lanes[..chunk.len()].copy_from_slice(chunk);
            for (&got, &x) in exp(&lanes).iter().zip(&lanes) {
                let want = f64::from(x.clamp(LOW, HIGH)).exp();
                let ulps = (f64::from(got) - want).abs() / (want * f64::from(F::EPSILON));
                assert!(ulps <= 2.0, "exp({x:e}) = {got:e}, exact {want:e}: {ulps:.2} ulp");
                worst = worst.max(ulps);
            }
        }
        worst
    }

    /// Within 2 ulp of the exact exponential everywhere, at the reduction's edges (x/ln 2 on and
    /// next to half-integers) and at the clamps; NaN stays NaN.
    #[wasm_bindgen_test(unsupported = test)]
    fn lanes_are_within_two_ulp_of_exp() {
        let mut values = vec![0.0, -0.0, LOW, HIGH, -1000.0, 1000.0, F::INFINITY, F::NEG_INFINITY, 1e-30];
        let mut rng = Rng::new(11);
        for _ in 0..50_000 {
            values.push(rng.uniform(-90.0, 90.0) as F);
            values.push(rng.uniform(-1.0, 1.0) as F);
            values.push(rng.uniform(-1e-6, 1e-6) as F);
        }
        for k in -126..=127 {
            let x = (k as F - 0.5) / LOG2E;
            values.extend([x, x.next_down(), x.next_up()]);
        }
        let worst = check(&values);
        assert!(worst > 0.01, "the f32 result is not exact either ({worst} ulp)");
        let nan = exp(&[F::NAN; LANES]);
        assert!(nan.iter().all(|v| v.is_nan()));
    }
}
