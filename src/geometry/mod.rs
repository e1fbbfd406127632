//! Plane geometry on f64: closed polylines, periodic splines and smooth arc-length
//! parameterised loops with Frenet ↔ Cartesian conversion.
//!
//! Everything here is in metres and radians. Only `libm` is used for transcendental
//! functions so that native and wasm builds give bit-identical numbers.

mod bounds;
mod closed_polyline;
mod cyclic_tridiagonal;
mod periodic_linear;
mod periodic_spline;
mod smooth_loop;

pub use bounds::Bounds;
pub use closed_polyline::ClosedPolyline;
pub use periodic_linear::PeriodicLinear;
pub use periodic_spline::{PeriodicSpline, SplinePoint};
pub use smooth_loop::{Frenet, LinePoint, SmoothLoop};

/// `x % y` (fmod), the same bits for every input: IEEE's remainder of an |x| below |y| is x
/// itself, so most calls (an arc length already within the lap) skip the division loop, which
/// on wasm32 is a software routine.
#[inline]
pub fn fmod(x: f64, y: f64) -> f64 {
    if x.abs() < y.abs() { x } else { x % y }
}

#[cfg(test)]
mod tests {
    use super::fmod;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// The shortcut must give `%`'s bits for every kind of input, signed zeros and NaNs too.
    #[wasm_bindgen_test(unsupported = test)]
    fn fmod_matches_the_remainder_operator_bit_for_bit() {
        let values = [
            0.0,
            -0.0,
            1e-300,
            -2.5,
            3.0,
            5508.12,
            -5508.12,
            5_508.120_000_1,
            11016.3,
            -20000.7,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for &x in &values {
            for &y in &values {
                let (got, want) = (fmod(x, y), x % y);
                assert!(
                    got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                    "{x} % {y}: {got} vs {want}"
                );
            }
        }
    }
}
