//! Bad input end to end (issue 8): every CLI command given a missing file, a file of the wrong
//! format or an out-of-range number exits with code 2 and one line on stderr naming the flag
//! and/or the value, before any heavy work (each case must fail within seconds). One table of
//! cases: add a row per new command or flag.
#![cfg(not(target_arch = "wasm32"))] // spawns the binary: native only

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Longest a case may take: bad input must be refused before the work starts.
const DEADLINE: Duration = Duration::from_secs(20);

/// One bad invocation and what its error line must contain. In `args`, `{tmp}` is the folder of
/// fixtures made by [`fixtures`].
struct Case {
    args: &'static [&'static str],
    needles: &'static [&'static str],
}

const fn case(args: &'static [&'static str], needles: &'static [&'static str]) -> Case {
    Case { args, needles }
}

/// The table: per command, a missing file, a wrong format and out-of-range numbers.
const CASES: &[Case] = &[
    // serve
    case(&["serve", "--port", "70000"], &["--port", "70000"]),
    case(&["serve", "--port", "-1"], &["--port", "-1"]),
    case(&["serve", "--bind", "nowhere"], &["--bind", "nowhere"]),
    case(&["serve", "--root", "{tmp}/missing"], &["--root", "missing"]),
    case(&["serve", "--root", "Cargo.toml"], &["--root", "Cargo.toml", "not a folder"]),
    // author
    case(
        &["author", "--layout", "{tmp}/missing.json", "--out", "{tmp}/o.json"],
        &["--layout", "missing.json"],
    ),
    case(&["author", "--layout", "Cargo.toml", "--out", "{tmp}/o.json"], &["--layout", "Cargo.toml"]),
    case(
        &["author", "--layout", "tracks/oval.json", "--out", "{tmp}/o.json"],
        &["--layout", "unknown field `format`"],
    ),
    case(
        &["author", "--layout", "{tmp}/negative_radius.json", "--out", "{tmp}/o.json"],
        &["negative_radius.json", "radius_m -50"],
    ),
    case(&["author", "--layout", "tracks/layouts/oval.json"], &["--out"]),
    // lap-time
    case(&["lap-time", "--track", "{tmp}/missing.csv"], &["--track", "missing.csv", "cannot read"]),
    case(&["lap-time", "--track", "{tmp}/garbage.bin"], &["--track", "garbage.bin"]),
    case(&["lap-time", "--track", "{tmp}/hello.csv"], &["--track", "hello.csv, line 1"]),
    case(&["lap-time", "--track", "tracks/layouts/oval.json"], &["--track", "not a valid track file"]),
    case(&["lap-time", "--track", "{tmp}/negative_width.csv"], &["negative_width.csv, line 3", "width -2"]),
    case(&["lap-time", "--track", "{tmp}/huge.csv"], &["huge.csv, line 3", "coordinate 1e300"]),
    case(&["lap-time", "--track", "{tmp}/wide.csv"], &["wide.csv, line 3", "width 1e300"]),
    case(
        &["lap-time", "--track", "tracks/oval.json", "--vehicle", "{tmp}/missing.json"],
        &["--vehicle", "missing.json"],
    ),
    case(
        &["lap-time", "--track", "tracks/oval.json", "--vehicle", "tracks/oval.json"],
        &["--vehicle", "unknown field"],
    ),
    case(
        &["lap-time", "--track", "tracks/oval.json", "--vehicle", "{tmp}/negative_mass.json"],
        &["--vehicle", "mass_kg is -5"],
    ),
    case(&["lap-time", "--track", "tracks/oval.json", "--line", "zigzag"], &["--line", "zigzag"]),
    // lap
    case(&["lap", "--track", "{tmp}/missing.csv", "--mode", "nr"], &["--track", "missing.csv"]),
    case(&["lap", "--track", "{tmp}/hello.csv", "--mode", "nr"], &["--track", "hello.csv"]),
    case(&["lap", "--track", "tracks/oval.json", "--mode", "xx"], &["--mode", "xx"]),
    case(
        &["lap", "--track", "tracks/oval.json", "--mode", "nr", "--scales", "pinch=x"],
        &["--scales", "pinch=x"],
    ),
    case(
        &["lap", "--track", "tracks/oval.json", "--mode", "nr", "--scales", "grip=2"],
        &["--scales", "grip"],
    ),
    case(
        &["lap", "--track", "tracks/oval.json", "--mode", "custom", "--weights", "1,-1,1,1,1"],
        &["--weights", "-1"],
    ),
    case(
        &["lap", "--track", "tracks/oval.json", "--mode", "custom", "--weights", "1,1"],
        &["--weights", "1,1"],
    ),
    // bench planner
    case(&["bench", "planner", "--grid", "0x40"], &["--grid", "0x40"]),
    case(&["bench", "planner", "--grid", "15by40"], &["--grid", "15by40"]),
    case(&["bench", "planner", "--runs", "0"], &["--runs", "0"]),
    case(&["bench", "planner", "--runs", "-3"], &["--runs", "-3"]),
    case(&["bench", "planner", "--track", "{tmp}/missing.csv"], &["--track", "missing.csv"]),
    case(&["bench", "planner", "--track", "{tmp}/garbage.bin"], &["--track", "garbage.bin"]),
    case(&["bench", "galaxy"], &["galaxy"]),
    // run
    case(&["run", "--scenario", "{tmp}/missing.json"], &["--scenario", "missing.json"]),
    case(
        &["run", "--scenario", "tracks/oval.json"],
        &["--scenario", "tracks/oval.json", "missing field `track`"],
    ),
    case(&["run", "--scenario", "{tmp}/garbage.bin"], &["--scenario", "garbage.bin"]),
    case(
        &["run", "--link", "v1.t=oval;seed=1;ego=0,0,-;mode=nr;opp=reactive,-5,0,-;respawn=1;dist=-"],
        &["--link", "-5"],
    ),
    case(&["run", "--track", "{tmp}/hello.csv"], &["--track", "hello.csv"]),
    case(&["run", "--track", "oval", "--gap", "-5"], &["--gap", "-5"]),
    case(&["run", "--track", "oval", "--distance", "-1"], &["--distance", "-1"]),
    case(&["run", "--track", "oval", "--ego-s", "-5"], &["--ego-s", "-5"]),
    case(&["run", "--track", "oval", "--offset", "40"], &["--offset", "40"]),
    case(&["run", "--track", "oval", "--seed", "-1"], &["--seed", "-1"]),
    case(&["run", "--track", "oval", "--mode", "custom", "--weights", "1,1,-2,1,1"], &["--weights", "-2"]),
    case(
        &["run", "--track", "oval", "--mode", "rl", "--policy", "{tmp}/missing.safetensors"],
        &["--policy", "missing.safetensors"],
    ),
    case(
        &["run", "--track", "oval", "--mode", "rl", "--policy", "Cargo.toml"],
        &["--policy", "Cargo.toml", "corrupt checkpoint"],
    ),
    case(
        &["run", "--track", "oval", "--mode", "rl", "--policy", "{tmp}/garbage.bin"],
        &["--policy", "garbage.bin"],
    ),
    // campaign
    case(
        &["campaign", "--track", "{tmp}/missing.csv", "--opponent", "reactive", "--modes", "nr"],
        &["--track", "missing.csv"],
    ),
    case(
        &["campaign", "--track", "{tmp}/hello.csv", "--opponent", "reactive", "--modes", "nr"],
        &["--track", "hello.csv"],
    ),
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "nr", "--scenarios", "0"],
        &["--scenarios", "0"],
    ),
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "nr", "--scenarios", "-4"],
        &["--scenarios", "-4"],
    ),
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "nr", "--threads", "0"],
        &["--threads", "0"],
    ),
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "nr", "--seed", "x"],
        &["--seed", "x"],
    ),
    case(&["campaign", "--track", "oval", "--opponent", "ghost", "--modes", "nr"], &["--opponent", "ghost"]),
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "nr", "--scales", "k_n=-1"],
        &["--scales", "k_n=-1"],
    ),
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "nr", "--scales", "k_n"],
        &["--scales", "`k_n` must be name=value"],
    ),
    case(
        &[
            "campaign",
            "--track",
            "oval",
            "--opponent",
            "reactive",
            "--modes",
            "nr",
            "--prediction",
            "psychic",
        ],
        &["--prediction", "`psychic`", "current-plan"],
    ),
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "rl", "--policy", "Cargo.toml"],
        &["--policy", "Cargo.toml"],
    ),
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "rl", "--shield", "soon"],
        &["--shield", "`soon`", "seconds"],
    ),
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "rl", "--shield", "12"],
        &["--shield", "`12`", "(0, 10]"],
    ),
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "nr", "--shield", "4"],
        &["--shield", "mode rl"],
    ),
    // train
    case(
        &["train", "--out", "{tmp}/p.safetensors", "--track", "{tmp}/missing.csv"],
        &["--track", "missing.csv"],
    ),
    case(&["train", "--out", "{tmp}/p.safetensors", "--track", "{tmp}/hello.csv"], &["--track", "hello.csv"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--steps", "0"], &["--steps", "0"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--prediction", "x"], &["--prediction", "`x`"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--steps", "-5"], &["--steps", "-5"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--envs", "0"], &["--envs", "0"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--threads", "0"], &["--threads", "0"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--episode-steps", "0"], &["--episode-steps", "0"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--episode-steps", "long"], &["--episode-steps", "long"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--failure-penalty", "-1"], &["--failure-penalty", "-1"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--save-every", "0"], &["--save-every", "0"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--save-every", "often"], &["--save-every", "often"]),
    case(
        &["train", "--out", "{tmp}/p.safetensors", "--init", "{tmp}/missing.safetensors"],
        &["--init", "missing"],
    ),
    case(
        &["train", "--out", "{tmp}/p.safetensors", "--init", "{tmp}/garbage.bin"],
        &["--init", "garbage.bin"],
    ),
    case(&["train", "--out", "{tmp}/p.safetensors", "--learning-rate", "0"], &["--learning-rate", "0"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--shield", "4"], &["--shield", "--shield-penalty"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--shield-penalty", "-1"], &["--shield-penalty", "-1"]),
    case(
        &["train", "--out", "{tmp}/p.safetensors", "--shield-penalty", "2", "--shield", "12"],
        &["--shield", "`12`", "(0, 10]"],
    ),
    case(&["train", "--out", "{tmp}/p.safetensors", "--learning-rate", "fast"], &["--learning-rate", "fast"]),
    case(
        &["train", "--out", "{tmp}/p.safetensors", "--closeness-penalty", "-1"],
        &["--closeness-penalty", "-1"],
    ),
    case(
        &["train", "--out", "{tmp}/p.safetensors", "--closeness-penalty", "NaN"],
        &["--closeness-penalty", "NaN"],
    ),
    case(&["train", "--out", "{tmp}/p.safetensors", "--braking-starts", "1.5"], &["--braking-starts", "1.5"]),
    case(&["train", "--out", "{tmp}/p.safetensors", "--obs-version", "3"], &["--obs-version", "3"]),
    case(
        &["train", "--out", "{tmp}/p.safetensors", "--braking-starts", "most"],
        &["--braking-starts", "most"],
    ),
    // select
    case(&["select"], &["--policies", "required"]),
    case(
        &["select", "--policies", "www/policies/overtake-rl.safetensors", "--max-time-ratio", "0"],
        &["--max-time-ratio", "0"],
    ),
    case(
        &["select", "--policies", "www/policies/overtake-rl.safetensors", "--max-time-ratio", "fast"],
        &["--max-time-ratio", "fast"],
    ),
    case(&["select", "--policies", "Cargo.toml"], &["--policies", "Cargo.toml"]),
    case(
        &["select", "--policies", "www/policies/overtake-rl.safetensors", "--prediction", "oracle"],
        &["--prediction", "`oracle`", "last-plan"],
    ),
    case(&["select", "--policies", "{tmp}/missing.safetensors"], &["--policies", "missing.safetensors"]),
    case(&["select", "--policies", "www/policies/overtake-rl.safetensors,"], &["--policies", "empty entry"]),
    case(
        &["select", "--policies", "www/policies/overtake-rl.safetensors", "--scenarios", "0"],
        &["--scenarios", "0"],
    ),
    case(
        &["train", "--out", "{tmp}/p.safetensors", "--failure-penalty", "NaN"],
        &["--failure-penalty", "NaN"],
    ),
    case(
        &["train", "--out", "{tmp}/p.safetensors", "--failure-penalty", "big"],
        &["--failure-penalty", "big"],
    ),
    case(&["train", "--out", "{tmp}/p.safetensors", "--respawn", "yes"], &["yes"]),
    case(&["train", "--steps", "10"], &["--out"]),
    // distill
    case(&["distill"], &["--out", "required"]),
    case(&["distill", "--out", "{tmp}/d.safetensors", "--shield", "0"], &["--shield", "`0`"]),
    case(
        &["distill", "--out", "{tmp}/d.safetensors", "--opponents", "raceline,ghost"],
        &["--opponents", "ghost"],
    ),
    case(&["distill", "--out", "{tmp}/d.safetensors", "--policy", "Cargo.toml"], &["--policy", "Cargo.toml"]),
    case(&["distill", "--out", "{tmp}/d.safetensors", "--epochs", "0"], &["--epochs", "0"]),
    case(&["distill", "--out", "{tmp}/d.safetensors", "--rounds", "0"], &["--rounds", "0"]),
    case(
        &["distill", "--out", "{tmp}/d.safetensors", "--foresight-weight", "-1"],
        &["--foresight-weight", "-1"],
    ),
    case(&["distill", "--out", "{tmp}/d.safetensors", "--logit-anchor", "nan"], &["--logit-anchor", "nan"]),
    case(
        &["distill", "--out", "{tmp}/d.safetensors", "--track", "{tmp}/missing.csv"],
        &["--track", "missing.csv"],
    ),
    // raceline
    case(&["raceline", "--track", "{tmp}/missing.csv", "--out", "{tmp}/r.json"], &["--track", "missing.csv"]),
    case(&["raceline", "--track", "{tmp}/garbage.bin", "--out", "{tmp}/r.json"], &["--track", "garbage.bin"]),
    case(
        &["raceline", "--track", "tracks/oval.json", "--out", "{tmp}/r.json", "--vehicle", "{tmp}/hello.csv"],
        &["--vehicle", "hello.csv"],
    ),
    case(&["raceline", "--track", "tracks/oval.json"], &["--out"]),
    // soak
    case(&["soak", "--tracks", "{tmp}/missing"], &["--tracks", "missing", "not a folder"]),
    case(&["soak", "--tracks", "Cargo.toml"], &["--tracks", "Cargo.toml", "not a folder"]),
    case(&["soak", "--tracks", "{tmp}/empty"], &["--tracks", "empty", "no .csv or .json"]),
    case(&["soak", "--tracks", "tracks", "--laps", "-1"], &["--laps", "-1"]),
    case(&["soak", "--tracks", "tracks", "--laps", "0"], &["--laps", "0"]),
    case(&["soak", "--tracks", "tracks", "--laps", "11"], &["--laps", "11"]),
    case(&["soak", "--tracks", "tracks", "--laps", "NaN"], &["--laps", "NaN"]),
    case(&["soak", "--tracks", "tracks", "--laps", "lots"], &["--laps", "lots"]),
    case(&["soak", "--tracks", "tracks", "--threads", "0"], &["--threads", "0"]),
    case(&["soak"], &["--tracks"]),
    // campaign --shard
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "nr", "--shard", "4/4"],
        &["--shard", "4/4", "0..=3"],
    ),
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "nr", "--shard", "x"],
        &["--shard", "`x`", "K/N"],
    ),
    case(
        &["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "nr", "--out", "{tmp}/p.json"],
        &["--out", "goes with --shard"],
    ),
    // reproduce
    case(&["reproduce"], &["--tracks DIR is required"]),
    case(&["reproduce", "--tracks", "{tmp}/missing"], &["--tracks", "missing"]),
    case(&["reproduce", "--tracks", "{tmp}/empty"], &["--tracks", "empty", "no .csv or .json"]),
    case(&["reproduce", "--tracks", "{tmp}"], &["--tracks", "not a valid track file"]),
    case(&["reproduce", "--tracks", "{tmp}/only_oval"], &["only_oval", "no Yas Marina track"]),
    case(
        &["reproduce", "--tracks", "{tmp}/only_oval", "--shield", "0"],
        &["reproduce: --shield", "`0`", "(0, 10]"],
    ),
    case(
        &["reproduce", "--tracks", "{tmp}/only_oval", "--shield", "far"],
        &["reproduce: --shield", "`far`", "seconds"],
    ),
    case(&["reproduce", "--tracks", "tracks", "--shard", "2/2"], &["--shard", "2/2"]),
    case(&["reproduce", "--tracks", "tracks", "--scenarios", "0"], &["--scenarios 0", "1..="]),
    case(&["reproduce", "--tracks", "tracks", "--distance", "-5"], &["--distance", "-5"]),
    case(&["reproduce", "--tracks", "tracks", "--threads", "0"], &["--threads", "0"]),
    case(
        &["reproduce", "--tracks", "tracks", "--policy", "{tmp}/missing.safetensors"],
        &["--policy", "missing.safetensors"],
    ),
    case(&["reproduce", "--tracks", "tracks", "--policy", "{tmp}/hello.csv"], &["--policy", "hello.csv"]),
    // merge
    case(&["merge"], &["give the part files"]),
    case(&["merge", "{tmp}/missing.json"], &["merge", "missing.json"]),
    case(&["merge", "{tmp}/hello.csv"], &["hello.csv", "not a JSON part file"]),
    case(&["merge", "{tmp}/negative_mass.json"], &["negative_mass.json", "no `format` field"]),
    case(&["merge", "{tmp}/future_part.json"], &["future_part.json", "version 9"]),
    // any command
    case(&["frobnicate"], &["frobnicate"]),
    case(&["lap-time", "--track", "tracks/oval.json", "--colour", "red"], &["--colour"]),
];

/// The fixture files, in a fresh folder.
fn fixtures() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("overtake-bad-input-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("empty")).unwrap();
    std::fs::create_dir_all(dir.join("only_oval")).unwrap();
    std::fs::copy("tracks/oval.json", dir.join("only_oval/oval.json")).unwrap();
    let square = |far: &str, width: &str| {
        format!(
            "# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,0,5,5\n{far},0,{width},5\n{far},{far},5,5\n0,{far},5,5\n"
        )
    };
    let mut vehicle: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string("vehicles/av21-ego.json").unwrap()).unwrap();
    vehicle["mass_kg"] = (-5.0).into();
    let layout = r#"{"name": "Bad", "source": "test", "spacing_m": 5.0, "width_m": 12.0,
        "segments": [{"straight_m": 100.0}, {"radius_m": -50.0, "turn_deg": 180.0},
                     {"straight_m": 100.0}, {"radius_m": 50.0, "turn_deg": 180.0}]}"#;
    let future_part = r#"{"format": "overtake-part", "version": 9, "plan": {}, "shard": {"index": 0, "count": 1},
        "records": [], "runtime": null, "wall_s": 1.0, "threads": 1}"#;
    let files: [(&str, Vec<u8>); 8] = [
        ("future_part.json", future_part.as_bytes().to_vec()),
        ("garbage.bin", (0..=255u8).cycle().step_by(7).take(300).collect()),
        ("hello.csv", b"hello\nworld\n".to_vec()),
        ("negative_width.csv", square("100", "-2").replace("100,0,-2,5", "100,0,5,-2").into_bytes()),
        ("huge.csv", square("1e300", "5").into_bytes()),
        ("wide.csv", square("100", "1e300").into_bytes()),
        ("negative_mass.json", vehicle.to_string().into_bytes()),
        ("negative_radius.json", layout.as_bytes().to_vec()),
    ];
    for (name, bytes) in files {
        std::fs::write(dir.join(name), bytes).unwrap();
    }
    dir
}

/// Runs the binary in the repository with a deadline; (exit code, stderr).
fn run(args: &[String]) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_overtake"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
            return (status.code(), err);
        }
        if started.elapsed() > DEADLINE {
            let _ = child.kill();
            let _ = child.wait();
            return (None, format!("still running after {DEADLINE:?}"));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn every_command_refuses_bad_input_with_exit_code_2_and_one_line_naming_it() {
    let dir = fixtures();
    let tmp = dir.to_str().unwrap();
    let mut failures = Vec::new();
    for case in CASES {
        let args: Vec<String> = case.args.iter().map(|a| a.replace("{tmp}", tmp)).collect();
        let (code, err) = run(&args);
        let lines: Vec<&str> = err.lines().collect();
        let named = case.needles.iter().all(|n| err.contains(&n.replace("{tmp}", tmp)));
        if code != Some(2) || lines.len() != 1 || lines[0].trim().is_empty() || !named {
            failures.push(format!("{args:?}: exit {code:?}, stderr {err:?}, wanted {:?}", case.needles));
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        CASES.len(),
        failures.join("\n")
    );
}

#[test]
fn every_command_of_the_usage_text_has_a_case() {
    let usage = Command::new(env!("CARGO_BIN_EXE_overtake")).arg("help").output().unwrap();
    let text = String::from_utf8_lossy(&usage.stdout);
    let commands: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.starts_with("commands:"))
        .skip(1)
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .collect();
    assert!(commands.len() >= 10, "{commands:?}");
    for command in commands {
        assert!(CASES.iter().any(|c| c.args[0] == command), "no bad-input case for `{command}`");
    }
}
