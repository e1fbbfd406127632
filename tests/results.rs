//! Results beyond one process: a plan's jobs split into shards, written as part files, read back
//! and merged give exactly the single run's outcomes and tables; merge refuses parts that do not
//! belong together, naming the file.
#![cfg(not(target_arch = "wasm32"))] // runs on worker threads

use std::collections::BTreeMap;
use std::sync::Arc;

use overtake::planner::PlannerConfig;
use overtake::results::{self, Block, Merged, Part, Plan, RL_SHIELD, Work, render};
use overtake::rl::PolicySelector;
use overtake::sim::campaign::{self, CampaignSpec};
use overtake::sim::{Mode, OpponentKind, Setup, Shard, Shield, WeightSelector};
use overtake::track::shipped;

#[path = "support/prefer_cd.rs"]
mod prefer_cd;
use prefer_cd::PreferCd;

const POLICY: &[u8] = include_bytes!("../www/policies/overtake-rl.safetensors");

fn setups() -> BTreeMap<String, Arc<Setup>> {
    let track = shipped::shipped("oval").unwrap().unwrap();
    BTreeMap::from([(
        "oval".to_owned(),
        Arc::new(Setup::new("oval", track, PlannerConfig::default()).unwrap()),
    )])
}

fn selector() -> Arc<dyn WeightSelector> {
    Arc::new(PolicySelector::from_bytes(POLICY, "shipped").unwrap())
}

/// A campaign block of 3 scenarios × (NR, CD, RL) against the reactive opponent on the oval, cut
/// to 400 m, and a block of single-car laps.
fn plan() -> Plan {
    let modes = |m: &[&str]| m.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
    Plan {
        command: "reproduce".to_owned(),
        blocks: vec![
            Block {
                name: "table1-reactive".to_owned(),
                track: "oval".to_owned(),
                work: Work::Campaign {
                    opponent: "reactive".to_owned(),
                    modes: modes(&["nr", "cd", "rl"]),
                    scenarios: 3,
                    seed: 1,
                },
            },
            Block {
                name: "table3-laps".to_owned(),
                track: "oval".to_owned(),
                work: Work::Laps { modes: modes(&["nr", "ag"]) },
            },
        ],
        inputs: BTreeMap::from([("oval".to_owned(), "shipped".to_owned())]),
        options: BTreeMap::new(),
        distance_m: Some(400.0),
        shield_s: None,
    }
}

fn part(plan: &Plan, shard: Shard, setups: &BTreeMap<String, Arc<Setup>>, threads: usize) -> Part {
    let records = results::run(plan, setups, Some(&selector()), shard, threads).unwrap();
    let part = Part::new(plan.clone(), shard, records, None, 1.0, threads);
    // Through the file format, as between machines.
    Part::from_json("part.json", &part.to_json()).unwrap()
}

#[test]
fn three_shards_merged_equal_the_single_run_bit_for_bit() {
    let setups = setups();
    let plan = plan();
    let single = results::run(&plan, &setups, Some(&selector()), Shard::ALL, 2).unwrap();
    assert_eq!(single.len(), 3 * 3 + 2);
    assert_eq!(single.iter().map(|r| r.job).collect::<Vec<_>>(), (0..11).collect::<Vec<_>>());
    let parts: Vec<(String, Part)> = [2, 0, 1]
        .iter()
        .map(|&k| (format!("p{k}.json"), part(&plan, Shard { index: k, count: 3 }, &setups, 1)))
        .collect();
    assert_eq!(parts[1].1.records.len(), 4); // jobs 0, 3, 6, 9
    let merged = results::merge(&parts).unwrap();
    let whole = Merged::single(plan.clone(), &single, None, 1.0, 2);
    assert_eq!(merged.outcomes, whole.outcomes);
    // Each NR scenario starts elsewhere (a mode can equal another: RL choosing CD throughout).
    let nr: std::collections::BTreeSet<&str> =
        merged.outcomes[0..3].iter().map(|o| o.digest.as_str()).collect();
    assert_eq!(nr.len(), 3, "every job ran its own scenario");
    // The tables, minus the wall-time line, are the same text.
    let strip = |m: &Merged| {
        render::reproduce_markdown(m)
            .lines()
            .filter(|l| !l.starts_with(render::WALL_TIME_PREFIX))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(strip(&merged), strip(&whole));
    assert!(strip(&merged).contains("| Close Driving | "));
}

#[test]
fn merged_campaign_rows_equal_overtake_campaigns() {
    let setups = setups();
    let plan = Plan { command: "campaign".to_owned(), blocks: vec![plan().blocks[0].clone()], ..plan() };
    let parts: Vec<(String, Part)> =
        (0..2).map(|k| (format!("p{k}"), part(&plan, Shard { index: k, count: 2 }, &setups, 1))).collect();
    let merged = results::merge(&parts).unwrap();
    assert!(render::is_campaign(&merged));
    let spec = CampaignSpec {
        scenarios: 3,
        seed: 1,
        opponent: OpponentKind::Reactive,
        modes: vec![Mode::Nr, Mode::Cd, Mode::Rl],
        threads: 1,
    };
    // The campaign itself, cut to the same distance through its scenarios.
    let outcomes: Vec<Vec<campaign::Outcome>> = spec
        .modes
        .iter()
        .map(|&mode| {
            (0..3)
                .map(|i| {
                    let mut sc = campaign::scenario(&setups["oval"], &spec, mode, i);
                    sc.distance_m = Some(400.0);
                    campaign::run_scenario(&setups["oval"], &sc, Some(&selector())).unwrap()
                })
                .collect()
        })
        .collect();
    let rows: Vec<campaign::Row> =
        spec.modes.iter().zip(&outcomes).map(|(m, o)| campaign::row(m, o)).collect();
    assert_eq!(render::campaign_rows(&merged, 0), rows);
    assert_eq!(rows[2].mode, "rl");
    assert_eq!(rows.iter().map(|r| r.scenarios).sum::<usize>(), 9);
}

#[test]
fn merge_refuses_parts_that_do_not_belong_together() {
    let setups = setups();
    let plan = Plan { blocks: vec![plan().blocks[1].clone()], ..plan() }; // two laps: cheap
    let p0 = part(&plan, Shard { index: 0, count: 2 }, &setups, 1);
    let p1 = part(&plan, Shard { index: 1, count: 2 }, &setups, 1);
    let named =
        |v: Vec<(&str, &Part)>| v.into_iter().map(|(n, p)| (n.to_owned(), p.clone())).collect::<Vec<_>>();

    let e = results::merge(&named(vec![("a.json", &p0)])).unwrap_err();
    assert!(e.contains("shard 1/2 is missing"), "{e}");
    let e = results::merge(&named(vec![("a.json", &p0), ("b.json", &p0)])).unwrap_err();
    assert!(e.contains("shard 0/2 is given twice (a.json and b.json)"), "{e}");
    let mut other = p1.clone();
    other.plan.inputs.insert("oval".to_owned(), "another file".to_owned());
    let e = results::merge(&named(vec![("a.json", &p0), ("c.json", &other)])).unwrap_err();
    assert!(e.contains("c.json is a part of another run than a.json"), "{e}");
    assert_eq!(results::merge(&named(vec![("a.json", &p0), ("b.json", &p1)])).unwrap().outcomes.len(), 2);

    // A part file edited to claim another shard's job is caught on load.
    let mut forged = p1.clone();
    forged.records[0].job = 0;
    let e = Part::from_json("forged.json", &forged.to_json()).unwrap_err();
    assert!(e.contains("forged.json: record for job 0, which shard 1/2 does not own"), "{e}");
    let e = Part::from_json("x.json", "{\"format\": \"something-else\"}").unwrap_err();
    assert!(e.contains("format `something-else`"), "{e}");
    let e = Part::from_json("y.json", "[1, 2").unwrap_err();
    assert!(e.starts_with("y.json: not a JSON part file"), "{e}");
}

#[test]
fn the_rl_shield_rows_run_the_policy_behind_the_plans_shield() {
    let setups = setups();
    let scenarios = 4;
    let mut plan = Plan {
        blocks: vec![Block {
            name: "table1-raceline".to_owned(),
            track: "oval".to_owned(),
            work: Work::Campaign {
                opponent: "raceline".to_owned(),
                modes: vec!["rl".to_owned(), RL_SHIELD.to_owned()],
                scenarios,
                seed: 1,
            },
        }],
        distance_m: None,
        shield_s: Some(4.0),
        ..plan()
    };
    let policy: Arc<dyn WeightSelector> = Arc::new(PreferCd);
    let records = results::run(&plan, &setups, Some(&policy), Shard::ALL, 2).unwrap();
    let spec = CampaignSpec {
        scenarios,
        seed: 1,
        opponent: OpponentKind::Raceline,
        modes: vec![Mode::Rl],
        threads: 1,
    };
    let shielded: Arc<dyn WeightSelector> = Arc::new(Shield::new(Arc::clone(&policy), 4.0).unwrap());
    for i in 0..scenarios {
        let sc = campaign::scenario(&setups["oval"], &spec, Mode::Rl, i);
        let bare = campaign::run_scenario(&setups["oval"], &sc, Some(&policy)).unwrap();
        let behind = campaign::run_scenario(&setups["oval"], &sc, Some(&shielded)).unwrap();
        assert_eq!(records[i].digest, bare.digest, "rl scenario {i}");
        assert_eq!(records[scenarios + i].digest, behind.digest, "rl-shield scenario {i}");
    }
    let merged = Merged::single(plan.clone(), &records, None, 1.0, 2);
    let rows = render::campaign_rows(&merged, 0);
    assert_eq!([rows[0].mode.as_str(), rows[1].mode.as_str()], ["rl", RL_SHIELD]);
    // CD collides with the follower; behind the shield it does not, on the same scenarios.
    assert!(rows[0].collisions > 0 && rows[1].collisions < rows[0].collisions, "{rows:?}");
    let markdown = render::reproduce_markdown(&merged);
    assert!(markdown.contains("| RL-based + 4 s lookahead shield (not the paper's) | 0.0 |"), "{markdown}");

    // A shielded row needs the plan's horizon, and the horizon must be one the shield takes.
    plan.shield_s = None;
    let e = results::run(&plan, &setups, Some(&policy), Shard::ALL, 1).unwrap_err();
    assert_eq!(e, "plan block table1-raceline: mode `rl-shield` needs the plan's shield_s");
    plan.shield_s = Some(12.0);
    let e = results::run(&plan, &setups, Some(&policy), Shard::ALL, 1).unwrap_err();
    assert_eq!(e, "plan: shield_s: shield horizon 12 s must be in (0, 10]");
}
