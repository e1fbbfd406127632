//! Who picks the ego's cost weights each planning step when the scenario's mode is
//! [`super::Mode::Rl`]: a behaviour selector that looks at the world as it stands.

use std::fmt;

use super::World;
use crate::planner::WeightSet;

/// Chooses the weight set the ego plans its next step with, from the world at the start of that
/// step (every car's new state; the plans are still the last step's).
pub trait WeightSelector: Send + Sync {
    /// The weights for the ego's plan now, and the index of the set in the selector's library.
    fn select(&self, world: &World) -> (usize, WeightSet);

    /// A short name for traces and errors (e.g. the policy file's).
    fn name(&self) -> &str;

    /// Every set the selector would take in `world`, its choice ([`WeightSelector::select`])
    /// first and the rest from the most to the least preferred (index, weights). The default
    /// knows only the choice.
    fn ranked(&self, world: &World) -> Vec<(usize, WeightSet)> {
        vec![self.select(world)]
    }
}

impl fmt::Debug for dyn WeightSelector {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "WeightSelector({})", self.name())
    }
}
