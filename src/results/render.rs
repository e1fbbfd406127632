//! The outputs of a merged (or single) run: `campaign`'s rows and the Markdown of `reproduce`,
//! with the paper's numbers beside ours.

use std::fmt::Write as _;

use super::paper::{self, PaperRow};
use super::{Merged, RL_SHIELD, Runtime, Work, plan_mode};
use crate::sim::Mode;
use crate::sim::campaign::{self, Outcome, Row};

/// The heading line that starts the timing-dependent section of the Markdown; everything outside
/// it and the `Wall time` line is a function of the records alone.
pub const RUNTIME_HEADING: &str = "## Runtime";
/// The start of the line that states the wall time.
pub const WALL_TIME_PREFIX: &str = "Wall time:";

/// The table rows of block `block` (one per mode), as `overtake campaign` gives them; a row of
/// the policy behind the shield has the mode [`RL_SHIELD`].
pub fn campaign_rows(merged: &Merged, block: usize) -> Vec<Row> {
    let names = merged.plan.blocks[block].work.mode_names();
    names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let mode = plan_mode(name).map_or(Mode::Nr, |(m, _)| m);
            let mut row = campaign::row(&mode, merged.block_mode(block, k));
            row.mode.clone_from(name);
            row
        })
        .collect()
}

/// The Configuration cell of a row: the paper's name, or the shielded policy's with its horizon.
fn configuration(mode: &str, shield_s: Option<f64>) -> String {
    match (mode, shield_s) {
        (RL_SHIELD, Some(h)) => format!("RL-based + {h} s lookahead shield (not the paper's)"),
        _ => campaign::mode_label(mode).to_owned(),
    }
}

fn time(t: Option<f64>) -> String {
    t.map_or("–".to_owned(), |t| format!("{t:.1}"))
}

fn table_with_paper(out: &mut String, rows: &[Row], paper: &[PaperRow], shield_s: Option<f64>) {
    out.push_str(
        "| Configuration | Collision [%] | paper | Time [s] | paper | Overtakes/Lap | paper | Scenarios | Fallback steps | Off-track steps |\n",
    );
    out.push_str("|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let p = paper::find(paper, &r.mode);
        let pc = |f: fn(&PaperRow) -> f64, digits: usize| {
            p.map_or("–".to_owned(), |p| format!("{:.*}", digits, f(&p)))
        };
        let _ = writeln!(
            out,
            "| {} | {:.1} | {} | {} | {} | {:.2} | {} | {} | {} | {} |",
            configuration(&r.mode, shield_s),
            r.collision_rate,
            pc(|p| p.collision_pct, 1),
            time(r.mean_overtake_time_s),
            pc(|p| p.time_s, 1),
            r.overtakes_per_lap,
            pc(|p| p.overtakes_per_lap, 1),
            r.scenarios,
            r.fallback_steps,
            r.off_track_steps,
        );
    }
}

fn block_index(merged: &Merged, name: &str) -> Option<usize> {
    merged.plan.blocks.iter().position(|b| b.name == name)
}

fn scenarios_of(merged: &Merged, block: usize) -> usize {
    merged.plan.blocks[block].work.per_mode()
}

fn plural(n: usize, what: &str) -> String {
    if n == 1 { format!("1 {what}") } else { format!("{n} {what}s") }
}

fn distance_note(merged: &Merged) -> String {
    merged.plan.distance_m.map_or(String::new(), |d| format!(", every run cut to {d} m (smoke test)"))
}

fn laps_table(out: &mut String, merged: &Merged, block: usize) {
    out.push_str("| Configuration | Lap time [s] | paper | Steps | Fallback steps | Off-track steps |\n");
    out.push_str("|---|---|---|---|---|---|\n");
    for (k, name) in merged.plan.blocks[block].work.mode_names().iter().enumerate() {
        let Some(o) = merged.block_mode(block, k).first() else { continue };
        let m = &o.metrics;
        let ours = m.lap_time_s.map_or("not finished".to_owned(), |t| format!("{t:.2}"));
        let theirs = paper::TABLE3_LAP_S
            .iter()
            .find(|(n, _)| n == name)
            .map_or("–".to_owned(), |(_, t)| format!("{t:.2}"));
        let _ = writeln!(
            out,
            "| {} | {ours} | {theirs} | {} | {} | {} |",
            campaign::mode_label(name),
            m.steps,
            m.fallback_steps,
            m.off_track_steps
        );
    }
}

fn micros(us: f64) -> String {
    if us >= 1000.0 { format!("{:.2} ms", us / 1000.0) } else { format!("{us:.1} µs") }
}

fn runtime_section(out: &mut String, runtime: Option<&Runtime>) {
    let _ = writeln!(out, "{RUNTIME_HEADING}\n");
    let Some(rt) = runtime else {
        out.push_str("Not measured in this run.\n\n");
        return;
    };
    let _ = writeln!(
        out,
        "Medians of one planning cycle with one opponent ahead (Yas Marina, 30 points per candidate) and of a batch-1 policy inference; native on {}, wasm: {}. The paper's figures are means on an AMD Ryzen 9 7950X.\n",
        rt.cpu, rt.wasm_note
    );
    out.push_str(
        "| What | Candidates | Native | Node wasm | wasm / native | paper |\n|---|---|---|---|---|---|\n",
    );
    let ratio = |w: Option<f64>, n: f64| w.map_or("–".to_owned(), |w| format!("{:.2}×", w / n));
    for p in &rt.planner {
        let _ = writeln!(
            out,
            "| Planner cycle, grid {} | {} | {} | {} | {} | {} ms |",
            p.grid,
            p.candidates,
            micros(p.native_us_median),
            p.wasm_us_median.map_or("–".to_owned(), micros),
            ratio(p.wasm_us_median, p.native_us_median),
            paper::PLANNER_MEAN_MS
        );
    }
    let pol = &rt.policy;
    let _ = writeln!(
        out,
        "| Policy inference, batch 1 | – | {} | {} | {} | {} ms (min {} ms) |",
        micros(pol.native_us_median),
        pol.wasm_us_median.map_or("–".to_owned(), micros),
        ratio(pol.wasm_us_median, pol.native_us_median),
        paper::INFERENCE_MEAN_MS,
        paper::INFERENCE_MIN_MS
    );
    if let Some(base) = rt.planner.first() {
        let share = |inf: Option<f64>, cycle: Option<f64>| match (inf, cycle) {
            (Some(i), Some(c)) => format!("{:.1} %", 100.0 * i / c),
            _ => "–".to_owned(),
        };
        let _ = writeln!(
            out,
            "| Inference / planner cycle ({}) | – | {} | {} | – | {:.1} % |",
            base.grid,
            share(Some(pol.native_us_median), Some(base.native_us_median)),
            share(pol.wasm_us_median, base.wasm_us_median),
            100.0 * paper::INFERENCE_MEAN_MS / paper::PLANNER_MEAN_MS
        );
    }
    out.push('\n');
}

fn generalisation_section(out: &mut String, merged: &Merged) {
    let blocks: Vec<usize> = (0..merged.plan.blocks.len())
        .filter(|&b| merged.plan.blocks[b].name.starts_with("generalisation-"))
        .collect();
    let Some(&first) = blocks.first() else { return };
    let n = scenarios_of(merged, first);
    let _ = writeln!(
        out,
        "## Generalisation: NR vs RL on every circuit\n\nReactive opponent, {} per circuit and mode{}. The paper reports Monza only (Table II).\n",
        plural(n, "scenario"),
        distance_note(merged)
    );
    out.push_str("| Circuit | NR collision [%] | RL collision [%] | NR time [s] | RL time [s] | RL / NR time | NR overtakes/lap | RL overtakes/lap |\n");
    out.push_str("|---|---|---|---|---|---|---|---|\n");
    let mut pooled: [Vec<Outcome>; 2] = [Vec::new(), Vec::new()];
    let (mut safe, mut fast, mut both) = (0, 0, 0);
    let line = |out: &mut String, name: &str, nr: &Row, rl: &Row| {
        let ratio = match (nr.mean_overtake_time_s, rl.mean_overtake_time_s) {
            (Some(a), Some(b)) => format!("{:.2}", b / a),
            _ => "–".to_owned(),
        };
        let _ = writeln!(
            out,
            "| {name} | {:.1} | {:.1} | {} | {} | {ratio} | {:.2} | {:.2} |",
            nr.collision_rate,
            rl.collision_rate,
            time(nr.mean_overtake_time_s),
            time(rl.mean_overtake_time_s),
            nr.overtakes_per_lap,
            rl.overtakes_per_lap
        );
    };
    for &b in &blocks {
        let rows = campaign_rows(merged, b);
        let (Some(nr), Some(rl)) =
            (rows.iter().find(|r| r.mode == "nr"), rows.iter().find(|r| r.mode == "rl"))
        else {
            continue;
        };
        for (k, slot) in pooled.iter_mut().enumerate() {
            slot.extend_from_slice(merged.block_mode(b, k));
        }
        safe += usize::from(rl.collisions == 0);
        if let (Some(a), Some(r)) = (nr.mean_overtake_time_s, rl.mean_overtake_time_s) {
            both += 1;
            fast += usize::from(r <= 0.6 * a);
        }
        line(out, &merged.plan.blocks[b].track, nr, rl);
    }
    let nr = campaign::row(&Mode::Nr, &pooled[0]);
    let rl = campaign::row(&Mode::Rl, &pooled[1]);
    line(out, "**all circuits**", &nr, &rl);
    let _ = writeln!(
        out,
        "\nRL had no collision on {safe} of {} circuits; its mean overtake time was at most 0.6 × NR's on {fast} of the {both} circuits where both overtook.\n",
        blocks.len()
    );
}

/// The Markdown of a `reproduce` run: Tables I–III with the paper's numbers beside ours, the
/// runtime figures and the generalisation sweep.
pub fn reproduce_markdown(merged: &Merged) -> String {
    let plan = &merged.plan;
    let mut out = String::from("# Results: the paper's tables, reproduced\n\n");
    let command = plan.options.get("command").map_or("overtake reproduce", String::as_str);
    let _ = writeln!(
        out,
        "Made by `{command}` with the shipped policy (`www/policies/overtake-rl.safetensors`, hash {}), seed {}. \"paper\" columns are the paper's own numbers (Langmann et al.); ours are from this repository's planner, simulator and policy.\n",
        plan.inputs.get("policy").map_or("?", String::as_str),
        super::reproduce::REPRODUCE_SEED
    );
    if let Some(h) = plan.shield_s {
        let _ = writeln!(
            out,
            "The rows \"RL-based + {h} s lookahead shield\" run the same policy behind the lookahead shield (README: \"A lookahead shield over the policy\"): near a car each choice is played {h} s ahead in a copy of the race and replaced by the next set the policy ranks if it runs into a car. The shield's model of the other car is the simulator itself, so these rows are not the paper's method; the \"RL-based (ours)\" rows are the bare policy's, on the same scenarios.\n"
        );
    }
    let wall = if merged.shards > 1 {
        format!(
            "{WALL_TIME_PREFIX} {:.0} s summed over {} shards of {} each (longest shard {:.0} s).",
            merged.wall_s,
            merged.shards,
            plural(merged.threads, "thread"),
            merged.longest_shard_s
        )
    } else {
        format!("{WALL_TIME_PREFIX} {:.0} s on {}.", merged.wall_s, plural(merged.threads, "thread"))
    };
    let _ = writeln!(out, "{wall}\n");
    let sections: [(&str, &str, &[PaperRow]); 4] = [
        (
            "table1-raceline",
            "Table I: Yas Marina, opponent: non-reactive raceline follower",
            &paper::TABLE1_RACELINE,
        ),
        ("table1-reactive", "Table I: Yas Marina, opponent: reactive NR planner", &paper::TABLE1_REACTIVE),
        (
            "table2-monza",
            "Table II: Monza (unseen in training), opponent: reactive NR planner",
            &paper::TABLE2_MONZA,
        ),
        (
            "table2-monza-raceline",
            "Beyond the paper: Monza (unseen in training), opponent: non-reactive raceline follower",
            &[],
        ),
    ];
    for (name, title, theirs) in sections {
        let Some(b) = block_index(merged, name) else { continue };
        let _ = writeln!(
            out,
            "## {title}\n\n{} per configuration on `{}`{}. Time: mean duration of the completed overtakes.\n",
            plural(scenarios_of(merged, b), "scenario"),
            plan.blocks[b].track,
            distance_note(merged)
        );
        table_with_paper(&mut out, &campaign_rows(merged, b), theirs, plan.shield_s);
        out.push('\n');
    }
    if let Some(b) = block_index(merged, "table3-laps") {
        let _ = writeln!(
            out,
            "## Table III: single-vehicle lap times\n\nOne lap of `{}` from s = 0, alone{}. The paper's Yas Marina lap is about 112 s; the racetrack-database layout and vehicle here give longer laps, so compare the order of the modes, not the seconds.\n",
            plan.blocks[b].track,
            distance_note(merged)
        );
        laps_table(&mut out, merged, b);
        out.push('\n');
    }
    runtime_section(&mut out, merged.runtime.as_ref());
    generalisation_section(&mut out, merged);
    out
}

/// Whether `merged` came from `overtake campaign` (one campaign block) rather than `reproduce`.
pub fn is_campaign(merged: &Merged) -> bool {
    merged.plan.command == "campaign"
        && merged.plan.blocks.len() == 1
        && matches!(merged.plan.blocks[0].work, Work::Campaign { .. })
}
