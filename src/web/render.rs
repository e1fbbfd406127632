//! Canvas 2D drawing of a track: road surface, edges, dashed centreline, start/finish line.

use glam::DVec2;
use wasm_bindgen::JsValue;
use web_sys::CanvasRenderingContext2d;

use super::RacelineView;
use crate::track::Track;
use crate::track::speed_profile::SpeedProfile;
use crate::view::ViewTransform;

/// Colour scheme of the drawing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Theme {
    /// Dark road on a light background.
    Light,
    /// Light edges on a dark background.
    Dark,
}

struct Palette {
    background: &'static str,
    road: &'static str,
    edge: &'static str,
    centerline: &'static str,
    start_line: &'static str,
}

impl Theme {
    fn palette(self) -> Palette {
        match self {
            Theme::Light => Palette {
                background: "#f4f5f7",
                road: "#b9bec7",
                edge: "#1d2430",
                centerline: "#f2f2f2",
                start_line: "#d4202a",
            },
            Theme::Dark => Palette {
                background: "#12151b",
                road: "#3a404c",
                edge: "#e8ecf2",
                centerline: "#8a93a3",
                start_line: "#ff4d55",
            },
        }
    }
}

/// Fills the whole canvas (`size_px` device px) with the background colour.
pub fn clear(ctx: &CanvasRenderingContext2d, size_px: DVec2, theme: Theme) {
    ctx.set_fill_style_str(theme.palette().background);
    ctx.fill_rect(0.0, 0.0, size_px.x, size_px.y);
}

/// Draws `track` with its `[left, right]` edge points through `view`; line widths are `dpr`
/// device px per CSS px.
pub fn track(
    ctx: &CanvasRenderingContext2d,
    track: &Track,
    edges: &[Vec<DVec2>; 2],
    view: &ViewTransform,
    dpr: f64,
    theme: Theme,
) {
    let palette = theme.palette();
    let [left, right] = edges;

    // Road: the ring between the edges, filled with the even-odd rule so the infield stays clear.
    ctx.begin_path();
    trace_loop(ctx, view, left);
    trace_loop(ctx, view, right);
    ctx.set_fill_style_str(palette.road);
    ctx.fill_with_canvas_winding_rule(web_sys::CanvasWindingRule::Evenodd);

    ctx.set_line_join("round");
    ctx.set_stroke_style_str(palette.edge);
    ctx.set_line_width(2.0 * dpr);
    for edge in [left, right] {
        ctx.begin_path();
        trace_loop(ctx, view, edge);
        ctx.stroke();
    }

    let dash = js_sys::Array::of2(&JsValue::from(6.0 * dpr), &JsValue::from(6.0 * dpr));
    let _ = ctx.set_line_dash(&dash);
    ctx.set_stroke_style_str(palette.centerline);
    ctx.set_line_width(1.0 * dpr);
    ctx.begin_path();
    trace_loop(ctx, view, track.centerline().points());
    ctx.stroke();
    let _ = ctx.set_line_dash(&js_sys::Array::new());

    let (a, b) = track.start_line();
    let (a, b) = (view.to_px(a), view.to_px(b));
    ctx.set_stroke_style_str(palette.start_line);
    ctx.set_line_width(4.0 * dpr);
    ctx.begin_path();
    ctx.move_to(a.x, a.y);
    ctx.line_to(b.x, b.y);
    ctx.stroke();
}

/// Adds the closed polygon through `points` (world metres) to the current path.
pub(super) fn trace_loop<'a>(
    ctx: &CanvasRenderingContext2d,
    view: &ViewTransform,
    points: impl IntoIterator<Item = &'a DVec2>,
) {
    trace_path(ctx, view, points.into_iter().copied());
    ctx.close_path();
}

/// Adds the open polyline through `points` (world metres) to the current path.
pub(super) fn trace_path(
    ctx: &CanvasRenderingContext2d,
    view: &ViewTransform,
    points: impl IntoIterator<Item = DVec2>,
) {
    for (i, p) in points.into_iter().enumerate() {
        let q = view.to_px(p);
        if i == 0 {
            ctx.move_to(q.x, q.y);
        } else {
            ctx.line_to(q.x, q.y);
        }
    }
}

/// Colour of a speed `t` in [0, 1] of the legend's range, as `rgb()` text.
pub fn speed_colour(t: f64) -> String {
    let [r, g, b] = speed_rgb(t);
    format!("rgb({r},{g},{b})")
}

/// Number of colour steps of the raceline (runs of one colour are stroked together).
pub const SPEED_BUCKETS: f64 = 48.0;

/// The colour bucket's centre in [0, 1] of a speed `v` within `lo..hi`, m/s.
pub fn speed_bucket(v: f64, lo: f64, hi: f64) -> f64 {
    let b = ((v - lo) / (hi - lo).max(1e-9) * SPEED_BUCKETS).floor().clamp(0.0, SPEED_BUCKETS - 1.0);
    (b + 0.5) / SPEED_BUCKETS
}

/// A perceptually ordered ramp from blue (slow) through green and yellow to red (fast).
pub fn speed_rgb(t: f64) -> [u8; 3] {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [48.0, 18.0, 160.0]),
        (0.3, [33.0, 145.0, 200.0]),
        (0.55, [60.0, 190.0, 90.0]),
        (0.78, [240.0, 200.0, 30.0]),
        (1.0, [215.0, 30.0, 35.0]),
    ];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let k = STOPS.iter().position(|(x, _)| *x >= t).unwrap_or(STOPS.len() - 1).max(1);
    let ((x0, c0), (x1, c1)) = (STOPS[k - 1], STOPS[k]);
    let u = (t - x0) / (x1 - x0);
    let channel = |i: usize| (c0[i] + (c1[i] - c0[i]) * u).round() as u8;
    [channel(0), channel(1), channel(2)]
}

/// Draws the raceline as segments coloured by the speed profile.
pub fn raceline(ctx: &CanvasRenderingContext2d, raceline: &RacelineView, view: &ViewTransform, dpr: f64) {
    let (lo, hi) = (raceline.profile.v_min(), raceline.profile.v_max());
    let n = raceline.points.len();
    ctx.set_line_width(3.0 * dpr);
    ctx.set_line_cap("round");
    // Neighbouring samples share a colour bucket; stroking runs of one colour keeps the number
    // of canvas calls small.
    let bucket = |i: usize| speed_bucket(raceline.profile.v[i], lo, hi);
    let mut i = 0;
    while i < n {
        let b = bucket(i);
        ctx.set_stroke_style_str(&speed_colour(b));
        ctx.begin_path();
        let start = view.to_px(raceline.points[i]);
        ctx.move_to(start.x, start.y);
        let mut j = i;
        while j < n && bucket(j) == b {
            let q = view.to_px(raceline.points[(j + 1) % n]);
            ctx.line_to(q.x, q.y);
            j += 1;
        }
        ctx.stroke();
        i = j;
    }
}

/// Draws the speed legend (colour bar with min and max, km/h and m/s) in the bottom-left corner.
pub fn speed_legend(
    ctx: &CanvasRenderingContext2d,
    profile: &SpeedProfile,
    size_px: DVec2,
    dpr: f64,
    theme: Theme,
) {
    let palette = theme.palette();
    let (w, h) = (160.0 * dpr, 10.0 * dpr);
    let (x, y) = (12.0 * dpr, size_px.y - 34.0 * dpr);
    for k in 0..64 {
        ctx.set_fill_style_str(&speed_colour((k as f64 + 0.5) / 64.0));
        ctx.fill_rect(x + w * k as f64 / 64.0, y, w / 64.0 + 0.5, h);
    }
    ctx.set_fill_style_str(palette.edge);
    ctx.set_font(&format!("{}px system-ui, sans-serif", (12.0 * dpr).round()));
    let label = |v: f64| format!("{:.0} km/h", v * 3.6);
    ctx.set_text_align("left");
    let _ = ctx.fill_text(&label(profile.v_min()), x, y + h + 13.0 * dpr);
    ctx.set_text_align("right");
    let _ = ctx.fill_text(&label(profile.v_max()), x + w, y + h + 13.0 * dpr);
    ctx.set_text_align("left");
    let _ = ctx.fill_text(&format!("raceline speed · lap {:.2} s", profile.lap_time_s), x, y - 6.0 * dpr);
}
