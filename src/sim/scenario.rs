//! A scenario as a value: which track, where the cars start, how they drive, how long it lasts.
//! Saved as JSON (`serde`) or as a compact link (see [`super::link`]); the same scenario and seed
//! give the same run everywhere.

use serde::{Deserialize, Serialize};

use crate::planner::WeightSet;

/// Most opponents a scenario may start with.
pub const MAX_OPPONENTS: usize = 4;
/// Largest |start gap| of an opponent ahead of the ego, m.
pub const MAX_GAP_M: f64 = 2000.0;
/// Smallest start gap, m: more than a car length, so no scenario starts in a collision.
pub const MIN_GAP_M: f64 = 6.0;
/// Largest |lateral offset| at a start, m (the track's own room is checked when the world is
/// built).
pub const MAX_OFFSET_M: f64 = 30.0;
/// Largest start speed, m/s.
pub const MAX_SPEED_MPS: f64 = 100.0;
/// Shortest and longest scenario distance, m.
pub const DISTANCE_RANGE_M: (f64, f64) = (100.0, 100_000.0);
/// Largest start arc length, m.
pub const MAX_START_S_M: f64 = 100_000.0;

/// How an opponent drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OpponentKind {
    /// Non-reactive: the NR planner alone, following the raceline and its speed profile; it
    /// ignores the ego.
    Raceline,
    /// Reactive: the NR planner, with the ego as its opponent.
    Reactive,
}

impl OpponentKind {
    /// The CLI and link name.
    pub fn name(self) -> &'static str {
        match self {
            OpponentKind::Raceline => "raceline",
            OpponentKind::Reactive => "reactive",
        }
    }

    /// The kind named `name` (`raceline` or `reactive`).
    pub fn from_name(name: &str) -> Option<OpponentKind> {
        match name {
            "raceline" => Some(OpponentKind::Raceline),
            "reactive" => Some(OpponentKind::Reactive),
            _ => None,
        }
    }
}

/// How the ego chooses its cost weights.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Nominal Racing, all the time.
    Nr,
    /// Aggressive.
    Ag,
    /// Close Driving.
    Cd,
    /// A user-given weight set.
    Custom(WeightSet),
    /// The RL behaviour selector picks a set from its library every step (the World needs a
    /// [`super::WeightSelector`]; until it has chosen, the ego plans with NR's weights).
    Rl,
}

impl Mode {
    /// The weights the planner uses in this mode.
    pub fn weights(&self) -> WeightSet {
        match self {
            Mode::Nr => WeightSet::NR,
            Mode::Ag => WeightSet::AG,
            Mode::Cd => WeightSet::CD,
            Mode::Custom(w) => *w,
            Mode::Rl => WeightSet::NR,
        }
    }

    /// Short name: `nr`, `ag`, `cd`, `custom` or `rl`.
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Nr => "nr",
            Mode::Ag => "ag",
            Mode::Cd => "cd",
            Mode::Custom(_) => "custom",
            Mode::Rl => "rl",
        }
    }

    /// The mode named `name` (`nr`, `ag`, `cd`, `rl`); custom sets have no name.
    pub fn preset(name: &str) -> Option<Mode> {
        match name {
            "rl" => Some(Mode::Rl),
            "nr" => Some(Mode::Nr),
            "ag" => Some(Mode::Ag),
            "cd" => Some(Mode::Cd),
            _ => None,
        }
    }
}

/// Where and how fast the ego starts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EgoStart {
    /// Arc length along the reference line, m.
    pub s_m: f64,
    /// Lateral offset from the raceline, m (positive left).
    pub n_m: f64,
    /// Start speed, m/s; `None`: the raceline's target speed there.
    pub v_mps: Option<f64>,
}

/// One opponent at the start.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OpponentStart {
    /// How it drives.
    pub kind: OpponentKind,
    /// Arc-length gap ahead of the ego, m.
    pub gap_m: f64,
    /// Lateral offset from the raceline, m.
    pub n_m: f64,
    /// Start speed, m/s; `None`: its own raceline speed there.
    pub v_mps: Option<f64>,
}

/// A complete, replayable scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Track id: a shipped track (`yas_marina`, `monza`, …) or the name of a loaded track.
    pub track: String,
    /// Seed of every random draw in the run (e.g. where respawned opponents appear).
    pub seed: u64,
    /// The ego's start.
    pub ego: EgoStart,
    /// The ego's weight selection.
    pub mode: Mode,
    /// The opponents at the start.
    pub opponents: Vec<OpponentStart>,
    /// Spawn a new opponent ahead once the ego is more than 100 m ahead of the current one.
    pub respawn: bool,
    /// Distance the ego drives, m; `None`: one lap.
    pub distance_m: Option<f64>,
}

impl Scenario {
    /// The paper's qualitative scenario on `track`: ego at s = 0, one opponent of `kind` 60 m
    /// ahead on the raceline, NR, respawn on, one lap.
    pub fn paper(track: &str, kind: OpponentKind, mode: Mode) -> Scenario {
        Scenario {
            track: track.to_owned(),
            seed: 1,
            ego: EgoStart { s_m: 0.0, n_m: 0.0, v_mps: None },
            mode,
            opponents: vec![OpponentStart { kind, gap_m: 60.0, n_m: 0.0, v_mps: None }],
            respawn: true,
            distance_m: None,
        }
    }

    /// Checks every value against its range (track-independent ranges; the world checks the
    /// track's own room); the error names the field and the value.
    pub fn validate(&self) -> Result<(), String> {
        if self.track.is_empty()
            || self.track.len() > 64
            || !self.track.chars().all(|c| c.is_ascii_alphanumeric() || "_-".contains(c))
        {
            return Err(format!("track `{}` must be 1-64 letters, digits, `_` or `-`", self.track));
        }
        in_range("ego.s_m", self.ego.s_m, 0.0, MAX_START_S_M)?;
        in_range("ego.n_m", self.ego.n_m, -MAX_OFFSET_M, MAX_OFFSET_M)?;
        if let Some(v) = self.ego.v_mps {
            in_range("ego.v_mps", v, 0.0, MAX_SPEED_MPS)?;
        }
        if self.opponents.len() > MAX_OPPONENTS {
            return Err(format!("opponents: {} given, at most {MAX_OPPONENTS}", self.opponents.len()));
        }
        for (i, o) in self.opponents.iter().enumerate() {
            in_range(&format!("opponents[{i}].gap_m"), o.gap_m, MIN_GAP_M, MAX_GAP_M)?;
            in_range(&format!("opponents[{i}].n_m"), o.n_m, -MAX_OFFSET_M, MAX_OFFSET_M)?;
            if let Some(v) = o.v_mps {
                in_range(&format!("opponents[{i}].v_mps"), v, 0.0, MAX_SPEED_MPS)?;
            }
        }
        if let Some(d) = self.distance_m {
            in_range("distance_m", d, DISTANCE_RANGE_M.0, DISTANCE_RANGE_M.1)?;
        }
        if let Mode::Custom(w) = &self.mode {
            WeightSet::from_array(w.as_array()).map_err(|e| format!("mode custom: {e}"))?;
        }
        Ok(())
    }
}

/// `value` must be finite and within `lo..=hi`.
fn in_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), String> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(format!("{field} is {value}, must be within {lo}..={hi}"))
    }
}
