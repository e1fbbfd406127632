//! The sampling-based Frenet planner of the paper's Section II-A, in four stages:
//! start state → end-state sampling with quartic (longitudinal) and quintic (lateral)
//! polynomials → Cartesian conversion with the five hard checks at every point → the
//! five-term cost over the feasible candidates, cheapest chosen.
//!
//! Candidates are stored as a structure of arrays so the page can draw and explain all of
//! them: points, status (first failed check and where), each cost term and the total.

mod evaluate;
pub mod fixture;
mod group;
mod lane_exp;
mod lanes;
mod limits;
mod polynomial;
mod prediction;
mod reference;
mod sampling;
mod scale_overrides;
pub mod violation;
mod weights;

pub use evaluate::{
    CostScales, PointKinematics, Station, TermCosts, first_failed_check, kinematics, pinch_room,
    recovery_band, utilisation,
};
pub use polynomial::Polynomial;
pub use prediction::Prediction;
pub use reference::{ReferenceLine, RoadPoint};
pub use weights::WeightSet;

use crate::vehicle::Vehicle;

/// The paper's fixed planning step: simulated time between two plans, s.
pub const PLANNING_STEP_S: f64 = 0.35;

/// Sampling grid and horizon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerConfig {
    /// Horizon T, s.
    pub horizon_s: f64,
    /// Points per candidate on an even time grid including 0 and T.
    pub points: usize,
    /// Lateral end offsets (including the raceline's own, n = 0).
    pub lateral_samples: usize,
    /// End speeds (including the raceline's speed at T).
    pub speed_samples: usize,
    /// Lowest sampled end speed, m/s.
    pub v_end_min_mps: f64,
    /// Add a second set of as many candidates whose end speeds are spread narrowly around the
    /// raceline's (−12 to +6 m/s of it), doubling the grid as the TUMRT planner's relative set.
    pub relative: bool,
    /// Add the pace groups: longitudinal profiles that pass through the raceline speed
    /// profile's speed at T/2 and its speed and acceleration at T (at 100, 97 and 94 % of it),
    /// each with the full lateral set. A quartic must reach its end speed with one parabola of
    /// acceleration, so before a braking zone it starts braking early; these can hold speed
    /// and then brake at the limit as the profile does (Yas Marina, NR: 154.4 → 152.0 s).
    pub pace: bool,
    /// The scalings inside the cost terms.
    pub costs: CostScales,
}

impl Default for PlannerConfig {
    fn default() -> PlannerConfig {
        PlannerConfig {
            horizon_s: 3.0,
            points: 30,
            lateral_samples: 15,
            speed_samples: 40,
            v_end_min_mps: 1.0,
            relative: false,
            pace: true,
            costs: CostScales::default(),
        }
    }
}

impl PlannerConfig {
    /// The time of each trajectory point, s.
    pub fn times(&self) -> Vec<f64> {
        let last = (self.points - 1) as f64;
        (0..self.points).map(|k| self.horizon_s * k as f64 / last).collect()
    }

    /// Number of candidates one plan evaluates without a previous plan (a continuation of the
    /// previous plan adds one more lateral set and its own lateral motion).
    pub fn candidates(&self) -> usize {
        let pace = if self.pace { sampling::PACE_FACTORS.len() } else { 0 };
        self.lateral_samples * (self.speed_samples * if self.relative { 2 } else { 1 } + pace)
    }

    /// Checks the grid: at least 2 samples each way, at least 3 points, a positive horizon.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.horizon_s.is_finite() && self.horizon_s > 0.0) {
            return Err(format!("horizon {} s must be positive", self.horizon_s));
        }
        if self.points < 3 || self.lateral_samples < 2 || self.speed_samples < 2 {
            return Err(format!(
                "grid {}x{} with {} points: need at least 2x2 and 3 points",
                self.lateral_samples, self.speed_samples, self.points
            ));
        }
        Ok(())
    }
}

/// A vehicle's state in the Frenet frame of the reference line.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrenetState {
    /// Arc length, m (may run past one lap; wrapped for lookups).
    pub s: f64,
    /// ds/dt, m/s.
    pub s_dot: f64,
    /// d²s/dt², m/s².
    pub s_ddot: f64,
    /// Lateral offset (positive left), m.
    pub n: f64,
    /// dn/dt, m/s.
    pub n_dot: f64,
    /// d²n/dt², m/s².
    pub n_ddot: f64,
}

impl FrenetState {
    /// The state at time `t` (s) of the trajectory s = `lon`(t), n = `lat`(t).
    pub fn along(lon: &Polynomial, lat: &Polynomial, t: f64) -> FrenetState {
        let ([s, s_dot, s_ddot], [n, n_dot, n_ddot]) = (lon.eval(t), lat.eval(t));
        FrenetState { s, s_dot, s_ddot, n, n_dot, n_ddot }
    }

    /// Speed ignoring the reference line's curvature, m/s (used for predictions).
    pub fn speed_on_straight(&self) -> f64 {
        libm::hypot(self.s_dot, self.n_dot)
    }

    /// Ground speed where the reference line has curvature `kappa` (1/m): √(((1 − κn)ṡ)² + ṅ²),
    /// m/s.
    pub fn speed(&self, kappa: f64) -> f64 {
        libm::hypot((1.0 - kappa * self.n) * self.s_dot, self.n_dot)
    }
}

/// The five hard checks, in the order they are tested at each point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Check {
    /// |κ| ≤ κ_max.
    Curvature,
    /// 0 < v ≤ v_max (and progress along the line).
    Speed,
    /// Inside the track by the vehicle's clearance.
    TrackLimits,
    /// ã_x ≤ engine limit.
    Engine,
    /// gg utilisation ≤ 1.
    Acceleration,
}

impl Check {
    /// Every check, in test order.
    pub const ALL: [Check; 5] =
        [Check::Curvature, Check::Speed, Check::TrackLimits, Check::Engine, Check::Acceleration];

    /// Short name for displays and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Check::Curvature => "curvature",
            Check::Speed => "speed",
            Check::TrackLimits => "track_limits",
            Check::Engine => "engine",
            Check::Acceleration => "acceleration",
        }
    }
}

/// A candidate's first failed check and the index of the point where it failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Failure {
    /// Which check.
    pub check: Check,
    /// Trajectory point index.
    pub point: usize,
}

/// Why the chosen trajectory is not a feasible candidate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fallback {
    /// No candidate passed every check; the least-violating one was taken: the one that stays
    /// inside the track limits best, then the one with the smallest worst excess over a dynamic
    /// limit, then the cheapest (see [`violation`]).
    LeastViolating,
}

/// Every candidate of one plan, as a structure of arrays (candidate-major).
#[derive(Clone, Debug, Default)]
pub struct Candidates {
    /// Number of candidates.
    pub count: usize,
    /// Points per candidate.
    pub points: usize,
    /// x of every point, m: `x[c * points + k]`.
    pub x: Vec<f64>,
    /// y of every point, m.
    pub y: Vec<f64>,
    /// First failed check per candidate (`None`: feasible).
    pub failure: Vec<Option<Failure>>,
    /// Unweighted integrated cost terms per candidate.
    pub terms: Vec<TermCosts>,
    /// Weighted total cost per candidate (infinite for infeasible and skipped ones).
    pub total: Vec<f64>,
    /// Per candidate: its evaluation stopped early because its cost so far already exceeded
    /// the cheapest feasible candidate's (only with [`Detail::Choice`]). Its terms are then
    /// partial sums, `failure` only covers the points before it stopped, and its total is
    /// infinite; it can never have been the cheapest.
    pub skipped: Vec<bool>,
    /// Longitudinal polynomial s(t) per candidate.
    pub lon: Vec<Polynomial>,
    /// Lateral polynomial n(t) per candidate.
    pub lat: Vec<Polynomial>,
}

impl Candidates {
    /// Whether candidate `c` was skipped (see [`Candidates::skipped`]; false where that is
    /// shorter, as in candidates built by hand).
    pub fn is_skipped(&self, c: usize) -> bool {
        self.skipped.get(c).copied().unwrap_or(false)
    }

    /// Whether candidate `c` passed every check at every point: feasible and not skipped.
    pub fn is_open(&self, c: usize) -> bool {
        self.failure[c].is_none() && !self.is_skipped(c)
    }

    /// The same buffers, emptied, for `count` candidates of `points` points each.
    fn emptied(mut self, points: usize, count: usize) -> Candidates {
        fn sized<T>(v: &mut Vec<T>, len: usize) {
            v.clear();
            v.reserve(len);
        }
        self.count = 0;
        self.points = points;
        sized(&mut self.x, count * points);
        sized(&mut self.y, count * points);
        sized(&mut self.failure, count);
        sized(&mut self.terms, count);
        sized(&mut self.total, count);
        sized(&mut self.skipped, count);
        sized(&mut self.lon, count);
        sized(&mut self.lat, count);
        self
    }

    /// Sets the total of every candidate from `first` on (Σ wᵢ·Cᵢ if open, else infinite) and
    /// returns the cheapest of them (infinite if none is open).
    fn weigh_from(&mut self, first: usize, weights: &WeightSet) -> f64 {
        let mut cheapest = f64::INFINITY;
        for c in first..self.failure.len() {
            self.total[c] = if self.is_open(c) { self.terms[c].weighted(weights) } else { f64::INFINITY };
            cheapest = cheapest.min(self.total[c]);
        }
        cheapest
    }

    /// Moves every candidate of `other` (with the same points per candidate) to the end.
    fn append(&mut self, mut other: Candidates) {
        self.x.append(&mut other.x);
        self.y.append(&mut other.y);
        self.failure.append(&mut other.failure);
        self.terms.append(&mut other.terms);
        self.total.append(&mut other.total);
        self.skipped.append(&mut other.skipped);
        self.lon.append(&mut other.lon);
        self.lat.append(&mut other.lat);
    }
}

/// The result of one planning cycle.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Index of the chosen candidate.
    pub chosen: usize,
    /// Set when no candidate was feasible.
    pub fallback: Option<Fallback>,
    /// All candidates.
    pub candidates: Candidates,
    /// The weights the plan was made with.
    pub weights: WeightSet,
}

impl Plan {
    /// The chosen trajectory's Frenet state at time `t` (s) after the plan's start.
    pub fn state_at(&self, t: f64) -> FrenetState {
        FrenetState::along(&self.candidates.lon[self.chosen], &self.candidates.lat[self.chosen], t)
    }

    /// Number of feasible candidates (with [`Detail::Choice`]: of those evaluated to the end).
    pub fn feasible(&self) -> usize {
        (0..self.candidates.failure.len()).filter(|&c| self.candidates.is_open(c)).count()
    }

    /// The chosen trajectory from `elapsed` (s) on, for the next plan to start from (see
    /// [`plan_continuing`]).
    pub fn continuation(&self, elapsed: f64) -> Continuation {
        let c = self.chosen;
        let start = self.state_at(elapsed);
        // Start exactly at the state the car is put in, so point 0 is that state to the bit.
        let pin = |p: Polynomial, [x, v, a]: [f64; 3]| {
            let mut q = p.shifted(elapsed);
            q.c[0] = x;
            q.c[1] = v;
            q.c[2] = 0.5 * a;
            q
        };
        Continuation {
            lon: pin(self.candidates.lon[c], [start.s, start.s_dot, start.s_ddot]),
            lat: pin(self.candidates.lat[c], [start.n, start.n_dot, start.n_ddot]),
        }
    }
}

/// The rest of the previous plan's chosen trajectory, in time from the new plan's start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Continuation {
    /// s(t), m.
    pub lon: Polynomial,
    /// n(t), m.
    pub lat: Polynomial,
}

/// How much of every candidate a plan works out.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Detail {
    /// Every candidate to its end: all checks and terms, for drawing and explaining the fan.
    #[default]
    Full,
    /// Only what the choice needs: a candidate stops being evaluated once its cost so far
    /// exceeds the cheapest feasible candidate found so far (branch and bound), and the group
    /// holding the previous plan's continuation, usually close to the cheapest, goes first. The
    /// costs only grow along a candidate, so the chosen candidate, its terms and its total are
    /// the same bits as with [`Detail::Full`]; a plan with no feasible candidate skips none, so
    /// the fallback is the same too.
    Choice,
}

/// Plans from `start` against `opponents` with `weights` (one full cycle), with no previous plan
/// (the first step).
pub fn plan(
    reference: &ReferenceLine,
    vehicle: &Vehicle,
    config: &PlannerConfig,
    start: &FrenetState,
    opponents: &[Prediction],
    weights: &WeightSet,
) -> Plan {
    plan_continuing(reference, vehicle, config, start, opponents, weights, None)
}

/// Plans as [`plan`], adding the candidates that keep the `continuation`'s speed profile (the
/// previous plan, consistent replanning): the grid plus `lateral_samples + 1` more.
pub fn plan_continuing(
    reference: &ReferenceLine,
    vehicle: &Vehicle,
    config: &PlannerConfig,
    start: &FrenetState,
    opponents: &[Prediction],
    weights: &WeightSet,
    continuation: Option<&Continuation>,
) -> Plan {
    let inputs = PlanRequest { reference, vehicle, config, start, opponents, weights, continuation };
    plan_detailed(&inputs, Detail::Full)
}

/// Everything one plan is made from (see [`plan_continuing`]).
#[derive(Clone, Copy)]
pub struct PlanRequest<'a> {
    /// The reference line.
    pub reference: &'a ReferenceLine,
    /// The planning car.
    pub vehicle: &'a Vehicle,
    /// Grid, horizon and cost scalings.
    pub config: &'a PlannerConfig,
    /// The start state.
    pub start: &'a FrenetState,
    /// The opponents' predictions on the plan's time grid.
    pub opponents: &'a [Prediction],
    /// The cost weights.
    pub weights: &'a WeightSet,
    /// The previous plan's continuation, if any.
    pub continuation: Option<&'a Continuation>,
}

/// Plans as [`plan_continuing`], working out each candidate as far as `detail` asks.
pub fn plan_detailed(request: &PlanRequest, detail: Detail) -> Plan {
    plan_reusing(request, detail, Candidates::default())
}

/// Plans as [`plan_detailed`], writing the candidates into the buffers of `spent` (an earlier
/// plan's candidates, no longer needed; their contents are discarded). A 1200-candidate plan
/// holds about 0.6 MB of points: allocated afresh every cycle, the allocator hands those pages
/// back to the system and faults them in again, which took a quarter of a native cycle.
pub fn plan_reusing(request: &PlanRequest, detail: Detail, spent: Candidates) -> Plan {
    let PlanRequest { reference, vehicle, config, start, opponents, weights, continuation } = *request;
    let times = config.times();
    let ends = sampling::end_states(reference, vehicle, config, start, continuation);
    // Every vector is sized once, so no group reallocates (and copies) one.
    let count: usize = ends.iter().map(|g| g.lat.len()).sum();
    let mut candidates = spent.emptied(times.len(), count);
    let scales = config.costs;
    let inputs = group::PlanInputs { reference, vehicle, times: &times, opponents, scales: &scales };
    let mut workspace = group::Workspace::new(&inputs);
    match detail {
        Detail::Full => {
            for group in &ends {
                group::evaluate(&mut workspace, &inputs, group, None, &mut candidates);
            }
            candidates.weigh_from(0, weights);
        }
        Detail::Choice => {
            evaluate_for_choice(&mut workspace, &inputs, &ends, continuation, weights, &mut candidates)
        }
    }
    candidates.count = candidates.lon.len();
    let (chosen, fallback) = match cheapest_feasible(&candidates) {
        Some(c) => (c, None),
        None => (
            violation::least_violating(reference, vehicle, &times, &candidates, weights),
            Some(Fallback::LeastViolating),
        ),
    };
    Plan { chosen, fallback, candidates, weights: *weights }
}

/// The groups of [`Detail::Choice`], appended to `out` in the order of `groups` (so indices are
/// those of [`Detail::Full`]) with their totals, each evaluated against the cheapest feasible
/// total found before it. The continuation's group (the last) goes first, into its own buffer,
/// to give a tight bound early.
fn evaluate_for_choice(
    workspace: &mut group::Workspace,
    inputs: &group::PlanInputs,
    groups: &[sampling::Group],
    continuation: Option<&Continuation>,
    weights: &WeightSet,
    out: &mut Candidates,
) {
    let mut bound = f64::INFINITY;
    let mut run = |group: &sampling::Group, bound: &mut f64, into: &mut Candidates| {
        let first = into.failure.len();
        group::evaluate(workspace, inputs, group, Some(group::Prune { bound: *bound, weights }), into);
        *bound = bound.min(into.weigh_from(first, weights));
    };
    let (rest, last) = match (continuation, groups.split_last()) {
        (Some(_), Some((last, rest))) => (rest, Some(last)),
        _ => (groups, None),
    };
    let mut tail = Candidates { points: out.points, ..Candidates::default() };
    if let Some(last) = last {
        run(last, &mut bound, &mut tail);
    }
    for group in rest {
        run(group, &mut bound, out);
    }
    out.append(tail);
}

/// The cheapest feasible candidate (lowest index on ties, for determinism).
fn cheapest_feasible(candidates: &Candidates) -> Option<usize> {
    let mut best: Option<usize> = None;
    for c in 0..candidates.count {
        if candidates.is_open(c) && best.is_none_or(|b| candidates.total[c] < candidates.total[b]) {
            best = Some(c);
        }
    }
    best
}
