//! `overtake lap --track FILE --mode nr|ag|cd|custom [--weights W,W,W,W,W] [--relative]
//! [--scales K=V,...] [--vehicle FILE] [--json]`: one car, one lap from s = 0 with a static
//! weight set (and, with `--scales`, other cost scalings).

use std::sync::Arc;
use std::time::Instant;

use overtake::planner::{PlannerConfig, WeightSet};
use overtake::sim;
use overtake::track::shipped;

use crate::args::{self, Spec};
use crate::failure::Failure;
use crate::inputs;

const SPEC: Spec =
    Spec { options: &["track", "mode", "vehicle", "weights", "scales"], flags: &["json", "relative"] };

/// Runs `overtake lap` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("lap", argv, &SPEC)?;
    let mode = parsed.value("mode").ok_or("lap: --mode nr|ag|cd|custom is required")?;
    let weights = match (mode, parsed.value("weights")) {
        ("custom", Some(list)) => inputs::weights(list, "lap")?,
        ("custom", None) => {
            return Err(Failure::usage("lap: --mode custom needs --weights w_rl,w_v,w_a,w_pr,w_c"));
        }
        (_, Some(_)) => return Err(Failure::usage("lap: --weights goes with --mode custom")),
        (name, None) => WeightSet::preset(name)
            .ok_or_else(|| Failure::usage(format!("lap: --mode `{name}` must be nr, ag, cd or custom")))?,
    };
    let costs = inputs::scales(parsed.value("scales"), "lap")?;
    let track = inputs::track(&parsed, "lap")?;
    let vehicle = inputs::vehicle(&parsed, "lap")?;
    let config = PlannerConfig { relative: parsed.flag("relative"), costs, ..PlannerConfig::default() };
    let name = track.name().to_owned();
    let id = parsed.value("track").map_or_else(|| "track".to_owned(), shipped::id_from_path);
    let opponent = vehicle.with_acceleration_scale(sim::OPPONENT_ACCELERATION_SHARE, "opponent");
    let setup = sim::Setup::with_vehicles(&id, track, vehicle, opponent, config)
        .map_err(|e| Failure::usage(format!("lap: {name}: {e}")))?;
    let started = Instant::now();
    let result =
        sim::drive_lap(&Arc::new(setup), &weights).map_err(|e| Failure::usage(format!("lap: {e}")))?;
    let compute_ms = started.elapsed().as_secs_f64() * 1e3;
    if parsed.flag("json") {
        let out = serde_json::json!({
            "track": name,
            "mode": mode.to_ascii_lowercase(),
            "lap_time_s": if result.finished { Some(result.lap_time_s) } else { None },
            "finished": result.finished,
            "steps": result.steps,
            "fallback_steps": result.fallback_steps,
            "off_track_steps": result.off_track_steps,
            "compute_ms": compute_ms,
        });
        println!("{out}");
    } else {
        println!(
            "{} ({}): lap {:.2} s in {} steps, {} fallback, {} off-track ({:.0} ms)",
            name,
            mode.to_ascii_uppercase(),
            result.lap_time_s,
            result.steps,
            result.fallback_steps,
            result.off_track_steps,
            compute_ms
        );
    }
    Ok(())
}
