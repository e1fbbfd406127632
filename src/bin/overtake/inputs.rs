//! Loading the inputs several subcommands share (track, vehicle, raceline) with errors that
//! name the flag and the file.

use std::path::Path;

use overtake::geometry::SmoothLoop;
use overtake::planner::{CostScales, PlannerConfig, WeightSet};
use overtake::sim::{Mode, OpponentKind, PredictionKind, Setup};
use overtake::track::{Track, reference, shipped};
use overtake::vehicle::Vehicle;

use crate::args::Parsed;
use crate::failure::Failure;

/// The track given with `--track FILE` (required).
pub fn track(parsed: &Parsed, command: &str) -> Result<Track, Failure> {
    let path = parsed
        .value("track")
        .ok_or_else(|| Failure::usage(format!("{command}: --track FILE is required")))?;
    Track::load(Path::new(path)).map_err(|e| Failure::usage(format!("{command}: --track: {e}")))
}

/// The vehicle given with `--vehicle FILE`, or the shipped ego preset.
pub fn vehicle(parsed: &Parsed, command: &str) -> Result<Vehicle, Failure> {
    match parsed.value("vehicle") {
        None => Ok(Vehicle::ego_preset()),
        Some(path) => {
            Vehicle::load(Path::new(path)).map_err(|e| Failure::usage(format!("{command}: --vehicle: {e}")))
        }
    }
}

/// Raceline offsets per loaded point (cached or computed now) and whether they were cached.
pub fn raceline_offsets(
    track: &Track,
    vehicle: &Vehicle,
    command: &str,
) -> Result<(Vec<f64>, bool), Failure> {
    reference::raceline_offsets(track, vehicle)
        .map_err(|e| Failure::usage(format!("{command}: raceline of {}: {e}", track.name())))
}

/// The raceline of `track` for `vehicle` as a smooth loop.
pub fn raceline_path(track: &Track, vehicle: &Vehicle, command: &str) -> Result<SmoothLoop, Failure> {
    let (offsets, _) = raceline_offsets(track, vehicle, command)?;
    Ok(reference::raceline_loop(track, &offsets))
}

/// Five comma-separated weights `w_rl,w_v,w_a,w_pr,w_c` (`--weights`).
pub fn weights(list: &str, command: &str) -> Result<WeightSet, Failure> {
    let values: Vec<&str> = list.split(',').map(str::trim).collect();
    if values.len() != 5 {
        return Err(Failure::usage(format!(
            "{command}: --weights `{list}` needs 5 comma-separated numbers (w_rl,w_v,w_a,w_pr,w_c)"
        )));
    }
    let mut w = [0.0; 5];
    for (slot, text) in w.iter_mut().zip(&values) {
        *slot = text
            .parse()
            .map_err(|_| Failure::usage(format!("{command}: --weights value `{text}` is not a number")))?;
    }
    WeightSet::from_array(w).map_err(|e| Failure::usage(format!("{command}: --weights: {e}")))
}

/// A track named by `value`: a file path (its stem becomes the id) or a shipped track's id.
pub fn track_by_path_or_id(value: &str, command: &str) -> Result<(String, Track), Failure> {
    let path = Path::new(value);
    if path.exists() {
        let track = Track::load(path).map_err(|e| Failure::usage(format!("{command}: --track: {e}")))?;
        return Ok((shipped::id_from_path(value), track));
    }
    match shipped::shipped(value) {
        Some(Ok(track)) => Ok((value.to_owned(), track)),
        Some(Err(e)) => Err(Failure::runtime(format!("{command}: shipped track {value}: {e}"))),
        None => Err(Failure::usage(format!(
            "{command}: --track `{value}` is neither a file nor a shipped track ({})",
            shipped::shipped_ids()
        ))),
    }
}

/// The world setup of `track` (id `id`) with the default planner grid and prediction.
pub fn setup(id: &str, track: Track, command: &str) -> Result<std::sync::Arc<Setup>, Failure> {
    setup_with(id, track, PlannerConfig::default(), PredictionKind::default(), command)
}

/// The world setup of `track` (id `id`) with the planner grid and cost scalings `config`, and
/// planning cars predicting the others by `prediction`.
pub fn setup_with(
    id: &str,
    track: Track,
    config: PlannerConfig,
    prediction: PredictionKind,
    command: &str,
) -> Result<std::sync::Arc<Setup>, Failure> {
    let name = track.name().to_owned();
    Setup::new(id, track, config)
        .map(|setup| std::sync::Arc::new(setup.with_prediction(prediction)))
        .map_err(|e| Failure::usage(format!("{command}: {name}: {e}")))
}

/// The prediction named by `--prediction` (default `response`).
pub fn prediction(value: Option<&str>, command: &str) -> Result<PredictionKind, Failure> {
    value.map_or(Ok(PredictionKind::default()), |name| {
        PredictionKind::from_name(name).map_err(|e| Failure::usage(format!("{command}: --prediction: {e}")))
    })
}

/// A mode name (`nr`, `ag`, `cd`) or `custom` with `weights`.
pub fn mode(name: &str, weights: Option<&str>, command: &str) -> Result<Mode, Failure> {
    match (name, weights) {
        ("custom", Some(list)) => Ok(Mode::Custom(self::weights(list, command)?)),
        ("custom", None) => {
            Err(Failure::usage(format!("{command}: --mode custom needs --weights w_rl,w_v,w_a,w_pr,w_c")))
        }
        (_, Some(_)) => Err(Failure::usage(format!("{command}: --weights goes with --mode custom"))),
        (name, None) => Mode::preset(name).ok_or_else(|| {
            Failure::usage(format!("{command}: --mode `{name}` must be nr, ag, cd, rl or custom"))
        }),
    }
}

/// An opponent kind (`raceline` or `reactive`).
pub fn opponent_kind(name: &str, command: &str) -> Result<OpponentKind, Failure> {
    OpponentKind::from_name(name)
        .ok_or_else(|| Failure::usage(format!("{command}: --opponent `{name}` must be raceline or reactive")))
}

/// The page's policies (`www/policies/`) by the id its links record (`&policy=careful`), with
/// their page paths: E (the default, first) and run 8's careful fine-tune. Both are built into the
/// binary so that a link in mode `rl` replays here exactly as on the page.
pub const SHIPPED_POLICIES: [(&str, &str, &[u8]); 2] = [
    (
        "shipped",
        "www/policies/overtake-rl.safetensors",
        include_bytes!("../../../www/policies/overtake-rl.safetensors"),
    ),
    (
        "careful",
        "www/policies/overtake-rl-careful.safetensors",
        include_bytes!("../../../www/policies/overtake-rl-careful.safetensors"),
    ),
];

/// The checkpoint bytes and name of the shipped policy with link id `id`, if there is one.
pub fn shipped_policy(id: &str) -> Option<(Vec<u8>, &'static str)> {
    SHIPPED_POLICIES.iter().find(|(known, ..)| *known == id).map(|(_, path, bytes)| (bytes.to_vec(), *path))
}

/// The checkpoint bytes of `path` (default: the shipped policy) and the name to show for them.
pub fn policy_bytes<'a>(path: Option<&'a str>, command: &str) -> Result<(Vec<u8>, &'a str), Failure> {
    match path {
        Some(path) => Ok((
            std::fs::read(path).map_err(|e| Failure::usage(format!("{command}: --policy {path}: {e}")))?,
            path,
        )),
        None => {
            let (_, path, bytes) = SHIPPED_POLICIES[0];
            Ok((bytes.to_vec(), path))
        }
    }
}

/// The policy in checkpoint `bytes` (shown as `name` in errors, after the `--flag` it came
/// from) as a weight selector.
pub fn selector(
    bytes: &[u8],
    name: &str,
    command: &str,
    flag: &str,
) -> Result<std::sync::Arc<dyn overtake::sim::WeightSelector>, Failure> {
    let selector = overtake::rl::PolicySelector::from_bytes(bytes, name)
        .map_err(|e| Failure::usage(format!("{command}: --{flag} {name}: {e}")))?;
    Ok(std::sync::Arc::new(selector))
}

/// The shield horizon (s) that `text` gives, if any; `source` names where it came from in
/// errors (`--shield`, or a link's option), which name the value too.
pub fn shield_horizon(text: Option<&str>, source: &str, command: &str) -> Result<Option<f64>, Failure> {
    let Some(text) = text else { return Ok(None) };
    let horizon_s: f64 = text
        .parse()
        .map_err(|_| Failure::usage(format!("{command}: {source} `{text}` must be a number of seconds")))?;
    overtake::sim::shield::check_horizon(horizon_s)
        .map_err(|e| Failure::usage(format!("{command}: {source} `{text}`: {e}")))?;
    Ok(Some(horizon_s))
}

/// `selector` behind a lookahead shield over `horizon_s` (s, from [`shield_horizon`]), or as is.
pub fn shielded(
    selector: std::sync::Arc<dyn overtake::sim::WeightSelector>,
    horizon_s: Option<f64>,
) -> Result<std::sync::Arc<dyn overtake::sim::WeightSelector>, Failure> {
    overtake::sim::shield::shielded(selector, horizon_s).map_err(Failure::usage)
}

/// The trained policy in the checkpoint file `path` (default: the shipped one) as a weight
/// selector; errors name the file.
pub fn policy(
    path: Option<&str>,
    command: &str,
) -> Result<std::sync::Arc<dyn overtake::sim::WeightSelector>, Failure> {
    let (bytes, name) = policy_bytes(path, command)?;
    selector(&bytes, name, command, "policy")
}

/// FNV-1a 64 of `bytes` as 16 hex digits: the identity of an input file in results.
pub fn hash_bytes(bytes: &[u8]) -> String {
    let mut digest = overtake::sim::Digest::new();
    digest.write(bytes);
    digest.hex()
}

/// The default cost scalings with `--scales` (`name=value,...`) applied, if given.
pub fn scales(value: Option<&str>, command: &str) -> Result<CostScales, Failure> {
    match value {
        None => Ok(CostScales::default()),
        Some(text) => CostScales::default()
            .with_overrides(text)
            .map_err(|e| Failure::usage(format!("{command}: --scales: {e}"))),
    }
}
