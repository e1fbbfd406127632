//! `overtake lap-time --track FILE [--line raceline|centerline] [--vehicle FILE] [--json]`:
//! the speed profile's lap time along the centreline or the raceline.

use std::time::Instant;

use overtake::track::speed_profile;

use crate::args::{self, Spec};
use crate::failure::Failure;
use crate::inputs;

const SPEC: Spec = Spec { options: &["track", "line", "vehicle"], flags: &["json"] };
/// Spacing of the speed-profile samples, m.
const PROFILE_STEP_M: f64 = 2.0;

/// Runs `overtake lap-time` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("lap-time", argv, &SPEC)?;
    let track = inputs::track(&parsed, "lap-time")?;
    let vehicle = inputs::vehicle(&parsed, "lap-time")?;
    let line_kind = parsed.value("line").unwrap_or("raceline");
    let started = Instant::now();
    let path = match line_kind {
        "centerline" => track.line().clone(),
        "raceline" => inputs::raceline_path(&track, &vehicle, "lap-time")?,
        other => {
            return Err(Failure::usage(format!("lap-time: --line `{other}` must be raceline or centerline")));
        }
    };
    let profile =
        speed_profile::compute(&speed_profile::samples_along(&path, &track, PROFILE_STEP_M), &vehicle);
    let compute_ms = started.elapsed().as_secs_f64() * 1e3;
    if parsed.flag("json") {
        let out = serde_json::json!({
            "track": track.name(),
            "vehicle": vehicle.name,
            "line": line_kind,
            "lap_time_s": profile.lap_time_s,
            "length_m": profile.length,
            "v_min_mps": profile.v_min(),
            "v_max_mps": profile.v_max(),
            "compute_ms": compute_ms,
        });
        println!("{out}");
    } else {
        println!(
            "{} ({}, {line_kind}): lap {:.2} s over {:.1} m, {:.1}-{:.1} m/s ({:.0} ms)",
            track.name(),
            vehicle.name,
            profile.lap_time_s,
            profile.length,
            profile.v_min(),
            profile.v_max(),
            compute_ms
        );
    }
    Ok(())
}
