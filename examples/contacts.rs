//! How the contacts of a campaign happen: for every scenario that ends in a collision, the step
//! at which the ego last had a feasible candidate free of predicted overlap, how many steps
//! before the contact that was, and the ego's and opponent's states at both steps. Run with
//! `cargo run --release --example contacts -- TRACK raceline|reactive nr|ag|cd [SCENARIOS] [SEED]`
//! (defaults 40 and 1, the campaign's own scenarios). The README's simulator calibration quotes it.

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    if let Err(e) = run() {
        eprintln!("contacts: {e}");
        std::process::exit(2);
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn run() -> Result<(), String> {
    use overtake::planner::{PlannerConfig, WeightSet};
    use overtake::sim::campaign::{self, CampaignSpec};
    use overtake::sim::scenario::{Mode, OpponentKind};
    use overtake::sim::{Setup, World};
    use overtake::track::Track;
    use std::sync::Arc;

    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: contacts TRACK raceline|reactive nr|ag|cd [SCENARIOS] [SEED]";
    let [path, opponent, mode, ..] = args.as_slice() else { return Err(usage.into()) };
    let number = |i: usize, default: u64, name: &str| -> Result<u64, String> {
        args.get(i).map_or(Ok(default), |v| v.parse().map_err(|_| format!("{name}: not a count: {v:?}")))
    };
    let (scenarios, seed) = (number(3, 40, "SCENARIOS")? as usize, number(4, 1, "SEED")?);
    let opponent = OpponentKind::from_name(opponent)
        .ok_or_else(|| format!("opponent: expected raceline or reactive, got {opponent:?}"))?;
    let weights =
        WeightSet::preset(mode).ok_or_else(|| format!("mode: expected nr, ag or cd, got {mode:?}"))?;
    let track = Track::load(std::path::Path::new(path)).map_err(|e| format!("track {path}: {e}"))?;
    let setup = Arc::new(Setup::new("contacts", track, PlannerConfig::default())?);
    let mode = Mode::Custom(weights);
    let spec = CampaignSpec { scenarios, seed, opponent, modes: vec![mode], threads: 1 };
    let lap = setup.ego_reference.length();
    let mut gaps = Vec::new();
    for k in 0..scenarios {
        let scenario = campaign::scenario(&setup, &spec, mode, k);
        let mut world = World::for_mode(Arc::clone(&setup), &scenario, None)?;
        // One row per step before it is taken, and whether its plan had a free candidate.
        let mut rows: Vec<(String, bool)> = Vec::new();
        while world.end.is_none() {
            if let (Some(ego), Some(opp)) = (world.cars.first(), world.cars.get(1)) {
                let (e, o) = (ego.state, opp.state);
                let (feasible, free) = ego.plan.as_ref().map_or((0, 0), |p| {
                    let c = &p.candidates;
                    let open: Vec<usize> = (0..c.count).filter(|&i| c.is_open(i)).collect();
                    (open.len(), open.iter().filter(|&&i| c.terms[i].collision == 0.0).count())
                });
                let ds = (o.s - e.s).rem_euclid(lap);
                let ds = if ds > 0.5 * lap { ds - lap } else { ds };
                let row = format!(
                    "s {:7.1} m, opponent {:+5.1} m ahead and {:+5.2} m across, v {:5.1} / {:5.1} m/s, \
                     a {:+6.1} / {:+6.1} m/s², {feasible} feasible, {free} free",
                    e.s.rem_euclid(lap),
                    ds,
                    o.n - e.n,
                    e.s_dot,
                    o.s_dot,
                    e.s_ddot,
                    o.s_ddot,
                );
                rows.push((row, free > 0));
            }
            world.step();
        }
        if !world.metrics.collision {
            continue;
        }
        println!("scenario {k}: contact at t = {:.2} s", world.time_s());
        match rows.iter().rposition(|(_, free)| *free) {
            Some(i) => {
                let before = rows.len() - i;
                gaps.push(before);
                println!("  last free plan {before} steps before: {}", rows[i].0);
            }
            None => println!("  no plan had a free candidate"),
        }
        if let Some((last, _)) = rows.last() {
            println!("  last step:                 {last}");
        }
    }
    gaps.sort_unstable();
    let median = gaps.get(gaps.len() / 2).map_or("-".into(), |g| g.to_string());
    println!("contacts with a free plan before them: {}, steps between (median): {median}", gaps.len());
    Ok(())
}

#[cfg(target_arch = "wasm32")]
fn main() {}
