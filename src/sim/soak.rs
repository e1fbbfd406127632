//! The soak test (issue 8): every track of a folder × every mode, alone and with a reactive
//! opponent ahead, over a number of laps. After every step each car's state must be finite
//! ([`super::finite`]); a panic is caught per run, so one bad run cannot end the soak; fallback,
//! off-track and collision counts are kept per run. Runs go on worker threads with results in a
//! fixed order, so the thread count cannot change the report.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use super::finite::non_finite;
use super::pool::map_in_order;
use super::scenario::{EgoStart, Mode, OpponentKind, OpponentStart, Scenario};
use super::{MAX_STEPS, Setup, WeightSelector, World};
use crate::planner::PlannerConfig;
use crate::track::{Track, shipped};

/// Start gap of the reactive opponent ahead of the ego, m.
pub const OPPONENT_GAP_M: f64 = 40.0;
/// Most laps a soak run accepts (each lap may take up to [`MAX_STEPS`] steps).
pub const MAX_LAPS: f64 = 10.0;
/// Seed of every run (respawned opponents' gaps and offsets).
pub const SEED: u64 = 1;
/// What to run on every track.
#[derive(Clone, Debug, PartialEq)]
pub struct SoakSpec {
    /// Laps per run (positive, at most [`MAX_LAPS`]; 0.2 is a fifth of a lap).
    pub laps: f64,
    /// The ego modes; `rl` needs a selector.
    pub modes: Vec<Mode>,
    /// Worker threads (1: the calling thread).
    pub threads: usize,
}

/// With whom the ego drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Company {
    /// No other car.
    Alone,
    /// A reactive opponent [`OPPONENT_GAP_M`] ahead on the raceline, replaced by a new one once
    /// the ego is 100 m past it (respawn on).
    Reactive,
}

impl Company {
    /// Both, in report order.
    pub const ALL: [Company; 2] = [Company::Alone, Company::Reactive];

    /// `none` or `reactive`, as in the report.
    pub fn name(self) -> &'static str {
        match self {
            Company::Alone => "none",
            Company::Reactive => "reactive",
        }
    }
}

/// What one run gave.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunReport {
    /// The track file's name.
    pub track: String,
    /// Ego mode name.
    pub mode: String,
    /// `none` or `reactive` ([`Company::name`]).
    pub opponent: String,
    /// Laps asked for.
    pub laps: f64,
    /// Steps taken (0.35 s each).
    pub steps: usize,
    /// Ego steps whose plan had no feasible candidate.
    pub fallback_steps: usize,
    /// Ego steps with its footprint off the track.
    pub off_track_steps: usize,
    /// Whether two cars touched; a collision ends the run, as it ends any scenario.
    pub collision: bool,
    /// Why the run ended: `distance`, `collision` or `step_limit`; `null` when it stopped early
    /// (a panic, a non-finite state, an error).
    pub end: Option<String>,
    /// The first non-finite quantity, with its step (the run stops there), or `null`.
    pub non_finite: Option<String>,
    /// The panic message, or `null`.
    pub panic: Option<String>,
    /// Why the run could not start (e.g. a scenario out of range), or `null`.
    pub error: Option<String>,
    /// Wall time of the run, s.
    pub wall_s: f64,
}

impl RunReport {
    /// Whether the run shows a problem: a panic, a non-finite state or an error.
    pub fn is_problem(&self) -> bool {
        self.panic.is_some() || self.non_finite.is_some() || self.error.is_some()
    }
}

/// A track file that could not be loaded or set up (raceline, reference lines).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FailedTrack {
    /// The file's name.
    pub track: String,
    /// Why (a panic while loading is reported here too, as `panic: …`).
    pub error: String,
}

/// The whole soak: runs track-major, then mode, then [`Company::ALL`], and the failed files.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SoakReport {
    /// Every run, in a fixed order.
    pub runs: Vec<RunReport>,
    /// Files that failed to load, in file order.
    pub failed: Vec<FailedTrack>,
}

impl SoakReport {
    /// Problem runs plus failed files.
    pub fn problems(&self) -> usize {
        self.runs.iter().filter(|r| r.is_problem()).count() + self.failed.len()
    }
}

/// Loads every file and runs every mode × [`Company::ALL`] on each that loaded; `selector` drives
/// mode `rl` (without one, an `rl` run is an error row).
pub fn soak(files: &[PathBuf], spec: &SoakSpec, selector: Option<&Arc<dyn WeightSelector>>) -> SoakReport {
    let loaded = map_in_order(files, spec.threads, |path| {
        caught(|| load(path)).unwrap_or_else(|panic| Err(format!("panic: {panic}")))
    })
    .unwrap_or_else(|e| files.iter().map(|_| Err(e.clone())).collect());
    let mut failed = Vec::new();
    let mut setups = Vec::new();
    for (path, result) in files.iter().zip(loaded) {
        match result {
            Ok(setup) => setups.push((file_name(path), setup)),
            Err(error) => failed.push(FailedTrack { track: file_name(path), error }),
        }
    }
    let jobs: Vec<(usize, Mode, Company)> = (0..setups.len())
        .flat_map(|t| spec.modes.iter().flat_map(move |&m| Company::ALL.map(|c| (t, m, c))))
        .collect();
    let runs = map_in_order(&jobs, spec.threads, |&(t, mode, company)| {
        let (name, setup) = &setups[t];
        run(name, setup, mode, company, spec.laps, selector)
    })
    // Every panic is caught inside `run`, so the workers cannot stop early; should one, the
    // soak says so rather than report fewer runs.
    .unwrap_or_else(|e| {
        jobs.iter()
            .map(|&(t, mode, company)| RunReport {
                error: Some(e.clone()),
                ..empty(&setups[t].0, mode, company, spec.laps)
            })
            .collect()
    });
    SoakReport { runs, failed }
}

/// The scenario of one run: the ego at s = 0 on the raceline at its target speed, alone or with
/// a reactive opponent 40 m ahead on the raceline; respawn on; `laps` laps (a whole lap is the
/// default distance, as in `overtake run`).
pub fn scenario(setup: &Setup, mode: Mode, company: Company, laps: f64) -> Scenario {
    let opponents = match company {
        Company::Alone => Vec::new(),
        Company::Reactive => {
            vec![OpponentStart { kind: OpponentKind::Reactive, gap_m: OPPONENT_GAP_M, n_m: 0.0, v_mps: None }]
        }
    };
    Scenario {
        track: setup.track_id.clone(),
        seed: SEED,
        ego: EgoStart { s_m: 0.0, n_m: 0.0, v_mps: None },
        mode,
        opponents,
        respawn: true,
        distance_m: (laps != 1.0).then(|| laps * setup.ego_reference.length()),
    }
}

/// Runs one scenario of the soak to its end, checking every car's state after every step, with
/// panics caught; `track` names the file in the report.
pub fn run(
    track: &str,
    setup: &Arc<Setup>,
    mode: Mode,
    company: Company,
    laps: f64,
    selector: Option<&Arc<dyn WeightSelector>>,
) -> RunReport {
    let started = Instant::now();
    let mut report = empty(track, mode, company, laps);
    let sc = scenario(setup, mode, company, laps);
    let outcome = caught(AssertUnwindSafe(|| drive(setup, &sc, selector, &mut report)));
    match outcome {
        Ok(Ok(())) => {}
        Ok(Err(error)) => report.error = Some(error),
        Err(panic) => report.panic = Some(panic),
    }
    report.wall_s = started.elapsed().as_secs_f64();
    report
}

/// Builds the world and steps it to the end or to the first non-finite state, filling `report`
/// as it goes (so a panic keeps the counts up to it).
fn drive(
    setup: &Arc<Setup>,
    sc: &Scenario,
    selector: Option<&Arc<dyn WeightSelector>>,
    report: &mut RunReport,
) -> Result<(), String> {
    let mut world =
        World::for_mode(Arc::clone(setup), sc, selector).map_err(|e| format!("laps {}: {e}", report.laps))?;
    // One lap's allowance per lap begun, so a multi-lap run is not cut short by the limit.
    world.set_step_limit(MAX_STEPS.saturating_mul(report.laps.ceil().max(1.0) as usize));
    let mut bad = non_finite(&world);
    while bad.is_none() && world.end.is_none() {
        world.step();
        let m = &world.metrics;
        (report.steps, report.fallback_steps, report.off_track_steps, report.collision) =
            (m.steps, m.fallback_steps, m.off_track_steps, m.collision);
        bad = non_finite(&world);
    }
    match bad {
        Some(what) => report.non_finite = Some(format!("step {}: {what}", world.step)),
        None => report.end = world.end.map(|e| e.name().to_owned()),
    }
    Ok(())
}

/// A report of a run that has not run yet.
fn empty(track: &str, mode: Mode, company: Company, laps: f64) -> RunReport {
    RunReport {
        track: track.to_owned(),
        mode: mode.name().to_owned(),
        opponent: company.name().to_owned(),
        laps,
        steps: 0,
        fallback_steps: 0,
        off_track_steps: 0,
        collision: false,
        end: None,
        non_finite: None,
        panic: None,
        error: None,
        wall_s: 0.0,
    }
}

/// The track in `path` and its world setup (raceline optimised when the file has none cached).
fn load(path: &Path) -> Result<Arc<Setup>, String> {
    let track = Track::load(path).map_err(|e| e.to_string())?;
    let id = shipped::id_from_path(&path.to_string_lossy());
    Setup::new(&id, track, PlannerConfig::default()).map(Arc::new)
}

/// `f()`, or its panic message.
fn caught<T>(f: impl FnOnce() -> T + std::panic::UnwindSafe) -> Result<T, String> {
    catch_unwind(f).map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".to_owned())
    })
}

fn file_name(path: &Path) -> String {
    path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned())
}
