//! `overtake select` keeps its contract: one entry per policy with its RL rows on the
//! validation sets, and `selected` the policy with the lowest mean collision rate.
#![cfg(not(target_arch = "wasm32"))] // spawns the binary: native only

use std::process::Command;

#[test]
fn select_scores_each_policy_on_every_validation_set_and_names_the_least_colliding() {
    // The shipped policy twice: equal scores, so the tie goes to the first entry, and the two
    // entries must agree exactly (the campaigns are deterministic).
    let shipped = "www/policies/overtake-rl.safetensors";
    let out = Command::new(env!("CARGO_BIN_EXE_overtake"))
        .args(["select", "--policies", &format!("{shipped},./{shipped}"), "--scenarios", "3"])
        .args(["--threads", "2", "--json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let sets: Vec<String> = json["sets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| format!("{} {}", s["track"].as_str().unwrap(), s["opponent"].as_str().unwrap()))
        .collect();
    assert_eq!(sets, ["braking_park raceline", "braking_park reactive", "training_park raceline"]);
    let policies = json["policies"].as_array().unwrap();
    assert_eq!(policies.len(), 2);
    for entry in policies {
        let rows = entry["rows"].as_array().unwrap();
        assert_eq!(rows.len(), 3);
        assert!(rows.iter().all(|r| r["mode"] == "rl" && r["scenarios"] == 3));
        let mean = rows.iter().map(|r| r["collision_rate"].as_f64().unwrap()).sum::<f64>() / 3.0;
        assert!((entry["mean_collision_pct"].as_f64().unwrap() - mean).abs() < 1e-9, "{entry}");
    }
    assert_eq!(policies[0]["rows"], policies[1]["rows"]);
    assert_eq!(policies[0]["hash"], policies[1]["hash"]);
    assert_eq!(json["selected"], shipped);
    assert_eq!(json["prediction"], "response");
}

/// `--prediction` reaches the validation campaigns: the JSON names it and the rows change.
#[test]
fn select_uses_the_prediction_it_is_given() {
    let shipped = "www/policies/overtake-rl.safetensors";
    let select = |prediction: &str| -> serde_json::Value {
        let out = Command::new(env!("CARGO_BIN_EXE_overtake"))
            .args(["select", "--policies", shipped, "--scenarios", "4", "--threads", "2", "--json"])
            .args(["--prediction", prediction])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let (last, current) = (select("last-plan"), select("current-plan"));
    assert_eq!(last["prediction"], "last-plan");
    assert_eq!(current["prediction"], "current-plan");
    assert_ne!(last["policies"][0]["rows"], current["policies"][0]["rows"], "{last} / {current}");
}

#[test]
fn a_time_bound_runs_nr_as_the_baseline_and_leaves_out_the_slower_policies() {
    let shipped = "www/policies/overtake-rl.safetensors";
    let select = |bound: f64| -> serde_json::Value {
        let out = Command::new(env!("CARGO_BIN_EXE_overtake"))
            .args(["select", "--policies", shipped, "--scenarios", "4", "--threads", "2", "--json"])
            .args(["--max-time-ratio", &bound.to_string()])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let json = select(100.0);
    let baseline = json["baseline"]["rows"].as_array().unwrap();
    assert_eq!(baseline.len(), 3);
    assert!(baseline.iter().all(|r| r["mode"] == "nr" && r["scenarios"] == 4));
    let entry = &json["policies"][0];
    let time = |r: &serde_json::Value| r["mean_overtake_time_s"].as_f64();
    let per_set: Vec<f64> = entry["rows"]
        .as_array()
        .unwrap()
        .iter()
        .zip(baseline)
        .filter_map(|(rl, nr)| Some(time(rl)? / time(nr)?))
        .collect();
    assert!(!per_set.is_empty(), "no set with overtakes in both rows: {json}");
    let ratio = entry["time_ratio"].as_f64().unwrap();
    assert!((ratio - per_set.iter().sum::<f64>() / per_set.len() as f64).abs() < 1e-12, "{json}");
    assert_eq!(json["selected"], shipped);
    assert_eq!(json["max_time_ratio"], 100.0);
    // Just under its own ratio, the only policy is too slow, so none is selected.
    let json = select(ratio * 0.99);
    assert!(json["selected"].is_null(), "{json}");
    assert_eq!(json["policies"][0]["time_ratio"].as_f64(), Some(ratio));
}
