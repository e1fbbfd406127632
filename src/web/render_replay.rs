//! Drawing a recorded step: the scene as it was at that step, from its [`Frame`] alone (beside
//! the fixed setup and the events, which only grow), so a replay cannot drift from what was
//! shown live. The candidate fan is not recorded; the chosen trajectory is.

use wasm_bindgen::JsValue;
use web_sys::CanvasRenderingContext2d;

use super::render_plan::{CHOSEN_STROKE, FALLBACK_STROKE};
use super::render_race::{self, EGO_FILL, OPPONENT_FILL, PREDICTION_STROKE};
use crate::history::{CarFrame, Frame, point};
use crate::sim::collision::Footprint;
use crate::sim::{Event, Setup};
use crate::view::ViewTransform;

/// Draws `frame` as the live view draws its step at fraction 0: zones, the chosen trajectory,
/// the predictions, the cars (the ego on top) and the collisions that had happened by then.
pub fn frame(
    ctx: &CanvasRenderingContext2d,
    setup: &Setup,
    events: &[Event],
    frame: &Frame,
    view: &ViewTransform,
    dpr: f64,
) {
    let opponents = || frame.cars.iter().filter(|c| !c.ego);
    render_race::zone_bands(ctx, setup, opponents().map(|c| c.drawn.s), view);
    ctx.set_stroke_style_str(if frame.fallback { FALLBACK_STROKE } else { CHOSEN_STROKE });
    ctx.set_line_width(3.5 * dpr);
    polyline(ctx, &frame.chosen, view);
    let dash = js_sys::Array::of2(&JsValue::from(5.0 * dpr), &JsValue::from(4.0 * dpr));
    let _ = ctx.set_line_dash(&dash);
    ctx.set_stroke_style_str(PREDICTION_STROKE);
    ctx.set_line_width(2.0 * dpr);
    for car in opponents() {
        polyline(ctx, &car.prediction, view);
    }
    let _ = ctx.set_line_dash(&js_sys::Array::new());
    for car in opponents() {
        render_race::body(ctx, &footprint(setup, car), OPPONENT_FILL, view, dpr);
    }
    render_race::body(ctx, &footprint(setup, frame.ego()), EGO_FILL, view, dpr);
    let marks = render_race::collision_marks_until(events, frame.time_s(), view, dpr);
    render_race::rings(ctx, &marks, dpr);
}

/// The footprint of `car` as drawn at its recorded step.
pub fn footprint(setup: &Setup, car: &CarFrame) -> Footprint {
    let reference = if car.ego { &setup.ego_reference } else { &setup.opponent_reference };
    Footprint::of(reference, &car.drawn, car.length_m, car.width_m)
}

/// Strokes the recorded `points` (m) as one open path.
fn polyline(ctx: &CanvasRenderingContext2d, points: &[[f32; 2]], view: &ViewTransform) {
    ctx.begin_path();
    super::render::trace_path(ctx, view, points.iter().map(|&p| point(p)));
    ctx.stroke();
}
