//! `overtake raceline --track FILE [--vehicle FILE] --out FILE.json`: optimises the
//! minimum-curvature raceline and writes a project track file with it cached.

use std::time::Instant;

use overtake::track::{json, reference, speed_profile};

use crate::args::{self, Spec};
use crate::failure::Failure;
use crate::inputs;

const SPEC: Spec = Spec { options: &["track", "vehicle", "out"], flags: &[] };

/// Runs `overtake raceline` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("raceline", argv, &SPEC)?;
    let out = parsed.value("out").ok_or("raceline: --out FILE.json is required")?.to_owned();
    let mut track = inputs::track(&parsed, "raceline")?;
    let vehicle = inputs::vehicle(&parsed, "raceline")?;
    let started = Instant::now();
    // Always optimise afresh: a stale cache in the input must not be copied forward.
    let (offsets, fresh) = reference::optimised_offsets(&track, &vehicle)
        .map_err(|e| Failure::usage(format!("raceline: {}: {e}", track.name())))?;
    let path = reference::raceline_loop(&track, &offsets);
    let profile = speed_profile::compute(&speed_profile::samples_along(&path, &track, 2.0), &vehicle);
    track.set_raceline_cache(reference::cache_for(&vehicle, offsets));
    std::fs::write(&out, json::to_string(&track))
        .map_err(|e| Failure::runtime(format!("raceline: cannot write --out `{out}`: {e}")))?;
    println!(
        "{}: raceline {:.1} m (centreline {:.1} m), lap {:.2} s, {} re-linearisations, {:.0} ms -> {out}",
        track.name(),
        path.length(),
        track.length(),
        profile.lap_time_s,
        fresh.iterations,
        started.elapsed().as_secs_f64() * 1e3
    );
    Ok(())
}
