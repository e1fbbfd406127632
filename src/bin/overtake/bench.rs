//! `overtake bench planner [--grid LxS] [--relative] [--pace] [--choice] [--fresh] [--track FILE]
//! [--runs N] [--json]`: times one full planning cycle (ego on the raceline, one slower opponent 30 m ahead),
//! repeated; `--choice` times the cycle as the simulator runs it ([`Detail::Choice`]). Each cycle
//! reuses the last one's candidate buffers, as the simulator's cars do; `--fresh` allocates them
//! anew every cycle instead.

use std::time::Instant;

use overtake::planner::{self, Detail, PlanRequest, PlannerConfig, ReferenceLine, WeightSet, fixture};
use overtake::track::Track;
use overtake::vehicle::Vehicle;

use crate::args::{self, Spec};
use crate::failure::Failure;
use crate::inputs;

const SPEC: Spec =
    Spec { options: &["grid", "track", "runs"], flags: &["relative", "pace", "choice", "fresh", "json"] };

/// Runs `overtake bench <what>` with the arguments after `bench`.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let Some((what, rest)) = argv.split_first() else {
        return Err(Failure::usage("bench: say what to time: `overtake bench planner`"));
    };
    if what != "planner" {
        return Err(Failure::usage(format!("bench: unknown benchmark `{what}` (known: planner)")));
    }
    let parsed = args::parse("bench planner", rest, &SPEC)?;
    // The grid alone by default (the 15×40 and 1200-candidate targets); `--pace` adds the
    // pace groups the simulator plans with.
    let mut config = PlannerConfig {
        relative: parsed.flag("relative"),
        pace: parsed.flag("pace"),
        ..PlannerConfig::default()
    };
    if let Some(grid) = parsed.value("grid") {
        let parts: Option<Vec<usize>> = grid.split('x').map(|p| p.parse().ok()).collect();
        match parts.as_deref() {
            Some([lateral, speed]) => (config.lateral_samples, config.speed_samples) = (*lateral, *speed),
            _ => return Err(Failure::usage(format!("bench planner: --grid `{grid}` must look like 15x40"))),
        }
    }
    config.validate().map_err(|e| Failure::usage(format!("bench planner: --grid: {e}")))?;
    let runs: usize = parsed.parse_or("runs", 200, "a whole number")?;
    if runs == 0 {
        return Err(Failure::usage(format!("bench planner: --runs {runs} must be at least 1")));
    }
    let track = match parsed.value("track") {
        Some(_) => inputs::track(&parsed, "bench planner")?,
        None => default_track()?,
    };
    let detail = if parsed.flag("choice") { Detail::Choice } else { Detail::Full };
    let buffers = if parsed.flag("fresh") { Buffers::Fresh } else { Buffers::Reused };
    let (micros, feasible) = time_cycles(&track, &config, detail, buffers, runs)?;
    let median = micros[runs / 2];
    let candidates = config.candidates();
    if parsed.flag("json") {
        let out = serde_json::json!({
            "candidates": candidates,
            "points_per_candidate": config.points,
            "cycle_us_median": median,
            "cycle_us_min": micros[0],
            "per_candidate_ns": median * 1e3 / candidates as f64,
            "feasible": feasible,
            "detail": if detail == Detail::Choice { "choice" } else { "full" },
            "buffers": if buffers == Buffers::Fresh { "fresh" } else { "reused" },
            "runs": runs,
            "track": track.name(),
        });
        println!("{out}");
    } else {
        println!(
            "planner cycle, {candidates} candidates x {} points on {}: median {median:.0} us ({:.0} ns per candidate), {feasible} feasible, {runs} runs",
            config.points,
            track.name(),
            median * 1e3 / candidates as f64
        );
    }
    Ok(())
}

/// Where a timed cycle puts its candidates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Buffers {
    /// Into the previous cycle's buffers (as the simulator's cars plan).
    Reused,
    /// Into buffers allocated for the cycle.
    Fresh,
}

/// Times `runs` planning cycles of `config` on `track` (ego on the raceline, one slower opponent
/// ahead) worked out to `detail`, with `buffers`: the cycle times in µs, sorted, and the feasible
/// candidates of the last cycle (with [`Detail::Choice`]: of those evaluated to their end).
pub fn time_cycles(
    track: &Track,
    config: &PlannerConfig,
    detail: Detail,
    buffers: Buffers,
    runs: usize,
) -> Result<(Vec<f64>, usize), Failure> {
    let vehicle = Vehicle::ego_preset();
    let reference = ReferenceLine::for_track(track, &vehicle).map_err(Failure::usage)?;
    let (ego, prediction) = fixture::one_opponent_ahead(&reference, &vehicle, config);
    let mut micros = Vec::with_capacity(runs);
    let mut feasible = 0;
    let request = PlanRequest {
        reference: &reference,
        vehicle: &vehicle,
        config,
        start: &ego,
        opponents: std::slice::from_ref(&prediction),
        weights: &WeightSet::NR,
        continuation: None,
    };
    let mut spent = planner::Candidates::default();
    for _ in 0..runs.max(1) {
        let reuse = match buffers {
            Buffers::Reused => std::mem::take(&mut spent),
            Buffers::Fresh => planner::Candidates::default(),
        };
        let started = Instant::now();
        let plan = planner::plan_reusing(&request, detail, reuse);
        micros.push(started.elapsed().as_secs_f64() * 1e6);
        feasible = plan.feasible();
        if buffers == Buffers::Reused {
            spent = plan.candidates;
        }
    }
    micros.sort_by(f64::total_cmp);
    Ok((micros, feasible))
}

/// The bench's default track: the shipped Yas Marina.
pub fn default_track() -> Result<Track, Failure> {
    Track::parse("tracks/yas_marina.json", include_str!("../../../tracks/yas_marina.json"))
        .map_err(|e| Failure::runtime(e.to_string()))
}
