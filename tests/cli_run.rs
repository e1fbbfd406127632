//! `overtake run` and `overtake campaign` keep their contracts: JSON fields, the link and digest,
//! the trace export, and one-line errors with exit code 2 for bad input.
#![cfg(not(target_arch = "wasm32"))] // spawns the binary: native only

use std::process::{Command, Output};

fn overtake(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_overtake"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The paper's scenario on the oval over 600 m; tests/world.rs pins its digest for the library
/// natively and in Node, so the CLI must print the same.
const OVAL_LINK: &str = "v1.t=oval;seed=1;ego=0,0,-;mode=nr;opp=reactive,60,0,-;respawn=1;dist=600";

#[test]
fn run_prints_the_contract_fields_and_the_links_digest() {
    let out = json(&overtake(&["run", "--link", OVAL_LINK, "--json"]));
    for field in ["link", "digest", "collision", "overtakes", "overtake_times_s", "lap_time_s"] {
        assert!(!out[field].is_null() || field == "lap_time_s", "{field} missing: {out}");
    }
    assert_eq!(out["link"], OVAL_LINK);
    assert_eq!(out["digest"], "921e420a142fd9e4");
    assert_eq!(
        out["overtakes"].as_u64().unwrap() as usize,
        out["overtake_times_s"].as_array().unwrap().len()
    );
    // The same scenario from flags gives the same link and digest.
    let flags = json(&overtake(&[
        "run",
        "--track",
        "oval",
        "--mode",
        "nr",
        "--opponent",
        "reactive",
        "--gap",
        "60",
        "--distance",
        "600",
        "--json",
    ]));
    assert_eq!(flags["link"], OVAL_LINK);
    assert_eq!(flags["digest"], out["digest"]);
}

#[test]
fn run_writes_the_trace_as_csv_and_json() {
    let dir = std::env::temp_dir().join(format!("overtake-trace-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, js) = (dir.join("t.csv"), dir.join("t.json"));
    for path in [&csv, &js] {
        let out = json(&overtake(&["run", "--link", OVAL_LINK, "--trace", path.to_str().unwrap(), "--json"]));
        assert!(out["steps"].as_u64().unwrap() > 10);
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), overtake::sim::trace::CSV_HEADER);
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.iter().all(|r| r.len() == 18));
    // One row per car per step, ego first, time in 0.35 s steps.
    assert_eq!(rows[0][1], "0");
    assert_eq!(rows[1][1], "1");
    let last_time: f64 = rows.last().unwrap()[0].parse().unwrap();
    assert!((last_time / 0.35 - (last_time / 0.35).round()).abs() < 1e-9);
    let parsed: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&js).unwrap()).unwrap();
    let array = parsed.as_array().unwrap();
    assert_eq!(array.len(), rows.len());
    for field in ["time_s", "car", "s", "n", "x", "y", "heading", "v", "a", "mode", "terms", "total"] {
        assert!(!array[0][field].is_null(), "{field} missing");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn campaign_prints_rows_with_the_contract_fields() {
    let out = json(&overtake(&[
        "campaign",
        "--track",
        "oval",
        "--opponent",
        "reactive",
        "--modes",
        "nr,cd",
        "--scenarios",
        "2",
        "--threads",
        "2",
        "--json",
    ]));
    let rows = out["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for (row, mode) in rows.iter().zip(["nr", "cd"]) {
        assert_eq!(row["mode"], mode);
        assert_eq!(row["scenarios"], 2);
        for field in ["collision_rate", "overtakes_per_lap", "fallback_steps"] {
            assert!(row[field].is_number(), "{field}: {row}");
        }
        assert!(row.get("mean_overtake_time_s").is_some());
        // The Wilson interval of 0, 1 or 2 contacts in 2 scenarios brackets the share.
        let ci: Vec<f64> =
            row["collision_ci95_pct"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let rate = row["collision_rate"].as_f64().unwrap();
        assert!(ci.len() == 2 && ci[0] <= rate && rate <= ci[1] && ci[1] - ci[0] > 50.0, "{row}");
    }
    assert_eq!(out["scales"], overtake::planner::CostScales::default().to_text());
    let table = overtake(&[
        "campaign",
        "--track",
        "oval",
        "--opponent",
        "raceline",
        "--modes",
        "nr",
        "--scenarios",
        "1",
    ]);
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.contains("| Nominal Racing |") && text.contains("Non-reactive"), "{text}");
}

/// `campaign --json` on the oval against the reactive car in mode ag, with `extra` options.
fn ag_campaign(scenarios: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "campaign",
        "--track",
        "oval",
        "--opponent",
        "reactive",
        "--modes",
        "ag",
        "--scenarios",
        scenarios,
    ];
    args.extend(extra);
    args.push("--json");
    json(&overtake(&args))
}

/// `--scales` reaches the planner of every car: the JSON names the scalings used, and a huge
/// raceline factor changes the run (the ego holds the raceline instead of pulling out).
#[test]
fn campaign_scales_are_used_and_reported() {
    let (plain, scaled) =
        (ag_campaign("1", &[]), ag_campaign("1", &["--scales", "raceline=1000, pinch=1.5"]));
    let text = scaled["scales"].as_str().unwrap();
    assert!(text.contains(",raceline=1000,pinch=1.5"), "{text}");
    let expected =
        overtake::planner::CostScales::default().with_overrides("raceline=1000,pinch=1.5").unwrap();
    assert_eq!(text, expected.to_text());
    assert_ne!(plain["rows"], scaled["rows"], "the scalings changed nothing: {plain} / {scaled}");
}

/// `--prediction` reaches the ego: the JSON names it, and against a reactive car the run changes;
/// the default is reported as `response`, and is the same run as asking for it.
#[test]
fn campaign_prediction_is_used_and_reported() {
    let (plain, last) = (ag_campaign("2", &[]), ag_campaign("2", &["--prediction", "last-plan"]));
    assert_eq!(plain["prediction"], "response");
    assert_eq!(last["prediction"], "last-plan");
    assert_eq!(ag_campaign("2", &["--prediction", "response"])["rows"], plain["rows"]);
    assert_ne!(plain["rows"], last["rows"], "the prediction changed nothing: {plain} / {last}");
    assert_eq!(ag_campaign("2", &["--prediction", "current-plan"])["prediction"], "current-plan");
}

#[test]
fn bad_input_exits_2_with_a_message_naming_it() {
    for (args, needle) in [
        (vec!["run", "--link", "v9.t=oval"], "link version `v9`"),
        (vec!["run", "--link", "v1.t=oval;seed=x;ego=0,0,-;mode=nr;opp=-;respawn=1;dist=-"], "`seed`"),
        (vec!["run", "--link", OVAL_LINK, "--mode", "cd"], "--mode cannot change a --link"),
        (vec!["run", "--track", "oval", "--gap", "5000"], "opponents[0].gap_m is 5000"),
        (vec!["run", "--track", "oval", "--offset", "40"], "opponents[0].n_m is 40"),
        (vec!["run", "--track", "oval", "--opponent", "ghost"], "--opponent `ghost`"),
        (vec!["run", "--track", "nowhere"], "neither a file nor a shipped track"),
        (vec!["run", "--scenario", "/nonexistent/s.json"], "cannot read the file"),
        (vec!["run"], "give --link TEXT, --scenario FILE or --track"),
        (vec!["campaign", "--track", "oval", "--opponent", "reactive", "--modes", "nr,xx"], "`xx`"),
        (
            vec![
                "campaign",
                "--track",
                "oval",
                "--opponent",
                "reactive",
                "--modes",
                "nr",
                "--scenarios",
                "0",
            ],
            "--scenarios 0",
        ),
        (vec!["campaign", "--track", "oval", "--modes", "nr"], "--opponent raceline|reactive is required"),
    ] {
        let out = overtake(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle) && err.lines().count() == 1, "{args:?}: {err}");
    }
}

#[test]
fn mode_rl_runs_the_shipped_policy_or_a_given_one_and_refuses_bad_files() {
    let link = OVAL_LINK.replace("mode=nr", "mode=rl");
    let shipped = json(&overtake(&["run", "--link", &link, "--json"]));
    let again = json(&overtake(&[
        "run",
        "--link",
        &link,
        "--policy",
        "www/policies/overtake-rl.safetensors",
        "--json",
    ]));
    assert_eq!(shipped["digest"], again["digest"], "the built-in policy is the shipped file");
    assert_eq!(shipped["link"], link.as_str());
    let bad = overtake(&["run", "--link", &link, "--policy", "Cargo.toml"]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("--policy Cargo.toml: corrupt checkpoint"), "{err}");
    // A page address names the shipped policy it ran with; `--policy` still wins.
    let careful_file = "www/policies/overtake-rl-careful.safetensors";
    let careful = json(&overtake(&["run", "--link", &format!("#{link}&follow=1&policy=careful"), "--json"]));
    let careful_file_run = json(&overtake(&["run", "--link", &link, "--policy", careful_file, "--json"]));
    assert_eq!(careful["digest"], careful_file_run["digest"]);
    assert_ne!(careful["digest"], shipped["digest"], "the two policies race the oval alike");
    let named = json(&overtake(&["run", "--link", &format!("{link}&policy=shipped"), "--json"]));
    assert_eq!(named["digest"], shipped["digest"]);
    let explicit = json(&overtake(&[
        "run",
        "--link",
        &format!("{link}&policy=careful"),
        "--policy",
        "www/policies/overtake-rl.safetensors",
        "--json",
    ]));
    assert_eq!(explicit["digest"], shipped["digest"]);
    let local = overtake(&["run", "--link", &format!("{link}&policy=local")]);
    assert_eq!(local.status.code(), Some(2));
    let err = String::from_utf8_lossy(&local.stderr);
    assert!(err.contains("`policy=local` is not a shipped policy (known: shipped, careful)"), "{err}");
    let stray = overtake(&["run", "--link", OVAL_LINK, "--policy", "Cargo.toml"]);
    assert!(String::from_utf8_lossy(&stray.stderr).contains("only with mode rl"));
    let rows = json(&overtake(&[
        "campaign",
        "--track",
        "oval",
        "--opponent",
        "reactive",
        "--modes",
        "nr,rl",
        "--scenarios",
        "2",
        "--json",
    ]));
    let modes: Vec<&str> =
        rows["rows"].as_array().unwrap().iter().map(|r| r["mode"].as_str().unwrap()).collect();
    assert_eq!(modes, ["nr", "rl"]);
}

#[test]
fn a_page_address_names_the_shield_it_raced_behind_and_a_bad_one_is_refused() {
    let link = OVAL_LINK.replace("mode=nr", "mode=rl");
    let flag = json(&overtake(&["run", "--link", &link, "--shield", "4", "--json"]));
    let option = json(&overtake(&["run", "--link", &format!("#{link}&follow=1&shield=4"), "--json"]));
    assert_eq!(flag["digest"], option["digest"], "the page option and the flag are one shield");
    let longer = json(&overtake(&["run", "--link", &format!("{link}&shield=4"), "--shield", "6", "--json"]));
    let six = json(&overtake(&["run", "--link", &link, "--shield", "6", "--json"]));
    assert_eq!(longer["digest"], six["digest"], "--shield wins over the address");
    let bad = overtake(&["run", "--link", &format!("{link}&shield=x")]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("--link: option shield `x` must be a number of seconds"), "{err}");
    let stray = overtake(&["run", "--link", OVAL_LINK, "--shield", "4"]);
    assert!(String::from_utf8_lossy(&stray.stderr).contains("--shield is used only with mode rl"));
}
