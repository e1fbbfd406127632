//! The smoothed 3D track CSV (Perantoni–Limebeer road model, every 2 m of arc length, the last
//! row repeating the first): `s_m, x_m, y_m, z_m, theta_rad, mu_rad, phi_rad, dtheta_radpm,
//! dmu_radpm, dphi_radpm, w_tr_right_m (signed, negative), w_tr_left_m, omega_x_radpm,
//! omega_y_radpm, omega_z_radpm`.
//!
//! Only position, elevation, pitch `mu`, banking `phi` and the two edge positions are read; the
//! project derives headings, curvature and angular rates from its own spline so that every
//! format goes through the same geometry.

use super::columns;
use super::error::TrackError;
use super::{RowPlace, Track, TrackRow};

/// The header of the format, in file order.
pub const COLUMNS: [&str; 15] = [
    "s_m",
    "x_m",
    "y_m",
    "z_m",
    "theta_rad",
    "mu_rad",
    "phi_rad",
    "dtheta_radpm",
    "dmu_radpm",
    "dphi_radpm",
    "w_tr_right_m",
    "w_tr_left_m",
    "omega_x_radpm",
    "omega_y_radpm",
    "omega_z_radpm",
];

/// Whether `first_line` is this format's header.
pub fn is_header(first_line: &str) -> bool {
    let cells: Vec<&str> = first_line.trim_start_matches('#').split(',').map(str::trim).collect();
    cells.first() == Some(&"s_m") && cells.contains(&"omega_z_radpm")
}

/// Parses smoothed 3D CSV text. `file` labels errors; `name` becomes the track name.
pub fn parse(file: &str, name: &str, text: &str) -> Result<Track, TrackError> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or_else(|| TrackError::file(file, "is empty"))?;
    let names: Vec<&str> = header.trim_start_matches('#').split(',').map(str::trim).collect();
    if names != COLUMNS {
        return Err(TrackError::line(
            file,
            1,
            None,
            format!("header is `{}`, expected `{}`", names.join(","), COLUMNS.join(",")),
        ));
    }
    let mut rows = Vec::new();
    for (index, line) in lines {
        let line_no = index + 1;
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != COLUMNS.len() {
            return Err(TrackError::line(
                file,
                line_no,
                None,
                format!("expected {} columns, found {}", COLUMNS.len(), cells.len()),
            ));
        }
        let mut values = [0.0; 15];
        for (k, cell) in cells.iter().enumerate() {
            let v: f64 = cell.parse().map_err(|_| {
                TrackError::line(file, line_no, Some(COLUMNS[k]), format!("value `{cell}` is not a number"))
            })?;
            if !v.is_finite() {
                return Err(TrackError::line(
                    file,
                    line_no,
                    Some(COLUMNS[k]),
                    format!("value {v} is not finite"),
                ));
            }
            values[k] = v;
        }
        // The right edge is a signed lateral position (negative); the project stores distances.
        let (right, left) = (-values[10], values[11]);
        for (column, width) in [("w_tr_right_m", right), ("w_tr_left_m", left)] {
            if width <= 0.0 {
                return Err(TrackError::line(
                    file,
                    line_no,
                    Some(column),
                    format!("edge at {width} m leaves the centreline on the wrong side"),
                ));
            }
        }
        let mut row = TrackRow::new(RowPlace::Line(line_no));
        for (column, v) in [
            (columns::X, values[1]),
            (columns::Y, values[2]),
            (columns::W_RIGHT, right),
            (columns::W_LEFT, left),
            (columns::Z, values[3]),
            (columns::PITCH, values[5]),
            (columns::BANK, values[6]),
        ] {
            columns::check_value(column, v)
                .map_err(|why| TrackError::line(file, line_no, Some(column), why))?;
            row.set(column, v);
        }
        rows.push(row);
    }
    Track::from_rows(file, name, "smoothed 3D track CSV", rows)
}
