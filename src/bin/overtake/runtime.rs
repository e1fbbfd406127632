//! The runtime figures of `overtake reproduce`: the planner cycle and batch-1 policy inference,
//! natively in this process and in Node wasm (from `scripts/bench-wasm.mjs`, run here when the
//! Node build exists, or read from `--wasm-timings FILE`).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use overtake::planner::{Detail, PlannerConfig};
use overtake::results::{PlannerTiming, PolicyTiming, Runtime};
use overtake::rl::synthetic::RACING_SPEC;
use overtake::rl::{Policy, PolicyConfig};

use crate::bench;
use crate::failure::Failure;

/// The Node build `scripts/bench-wasm` makes, relative to the repository root.
const NODE_BUILD: &str = "target/pkg-node/overtake.js";
/// The Node timing script, relative to the repository root.
const NODE_SCRIPT: &str = "scripts/bench-wasm.mjs";

/// The grids timed: the default 15 × 40 and the relative 1200-candidate grid (as the Node script).
fn grids() -> [(String, PlannerConfig); 2] {
    let base = PlannerConfig { pace: false, ..PlannerConfig::default() };
    [("15x40".to_owned(), base), ("15x40 relative".to_owned(), PlannerConfig { relative: true, ..base })]
}

/// Median of batch-1 greedy inference at the racing sizes (5 actions, as the Node script), µs.
fn policy_us() -> Result<f64, Failure> {
    let policy = Policy::new(RACING_SPEC, 5, PolicyConfig::default(), 1)
        .map_err(|e| Failure::runtime(format!("reproduce: policy for timing: {e}")))?;
    let obs: Vec<f32> = (0..RACING_SPEC.len()).map(|i| ((i as f32) * 0.37).sin()).collect();
    for _ in 0..2000 {
        std::hint::black_box(policy.greedy(&obs));
    }
    // Batches of 200: one call is near the clock's resolution.
    let mut per_call: Vec<f64> = (0..21)
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..200 {
                std::hint::black_box(policy.greedy(std::hint::black_box(&obs)));
            }
            t0.elapsed().as_secs_f64() * 1e6 / 200.0
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    Ok(per_call[per_call.len() / 2])
}

/// The CPU's model name (Linux), or "this machine".
fn cpu_name() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_owned())
        })
        .filter(|n| !n.is_empty())
        .unwrap_or_else(|| "this machine".to_owned())
}

/// What the Node script printed: one JSON object per line.
struct WasmTimings {
    /// Planner medians by candidate count, µs.
    planner: Vec<(usize, f64)>,
    /// Policy median, µs.
    policy: Option<f64>,
    /// The runtime it names (e.g. "node 22.1.0 wasm").
    runtime: String,
}

fn parse_wasm(text: &str, source: &str) -> Result<WasmTimings, Failure> {
    let mut out = WasmTimings { planner: Vec::new(), policy: None, runtime: String::new() };
    for (i, line) in text.lines().enumerate().filter(|(_, l)| l.trim_start().starts_with('{')) {
        let v: serde_json::Value = serde_json::from_str(line)
            .map_err(|e| Failure::usage(format!("reproduce: --wasm-timings {source} line {}: {e}", i + 1)))?;
        if let Some(r) = v["runtime"].as_str() {
            out.runtime = r.to_owned();
        }
        match (v["candidates"].as_u64(), v["cycle_us_median"].as_f64(), v["policy_batch1_us_median"].as_f64())
        {
            (Some(c), Some(us), _) => out.planner.push((c as usize, us)),
            (_, _, Some(us)) => out.policy = Some(us),
            _ => {}
        }
    }
    if out.planner.is_empty() && out.policy.is_none() {
        return Err(Failure::usage(format!(
            "reproduce: --wasm-timings {source} has no timing lines of scripts/bench-wasm.mjs"
        )));
    }
    Ok(out)
}

/// The Node figures: from `file` if given, else by running the Node script when its build is
/// there; `Err(note)` says why there are none.
fn wasm_timings(file: Option<&str>, runs: usize) -> Result<Result<WasmTimings, String>, Failure> {
    if let Some(path) = file {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Failure::usage(format!("reproduce: --wasm-timings {path}: {e}")))?;
        return parse_wasm(&text, path).map(Ok);
    }
    if !Path::new(NODE_BUILD).exists() || !Path::new(NODE_SCRIPT).exists() {
        return Ok(Err(format!(
            "not measured ({NODE_BUILD} is missing: run ./scripts/bench-wasm once from the repository root, or use ./scripts/reproduce)"
        )));
    }
    let output = Command::new("node").arg(NODE_SCRIPT).arg(runs.to_string()).output();
    Ok(match output {
        Ok(o) if o.status.success() => {
            parse_wasm(&String::from_utf8_lossy(&o.stdout), NODE_SCRIPT).map_err(|f| f.message)
        }
        Ok(o) => Err(format!(
            "not measured (node {NODE_SCRIPT} failed: {})",
            String::from_utf8_lossy(&o.stderr).lines().next().unwrap_or("")
        )),
        Err(e) => Err(format!("not measured (node could not start: {e})")),
    })
}

/// Measures everything; `runs` planning cycles per grid.
pub fn measure(runs: usize, wasm_file: Option<&str>) -> Result<Runtime, Failure> {
    let track = bench::default_track()?;
    let wasm = wasm_timings(wasm_file, runs)?;
    let mut planner = Vec::new();
    for (grid, config) in grids() {
        let (micros, _) = bench::time_cycles(&track, &config, Detail::Full, bench::Buffers::Reused, runs)?;
        let candidates = config.candidates();
        let wasm_us = wasm
            .as_ref()
            .ok()
            .and_then(|w| w.planner.iter().find(|(c, _)| *c == candidates).map(|(_, us)| *us));
        planner.push(PlannerTiming {
            grid,
            candidates,
            points: config.points,
            native_us_median: micros[micros.len() / 2],
            wasm_us_median: wasm_us,
        });
    }
    let policy = PolicyTiming {
        native_us_median: policy_us()?,
        wasm_us_median: wasm.as_ref().ok().and_then(|w| w.policy),
    };
    let wasm_note = match &wasm {
        Ok(w) if w.runtime.is_empty() => "Node".to_owned(),
        Ok(w) => w.runtime.clone(),
        Err(note) => note.clone(),
    };
    Ok(Runtime { planner, policy, wasm_note, cpu: cpu_name() })
}

#[cfg(test)]
mod tests {
    use super::parse_wasm;

    #[test]
    fn the_node_scripts_lines_are_read_by_candidate_count() {
        let text = r#"{"runtime":"node 22 wasm","candidates":600,"cycle_us_median":1750}
{"runtime":"node 22 wasm","candidates":1200,"cycle_us_median":3546}
{"runtime":"node 22 wasm","policy_batch1_us_median":41.5,"ppo_update_ms_median":900}"#;
        let w = parse_wasm(text, "t").ok().unwrap();
        assert_eq!(w.planner, vec![(600, 1750.0), (1200, 3546.0)]);
        assert_eq!(w.policy, Some(41.5));
        assert_eq!(w.runtime, "node 22 wasm");
        assert!(parse_wasm("hello\n", "t").is_err());
    }
}
