//! Race tracks: a closed centreline with left and right widths and optional 3D relief, loaded
//! from the project's own JSON format, racetrack-database CSV or the smoothed 3D CSV.
//!
//! Every format ends in the same [`Track`]: the raw points (for drawing and saving) and a smooth
//! arc-length line ([`SmoothLoop`]) that every query uses. `s` is the arc length of the
//! horizontal projection of the centreline; on slopes up to 12° it differs from the 3D arc
//! length by less than 2.2 %.

pub mod builder;
pub mod columns;
mod csv;
mod csv3d;
mod edges;
mod error;
pub mod json;
pub mod raceline;
pub mod reference;
pub mod shipped;
pub mod speed_profile;

use glam::DVec2;

use crate::geometry::{Bounds, ClosedPolyline, PeriodicLinear, PeriodicSpline, SmoothLoop};
pub use error::{Location, TrackError};

/// Points closer than this are treated as the same place, m.
const SAME_POINT_M: f64 = 1e-6;

/// A closed race track: centreline in the driving direction, distances to each edge, relief.
#[derive(Clone, Debug)]
pub struct Track {
    name: String,
    source: String,
    centerline: ClosedPolyline,
    w_right: Vec<f64>,
    w_left: Vec<f64>,
    relief_rows: Option<Vec<[f64; 3]>>,
    line: SmoothLoop,
    w_right_at: PeriodicLinear,
    w_left_at: PeriodicLinear,
    relief: Option<Relief>,
    raceline_cache: Option<json::RacelineCache>,
}

/// Splines of elevation, pitch and banking over s.
#[derive(Clone, Debug)]
struct Relief {
    z: PeriodicSpline,
    pitch: PeriodicSpline,
    bank: PeriodicSpline,
}

/// The road's 3D attitude at one arc length.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Attitude {
    /// Elevation, m.
    pub z: f64,
    /// Pitch μ, rad, positive downhill.
    pub pitch: f64,
    /// Banking φ, rad, positive when the left edge is higher.
    pub bank: f64,
    /// dμ/ds, rad/m.
    pub dpitch: f64,
    /// dφ/ds, rad/m.
    pub dbank: f64,
}

/// Angular rates per metre of the road frame along a path of horizontal curvature θ' (rad/m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RoadRates {
    /// Roll rate Ω_x = φ' − sin μ·θ', rad/m.
    pub x: f64,
    /// Pitch rate Ω_y = cos φ·μ' + sin φ·cos μ·θ', rad/m (positive: the road curves away
    /// from the car's underside, as over a crest or out of a banked turn's load).
    pub y: f64,
    /// Yaw rate in the road plane Ω_z = −sin φ·μ' + cos φ·cos μ·θ', rad/m.
    pub z: f64,
}

/// Sines and cosines of an attitude's pitch and bank, computed once and shared by every
/// formula that needs them (the planner evaluates them for tens of thousands of points).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeTrig {
    /// sin μ.
    pub sin_pitch: f64,
    /// cos μ.
    pub cos_pitch: f64,
    /// sin φ.
    pub sin_bank: f64,
    /// cos φ.
    pub cos_bank: f64,
}

impl AttitudeTrig {
    /// A flat road: no pitch, no bank.
    pub const FLAT: AttitudeTrig =
        AttitudeTrig { sin_pitch: 0.0, cos_pitch: 1.0, sin_bank: 0.0, cos_bank: 1.0 };
}

impl Attitude {
    /// The sines and cosines of pitch and bank.
    pub fn trig(&self) -> AttitudeTrig {
        AttitudeTrig {
            sin_pitch: libm::sin(self.pitch),
            cos_pitch: libm::cos(self.pitch),
            sin_bank: libm::sin(self.bank),
            cos_bank: libm::cos(self.bank),
        }
    }

    /// Road-frame rates along a path with horizontal curvature `kappa` (1/m), after the
    /// Perantoni–Limebeer road model with yaw θ, pitch μ and roll φ.
    pub fn rates(&self, kappa: f64) -> RoadRates {
        self.rates_with(&self.trig(), kappa)
    }

    /// [`Attitude::rates`] with this attitude's `trig` already at hand.
    pub fn rates_with(&self, trig: &AttitudeTrig, kappa: f64) -> RoadRates {
        let (sm, cm, sp, cp) = (trig.sin_pitch, trig.cos_pitch, trig.sin_bank, trig.cos_bank);
        RoadRates {
            x: self.dbank - sm * kappa,
            y: cp * self.dpitch + sp * cm * kappa,
            z: -sp * self.dpitch + cp * cm * kappa,
        }
    }
}

/// Where a parsed row came from, so validation errors can point at it.
#[derive(Clone, Copy, Debug)]
enum RowPlace {
    Line(usize),
    Point(usize),
}

/// One parsed centreline row: values by [`columns::ALL`] slot, which 3D slots were given, and
/// where the row came from.
#[derive(Clone, Copy, Debug)]
struct TrackRow {
    values: [f64; 7],
    has_relief: bool,
    place: RowPlace,
}

impl TrackRow {
    fn new(place: RowPlace) -> TrackRow {
        TrackRow { values: [0.0; 7], has_relief: false, place }
    }

    fn set(&mut self, column: &str, value: f64) {
        if let Some(slot) = columns::slot(column) {
            self.values[slot] = value;
            self.has_relief |= slot >= columns::REQUIRED.len();
        }
    }

    fn pos(&self) -> DVec2 {
        DVec2::new(self.values[0], self.values[1])
    }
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
    /// with `{`, the smoothed 3D CSV when its header starts with `s_m`, racetrack-database CSV
    /// otherwise. `file` labels errors and, for CSV, its stem becomes the track name.
    pub fn parse(file: &str, text: &str) -> Result<Track, TrackError> {
        let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
        if text.trim_start().starts_with('{') {
            json::parse(file, text)
        } else if csv3d::is_header(first) {
            csv3d::parse(file, file_stem(file), text)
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
        if rows.len() > 1 && rows[0].pos().distance(rows[rows.len() - 1].pos()) < SAME_POINT_M {
            rows.pop();
        }
        if rows.len() < columns::MIN_POINTS {
            return Err(TrackError::file(
                file,
                format!("has {} centreline points, at least {} are needed", rows.len(), columns::MIN_POINTS),
            ));
        }
        for pair in rows.windows(2) {
            if pair[0].pos().distance(pair[1].pos()) < SAME_POINT_M {
                let [x, y, ..] = pair[1].values;
                return Err(pair[1]
                    .place
                    .error(file, format!("point ({x}, {y}) repeats the previous point")));
            }
        }
        let points: Vec<DVec2> = rows.iter().map(TrackRow::pos).collect();
        let w_right: Vec<f64> = rows.iter().map(|r| r.values[2]).collect();
        let w_left: Vec<f64> = rows.iter().map(|r| r.values[3]).collect();
        let centerline = ClosedPolyline::new(points);
        // Before anything whose cost grows with the length (the edge check's hash, the 1 m
        // resampling of the smooth line).
        if centerline.length() > columns::MAX_LAP_M {
            return Err(TrackError::file(
                file,
                format!(
                    "the centreline is {:.0} m long, at most {:.0} m",
                    centerline.length(),
                    columns::MAX_LAP_M
                ),
            ));
        }
        let places: Vec<RowPlace> = rows.iter().map(|r| r.place).collect();
        edges::check(&centerline, &w_right, &w_left)
            .map_err(|problem| places[problem.index].error(file, problem.message))?;

        let line = SmoothLoop::through(centerline.points());
        let length = line.length();
        let knots = line.input_s().to_vec();
        let relief_rows: Option<Vec<[f64; 3]>> = rows
            .iter()
            .any(|r| r.has_relief)
            .then(|| rows.iter().map(|r| [r.values[4], r.values[5], r.values[6]]).collect());
        let relief = relief_rows.as_ref().map(|rr| {
            let column = |k: usize| rr.iter().map(|r| r[k]).collect::<Vec<f64>>();
            Relief {
                z: PeriodicSpline::new(knots.clone(), &column(0), length),
                pitch: PeriodicSpline::new(knots.clone(), &column(1), length),
                bank: PeriodicSpline::new(knots.clone(), &column(2), length),
            }
        });
        Ok(Track {
            name: name.to_owned(),
            source: source.to_owned(),
            w_right_at: PeriodicLinear::new(knots.clone(), w_right.clone(), length),
            w_left_at: PeriodicLinear::new(knots, w_left.clone(), length),
            centerline,
            w_right,
            w_left,
            relief_rows,
            line,
            relief,
            raceline_cache: None,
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

    /// Number of centreline points as loaded.
    pub fn len(&self) -> usize {
        self.centerline.len()
    }

    /// Always false: a track has at least [`columns::MIN_POINTS`] points.
    pub fn is_empty(&self) -> bool {
        self.centerline.is_empty()
    }

    /// The centreline points as loaded, as a closed polyline, m.
    pub fn centerline(&self) -> &ClosedPolyline {
        &self.centerline
    }

    /// The smooth arc-length centreline every query uses.
    pub fn line(&self) -> &SmoothLoop {
        &self.line
    }

    /// Lap length along the smooth centreline, m.
    pub fn length(&self) -> f64 {
        self.line.length()
    }

    /// Loaded right widths, one per centreline point, m.
    pub fn w_right(&self) -> &[f64] {
        &self.w_right
    }

    /// Loaded left widths, one per centreline point, m.
    pub fn w_left(&self) -> &[f64] {
        &self.w_left
    }

    /// Distance from the centreline to the right edge at arc length `s`, m.
    pub fn w_right_at(&self, s: f64) -> f64 {
        self.w_right_at.value(s)
    }

    /// Distance from the centreline to the left edge at arc length `s`, m.
    pub fn w_left_at(&self, s: f64) -> f64 {
        self.w_left_at.value(s)
    }

    /// Whether the track has elevation, pitch or banking data.
    pub fn is_3d(&self) -> bool {
        self.relief.is_some()
    }

    /// Loaded (z, pitch, bank) per centreline point for 3D tracks (m, rad, rad).
    pub fn relief_rows(&self) -> Option<&[[f64; 3]]> {
        self.relief_rows.as_deref()
    }

    /// The road's attitude at arc length `s`; all zero on flat tracks.
    pub fn attitude(&self, s: f64) -> Attitude {
        let Some(relief) = &self.relief else { return Attitude::default() };
        let (pitch, bank) = (relief.pitch.eval(s), relief.bank.eval(s));
        Attitude {
            z: relief.z.value(s),
            pitch: pitch.value,
            bank: bank.value,
            dpitch: pitch.d1,
            dbank: bank.d1,
        }
    }

    /// The raceline stored with the track, if any.
    pub fn raceline_cache(&self) -> Option<&json::RacelineCache> {
        self.raceline_cache.as_ref()
    }

    /// Stores `cache` as this track's raceline (offsets per loaded point; checked by the caller).
    pub fn set_raceline_cache(&mut self, cache: json::RacelineCache) {
        self.raceline_cache = Some(cache);
    }

    /// Left edge points (left of the driving direction), one per loaded point, m.
    pub fn left_edge(&self) -> Vec<DVec2> {
        edges::offset(&self.centerline, &self.w_left, 1.0)
    }

    /// Right edge points, one per loaded point, m.
    pub fn right_edge(&self) -> Vec<DVec2> {
        edges::offset(&self.centerline, &self.w_right, -1.0)
    }

    /// The start/finish line across the track at s = 0: (right end, left end), m.
    pub fn start_line(&self) -> (DVec2, DVec2) {
        let p = self.line.at(0.0);
        (p.pos - p.normal() * self.w_right_at(0.0), p.pos + p.normal() * self.w_left_at(0.0))
    }

    /// Bounding box of both edges, m.
    pub fn bounds(&self) -> Bounds {
        let edges = self.left_edge().into_iter().chain(self.right_edge());
        Bounds::around(edges).expect("a track is never empty")
    }
}

/// The file name without folders and extension, used as the name of a CSV track.
fn file_stem(file: &str) -> &str {
    let base = file.rsplit(['/', '\\']).next().unwrap_or(file);
    base.rsplit_once('.').map_or(base, |(stem, _)| stem)
}
