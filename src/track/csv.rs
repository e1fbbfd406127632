//! The racetrack-database CSV format: `# x_m,y_m,w_tr_right_m,w_tr_left_m`, one centreline
//! point a line, a closed loop stored open, in the driving direction.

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
                header = Some(parse_header(file, line_no, comment)?);
            }
            continue;
        }
        let names: Vec<String> = match &header {
            Some(h) => h.clone(),
            None => REQUIRED.iter().map(|s| (*s).to_owned()).collect(),
        };
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            let missing = names.get(cells.len()).map(|c| format!(" (missing {c})")).unwrap_or_default();
            return Err(TrackError::line(
                file,
                line_no,
                None,
                format!("expected {} columns, found {}{missing}", names.len(), cells.len()),
            ));
        }
        let mut row = [0.0; 4];
        for (cell, column) in cells.iter().zip(&names) {
            let value: f64 = cell.parse().map_err(|_| {
                TrackError::line(file, line_no, Some(column), format!("value `{cell}` is not a number"))
            })?;
            columns::check_value(column, value)
                .map_err(|why| TrackError::line(file, line_no, Some(column), why))?;
            if let Some(slot) = REQUIRED.iter().position(|r| r == column) {
                row[slot] = value;
            }
        }
        rows.push(TrackRow { values: row, place: RowPlace::Line(line_no) });
    }
    Track::from_rows(file, name, "racetrack-database CSV", rows)
}

fn parse_header(file: &str, line_no: usize, comment: &str) -> Result<Vec<String>, TrackError> {
    let names: Vec<String> = comment.split(',').map(|c| c.trim().to_owned()).collect();
    for required in REQUIRED {
        if !names.iter().any(|n| n == required) {
            return Err(TrackError::line(
                file,
                line_no,
                Some(required),
                format!("header lacks the column {required} (found: {})", names.join(",")),
            ));
        }
    }
    if let Some(unknown) = names.iter().find(|n| !REQUIRED.contains(&n.as_str())) {
        return Err(TrackError::line(file, line_no, Some(unknown), format!("unknown column `{unknown}`")));
    }
    Ok(names)
}
