//! The shape of an observation: which parts it has and how long each is.

use serde::{Deserialize, Serialize};

/// Sizes of the parts of a flat observation `[ego | opponent | track channel-major C×K]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ObsSpec {
    /// Version of the observation's meaning (scales, order); a checkpoint records it.
    pub version: u32,
    /// Ego features.
    pub ego: usize,
    /// Opponent features (0: none).
    pub opponent: usize,
    /// Track channels C.
    pub track_channels: usize,
    /// Track points K per channel (0: no track part).
    pub track_points: usize,
}

impl ObsSpec {
    /// Length of the flat observation.
    pub fn len(&self) -> usize {
        self.ego + self.opponent + self.track_channels * self.track_points
    }

    /// Whether the observation is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
