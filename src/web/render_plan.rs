//! Drawing a plan: the candidate fan coloured by cost and the chosen trajectory.

use glam::DVec2;
use web_sys::CanvasRenderingContext2d;

use crate::planner::Plan;
use crate::view::ViewTransform;

/// Colour steps of the fan: each step's candidates are stroked as one path, so a frame makes
/// a few dozen canvas strokes instead of one per candidate.
const COST_BUCKETS: usize = 24;
/// The chosen trajectory.
pub const CHOSEN_STROKE: &str = "#1d4ed8";
/// The chosen trajectory of a fallback step (no candidate was feasible).
pub const FALLBACK_STROKE: &str = "#c026d3";

/// Colour of a feasible candidate by its cost rank `t` in [0, 1]: green (cheapest) → red.
fn cost_colour(t: f64) -> String {
    let t = t.clamp(0.0, 1.0);
    let (r, g) = if t < 0.5 { (510.0 * t, 200.0) } else { (255.0, 200.0 * (2.0 - 2.0 * t)) };
    format!("rgba({:.0},{:.0},40,0.55)", r, g)
}

/// Adds candidate `index` to the current path.
fn trace_candidate(ctx: &CanvasRenderingContext2d, plan: &Plan, index: usize, view: &ViewTransform) {
    let c = &plan.candidates;
    for k in 0..c.points {
        let p = view.to_px(DVec2::new(c.x[index * c.points + k], c.y[index * c.points + k]));
        if k == 0 {
            ctx.move_to(p.x, p.y);
        } else {
            ctx.line_to(p.x, p.y);
        }
    }
}

/// Draws every feasible candidate coloured by its cost rank (and the infeasible ones in grey
/// when `show_infeasible`), then the chosen trajectory on top.
pub fn fan(
    ctx: &CanvasRenderingContext2d,
    plan: &Plan,
    view: &ViewTransform,
    dpr: f64,
    show_infeasible: bool,
) {
    let c = &plan.candidates;
    if show_infeasible {
        ctx.set_stroke_style_str("rgba(128,128,128,0.35)");
        ctx.set_line_width(dpr);
        ctx.begin_path();
        for i in (0..c.count).filter(|&i| c.failure[i].is_some()) {
            trace_candidate(ctx, plan, i, view);
        }
        ctx.stroke();
    }
    let mut feasible: Vec<usize> = (0..c.count).filter(|&i| c.failure[i].is_none()).collect();
    // Rank, not raw cost: totals span many orders of magnitude between weight sets. The most
    // expensive bucket is drawn first so the cheap (green) ones stay visible on top.
    feasible.sort_by(|&a, &b| c.total[b].total_cmp(&c.total[a]).then(a.cmp(&b)));
    ctx.set_line_width(1.2 * dpr);
    let per_bucket = feasible.len().div_ceil(COST_BUCKETS).max(1);
    for (bucket, members) in feasible.chunks(per_bucket).enumerate() {
        let rank = bucket as f64 / (feasible.len().div_ceil(per_bucket).max(2) - 1) as f64;
        ctx.set_stroke_style_str(&cost_colour(1.0 - rank));
        ctx.begin_path();
        for &i in members {
            trace_candidate(ctx, plan, i, view);
        }
        ctx.stroke();
    }
    ctx.set_stroke_style_str(if plan.fallback.is_some() { FALLBACK_STROKE } else { CHOSEN_STROKE });
    ctx.set_line_width(3.5 * dpr);
    ctx.begin_path();
    trace_candidate(ctx, plan, plan.chosen, view);
    ctx.stroke();
}
