//! Drawing the race around the ego's plan: interaction zones, the opponents and the predictions
//! the ego plans against, car bodies, and where a collision happened.

use glam::DVec2;
use wasm_bindgen::JsValue;
use web_sys::CanvasRenderingContext2d;

use super::race::Race;
use crate::geometry::Frenet;
use crate::planner::Prediction;
use crate::sim::collision::Footprint;
use crate::sim::zone::{ZONE_AHEAD_M, ZONE_BEHIND_M};
use crate::sim::{Event, EventKind, Role, Setup};
use crate::view::ViewTransform;

/// Fill of the ego's body.
pub const EGO_FILL: &str = "#0f766e";
/// Fill of an opponent's body: orange, apart from the ego's teal and the fan's greens and reds.
pub const OPPONENT_FILL: &str = "#ea580c";
/// Dashes of an opponent's predicted trajectory.
pub const PREDICTION_STROKE: &str = "rgba(234,88,12,0.9)";
/// Dots of a reactive opponent's predicted answer to the ego's plan: fainter than its plan, which
/// it follows for the first step.
pub const ANSWER_STROKE: &str = "rgba(234,88,12,0.55)";
/// The interaction zone's shading: light enough that the edges and the fan show through.
const ZONE_FILL: &str = "rgba(245,158,11,0.16)";
/// The collision marker.
const COLLISION_STROKE: &str = "#dc2626";
/// Spacing of the samples along a zone's edges, m.
const ZONE_STEP_M: f64 = 2.0;

/// Shades each opponent's interaction zone: the full track width from 50 m behind the opponent
/// (as drawn `fraction` through the step) to 20 m ahead, between the edges of the track there.
pub fn zones(ctx: &CanvasRenderingContext2d, race: &Race, fraction: f64, view: &ViewTransform) {
    let opponent_s = opponents(race).map(|car| race.drawn_state(car, fraction).s);
    zone_bands(ctx, race.world.setup(), opponent_s, view);
}

/// Shades the interaction zone of an opponent at each arc length in `opponent_s` (m).
pub fn zone_bands(
    ctx: &CanvasRenderingContext2d,
    setup: &Setup,
    opponent_s: impl Iterator<Item = f64>,
    view: &ViewTransform,
) {
    let reference = &setup.ego_reference;
    let line = reference.line();
    let samples = ((ZONE_BEHIND_M + ZONE_AHEAD_M) / ZONE_STEP_M).ceil() as usize;
    ctx.set_fill_style_str(ZONE_FILL);
    for s_opp in opponent_s {
        let at =
            |k: usize| s_opp - ZONE_BEHIND_M + (ZONE_BEHIND_M + ZONE_AHEAD_M) * k as f64 / samples as f64;
        ctx.begin_path();
        // Left edge forwards, then the right edge back: one closed band.
        let left = (0..=samples).map(|k| {
            let s = at(k);
            line.to_cartesian(Frenet { s, n: reference.road(s).w_left })
        });
        let right = (0..=samples).rev().map(|k| {
            let s = at(k);
            line.to_cartesian(Frenet { s, n: -reference.road(s).w_right })
        });
        let outline: Vec<DVec2> = left.chain(right).collect();
        super::render::trace_loop(ctx, view, &outline);
        ctx.fill();
    }
}

/// Draws, as a dashed polyline, how the ego's planner predicts each opponent over its horizon
/// (`Car::prediction` with the setup's prediction kind), and dotted, under the `response`
/// prediction, each nearby reactive opponent's predicted answer to the ego's plan: together
/// exactly what the ego plans against. Nothing once the run is over: no one plans then.
pub fn predictions(ctx: &CanvasRenderingContext2d, race: &Race, view: &ViewTransform, dpr: f64) {
    if race.world.end.is_some() {
        return;
    }
    let setup = race.world.setup();
    let times = setup.config.times();
    ctx.set_line_width(2.0 * dpr);
    set_dash(ctx, 5.0 * dpr, 4.0 * dpr);
    ctx.set_stroke_style_str(PREDICTION_STROKE);
    for car in opponents(race) {
        path(ctx, setup, &car.prediction(&times, setup.prediction, &setup.ego_reference), view);
    }
    set_dash(ctx, 1.5 * dpr, 3.5 * dpr);
    ctx.set_stroke_style_str(ANSWER_STROKE);
    for (_, answer) in race.world.ego_answers() {
        path(ctx, setup, answer, view);
    }
    let _ = ctx.set_line_dash(&js_sys::Array::new());
}

/// Dashes of `on` px drawn, `off` px gap.
fn set_dash(ctx: &CanvasRenderingContext2d, on: f64, off: f64) {
    let _ = ctx.set_line_dash(&js_sys::Array::of2(&JsValue::from(on), &JsValue::from(off)));
}

/// Strokes a prediction's stations as a polyline on the ego's raceline.
fn path(ctx: &CanvasRenderingContext2d, setup: &Setup, prediction: &Prediction, view: &ViewTransform) {
    let line = setup.ego_reference.line();
    ctx.begin_path();
    let points = prediction.s.iter().zip(&prediction.n).map(|(&s, &n)| line.to_cartesian(Frenet { s, n }));
    super::render::trace_path(ctx, view, points);
    ctx.stroke();
}

/// Draws every car as drawn `fraction` through the step: opponents first, the ego on top.
pub fn cars(ctx: &CanvasRenderingContext2d, race: &Race, fraction: f64, view: &ViewTransform, dpr: f64) {
    let setup = race.world.setup();
    for car in opponents(race) {
        body(ctx, &car.footprint(setup, &race.drawn_state(car, fraction)), OPPONENT_FILL, view, dpr);
    }
    let ego = race.world.ego();
    body(ctx, &ego.footprint(setup, &race.drawn_state(ego, fraction)), EGO_FILL, view, dpr);
}

/// Draws one car body: its footprint filled in `fill` with a thin white outline.
pub fn body(ctx: &CanvasRenderingContext2d, print: &Footprint, fill: &str, view: &ViewTransform, dpr: f64) {
    ctx.begin_path();
    super::render::trace_loop(ctx, view, &print.corners());
    ctx.set_fill_style_str(fill);
    ctx.fill();
    ctx.set_stroke_style_str("#ffffff");
    ctx.set_line_width(dpr);
    ctx.stroke();
}

/// Marks each collision of the run with a red ring and cross between the two cars' centres at
/// contact; drawn from the events, so it stays after the run has ended.
pub fn collisions(ctx: &CanvasRenderingContext2d, race: &Race, view: &ViewTransform, dpr: f64) {
    rings(ctx, &collision_marks(race, view, dpr), dpr);
}

/// Draws collision markers at `marks` (device-px centre and radius).
pub fn rings(ctx: &CanvasRenderingContext2d, marks: &[(DVec2, f64)], dpr: f64) {
    ctx.set_line_width(3.0 * dpr);
    ctx.set_stroke_style_str(COLLISION_STROKE);
    for &(centre, r) in marks {
        ctx.begin_path();
        let _ = ctx.arc(centre.x, centre.y, r, 0.0, std::f64::consts::TAU);
        let d = r * std::f64::consts::FRAC_1_SQRT_2;
        ctx.move_to(centre.x - d, centre.y - d);
        ctx.line_to(centre.x + d, centre.y + d);
        ctx.move_to(centre.x + d, centre.y - d);
        ctx.line_to(centre.x - d, centre.y + d);
        ctx.stroke();
    }
}

/// Device-pixel centre and radius of each collision marker: midway between the two cars'
/// centres at contact, at least 12 CSS px across and at least the cars' size when zoomed in.
pub fn collision_marks(race: &Race, view: &ViewTransform, dpr: f64) -> Vec<(DVec2, f64)> {
    collision_marks_until(&race.world.events, f64::INFINITY, view, dpr)
}

/// [`collision_marks`] of the collisions among `events` that happened by `time_s` (s).
pub fn collision_marks_until(
    events: &[Event],
    time_s: f64,
    view: &ViewTransform,
    dpr: f64,
) -> Vec<(DVec2, f64)> {
    let r = (12.0 * dpr).max(4.0 * view.scale);
    events
        .iter()
        .filter(|event| event.time_s <= time_s)
        .filter_map(|event| match event.kind {
            EventKind::Collision { positions: [a, b], .. } => {
                Some((view.to_px(0.5 * (DVec2::from(a) + DVec2::from(b))), r))
            }
            _ => None,
        })
        .collect()
}

/// The opponents of the race (every car but the ego).
fn opponents(race: &Race) -> impl Iterator<Item = &crate::sim::Car> {
    race.world.cars.iter().filter(|c| matches!(c.role, Role::Opponent(_)))
}
