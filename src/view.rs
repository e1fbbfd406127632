//! The mapping from world metres to canvas pixels used by the page's renderer.

use glam::DVec2;

use crate::geometry::Bounds;

/// Uniform scale plus offset, with y flipped (world y up, canvas y down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewTransform {
    /// Pixels per metre.
    pub scale: f64,
    /// Canvas pixel position of the world origin.
    pub origin_px: DVec2,
}

impl ViewTransform {
    /// The transform that shows all of `world` centred in a `size_px` canvas, keeping
    /// `margin_px` free on every side. A degenerate canvas gets scale 1.
    pub fn fit(world: Bounds, size_px: DVec2, margin_px: f64) -> ViewTransform {
        let room = (size_px - DVec2::splat(2.0 * margin_px)).max(DVec2::splat(1.0));
        let extent = world.size().max(DVec2::splat(1e-9));
        let scale = (room.x / extent.x).min(room.y / extent.y);
        let scale = if scale.is_finite() && scale > 0.0 { scale } else { 1.0 };
        let c = world.center();
        let origin_px = DVec2::new(size_px.x * 0.5 - c.x * scale, size_px.y * 0.5 + c.y * scale);
        ViewTransform { scale, origin_px }
    }

    /// Canvas pixel position of world point `p` (m).
    pub fn to_px(&self, p: DVec2) -> DVec2 {
        DVec2::new(self.origin_px.x + p.x * self.scale, self.origin_px.y - p.y * self.scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn fit_centres_and_keeps_margin() {
        let world = Bounds { min: DVec2::new(-100.0, -50.0), max: DVec2::new(100.0, 50.0) };
        let view = ViewTransform::fit(world, DVec2::new(440.0, 400.0), 20.0);
        assert_eq!(view.scale, 2.0); // 400 px of room across 200 m
        assert_eq!(view.to_px(DVec2::new(-100.0, 50.0)), DVec2::new(20.0, 100.0));
        assert_eq!(view.to_px(DVec2::new(100.0, -50.0)), DVec2::new(420.0, 300.0));
    }
}
