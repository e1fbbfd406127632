//! How the contacts of a campaign happen: for every scenario that ends in a collision, the step
//! at which the ego last had a feasible candidate free of predicted overlap, how many steps
//! before the contact that was, how many fallback steps (no feasible candidate) came after it,
//! and the ego's and opponent's states at both steps. Run with
//! `cargo run --release --example contacts -- TRACK raceline|reactive nr|ag|cd|rl[:POLICY] [SCENARIOS] [SEED] [SCALES] [PREDICTION]`
//! (defaults 40, 1, none and `response`, the campaign's own scenarios; SCALES is the text of
//! `campaign --scales`, e.g. `k_n=0.1,pinch=2.5`, or `-` for none, and PREDICTION a name of
//! `campaign --prediction`). Mode `rl` runs the shipped policy, `rl:FILE` another
//! checkpoint; each contact then also lists the weight set the policy chose at its last steps,
//! and the end a tally of the set in use at the contacts. For every contact it also looks for
//! the latest of the last [`ESCAPE_STEPS`] steps from which holding one set of the library
//! (the policy's, or NR, AG and CD) to [`ESCAPE_MARGIN_S`] past the contact time avoids it: a
//! contact with such a step is one a selector could have avoided, one without is the
//! planner's. The README's simulator calibration and RL evaluation quote it.

/// How many steps before a contact the escape search goes back (10.5 s).
#[cfg(not(target_arch = "wasm32"))]
const ESCAPE_STEPS: usize = 30;

/// How long past the original contact time a held set must stay free of contact to count as an
/// escape, s.
#[cfg(not(target_arch = "wasm32"))]
const ESCAPE_MARGIN_S: f64 = 5.0;

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    if let Err(e) = run() {
        eprintln!("contacts: {e}");
        std::process::exit(2);
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn run() -> Result<(), String> {
    use overtake::planner::{CostScales, FrenetState, PLANNING_STEP_S, PlannerConfig, WeightSet};
    use overtake::rl::PolicySelector;
    use overtake::rl::race_env::{Action, paper_library};
    use overtake::sim::campaign::{self, CampaignSpec};
    use overtake::sim::scenario::{Mode, OpponentKind};
    use overtake::sim::{PredictionKind, Setup, WeightSelector, World};
    use overtake::track::Track;
    use std::sync::Arc;

    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: contacts TRACK raceline|reactive nr|ag|cd|rl[:POLICY] [SCENARIOS] [SEED] [SCALES] [PREDICTION]";
    let [path, opponent, mode, ..] = args.as_slice() else { return Err(usage.into()) };
    let number = |i: usize, default: u64, name: &str| -> Result<u64, String> {
        args.get(i).map_or(Ok(default), |v| v.parse().map_err(|_| format!("{name}: not a count: {v:?}")))
    };
    let (scenarios, seed) = (number(3, 40, "SCENARIOS")? as usize, number(4, 1, "SEED")?);
    let opponent = OpponentKind::from_name(opponent)
        .ok_or_else(|| format!("opponent: expected raceline or reactive, got {opponent:?}"))?;
    // The policy's selector in mode rl, and the sets the escape search holds: the policy's
    // library, or the paper's.
    let (policy, library): (Option<Arc<dyn WeightSelector>>, Vec<Action>) = match mode.strip_prefix("rl") {
        Some(rest) => {
            let path = match rest.strip_prefix(':') {
                Some(file) => file.to_owned(),
                None if rest.is_empty() => {
                    concat!(env!("CARGO_MANIFEST_DIR"), "/www/policies/overtake-rl.safetensors").to_owned()
                }
                None => return Err(format!("mode: expected rl or rl:FILE, got {mode:?}")),
            };
            let bytes = std::fs::read(&path).map_err(|e| format!("policy {path}: {e}"))?;
            let selector =
                PolicySelector::from_bytes(&bytes, &path).map_err(|e| format!("policy {path}: {e}"))?;
            let library = selector.library().to_vec();
            (Some(Arc::new(selector)), library)
        }
        None => (None, paper_library()),
    };
    let mode = match policy {
        Some(_) => Mode::Rl,
        None => Mode::Custom(
            WeightSet::preset(mode)
                .ok_or_else(|| format!("mode: expected nr, ag, cd or rl[:FILE], got {mode:?}"))?,
        ),
    };
    let track = Track::load(std::path::Path::new(path)).map_err(|e| format!("track {path}: {e}"))?;
    let costs = match args.get(5).map(String::as_str) {
        Some(text) if text != "-" => {
            CostScales::default().with_overrides(text).map_err(|e| format!("SCALES: {e}"))?
        }
        _ => CostScales::default(),
    };
    let prediction = args.get(6).map_or(Ok(PredictionKind::default()), |p| PredictionKind::from_name(p))?;
    let config = PlannerConfig { costs, ..PlannerConfig::default() };
    let setup = Arc::new(Setup::new("contacts", track, config)?.with_prediction(prediction));
    let spec = CampaignSpec { scenarios, seed, opponent, modes: vec![mode], threads: 1 };
    let line = setup.ego_reference.line();
    let mut gaps = Vec::new();
    // Contacts by the set the policy had chosen for the plan driven into them (mode rl).
    let mut at_contact = std::collections::BTreeMap::<&str, usize>::new();
    // Steps before their contacts of the latest escapes found, one per contact that has one.
    let mut escapes = Vec::new();
    let mut contacts = 0;
    for k in 0..scenarios {
        let scenario = campaign::scenario(&setup, &spec, mode, k);
        let mut world = World::for_mode(Arc::clone(&setup), &scenario, policy.as_ref())?;
        // Every candidate worked out in full, so the counts below are of the whole fan: the
        // simulator's own plans stop hopeless candidates early and would count those as failed.
        // The run is the same either way.
        world.show_candidates(true);
        // Per step, before it is taken: its index and the two cars' states, and the counts of
        // the plan followed there; kept for the last step and the last with a free candidate.
        let (mut last, mut last_free) = (None, None);
        let (mut steps, mut fallbacks_since_free) = (0, 0);
        let mut chosen = Vec::new();
        while world.end.is_none() {
            if let (Some(ego), Some(opp)) = (world.cars.first(), world.cars.get(1)) {
                let (feasible, free) = ego.plan.as_ref().map_or((0, 0), |p| {
                    let c = &p.candidates;
                    let open = || (0..c.count).filter(|&i| c.is_open(i));
                    (open().count(), open().filter(|&i| c.terms[i].collision == 0.0).count())
                });
                let step = (steps, ego.state, opp.state, feasible, free);
                if free > 0 {
                    last_free = Some(step);
                    fallbacks_since_free = 0;
                } else if ego.plan.as_ref().is_some_and(|p| p.fallback.is_some()) {
                    fallbacks_since_free += 1;
                }
                last = Some(step);
            }
            // Only a selector sets `selection`, so this stays empty outside mode rl.
            chosen.extend(world.selection);
            steps += 1;
            world.step();
        }
        if !world.metrics.collision {
            continue;
        }
        let describe = |(_, e, o, feasible, free): (usize, FrenetState, FrenetState, usize, usize)| {
            format!(
                "s {:7.1} m, opponent {:+5.1} m ahead and {:+5.2} m across, v {:5.1} / {:5.1} m/s, \
                 a {:+6.1} / {:+6.1} m/s², {feasible} feasible, {free} free",
                line.wrap(e.s),
                line.delta_s(e.s, o.s),
                o.n - e.n,
                e.s_dot,
                o.s_dot,
                e.s_ddot,
                o.s_ddot,
            )
        };
        contacts += 1;
        println!("scenario {k}: contact at t = {:.2} s", world.time_s());
        match last_free {
            Some(step) => {
                let before = steps - step.0;
                gaps.push(before);
                println!("  last free plan {before} steps before: {}", describe(step));
                println!("  fallback steps after it: {fallbacks_since_free}");
            }
            None => println!("  no plan had a free candidate"),
        }
        if let Some(step) = last {
            println!("  last step:                 {}", describe(step));
        }
        // `chosen` holds indices into the policy's library, which `library` is in mode rl.
        if let Some(&set) = chosen.last() {
            let last: Vec<&str> =
                chosen[chosen.len().saturating_sub(10)..].iter().map(|&k| library[k].name.as_str()).collect();
            println!("  sets chosen, last 10 steps: {}", last.join(" "));
            *at_contact.entry(library[set].name.as_str()).or_default() += 1;
        }
        let before = last_steps(&setup, &scenario, policy.as_ref(), steps, &world.digest())?;
        let until_s = world.time_s() + ESCAPE_MARGIN_S;
        // Latest first: the first step with an escape is the answer.
        let latest = before.iter().rev().enumerate().find_map(|(back, snapshot)| {
            let holding: Vec<&str> = library
                .iter()
                .filter(|action| !collides_holding(snapshot, action.weights, until_s))
                .map(|action| action.name.as_str())
                .collect();
            (!holding.is_empty()).then_some((back + 1, holding))
        });
        match latest {
            Some((back, holding)) => {
                escapes.push(back);
                println!(
                    "  latest escape: {back} steps ({:.2} s) before, holding {}",
                    back as f64 * PLANNING_STEP_S,
                    holding.join(" or ")
                );
            }
            None => println!("  no set held from any of the last {} steps avoids it", before.len()),
        }
    }
    println!(
        "contacts with a free plan before them: {}, steps between (median): {}",
        gaps.len(),
        median(&mut gaps)
    );
    if !at_contact.is_empty() {
        println!("set in use at the contacts: {at_contact:?}");
    }
    println!(
        "contacts a held set avoids: {} of {contacts}, latest escape (median): {} steps before",
        escapes.len(),
        median(&mut escapes)
    );
    Ok(())
}

/// The median of `counts` (the upper one of an even count), or `-` for none.
#[cfg(not(target_arch = "wasm32"))]
fn median(counts: &mut [usize]) -> String {
    counts.sort_unstable();
    counts.get(counts.len() / 2).map_or("-".into(), usize::to_string)
}

/// The world before each of the last [`ESCAPE_STEPS`] of the `steps` steps of `scenario`'s
/// run, oldest first. The run is made again rather than copied at every step while it is
/// watched, so only the scenarios that end in a contact pay for copies; it is made with the
/// simulator's own plans (not the full fan), which drive the same run, and its digest must
/// be `digest`, the watched run's.
#[cfg(not(target_arch = "wasm32"))]
fn last_steps(
    setup: &std::sync::Arc<overtake::sim::Setup>,
    scenario: &overtake::sim::Scenario,
    selector: Option<&std::sync::Arc<dyn overtake::sim::WeightSelector>>,
    steps: usize,
    digest: &str,
) -> Result<Vec<overtake::sim::World>, String> {
    let mut world = overtake::sim::World::for_mode(std::sync::Arc::clone(setup), scenario, selector)?;
    let first = steps.saturating_sub(ESCAPE_STEPS);
    let mut before = Vec::with_capacity(steps - first);
    for step in 0..steps {
        if step >= first {
            before.push(world.clone());
        }
        world.step();
    }
    if world.digest() != digest {
        return Err(format!("replay of the run: digest {} differs from the run's {digest}", world.digest()));
    }
    Ok(before)
}

/// Whether the ego of `snapshot`, made to hold `weights` from its current step on (its plan
/// for that step made again), still collides before `until_s` (s, world time).
#[cfg(not(target_arch = "wasm32"))]
fn collides_holding(
    snapshot: &overtake::sim::World,
    weights: overtake::planner::WeightSet,
    until_s: f64,
) -> bool {
    let mut world = snapshot.clone();
    world.set_selector(None);
    world.set_ego_weights(weights);
    while world.end.is_none() && world.time_s() < until_s {
        world.step();
    }
    world.metrics.collision
}

#[cfg(target_arch = "wasm32")]
fn main() {}
