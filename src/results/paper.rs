//! The paper's own numbers (Langmann et al., Tables I–III and the runtime section), printed
//! beside ours by `overtake reproduce`.

/// One configuration's row of the paper's Table I or II.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperRow {
    /// Mode name (`nr`, `ag`, `cd`, `rl`).
    pub mode: &'static str,
    /// Collision rate, %.
    pub collision_pct: f64,
    /// Mean time per successful overtake, s.
    pub time_s: f64,
    /// Overtakes per lap.
    pub overtakes_per_lap: f64,
}

const fn row(mode: &'static str, collision_pct: f64, time_s: f64, overtakes_per_lap: f64) -> PaperRow {
    PaperRow { mode, collision_pct, time_s, overtakes_per_lap }
}

/// Table I, Yas Marina, opponent: non-reactive raceline follower (260 scenarios).
pub const TABLE1_RACELINE: [PaperRow; 4] = [
    row("nr", 0.0, 20.7, 1.6),
    row("ag", 14.4, 11.2, 2.7),
    row("cd", 29.1, 11.8, 2.6),
    row("rl", 0.0, 12.0, 2.2),
];

/// Table I, Yas Marina, opponent: reactive NR planner.
pub const TABLE1_REACTIVE: [PaperRow; 4] = [
    row("nr", 0.0, 33.3, 0.6),
    row("ag", 3.0, 19.8, 1.0),
    row("cd", 18.5, 13.6, 1.7),
    row("rl", 0.0, 12.0, 1.5),
];

/// Table II, Monza (unseen in training), reactive opponent.
pub const TABLE2_MONZA: [PaperRow; 4] = [
    row("nr", 0.0, 22.0, 0.4),
    row("ag", 3.1, 15.9, 0.8),
    row("cd", 24.0, 11.0, 1.3),
    row("rl", 0.0, 15.9, 1.3),
];

/// Table III, single-vehicle lap times on Yas Marina, s, by mode.
pub const TABLE3_LAP_S: [(&str, f64); 4] = [("nr", 112.35), ("ag", 113.40), ("cd", 111.65), ("rl", 112.00)];

/// Mean planner cycle, ms (the paper ran on an AMD Ryzen 9 7950X).
pub const PLANNER_MEAN_MS: f64 = 102.0;
/// Mean policy inference, ms.
pub const INFERENCE_MEAN_MS: f64 = 3.031;
/// Fastest policy inference, ms.
pub const INFERENCE_MIN_MS: f64 = 1.895;

/// The paper's row of `mode` in `table`.
pub fn find(table: &[PaperRow], mode: &str) -> Option<PaperRow> {
    table.iter().copied().find(|r| r.mode == mode)
}
