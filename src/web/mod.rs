//! The wasm-bindgen API the page calls: load tracks, size the canvas, draw, race.
//!
//! A thin shell over the library: parsing and geometry live in `track`, the simulation in
//! `sim`, the drawing in [`render`], [`render_plan`], [`render_race`] and (a recorded step of
//! the race's [`crate::history`], while scrubbed back) [`render_replay`]. Errors come back to
//! JavaScript as `Error` objects whose message names the file, line and column (or the scenario
//! field); a failed load leaves the current track untouched.

mod bench;
mod camera;
mod compare;
mod driving;
mod evaluation;
mod export;
mod policy;
mod race;
mod render;
mod render_ghost;
mod render_plan;
mod render_race;
mod render_replay;
mod scrub;
mod share;
mod training;

use std::cell::Cell;
use std::sync::Arc;

use glam::DVec2;
use wasm_bindgen::prelude::*;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use crate::geometry::SmoothLoop;
use crate::planner::{PlannerConfig, WeightSet};
use crate::rl::PolicySelector;
use crate::sim::{Car, Mode, Setup};
use crate::track::speed_profile::{self, SpeedProfile};
use crate::track::{Track, shipped};
use crate::vehicle::Vehicle;
use crate::view::{Camera, ViewTransform};
use race::Race;
pub use render::Theme;

/// Free canvas border around the drawn track, CSS pixels.
const MARGIN_CSS_PX: f64 = 16.0;
/// Half the span shown around the car when the camera follows it, m.
const FOLLOW_HALF_SPAN_M: f64 = 130.0;
/// Spacing of the speed-profile samples drawn along the raceline, m.
const PROFILE_STEP_M: f64 = 2.0;

/// The raceline as drawn: points and the ego preset's speed at each.
pub struct RacelineView {
    /// Sample positions, m.
    pub points: Vec<DVec2>,
    /// Speed profile at those samples.
    pub profile: SpeedProfile,
}

/// A loaded track with what the page derives from it (computed once, drawn every frame).
struct Loaded {
    track: Track,
    /// Left and right edge points, m.
    edges: [Vec<DVec2>; 2],
    /// Bounding box of the edges, m.
    bounds: crate::geometry::Bounds,
    raceline: Result<RacelineView, String>,
    /// The race on this track (none without a raceline).
    race: Option<Race>,
}

/// The sandbox behind one canvas: the loaded track and how it is drawn.
#[wasm_bindgen]
pub struct Sandbox {
    canvas: HtmlCanvasElement,
    ctx: CanvasRenderingContext2d,
    loaded: Option<Loaded>,
    vehicle: Vehicle,
    device_pixel_ratio: f64,
    theme: Theme,
    show_raceline: bool,
    /// Show infeasible candidates (grey) as well as the feasible ones.
    show_infeasible: bool,
    /// Camera follows the car (else the whole track is shown).
    follow: bool,
    /// Weights the ego plans with outside mode rl (kept across track changes).
    weights: WeightSet,
    /// The policy of mode rl, once loaded.
    policy: Option<Arc<PolicySelector>>,
    /// The lookahead shield's horizon over mode rl's policy, s, when on (kept across races).
    shield_s: Option<f64>,
    /// The ego is in mode rl (kept across track changes; needs `policy`).
    rl: bool,
    /// The mode of the comparison ghost, when Compare is on (kept across races and tracks).
    compare: Option<Mode>,
    /// The user's zoom and pan (reset with each track).
    camera: Camera,
    /// The step fraction last drawn, so probes report where things are on screen.
    fraction: Cell<f64>,
}

#[wasm_bindgen]
impl Sandbox {
    /// Binds to `canvas`; fails if it has no 2D context.
    #[wasm_bindgen(constructor)]
    pub fn new(canvas: HtmlCanvasElement) -> Result<Sandbox, JsError> {
        let ctx = canvas
            .get_context("2d")
            .map_err(|_| JsError::new("canvas: getContext('2d') threw"))?
            .ok_or_else(|| JsError::new("canvas: no 2D context available"))?
            .dyn_into::<CanvasRenderingContext2d>()
            .map_err(|_| JsError::new("canvas: context is not a CanvasRenderingContext2d"))?;
        Ok(Sandbox {
            canvas,
            ctx,
            loaded: None,
            vehicle: Vehicle::ego_preset(),
            device_pixel_ratio: 1.0,
            theme: Theme::Light,
            show_raceline: true,
            show_infeasible: false,
            follow: true,
            weights: WeightSet::NR,
            policy: None,
            shield_s: None,
            rl: false,
            compare: None,
            camera: Camera::default(),
            fraction: Cell::new(0.0),
        })
    }

    /// Parses `text` (project JSON or racetrack-database CSV) labelled `file` and makes it the
    /// current track, with the default race on it (the ego at s = 0 in the current mode, one
    /// reactive opponent 60 m ahead). The track's id in scenarios is the file's stem. On
    /// error the current track stays and the error names file, line, column.
    #[wasm_bindgen(js_name = loadTrack)]
    pub fn load_track(&mut self, file: &str, text: &str) -> Result<(), JsError> {
        let track = Track::parse(file, text).map_err(|e| JsError::new(&e.to_string()))?;
        // The setup optimises the raceline once; its reference line serves both the drawing
        // (full-limit speeds) and every car's planner.
        let setup =
            Setup::new(&shipped::id_from_path(file), track.clone(), PlannerConfig::default()).map(Arc::new);
        let raceline = setup.as_ref().map(|s| raceline_view(&track, &self.vehicle, s.ego_reference.line()));
        // Race::new keeps the policy only in mode rl.
        let (mode, policy) = (if self.rl { Mode::Rl } else { race::mode_of(self.weights) }, self.rl_choice());
        let mut race = match &setup {
            Ok(setup) => Some(Race::paper(Arc::clone(setup), mode, policy).map_err(|e| JsError::new(&e))?),
            Err(_) => None,
        };
        if let Some(race) = race.as_mut() {
            self.attach_ghost(race);
        }
        let edges = [track.left_edge(), track.right_edge()];
        let bounds = track.bounds();
        self.loaded = Some(Loaded { track, edges, bounds, raceline: raceline.map_err(Clone::clone), race });
        self.camera = Camera::default();
        Ok(())
    }

    /// Why the current track has no raceline (e.g. too narrow for the car), or "" when it has one.
    #[wasm_bindgen(js_name = racelineProblem)]
    pub fn raceline_problem(&self) -> String {
        match self.loaded.as_ref().map(|l| &l.raceline) {
            Some(Err(why)) => why.clone(),
            _ => String::new(),
        }
    }

    /// Lap time of the ego preset on the raceline, s (NaN without a raceline).
    #[wasm_bindgen(js_name = racelineLapTime)]
    pub fn raceline_lap_time(&self) -> f64 {
        self.raceline().map_or(f64::NAN, |r| r.profile.lap_time_s)
    }

    /// Name of the current track, or an empty string before the first load.
    #[wasm_bindgen(js_name = trackName)]
    pub fn track_name(&self) -> String {
        self.track().map(|t| t.name().to_owned()).unwrap_or_default()
    }

    /// Centreline length of the current track, m (0 before the first load).
    #[wasm_bindgen(js_name = trackLength)]
    pub fn track_length(&self) -> f64 {
        self.track().map_or(0.0, Track::length)
    }

    /// Sets the canvas backing store to `css_width` × `css_height` CSS px at `device_pixel_ratio`
    /// device px per CSS px, so lines stay sharp on HiDPI screens.
    pub fn resize(&mut self, css_width: f64, css_height: f64, device_pixel_ratio: f64) {
        let dpr =
            if device_pixel_ratio.is_finite() && device_pixel_ratio > 0.0 { device_pixel_ratio } else { 1.0 };
        self.device_pixel_ratio = dpr;
        self.canvas.set_width((css_width.max(1.0) * dpr).round() as u32);
        self.canvas.set_height((css_height.max(1.0) * dpr).round() as u32);
    }

    /// Chooses the colour scheme: dark when `dark` is true.
    #[wasm_bindgen(js_name = setDarkTheme)]
    pub fn set_dark_theme(&mut self, dark: bool) {
        self.theme = if dark { Theme::Dark } else { Theme::Light };
    }

    /// Shows or hides the speed-coloured raceline and its legend.
    #[wasm_bindgen(js_name = setShowRaceline)]
    pub fn set_show_raceline(&mut self, show: bool) {
        self.show_raceline = show;
    }

    /// Draws the current track, the cars `fraction` (0..1) of the way through the current
    /// step, the interaction zones, the ego's candidate fan, the opponents' predictions and any
    /// collision (or only the background before the first load). Scrubbed back to a recorded
    /// step, draws that step instead (`fraction` is ignored; no fan, the chosen trajectory).
    pub fn render(&self, fraction: f64) {
        let fraction = if fraction.is_finite() { fraction.clamp(0.0, 1.0) } else { 0.0 };
        self.fraction.set(fraction);
        render::clear(&self.ctx, self.size_px(), self.theme);
        if let (Some(loaded), Some(view)) = (self.loaded.as_ref(), self.view()) {
            render::track(
                &self.ctx,
                &loaded.track,
                &loaded.edges,
                &view,
                self.device_pixel_ratio,
                self.theme,
            );
            if let Some(raceline) = self.raceline().filter(|_| self.show_raceline) {
                render::raceline(&self.ctx, raceline, &view, self.device_pixel_ratio);
                render::speed_legend(
                    &self.ctx,
                    &raceline.profile,
                    self.size_px(),
                    self.device_pixel_ratio,
                    self.theme,
                );
            }
            if let Some((race, frame)) = self.race().and_then(|r| Some((r, r.replay()?))) {
                let (setup, events) = (race.world.setup(), &race.world.events);
                render_replay::frame(&self.ctx, setup, events, frame, &view, self.device_pixel_ratio);
            } else if let Some(race) = self.race() {
                let dpr = self.device_pixel_ratio;
                render_race::zones(&self.ctx, race, fraction, &view);
                if let Some(plan) = &race.world.ego().plan {
                    render_plan::fan(&self.ctx, plan, &view, dpr, self.show_infeasible);
                }
                // Opponents and the ego over the fan and predictions, so each body shows whole.
                render_race::predictions(&self.ctx, race, &view, dpr);
                // The comparison ghost under the race's cars: the race stays the one in front.
                if let Some(ghost) = &race.ghost {
                    render_ghost::ghost(&self.ctx, &ghost.world, fraction, &view, dpr);
                }
                render_race::cars(&self.ctx, race, fraction, &view, dpr);
                render_race::collisions(&self.ctx, race, &view, dpr);
            }
        }
    }

    /// Device-pixel positions `[x0, y0, x1, y1, ...]` of `count` evenly spaced points on the
    /// left and then the right edge as drawn; the page tests read pixels there.
    #[wasm_bindgen(js_name = edgeProbePoints)]
    pub fn edge_probe_points(&self, count: usize) -> Vec<f64> {
        let (Some(loaded), Some(view)) = (self.loaded.as_ref(), self.view()) else { return Vec::new() };
        let mut out = Vec::with_capacity(4 * count);
        for edge in &loaded.edges {
            for k in 0..count {
                let p = view.to_px(edge[k * edge.len() / count.max(1)]);
                out.extend([p.x, p.y]);
            }
        }
        out
    }

    /// `[x, y, r, g, b, ...]`: device-pixel positions of `count` raceline samples and the speed
    /// colour each is drawn in; the page tests read pixels there.
    #[wasm_bindgen(js_name = racelineProbe)]
    pub fn raceline_probe(&self, count: usize) -> Vec<f64> {
        let (Some(raceline), Some(view)) = (self.raceline(), self.view()) else { return Vec::new() };
        let (lo, hi) = (raceline.profile.v_min(), raceline.profile.v_max());
        let n = raceline.points.len();
        let mut out = Vec::with_capacity(5 * count);
        for k in 0..count {
            let i = k * n / count.max(1);
            let p = view.to_px(raceline.points[i]);
            let [r, g, b] = render::speed_rgb(render::speed_bucket(raceline.profile.v[i], lo, hi));
            out.extend([p.x, p.y, f64::from(r), f64::from(g), f64::from(b)]);
        }
        out
    }
}

impl Sandbox {
    fn track(&self) -> Option<&Track> {
        self.loaded.as_ref().map(|l| &l.track)
    }

    fn raceline(&self) -> Option<&RacelineView> {
        self.loaded.as_ref().and_then(|l| l.raceline.as_ref().ok())
    }

    fn size_px(&self) -> DVec2 {
        DVec2::new(f64::from(self.canvas.width()), f64::from(self.canvas.height()))
    }

    fn race(&self) -> Option<&Race> {
        self.loaded.as_ref().and_then(|l| l.race.as_ref())
    }

    fn race_mut(&mut self) -> Option<&mut Race> {
        self.loaded.as_mut().and_then(|l| l.race.as_mut())
    }

    /// The ego, when there is a race.
    fn ego(&self) -> Option<&Car> {
        self.race().map(|r| r.world.ego())
    }

    fn view(&self) -> Option<ViewTransform> {
        let bounds = self.loaded.as_ref()?.bounds;
        let margin = MARGIN_CSS_PX * self.device_pixel_ratio;
        if self.follow
            && let Some(race) = self.race()
        {
            // Scrubbed back, the camera follows the ego as it was at the replayed step.
            let state = race.replay().map_or(race.world.ego().state, |f| f.ego().state);
            let line = race.world.setup().ego_reference.line();
            let centre = line.to_cartesian(crate::geometry::Frenet { s: state.s, n: state.n });
            let half = DVec2::splat(FOLLOW_HALF_SPAN_M);
            let around = crate::geometry::Bounds { min: centre - half, max: centre + half };
            return Some(
                self.camera.apply(ViewTransform::fit(around, self.size_px(), margin), self.size_px()),
            );
        }
        Some(self.camera.apply(ViewTransform::fit(bounds, self.size_px(), margin), self.size_px()))
    }
}

/// The raceline `path` with the vehicle's speed profile on it.
fn raceline_view(track: &Track, vehicle: &Vehicle, path: &SmoothLoop) -> RacelineView {
    let samples = speed_profile::samples_along(path, track, PROFILE_STEP_M);
    let profile = speed_profile::compute(&samples, vehicle);
    let points = samples.iter().map(|p| path.position(p.s)).collect();
    RacelineView { points, profile }
}
