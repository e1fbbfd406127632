//! A race's recorded history, for the page's scrub bar and plots: one compact frame per
//! simulated step, enough to redraw the scene as it was (every car's pose, the ego's chosen
//! trajectory, the opponents' predictions) and to plot the race against time, and the cursor
//! of the step on show.
//!
//! Replay reads frames only, so scrubbing can never change the world or its digest. The
//! candidate fan is not recorded (a plan holds thousands of points): replayed steps show the
//! chosen trajectory alone, the live step the whole fan. Pure Rust (no browser types), so it is
//! tested natively as well as in wasm.

use std::collections::VecDeque;

use glam::DVec2;

use crate::geometry::Frenet;
use crate::planner::{FrenetState, PLANNING_STEP_S, WeightSet};
use crate::sim::{Car, Role, World};

/// Most frames kept: about nine laps of the paper's ~450-step lap (a frame is roughly 1 KB,
/// see [`Frame::approx_bytes`]); beyond it the oldest frames are dropped.
pub const MAX_FRAMES: usize = 4096;

/// Values per step in [`History::series`].
pub const SERIES_STRIDE: usize = 7;

/// Weight-set code of `weights` in [`History::series`]: NR 0, AG 1, CD 2, any other 3 (custom).
pub fn set_code(weights: &WeightSet) -> f64 {
    [WeightSet::NR, WeightSet::AG, WeightSet::CD].iter().position(|w| w == weights).map_or(3.0, |i| i as f64)
}

/// One car at the start of a recorded step.
#[derive(Clone, Debug, PartialEq)]
pub struct CarFrame {
    /// Whether it is the ego (its body colour and reference line).
    pub ego: bool,
    /// Its simulated state (what the hooks and plots report).
    pub state: FrenetState,
    /// Its state as drawn at the start of the step (along its plan at t = 0, or `state` once
    /// the run is over), so the replayed body lands on the pixels the live one did.
    pub drawn: FrenetState,
    /// Footprint length, m.
    pub length_m: f64,
    /// Footprint width, m.
    pub width_m: f64,
    /// The ego's prediction of it as drawn, points in m (empty for the ego and once over).
    pub prediction: Vec<[f32; 2]>,
}

/// Everything drawn or plotted for one step.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The world's step count when recorded.
    pub step: usize,
    /// Every car, the ego first.
    pub cars: Vec<CarFrame>,
    /// The ego's chosen trajectory, points in m (f32: sub-millimetre on any track).
    pub chosen: Vec<[f32; 2]>,
    /// The chosen trajectory was a fallback (drawn magenta, as live).
    pub fallback: bool,
    /// The weight set the ego planned this step with, as [`set_code`].
    pub set: f64,
    /// The run was over at this step.
    pub over: bool,
}

impl Frame {
    /// The frame of `world` as it stands.
    pub fn of(world: &World) -> Frame {
        let setup = world.setup();
        let over = world.end.is_some();
        let times = setup.config.times();
        let line = setup.ego_reference.line();
        let xy = |s: f64, n: f64| {
            let p = line.to_cartesian(Frenet { s, n });
            [p.x as f32, p.y as f32]
        };
        let cars = world
            .cars
            .iter()
            .map(|car| {
                let ego = car.role == Role::Ego;
                let prediction = if ego || over {
                    Vec::new()
                } else {
                    let p = car.prediction(&times, setup.prediction, &setup.ego_reference);
                    p.s.iter().zip(&p.n).map(|(&s, &n)| xy(s, n)).collect()
                };
                CarFrame {
                    ego,
                    state: car.state,
                    drawn: drawn_state(world, car, 0.0),
                    length_m: car.length_m,
                    width_m: car.width_m,
                    prediction,
                }
            })
            .collect();
        let ego = world.ego();
        let (chosen, fallback) = match &ego.plan {
            Some(plan) => {
                let c = &plan.candidates;
                let range = plan.chosen * c.points..(plan.chosen + 1) * c.points;
                (range.map(|i| [c.x[i] as f32, c.y[i] as f32]).collect(), plan.fallback.is_some())
            }
            None => (Vec::new(), false),
        };
        let weights = ego.plan.as_ref().map_or(ego.weights, |p| p.weights);
        Frame { step: world.step, cars, chosen, fallback, set: set_code(&weights), over }
    }

    /// Simulated time of the step, s.
    pub fn time_s(&self) -> f64 {
        self.step as f64 * PLANNING_STEP_S
    }

    /// The ego's frame.
    pub fn ego(&self) -> &CarFrame {
        &self.cars[0]
    }

    /// The opponent nearest the ego along the track, if any (as `Race::nearest_gap_m`).
    pub fn nearest_opponent(&self) -> Option<&CarFrame> {
        let s = self.ego().state.s;
        self.cars[1..].iter().min_by(|a, b| (a.state.s - s).abs().total_cmp(&(b.state.s - s).abs()))
    }

    /// Heap and inline size of the frame, bytes (what the memory bound is stated in).
    pub fn approx_bytes(&self) -> usize {
        let points: usize = self.chosen.len() + self.cars.iter().map(|c| c.prediction.len()).sum::<usize>();
        size_of::<Frame>() + self.cars.len() * size_of::<CarFrame>() + points * size_of::<[f32; 2]>()
    }

    /// The plotted values `[time_s, n_ego, n_opp, gap_m, v_ego, v_opp, set]` (m, m/s; the
    /// opponent's entries NaN without one). The gap is s_opp − s_ego.
    fn series_row(&self) -> [f64; SERIES_STRIDE] {
        let ego = &self.ego().state;
        let opp = self.nearest_opponent().map(|c| c.state);
        let o = |f: fn(&FrenetState) -> f64| opp.as_ref().map_or(f64::NAN, f);
        [
            self.time_s(),
            ego.n,
            o(|s| s.n),
            opp.map_or(f64::NAN, |s| s.s - ego.s),
            ego.speed_on_straight(),
            o(FrenetState::speed_on_straight),
            self.set,
        ]
    }
}

/// The state of `car` as drawn `fraction` (0..1) of the way through the current step of
/// `world`: along its plan while running; once the run is over, where it ended.
pub fn drawn_state(world: &World, car: &Car, fraction: f64) -> FrenetState {
    if world.end.is_some() {
        car.state
    } else {
        car.states_at(&[fraction.clamp(0.0, 1.0) * PLANNING_STEP_S])[0]
    }
}

/// The recorded frames of a race, one per step, oldest first, at most [`MAX_FRAMES`], and the
/// step on show.
#[derive(Clone, Debug, Default)]
pub struct History {
    frames: VecDeque<Frame>,
    /// The recorded step shown instead of the live one (None: live).
    cursor: Option<usize>,
    /// Sum of the kept frames' sizes, bytes, kept up to date by `record` (the page reads it
    /// every step).
    bytes: usize,
}

impl History {
    /// Records `world`'s current step, replacing a frame already recorded for it (a live
    /// weight change re-plans the step) and dropping the oldest beyond [`MAX_FRAMES`]. The
    /// view goes live: what changed is the live step.
    pub fn record(&mut self, world: &World) {
        self.cursor = None;
        let frame = Frame::of(world);
        while self.frames.back().is_some_and(|f| f.step >= frame.step) {
            self.bytes -= self.frames.pop_back().map_or(0, |f| f.approx_bytes());
        }
        self.bytes += frame.approx_bytes();
        self.frames.push_back(frame);
        if self.frames.len() > MAX_FRAMES {
            self.bytes -= self.frames.pop_front().map_or(0, |f| f.approx_bytes());
        }
    }

    /// Shows recorded step `step` (clamped to the frames kept) instead of the live one; the
    /// live step itself, or any later one, means live again.
    pub fn scrub_to(&mut self, step: usize) {
        self.cursor = (step < self.last_step()).then(|| step.max(self.first_step()));
    }

    /// The recorded frame shown instead of the live step, while scrubbed back.
    pub fn replay(&self) -> Option<&Frame> {
        self.cursor.and_then(|step| self.frame(step))
    }

    /// The frame on show: the replayed one, else the live step's.
    pub fn shown(&self) -> Option<&Frame> {
        self.replay().or_else(|| self.last())
    }

    /// Number of frames kept.
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// Whether nothing is recorded.
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    /// Step of the oldest frame kept (0 until frames are dropped).
    pub fn first_step(&self) -> usize {
        self.frames.front().map_or(0, |f| f.step)
    }

    /// Step of the newest frame (the live step).
    pub fn last_step(&self) -> usize {
        self.frames.back().map_or(0, |f| f.step)
    }

    /// The frame of `step`, if kept.
    pub fn frame(&self, step: usize) -> Option<&Frame> {
        let frame = self.frames.get(step.checked_sub(self.first_step())?)?;
        (frame.step == step).then_some(frame)
    }

    /// The newest frame.
    pub fn last(&self) -> Option<&Frame> {
        self.frames.back()
    }

    /// [`SERIES_STRIDE`] values per kept step from `from_step` on (see [`Frame`]'s series row),
    /// so the page fetches only what it has not plotted yet.
    pub fn series(&self, from_step: usize) -> Vec<f64> {
        let skip = from_step.saturating_sub(self.first_step());
        self.frames.iter().skip(skip).flat_map(|f| f.series_row()).collect()
    }

    /// Total size of the kept frames, bytes.
    pub fn approx_bytes(&self) -> usize {
        self.bytes
    }
}

/// The position of a recorded point, m.
pub fn point(p: [f32; 2]) -> DVec2 {
    DVec2::new(f64::from(p[0]), f64::from(p[1]))
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::planner::PlannerConfig;
    use crate::sim::{Mode, OpponentKind, Scenario, Setup};
    use crate::track::shipped;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn oval_world() -> World {
        let track = shipped::shipped("oval").unwrap().unwrap();
        let setup = Arc::new(Setup::new("oval", track, PlannerConfig::default()).unwrap());
        World::new(setup, &Scenario::paper("oval", OpponentKind::Reactive, Mode::Nr)).unwrap()
    }

    /// A world stepped `steps` times with every step recorded, and the frames seen live.
    fn recorded(steps: usize) -> (World, History, Vec<Frame>) {
        let (mut world, mut history) = (oval_world(), History::default());
        history.record(&world);
        let mut live = vec![Frame::of(&world)];
        for _ in 0..steps {
            world.step();
            history.record(&world);
            live.push(Frame::of(&world));
        }
        (world, history, live)
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn every_step_is_recorded_as_it_was_and_scrubbing_replays_without_simulating() {
        let (world, mut history, live) = recorded(6);
        assert_eq!((history.len(), history.first_step(), history.last_step()), (7, 0, 6));
        for (k, frame) in live.iter().enumerate() {
            assert_eq!(history.frame(k), Some(frame), "step {k}");
        }
        assert_eq!(live[6].ego().state, world.ego().state);
        assert_eq!(live[6].cars.len(), 2);
        assert!(!live[6].chosen.is_empty() && !live[6].cars[1].prediction.is_empty());
        history.scrub_to(2);
        assert_eq!(history.replay().map(|f| f.step), Some(2));
        assert_eq!(history.shown(), Some(&live[2]));
        // The live step, or past it, is live again; the frame shown is the live one exactly.
        history.scrub_to(6);
        assert!(history.replay().is_none());
        assert_eq!(history.shown(), Some(&live[6]));
        history.scrub_to(usize::MAX);
        assert!(history.replay().is_none());
        // Recording (a step or a re-plan) goes live.
        history.scrub_to(0);
        assert_eq!(history.shown(), Some(&live[0]));
        history.record(&world);
        assert!(history.replay().is_none());
        assert_eq!(history.len(), 7);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_re_plan_re_records_the_step_and_the_series_reports_it() {
        let (mut world, mut history, _) = recorded(1);
        world.set_ego_weights(WeightSet::AG);
        history.record(&world);
        assert_eq!(history.len(), 2);
        let series = history.series(0);
        assert_eq!(series.len(), 2 * SERIES_STRIDE);
        let (nr, ag) = (&series[..SERIES_STRIDE], &series[SERIES_STRIDE..]);
        assert_eq!((nr[6], ag[6]), (0.0, 1.0));
        assert_eq!(ag[0], PLANNING_STEP_S);
        let (ego, opp) = (world.ego().state, world.cars[1].state);
        assert_eq!(ag[1..6], [ego.n, opp.n, opp.s - ego.s, ego.speed_on_straight(), opp.speed_on_straight()]);
        assert_eq!(history.series(1), ag);
        assert_eq!(set_code(&WeightSet::CD), 2.0);
        let custom = WeightSet::from_array([1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!(set_code(&custom), 3.0);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn the_history_keeps_at_most_max_frames_dropping_the_oldest() {
        let mut world = oval_world();
        let mut history = History::default();
        // Recording the same world under successive step numbers exercises the bound without
        // simulating thousands of steps.
        for step in 0..MAX_FRAMES + 10 {
            world.step = step;
            history.record(&world);
        }
        assert_eq!(history.len(), MAX_FRAMES);
        assert_eq!((history.first_step(), history.last_step()), (10, MAX_FRAMES + 9));
        assert!(history.frame(9).is_none());
        assert_eq!(history.frame(10).map(|f| f.step), Some(10));
        history.scrub_to(0);
        assert_eq!(history.replay().map(|f| f.step), Some(10), "clamped to the oldest kept");
        assert_eq!(history.series(0).len(), MAX_FRAMES * SERIES_STRIDE);
        let bytes = history.approx_bytes();
        assert!(bytes < 8 << 20, "{bytes} bytes for {MAX_FRAMES} frames");
        assert_eq!(bytes, history.frames.iter().map(Frame::approx_bytes).sum::<usize>(), "running total");
    }
}
