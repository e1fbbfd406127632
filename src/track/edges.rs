//! Track edges from the centreline and widths, and the check that they do not cross.
//!
//! Checked in turn:
//! - folds: an edge segment that runs against the centreline's direction (the width exceeds
//!   the corner radius there);
//! - crossings of the edges, told apart by how far apart along the lap the two pieces are:
//!   near each other it is a fold (always an error); far apart it is a real figure-eight
//!   (Suzuka's bridge) only where the centreline itself crosses there too;
//! - overlaps: two parts of the track far apart along the lap whose road surfaces overlap
//!   (centrelines closer than the sum of the facing widths), again except at a real crossing.

use std::collections::HashMap;

use glam::DVec2;

use crate::geometry::ClosedPolyline;

/// Pieces closer than this along the lap count as the same part of the track, m.
const NEAR_S_M: f64 = 150.0;
/// An edge crossing is explained by a centreline crossing within this distance along both pieces, m.
const CROSSING_MATCH_M: f64 = 60.0;
/// Cell size of the spatial hash for segment pairs, m, unless the track's scale needs larger.
const CELL_M: f64 = 25.0;
/// The most cells per axis one segment's box or one search reach may span: the spatial hashes
/// grow their cells beyond [`CELL_M`] to keep to this, so the cells they fill stay proportional to
/// the points however long a segment or wide the road (a point 10^100 m away once needed billions).
const MAX_SPAN_CELLS: f64 = 8.0;
/// Road surfaces may touch by this much before they count as overlapping (data noise), m.
const OVERLAP_TOLERANCE_M: f64 = 0.5;

/// A crossing found by [`check`]: the loaded point it is nearest to and what is wrong.
#[derive(Debug)]
pub struct EdgeProblem {
    /// Index of the centreline point at the start of the offending segment.
    pub index: usize,
    /// What crosses what, and where.
    pub message: String,
}

/// Points at `sign`·`widths` along each vertex's left normal (`sign` −1 gives the right edge).
pub fn offset(line: &ClosedPolyline, widths: &[f64], sign: f64) -> Vec<DVec2> {
    (0..line.len()).map(|i| line.points()[i] + line.left_normal(i) * (sign * widths[i])).collect()
}

/// Rejects edges that fold over or cross each other, except at a real figure-eight crossing.
pub fn check(line: &ClosedPolyline, w_right: &[f64], w_left: &[f64]) -> Result<(), EdgeProblem> {
    let n = line.len();
    let s: Vec<f64> = (0..n).map(|i| line.s_at(i)).collect();
    let length = line.length();
    let gap = |a: usize, b: usize| {
        let d = (s[a] - s[b]).abs();
        d.min(length - d)
    };
    let left = offset(line, w_left, 1.0);
    let right = offset(line, w_right, -1.0);
    let pts = line.points();
    for i in 0..n {
        // Three-point (Menger) curvature: an edge on the inside of a corner tighter than its
        // width passes the centre of curvature.
        let (a, b, c) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
        let kappa = 2.0 * (b - a).perp_dot(c - b) / (a.distance(b) * b.distance(c) * a.distance(c));
        let (inside, name) = if kappa > 0.0 { (w_left[i], "left") } else { (w_right[i], "right") };
        if inside * kappa.abs() >= 1.0 {
            return Err(EdgeProblem {
                index: i,
                message: format!(
                    "the {name} width {inside} m exceeds the corner radius {:.1} m near s = {:.0} m",
                    1.0 / kappa.abs(),
                    s[i]
                ),
            });
        }
    }
    for (edge, name) in [(&left, "left"), (&right, "right")] {
        for i in 0..n {
            let j = (i + 1) % n;
            if (edge[j] - edge[i]).dot(pts[j] - pts[i]) <= 0.0 {
                return Err(EdgeProblem {
                    index: i,
                    message: format!(
                        "the {name} edge folds back near s = {:.0} m (the width exceeds the corner radius)",
                        s[i]
                    ),
                });
            }
        }
    }
    let center_crossings = crossings(&[line.points()], true);
    let at_crossing = |a: usize, b: usize| {
        center_crossings.iter().any(|&((_, ca), (_, cb))| {
            let close = |x: usize, y: usize| gap(x, y) < CROSSING_MATCH_M;
            (close(a, ca) && close(b, cb)) || (close(a, cb) && close(b, ca))
        })
    };
    for ((ea, a), (eb, b)) in crossings(&[&left, &right], false) {
        let name = |e: usize| if e == 0 { "left edge" } else { "right edge" };
        let what =
            if ea == eb { format!("the {} crosses itself", name(ea)) } else { "the edges cross".to_owned() };
        if gap(a, b) < NEAR_S_M {
            let i = a.min(b);
            let hint =
                if ea == eb { "the width exceeds the corner radius" } else { "the track has no width" };
            return Err(EdgeProblem { index: i, message: format!("{what} near s = {:.0} m ({hint})", s[i]) });
        }
        if !at_crossing(a, b) {
            return Err(EdgeProblem {
                index: a,
                message: format!(
                    "{what} between s = {:.0} m and s = {:.0} m: two parts of the track overlap",
                    s[a], s[b]
                ),
            });
        }
    }
    if let Some((a, b)) = overlapping_parts(line, w_right, w_left, &gap)
        && !at_crossing(a, b)
    {
        return Err(EdgeProblem {
            index: a,
            message: format!(
                "the road at s = {:.0} m overlaps the road at s = {:.0} m: two parts of the track overlap",
                s[a], s[b]
            ),
        });
    }
    Ok(())
}

/// The first pair of centreline points far apart along the lap whose road surfaces overlap:
/// closer than the widths that face each other, less a tolerance.
fn overlapping_parts(
    line: &ClosedPolyline,
    w_right: &[f64],
    w_left: &[f64],
    gap: &impl Fn(usize, usize) -> f64,
) -> Option<(usize, usize)> {
    let pts = line.points();
    let widest = w_right.iter().chain(w_left).copied().fold(0.0, f64::max);
    let size = CELL_M.max(2.0 * widest / MAX_SPAN_CELLS);
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, p) in pts.iter().enumerate() {
        grid.entry((cell(p.x, size), cell(p.y, size))).or_default().push(i);
    }
    let reach = (2.0 * widest / size).ceil() as i64;
    let facing = |i: usize, toward: DVec2| {
        if (toward - pts[i]).dot(line.left_normal(i)) >= 0.0 { w_left[i] } else { w_right[i] }
    };
    for (a, &p) in pts.iter().enumerate() {
        let (cx, cy) = (cell(p.x, size), cell(p.y, size));
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                let Some(members) = grid.get(&(cx + dx, cy + dy)) else { continue };
                for &b in members {
                    if b <= a || gap(a, b) < NEAR_S_M {
                        continue;
                    }
                    let room = facing(a, pts[b]) + facing(b, p) - OVERLAP_TOLERANCE_M;
                    if p.distance(pts[b]) < room {
                        return Some((a, b));
                    }
                }
            }
        }
    }
    None
}

/// All pairs of non-adjacent crossing segments among the closed polylines `loops`, as
/// ((loop, segment), (loop, segment)). Segment i runs from point i to point i + 1. With
/// `touching`, segments meeting at a point (e.g. a figure-eight through a shared vertex) count.
fn crossings(loops: &[&[DVec2]], touching: bool) -> Vec<((usize, usize), (usize, usize))> {
    let segment = |pts: &[DVec2], i: usize| (pts[i], pts[(i + 1) % pts.len()]);
    let longest = loops
        .iter()
        .flat_map(|pts| (0..pts.len()).map(|i| segment(pts, i)))
        .map(|(a, b)| (b - a).abs().max_element())
        .fold(0.0, f64::max);
    let size = CELL_M.max(longest / MAX_SPAN_CELLS);
    let mut grid: HashMap<(i64, i64), Vec<(usize, usize)>> = HashMap::new();
    for (l, pts) in loops.iter().enumerate() {
        for i in 0..pts.len() {
            let (a, b) = segment(pts, i);
            let (lo, hi) = (a.min(b), a.max(b));
            for cx in cell(lo.x, size)..=cell(hi.x, size) {
                for cy in cell(lo.y, size)..=cell(hi.y, size) {
                    grid.entry((cx, cy)).or_default().push((l, i));
                }
            }
        }
    }
    let mut keys: Vec<_> = grid.keys().copied().collect();
    keys.sort_unstable(); // deterministic order of reports
    let mut found = Vec::new();
    for key in keys {
        let members = &grid[&key];
        for (x, &(la, ia)) in members.iter().enumerate() {
            for &(lb, ib) in &members[x + 1..] {
                let (pa, pb) = (loops[la], loops[lb]);
                if la == lb && adjacent(ia, ib, pa.len()) {
                    continue;
                }
                if segments_cross(segment(pa, ia), segment(pb, ib), touching) {
                    let pair = ((la, ia), (lb, ib));
                    if !found.contains(&pair) {
                        found.push(pair);
                    }
                }
            }
        }
    }
    found
}

/// The hash cell of coordinate `v` for cells of `size` m.
fn cell(v: f64, size: f64) -> i64 {
    libm::floor(v / size) as i64
}

fn adjacent(a: usize, b: usize, n: usize) -> bool {
    a == b || (a + 1) % n == b || (b + 1) % n == a
}

/// Whether two segments cross; touching at a point counts only when `touching`.
fn segments_cross((a, b): (DVec2, DVec2), (c, d): (DVec2, DVec2), touching: bool) -> bool {
    let d1 = (b - a).perp_dot(c - a);
    let d2 = (b - a).perp_dot(d - a);
    let d3 = (d - c).perp_dot(a - c);
    let d4 = (d - c).perp_dot(b - c);
    if touching { d1 * d2 <= 0.0 && d3 * d4 <= 0.0 } else { d1 * d2 < 0.0 && d3 * d4 < 0.0 }
}
