//! The agent's observation of a race (the paper's Table I), every value scaled into [-1, 1].
//!
//! Two layouts: version 1 ([`RACE_SPEC`], the default, which the shipped policy reads) is
//! `[ego 7 | opponent 4 | track 6 × 32]`; version 2 ([`RACE_SPEC_V2`]) appends two opponent
//! features, `[ego 7 | opponent 6 | track 6 × 32]`, every other value the same:
//!
//! | part | feature | scale (value / scale, then clamped to ±1) |
//! |---|---|---|
//! | ego | s: lap fraction | 2·s/L − 1 |
//! | ego | n: lateral offset from the raceline | 10 m |
//! | ego | heading relative to the reference line, atan2(ṅ, (1 − κn)ṡ) | 0.5 rad |
//! | ego | v | 2·v/v_max − 1 |
//! | ego | curvature of the reference line at s | 0.05 1/m (a 20 m radius; hairpins clamp) |
//! | ego | longitudinal acceleration s̈ | 25 m/s² |
//! | ego | tyre utilisation δ of (s̈, v²κ) on a flat road | 2δ − 1 |
//! | opponent | s_rel = s_opp − s_ego (wrapped) | 100 m (the detection range) |
//! | opponent | n_rel = n_opp − n_ego | 20 m |
//! | opponent | v_rel = v_opp − v_ego | 30 m/s |
//! | opponent | presence | +1 present, −1 none (then the other opponent values are 0) |
//! | opponent (v2) | ṅ_opp: its lateral speed across the reference line | 5 m/s |
//! | opponent (v2) | s̈_opp: its longitudinal acceleration | 25 m/s² |
//! | track | left width from the reference line | 20 m |
//! | track | right width | 20 m |
//! | track | curvature | 0.05 1/m |
//! | track | heading change to the next point | 0.2 rad |
//! | track | banking | 0.3 rad |
//! | track | slope (pitch) | 0.3 rad |
//!
//! The track channels sample the reference line at [`TRACK_POINTS`] points every
//! [`TRACK_SPACING_M`] from the ego's s (320 m ahead, about 4 s at top speed). Heading is taken
//! relative to the line rather than absolute, because an absolute heading means nothing on
//! another track.
//!
//! Version 2's two features are there so the agent can tell whether the car ahead answers it: a
//! reactive car swerves or brakes once the ego's plan threatens it, a follower does what it would
//! do alone. Both are what a perception stack measures of a car ahead, not the opponent's plan
//! or kind. The signal is weak (README, session 24): within 30 m of the ego, |ṅ| > 0.3 m/s in
//! 67 % of a reactive car's steps but also in 37 % of a follower's, which leaves its raceline by
//! metres under hard braking by itself.

use super::ObsSpec;
use crate::sim::World;

/// Version of the default layout ([`RACE_SPEC`]) and its scales.
pub const OBS_VERSION: u32 = 1;
/// Ego features.
pub const EGO_FEATURES: usize = 7;
/// Opponent features of the default layout (version 1).
pub const OPPONENT_FEATURES: usize = 4;
/// Opponent features of version 2: version 1's and the opponent's ṅ and s̈.
pub const OPPONENT_FEATURES_V2: usize = 6;
/// Track channels.
pub const TRACK_CHANNELS: usize = 6;
/// Track points per channel.
pub const TRACK_POINTS: usize = 32;
/// Spacing of the track points along the reference line, m.
pub const TRACK_SPACING_M: f64 = 10.0;
/// The closest opponent within this |Δs| is observed, m.
pub const DETECTION_RANGE_M: f64 = 100.0;

/// The default racing observation's spec (version 1).
pub const RACE_SPEC: ObsSpec = ObsSpec {
    version: OBS_VERSION,
    ego: EGO_FEATURES,
    opponent: OPPONENT_FEATURES,
    track_channels: TRACK_CHANNELS,
    track_points: TRACK_POINTS,
};

/// Version 2's spec: [`RACE_SPEC`] with the opponent's ṅ and s̈ appended to its block.
pub const RACE_SPEC_V2: ObsSpec = ObsSpec { version: 2, opponent: OPPONENT_FEATURES_V2, ..RACE_SPEC };

/// Every racing layout this build can observe, oldest first.
pub const RACE_SPECS: [ObsSpec; 2] = [RACE_SPEC, RACE_SPEC_V2];

/// The racing layout of `version`, if this build has it.
pub fn race_spec(version: u32) -> Option<ObsSpec> {
    RACE_SPECS.into_iter().find(|s| s.version == version)
}

const N_SCALE_M: f64 = 10.0;
const HEADING_SCALE_RAD: f64 = 0.5;
const KAPPA_SCALE: f64 = 0.05;
const TURN_SCALE_RAD: f64 = 0.2;
const ACCEL_SCALE: f64 = 25.0;
const S_REL_SCALE_M: f64 = DETECTION_RANGE_M;
const N_REL_SCALE_M: f64 = 20.0;
const V_REL_SCALE_MPS: f64 = 30.0;
const N_DOT_SCALE_MPS: f64 = 5.0;
const WIDTH_SCALE_M: f64 = 20.0;
const ANGLE_SCALE_RAD: f64 = 0.3;

fn scaled(value: f64, scale: f64) -> f32 {
    let x = value / scale;
    // NaN (a broken state) reads as 0 rather than poisoning the network.
    if x.is_nan() { 0.0 } else { x.clamp(-1.0, 1.0) as f32 }
}

/// The opponent closest to the ego along the track within the detection range: its index in
/// `world.cars` and s_opp − s_ego (m, wrapped into half a lap).
pub fn closest_opponent(world: &World) -> Option<(usize, f64)> {
    let line = world.setup().ego_reference.line();
    let ego_s = world.ego().state.s;
    world
        .cars
        .iter()
        .enumerate()
        .skip(1)
        .map(|(i, c)| (i, line.delta_s(ego_s, c.state.s)))
        .filter(|(_, ds)| ds.abs() <= DETECTION_RANGE_M)
        .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
}

/// The observation of `world` as the ego sees it now ([`RACE_SPEC`] layout).
pub fn observe(world: &World) -> Vec<f32> {
    observe_as(world, &RACE_SPEC)
}

/// The observation of `world` in the layout `spec`, one of [`RACE_SPECS`].
pub fn observe_as(world: &World, spec: &ObsSpec) -> Vec<f32> {
    let mut obs = Vec::with_capacity(spec.len());
    let setup = world.setup();
    let reference = &setup.ego_reference;
    let vehicle = &setup.ego_vehicle;
    let line = reference.line();
    let ego = &world.ego().state;
    let here = line.at(ego.s);
    let along = (1.0 - here.kappa * ego.n) * ego.s_dot;
    let v = libm::hypot(along, ego.n_dot);
    let lap_fraction = line.wrap(ego.s) / reference.length();
    let utilisation = vehicle.tyre_limits(v, 1.0).utilisation(ego.s_ddot, v * v * here.kappa);
    obs.extend([
        scaled(2.0 * lap_fraction - 1.0, 1.0),
        scaled(ego.n, N_SCALE_M),
        scaled(libm::atan2(ego.n_dot, along), HEADING_SCALE_RAD),
        scaled(2.0 * v / vehicle.v_max_mps - 1.0, 1.0),
        scaled(here.kappa, KAPPA_SCALE),
        scaled(ego.s_ddot, ACCEL_SCALE),
        scaled(2.0 * utilisation - 1.0, 1.0),
    ]);
    // Version 2's block is version 1's with two values after it, so each layout is a prefix
    // of the widest block.
    let opponent: [f32; OPPONENT_FEATURES_V2] = match closest_opponent(world) {
        Some((i, ds)) => {
            let o = &world.cars[i].state;
            [
                scaled(ds, S_REL_SCALE_M),
                scaled(o.n - ego.n, N_REL_SCALE_M),
                scaled(o.s_dot - ego.s_dot, V_REL_SCALE_MPS),
                1.0,
                scaled(o.n_dot, N_DOT_SCALE_MPS),
                scaled(o.s_ddot, ACCEL_SCALE),
            ]
        }
        None => [0.0, 0.0, 0.0, -1.0, 0.0, 0.0],
    };
    obs.extend(opponent.iter().take(spec.opponent));
    let points: Vec<(f64, f64)> = (0..=TRACK_POINTS)
        .map(|k| {
            let p = line.at(ego.s + TRACK_SPACING_M * k as f64);
            (p.kappa, p.heading())
        })
        .collect();
    let roads: Vec<_> =
        (0..TRACK_POINTS).map(|k| reference.road(ego.s + TRACK_SPACING_M * k as f64)).collect();
    obs.extend(roads.iter().map(|r| scaled(r.w_left, WIDTH_SCALE_M)));
    obs.extend(roads.iter().map(|r| scaled(r.w_right, WIDTH_SCALE_M)));
    obs.extend(points[..TRACK_POINTS].iter().map(|p| scaled(p.0, KAPPA_SCALE)));
    obs.extend(points.windows(2).map(|w| {
        let turn = libm::remainder(w[1].1 - w[0].1, std::f64::consts::TAU);
        scaled(turn, TURN_SCALE_RAD)
    }));
    obs.extend(roads.iter().map(|r| scaled(r.attitude.bank, ANGLE_SCALE_RAD)));
    obs.extend(roads.iter().map(|r| scaled(r.attitude.pitch, ANGLE_SCALE_RAD)));
    obs
}
