//! Track edges from the centreline and widths, and the check that they do not cross.
//!
//! Two kinds of crossing are told apart by how far apart along the lap the crossing pieces are:
//! - near each other (a fold): the width is larger than the corner radius, or the edges cross
//!   where the track narrows to nothing — always an error;
//! - far apart: two parts of the track overlap. That is a real figure-eight (Suzuka's bridge)
//!   only where the centreline itself crosses there too; otherwise an error.

use std::collections::HashMap;

use glam::DVec2;

use crate::geometry::ClosedPolyline;

/// Pieces closer than this along the lap count as the same part of the track, m.
const NEAR_S_M: f64 = 150.0;
/// An edge crossing is explained by a centreline crossing within this distance along both pieces, m.
const CROSSING_MATCH_M: f64 = 60.0;
/// Cell size of the spatial hash for segment pairs, m.
const CELL_M: f64 = 25.0;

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
    let center_crossings = crossings(&[line.points()]);
    let left = offset(line, w_left, 1.0);
    let right = offset(line, w_right, -1.0);
    for ((ea, a), (eb, b)) in crossings(&[&left, &right]) {
        let name = |e: usize| if e == 0 { "left edge" } else { "right edge" };
        let what = if ea == eb { format!("the {} crosses itself", name(ea)) } else { "the edges cross".to_owned() };
        if gap(a, b) < NEAR_S_M {
            let i = a.min(b);
            let hint = if ea == eb { "the width exceeds the corner radius" } else { "the track has no width" };
            return Err(EdgeProblem { index: i, message: format!("{what} near s = {:.0} m ({hint})", s[i]) });
        }
        let explained = center_crossings.iter().any(|&((_, ca), (_, cb))| {
            let close = |x: usize, y: usize| gap(x, y) < CROSSING_MATCH_M;
            (close(a, ca) && close(b, cb)) || (close(a, cb) && close(b, ca))
        });
        if !explained {
            return Err(EdgeProblem {
                index: a,
                message: format!(
                    "{what} between s = {:.0} m and s = {:.0} m: two parts of the track overlap",
                    s[a], s[b]
                ),
            });
        }
    }
    Ok(())
}

/// All pairs of non-adjacent crossing segments among the closed polylines `loops`, as
/// ((loop, segment), (loop, segment)). Segment i runs from point i to point i + 1.
fn crossings(loops: &[&[DVec2]]) -> Vec<((usize, usize), (usize, usize))> {
    let mut grid: HashMap<(i64, i64), Vec<(usize, usize)>> = HashMap::new();
    for (l, pts) in loops.iter().enumerate() {
        for i in 0..pts.len() {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            let (lo, hi) = (a.min(b), a.max(b));
            for cx in cell(lo.x)..=cell(hi.x) {
                for cy in cell(lo.y)..=cell(hi.y) {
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
                let seg = |p: &[DVec2], i: usize| (p[i], p[(i + 1) % p.len()]);
                if segments_cross(seg(pa, ia), seg(pb, ib)) {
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

fn cell(v: f64) -> i64 {
    libm::floor(v / CELL_M) as i64
}

fn adjacent(a: usize, b: usize, n: usize) -> bool {
    a == b || (a + 1) % n == b || (b + 1) % n == a
}

/// Proper crossing of two segments (touching at an end point does not count).
fn segments_cross((a, b): (DVec2, DVec2), (c, d): (DVec2, DVec2)) -> bool {
    let d1 = (b - a).perp_dot(c - a);
    let d2 = (b - a).perp_dot(d - a);
    let d3 = (d - c).perp_dot(a - c);
    let d4 = (d - c).perp_dot(b - c);
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}
