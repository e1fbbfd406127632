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

/// Smallest and largest zoom a user can set.
pub const ZOOM_RANGE: (f64, f64) = (0.25, 40.0);

/// The user's zoom and pan on top of the fitted view (wheel and drag on the page).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Magnification about the canvas centre, within [`ZOOM_RANGE`].
    pub zoom: f64,
    /// Shift after zooming, device px.
    pub pan_px: DVec2,
}

impl Default for Camera {
    fn default() -> Camera {
        Camera { zoom: 1.0, pan_px: DVec2::ZERO }
    }
}

impl Camera {
    /// `fitted` (for a `size_px` canvas) as this camera shows it: a fitted pixel q goes to
    /// zoom·(q − centre) + centre + pan.
    pub fn apply(&self, fitted: ViewTransform, size_px: DVec2) -> ViewTransform {
        let centre = 0.5 * size_px;
        ViewTransform {
            scale: fitted.scale * self.zoom,
            origin_px: self.zoom * (fitted.origin_px - centre) + centre + self.pan_px,
        }
    }

    /// Zooms by `factor` keeping the world point under canvas point `at_px` where it is (the
    /// zoom stays within [`ZOOM_RANGE`]; non-finite or non-positive factors change nothing).
    pub fn zoom_at(&mut self, at_px: DVec2, factor: f64, size_px: DVec2) {
        if !(factor.is_finite() && factor > 0.0 && at_px.is_finite()) {
            return;
        }
        let zoom = (self.zoom * factor).clamp(ZOOM_RANGE.0, ZOOM_RANGE.1);
        let f = zoom / self.zoom;
        let from_centre = at_px - 0.5 * size_px;
        self.pan_px = (1.0 - f) * from_centre + f * self.pan_px;
        self.zoom = zoom;
    }

    /// Moves the view by `delta_px` device px (a drag); non-finite moves change nothing.
    pub fn pan_by(&mut self, delta_px: DVec2) {
        if delta_px.is_finite() {
            self.pan_px += delta_px;
        }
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

    #[wasm_bindgen_test(unsupported = test)]
    fn zooming_keeps_the_point_under_the_pointer_and_panning_moves_by_the_drag() {
        let world = Bounds { min: DVec2::new(-100.0, -50.0), max: DVec2::new(100.0, 50.0) };
        let size = DVec2::new(440.0, 400.0);
        let fitted = ViewTransform::fit(world, size, 20.0);
        let mut camera = Camera::default();
        assert_eq!(camera.apply(fitted, size), fitted);
        let at = DVec2::new(100.0, 300.0);
        let under = DVec2::new(
            (at.x - fitted.origin_px.x) / fitted.scale,
            (fitted.origin_px.y - at.y) / fitted.scale,
        );
        camera.zoom_at(at, 3.0, size);
        let view = camera.apply(fitted, size);
        assert_eq!(view.scale, 6.0);
        assert!((view.to_px(under) - at).length() < 1e-9, "{:?}", view.to_px(under));
        camera.pan_by(DVec2::new(12.0, -5.0));
        assert!((camera.apply(fitted, size).to_px(under) - at - DVec2::new(12.0, -5.0)).length() < 1e-9);
        // Clamped: a huge factor stops at the largest zoom, and bad input changes nothing.
        camera.zoom_at(at, 1e9, size);
        assert_eq!(camera.zoom, ZOOM_RANGE.1);
        let before = camera;
        camera.zoom_at(at, f64::NAN, size);
        camera.zoom_at(at, -2.0, size);
        camera.pan_by(DVec2::new(f64::INFINITY, 0.0));
        assert_eq!(camera, before);
    }
}
