//! `overtake distill` keeps its contract: it drives the policy behind the shield on the sets it
//! is given, reports each round's sets with their steps and interventions, keeps each earlier
//! round's student, and writes a checkpoint that loads as the same kind of policy.
#![cfg(not(target_arch = "wasm32"))] // spawns the binary: native only

use std::process::Command;

#[test]
fn distill_reports_every_set_and_writes_a_loadable_policy() {
    let dir = std::env::temp_dir().join(format!("overtake-distill-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("d.safetensors");
    let run = Command::new(env!("CARGO_BIN_EXE_overtake"))
        .args(["distill", "--track", "oval", "--opponents", "raceline,reactive", "--scenarios", "2"])
        .args(["--epochs", "2", "--rounds", "2", "--threads", "2", "--json", "--out"])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let rounds = json["rounds"].as_array().unwrap();
    assert_eq!(rounds.len(), 2);
    // The first round's student is kept beside `--out`, and drives the second round.
    let first = rounds[0]["out"].as_str().unwrap();
    assert!(first.ends_with("d-round1.safetensors"), "{first}");
    overtake::rl::PolicySelector::from_bytes(&std::fs::read(first).unwrap(), first).unwrap();
    assert!(rounds[1].get("out").is_none(), "{json}");
    let sets: Vec<&serde_json::Value> = rounds.iter().flat_map(|r| r["sets"].as_array().unwrap()).collect();
    let names: Vec<String> = sets
        .iter()
        .map(|s| format!("{} {}", s["track"].as_str().unwrap(), s["opponent"].as_str().unwrap()))
        .collect();
    assert_eq!(names, ["oval raceline", "oval reactive", "oval raceline", "oval reactive"]);
    let steps: u64 = sets.iter().map(|s| s["steps"].as_u64().unwrap()).sum();
    let interventions: u64 = sets.iter().map(|s| s["interventions"].as_u64().unwrap()).sum();
    // Two scenarios of a lap each: a few hundred planning steps per set.
    assert!(sets.iter().all(|s| s["scenarios"] == 2 && s["steps"].as_u64().unwrap() > 100), "{json}");
    assert_eq!(json["samples"].as_u64().unwrap(), steps);
    assert_eq!(json["interventions"].as_u64().unwrap(), interventions);
    let foreseen: u64 = sets.iter().map(|s| s["foreseen"].as_u64().unwrap()).sum();
    assert_eq!(json["foreseen"].as_u64().unwrap(), foreseen);
    assert!(foreseen >= interventions, "{json}");
    assert!(rounds.iter().all(|r| r["epochs"].as_array().unwrap().len() == 2), "{json}");
    assert_eq!(json["shield_s"], 4.0);
    assert_eq!(json["seed"], 11);
    let bytes = std::fs::read(&out).unwrap();
    let student = overtake::rl::PolicySelector::from_bytes(&bytes, "student").unwrap();
    assert_eq!(student.library().len(), 3);
    assert_eq!(json["hash"].as_str().unwrap().len(), 16);
    assert_ne!(json["hash"], json["policy_hash"]);
    std::fs::remove_dir_all(&dir).ok();
}
