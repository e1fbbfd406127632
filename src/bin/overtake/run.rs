//! `overtake run (--link TEXT | --scenario FILE | flags) [--track FILE] [--policy FILE]
//! [--shield SECONDS] [--trace FILE.csv|.json] [--json]`: runs one scenario to its end and prints
//! its metrics, link and digest; mode `rl` runs the trained policy of `--policy` (default: the
//! shipped policy a page address names with `&policy=ID`, else the shipped one), behind a
//! lookahead shield over `--shield` seconds (default: the page address's `&shield=S`, else none).

use std::path::Path;

use overtake::sim::{self, EgoStart, OpponentStart, Scenario, World, link, trace};

use crate::args::{self, Parsed, Spec};
use crate::failure::Failure;
use crate::inputs;

const SPEC: Spec = Spec {
    options: &[
        "link", "scenario", "track", "trace", "mode", "weights", "opponent", "gap", "offset", "ego-s",
        "ego-n", "seed", "distance", "policy", "shield",
    ],
    flags: &["json", "no-respawn"],
};

/// Scenario flags that `--link` and `--scenario` already fix.
const SCENARIO_FLAGS: [&str; 10] =
    ["mode", "weights", "opponent", "gap", "offset", "ego-s", "ego-n", "seed", "distance", "no-respawn"];

/// Runs `overtake run` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("run", argv, &SPEC)?;
    let scenario = scenario(&parsed)?;
    let (id, track) = match parsed.value("track") {
        Some(value) => inputs::track_by_path_or_id(value, "run")?,
        None => inputs::track_by_path_or_id(&scenario.track, "run").map_err(|_| {
            Failure::usage(format!(
                "run: track `{}` is not a shipped track ({}); pass --track FILE",
                scenario.track,
                overtake::track::shipped::shipped_ids()
            ))
        })?,
    };
    if id != scenario.track {
        return Err(Failure::usage(format!(
            "run: --track `{id}` is not the scenario's track `{}`",
            scenario.track
        )));
    }
    let setup = inputs::setup(&id, track, "run")?;
    let mut world = match (scenario.mode, parsed.value("policy")) {
        (sim::Mode::Rl, _) => World::with_selector(setup, &scenario, shielded(&parsed, rl_policy(&parsed)?)?),
        (_, Some(_)) => return Err(Failure::usage("run: --policy is used only with mode rl")),
        (_, None) if parsed.value("shield").is_some() => {
            return Err(Failure::usage("run: --shield is used only with mode rl"));
        }
        (_, None) => World::new(setup, &scenario),
    }
    .map_err(|e| Failure::usage(format!("run: {e}")))?;
    let trace_path = parsed.value("trace");
    if trace_path.is_some() {
        world.record_trace();
    }
    world.run();
    if let Some(path) = trace_path {
        write_trace(path, world.trace.as_deref().unwrap_or_default())?;
    }
    let m = &world.metrics;
    if parsed.flag("json") {
        let out = serde_json::json!({
            "link": link::encode(&scenario),
            "digest": world.digest(),
            "collision": m.collision,
            "collision_time_s": m.collision_time_s,
            "overtakes": m.overtakes(),
            "overtake_times_s": m.overtake_times_s,
            "lap_time_s": m.lap_time_s,
            "min_gap_m": if m.min_gap_m.is_finite() { Some(m.min_gap_m) } else { None },
            "fallback_steps": m.fallback_steps,
            "off_track_steps": m.off_track_steps,
            "steps": m.steps,
            "end": world.end.map(|e| e.name()),
        });
        println!("{out}");
    } else {
        let times: Vec<String> = m.overtake_times_s.iter().map(|t| format!("{t:.2}")).collect();
        println!(
            "{}: {} overtakes [{}] s, collision {}, lap {}, min gap {:.2} m, {} fallback, {} off-track, {} steps\nlink {}\ndigest {}",
            scenario.track,
            m.overtakes(),
            times.join(", "),
            if m.collision { "yes" } else { "no" },
            m.lap_time_s.map_or("-".to_owned(), |t| format!("{t:.2} s")),
            m.min_gap_m,
            m.fallback_steps,
            m.off_track_steps,
            m.steps,
            link::encode(&scenario),
            world.digest()
        );
    }
    Ok(())
}

/// Mode rl's policy: the file of `--policy`, else the shipped policy a page address names
/// (`&policy=careful`), else E. A policy the page had and this build does not ship
/// (`local`: trained or uploaded in a browser) needs its file.
fn rl_policy(parsed: &Parsed) -> Result<std::sync::Arc<dyn sim::WeightSelector>, Failure> {
    if let Some(path) = parsed.value("policy") {
        return inputs::policy(Some(path), "run");
    }
    let id = parsed.value("link").and_then(|text| link::page_option(text, "policy")).unwrap_or("shipped");
    let Some((bytes, name)) = inputs::shipped_policy(id) else {
        let known: Vec<&str> = inputs::SHIPPED_POLICIES.iter().map(|(id, ..)| *id).collect();
        return Err(Failure::usage(format!(
            "run: --link: option `policy={}` is not a shipped policy (known: {}); give its checkpoint with --policy FILE",
            id.chars().take(24).collect::<String>(),
            known.join(", ")
        )));
    };
    inputs::selector(&bytes, name, "run", "policy")
}

/// `policy` behind the shield of `--shield`, else of the page address's `&shield=S` (the page
/// records the one it raced with), else as is.
fn shielded(
    parsed: &Parsed,
    policy: std::sync::Arc<dyn sim::WeightSelector>,
) -> Result<std::sync::Arc<dyn sim::WeightSelector>, Failure> {
    let horizon_s = match parsed.value("shield") {
        Some(text) => inputs::shield_horizon(Some(text), "--shield", "run")?,
        None => {
            let from_link = parsed.value("link").and_then(|text| link::page_option(text, "shield"));
            inputs::shield_horizon(from_link, "--link: option shield", "run")?
        }
    };
    inputs::shielded(policy, horizon_s)
}

/// The scenario from `--link`, `--scenario FILE` or the scenario flags (exactly one source).
fn scenario(parsed: &Parsed) -> Result<Scenario, Failure> {
    let given = |name: &str| parsed.value(name).is_some() || parsed.flag(name);
    let fixed = parsed.value("link").is_some() || parsed.value("scenario").is_some();
    if parsed.value("link").is_some() && parsed.value("scenario").is_some() {
        return Err(Failure::usage("run: give --link or --scenario, not both"));
    }
    if let Some(flag) = SCENARIO_FLAGS.iter().find(|f| fixed && given(f)) {
        return Err(Failure::usage(format!("run: --{flag} cannot change a --link or --scenario")));
    }
    if let Some(text) = parsed.value("link") {
        // A page address or hash works too: its view options after `&` do not change the run.
        return link::decode(link::scenario_part(text))
            .map_err(|e| Failure::usage(format!("run: --link: {e}")));
    }
    if let Some(path) = parsed.value("scenario") {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Failure::usage(format!("run: --scenario {path}: cannot read the file: {e}")))?;
        let scenario: Scenario = serde_json::from_str(&text)
            .map_err(|e| Failure::usage(format!("run: --scenario {path}: {e}")))?;
        scenario.validate().map_err(|e| Failure::usage(format!("run: --scenario {path}: {e}")))?;
        return Ok(scenario);
    }
    let track = parsed.value("track").ok_or("run: give --link TEXT, --scenario FILE or --track FILE|ID")?;
    let track_id = if Path::new(track).exists() {
        overtake::track::shipped::id_from_path(track)
    } else {
        track.to_owned()
    };
    let mode = inputs::mode(parsed.value("mode").unwrap_or("nr"), parsed.value("weights"), "run")?;
    let opponents = match parsed.value("opponent").unwrap_or("reactive") {
        "none" => Vec::new(),
        kind => vec![OpponentStart {
            kind: inputs::opponent_kind(kind, "run")?,
            gap_m: parsed.parse_or("gap", 60.0, "a distance in m")?,
            n_m: parsed.parse_or("offset", 0.0, "a lateral offset in m")?,
            v_mps: None,
        }],
    };
    let scenario = Scenario {
        track: track_id,
        seed: parsed.parse_or("seed", 1, "a whole number")?,
        ego: EgoStart {
            s_m: parsed.parse_or("ego-s", 0.0, "an arc length in m")?,
            n_m: parsed.parse_or("ego-n", 0.0, "a lateral offset in m")?,
            v_mps: None,
        },
        mode,
        opponents,
        respawn: !parsed.flag("no-respawn"),
        distance_m: parsed
            .value("distance")
            .map(|_| parsed.parse_or("distance", 0.0, "a distance in m"))
            .transpose()?,
    };
    scenario.validate().map_err(|e| Failure::usage(format!("run: {}{e}", flag_of(&e))))?;
    Ok(scenario)
}

/// `--FLAG: ` for the scenario field a validation error `message` names (built from flags, the
/// user gave the flag, not the field), or "".
fn flag_of(message: &str) -> &'static str {
    const FIELDS: [(&str, &str); 5] = [
        ("ego.s_m", "--ego-s: "),
        ("ego.n_m", "--ego-n: "),
        ("opponents[0].gap_m", "--gap: "),
        ("opponents[0].n_m", "--offset: "),
        ("distance_m", "--distance: "),
    ];
    FIELDS.iter().find(|(field, _)| message.starts_with(field)).map_or("", |(_, flag)| flag)
}

/// Writes the trace as JSON (`.json`) or CSV (anything else).
fn write_trace(path: &str, rows: &[sim::trace::TraceRow]) -> Result<(), Failure> {
    let text = if path.ends_with(".json") { trace::to_json(rows) } else { trace::to_csv(rows) };
    std::fs::write(path, text).map_err(|e| Failure::runtime(format!("run: --trace {path}: {e}")))
}
