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
