//! The hot loop of a plan: every lateral candidate of one group (one longitudinal profile),
//! evaluated point-major with the formulas of [`super::evaluate`].
//!
//! Point-major (all candidates at point k, then k + 1) lets everything that depends only on the
//! longitudinal profile be computed once per point for the whole group, and keeps each
//! candidate's work independent of its neighbours' so the processor overlaps them. Scratch
//! buffers live in a [`Workspace`] made once per plan, so no group allocates.
//!
//! Within a station the candidates are lanes of fixed-size arrays ([`super::lanes`]): every
//! stage is a straight loop over [`LANES`] lanes that vectorises, the checks become per-lane codes
//! after the arithmetic, and failed lanes stop accumulating. The lanes compute in f32 (see
//! [`super::lanes`] for why that is enough); the stations and the totals stay f64.

use super::evaluate::{self, CostScales, Station, StationLanes, TRACK_LIMIT_SLACK_M, TermCosts};
use super::lane_exp;
use super::lanes::{self, Coefficients, F, LANES, Lanes};
use super::limits::Limits;
use super::sampling::Group;
use super::{Candidates, Check, Failure, Prediction, ReferenceLine, WeightSet};
use crate::vehicle::Vehicle;

/// A proximity factor below e^this (1e-12) adds nothing measurable to any cost.
const LOG_NEGLIGIBLE: F = -27.63;

/// Exponents of the proximity Gaussian below this give 0: e^−80 ≈ 2e-35, and anything smaller
/// would, times a trapezoid weight, leave f32's normal range, whose slow path some processors
/// take for every lane.
const LOG_UNDERFLOW: F = -80.0;

/// An opponent's relation to one station that does not depend on the lateral candidate.
#[derive(Clone, Copy, Debug, Default)]
struct Opponent {
    /// ln of the part of the Gaussian shared by every candidate: −k_s·Δs² − k_f·(t/T)².
    log_gaussian: F,
    /// Whether some candidate's footprint could overlap the opponent's longitudinally here (the
    /// gap within the reach along the line that the most turned candidate has), so the
    /// per-candidate test below runs at all.
    near_s: bool,
    /// The opponent's arc length ahead of the station, m (wrapped).
    ds: F,
    /// Gap along the line below which the footprints (plus the margin) overlap with the
    /// planning car heading along the line, m: its half length, the opponent's half extent
    /// along the line turned by its heading, and the margin. Each candidate adds how much
    /// farther its own heading turns it along.
    reach_s: F,
    /// How far short of its predicted place the opponent may be, m (see
    /// [`Prediction::s_slack`]): overlap counts up to `reach_s` plus this ahead.
    slack: F,
    /// The opponent's lateral offset, m.
    n: F,
    /// The opponent's speed, m/s.
    v: F,
    /// Centre distance across below which the footprints (plus the margin) overlap with the
    /// planning car heading along the line, m: its half width, the opponent's half extent
    /// across the line turned by its heading, and the margin. Each candidate adds how much
    /// farther its own heading turns it across.
    reach_n: F,
    /// The room left and right of the opponent ahead of it (see [`evaluate::pinch_room`]):
    /// the caps on the lateral distance its proximity Gaussian sees on either side, m.
    pinch: (F, F),
}

/// Per-station values shared by every candidate of a group, in the lanes' f32.
struct Shared {
    /// How far beyond the clearance a candidate may be here, m (see [`evaluate::recovery_band`]).
    recovery: F,
    /// Largest n inside the clearance, m (the pre-rejection's left bound).
    left: F,
    /// Smallest n inside the clearance, m.
    right: F,
    /// The track-limits check's bounds with the recovery band, m: n must lie in [lo, hi].
    hi: F,
    /// See `hi`.
    lo: F,
    /// Trapezoid weight of the point, s.
    weight: F,
    /// The raceline term's factor on n² here (see [`raceline_weight`]), s.
    raceline_weight: F,
    /// 1/max(t, 0.1 s)², 1/s².
    inv_soon2: F,
}

/// The parts of a point's [`Shared`] and [`Opponent`] values that depend only on its time.
struct PointConstants {
    /// See [`evaluate::recovery_ramp`].
    recovery_ramp: f64,
    /// The proximity Gaussian's fade over the horizon, k_f·(t/T)² (exponent, dimensionless).
    fade: f64,
    /// See [`Shared::weight`], s.
    weight: F,
    /// See [`Shared::raceline_weight`], s.
    raceline_weight: F,
    /// See [`Shared::inv_soon2`], 1/s².
    inv_soon2: F,
}

/// Scratch buffers for evaluating groups, allocated once per plan and reused by every group.
pub struct Workspace {
    /// The stations' values the lanes read (the rest of each [`Station`] is not kept: copying
    /// whole stations into the buffer took a few percent of a plan).
    stations: Vec<StationLanes>,
    shared: Vec<Shared>,
    /// `opponents[k * count + o]`: opponent o at station k.
    opponents: Vec<Opponent>,
    /// `n[k * LANES + i]`: the lateral offset of lane i of the current chunk at station k, m
    /// (point-major, so each point's offsets are stored as one vector).
    n: Vec<F>,
    /// Per point of the plan's times.
    point_constants: Vec<PointConstants>,
    /// `frame[k]`: the reference point and left normal at station k, m (x, y, normal x, normal
    /// y), apart from the stations so the points are written from contiguous arrays.
    frame: Vec<[f64; 4]>,
    /// How far outside the clearance the group's first lateral candidate starts, m.
    start_excess: f64,
    /// The vehicle's limits, prepared.
    limits: Limits,
    /// The order the group's lateral candidates run in, as indices into its `lat`.
    order: Vec<usize>,
    /// The whole raceline integral of each of the group's lateral candidates, m²·s.
    raceline: Vec<F>,
    /// The whole velocity integral of each of the group's lateral candidates still in the
    /// running after the speed-only pass, m²/s.
    velocity: Vec<F>,
    /// Lanes the plan has run through the speed-only pass so far, and how many of them it stopped.
    speed_pass: [usize; 2],
    /// `pinch[k * count + o]`: opponent o's pinch room at station k (see [`Opponent::pinch`]).
    /// It depends on the opponent's prediction alone, so it is found once per plan and kept
    /// across groups, as far as their stations have reached.
    pinch: Vec<(F, F)>,
}

impl Workspace {
    /// Empty buffers for one plan of `inputs`, with its vehicle's limits and its per-point
    /// constants prepared.
    pub fn new(inputs: &PlanInputs) -> Workspace {
        Workspace {
            stations: Vec::new(),
            shared: Vec::new(),
            opponents: Vec::new(),
            n: Vec::new(),
            point_constants: point_constants(inputs.times, inputs.scales),
            frame: Vec::new(),
            start_excess: 0.0,
            limits: Limits::new(inputs.vehicle),
            order: Vec::new(),
            raceline: Vec::new(),
            velocity: Vec::new(),
            speed_pass: [0, 0],
            pinch: Vec::new(),
        }
    }
}

/// `ds` (m) wrapped into [−lap/2, lap/2].
fn wrapped_gap(ds: f64, lap: f64) -> f64 {
    let d = crate::geometry::fmod(ds, lap);
    if d > 0.5 * lap {
        d - lap
    } else if d < -0.5 * lap {
        d + lap
    } else {
        d
    }
}

/// What every group of one plan is evaluated against.
pub struct PlanInputs<'a> {
    /// The reference line.
    pub reference: &'a ReferenceLine,
    /// The planning car.
    pub vehicle: &'a Vehicle,
    /// Times of the trajectory points from the plan's start, s.
    pub times: &'a [f64],
    /// The opponents' predictions at those times.
    pub opponents: &'a [Prediction],
    /// The cost terms' scalings.
    pub scales: &'a CostScales,
}

/// Starts a group in `ws`: no station prepared yet.
fn begin(ws: &mut Workspace) {
    ws.stations.clear();
    ws.frame.clear();
    ws.shared.clear();
    ws.opponents.clear();
}

/// Everything about stations up to `k` (inclusive) that does not depend on the lateral
/// candidate, into `ws`, if not there yet. Stations are prepared as the lanes reach them, so a
/// group whose lanes all stop early never looks up the reference line beyond that point.
fn prepare_to(ws: &mut Workspace, inputs: &PlanInputs, group: &Group, k: usize) {
    let PlanInputs { reference, vehicle, times, opponents, scales } = *inputs;
    let lap = reference.length();
    let clearance = vehicle.clearance_m() - TRACK_LIMIT_SLACK_M;
    let from = ws.stations.len();
    if from > k {
        return;
    }
    Station::many(reference, &group.lon, &times[from..=k], |i, st| {
        let k = from + i;
        if k == 0 {
            ws.start_excess = group
                .lat
                .first()
                .map_or(0.0, |lat| evaluate::track_excess(lat.eval(0.0)[0], &st.road, clearance));
        }
        let c = &ws.point_constants[k];
        let recovery = evaluate::recovery_band_with(ws.start_excess, c.recovery_ramp);
        let band = vehicle.clearance_m() - TRACK_LIMIT_SLACK_M - recovery;
        ws.shared.push(Shared {
            recovery: recovery as F,
            left: (st.road.w_left - clearance) as F,
            right: (clearance - st.road.w_right) as F,
            hi: (st.road.w_left - band) as F,
            lo: (band - st.road.w_right) as F,
            weight: c.weight,
            raceline_weight: c.raceline_weight,
            inv_soon2: c.inv_soon2,
        });
        if ws.pinch.len() == k * opponents.len() {
            ws.pinch.extend(opponents.iter().map(|opp| {
                let (left, right) = evaluate::pinch_room(
                    reference,
                    opp.s[k],
                    opp.n[k],
                    opp.v[k],
                    scales.proximity_pinch_s,
                    clearance,
                );
                (left as F, right as F)
            }));
        }
        ws.opponents.extend(opponents.iter().enumerate().map(|(o, opp)| {
            let ds = wrapped_gap(opp.s[k] - st.lon[0], lap);
            let reach_s = 0.5 * vehicle.length_m + opp.half_along_at(k) + scales.collision_margin_m;
            // A millimetre over, so the candidates' f32 reaches never pass the gate's f64 one.
            let widest = reach_s + most_turned_along(vehicle) + 1e-3;
            let gap = scales.proximity_gap(ds, st.lon[1]);
            Opponent {
                pinch: ws.pinch[k * opponents.len() + o],
                log_gaussian: (-scales.proximity_ks * gap * gap - c.fade) as F,
                // Ahead of the planner, the car may be as far as its slack short of its
                // predicted place.
                near_s: ds > -widest && ds < widest + opp.slack_at(k),
                ds: ds as F,
                reach_s: reach_s as F,
                slack: opp.slack_at(k) as F,
                n: opp.n[k] as F,
                v: opp.v[k] as F,
                reach_n: (0.5 * vehicle.width_m + opp.half_across_at(k) + scales.collision_margin_m) as F,
            }
        }));
        ws.frame.push([st.pos.x, st.pos.y, st.normal.x, st.normal.y]);
        ws.stations.push(st.lanes);
    });
}

/// The most a heading turns `vehicle` farther along the line than its half length, m: at
/// tan χ = w/l its half diagonal, √(l² + w²)/2, reaches farthest.
fn most_turned_along(vehicle: &Vehicle) -> f64 {
    0.5 * (libm::hypot(vehicle.length_m, vehicle.width_m) - vehicle.length_m)
}

/// What the point at each of `times` contributes whatever the group: the same values
/// `prepare_to` used to compute per station, once per plan.
fn point_constants(times: &[f64], scales: &CostScales) -> Vec<PointConstants> {
    let horizon = times[times.len() - 1];
    (0..times.len())
        .map(|k| {
            let t = times[k];
            let soon = t.max(0.1);
            PointConstants {
                recovery_ramp: evaluate::recovery_ramp(t, horizon),
                fade: scales.proximity_fade * (t / horizon) * (t / horizon),
                weight: trapezoid_weight(k, times) as F,
                raceline_weight: raceline_weight(k, times, scales.raceline_scale),
                inv_soon2: (1.0 / (soon * soon)) as F,
            }
        })
        .collect()
}

/// Branch and bound for [`super::Detail::Choice`]: a lane stops once its weighted cost so far
/// exceeds `bound`.
#[derive(Clone, Copy)]
pub struct Prune<'a> {
    /// The cheapest feasible total found so far.
    pub bound: f64,
    /// The weights the totals are made with.
    pub weights: &'a WeightSet,
}

/// Evaluates every candidate of `group` and appends it to `out`, using `ws` for scratch; with
/// `prune`, lanes whose cost so far exceeds its bound stop early and are marked skipped.
///
/// On x86_64 processors with AVX-512F or AVX2 the same code is compiled again for 16- or 8-wide
/// f32 and chosen at run time (the binary still runs on any x86_64). Rust never contracts a
/// multiply and an add into an FMA on its own, whatever the enabled features, so every version
/// does the same IEEE operations and gives bit-identical results (wasm32 and other targets use
/// the portable one; the golden digests hold natively and in Node, which runs that one).
pub fn evaluate(
    ws: &mut Workspace,
    inputs: &PlanInputs,
    group: &Group,
    prune: Option<Prune>,
    out: &mut Candidates,
) {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx512f") {
        // SAFETY: the processor supports AVX-512F, as just detected.
        return unsafe { evaluate_avx512(ws, inputs, group, prune, out) };
    }
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor supports AVX2, as just detected.
        return unsafe { evaluate_avx2(ws, inputs, group, prune, out) };
    }
    evaluate_portable(ws, inputs, group, prune, out)
}

/// Defines `$name`: [`evaluate`] compiled with the processor feature `$feature` enabled, so LLVM
/// uses its wider registers; callable only where the processor has it.
macro_rules! evaluate_with {
    ($name:ident, $feature:literal) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $feature)]
        fn $name(
            ws: &mut Workspace,
            inputs: &PlanInputs,
            group: &Group,
            prune: Option<Prune>,
            out: &mut Candidates,
        ) {
            evaluate_portable(ws, inputs, group, prune, out)
        }
    };
}

// AVX-512F holds a whole LANES-wide array in one register.
evaluate_with!(evaluate_avx512, "avx512f");
evaluate_with!(evaluate_avx2, "avx2");

/// [`evaluate`] for the processor's baseline features; always inlined, so each copy made by
/// `evaluate_with!` compiles it with its own features.
#[inline(always)]
fn evaluate_portable(
    ws: &mut Workspace,
    inputs: &PlanInputs,
    group: &Group,
    prune: Option<Prune>,
    out: &mut Candidates,
) {
    let PlanInputs { vehicle, times, opponents, scales, .. } = *inputs;
    begin(ws);
    let count = opponents.len();
    ws.n.resize(LANES * times.len(), 0.0);
    // An infinite bound prunes nothing, so it is not tested at all.
    let prune = prune.filter(|p| p.bound < f64::INFINITY);
    if prune.is_none() {
        // Every point of every candidate is needed (for drawing the fan): all stations at once,
        // which runs faster than one at a time between the lanes' points.
        prepare_to(ws, inputs, group, times.len() - 1);
    }
    let (lanes, points) = (group.lat.len(), times.len());
    let (first, first_point) = (out.failure.len(), out.x.len());
    // Candidates are written in place, in their own order, whatever order the lanes run in.
    out.x.resize(first_point + lanes * points, f64::NAN);
    out.y.resize(first_point + lanes * points, f64::NAN);
    out.failure.resize(first + lanes, None);
    out.skipped.resize(first + lanes, false);
    out.terms.resize(first + lanes, TermCosts::default());
    let mut order = std::mem::take(&mut ws.order);
    order.clear();
    order.extend(0..lanes);
    ws.raceline.clear();
    ws.velocity.clear();
    ws.velocity.resize(lanes, 0.0);
    if prune.is_some() {
        // The raceline term depends on the lateral polynomial alone, so its whole integral is
        // known before any point, and lanes that exceed the bound on it alone never start.
        // Running them cheapest first puts those together, so whole chunks of them never run,
        // and the lanes the bound stops later, as their other terms grow, end up together too.
        for chunk in group.lat.chunks(LANES) {
            let raceline = raceline_integral(&Coefficients::new(chunk), times, inputs.scales.raceline_scale);
            ws.raceline.extend_from_slice(&raceline[..chunk.len()]);
        }
        order.sort_by(|&a, &b| ws.raceline[a].total_cmp(&ws.raceline[b]));
    }
    if let Some(p) = prune.filter(|_| speed_pass_pays(ws.speed_pass)) {
        // The velocity term needs only the speed, a few operations of the full point, so a
        // speed-only pass sums it first: the lanes it alone puts over the bound stop there,
        // cheaply, and the rest run the full points with their whole velocity integral known.
        for lanes_of in order.chunks(LANES) {
            let (sums, live) = velocity_integral(ws, inputs, group, lanes_of, p);
            for (i, &j) in lanes_of.iter().enumerate() {
                ws.velocity[j] = sums[i];
                out.skipped[first + j] = !live[i];
            }
        }
        order.retain(|&j| !out.skipped[first + j]);
        ws.speed_pass[0] += lanes;
        ws.speed_pass[1] += lanes - order.len();
        let known = |j: usize| {
            weighted_lane_terms([ws.raceline[j], ws.velocity[j], 0.0, 0.0, 0.0], p.weights.as_array())
        };
        order.sort_by(|&a, &b| known(a).total_cmp(&known(b)));
    }
    for lanes_of in order.chunks(LANES) {
        let coeffs = Coefficients::select(&group.lat, lanes_of);
        let mut acc = Accumulator::new(lanes_of.len());
        let mut skipped = [false; LANES];
        let known: Option<[Lanes; 2]> = prune.map(|p| {
            let known = [&ws.raceline, &ws.velocity]
                .map(|sums| lanes::each(|i| lanes_of.get(i).map_or(0.0, |&j| sums[j])));
            acc.prune(p, &known, &mut skipped);
            known
        });
        for (k, &t) in times.iter().enumerate() {
            // Failed lanes only need n for their points; once all have failed, so does the chunk.
            if !lanes::any(|i| acc.alive[i] != 0) {
                if prune.is_some() {
                    break;
                }
                store_offsets(&mut ws.n, k, &coeffs.value(t as F));
                continue;
            }
            if prune.is_some() {
                prepare_to(ws, inputs, group, k);
            }
            let (st, sh) = (&ws.stations[k], &ws.shared[k]);
            let lat = coeffs.eval(st.t);
            store_offsets(&mut ws.n, k, &lat[0]);
            let near = &ws.opponents[k * count..(k + 1) * count];
            point(st, sh, k, &lat, vehicle, &ws.limits, near, scales, &mut acc);
            if let (Some(p), Some(known)) = (prune, &known) {
                acc.prune(p, known, &mut skipped);
            }
        }
        // When pruning, only the candidates that ran to their end have points (the others stay
        // NaN): nothing reads the others', and their stations may never have been prepared.
        for (i, &j) in lanes_of.iter().enumerate() {
            let c = first + j;
            if prune.is_none() || acc.alive[i] != 0 {
                let at = first_point + j * points;
                let lane = ws.frame.iter().zip(ws.n.chunks_exact(LANES).map(|at_k| at_k[i]));
                for ((x, y), (&[px, py, nx, ny], n)) in
                    out.x[at..at + points].iter_mut().zip(&mut out.y[at..at + points]).zip(lane)
                {
                    let n = f64::from(n);
                    *x = px + nx * n;
                    *y = py + ny * n;
                }
            }
            out.failure[c] = acc.failure[i];
            out.skipped[c] = skipped[i];
            let t = &acc.terms;
            out.terms[c] = TermCosts {
                raceline: f64::from(t[0][i]),
                velocity: f64::from(t[1][i]),
                acceleration: f64::from(t[2][i]),
                proximity: f64::from(t[3][i]),
                collision: f64::from(t[4][i]),
            };
        }
    }
    ws.order = order;
    out.total.resize(out.total.len() + lanes, 0.0);
    out.lon.resize(out.lon.len() + lanes, group.lon);
    out.lat.extend_from_slice(&group.lat);
}

/// The running state of the lanes of one chunk.
struct Accumulator {
    /// 1 if the lane is a candidate that has passed every check so far, else 0 (unused lanes);
    /// 32 bits wide to mask f32 lanes.
    alive: [u32; LANES],
    /// The first failed check so far.
    failure: [Option<Failure>; LANES],
    /// The cost integrals so far, in [`TermCosts`] order.
    terms: [Lanes; 5],
}

impl Accumulator {
    fn new(used: usize) -> Accumulator {
        Accumulator {
            alive: lanes::each(|i| u32::from(i < used)),
            failure: [None; LANES],
            terms: [[0.0; LANES]; 5],
        }
    }

    /// Stops (and marks in `skipped`) every live lane whose weighted cost so far, with its whole
    /// raceline and velocity integrals `known` in place of the parts summed so far, exceeds the
    /// bound. A lane that passes every point ends with exactly those integrals, the other sums
    /// only grow, and they are widened to f64 and weighted in the order of
    /// [`TermCosts::weighted`] as the final terms are, so a lane stopped here ends above the
    /// bound too, and one that ends equal to it (a tie the lowest index wins) is never stopped.
    #[inline(always)]
    fn prune(&mut self, prune: Prune, known: &[Lanes; 2], skipped: &mut [bool; LANES]) {
        let w = prune.weights.as_array();
        for (i, (alive, skipped)) in self.alive.iter_mut().zip(skipped).enumerate() {
            // Without the speed-only pass the velocity integral is not known (0): the sum so far
            // serves. Either is at most the lane's final sum, so the larger is the tighter bound.
            let terms = std::array::from_fn(|j| match j {
                0 => known[0][i],
                1 => lanes::max(known[1][i], self.terms[1][i]),
                _ => self.terms[j][i],
            });
            if *alive != 0 && weighted_lane_terms(terms, w) > prune.bound {
                *alive = 0;
                *skipped = true;
            }
        }
    }
}

/// ∫ c_rl dt of every lane over the whole horizon, with the same operations in the same order
/// as [`point`] sums it for a lane that passes every point, so the two agree to the bit.
#[inline(always)]
fn raceline_integral(coeffs: &Coefficients, times: &[f64], scale: f64) -> Lanes {
    let mut sum = [0.0; LANES];
    for (k, &t) in times.iter().enumerate() {
        let w = raceline_weight(k, times, scale);
        let n = coeffs.value(t as F);
        for i in 0..LANES {
            sum[i] += raceline_cost(w, n[i]);
        }
    }
    sum
}

/// ∫ c_v dt of the lanes `lanes_of` (indices into the group's lateral candidates) over the
/// whole horizon, with the same operations in the same order as [`point`] sums it for a lane
/// that passes every point, so the two agree to the bit; and which lanes are still in the
/// running: a lane stops (its sum then partial) once its raceline integral and velocity sum
/// so far weigh more than the bound, which the rest of its points could only raise.
#[inline(always)]
fn velocity_integral(
    ws: &mut Workspace,
    inputs: &PlanInputs,
    group: &Group,
    lanes_of: &[usize],
    prune: Prune,
) -> (Lanes, [bool; LANES]) {
    let coeffs = Coefficients::select(&group.lat, lanes_of);
    let raceline: Lanes = lanes::each(|i| lanes_of.get(i).map_or(0.0, |&j| ws.raceline[j]));
    let overspeed = inputs.scales.overspeed_factor as F;
    let w = prune.weights.as_array();
    let within = |live: [bool; LANES], sum: &Lanes| -> [bool; LANES] {
        lanes::each(|i| {
            live[i] && weighted_lane_terms([raceline[i], sum[i], 0.0, 0.0, 0.0], w) <= prune.bound
        })
    };
    let mut sum = [0.0; LANES];
    let mut live: [bool; LANES] = lanes::each(|i| i < lanes_of.len());
    for k in 0..inputs.times.len() {
        live = within(live, &sum);
        if !lanes::any(|i| live[i]) {
            break;
        }
        prepare_to(ws, inputs, group, k);
        let (l, weight) = (&ws.stations[k], ws.shared[k].weight);
        let (n, n_dot) = (coeffs.value(l.t), coeffs.rate(l.t));
        for i in 0..LANES {
            let [_, _, h] = lanes::stretch(l.kappa, l.inv_s_dot, n[i], n_dot[i]);
            sum[i] += velocity_cost(weight, l.s_dot * h, l.v_ref, overspeed);
        }
    }
    (sum, within(live, &sum))
}

/// Whether the speed-only pass is worth running for the next group, from `[run, stopped]`, the
/// lanes it has run and stopped in this plan so far: it costs a fraction of the full points on
/// every lane, so it pays where the bound is tight (with a previous plan it stops about three
/// lanes in four) and not where it is loose (the first plan, whose bound starts infinite). The
/// first groups under a bound always run it, to find out; either way the choice is the same.
fn speed_pass_pays([run, stopped]: [usize; 2]) -> bool {
    run < 4 * LANES || 2 * stopped >= run
}

/// c_v at speed `v` against the target `v_ref` (m/s), over-speed weighted by `overspeed`,
/// times the point's trapezoid weight `w` (s), m²/s.
#[inline(always)]
fn velocity_cost(w: F, v: F, v_ref: F, overspeed: F) -> F {
    let dv = v - v_ref;
    w * if dv > 0.0 { overspeed * dv * dv } else { dv * dv }
}

/// The trapezoid weight of point `k` of the evenly spaced `times`, s.
#[inline(always)]
fn trapezoid_weight(k: usize, times: &[f64]) -> f64 {
    let last = times.len() - 1;
    let dt = times[last] / last as f64;
    if k == 0 || k == last { 0.5 * dt } else { dt }
}

/// The factor on n² of c_rl at point `k` of `times` with the raceline scale `scale`: the
/// point's trapezoid weight (s) times the ramp t/T times the scale, s.
#[inline(always)]
fn raceline_weight(k: usize, times: &[f64], scale: f64) -> F {
    let horizon = times[times.len() - 1];
    (scale * trapezoid_weight(k, times) * times[k] / horizon) as F
}

/// c_rl at lateral offset `n` (m) times `w`, the point's [`raceline_weight`], m²·s.
#[inline(always)]
fn raceline_cost(w: F, n: F) -> F {
    w * n * n
}

/// One point of every lane: the five checks and, for the lanes still alive that pass them, the
/// weighted cost increments. Point 0 is the start state, fixed by the previous plan: no
/// candidate can change it, so its checks (beyond the kinematics being meaningful) are not held
/// against any of them. All lanes are computed and the checks become codes afterwards, so the
/// arithmetic runs without branches; the order of the codes is the scalar order of the checks.
#[allow(clippy::too_many_arguments)] // inlined into the loop; a struct would only rename them
#[inline(always)]
fn point(
    st: &StationLanes,
    sh: &Shared,
    k: usize,
    lat: &[Lanes; 3],
    vehicle: &Vehicle,
    limits: &Limits,
    near: &[Opponent],
    scales: &CostScales,
    acc: &mut Accumulator,
) {
    let n = &lat[0];
    let p = lanes::kinematics(st, lat, vehicle);
    let engine = limits.exceeds_engine_lanes(&p.v, &p.ax);
    let u = limits.utilisation_lanes(&p.v, &p.load, &p.ax, &p.ay);
    let bounds = limits.lanes();
    let held = k > 0;
    // In f32, so a ṡ too small for f32 (whose reciprocal is then infinite) counts as none.
    let no_progress = st.s_dot <= 0.0;
    let (half_l, half_w) = ((0.5 * vehicle.length_m) as F, (0.5 * vehicle.width_m) as F);
    let (w, w_raceline) = (sh.weight, sh.raceline_weight);
    // 0: passes; otherwise 1 + the index in Check::ALL. Later assignments win, so the checks
    // are applied last-tested first. 32-bit codes have the width of the f32 compares they come
    // from, so the loop vectorises.
    let mut code = [0u32; LANES];
    // How much farther across the line than its half width the car reaches, turned by its
    // heading: for the track limits and the collision check alike.
    let corner: Lanes =
        lanes::each(|i| lanes::max(half_l * p.sin_chi[i].abs() - half_w * (1.0 - p.cos_chi[i]), 0.0));
    for i in 0..LANES {
        let (n, corner) = (n[i], corner[i]);
        let off = (n + corner > sh.hi) | (n - corner < sh.lo);
        let outside = lanes::max(lanes::max(n - sh.left, sh.right - n), 0.0) > sh.recovery;
        // A NaN utilisation fails too.
        let mut c = if held & ((u[i] > 1.0) | u[i].is_nan()) { 5 } else { 0 };
        c = if held & off { 3 } else { c };
        c = if held & (p.v[i] > bounds.v_max) { 2 } else { c };
        c = if held & (p.kappa[i].abs() > bounds.kappa_max) { 1 } else { c };
        c = if no_progress { 2 } else { c };
        c = if p.q[i] <= 0.0 { 1 } else { c };
        code[i] = if held & outside { 3 } else { c };
    }
    // The engine check comes after every other but the utilisation, whose code (5) is the only
    // one above its own, so it is applied afterwards (its table lookup does not vectorise).
    if held {
        for i in 0..LANES {
            code[i] = if engine[i] & ((code[i] == 0) | (code[i] == 5)) { 4 } else { code[i] };
        }
    }
    let overspeed = scales.overspeed_factor as F;
    let v_ref = st.v_ref;
    let mut costs = [[0.0; LANES]; 5];
    for i in 0..LANES {
        let u2 = u[i] * u[i];
        let u8 = u2 * u2 * u2 * u2;
        costs[0][i] = raceline_cost(w_raceline, n[i]);
        costs[1][i] = velocity_cost(w, p.v[i], v_ref, overspeed);
        costs[2][i] = w * u8;
    }
    // All ones for the lanes still alive that pass here, else 0: a mask that keeps their costs.
    let live: [u32; LANES] = lanes::each(|i| lanes::mask((acc.alive[i] != 0) & (code[i] == 0)));
    let (mut c_pr, mut c_c) = ([0.0; LANES], [0.0; LANES]);
    let (kn, collision_scale) = (scales.proximity_kn as F, scales.collision_scale as F);
    for opp in near {
        if opp.log_gaussian > LOG_NEGLIGIBLE {
            let (left, right) = opp.pinch;
            let arg: Lanes = lanes::each(|i| {
                // Beside the opponent no farther than the road ahead of it leaves room for (an
                // infinite room with the pinch off: |Δn| as it is).
                let dn = opp.n - n[i];
                let room = if dn < 0.0 { left } else { right };
                let dn = dn.abs();
                let dn = if dn > room { room } else { dn };
                opp.log_gaussian - kn * dn * dn
            });
            let e = lane_exp::exp(&arg);
            // A lane that is not live only ever adds +0, leaving its +0 sum as is.
            for i in 0..LANES {
                let e = if arg[i] < LOG_UNDERFLOW { 0.0 } else { e[i] };
                c_pr[i] += keep(e, live[i]);
            }
        }
        if opp.near_s {
            // The same as `corner` along the line; needed only near an opponent.
            let along: Lanes =
                lanes::each(|i| lanes::max(half_w * p.sin_chi[i].abs() - half_l * (1.0 - p.cos_chi[i]), 0.0));
            for i in 0..LANES {
                let dn = opp.n - n[i];
                let reach_s = opp.reach_s + along[i];
                let overlaps = (opp.ds > -reach_s)
                    & (opp.ds < reach_s + opp.slack)
                    & (dn.abs() < opp.reach_n + corner[i]);
                let hit = collision_scale * ((p.v[i] - opp.v).abs() + 1.0) * sh.inv_soon2;
                c_c[i] += if overlaps { hit } else { 0.0 };
            }
        }
    }
    for i in 0..LANES {
        costs[3][i] = w * c_pr[i];
        costs[4][i] = w * c_c[i];
    }
    // Every cost is ≥ 0 and the sums start at +0, so adding +0 for a dead lane leaves it as is.
    for (sum, cost) in acc.terms.iter_mut().zip(&costs) {
        for i in 0..LANES {
            sum[i] += keep(cost[i], live[i]);
        }
    }
    if !lanes::any(|i| (acc.alive[i] != 0) & (code[i] != 0)) {
        return;
    }
    for ((alive, failure), &code) in acc.alive.iter_mut().zip(&mut acc.failure).zip(&code) {
        if *alive != 0 && code != 0 {
            *failure = Some(Failure { check: Check::ALL[code as usize - 1], point: k });
            *alive = 0;
        }
    }
}

/// Σ wᵢ·Cᵢ of the lane terms `terms` (f32, in [`TermCosts`] order) widened to f64, exactly as
/// the candidates' final terms are widened and weighted: the bounds the pruning tests and the
/// totals it is tested against must agree to the bit.
#[inline(always)]
fn weighted_lane_terms(terms: [F; 5], w: [f64; 5]) -> f64 {
    TermCosts::weighted_array(terms.map(f64::from), w)
}

/// Writes the offsets `n` of every lane at station `k` into the point-major buffer `into`
/// ([`LANES`] per point): one vector store, where a lane-major buffer took a scalar store per
/// lane; the points are drawn lane by lane afterwards, once per chunk.
#[inline(always)]
fn store_offsets(into: &mut [F], k: usize, n: &Lanes) {
    into[k * LANES..(k + 1) * LANES].copy_from_slice(n);
}

/// `x` where `mask` is all ones, +0 where it is 0 ([`lanes::select`] against +0).
#[inline(always)]
fn keep(x: F, mask: u32) -> F {
    lanes::select(mask, x, 0.0)
}
