//! Column names and per-value checks shared by every track file format.

/// Centreline x coordinate, m.
pub const X: &str = "x_m";
/// Centreline y coordinate, m.
pub const Y: &str = "y_m";
/// Distance from the centreline to the right edge along the normal, m (positive).
pub const W_RIGHT: &str = "w_tr_right_m";
/// Distance from the centreline to the left edge along the normal, m (positive).
pub const W_LEFT: &str = "w_tr_left_m";
/// Elevation of the centreline, m (optional; 0 when absent).
pub const Z: &str = "z_m";
/// Pitch (slope) of the road, rad, positive when the road goes downhill (optional).
pub const PITCH: &str = "pitch_rad";
/// Banking (roll) of the road, rad, positive when the left edge is higher (optional).
pub const BANK: &str = "bank_rad";

/// The columns every track row carries, in file order.
pub const REQUIRED: [&str; 4] = [X, Y, W_RIGHT, W_LEFT];
/// Every known column; a row's value for column `ALL[k]` is stored in slot `k`.
pub const ALL: [&str; 7] = [X, Y, W_RIGHT, W_LEFT, Z, PITCH, BANK];

/// Fewest distinct centreline points a track may have.
pub const MIN_POINTS: usize = 4;
/// Steepest pitch or banking accepted, rad (45°: no race track comes close).
pub const MAX_ANGLE_RAD: f64 = core::f64::consts::FRAC_PI_4;
/// Largest magnitude of a coordinate, elevation or width accepted, m: beyond any map projection
/// of the Earth (UTM northings reach 10^7 m), and small enough that every distance and product
/// the geometry forms from them stays finite.
pub const MAX_LENGTH_M: f64 = 1e8;
/// Longest centreline accepted (through its points, closed), m: above every circuit (the
/// Nordschleife with the GP track is 25.4 km, the Snaefell Mountain Course 60.7 km), and the
/// loaders' time and memory grow with it (the smooth line is resampled every metre).
pub const MAX_LAP_M: f64 = 100_000.0;

/// Slot of `column` in a row, if it is a known column.
pub fn slot(column: &str) -> Option<usize> {
    ALL.iter().position(|c| *c == column)
}

/// Checks one numeric value of `column`; returns the reason it is rejected.
pub fn check_value(column: &str, value: f64) -> Result<(), String> {
    if !value.is_finite() {
        return Err(format!("value {value} is not a finite number"));
    }
    if (column == W_RIGHT || column == W_LEFT) && value <= 0.0 {
        return Err(format!("width {value} must be greater than zero"));
    }
    if (column == PITCH || column == BANK) && value.abs() > MAX_ANGLE_RAD {
        return Err(format!("angle {value} rad is steeper than 45°"));
    }
    if column != PITCH && column != BANK && value.abs() > MAX_LENGTH_M {
        return Err(format!("value {value} m is beyond ±{MAX_LENGTH_M:e} m"));
    }
    Ok(())
}

/// Checks a column list (a CSV header or a JSON `columns` field): every required column,
/// only known ones, none twice. Returns the problem and the column it concerns.
pub fn check_list(names: &[String]) -> Result<(), (String, String)> {
    for required in REQUIRED {
        if !names.iter().any(|n| n == required) {
            return Err((
                required.to_owned(),
                format!("the column {required} is missing (found: {})", names.join(",")),
            ));
        }
    }
    for (i, name) in names.iter().enumerate() {
        if slot(name).is_none() {
            return Err((name.clone(), format!("unknown column `{name}` (known: {})", ALL.join(","))));
        }
        if names[..i].contains(name) {
            return Err((name.clone(), format!("column `{name}` appears twice")));
        }
    }
    Ok(())
}
