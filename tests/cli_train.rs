//! `overtake train` keeps its contract: the JSON summary, the checkpoint at `--out`, and with
//! `--save-every` the snapshots it names, each a checkpoint of the policy at that step.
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
