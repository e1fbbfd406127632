//! `overtake select --policies FILE[,FILE…] [--scenarios N] [--seed N] [--threads N]
//! [--max-time-ratio R] [--prediction last-plan|current-plan|response] [--json]`: runs each policy's RL campaigns on the validation sets of our
//! own training tracks (`rl::validation::VALIDATION_SETS`) and names the one with the fewest
//! collisions, so a policy can be chosen among snapshots and seeds with the real circuits left
//! unseen. With `--max-time-ratio`, NR runs the same sets as a baseline and only policies whose
//! overtakes take at most R × NR's time are eligible. `--prediction` is how the ego predicts the
//! opponents, as in `campaign`.

use std::sync::Arc;
use std::time::Instant;

use overtake::planner::PlannerConfig;
use overtake::rl::validation::{self, VALIDATION_SETS};
use overtake::sim::campaign::{self, CampaignSpec, Row};
use overtake::sim::{Mode, Setup, WeightSelector};

use crate::args::{self, Spec};
use crate::failure::Failure;
use crate::output::MAX_SCENARIOS;
use crate::{inputs, output};

const SPEC: Spec = Spec {
    options: &["policies", "scenarios", "seed", "threads", "max-time-ratio", "prediction"],
    flags: &["json"],
};

/// Scenarios per set by default: 300 per policy in all, about 50 s on 2 cores.
const DEFAULT_SCENARIOS: usize = 100;
/// The campaigns' seed by default; any other than the evaluation's 1 would do, this one keeps
/// the validation scenarios apart from the reported ones.
const DEFAULT_SEED: u64 = 7;

/// Runs `overtake select` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("select", argv, &SPEC)?;
    let list = parsed.value("policies").ok_or("select: --policies FILE[,FILE...] is required")?;
    let scenarios =
        parsed.parse_within("select", "scenarios", DEFAULT_SCENARIOS, 1..=MAX_SCENARIOS, "a whole number")?;
    let seed: u64 = parsed.parse_or("seed", DEFAULT_SEED, "a whole number")?;
    let threads = output::threads(&parsed, "select")?;
    let max_ratio: Option<f64> = parsed
        .value("max-time-ratio")
        .map(|_| parsed.parse_within("select", "max-time-ratio", 1.0, 0.01..=100.0, "a number"))
        .transpose()?;
    let prediction = inputs::prediction(parsed.value("prediction"), "select")?;
    // Every checkpoint is read and checked before any campaign runs.
    let paths: Vec<&str> = list.split(',').map(str::trim).collect();
    if paths.iter().any(|p| p.is_empty()) {
        return Err(Failure::usage(format!("select: --policies `{list}` has an empty entry")));
    }
    let mut policies: Vec<(String, String, Arc<dyn WeightSelector>)> = Vec::new();
    for path in paths {
        let bytes =
            std::fs::read(path).map_err(|e| Failure::usage(format!("select: --policies {path}: {e}")))?;
        let selector = inputs::selector(&bytes, path, "select", "policies")?;
        policies.push((path.to_owned(), inputs::hash_bytes(&bytes), selector));
    }
    // One setup per track: two sets share Braking Park, and a setup costs a speed profile.
    let mut setups: Vec<Arc<Setup>> = Vec::new();
    for (i, set) in VALIDATION_SETS.iter().enumerate() {
        let earlier = VALIDATION_SETS[..i].iter().position(|s| s.track == set.track);
        let setup = match earlier {
            Some(j) => Arc::clone(&setups[j]),
            None => {
                let (id, track) = inputs::track_by_path_or_id(set.track, "select")?;
                inputs::setup_with(&id, track, PlannerConfig::default(), prediction, "select")?
            }
        };
        setups.push(setup);
    }
    let started = Instant::now();
    // The rows of one mode (with its selector, for RL) on every validation set.
    let rows_of = |mode: Mode, selector: Option<&Arc<dyn WeightSelector>>, name: &str| {
        let mut rows = Vec::new();
        for (set, setup) in VALIDATION_SETS.iter().zip(&setups) {
            let spec = CampaignSpec { scenarios, seed, opponent: set.opponent, modes: vec![mode], threads };
            let outcomes = campaign::run_with(setup, &spec, selector)
                .map_err(|e| Failure::runtime(format!("select: {name}: {e}")))?;
            rows.push(campaign::row(&mode, &outcomes[0]));
        }
        Ok::<Vec<Row>, Failure>(rows)
    };
    let mut results: Vec<Vec<Row>> = Vec::new();
    for (path, _, selector) in &policies {
        results.push(rows_of(Mode::Rl, Some(selector), path)?);
    }
    let scores: Vec<validation::Score> = results.iter().map(|rows| validation::score(rows)).collect();
    let baseline = max_ratio.map(|_| rows_of(Mode::Nr, None, "NR baseline")).transpose()?;
    let ratios: Vec<Option<f64>> = results
        .iter()
        .map(|rows| baseline.as_ref().and_then(|nr| validation::time_ratio(rows, nr)))
        .collect();
    let best = match max_ratio {
        Some(max) => validation::best_within(&scores, &ratios, max),
        None => Some(validation::best(&scores).ok_or("select: --policies names no checkpoint")?),
    };
    let selected = best.map(|b| policies[b].0.clone());
    let wall_s = started.elapsed().as_secs_f64();
    if parsed.flag("json") {
        let sets: Vec<_> = VALIDATION_SETS
            .iter()
            .map(|s| serde_json::json!({ "track": s.track, "opponent": s.opponent.name() }))
            .collect();
        let entries: Vec<_> = policies
            .iter()
            .zip(&results)
            .zip(&scores)
            .zip(&ratios)
            .map(|((((path, hash, _), rows), score), ratio)| {
                serde_json::json!({
                    "policy": path,
                    "hash": hash,
                    "rows": rows,
                    "mean_collision_pct": score.mean_collision_pct,
                    "mean_overtake_time_s": score.mean_overtake_time_s,
                    "time_ratio": ratio,
                })
            })
            .collect();
        let out = serde_json::json!({
            "sets": sets,
            "scenarios": scenarios,
            "seed": seed,
            "threads": threads,
            "policies": entries,
            "selected": selected,
            "max_time_ratio": max_ratio,
            "prediction": prediction.name(),
            "baseline": baseline.as_ref().map(|rows| serde_json::json!({ "mode": "nr", "rows": rows })),
            "wall_s": wall_s,
        });
        println!("{out}");
    } else {
        let heads: Vec<String> =
            VALIDATION_SETS.iter().map(|s| format!("{} {}", s.track, s.opponent.name())).collect();
        println!(
            "{scenarios} scenarios per set, seed {seed}, prediction {}; each set: collision %, overtake time s, overtakes/lap",
            prediction.name()
        );
        println!("| policy | {} | mean collision % | time / NR |", heads.join(" | "));
        println!("|---|{}---|---|", "---|".repeat(heads.len()));
        let cells = |rows: &[Row]| -> String {
            let cells: Vec<String> = rows
                .iter()
                .map(|r| {
                    let time = r.mean_overtake_time_s.map_or_else(|| "–".to_owned(), |t| format!("{t:.1}"));
                    format!("{:.1}, {time}, {:.2}", r.collision_rate, r.overtakes_per_lap)
                })
                .collect();
            cells.join(" | ")
        };
        if let Some(nr) = &baseline {
            println!(
                "| NR (baseline) | {} | {:.1} | 1.00 |",
                cells(nr),
                validation::score(nr).mean_collision_pct
            );
        }
        for ((((path, _, _), rows), score), ratio) in policies.iter().zip(&results).zip(&scores).zip(&ratios)
        {
            let ratio = ratio.map_or_else(|| "–".to_owned(), |r| format!("{r:.2}"));
            println!("| {path} | {} | {:.1} | {ratio} |", cells(rows), score.mean_collision_pct);
        }
        match (&selected, max_ratio) {
            (Some(path), _) => println!("selected: {path}"),
            (None, Some(max)) => println!("selected: none (no policy within {max} x NR's overtake time)"),
            (None, None) => {}
        }
        println!("wall time {wall_s:.1} s on {threads} threads");
    }
    Ok(())
}
