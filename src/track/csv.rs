//! The racetrack-database CSV format: `# x_m,y_m,w_tr_right_m,w_tr_left_m`, one centreline
//! point a line, a closed loop stored open, in the driving direction. The optional 3D columns
//! `z_m`, `pitch_rad`, `bank_rad` may follow in the header.

use super::columns::{self, REQUIRED};
use super::error::TrackError;
use super::{RowPlace, Track, TrackRow};

/// Parses racetrack-database CSV text. `file` labels errors; `name` becomes the track name.
pub fn parse(file: &str, name: &str, text: &str) -> Result<Track, TrackError> {
    let mut header: Option<Vec<String>> = None;
    let mut rows = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(comment) = line.strip_prefix('#') {
            // Only a comment before the first data row can be the header.
            if header.is_none() && rows.is_empty() && comment.contains(columns::X) {
                let names: Vec<String> = comment.split(',').map(|c| c.trim().to_owned()).collect();
                columns::check_list(&names)
                    .map_err(|(column, why)| TrackError::line(file, line_no, Some(&column), why))?;
                header = Some(names);
            }
            continue;
        }
        let names: Vec<String> = match &header {
            Some(h) => h.clone(),
            None => REQUIRED.iter().map(|s| (*s).to_owned()).collect(),
        };
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            let detail = match names.get(cells.len()) {
                Some(missing) => format!(" (missing {missing})"),
                None => format!(" (extra value `{}`)", cells[names.len()]),
            };
            return Err(TrackError::line(
                file,
                line_no,
                None,
                format!("expected {} columns, found {}{detail}", names.len(), cells.len()),
            ));
        }
        let mut row = TrackRow::new(RowPlace::Line(line_no));
        for (cell, column) in cells.iter().zip(&names) {
            let value: f64 = cell.parse().map_err(|_| {
                TrackError::line(file, line_no, Some(column), format!("value `{cell}` is not a number"))
            })?;
            columns::check_value(column, value)
                .map_err(|why| TrackError::line(file, line_no, Some(column), why))?;
            row.set(column, value);
        }
        rows.push(row);
    }
    Track::from_rows(file, name, "racetrack-database CSV", rows)
}
