//! `overtake reproduce` and `overtake merge` end to end: the Markdown of a sharded run merged is
//! the single run's (their bad input is in tests/cli_bad_input.rs).
#![cfg(not(target_arch = "wasm32"))] // spawns the binary: native only

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn overtake(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_overtake"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

fn ok(out: &Output) -> String {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A fresh folder per call (tests run side by side in one process).
fn scratch(name: &str) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("overtake-{name}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The project's own Yas Marina and Monza as a two-circuit folder.
fn two_circuits() -> PathBuf {
    let dir = scratch("circuits");
    for id in ["yas_marina", "monza"] {
        let from = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tracks/{id}.json"));
        std::fs::copy(from, dir.join(format!("{id}.json"))).unwrap();
    }
    dir
}

/// Node timings as scripts/bench-wasm.mjs prints them, so the test does not need the wasm build.
fn wasm_timings(dir: &Path) -> String {
    let path = dir.join("wasm.jsonl");
    std::fs::write(
        &path,
        "{\"runtime\":\"node test wasm\",\"candidates\":600,\"cycle_us_median\":1750}\n\
         {\"runtime\":\"node test wasm\",\"candidates\":1200,\"cycle_us_median\":3546}\n\
         {\"runtime\":\"node test wasm\",\"policy_batch1_us_median\":41.5}\n",
    )
    .unwrap();
    path.display().to_string()
}

/// The Markdown without what timing changes from run to run.
fn untimed(markdown: &str) -> String {
    let mut keep = Vec::new();
    let mut in_runtime = false;
    for line in markdown.lines() {
        if line.starts_with("## ") {
            in_runtime = line == "## Runtime";
        }
        if !in_runtime && !line.starts_with("Wall time:") {
            keep.push(line);
        }
    }
    keep.join("\n")
}

#[test]
fn two_shards_merged_write_the_single_runs_tables() {
    let circuits = two_circuits();
    let dir = scratch("reproduce");
    let wasm = wasm_timings(&dir);
    let common = [
        "reproduce",
        "--tracks",
        circuits.to_str().unwrap(),
        "--scenarios",
        "1",
        "--distance",
        "200",
        "--threads",
        "1",
    ];
    let single = dir.join("single.md");
    let mut args = common.to_vec();
    args.extend(["--wasm-timings", &wasm, "--out", single.to_str().unwrap()]);
    let said = ok(&overtake(&args));
    assert!(said.contains("24 jobs"), "{said}");
    for k in 0..2 {
        let part = dir.join(format!("part{k}.json"));
        let shard = format!("{k}/2");
        let mut args = common.to_vec();
        args.extend(["--wasm-timings", &wasm, "--shard", &shard, "--out", part.to_str().unwrap()]);
        ok(&overtake(&args));
    }
    let merged = dir.join("merged.md");
    ok(&overtake(&[
        "merge",
        dir.join("part1.json").to_str().unwrap(),
        dir.join("part0.json").to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]));
    let (single, merged) =
        (std::fs::read_to_string(single).unwrap(), std::fs::read_to_string(merged).unwrap());
    assert_eq!(untimed(&merged), untimed(&single));
    for heading in [
        "## Table I: Yas Marina, opponent: non-reactive",
        "## Table II: Monza",
        "## Table III",
        "## Runtime",
        "## Generalisation",
    ] {
        assert!(single.contains(heading), "{heading} missing:\n{single}");
    }
    // Shard 0 measured the runtime; the Node figures are the file's.
    assert!(merged.contains("| Planner cycle, grid 15x40 relative | 1200 |"), "{merged}");
    assert!(merged.contains("| 3.55 ms |"), "{merged}");
    assert!(merged.contains("summed over 2 shards"), "{merged}");
    // Two circuits in the sweep plus the pooled row.
    assert_eq!(
        single.lines().filter(|l| l.starts_with("| yas_marina |") || l.starts_with("| monza |")).count(),
        2
    );
}

#[test]
fn reproduce_runs_over_every_reference_circuit() {
    let Some(dir) = common::reference("tracks") else { return };
    let out = ok(&overtake(&[
        "reproduce",
        "--tracks",
        dir.to_str().unwrap(),
        "--scenarios",
        "1",
        "--distance",
        "120",
        "--wasm-timings",
        &wasm_timings(&scratch("ref")),
        "--json",
    ]));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let blocks = v["blocks"].as_array().unwrap();
    let circuits = common::reference_circuits().unwrap().len();
    assert_eq!(circuits, 25);
    assert_eq!(blocks.len(), 5 + circuits);
    assert_eq!(blocks[0]["track"], "YasMarina");
    assert_eq!(blocks[2]["track"], "Monza");
    for b in &blocks[5..] {
        let rows = b["rows"].as_array().unwrap();
        assert_eq!(rows.len(), 2, "{b}");
        assert_eq!(rows[0]["mode"], "nr");
        assert_eq!(rows[1]["scenarios"], 1);
    }
    assert!(v["runtime"]["policy"]["native_us_median"].as_f64().unwrap() > 0.0);
}
