//! Authoring tracks from a layout description: a list of straights and constant-radius arcs,
//! sampled into a closed centreline.
//!
//! A hand-written layout never closes exactly. The builder closes it in two documented steps:
//! the arc angles are scaled by one common factor so the turning sums to exactly ±360°, then
//! the straight lengths get the smallest (least-squares) changes that bring the end point back
//! onto the start. Both corrections are reported so an author can see how far off the
//! description was.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use super::{RowPlace, Track, TrackError, TrackRow, columns};

/// A layout: segments driven in order from the start/finish line at the origin, heading +x.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layout {
    /// Display name of the track.
    pub name: String,
    /// Authoring notes: what the layout models and how.
    pub source: String,
    /// Distance between centreline samples, m.
    pub spacing_m: f64,
    /// Track width used where a segment gives none, m (split evenly left and right).
    pub width_m: f64,
    /// The segments in driving order.
    pub segments: Vec<Segment>,
}

/// One piece of a layout.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// Label shown in errors and docs, e.g. "T1" or "back straight".
    #[serde(default)]
    pub label: String,
    /// Straight length, m (absent for an arc).
    #[serde(default)]
    pub straight_m: Option<f64>,
    /// Arc radius, m (with `turn_deg`).
    #[serde(default)]
    pub radius_m: Option<f64>,
    /// Arc turning angle, degrees; positive turns left (anticlockwise).
    #[serde(default)]
    pub turn_deg: Option<f64>,
    /// Track width on this segment, m; defaults to the layout's.
    #[serde(default)]
    pub width_m: Option<f64>,
    /// Banking at the middle of this segment, degrees, positive when the left edge is higher;
    /// linear between segment middles. A layout with no banking anywhere is flat (2D).
    #[serde(default)]
    pub bank_deg: Option<f64>,
}

/// How much the closing steps changed the description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closure {
    /// Common factor applied to every arc angle (1 = the description turned exactly ±360°).
    pub angle_scale: f64,
    /// Largest change of any straight's length, m.
    pub max_straight_change_m: f64,
    /// Gap between end and start before the straights were adjusted, m.
    pub gap_before_m: f64,
}

enum Piece {
    Straight { length: f64, width: f64 },
    Arc { radius: f64, turn: f64, width: f64 },
}

/// Builds the track described by `layout`; `file` labels errors.
pub fn build(file: &str, layout: &Layout) -> Result<(Track, Closure), TrackError> {
    let bad = |msg: String| TrackError::file(file, msg);
    if !(layout.spacing_m.is_finite() && layout.spacing_m > 0.1) {
        return Err(bad(format!("field spacing_m is {}, must be above 0.1", layout.spacing_m)));
    }
    let mut pieces = Vec::with_capacity(layout.segments.len());
    for (i, seg) in layout.segments.iter().enumerate() {
        let width = seg.width_m.unwrap_or(layout.width_m);
        let name = if seg.label.is_empty() {
            format!("segments[{i}]")
        } else {
            format!("segments[{i}] ({})", seg.label)
        };
        if !(width.is_finite() && width > 0.0) {
            return Err(bad(format!("{name}: width_m {width} must be positive")));
        }
        if let Some(bank) = seg.bank_deg
            && !(bank.is_finite() && bank.abs() <= 45.0)
        {
            return Err(bad(format!("{name}: bank_deg {bank} must be within ±45")));
        }
        pieces.push(match (seg.straight_m, seg.radius_m, seg.turn_deg) {
            (Some(length), None, None) if length.is_finite() && length > 0.0 => {
                Piece::Straight { length, width }
            }
            (None, Some(radius), Some(turn))
                if radius.is_finite() && radius > 0.0 && turn.is_finite() && turn != 0.0 =>
            {
                Piece::Arc { radius, turn: turn.to_radians(), width }
            }
            (straight, radius, turn) => {
                // Say what was given, so a sign or a typo is seen at once.
                let given = |v: Option<f64>| v.map_or("-".to_owned(), |v| v.to_string());
                return Err(bad(format!(
                    "{name}: give straight_m > 0, or radius_m > 0 with a non-zero turn_deg (given: straight_m {}, radius_m {}, turn_deg {})",
                    given(straight),
                    given(radius),
                    given(turn)
                )));
            }
        });
    }
    let total_turn: f64 =
        pieces.iter().map(|p| if let Piece::Arc { turn, .. } = p { *turn } else { 0.0 }).sum();
    let full = core::f64::consts::TAU.copysign(total_turn);
    if (total_turn.abs() - core::f64::consts::TAU).abs() > 20f64.to_radians() {
        return Err(bad(format!(
            "arcs turn {:.1}° in all, expected ±360° (within 20°)",
            total_turn.to_degrees()
        )));
    }
    let angle_scale = full / total_turn;
    for p in &mut pieces {
        if let Piece::Arc { turn, .. } = p {
            *turn *= angle_scale;
        }
    }
    let (gap, changes) = close_with_straights(&pieces).ok_or_else(|| {
        bad("the straights cannot close the loop (add a straight in another direction)".into())
    })?;
    let mut k = 0;
    for p in &mut pieces {
        if let Piece::Straight { length, .. } = p {
            *length += changes[k];
            k += 1;
            if *length <= layout.spacing_m {
                return Err(bad(format!(
                    "closing the loop shrinks a straight to {length:.1} m; fix the layout"
                )));
            }
        }
    }
    let mut rows = sample(&pieces, layout.spacing_m);
    if layout.segments.iter().any(|seg| seg.bank_deg.is_some()) {
        apply_banking(&mut rows, &pieces, &layout.segments);
    }
    let closure = Closure {
        angle_scale,
        max_straight_change_m: changes.iter().fold(0.0, |m: f64, c| m.max(c.abs())),
        gap_before_m: gap,
    };
    Ok((Track::from_rows(file, &layout.name, &layout.source, rows)?, closure))
}

/// End point and final heading after driving `pieces` from the origin heading +x, plus the
/// heading at the start of every straight.
fn trace(pieces: &[Piece]) -> (DVec2, Vec<DVec2>) {
    let (mut pos, mut heading) = (DVec2::ZERO, 0.0f64);
    let mut straight_dirs = Vec::new();
    for p in pieces {
        match *p {
            Piece::Straight { length, .. } => {
                let d = DVec2::new(libm::cos(heading), libm::sin(heading));
                straight_dirs.push(d);
                pos += d * length;
            }
            Piece::Arc { radius, turn, .. } => {
                pos += arc_offset(heading, radius, turn);
                heading += turn;
            }
        }
    }
    (pos, straight_dirs)
}

/// Displacement along an arc of `radius` turning `turn` rad, starting at `heading`.
fn arc_offset(heading: f64, radius: f64, turn: f64) -> DVec2 {
    let chord = 2.0 * radius * libm::sin(turn.abs() * 0.5);
    let mid = heading + turn * 0.5;
    DVec2::new(libm::cos(mid), libm::sin(mid)) * chord
}

/// Minimum-norm straight length changes that close the loop: δ = −Dᵀ (D Dᵀ)⁺ gap with the 2×k
/// matrix D of straight directions (pseudo-inverse, so an oval's parallel straights work).
/// Returns the gap length and δ, or `None` if the straights cannot close the gap.
fn close_with_straights(pieces: &[Piece]) -> Option<(f64, Vec<f64>)> {
    let (end, dirs) = trace(pieces);
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    for d in &dirs {
        a += d.x * d.x;
        b += d.x * d.y;
        c += d.y * d.y;
    }
    // Eigen-decomposition of the symmetric 2×2 matrix [[a, b], [b, c]].
    let mean = 0.5 * (a + c);
    let radius = libm::hypot(0.5 * (a - c), b);
    let angle = 0.5 * libm::atan2(2.0 * b, a - c);
    let axes =
        [DVec2::new(libm::cos(angle), libm::sin(angle)), DVec2::new(-libm::sin(angle), libm::cos(angle))];
    let mut lambda = DVec2::ZERO;
    for (axis, eigen) in axes.into_iter().zip([mean + radius, mean - radius]) {
        if eigen > 1e-9 * (a + c) {
            lambda += axis * (axis.dot(end) / eigen);
        }
    }
    let changes: Vec<f64> = dirs.iter().map(|d| -d.dot(lambda)).collect();
    let residual = end + dirs.iter().zip(&changes).map(|(d, c)| *d * *c).sum::<DVec2>();
    (residual.length() < 1e-6).then_some((end.length(), changes))
}

fn sample(pieces: &[Piece], spacing: f64) -> Vec<TrackRow> {
    let mut rows = Vec::new();
    let (mut pos, mut heading) = (DVec2::ZERO, 0.0f64);
    for p in pieces {
        let (length, width) = match *p {
            Piece::Straight { length, width } => (length, width),
            Piece::Arc { radius, turn, width } => (radius * turn.abs(), width),
        };
        let steps = (length / spacing).ceil().max(1.0) as usize;
        for k in 0..steps {
            let u = k as f64 / steps as f64;
            let point = match *p {
                Piece::Straight { length, .. } => {
                    pos + DVec2::new(libm::cos(heading), libm::sin(heading)) * (length * u)
                }
                Piece::Arc { radius, turn, .. } => pos + arc_offset(heading, radius, turn * u),
            };
            let index = rows.len();
            let mut row = TrackRow::new(RowPlace::Point(index));
            row.values[..4].copy_from_slice(&[point.x, point.y, width * 0.5, width * 0.5]);
            rows.push(row);
        }
        match *p {
            Piece::Straight { length, .. } => {
                pos += DVec2::new(libm::cos(heading), libm::sin(heading)) * length
            }
            Piece::Arc { radius, turn, .. } => {
                pos += arc_offset(heading, radius, turn);
                heading += turn;
            }
        }
    }
    rows
}

fn piece_length(p: &Piece) -> f64 {
    match *p {
        Piece::Straight { length, .. } => length,
        Piece::Arc { radius, turn, .. } => radius * turn.abs(),
    }
}

/// Sets every row's banking by linear interpolation between segment middles (periodic).
fn apply_banking(rows: &mut [TrackRow], pieces: &[Piece], segments: &[Segment]) {
    let mut middles = Vec::with_capacity(pieces.len());
    let mut start = 0.0;
    for (p, seg) in pieces.iter().zip(segments) {
        let len = piece_length(p);
        middles.push((start + 0.5 * len, seg.bank_deg.unwrap_or(0.0).to_radians()));
        start += len;
    }
    let total = start;
    let mut s = 0.0;
    for i in 0..rows.len() {
        if i > 0 {
            s += rows[i].pos().distance(rows[i - 1].pos());
        }
        let k = middles.partition_point(|&(m, _)| m <= s);
        let (a, b) = if k == 0 {
            let (m, v) = middles[middles.len() - 1];
            ((m - total, v), middles[0])
        } else if k == middles.len() {
            let (m, v) = middles[0];
            (middles[k - 1], (m + total, v))
        } else {
            (middles[k - 1], middles[k])
        };
        let bank = a.1 + (b.1 - a.1) * (s - a.0) / (b.0 - a.0);
        rows[i].set(columns::BANK, bank);
    }
}
