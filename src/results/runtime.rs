//! The runtime figures of `overtake reproduce`: measured by the caller (natively and, when the
//! Node build is there, in Node wasm) and carried in shard 0's part.

use serde::{Deserialize, Serialize};

/// One planning cycle of one grid with one opponent ahead.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlannerTiming {
    /// The grid, e.g. `15x40` or `15x40 relative`.
    pub grid: String,
    /// Candidates per cycle.
    pub candidates: usize,
    /// Points per candidate.
    pub points: usize,
    /// Native median, µs.
    pub native_us_median: f64,
    /// Node wasm median, µs (`None`: not measured).
    pub wasm_us_median: Option<f64>,
}

/// Batch-1 policy inference at the racing sizes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolicyTiming {
    /// Native median, µs.
    pub native_us_median: f64,
    /// Node wasm median, µs (`None`: not measured).
    pub wasm_us_median: Option<f64>,
}

/// Everything timed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Runtime {
    /// Planner cycles per grid.
    pub planner: Vec<PlannerTiming>,
    /// Policy inference.
    pub policy: PolicyTiming,
    /// The Node version the wasm figures come from, or why there are none.
    pub wasm_note: String,
    /// The CPU the native figures come from (from /proc/cpuinfo when readable).
    pub cpu: String,
}
