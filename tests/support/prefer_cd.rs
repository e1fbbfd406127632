//! A selector for shield tests: it always takes CD and ranks NR next, so on the shipped oval it
//! runs into the raceline follower and the shield has a choice to overrule. Included with
//! `#[path = "support/prefer_cd.rs"] mod prefer_cd;` by the test files that use it.

use overtake::planner::WeightSet;
use overtake::sim::{WeightSelector, World};

/// Takes CD, ranks NR next.
pub struct PreferCd;

impl WeightSelector for PreferCd {
    fn select(&self, _world: &World) -> (usize, WeightSet) {
        (0, WeightSet::CD)
    }

    fn name(&self) -> &str {
        "prefer-cd"
    }

    fn ranked(&self, _world: &World) -> Vec<(usize, WeightSet)> {
        vec![(0, WeightSet::CD), (1, WeightSet::NR)]
    }
}
