//! Car footprints as oriented rectangles: where a car is, whether two overlap (separating axes),
//! and whether one is outside the track.

use glam::DVec2;

use crate::planner::{FrenetState, ReferenceLine};

/// A car's footprint: an oriented rectangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    /// Centre, m.
    pub centre: DVec2,
    /// Unit vector along the car's heading.
    pub forward: DVec2,
    /// Half length, m.
    pub half_length: f64,
    /// Half width, m.
    pub half_width: f64,
}

impl Footprint {
    /// The footprint of a `length` × `width` (m) car in Frenet `state` on `reference`: centre at
    /// (s, n), heading the line's turned by χ, tan χ = ṅ / ((1 − κn)·ṡ).
    pub fn of(reference: &ReferenceLine, state: &FrenetState, length: f64, width: f64) -> Footprint {
        let p = reference.line().at(state.s);
        let normal = p.normal();
        let chi = heading_to_line(p.kappa, state);
        Footprint {
            centre: p.pos + normal * state.n,
            forward: p.tangent * chi.x + normal * chi.y,
            half_length: 0.5 * length,
            half_width: 0.5 * width,
        }
    }

    /// Unit vector to the car's left.
    pub fn left(&self) -> DVec2 {
        self.forward.perp()
    }

    /// The four corners, m.
    pub fn corners(&self) -> [DVec2; 4] {
        let (f, l) = (self.forward * self.half_length, self.left() * self.half_width);
        [self.centre + f + l, self.centre + f - l, self.centre - f - l, self.centre - f + l]
    }

    /// Half the rectangle's extent along unit `axis`, m.
    fn reach_along(&self, axis: DVec2) -> f64 {
        self.half_length * self.forward.dot(axis).abs() + self.half_width * self.left().dot(axis).abs()
    }

    /// Whether the two rectangles overlap (touching counts as overlap): separating-axis test
    /// on the four edge normals.
    pub fn overlaps(&self, other: &Footprint) -> bool {
        let d = other.centre - self.centre;
        [self.forward, self.left(), other.forward, other.left()]
            .iter()
            .all(|&axis| d.dot(axis).abs() <= self.reach_along(axis) + other.reach_along(axis))
    }

    /// Radius of the circle around the centre that holds the rectangle, m.
    pub fn radius(&self) -> f64 {
        libm::hypot(self.half_length, self.half_width)
    }
}

/// How far the footprint of a car in `state` (Frenet) reaches beyond the track edges, m (0 when
/// inside): its corners' lateral offsets, n ± ½L·sin χ ± ½W·cos χ, against the room at s.
pub fn off_track_excess(reference: &ReferenceLine, state: &FrenetState, length: f64, width: f64) -> f64 {
    let road = reference.road(state.s);
    let chi = heading_to_line(reference.line().at(state.s).kappa, state);
    let reach = 0.5 * length * chi.y.abs() + 0.5 * width * chi.x.abs();
    ((state.n + reach) - road.w_left).max(-road.w_right - (state.n - reach)).max(0.0)
}

/// (cos χ, sin χ) of the heading χ relative to the reference line (curvature `kappa`, 1/m) of a
/// car in `state`: tan χ = ṅ / ((1 − κn)·ṡ); straight along the line when it is not moving.
fn heading_to_line(kappa: f64, state: &FrenetState) -> DVec2 {
    let q = 1.0 - kappa * state.n;
    DVec2::new(q * state.s_dot, state.n_dot).try_normalize().unwrap_or(DVec2::X)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn car(x: f64, y: f64, heading: f64) -> Footprint {
        Footprint {
            centre: DVec2::new(x, y),
            forward: DVec2::new(libm::cos(heading), libm::sin(heading)),
            half_length: 2.45,
            half_width: 0.965,
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn rectangles_just_touching_overlap_and_just_apart_do_not() {
        let a = car(0.0, 0.0, 0.0);
        // Nose to tail: 4.9 m apart touches, 1 mm more does not.
        assert!(a.overlaps(&car(4.9, 0.0, 0.0)));
        assert!(!a.overlaps(&car(4.901, 0.0, 0.0)));
        // Side by side: 1.93 m apart touches.
        assert!(a.overlaps(&car(0.0, 1.93, 0.0)));
        assert!(!a.overlaps(&car(0.0, 1.931, 0.0)));
        // A car turned 90° with its nose at a's flank: half width + half length apart.
        assert!(a.overlaps(&car(0.0, 0.965 + 2.45, std::f64::consts::FRAC_PI_2)));
        assert!(!a.overlaps(&car(0.0, 0.965 + 2.45 + 1e-3, std::f64::consts::FRAC_PI_2)));
        // b turned −45° off a's front-left corner: the bounding circles overlap but the
        // rectangles do not (the separating axis is b's side normal).
        let b = car(4.2, 2.6, -std::f64::consts::FRAC_PI_4);
        assert!(a.centre.distance(b.centre) < a.radius() + b.radius());
        assert!(!a.overlaps(&b));
        assert!(a.overlaps(&car(3.0, 1.5, -std::f64::consts::FRAC_PI_4)));
        assert_eq!(a.overlaps(&b), b.overlaps(&a));
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn corners_span_the_rectangle() {
        let c = car(10.0, -3.0, 0.3).corners();
        assert!((c[0].distance(c[1]) - 1.93).abs() < 1e-12);
        assert!((c[1].distance(c[2]) - 4.9).abs() < 1e-12);
        let centre = (c[0] + c[1] + c[2] + c[3]) / 4.0;
        assert!(centre.distance(DVec2::new(10.0, -3.0)) < 1e-12);
    }
}
