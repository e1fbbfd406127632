//! Drawing the comparison ghost: its cars half transparent, the ghost ego in violet, and the
//! trajectory it chose dashed, so it reads as "the same race in another mode" beside the real one.

use wasm_bindgen::JsValue;
use web_sys::CanvasRenderingContext2d;

use super::render_race::{OPPONENT_FILL, body};
use crate::geometry::Frenet;
use crate::history::drawn_state;
use crate::sim::World;
use crate::view::ViewTransform;

/// Fill of the ghost ego: violet, apart from the race ego's teal and the opponents' orange.
pub const GHOST_FILL: &str = "#7c3aed";
/// Opacity of everything of the ghost.
const GHOST_ALPHA: f64 = 0.45;

/// Draws the ghost `world` as drawn `fraction` through the step: its opponents, its ego and the
/// ego's chosen trajectory.
pub fn ghost(ctx: &CanvasRenderingContext2d, world: &World, fraction: f64, view: &ViewTransform, dpr: f64) {
    let setup = world.setup();
    ctx.set_global_alpha(GHOST_ALPHA);
    let ego = world.ego();
    if let (Some(plan), None) = (&ego.plan, world.end) {
        let line = setup.ego_reference.line();
        let dash = js_sys::Array::of2(&JsValue::from(3.0 * dpr), &JsValue::from(3.0 * dpr));
        let _ = ctx.set_line_dash(&dash);
        ctx.set_stroke_style_str(GHOST_FILL);
        ctx.set_line_width(2.5 * dpr);
        ctx.begin_path();
        let points = (0..=30).map(|k| {
            let state = plan.state_at(setup.config.horizon_s * f64::from(k) / 30.0);
            line.to_cartesian(Frenet { s: state.s, n: state.n })
        });
        super::render::trace_path(ctx, view, points);
        ctx.stroke();
        let _ = ctx.set_line_dash(&js_sys::Array::new());
    }
    for car in &world.cars[1..] {
        body(ctx, &car.footprint(setup, &drawn_state(world, car, fraction)), OPPONENT_FILL, view, dpr);
    }
    body(ctx, &ego.footprint(setup, &drawn_state(world, ego, fraction)), GHOST_FILL, view, dpr);
    ctx.set_global_alpha(1.0);
}
