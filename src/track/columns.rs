//! Column names and per-value checks shared by every track file format.

/// Centreline x coordinate, m.
pub const X: &str = "x_m";
/// Centreline y coordinate, m.
pub const Y: &str = "y_m";
/// Distance from the centreline to the right edge along the normal, m (positive).
pub const W_RIGHT: &str = "w_tr_right_m";
/// Distance from the centreline to the left edge along the normal, m (positive).
pub const W_LEFT: &str = "w_tr_left_m";

/// The columns every 2D track row carries, in file order.
pub const REQUIRED: [&str; 4] = [X, Y, W_RIGHT, W_LEFT];

/// Fewest distinct centreline points a track may have.
pub const MIN_POINTS: usize = 4;

/// Checks one numeric value of `column`; returns the reason it is rejected.
pub fn check_value(column: &str, value: f64) -> Result<(), String> {
    if !value.is_finite() {
        return Err(format!("value {value} is not a finite number"));
    }
    if (column == W_RIGHT || column == W_LEFT) && value <= 0.0 {
        return Err(format!("width {value} must be greater than zero"));
    }
    Ok(())
}
