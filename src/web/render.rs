//! Canvas 2D drawing of a track: road surface, edges, dashed centreline, start/finish line.

use glam::DVec2;
use wasm_bindgen::JsValue;
use web_sys::CanvasRenderingContext2d;

use crate::track::Track;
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

/// Draws `track` through `view`; line widths are `dpr` device px per CSS px.
pub fn track(ctx: &CanvasRenderingContext2d, track: &Track, view: &ViewTransform, dpr: f64, theme: Theme) {
    let palette = theme.palette();
    let left = track.left_edge();
    let right = track.right_edge();

    // Road: the ring between the edges, filled with the even-odd rule so the infield stays clear.
    ctx.begin_path();
    trace_loop(ctx, view, &left);
    trace_loop(ctx, view, &right);
    ctx.set_fill_style_str(palette.road);
    ctx.fill_with_canvas_winding_rule(web_sys::CanvasWindingRule::Evenodd);

    ctx.set_line_join("round");
    ctx.set_stroke_style_str(palette.edge);
    ctx.set_line_width(2.0 * dpr);
    for edge in [&left, &right] {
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

fn trace_loop(ctx: &CanvasRenderingContext2d, view: &ViewTransform, points: &[DVec2]) {
    for (i, &p) in points.iter().enumerate() {
        let q = view.to_px(p);
        if i == 0 {
            ctx.move_to(q.x, q.y);
        } else {
            ctx.line_to(q.x, q.y);
        }
    }
    ctx.close_path();
}
