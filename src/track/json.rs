//! The project's own track format: versioned JSON with a column list and one row a point.
//!
//! ```json
//! {"format": "overtake-track", "version": 1, "name": "Oval",
//!  "source": "how the geometry was made",
//!  "columns": ["x_m", "y_m", "w_tr_right_m", "w_tr_left_m"],
//!  "points": [[0.0, -100.0, 6.0, 6.0], ...]}
//! ```
//! The loop is stored open (the first point is not repeated) in the driving direction.

use serde::{Deserialize, Serialize};

use super::columns::{self, REQUIRED};
use super::error::TrackError;
use super::{RowPlace, Track, TrackRow};

/// Value of the `format` field that marks a project track file.
pub const FORMAT_TAG: &str = "overtake-track";
/// Newest format version this build reads and writes.
pub const FORMAT_VERSION: u32 = 1;

/// The file as stored; see the module docs.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackFile {
    /// Always [`FORMAT_TAG`].
    pub format: String,
    /// Format version, 1..=[`FORMAT_VERSION`].
    pub version: u32,
    /// Display name of the circuit.
    pub name: String,
    /// How the geometry was made (authoring notes, approximations).
    #[serde(default)]
    pub source: String,
    /// Column names of each row of `points`.
    pub columns: Vec<String>,
    /// One row a centreline point, values in the order of `columns`.
    pub points: Vec<Vec<f64>>,
    /// Optional cached raceline (lateral offsets from the centreline, one per point).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub raceline: Option<RacelineCache>,
}

/// A raceline stored with the track so it need not be recomputed on load.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RacelineCache {
    /// Name of the vehicle it was optimised for.
    pub vehicle: String,
    /// Clearance from each edge it keeps (vehicle half-width + safety margin), m.
    pub clearance_m: f64,
    /// Lateral offset from the centreline (positive left) at each point of `points`, m.
    pub offset_m: Vec<f64>,
}

/// Parses project JSON track text; `file` labels errors.
pub fn parse(file: &str, text: &str) -> Result<Track, TrackError> {
    let doc: TrackFile = serde_json::from_str(text)
        .map_err(|e| TrackError::line(file, e.line(), None, format!("not a valid track file: {e}")))?;
    if doc.format != FORMAT_TAG {
        return Err(TrackError::file(
            file,
            format!("field format is `{}`, expected `{FORMAT_TAG}`", doc.format),
        ));
    }
    if doc.version == 0 || doc.version > FORMAT_VERSION {
        return Err(TrackError::file(
            file,
            format!("field version is {}, this build reads 1..={FORMAT_VERSION}", doc.version),
        ));
    }
    if doc.name.trim().is_empty() {
        return Err(TrackError::file(file, "field name is empty"));
    }
    columns::check_list(&doc.columns)
        .map_err(|(_, why)| TrackError::file(file, format!("field columns: {why}")))?;
    let mut rows = Vec::with_capacity(doc.points.len());
    for (index, point) in doc.points.iter().enumerate() {
        if point.len() != doc.columns.len() {
            let detail = match doc.columns.get(point.len()) {
                Some(missing) => format!(" (missing {missing})"),
                None => " (more values than columns)".to_owned(),
            };
            return Err(TrackError::point(
                file,
                index,
                None,
                format!("expected {} values, found {}{detail}", doc.columns.len(), point.len()),
            ));
        }
        let mut row = TrackRow::new(RowPlace::Point(index));
        for (&value, column) in point.iter().zip(&doc.columns) {
            columns::check_value(column, value)
                .map_err(|why| TrackError::point(file, index, Some(column), why))?;
            row.set(column, value);
        }
        rows.push(row);
    }
    let source = if doc.source.is_empty() { "overtake track file".to_owned() } else { doc.source };
    let mut track = Track::from_rows(file, &doc.name, &source, rows)?;
    if let Some(cache) = doc.raceline {
        check_raceline(file, &track, &cache)?;
        track.set_raceline_cache(cache);
    }
    Ok(track)
}

/// A cached raceline must have one finite offset per point, inside the track by its clearance.
fn check_raceline(file: &str, track: &Track, cache: &RacelineCache) -> Result<(), TrackError> {
    if cache.offset_m.len() != track.len() {
        return Err(TrackError::file(
            file,
            format!("field raceline.offset_m has {} values for {} points", cache.offset_m.len(), track.len()),
        ));
    }
    if !(cache.clearance_m.is_finite() && cache.clearance_m >= 0.0) {
        return Err(TrackError::file(file, format!("field raceline.clearance_m is {}", cache.clearance_m)));
    }
    for (i, &n) in cache.offset_m.iter().enumerate() {
        let (lo, hi) = (-track.w_right()[i], track.w_left()[i]);
        if !(n.is_finite() && n > lo && n < hi) {
            return Err(TrackError::point(
                file,
                i,
                Some("raceline.offset_m"),
                format!("offset {n} m is outside the track ({lo} m to {hi} m)"),
            ));
        }
    }
    Ok(())
}

/// Serialises `track` in the current format version, one point a line (mm resolution, and
/// µrad for angles). The 3D columns are written only for tracks that have them.
pub fn to_string(track: &Track) -> String {
    let relief = track.relief_rows();
    let mut names: Vec<&str> = REQUIRED.to_vec();
    if relief.is_some() {
        names.extend([columns::Z, columns::PITCH, columns::BANK]);
    }
    let quoted = |text: &str| serde_json::to_string(text).expect("strings serialise");
    let mut out = format!(
        "{{\n  \"format\": \"{FORMAT_TAG}\",\n  \"version\": {FORMAT_VERSION},\n  \"name\": {},\n  \"source\": {},\n  \"columns\": {},\n  \"points\": [\n",
        quoted(track.name()),
        quoted(track.source()),
        serde_json::to_string(&names).expect("strings serialise"),
    );
    let n = track.len();
    for i in 0..n {
        let p = track.centerline().points()[i];
        out.push_str(&format!(
            "    [{:.3}, {:.3}, {:.3}, {:.3}",
            p.x,
            p.y,
            track.w_right()[i],
            track.w_left()[i]
        ));
        if let Some(rows) = relief {
            let [z, pitch, bank] = rows[i];
            out.push_str(&format!(", {z:.3}, {pitch:.6}, {bank:.6}"));
        }
        out.push_str(if i + 1 < n { "],\n" } else { "]\n" });
    }
    out.push_str("  ]");
    if let Some(cache) = track.raceline_cache() {
        let offsets: Vec<String> = cache.offset_m.iter().map(|n| format!("{n:.3}")).collect();
        out.push_str(&format!(
            ",\n  \"raceline\": {{\n    \"vehicle\": {},\n    \"clearance_m\": {},\n    \"offset_m\": [{}]\n  }}",
            quoted(&cache.vehicle),
            cache.clearance_m,
            offsets.join(", ")
        ));
    }
    out.push_str("\n}\n");
    out
}
