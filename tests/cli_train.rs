//! `overtake train` keeps its contract: the JSON summary, the checkpoint at `--out`, and with
//! `--save-every` the snapshots it names, each a checkpoint of the policy at that step; `--init`
//! fine-tunes a checkpoint.
#![cfg(not(target_arch = "wasm32"))] // spawns the binary: native only

use std::process::Command;

use overtake::rl::checkpoint::Checkpoint;

#[test]
fn save_every_writes_a_loadable_snapshot_at_each_crossed_multiple_and_leaves_the_result_alone() {
    let dir = std::env::temp_dir().join(format!("overtake-train-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("p.safetensors");
    // 2 envs × 256 steps: an update is 512 env steps, so 2048 steps are 4 updates and a
    // snapshot every 700 falls at the first boundaries past 700 and 1400 (1024 and 1536).
    let run = Command::new(env!("CARGO_BIN_EXE_overtake"))
        .args(["train", "--track", "oval", "--steps", "2048", "--envs", "2", "--threads", "1"])
        .args(["--save-every", "700", "--json", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(summary["env_steps"], 2048);
    let snapshots: Vec<String> =
        summary["snapshots"].as_array().unwrap().iter().map(|p| p.as_str().unwrap().to_owned()).collect();
    let expected: Vec<String> =
        [1024, 1536].iter().map(|n| dir.join(format!("p-{n}.safetensors")).display().to_string()).collect();
    assert_eq!(snapshots, expected);

    let load =
        |path: &std::path::Path| Checkpoint::from_bytes_unchecked(&std::fs::read(path).unwrap()).unwrap();
    let last = load(&out);
    assert_eq!(last.env_steps, 2048);
    let mut previous = std::fs::read(&out).unwrap();
    for (path, steps) in snapshots.iter().zip([1024, 1536]) {
        let snapshot = load(std::path::Path::new(path));
        assert_eq!(snapshot.env_steps, steps, "{path}");
        assert_eq!(snapshot.action_library, last.action_library);
        let bytes = std::fs::read(path).unwrap();
        assert_ne!(bytes, previous, "{path} holds the same policy as another checkpoint of the run");
        previous = bytes;
    }
    // Saving reads the policy and nothing else: the same run without snapshots ends the same.
    let plain = dir.join("plain.safetensors");
    let again = Command::new(env!("CARGO_BIN_EXE_overtake"))
        .args([
            "train",
            "--track",
            "oval",
            "--steps",
            "2048",
            "--envs",
            "2",
            "--threads",
            "1",
            "--json",
            "--out",
        ])
        .arg(&plain)
        .output()
        .unwrap();
    assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
    assert_eq!(std::fs::read(&plain).unwrap(), std::fs::read(&out).unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn init_fine_tunes_a_checkpoint_and_names_it_in_the_summary() {
    let dir = std::env::temp_dir().join(format!("overtake-train-init-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let train = |out: &std::path::Path, extra: &[&str]| {
        let run = Command::new(env!("CARGO_BIN_EXE_overtake"))
            .args(["train", "--track", "oval", "--steps", "512", "--envs", "2", "--threads", "1", "--json"])
            .args(extra)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap();
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        serde_json::from_slice::<serde_json::Value>(&run.stdout).unwrap()
    };
    let base = dir.join("base.safetensors");
    let summary = train(&base, &[]);
    assert!(summary["init"].is_null());
    assert_eq!(summary["closeness_penalty"], 0.3);
    assert_eq!(summary["braking_starts"], 0.0);
    assert_eq!(summary["learning_rate"], 3e-4);
    assert_eq!(summary["obs_version"], 1);
    assert!(summary["shield_s"].is_null() && summary["shield_penalty"].is_null());
    let tuned = dir.join("tuned.safetensors");
    let base_arg = base.display().to_string();
    let summary = train(
        &tuned,
        &[
            "--init",
            &base_arg,
            "--learning-rate",
            "1e-4",
            "--closeness-penalty",
            "1",
            "--braking-starts",
            "0.5",
        ],
    );
    assert_eq!(summary["closeness_penalty"], 1.0);
    assert_eq!(summary["braking_starts"], 0.5);
    assert_eq!(summary["init"]["path"], base_arg.as_str());
    assert_eq!(summary["init"]["env_steps"], 512);
    assert_eq!(summary["init"]["hash"].as_str().unwrap().len(), 16);
    assert_eq!(summary["learning_rate"], 1e-4);
    let load =
        |path: &std::path::Path| Checkpoint::from_bytes_unchecked(&std::fs::read(path).unwrap()).unwrap();
    let (base, tuned_checkpoint) = (load(&base), load(&tuned));
    // The fine-tune counts its own steps, keeps the network and library, and moved the weights.
    assert_eq!(tuned_checkpoint.env_steps, 512);
    assert_eq!(tuned_checkpoint.action_library, base.action_library);
    assert_eq!(tuned_checkpoint.ppo.as_ref().unwrap().learning_rate, 1e-4);
    let params = |c: &Checkpoint| c.policy.named_params().unwrap();
    let (before, after) = (params(&base), params(&tuned_checkpoint));
    assert_eq!(before.len(), after.len());
    assert_ne!(before, after);
    // It starts from the checkpoint's weights: one update moves them far less than another
    // seed's fresh run of the same length is from them.
    let other = dir.join("other.safetensors");
    train(&other, &["--seed", "2"]);
    let distance = |x: &[overtake::rl::policy::NamedParam], y: &[overtake::rl::policy::NamedParam]| -> f32 {
        x.iter().zip(y).flat_map(|((_, _, a), (_, _, b))| a.iter().zip(b).map(|(p, q)| (p - q).abs())).sum()
    };
    let (moved, apart) = (distance(&before, &after), distance(&before, &params(&load(&other))));
    assert!(moved < 0.25 * apart, "fine-tune moved {moved}, another seed is {apart} away");
    let v2 = dir.join("v2.safetensors");
    assert_eq!(train(&v2, &["--obs-version", "2"])["obs_version"], 2);
    // Behind the training shield: its horizon (default 4 s) and penalty in the summary, and the
    // share of replaced steps in every log line.
    let shielded = dir.join("shielded.safetensors");
    let summary = train(&shielded, &["--shield-penalty", "2.5"]);
    assert_eq!((summary["shield_s"].as_f64(), summary["shield_penalty"].as_f64()), (Some(4.0), Some(2.5)));
    let log = std::fs::read_to_string(dir.join("shielded.jsonl")).unwrap();
    for line in log.lines() {
        let rate = serde_json::from_str::<serde_json::Value>(line).unwrap()["shield_rate"].as_f64();
        assert!(rate.is_some_and(|r| (0.0..=1.0).contains(&r)), "{line}");
    }
    assert_eq!(load(&v2).policy.spec(), overtake::rl::observation::RACE_SPEC_V2);
    std::fs::remove_dir_all(&dir).unwrap();
}
