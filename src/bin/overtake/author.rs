//! `overtake author --layout FILE --out FILE.json`: builds a project track file from a layout
//! description (straights and arcs) with `overtake::track::builder`.

use std::path::Path;

use overtake::track::{builder, json};

use crate::args::{self, Spec};
use crate::failure::Failure;

const SPEC: Spec = Spec { options: &["layout", "out"], flags: &[] };

/// Runs `overtake author` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("author", argv, &SPEC)?;
    let layout_path = parsed.value("layout").ok_or("author: --layout FILE is required")?;
    let out = parsed.value("out").ok_or("author: --out FILE.json is required")?;
    let text = std::fs::read_to_string(layout_path)
        .map_err(|e| Failure::usage(format!("author: --layout `{layout_path}` cannot be read: {e}")))?;
    let layout: builder::Layout = serde_json::from_str(&text)
        .map_err(|e| Failure::usage(format!("author: --layout `{layout_path}`: {e}")))?;
    let (track, closure) = builder::build(layout_path, &layout).map_err(|e| Failure::usage(e.to_string()))?;
    std::fs::write(Path::new(out), json::to_string(&track))
        .map_err(|e| Failure::runtime(format!("author: cannot write --out `{out}`: {e}")))?;
    println!(
        "{}: {} points, {:.1} m; closing: arc angles x{:.5}, straights changed by at most {:.2} m (gap was {:.2} m)",
        track.name(),
        track.len(),
        track.length(),
        closure.angle_scale,
        closure.max_straight_change_m,
        closure.gap_before_m
    );
    Ok(())
}
