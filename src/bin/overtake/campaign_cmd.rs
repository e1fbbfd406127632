//! `overtake campaign --track FILE|ID --opponent raceline|reactive --modes nr,ag,cd[,rl]
//! [--policy FILE.safetensors] [--scenarios N] [--seed N] [--threads N] [--json]`: the paper's
//! Table I for one track and opponent kind; `rl` runs the trained policy of `--policy` (default:
//! the shipped one).

use std::time::Instant;

use overtake::sim::campaign::{self, CampaignSpec, DEFAULT_SCENARIOS};

use crate::args::{self, Spec};
use crate::failure::Failure;
use crate::inputs;

const SPEC: Spec = Spec {
    options: &["track", "opponent", "modes", "policy", "scenarios", "seed", "threads"],
    flags: &["json"],
};

/// Most scenarios per mode accepted (a typo like 2600000 would otherwise run for days).
const MAX_SCENARIOS: usize = 100_000;

/// Runs `overtake campaign` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("campaign", argv, &SPEC)?;
    let track = parsed.value("track").ok_or("campaign: --track FILE|ID is required")?;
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
    let scenarios: usize = parsed.parse_or("scenarios", DEFAULT_SCENARIOS, "a whole number")?;
    if !(1..=MAX_SCENARIOS).contains(&scenarios) {
        return Err(Failure::usage(format!(
            "campaign: --scenarios {scenarios} must be within 1..={MAX_SCENARIOS}"
        )));
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads: usize = parsed.parse_or("threads", cores, "a whole number")?;
    if !(1..=256).contains(&threads) {
        return Err(Failure::usage(format!("campaign: --threads {threads} must be within 1..=256")));
    }
    let spec = CampaignSpec {
        scenarios,
        seed: parsed.parse_or("seed", 1, "a whole number")?,
        opponent,
        modes,
        threads,
    };
    // The policy before the track: a bad checkpoint fails before the raceline is optimised.
    let selector = match (parsed.value("policy"), spec.modes.contains(&overtake::sim::Mode::Rl)) {
        (path, true) => Some(inputs::policy(path, "campaign")?),
        (Some(_), false) => {
            return Err(Failure::usage("campaign: --policy is used only with mode rl in --modes"));
        }
        (None, false) => None,
    };
    let (id, track) = inputs::track_by_path_or_id(track, "campaign")?;
    let name = track.name().to_owned();
    let setup = inputs::setup(&id, track, "campaign")?;
    let started = Instant::now();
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
            "rows": rows,
        });
        println!("{out}");
    } else {
        println!("{name} ({id}), {scenarios} scenarios per mode, seed {}", spec.seed);
        print!("{}", campaign::table(opponent, &rows));
        println!("wall time {wall_s:.1} s on {threads} threads");
    }
    Ok(())
}
