//! Options and outputs that `campaign`, `reproduce`, `merge` and `train` share: counts, thread numbers,
//! shortened distances, files written, and the rendering of merged results.

use overtake::results::{Merged, render};
use overtake::sim::campaign;

use crate::args::Parsed;
use crate::failure::Failure;

/// Most scenarios per configuration accepted (a typo like 2600000 would otherwise run for days).
pub const MAX_SCENARIOS: usize = 100_000;

/// `--threads N` (default: every core), within 1..=256.
pub fn threads(parsed: &Parsed, command: &str) -> Result<usize, Failure> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    Ok(parsed.parse_within(command, "threads", cores, 1..=256, "a whole number")?)
}

/// `--name N` as a count within `min..=MAX_SCENARIOS` (required present by the caller).
pub fn count(parsed: &Parsed, name: &str, min: usize, command: &str) -> Result<usize, Failure> {
    Ok(parsed.parse_within(command, name, min, min..=MAX_SCENARIOS, "a whole number")?)
}

/// `--distance M`: every run cut to M metres (10..=100 000), for smoke tests.
pub fn distance(parsed: &Parsed, command: &str) -> Result<Option<f64>, Failure> {
    let Some(raw) = parsed.value("distance") else { return Ok(None) };
    match raw.parse::<f64>() {
        Ok(d) if (10.0..=100_000.0).contains(&d) => Ok(Some(d)),
        _ => Err(Failure::usage(format!(
            "{command}: --distance `{raw}` must be a number of metres within 10..=100000"
        ))),
    }
}

/// Writes `text` to `path` (creating its folder); errors name the file.
pub fn write(path: &str, text: &str, command: &str) -> Result<(), Failure> {
    let p = std::path::Path::new(path);
    if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Failure::usage(format!("{command}: --out {path}: {e}")))?;
    }
    std::fs::write(p, text).map_err(|e| Failure::usage(format!("{command}: --out {path}: {e}")))
}

/// The results as JSON: every block's rows (campaign blocks) or lap metrics, the runtime figures
/// and the wall time.
pub fn results_json(merged: &Merged) -> serde_json::Value {
    let blocks: Vec<serde_json::Value> = merged
        .plan
        .blocks
        .iter()
        .enumerate()
        .map(|(b, block)| {
            serde_json::json!({
                "name": block.name,
                "track": block.track,
                "work": block.work,
                "rows": render::campaign_rows(merged, b),
            })
        })
        .collect();
    serde_json::json!({
        "blocks": blocks,
        "runtime": merged.runtime,
        "shards": merged.shards,
        "wall_s": merged.wall_s,
    })
}

/// A reproduce run's output: the Markdown to `out` (or stdout), or with `json` the JSON.
pub fn reproduce(merged: &Merged, out: Option<&str>, json: bool, command: &str) -> Result<(), Failure> {
    let markdown = render::reproduce_markdown(merged);
    if let Some(path) = out {
        write(path, &markdown, command)?;
    }
    if json {
        println!("{}", results_json(merged));
    } else if let Some(path) = out {
        println!("{command}: {} jobs, wall time {:.0} s, wrote {path}", merged.outcomes.len(), merged.wall_s);
    } else {
        print!("{markdown}");
    }
    Ok(())
}

/// A campaign's output, as `overtake campaign` prints it: the table, or with `json` the object
/// with `rows`.
pub fn campaign(merged: &Merged, json: bool) -> Result<(), Failure> {
    let block = &merged.plan.blocks[0];
    let rows = render::campaign_rows(merged, 0);
    let opponent = block.work.opponent().ok_or("merge: the campaign part has no opponent kind")?;
    let (scenarios, seed) = match &block.work {
        overtake::results::Work::Campaign { scenarios, seed, .. } => (*scenarios, *seed),
        overtake::results::Work::Laps { .. } => (1, 0),
    };
    if json {
        let out = serde_json::json!({
            "track": block.track,
            "opponent": opponent.name(),
            "seed": seed,
            "shards": merged.shards,
            "threads": merged.threads,
            "wall_s": merged.wall_s,
            "rows": rows,
        });
        println!("{out}");
    } else {
        println!("{} ({} shards), {scenarios} scenarios per mode, seed {seed}", block.track, merged.shards);
        print!("{}", campaign::table(opponent, &rows));
        println!("wall time {:.1} s summed over {} shards", merged.wall_s, merged.shards);
    }
    Ok(())
}
