//! `overtake soak --tracks DIR [--laps N] [--threads N] [--json]`: every track file in DIR ×
//! modes nr, ag, cd, rl (the shipped policy), alone and with a reactive opponent ahead, with
//! every state checked finite after every step (`overtake::sim::soak`). Exits 1 on any panic,
//! non-finite state, run error or track that failed to load.

use std::path::Path;
use std::time::Instant;

use overtake::sim::Mode;
use overtake::sim::soak::{self, MAX_LAPS, RunReport, SoakReport, SoakSpec};
use overtake::track::folder;

use crate::args::{self, Spec};
use crate::failure::Failure;
use crate::{inputs, output};

const SPEC: Spec = Spec { options: &["tracks", "laps", "threads"], flags: &["json"] };

/// Runs `overtake soak` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("soak", argv, &SPEC)?;
    let dir = parsed.value("tracks").ok_or("soak: --tracks DIR is required")?;
    let laps: f64 = parsed.parse_or("laps", 1.0, "a number of laps")?;
    if !(laps.is_finite() && laps > 0.0 && laps <= MAX_LAPS) {
        return Err(Failure::usage(format!("soak: --laps {laps} must be above 0 and at most {MAX_LAPS}")));
    }
    let threads = output::threads(&parsed, "soak")?;
    if !Path::new(dir).is_dir() {
        return Err(Failure::usage(format!("soak: --tracks `{dir}` is not a folder")));
    }
    let files =
        folder::track_files(Path::new(dir)).map_err(|e| Failure::usage(format!("soak: --tracks {e}")))?;
    if files.is_empty() {
        return Err(Failure::usage(format!("soak: --tracks `{dir}` holds no .csv or .json track file")));
    }
    let selector = inputs::policy(None, "soak")?;
    let spec = SoakSpec { laps, modes: vec![Mode::Nr, Mode::Ag, Mode::Cd, Mode::Rl], threads };
    let started = Instant::now();
    let report = soak::soak(&files, &spec, Some(&selector));
    let wall_s = started.elapsed().as_secs_f64();
    if parsed.flag("json") {
        let out = serde_json::json!({
            "tracks": dir,
            "laps": laps,
            "threads": threads,
            "wall_s": wall_s,
            "runs": report.runs,
            "failed": report.failed,
            "problems": report.problems(),
        });
        println!("{out}");
    } else {
        print!("{}", table(&report));
        println!("{}", summary(&report, files.len(), laps, wall_s, threads));
    }
    match report.problems() {
        0 => Ok(()),
        n => Err(Failure::runtime(format!(
            "soak: {n} problems (panics, non-finite states, errors, tracks that failed to load)"
        ))),
    }
}

/// One row per run and per failed file.
fn table(report: &SoakReport) -> String {
    let mut out = String::from(
        "| track | mode | opponent | laps | steps | fallback | off-track | collision | end | result | wall s |\n",
    );
    out += "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for r in &report.runs {
        out += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1} |\n",
            r.track,
            r.mode,
            r.opponent,
            r.laps,
            r.steps,
            r.fallback_steps,
            r.off_track_steps,
            if r.collision { "yes" } else { "no" },
            r.end.as_deref().unwrap_or("-"),
            result(r),
            r.wall_s
        );
    }
    for f in &report.failed {
        out += &format!(
            "| {} | - | - | - | - | - | - | - | - | FAILED TO LOAD: {} | - |\n",
            f.track,
            one_line(&f.error)
        );
    }
    out
}

/// `ok`, or what went wrong.
fn result(r: &RunReport) -> String {
    match (&r.panic, &r.non_finite, &r.error) {
        (Some(p), _, _) => format!("PANIC: {}", one_line(p)),
        (_, Some(n), _) => format!("NON-FINITE: {}", one_line(n)),
        (_, _, Some(e)) => format!("ERROR: {}", one_line(e)),
        _ => "ok".to_owned(),
    }
}

/// Totals over every run.
fn summary(report: &SoakReport, files: usize, laps: f64, wall_s: f64, threads: usize) -> String {
    let runs = &report.runs;
    let sum = |f: fn(&RunReport) -> usize| runs.iter().map(f).sum::<usize>();
    let count = |f: fn(&RunReport) -> bool| runs.iter().filter(|r| f(r)).count();
    format!(
        "{} runs on {} of {files} track files ({} failed to load), {laps} laps each: {} steps, {} fallback, {} off-track, {} collisions, {} panics, {} non-finite, {} errors; {} problems; wall {wall_s:.1} s on {threads} threads",
        runs.len(),
        files - report.failed.len(),
        report.failed.len(),
        sum(|r| r.steps),
        sum(|r| r.fallback_steps),
        sum(|r| r.off_track_steps),
        count(|r| r.collision),
        count(|r| r.panic.is_some()),
        count(|r| r.non_finite.is_some()),
        count(|r| r.error.is_some()),
        report.problems()
    )
}

/// `text` on one line (a panic message may span several).
fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}
