//! `overtake distill [--policy FILE] --out FILE.safetensors [--track ID|FILE,…]
//! [--opponents raceline,reactive] [--scenarios N] [--seed N] [--shield S] [--rounds N]
//! [--epochs N] [--learning-rate X] [--foresight-weight W] [--logit-anchor W] [--threads N]
//! [--prediction last-plan|current-plan|response] [--json]`: drives the policy behind the
//! lookahead shield on campaign scenarios of our own tracks (default: the training tracks
//! against both opponent kinds, seed 11, apart from validation's 7 and evaluation's 1), and
//! trains a copy of it away from every set whose held play ran into a car and towards its own
//! distribution elsewhere (`rl::distill`). With `--rounds N` each later round drives the last
//! round's student, adds its steps to the data and fits a fresh copy of the policy on it all;
//! each earlier round's student is written next to `--out` as `FILE-round<N>.safetensors`.

use std::sync::Arc;
use std::time::Instant;

use overtake::rl::PolicySelector;
use overtake::rl::checkpoint::Checkpoint;
use overtake::rl::distill::{self, DistillConfig, EpochLog, Sample};
use overtake::sim::{OpponentKind, Setup};

use crate::args::{self, Spec};
use crate::failure::Failure;
use crate::output::MAX_SCENARIOS;
use crate::{inputs, output};

const SPEC: Spec = Spec {
    options: &[
        "policy",
        "out",
        "track",
        "opponents",
        "scenarios",
        "seed",
        "shield",
        "rounds",
        "epochs",
        "learning-rate",
        "foresight-weight",
        "logit-anchor",
        "threads",
        "prediction",
    ],
    flags: &["json"],
};

/// Scenarios per (track, opponent) set by default.
const DEFAULT_SCENARIOS: usize = 60;
/// The collection seed by default: neither validation's 7 nor evaluation's 1.
const DEFAULT_SEED: u64 = 11;

/// Runs `overtake distill` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("distill", argv, &SPEC)?;
    let out = parsed.value("out").ok_or("distill: --out FILE.safetensors is required")?;
    let scenarios = parsed.parse_within(
        "distill",
        "scenarios",
        DEFAULT_SCENARIOS,
        1..=MAX_SCENARIOS,
        "a whole number",
    )?;
    let seed: u64 = parsed.parse_or("seed", DEFAULT_SEED, "a whole number")?;
    let rounds = parsed.parse_within("distill", "rounds", 1, 1..=20, "a whole number")?;
    let threads = output::threads(&parsed, "distill")?;
    let horizon_s = inputs::shield_horizon(parsed.value("shield"), "--shield", "distill")?
        .unwrap_or(overtake::sim::shield::DEFAULT_HORIZON_S);
    let defaults = DistillConfig::default();
    let config = DistillConfig {
        epochs: parsed.parse_within("distill", "epochs", defaults.epochs, 1..=1000, "a whole number")?,
        learning_rate: parsed.parse_within(
            "distill",
            "learning-rate",
            defaults.learning_rate,
            1e-9..=0.1,
            "a number",
        )?,
        foresight_weight: parsed.parse_within(
            "distill",
            "foresight-weight",
            defaults.foresight_weight,
            0.0..=1e6,
            "a number",
        )?,
        logit_anchor: parsed.parse_within(
            "distill",
            "logit-anchor",
            defaults.logit_anchor,
            0.0..=1e6,
            "a number",
        )?,
        seed,
        ..defaults
    };
    let prediction = inputs::prediction(parsed.value("prediction"), "distill")?;
    let (bytes, name) = inputs::policy_bytes(parsed.value("policy"), "distill")?;
    // Read and checked once (a racing layout, one weight set per action); each round's student
    // starts as a fresh copy of these bytes.
    let teacher = Arc::new(
        PolicySelector::from_bytes(&bytes, name)
            .map_err(|e| Failure::usage(format!("distill: --policy {name}: {e}")))?,
    );
    let mut opponents = Vec::new();
    let kinds = parsed.value("opponents").unwrap_or("raceline,reactive");
    for kind in kinds.split(',') {
        opponents.push(OpponentKind::from_name(kind.trim()).ok_or_else(|| {
            Failure::usage(format!("distill: --opponents `{kinds}`: `{kind}` must be raceline or reactive"))
        })?);
    }
    let default = overtake::rl::training::TRAINING_TRACKS.join(",");
    let mut sets: Vec<(Arc<Setup>, OpponentKind)> = Vec::new();
    for value in parsed.value("track").unwrap_or(&default).split(',') {
        let (id, track) = inputs::track_by_path_or_id(value.trim(), "distill")?;
        let setup = inputs::setup_with(
            &id,
            track,
            overtake::planner::PlannerConfig::default(),
            prediction,
            "distill",
        )?;
        sets.extend(opponents.iter().map(|&kind| (Arc::clone(&setup), kind)));
    }
    let json = parsed.flag("json");
    let started = Instant::now();
    let mut samples: Vec<Sample> = Vec::new();
    let mut driver = Arc::clone(&teacher);
    let mut reports = Vec::new();
    let mut student_bytes = Vec::new();
    for round in 1..=rounds {
        let collected =
            distill::collect(&driver, &sets, scenarios, seed + round as u64 - 1, horizon_s, threads)
                .map_err(|e| Failure::runtime(format!("distill: round {round}: {e}")))?;
        for set in &collected.sets {
            if !json {
                eprintln!(
                    "round {round}: {} {}: {} scenarios, {} steps, {} with a foreseen contact, {} interventions, {} collisions, {} overtakes",
                    set.track,
                    set.opponent,
                    set.scenarios,
                    set.steps,
                    set.foreseen,
                    set.interventions,
                    set.collisions,
                    set.overtakes
                );
            }
        }
        let sets_json = serde_json::json!(collected.sets);
        samples.extend(collected.samples);
        let mut student = Checkpoint::from_bytes_unchecked(&bytes)
            .map_err(|e| Failure::runtime(format!("distill: round {round}: {e}")))?;
        let mut epochs: Vec<EpochLog> = Vec::new();
        distill::fit(teacher.policy(), &mut student.policy, &samples, &config, |log| {
            if !json {
                eprintln!("{}", serde_json::to_string(log).unwrap_or_default());
            }
            epochs.push(log.clone());
        })
        .map_err(|e| Failure::runtime(format!("distill: round {round}: {e}")))?;
        student_bytes = student.to_bytes().map_err(|e| Failure::runtime(format!("distill: {e}")))?;
        let mut report = serde_json::json!({ "round": round, "sets": sets_json, "epochs": epochs });
        if round < rounds {
            let path = round_path(out, round);
            std::fs::write(&path, &student_bytes)
                .map_err(|e| Failure::runtime(format!("distill: --out {}: {e}", path.display())))?;
            report["out"] = serde_json::json!(path.display().to_string());
        }
        reports.push(report);
        if round < rounds {
            driver = Arc::new(
                PolicySelector::from_bytes(&student_bytes, name)
                    .map_err(|e| Failure::runtime(format!("distill: round {round}: {e}")))?,
            );
        }
    }
    std::fs::write(out, &student_bytes)
        .map_err(|e| Failure::runtime(format!("distill: --out {out}: {e}")))?;
    let wall_s = started.elapsed().as_secs_f64();
    let interventions = samples.iter().filter(|s| s.intervened()).count();
    let foreseen = samples.iter().filter(|s| s.foreseen()).count();
    if json {
        let summary = serde_json::json!({
            "out": out,
            "policy": name,
            "policy_hash": inputs::hash_bytes(&bytes),
            "hash": inputs::hash_bytes(&student_bytes),
            "scenarios": scenarios,
            "seed": seed,
            "shield_s": horizon_s,
            "rounds": reports,
            "samples": samples.len(),
            "interventions": interventions,
            "foreseen": foreseen,
            "config": config,
            "prediction": prediction.name(),
            "threads": threads,
            "wall_s": wall_s,
        });
        println!("{summary}");
    } else {
        println!(
            "distilled the {horizon_s} s shield into {name} from {} steps ({interventions} interventions) in {wall_s:.0} s: {out}",
            samples.len()
        );
    }
    Ok(())
}

/// `FILE.safetensors` → `FILE-round<N>.safetensors`, next to it: the student of an earlier round.
fn round_path(out: &str, round: usize) -> std::path::PathBuf {
    let out = std::path::Path::new(out);
    let stem = out.file_stem().map_or_else(|| "student".into(), |s| s.to_string_lossy());
    let ext = out.extension().map_or_else(|| "safetensors".into(), |e| e.to_string_lossy());
    out.with_file_name(format!("{stem}-round{round}.{ext}"))
}
