//! Minimum-curvature raceline (work in progress).
