//! Race tracks: a closed centreline with left and right widths, loaded from the project's own
//! JSON format or from racetrack-database CSV.

pub mod builder;
pub mod columns;
mod csv;
mod error;
pub mod json;

use glam::DVec2;

use crate::geometry::{Bounds, ClosedPolyline};
pub use error::{Location, TrackError};

/// Points closer than this are treated as the same place, m.
const SAME_POINT_M: f64 = 1e-6;

/// A closed race track: centreline in the driving direction and the distances to each edge.
#[derive(Clone, Debug)]
pub struct Track {
    name: String,
    source: String,
    centerline: ClosedPolyline,
    w_right: Vec<f64>,
    w_left: Vec<f64>,
}

/// Where a parsed row came from, so validation errors can point at it.
#[derive(Clone, Copy, Debug)]
enum RowPlace {
    Line(usize),
    Point(usize),
}

/// One parsed centreline row: x, y, right width, left width (m) and its place in the file.
#[derive(Clone, Copy, Debug)]
struct TrackRow {
    values: [f64; 4],
    place: RowPlace,
}

impl RowPlace {
    fn error(self, file: &str, message: String) -> TrackError {
        match self {
            RowPlace::Line(line) => TrackError::line(file, line, None, message),
            RowPlace::Point(index) => TrackError::point(file, index, None, message),
        }
    }
}

impl Track {
    /// Parses track text, choosing the format by content: JSON (project format) when it starts
    /// with `{`, racetrack-database CSV otherwise. `file` labels errors and, for CSV, its stem
    /// becomes the track name.
    pub fn parse(file: &str, text: &str) -> Result<Track, TrackError> {
        if text.trim_start().starts_with('{') {
            json::parse(file, text)
        } else {
            csv::parse(file, file_stem(file), text)
        }
    }

    /// Reads and parses a track file (any supported format).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn load(path: &std::path::Path) -> Result<Track, TrackError> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| TrackError::file(&label, format!("cannot read the file: {e}")))?;
        Track::parse(&label, &text)
    }

    fn from_rows(file: &str, name: &str, source: &str, mut rows: Vec<TrackRow>) -> Result<Track, TrackError> {
        // Some tools store the loop closed; the project stores it open.
        if rows.len() > 1 && same_point(&rows[0], &rows[rows.len() - 1]) {
            rows.pop();
        }
        if rows.len() < columns::MIN_POINTS {
            return Err(TrackError::file(
                file,
                format!("has {} centreline points, at least {} are needed", rows.len(), columns::MIN_POINTS),
            ));
        }
        for pair in rows.windows(2) {
            if same_point(&pair[0], &pair[1]) {
                let [x, y, ..] = pair[1].values;
                return Err(pair[1]
                    .place
                    .error(file, format!("point ({x}, {y}) repeats the previous point")));
            }
        }
        let points = rows.iter().map(|r| DVec2::new(r.values[0], r.values[1])).collect();
        Ok(Track {
            name: name.to_owned(),
            source: source.to_owned(),
            centerline: ClosedPolyline::new(points),
            w_right: rows.iter().map(|r| r.values[2]).collect(),
            w_left: rows.iter().map(|r| r.values[3]).collect(),
        })
    }

    /// Display name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Where the geometry came from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Number of centreline points.
    pub fn len(&self) -> usize {
        self.centerline.len()
    }

    /// Always false: a track has at least [`columns::MIN_POINTS`] points.
    pub fn is_empty(&self) -> bool {
        self.centerline.is_empty()
    }

    /// The centreline loop, m.
    pub fn centerline(&self) -> &ClosedPolyline {
        &self.centerline
    }

    /// Centreline length, m.
    pub fn length(&self) -> f64 {
        self.centerline.length()
    }

    /// Distance from centreline to the right edge at each point, m.
    pub fn w_right(&self) -> &[f64] {
        &self.w_right
    }

    /// Distance from centreline to the left edge at each point, m.
    pub fn w_left(&self) -> &[f64] {
        &self.w_left
    }

    /// Left edge points (left of the driving direction), m.
    pub fn left_edge(&self) -> Vec<DVec2> {
        (0..self.len())
            .map(|i| self.centerline.points()[i] + self.centerline.left_normal(i) * self.w_left[i])
            .collect()
    }

    /// Right edge points, m.
    pub fn right_edge(&self) -> Vec<DVec2> {
        (0..self.len())
            .map(|i| self.centerline.points()[i] - self.centerline.left_normal(i) * self.w_right[i])
            .collect()
    }

    /// The start/finish line across the track at point 0: (right end, left end), m.
    pub fn start_line(&self) -> (DVec2, DVec2) {
        let p = self.centerline.points()[0];
        let n = self.centerline.left_normal(0);
        (p - n * self.w_right[0], p + n * self.w_left[0])
    }

    /// Bounding box of both edges, m.
    pub fn bounds(&self) -> Bounds {
        let edges = self.left_edge().into_iter().chain(self.right_edge());
        Bounds::around(edges).expect("a track is never empty")
    }
}

fn same_point(a: &TrackRow, b: &TrackRow) -> bool {
    let (pa, pb) = (DVec2::new(a.values[0], a.values[1]), DVec2::new(b.values[0], b.values[1]));
    pa.distance(pb) < SAME_POINT_M
}

/// The file name without folders and extension, used as the name of a CSV track.
fn file_stem(file: &str) -> &str {
    let base = file.rsplit(['/', '\\']).next().unwrap_or(file);
    base.rsplit_once('.').map_or(base, |(stem, _)| stem)
}
