//! `overtake reproduce --tracks DIR [--quick] [--out FILE.md] [--shard K/N] [--threads N]
//! [--policy FILE] [--scenarios N] [--distance M] [--shield SECONDS] [--wasm-timings FILE] [--json]`:
//! the paper's Tables I–III (and Monza against the follower), the runtime figures and an NR-vs-RL
//! sweep over every circuit in DIR, with the paper's numbers beside ours; `--shield` adds a row of
//! the policy behind the lookahead shield to each campaign table. With `--shard K/N` it runs one shard and writes a part file for
//! `overtake merge`.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

use overtake::planner::PlannerConfig;
use overtake::results::{self, Merged, Part, ReproduceCounts};
use overtake::sim::pool::map_in_order;
use overtake::sim::{Setup, Shard};

use crate::args::{self, Spec};
use crate::circuits;
use crate::failure::Failure;
use crate::{inputs, output};

const SPEC: Spec = Spec {
    options: &[
        "tracks",
        "out",
        "shard",
        "threads",
        "policy",
        "scenarios",
        "distance",
        "shield",
        "wasm-timings",
    ],
    flags: &["quick", "json"],
};

/// Planner cycles timed per grid (full run, `--quick`).
const TIMING_RUNS: (usize, usize) = (200, 50);

/// Runs `overtake reproduce` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("reproduce", argv, &SPEC)?;
    let dir =
        parsed.value("tracks").ok_or("reproduce: --tracks DIR is required (a racetrack-database folder)")?;
    let quick = parsed.flag("quick");
    let shard = parsed.value("shard").map(Shard::parse).transpose().map_err(|e| format!("reproduce: {e}"))?;
    let threads = output::threads(&parsed, "reproduce")?;
    let counts = match parsed.value("scenarios") {
        None if quick => ReproduceCounts::QUICK,
        None => ReproduceCounts::FULL,
        Some(_) => ReproduceCounts::all(output::count(&parsed, "scenarios", 1, "reproduce")?),
    };
    let distance_m = output::distance(&parsed, "reproduce")?;
    let shield_s = inputs::shield_horizon(parsed.value("shield"), "--shield", "reproduce")?;
    let circuits = circuits::load_dir(dir, "tracks", "reproduce")?;
    let yas = circuits::find(&circuits, "yasmarina")
        .ok_or_else(|| {
            Failure::usage(format!(
                "reproduce: --tracks {dir} has no Yas Marina track (YasMarina.csv or yas_marina.json)"
            ))
        })?
        .id
        .clone();
    let monza = circuits::find(&circuits, "monza")
        .ok_or_else(|| {
            Failure::usage(format!("reproduce: --tracks {dir} has no Monza track (Monza.csv or monza.json)"))
        })?
        .id
        .clone();
    let (policy_bytes, policy_name) = inputs::policy_bytes(parsed.value("policy"), "reproduce")?;
    let selector = inputs::selector(&policy_bytes, policy_name, "reproduce", "policy")?;

    let mut inputs_map: BTreeMap<String, String> =
        circuits.iter().map(|c| (c.id.clone(), c.hash.clone())).collect();
    inputs_map.insert("policy".to_owned(), inputs::hash_bytes(&policy_bytes));
    let mut command = format!("overtake reproduce --tracks {dir}");
    if quick {
        command += " --quick";
    }
    if let Some(n) = parsed.value("scenarios") {
        command += &format!(" --scenarios {n}");
    }
    if let Some(d) = distance_m {
        command += &format!(" --distance {d}");
    }
    if let Some(p) = parsed.value("policy") {
        command += &format!(" --policy {p}");
    }
    if let Some(h) = shield_s {
        command += &format!(" --shield {h}");
    }
    let options = BTreeMap::from([("command".to_owned(), command)]);
    let ids: Vec<String> = circuits.iter().map(|c| c.id.clone()).collect();
    let plan = results::reproduce_plan(&yas, &monza, &ids, counts, inputs_map, options, distance_m, shield_s);

    let started = Instant::now();
    let setups = setups(circuits, threads)?;
    let shard_or_all = shard.unwrap_or(Shard::ALL);
    let report = progress_reporter(started, shard_or_all);
    let records = results::run_with_progress(&plan, &setups, Some(&selector), shard_or_all, threads, &report)
        .map_err(|e| Failure::runtime(format!("reproduce: {e}")))?;
    // Timing is one machine's property: shard 0 measures it, the others leave it out.
    let runtime = if shard_or_all.index == 0 {
        let runs = if quick { TIMING_RUNS.1 } else { TIMING_RUNS.0 };
        Some(crate::runtime::measure(runs, parsed.value("wasm-timings"))?)
    } else {
        None
    };
    let wall_s = started.elapsed().as_secs_f64();
    if let Some(shard) = shard {
        let part = Part::new(plan, shard, records, runtime, wall_s, threads);
        let default = format!("reproduce-part-{}-of-{}.json", shard.index, shard.count);
        let out = parsed.value("out").unwrap_or(&default);
        output::write(out, &part.to_json(), "reproduce")?;
        println!("reproduce: shard {shard}: {} jobs in {wall_s:.0} s, wrote {out}", part.records.len());
        return Ok(());
    }
    let merged = Merged::single(plan, &records, runtime, wall_s, threads);
    output::reproduce(&merged, parsed.value("out"), parsed.flag("json"), "reproduce")
}

/// A progress line on stderr every 5 % of the jobs (a full run takes tens of minutes).
fn progress_reporter(started: Instant, shard: Shard) -> impl Fn(usize, usize) + Sync {
    move |done, total| {
        let step = (total / 20).max(1);
        if done % step == 0 || done == total {
            let min = started.elapsed().as_secs_f64() / 60.0;
            eprintln!(
                "reproduce: shard {shard}: {done}/{total} jobs ({:.0} %) after {min:.1} min",
                100.0 * done as f64 / total as f64
            );
        }
    }
}

/// The setup of every circuit (the raceline of a CSV track is optimised here), in parallel.
fn setups(circuits: Vec<circuits::Circuit>, threads: usize) -> Result<BTreeMap<String, Arc<Setup>>, Failure> {
    let built = map_in_order(&circuits, threads, |c| {
        Setup::new(&c.id, c.track.clone(), PlannerConfig::default())
            .map(|s| (c.id.clone(), Arc::new(s)))
            .map_err(|e| Failure::usage(format!("reproduce: {}: {e}", c.path.display())))
    })
    .map_err(|e| Failure::runtime(format!("reproduce: {e}")))?;
    built.into_iter().collect()
}
