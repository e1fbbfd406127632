use glam::DVec2;

use super::Bounds;

/// A closed loop of points (the last point connects back to the first), with cumulative
/// arc length and unit tangents at the vertices.
///
/// This is the raw, piecewise-linear view of a track's reference line; the smooth spline
/// view is built on top of it.
#[derive(Clone, Debug)]
pub struct ClosedPolyline {
    points: Vec<DVec2>,
    /// `s[i]` is the arc length from point 0 to point i, m; `s[n]` is the loop length.
    s: Vec<f64>,
    tangents: Vec<DVec2>,
}

impl ClosedPolyline {
    /// Builds the loop. Callers guarantee at least 3 points and no two consecutive points
    /// (including last → first) at the same place; the track loaders check both.
    pub fn new(points: Vec<DVec2>) -> ClosedPolyline {
        let n = points.len();
        debug_assert!(n >= 3, "a closed polyline needs at least 3 points");
        let mut s = Vec::with_capacity(n + 1);
        s.push(0.0);
        for i in 0..n {
            let step = points[i].distance(points[(i + 1) % n]);
            s.push(s[i] + step);
        }
        // Central difference of the two neighbours: smooth at vertices and symmetric in the
        // driving direction, so left/right edges do not jitter on unevenly spaced input.
        let tangents =
            (0..n).map(|i| (points[(i + 1) % n] - points[(i + n - 1) % n]).normalize_or_zero()).collect();
        ClosedPolyline { points, s, tangents }
    }

    /// Number of distinct points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always false: a closed polyline has at least 3 points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The points, m.
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }

    /// Loop length including the closing segment, m.
    pub fn length(&self) -> f64 {
        self.s[self.points.len()]
    }

    /// Arc length at vertex `i` measured from vertex 0, m.
    pub fn s_at(&self, i: usize) -> f64 {
        self.s[i]
    }

    /// Unit tangent at vertex `i` in the driving direction.
    pub fn tangent(&self, i: usize) -> DVec2 {
        self.tangents[i]
    }

    /// Unit normal at vertex `i` pointing to the left of the driving direction.
    pub fn left_normal(&self, i: usize) -> DVec2 {
        self.tangents[i].perp()
    }

    /// Signed enclosed area (shoelace), m²; positive when the loop runs anticlockwise.
    pub fn signed_area(&self) -> f64 {
        let n = self.points.len();
        0.5 * (0..n).map(|i| self.points[i].perp_dot(self.points[(i + 1) % n])).sum::<f64>()
    }

    /// Bounding box of the points.
    pub fn bounds(&self) -> Bounds {
        Bounds::around(self.points.iter().copied()).expect("a closed polyline is never empty")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn square(side: f64) -> ClosedPolyline {
        ClosedPolyline::new(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(side, 0.0),
            DVec2::new(side, side),
            DVec2::new(0.0, side),
        ])
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn square_length_includes_closing_segment() {
        let sq = square(2.0);
        assert_eq!(sq.length(), 8.0);
        assert_eq!(sq.s_at(3), 6.0);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn anticlockwise_square_has_positive_area_and_inward_left_normal() {
        let sq = square(2.0);
        assert_eq!(sq.signed_area(), 4.0);
        // At the corner (2, 0) the left normal points into the square, towards (1, 1).
        let n = sq.left_normal(1);
        assert!((n - DVec2::new(-1.0, 1.0).normalize()).length() < 1e-12, "{n:?}");
    }
}
