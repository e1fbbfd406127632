//! The observation layout shared by an environment, its policy and its checkpoints.

use serde::{Deserialize, Serialize};

/// The flat observation layout `[ego | opponent | track]`, the track block channel-major
/// (`track_channels` rows of `track_points` samples each). Any block may be empty (size 0), and
/// the policy then skips its encoder: CartPole is `ego = 4` and nothing else.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ObsSpec {
    /// Layout version: bumped whenever the meaning of a field changes, so an old checkpoint is
    /// refused rather than silently fed different features.
    pub version: u32,
    /// Ego-state features.
    pub ego: usize,
    /// Opponent features (e.g. s_rel, n_rel, v_rel, presence).
    pub opponent: usize,
    /// Track feature channels (e.g. widths, curvature, heading change, banking, slope).
    pub track_channels: usize,
    /// Samples per track channel along the track ahead.
    pub track_points: usize,
}

impl ObsSpec {
    /// Size of the track block, `track_channels * track_points`.
    pub fn track_len(&self) -> usize {
        self.track_channels * self.track_points
    }

    /// Length of the flat observation vector.
    pub fn len(&self) -> usize {
        self.ego + self.opponent + self.track_len()
    }

    /// The observation has no features at all (never valid for a policy).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Offset of the opponent block in the flat vector.
    pub fn opponent_offset(&self) -> usize {
        self.ego
    }

    /// Offset of the track block in the flat vector.
    pub fn track_offset(&self) -> usize {
        self.ego + self.opponent
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn racing_layout_offsets() {
        let s = ObsSpec { version: 1, ego: 7, opponent: 4, track_channels: 6, track_points: 32 };
        assert_eq!((s.opponent_offset(), s.track_offset(), s.track_len(), s.len()), (7, 11, 192, 203));
    }
}
