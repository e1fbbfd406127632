//! Plane geometry on f64: closed polylines with arc length, normals and bounding boxes.
//!
//! Everything here is in metres and radians. Only `libm` is used for transcendental
//! functions so that native and wasm builds give bit-identical numbers.

mod bounds;
mod closed_polyline;

pub use bounds::Bounds;
pub use closed_polyline::ClosedPolyline;
