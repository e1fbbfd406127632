//! Wheel zoom and drag pan of the page's view (see [`crate::view::Camera`]).

use glam::DVec2;
use wasm_bindgen::prelude::*;

use super::Sandbox;
use crate::view::Camera;

#[wasm_bindgen]
impl Sandbox {
    /// Zooms the view by `factor` about CSS point (`x`, `y`), keeping what is under it in place.
    #[wasm_bindgen(js_name = zoomAt)]
    pub fn zoom_at(&mut self, x: f64, y: f64, factor: f64) {
        let at = DVec2::new(x, y) * self.device_pixel_ratio;
        let size = self.size_px();
        self.camera.zoom_at(at, factor, size);
    }

    /// Moves the view by (`dx`, `dy`) CSS px, as a drag does.
    #[wasm_bindgen(js_name = panBy)]
    pub fn pan_by(&mut self, dx: f64, dy: f64) {
        self.camera.pan_by(DVec2::new(dx, dy) * self.device_pixel_ratio);
    }

    /// Back to the fitted view (the whole track, or around the car when following).
    #[wasm_bindgen(js_name = resetCamera)]
    pub fn reset_camera(&mut self) {
        self.camera = Camera::default();
    }

    /// `[zoom, pan_x, pan_y]` of the view (pan in CSS px).
    pub fn camera(&self) -> Vec<f64> {
        let pan = self.camera.pan_px / self.device_pixel_ratio;
        vec![self.camera.zoom, pan.x, pan.y]
    }
}
