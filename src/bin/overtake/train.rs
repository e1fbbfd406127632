//! `overtake train --track FILE|ID[,…] [--steps N] [--envs N] [--seed N] [--threads N]
//! [--respawn] [--episode-steps N] [--failure-penalty X] [--save-every N] [--init FILE]
//! [--learning-rate X] [--closeness-penalty X] [--braking-starts F] --out FILE.safetensors
//! [--log FILE.jsonl] [--prediction last-plan|current-plan|response] [--obs-version 1|2]
//! [--shield-penalty X [--shield S]] [--json]`: trains the RL behaviour selector with PPO on the given tracks
//! (default: the project's own training tracks) and writes the checkpoint, and with
//! `--save-every` a snapshot `FILE-<env steps>.safetensors` each time another N env steps are done. `--init` fine-tunes a checkpoint instead of starting
//! from fresh weights. `--braking-starts F` starts that share of the episodes 80–300 m before a
//! braking zone instead of anywhere on the lap. `--prediction` is how the cars of the training
//! worlds predict the others. `--obs-version 2` trains on observations that add the opponent's
//! lateral speed and acceleration (`rl::observation`); the default is version 1's layout.
//! `--shield-penalty X` trains behind a lookahead shield of `--shield S` seconds (default 4): a
//! choice that runs into a car within S s when held costs X and is replaced
//! (`rl::race_env::TrainingShield`).

use std::io::Write;
use std::path::Path;
use std::time::Instant;

use overtake::rl::checkpoint::Checkpoint;
use overtake::rl::race_env::TrainingShield;
use overtake::rl::training::{RaceSession, RaceTraining};

use crate::args::{self, Spec};
use crate::failure::Failure;
use crate::{inputs, output};

const SPEC: Spec = Spec {
    options: &[
        "track",
        "steps",
        "envs",
        "seed",
        "threads",
        "out",
        "log",
        "episode-steps",
        "failure-penalty",
        "save-every",
        "init",
        "learning-rate",
        "closeness-penalty",
        "braking-starts",
        "prediction",
        "obs-version",
        "shield-penalty",
        "shield",
    ],
    flags: &["json", "respawn"],
};

/// Default environment steps: a short run (a few minutes on 2 cores); the shipped policy took
/// 2,000,000 with `--respawn` (README, training).
const DEFAULT_STEPS: u64 = 300_000;
/// Largest failure (and closeness) penalty accepted: a hundred times the success reward's
/// default is far past any useful value, and keeps the returns (and the value loss) finite.
const MAX_PENALTY: f64 = 100.0;
/// Largest Adam learning rate accepted: far above any that trains this network stably.
const MAX_LEARNING_RATE: f64 = 0.1;
/// Most environment steps accepted.
const MAX_STEPS: u64 = 1_000_000_000;

/// Runs `overtake train` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("train", argv, &SPEC)?;
    let out = parsed.value("out").ok_or("train: --out FILE.safetensors is required")?;
    let steps = parsed.parse_within("train", "steps", DEFAULT_STEPS, 1..=MAX_STEPS, "a whole number")?;
    let envs = parsed.parse_within("train", "envs", 8, 1..=256, "a whole number")?;
    let threads = output::threads(&parsed, "train")?;
    let seed: u64 = parsed.parse_or("seed", 1, "a whole number")?;
    let mut training = RaceTraining::new(seed, steps);
    let episode_steps =
        parsed.parse_within("train", "episode-steps", training.env.max_steps, 1..=4000, "a whole number")?;
    let penalty =
        |name: &str, default: f64| parsed.parse_within("train", name, default, 0.0..=MAX_PENALTY, "a number");
    let failure = penalty("failure-penalty", training.env.reward.failure)?;
    let closeness = penalty("closeness-penalty", training.env.reward.closeness)?;
    let braking_starts = parsed.parse_within(
        "train",
        "braking-starts",
        training.env.braking_starts,
        0.0..=1.0,
        "a share in 0–1",
    )?;
    let save_every: Option<u64> = parsed
        .value("save-every")
        .map(|_| parsed.parse_within("train", "save-every", 1, 1..=MAX_STEPS, "a whole number"))
        .transpose()?;
    training.ppo.learning_rate = parsed.parse_within(
        "train",
        "learning-rate",
        training.ppo.learning_rate,
        1e-9..=MAX_LEARNING_RATE,
        "a number",
    )?;
    let prediction = inputs::prediction(parsed.value("prediction"), "train")?;
    let versions = overtake::rl::observation::RACE_SPECS.map(|s| s.version);
    let obs_version = parsed.parse_within(
        "train",
        "obs-version",
        training.env.obs_version,
        versions[0]..=versions[versions.len() - 1],
        "a whole number",
    )?;
    let shield = training_shield(&parsed)?;
    let init = parsed.value("init").map(read_init).transpose()?;
    let mut setups = Vec::new();
    let mut ids = Vec::new();
    // By default the project's own tracks (`rl::training::TRAINING_TRACKS`); the real circuits
    // stay unseen by evaluation.
    let default = overtake::rl::training::TRAINING_TRACKS.join(",");
    for value in parsed.value("track").unwrap_or(&default).split(',') {
        let (id, track) = inputs::track_by_path_or_id(value.trim(), "train")?;
        let config = overtake::planner::PlannerConfig::default();
        setups.push(inputs::setup_with(&id, track, config, prediction, "train")?);
        ids.push(id);
    }
    let log_path = parsed.value("log").map_or_else(|| Path::new(out).with_extension("jsonl"), Into::into);
    let mut log = std::fs::File::create(&log_path)
        .map_err(|e| Failure::runtime(format!("train: --log {}: {e}", log_path.display())))?;
    training.envs = envs;
    training.ppo.threads = threads;
    training.env.respawn = parsed.flag("respawn");
    training.env.max_steps = episode_steps;
    training.env.reward.failure = failure;
    training.env.reward.closeness = closeness;
    training.env.braking_starts = braking_starts;
    training.env.obs_version = obs_version;
    training.env.shield = shield;
    let started = Instant::now();
    let json = parsed.flag("json");
    let mut write_error = None;
    let init_summary = init.as_ref().map_or(serde_json::Value::Null, |(path, hash, checkpoint)| {
        serde_json::json!({ "path": path, "hash": hash, "env_steps": checkpoint.env_steps })
    });
    let mut session = match init {
        Some((path, _, checkpoint)) => RaceSession::starting_from(&setups, &training, checkpoint)
            .map_err(|e| Failure::usage(format!("train: --init {path}: {e}"))),
        None => RaceSession::new(&setups, &training).map_err(|e| Failure::runtime(format!("train: {e}"))),
    }?;
    let mut snapshots = Vec::new();
    while !session.done() {
        let before = session.env_steps();
        let update = session.update().map_err(|e| Failure::runtime(format!("train: {e}")))?;
        if let Err(e) = update.write_json_line(&mut log) {
            write_error.get_or_insert(e);
        }
        if !json {
            eprintln!("{}", update.to_json_line());
        }
        // An update takes envs × n_steps env steps, so a snapshot falls at the first update
        // boundary at or past each multiple of N, and the final checkpoint is `--out` itself.
        let steps = session.env_steps();
        if let Some(every) = save_every
            && before / every < steps / every
            && !session.done()
        {
            let path = snapshot_path(out, steps);
            let bytes = session.checkpoint_bytes().map_err(|e| Failure::runtime(format!("train: {e}")))?;
            std::fs::write(&path, bytes)
                .map_err(|e| Failure::runtime(format!("train: --save-every {}: {e}", path.display())))?;
            snapshots.push(path.display().to_string());
        }
    }
    let checkpoint = session.into_checkpoint();
    if let Some(e) = write_error {
        return Err(Failure::runtime(format!("train: --log {}: {e}", log_path.display())));
    }
    log.flush().map_err(|e| Failure::runtime(format!("train: --log {}: {e}", log_path.display())))?;
    checkpoint.save(Path::new(out)).map_err(|e| Failure::runtime(format!("train: --out {out}: {e}")))?;
    let wall_s = started.elapsed().as_secs_f64();
    if json {
        let summary = serde_json::json!({
            "out": out,
            "log": log_path.display().to_string(),
            "tracks": ids,
            "env_steps": checkpoint.env_steps,
            "envs": envs,
            "threads": threads,
            "seed": seed,
            "respawn": training.env.respawn,
            "episode_steps": episode_steps,
            "failure_penalty": failure,
            "closeness_penalty": closeness,
            "braking_starts": braking_starts,
            "prediction": prediction.name(),
            "obs_version": obs_version,
            "wall_s": wall_s,
            "snapshots": snapshots,
            "init": init_summary,
            "learning_rate": training.ppo.learning_rate,
            "shield_s": shield.map(|s| s.horizon_s),
            "shield_penalty": shield.map(|s| s.penalty),
        });
        println!("{summary}");
    } else {
        println!("trained {} steps on {} in {wall_s:.0} s: {out}", checkpoint.env_steps, ids.join(", "));
    }
    Ok(())
}

/// The training shield of `--shield-penalty X` and `--shield S` (default
/// [`overtake::sim::shield::DEFAULT_HORIZON_S`]); `--shield` alone is an error, since a shield
/// without a penalty would only hide the danger from the agent.
fn training_shield(parsed: &args::Parsed) -> Result<Option<TrainingShield>, Failure> {
    let horizon_s = inputs::shield_horizon(parsed.value("shield"), "--shield", "train")?;
    if parsed.value("shield-penalty").is_none() {
        return match horizon_s {
            Some(_) => Err(Failure::usage(
                "train: --shield needs --shield-penalty X (the cost of a choice the shield replaces)",
            )),
            None => Ok(None),
        };
    }
    let penalty = parsed.parse_within("train", "shield-penalty", 0.0, 0.0..=MAX_PENALTY, "a number")?;
    let horizon_s = horizon_s.unwrap_or(overtake::sim::shield::DEFAULT_HORIZON_S);
    Ok(Some(TrainingShield { horizon_s, penalty }))
}

/// The `--init` checkpoint at `path` as (path, hash, checkpoint), read before the tracks are
/// built so an unreadable file fails at once; whether it fits the run (observation spec, action
/// library) is [`RaceSession::starting_from`]'s check.
fn read_init(path: &str) -> Result<(String, String, Checkpoint), Failure> {
    let bytes = std::fs::read(path).map_err(|e| Failure::usage(format!("train: --init {path}: {e}")))?;
    let checkpoint = Checkpoint::from_bytes_unchecked(&bytes)
        .map_err(|e| Failure::usage(format!("train: --init {path}: {e}")))?;
    Ok((path.to_owned(), inputs::hash_bytes(&bytes), checkpoint))
}

/// `FILE.safetensors` → `FILE-<steps>.safetensors`, next to it.
fn snapshot_path(out: &str, steps: u64) -> std::path::PathBuf {
    let out = Path::new(out);
    let stem = out.file_stem().map_or_else(|| "checkpoint".into(), |s| s.to_string_lossy());
    let ext = out.extension().map_or_else(|| "safetensors".into(), |e| e.to_string_lossy());
    out.with_file_name(format!("{stem}-{steps}.{ext}"))
}
