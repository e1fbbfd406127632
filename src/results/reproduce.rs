//! The plan of `overtake reproduce`: the paper's Tables I–III and a generalisation sweep.

use std::collections::BTreeMap;

use super::{Block, Plan, RL_SHIELD, Work};

/// Scenarios per configuration in each table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReproduceCounts {
    /// Table I (Yas Marina, both opponent kinds).
    pub table1: usize,
    /// Table II (Monza, reactive opponent).
    pub table2: usize,
    /// The generalisation sweep, per circuit.
    pub generalisation: usize,
}

impl ReproduceCounts {
    /// The paper's 260 scenarios for Tables I and II; 30 per circuit for the sweep (25 circuits
    /// × 2 modes × 30 is about as much work again as Table I).
    pub const FULL: ReproduceCounts = ReproduceCounts { table1: 260, table2: 260, generalisation: 30 };
    /// `--quick`: a few minutes on two cores.
    pub const QUICK: ReproduceCounts = ReproduceCounts { table1: 20, table2: 10, generalisation: 3 };

    /// The same count everywhere (`--scenarios N`).
    pub fn all(n: usize) -> ReproduceCounts {
        ReproduceCounts { table1: n, table2: n, generalisation: n }
    }
}

/// The modes of Tables I–III, in the paper's row order.
pub const TABLE_MODES: [&str; 4] = ["nr", "ag", "cd", "rl"];
/// The modes compared on every circuit.
pub const GENERALISATION_MODES: [&str; 2] = ["nr", "rl"];
/// Seed of the scenario draws (as `overtake campaign`'s default).
pub const REPRODUCE_SEED: u64 = 1;

/// The reproduce plan: Table I on track `yas` against both opponent kinds, Table II on `monza`
/// against the reactive one and, beyond the paper, against the follower, Table III's single-car
/// laps on `yas`, and NR vs RL against the reactive opponent on every track of `circuits`.
/// `inputs` identify the files, `options` the output options; `distance_m` shortens every run
/// (smoke tests). With `shield_s`, the campaign tables (not the laps or the sweep) get an
/// [`RL_SHIELD`] row: the policy behind the lookahead shield over that many seconds.
#[allow(clippy::too_many_arguments)] // each is one input of the CLI's; a struct would only rename them
pub fn reproduce_plan(
    yas: &str,
    monza: &str,
    circuits: &[String],
    counts: ReproduceCounts,
    inputs: BTreeMap<String, String>,
    options: BTreeMap<String, String>,
    distance_m: Option<f64>,
    shield_s: Option<f64>,
) -> Plan {
    let modes = |list: &[&str]| list.iter().map(|m| (*m).to_owned()).collect::<Vec<_>>();
    let campaign = |opponent: &str, list: &[&str], scenarios| Work::Campaign {
        opponent: opponent.to_owned(),
        modes: modes(list),
        scenarios,
        seed: REPRODUCE_SEED,
    };
    let mut table_modes = TABLE_MODES.to_vec();
    if shield_s.is_some() {
        table_modes.push(RL_SHIELD);
    }
    let mut blocks = vec![
        Block {
            name: "table1-raceline".to_owned(),
            track: yas.to_owned(),
            work: campaign("raceline", &table_modes, counts.table1),
        },
        Block {
            name: "table1-reactive".to_owned(),
            track: yas.to_owned(),
            work: campaign("reactive", &table_modes, counts.table1),
        },
        Block {
            name: "table2-monza".to_owned(),
            track: monza.to_owned(),
            work: campaign("reactive", &table_modes, counts.table2),
        },
        // Not in the paper, but in the RL issue's targets (both opponent kinds on both circuits).
        Block {
            name: "table2-monza-raceline".to_owned(),
            track: monza.to_owned(),
            work: campaign("raceline", &table_modes, counts.table2),
        },
        Block {
            name: "table3-laps".to_owned(),
            track: yas.to_owned(),
            work: Work::Laps { modes: modes(&TABLE_MODES) },
        },
    ];
    blocks.extend(circuits.iter().map(|c| Block {
        name: format!("generalisation-{c}"),
        track: c.clone(),
        work: campaign("reactive", &GENERALISATION_MODES, counts.generalisation),
    }));
    Plan { command: "reproduce".to_owned(), blocks, inputs, options, distance_m, shield_s }
}
