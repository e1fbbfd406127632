//! A trained policy as the World's weight selector (mode `rl`): every step it observes the
//! world, scores the library's weight sets and picks the most probable one.

use super::ObsSpec;
use super::checkpoint::Checkpoint;
use super::observation::{RACE_SPECS, observe_as, race_spec};
use super::policy::argmax;
use super::race_env::Action;
use super::{Policy, RlError};
use crate::planner::WeightSet;
use crate::sim::{WeightSelector, World};

/// The greedy policy over its action library.
pub struct PolicySelector {
    policy: Policy,
    /// The layout the policy reads (its checkpoint's).
    spec: ObsSpec,
    library: Vec<Action>,
    name: String,
}

impl std::fmt::Debug for PolicySelector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PolicySelector({}, {} actions)", self.name, self.library.len())
    }
}

impl PolicySelector {
    /// The selector of a checkpoint read from `bytes` (`name` labels it in errors and traces):
    /// the observation spec must be one of this build's racing layouts ([`RACE_SPECS`]), and the
    /// stored action library must list one weight set per action.
    pub fn from_bytes(bytes: &[u8], name: &str) -> Result<PolicySelector, RlError> {
        // The action count comes from the checkpoint itself (the library is checked against
        // it below); only the observation spec must be one this build observes.
        let checkpoint = Checkpoint::from_bytes_unchecked(bytes)?;
        let actions = checkpoint.policy.actions();
        let version = checkpoint.policy.spec().version;
        let spec = race_spec(version).ok_or_else(|| RlError::Mismatch {
            field: "obs_spec.version".to_owned(),
            expected: format!("one of {:?}", RACE_SPECS.map(|s| s.version)),
            found: version.to_string(),
        })?;
        checkpoint.check(&spec, actions)?;
        let library: Vec<Action> = serde_json::from_str(&checkpoint.action_library).map_err(|e| {
            RlError::Corrupt(format!("action_library is not a list of named weight sets: {e}"))
        })?;
        if library.len() != actions {
            return Err(RlError::Mismatch {
                field: "action_library".to_owned(),
                expected: format!("{actions} weight sets (one per action)"),
                found: library.len().to_string(),
            });
        }
        for a in &library {
            WeightSet::from_array(a.weights.as_array())
                .map_err(|e| RlError::Corrupt(format!("action_library `{}`: {e}", a.name)))?;
        }
        Ok(PolicySelector { policy: checkpoint.policy, spec, library, name: name.to_owned() })
    }

    /// The library the actions index.
    pub fn library(&self) -> &[Action] {
        &self.library
    }

    /// The observation the policy reads in `world` now (its checkpoint's layout).
    pub fn observation(&self, world: &World) -> Vec<f32> {
        observe_as(world, &self.spec)
    }

    /// The greedy set for an observation of the policy's layout ([`PolicySelector::observation`]):
    /// what [`WeightSelector::select`] takes in the world it was observed in.
    pub fn choose(&self, obs: &[f32]) -> (usize, WeightSet) {
        let index = self.policy.greedy(obs).min(self.library.len() - 1);
        (index, self.library[index].weights)
    }

    /// The policy itself.
    pub fn policy(&self) -> &Policy {
        &self.policy
    }

    /// The action probabilities in `world` now (library order).
    pub fn probabilities(&self, world: &World) -> Vec<f32> {
        self.policy.probabilities(&observe_as(world, &self.spec))
    }
}

impl WeightSelector for PolicySelector {
    fn select(&self, world: &World) -> (usize, WeightSet) {
        self.choose(&observe_as(world, &self.spec))
    }

    fn name(&self) -> &str {
        &self.name
    }

    /// The greedy choice, then the other sets by falling probability (ties in library order),
    /// from one forward pass: the logits rank as the probabilities do.
    fn ranked(&self, world: &World) -> Vec<(usize, WeightSet)> {
        let logits = self.policy.logits(&observe_as(world, &self.spec));
        let first = argmax(&logits).min(self.library.len() - 1);
        let mut order: Vec<usize> = (0..self.library.len()).filter(|&i| i != first).collect();
        order.sort_by(|&a, &b| logits[b].total_cmp(&logits[a]));
        std::iter::once(first).chain(order).map(|i| (i, self.library[i].weights)).collect()
    }
}
