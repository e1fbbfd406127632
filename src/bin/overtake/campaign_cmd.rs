//! `overtake campaign --track FILE|ID --opponent raceline|reactive --modes nr,ag,cd[,rl]
//! [--policy FILE.safetensors] [--scenarios N] [--seed N] [--threads N] [--scales K=V,...]
//! [--prediction last-plan|current-plan|response] [--shield SECONDS] [--json]`: the paper's Table I for one track and opponent kind; `rl` runs the trained policy
//! of `--policy` (default: the shipped one), behind a lookahead shield over `--shield` seconds if given; `--scales` changes the planner's cost scalings
//! for every car (calibration runs), `--prediction` how planning cars predict the others. With `--shard K/N [--out FILE.json]` it runs every N-th scenario from the
//! K-th and writes a part file for `overtake merge`.

use std::collections::BTreeMap;
use std::time::Instant;

use overtake::results::{self, Block, Part, Plan, Work};
use overtake::sim::Shard;
use overtake::sim::campaign::{self, CampaignSpec, DEFAULT_SCENARIOS};

use crate::args::{self, Spec};
use crate::failure::Failure;
use crate::output::MAX_SCENARIOS;
use crate::{inputs, output};

const SPEC: Spec = Spec {
    options: &[
        "track",
        "opponent",
        "modes",
        "policy",
        "scenarios",
        "seed",
        "threads",
        "shard",
        "out",
        "scales",
        "prediction",
        "shield",
    ],
    flags: &["json"],
};

/// Runs `overtake campaign` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("campaign", argv, &SPEC)?;
    let track_arg = parsed.value("track").ok_or("campaign: --track FILE|ID is required")?;
    let opponent = inputs::opponent_kind(
        parsed.value("opponent").ok_or("campaign: --opponent raceline|reactive is required")?,
        "campaign",
    )?;
    let modes_list = parsed.value("modes").ok_or("campaign: --modes nr,ag,cd is required")?;
    let modes = modes_list
        .split(',')
        .map(|m| {
            overtake::sim::Mode::preset(m.trim()).ok_or_else(|| {
                Failure::usage(format!("campaign: --modes entry `{m}` must be nr, ag, cd or rl"))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let scenarios = parsed.parse_within(
        "campaign",
        "scenarios",
        DEFAULT_SCENARIOS,
        1..=MAX_SCENARIOS,
        "a whole number",
    )?;
    let threads = output::threads(&parsed, "campaign")?;
    let costs = inputs::scales(parsed.value("scales"), "campaign")?;
    let prediction = inputs::prediction(parsed.value("prediction"), "campaign")?;
    let shard = parsed.value("shard").map(Shard::parse).transpose().map_err(|e| format!("campaign: {e}"))?;
    if shard.is_none() && parsed.value("out").is_some() {
        return Err(Failure::usage("campaign: --out FILE goes with --shard K/N (it names the part file)"));
    }
    let spec = CampaignSpec {
        scenarios,
        seed: parsed.parse_or("seed", 1, "a whole number")?,
        opponent,
        modes,
        threads,
    };
    let shield_s = inputs::shield_horizon(parsed.value("shield"), "--shield", "campaign")?;
    let started = Instant::now();
    // The policy before the track: a bad checkpoint fails before the raceline is optimised.
    let (selector, policy_hash) =
        match (parsed.value("policy"), spec.modes.contains(&overtake::sim::Mode::Rl)) {
            (path, true) => {
                let (bytes, name) = inputs::policy_bytes(path, "campaign")?;
                let selector = inputs::selector(&bytes, name, "campaign", "policy")?;
                (Some(inputs::shielded(selector, shield_s)?), Some(inputs::hash_bytes(&bytes)))
            }
            (_, false) if shield_s.is_some() => {
                return Err(Failure::usage("campaign: --shield is used only with mode rl in --modes"));
            }
            (Some(_), false) => {
                return Err(Failure::usage("campaign: --policy is used only with mode rl in --modes"));
            }
            (None, false) => (None, None),
        };
    let (id, track) = inputs::track_by_path_or_id(track_arg, "campaign")?;
    let name = track.name().to_owned();
    let config = overtake::planner::PlannerConfig { costs, ..Default::default() };
    let setup = inputs::setup_with(&id, track, config, prediction, "campaign")?;
    if let Some(shard) = shard {
        let mut inputs_map = BTreeMap::from([(id.clone(), track_identity(track_arg)?)]);
        if let Some(hash) = policy_hash {
            inputs_map.insert("policy".to_owned(), hash);
        }
        let plan = Plan {
            command: "campaign".to_owned(),
            blocks: vec![Block {
                name: "campaign".to_owned(),
                track: id.clone(),
                work: Work::Campaign {
                    opponent: opponent.name().to_owned(),
                    modes: spec.modes.iter().map(|m| m.name().to_owned()).collect(),
                    scenarios,
                    seed: spec.seed,
                },
            }],
            inputs: inputs_map,
            // Parts planned with other scalings or predictions are other runs: merge refuses
            // to mix them.
            options: [
                parsed.value("scales").map(|_| ("scales".to_owned(), costs.to_text())),
                parsed.value("prediction").map(|_| ("prediction".to_owned(), prediction.name().to_owned())),
                shield_s.map(|h| ("shield".to_owned(), h.to_string())),
            ]
            .into_iter()
            .flatten()
            .collect(),
            distance_m: None,
            // The campaign's shield, if any, is in its selector: its rows stay `rl`.
            shield_s: None,
        };
        let setups = BTreeMap::from([(id.clone(), setup)]);
        let records = results::run(&plan, &setups, selector.as_ref(), shard, threads)
            .map_err(|e| Failure::runtime(format!("campaign: {e}")))?;
        let wall_s = started.elapsed().as_secs_f64();
        let part = Part::new(plan, shard, records, None, wall_s, threads);
        match parsed.value("out") {
            Some(out) => {
                output::write(out, &part.to_json(), "campaign")?;
                println!(
                    "campaign: shard {shard}: {} scenarios in {wall_s:.1} s, wrote {out}",
                    part.records.len()
                );
            }
            None => println!("{}", part.to_json()),
        }
        return Ok(());
    }
    let metrics = campaign::run_with(&setup, &spec, selector.as_ref())
        .map_err(|e| Failure::runtime(format!("campaign: {e}")))?;
    let wall_s = started.elapsed().as_secs_f64();
    let rows: Vec<campaign::Row> =
        spec.modes.iter().zip(&metrics).map(|(m, ms)| campaign::row(m, ms)).collect();
    if parsed.flag("json") {
        let out = serde_json::json!({
            "track": id,
            "opponent": opponent.name(),
            "seed": spec.seed,
            "threads": threads,
            "wall_s": wall_s,
            "scales": costs.to_text(),
            "prediction": prediction.name(),
            "shield_s": shield_s,
            "rows": rows,
        });
        println!("{out}");
    } else {
        println!("{name} ({id}), {scenarios} scenarios per mode, seed {}", spec.seed);
        if parsed.value("scales").is_some() {
            println!("cost scalings {}", costs.to_text());
        }
        if parsed.value("prediction").is_some() {
            println!("prediction {}", prediction.name());
        }
        if let Some(horizon) = shield_s {
            println!("rl behind a lookahead shield over {horizon} s");
        }
        print!("{}", campaign::table(opponent, &rows));
        println!("wall time {wall_s:.1} s on {threads} threads");
    }
    Ok(())
}

/// The identity of the track argument in a part file: the hash of the file, or the shipped id.
fn track_identity(value: &str) -> Result<String, Failure> {
    if std::path::Path::new(value).exists() {
        let bytes =
            std::fs::read(value).map_err(|e| Failure::usage(format!("campaign: --track {value}: {e}")))?;
        Ok(inputs::hash_bytes(&bytes))
    } else {
        Ok(format!("shipped {value}"))
    }
}
