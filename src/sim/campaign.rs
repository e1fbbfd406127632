//! The evaluation campaign of the paper's Table I: N scenarios per track with starts spread over
//! the lap and gaps and offsets drawn from a seed, run for each mode against one opponent kind,
//! in parallel, with results that do not depend on the thread count.

use std::sync::Arc;

use serde::Serialize;

use super::scenario::{EgoStart, Mode, OpponentKind, OpponentStart, Scenario};
use super::world::{spawn_offset, spawn_speed};
use super::{Metrics, Setup, WeightSelector, World, confidence};
use crate::rng::Rng;

/// The paper's number of scenarios per campaign.
pub const DEFAULT_SCENARIOS: usize = 260;
/// Start gap of the opponent ahead of the ego, m (uniform).
pub const GAP_RANGE_M: (f64, f64) = (20.0, 80.0);
/// Start lateral offset of the opponent from the raceline, m (uniform, within the room).
pub const OFFSET_RANGE_M: (f64, f64) = (-2.0, 2.0);

/// What to run.
#[derive(Clone, Debug, PartialEq)]
pub struct CampaignSpec {
    /// Scenarios per mode.
    pub scenarios: usize,
    /// Seed of the scenario draws.
    pub seed: u64,
    /// The opponent kind.
    pub opponent: OpponentKind,
    /// The ego modes, one table row each.
    pub modes: Vec<Mode>,
    /// Worker threads (1: run on the calling thread).
    pub threads: usize,
}

/// One row of the paper's Table I.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// Ego mode name.
    pub mode: String,
    /// Scenarios run.
    pub scenarios: usize,
    /// Scenarios that ended in a collision.
    pub collisions: usize,
    /// Share of scenarios with a collision, % (0-100).
    pub collision_rate: f64,
    /// Wilson score 95 % interval of that share, % (0–100; [`confidence::wilson_ci95_pct`]):
    /// 1 contact in 260 scenarios is any true rate from 0.07 to 2.15 %.
    pub collision_ci95_pct: [f64; 2],
    /// Mean duration of the completed overtakes, s (`null` with none).
    pub mean_overtake_time_s: Option<f64>,
    /// Completed overtakes per scenario (each one lap long).
    pub overtakes_per_lap: f64,
    /// Completed overtakes in all.
    pub overtakes: usize,
    /// Ego steps without a feasible candidate, summed over the scenarios.
    pub fallback_steps: usize,
    /// Ego steps with the footprint off the track, summed.
    pub off_track_steps: usize,
    /// Mean time of the scenarios that covered their lap, s.
    pub mean_lap_time_s: Option<f64>,
}

/// The `index`-th scenario of a campaign of `count` on `setup`'s track: the ego on the raceline
/// at s = index·L/count at its start speed or the opponent's, whichever is lower; one opponent
/// ahead at a gap and offset drawn from stream `index` of `seed`, at its default start speed
/// ([`spawn_speed`]); respawn on; one lap.
pub fn scenario(setup: &Setup, spec: &CampaignSpec, mode: Mode, index: usize) -> Scenario {
    let length = setup.ego_reference.length();
    let mut rng = Rng::stream(spec.seed, index as u64);
    let s = length * index as f64 / spec.scenarios.max(1) as f64;
    scenario_at(setup, s, spec.opponent, mode, &mut rng)
}

/// A scenario with the ego at `s` (m) and one opponent of `kind` ahead, its gap (20–80 m) and
/// lateral offset (±2 m, clamped by [`spawn_offset`]) drawn from `rng`, respawn on, one lap.
pub fn scenario_at(setup: &Setup, s: f64, kind: OpponentKind, mode: Mode, rng: &mut Rng) -> Scenario {
    let gap = rng.uniform(GAP_RANGE_M.0, GAP_RANGE_M.1);
    let drawn = rng.uniform(OFFSET_RANGE_M.0, OFFSET_RANGE_M.1);
    let n = spawn_offset(&setup.opponent_reference, &setup.opponent_vehicle, s + gap, drawn);
    // The ego starts no faster than the opponent: a start 20 m behind a car about to brake,
    // closing at 20 m/s, is a collision no planner can avoid, not a test of one.
    let v = spawn_speed(&setup.ego_reference, s).min(spawn_speed(&setup.opponent_reference, s + gap));
    Scenario {
        track: setup.track_id.clone(),
        seed: rng.next_u64(),
        ego: EgoStart { s_m: s, n_m: 0.0, v_mps: Some(v) },
        mode,
        opponents: vec![OpponentStart { kind, gap_m: gap, n_m: n, v_mps: None }],
        respawn: true,
        distance_m: None,
    }
}

/// What one scenario of a campaign gave.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The ego's metrics.
    pub metrics: Metrics,
    /// Digest of the run's state trace.
    pub digest: String,
}

/// Runs the campaign: the outcome of every scenario, mode-major (`[mode][index]`).
pub fn run(setup: &Arc<Setup>, spec: &CampaignSpec) -> Result<Vec<Vec<Outcome>>, String> {
    run_with(setup, spec, None)
}

/// As [`run`], with `selector` choosing the ego's weights in the `rl` mode's scenarios (an error
/// names the mode when it has none).
pub fn run_with(
    setup: &Arc<Setup>,
    spec: &CampaignSpec,
    selector: Option<&Arc<dyn WeightSelector>>,
) -> Result<Vec<Vec<Outcome>>, String> {
    let jobs: Vec<Scenario> = spec
        .modes
        .iter()
        .flat_map(|&mode| (0..spec.scenarios).map(move |i| (mode, i)))
        .map(|(mode, i)| scenario(setup, spec, mode, i))
        .collect();
    let results = super::pool::map_in_order(&jobs, spec.threads, |sc| run_scenario(setup, sc, selector))
        .map_err(|e| format!("campaign: {e}"))?;
    let mut outcomes = results.into_iter().collect::<Result<Vec<Outcome>, String>>()?.into_iter();
    Ok(spec.modes.iter().map(|_| outcomes.by_ref().take(spec.scenarios).collect()).collect())
}

/// Runs one campaign scenario (e.g. from [`scenario`]) to its end; `selector` chooses the
/// weights in mode `rl` (an error names the mode when it has none). [`run_with`] runs each
/// scenario this way, so running them one by one gives its outcomes.
pub fn run_scenario(
    setup: &Arc<Setup>,
    sc: &Scenario,
    selector: Option<&Arc<dyn WeightSelector>>,
) -> Result<Outcome, String> {
    let mut world = World::for_mode(Arc::clone(setup), sc, selector)?;
    world.run();
    Ok(Outcome { digest: world.digest(), metrics: world.metrics })
}

/// The table row of one mode's scenario outcomes.
pub fn row(mode: &Mode, outcomes: &[Outcome]) -> Row {
    let metrics: Vec<&Metrics> = outcomes.iter().map(|o| &o.metrics).collect();
    let scenarios = metrics.len();
    let collisions = metrics.iter().filter(|m| m.collision).count();
    let times: Vec<f64> = metrics.iter().flat_map(|m| m.overtake_times_s.iter().copied()).collect();
    let laps: Vec<f64> = metrics.iter().filter_map(|m| m.lap_time_s).collect();
    let mean = |x: &[f64]| (!x.is_empty()).then(|| x.iter().sum::<f64>() / x.len() as f64);
    Row {
        mode: mode.name().to_owned(),
        scenarios,
        collisions,
        collision_rate: if scenarios == 0 { 0.0 } else { 100.0 * collisions as f64 / scenarios as f64 },
        collision_ci95_pct: confidence::wilson_ci95_pct(collisions, scenarios),
        mean_overtake_time_s: mean(&times),
        overtakes_per_lap: if scenarios == 0 { 0.0 } else { times.len() as f64 / scenarios as f64 },
        overtakes: times.len(),
        fallback_steps: metrics.iter().map(|m| m.fallback_steps).sum(),
        off_track_steps: metrics.iter().map(|m| m.off_track_steps).sum(),
        mean_lap_time_s: mean(&laps),
    }
}

/// The rows as the paper's Table I: configuration, collision %, time, overtakes per lap (plus
/// our fallback and off-track counts).
pub fn table(opponent: OpponentKind, rows: &[Row]) -> String {
    let title = match opponent {
        OpponentKind::Raceline => "Opponent: Non-reactive Raceline Follower",
        OpponentKind::Reactive => "Opponent: Reactive NR Planner",
    };
    let mut out = format!("{title}\n");
    out += "| Configuration | Collision [%] | Time [s] | Overtakes/Lap | Scenarios | Fallback steps | Off-track steps |\n";
    out += "|---|---|---|---|---|---|---|\n";
    for r in rows {
        let time = r.mean_overtake_time_s.map_or("-".to_owned(), |t| format!("{t:.1}"));
        out += &format!(
            "| {} | {:.1} | {} | {:.2} | {} | {} | {} |\n",
            mode_label(&r.mode),
            r.collision_rate,
            time,
            r.overtakes_per_lap,
            r.scenarios,
            r.fallback_steps,
            r.off_track_steps
        );
    }
    out
}

/// The paper's name of a mode (`nr` → Nominal Racing); other names unchanged.
pub fn mode_label(name: &str) -> &str {
    match name {
        "nr" => "Nominal Racing",
        "ag" => "Aggressive",
        "cd" => "Close Driving",
        "custom" => "Custom weights",
        "rl" => "RL-based (ours)",
        other => other,
    }
}
