//! Driving the policy behind the shield on campaign scenarios and recording, every step, what
//! the policy saw, what it chose and what the shield let the ego take.

use std::sync::{Arc, Mutex};

use crate::planner::WeightSet;
use crate::rl::{PolicySelector, RlError};
use crate::sim::campaign::{self, CampaignSpec};
use crate::sim::shield::choose;
use crate::sim::{Metrics, Mode, OpponentKind, Scenario, Setup, Shield, WeightSelector, World};

/// One planning step of the policy behind the shield.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// The observation the policy read (its checkpoint's layout).
    pub obs: Vec<f32>,
    /// The policy's own (greedy) choice, an index into its action library.
    pub chosen: usize,
    /// The set the shield let the ego take: `chosen` unless holding it ran into a car.
    pub shielded: usize,
    /// Per set of the library, when the world played on with the ego holding it first touched
    /// a car (s of world time; `None`: clear over the horizon). Empty when no car was near
    /// enough for the shield to look.
    pub contact_s: Vec<Option<f64>>,
}

impl Sample {
    /// Whether the shield took another set than the policy's.
    pub fn intervened(&self) -> bool {
        self.chosen != self.shielded
    }

    /// Whether the shield foresaw a contact for some set of the library here.
    pub fn foreseen(&self) -> bool {
        self.contact_s.iter().any(Option::is_some)
    }
}

/// What one set of campaign scenarios gave while recording.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SetReport {
    /// The track's id.
    pub track: String,
    /// The opponent kind's name (`raceline`, `reactive`).
    pub opponent: String,
    /// Scenarios run.
    pub scenarios: usize,
    /// Planning steps recorded.
    pub steps: usize,
    /// Steps at which the shield took another set than the policy's.
    pub interventions: usize,
    /// Steps at which holding some set of the library ran into a car within the horizon.
    pub foreseen: usize,
    /// Scenarios that ended in a contact even behind the shield.
    pub collisions: usize,
    /// Overtakes completed, summed over the scenarios.
    pub overtakes: usize,
}

/// Every recorded step, in set, scenario and step order, and a report per set.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Collected {
    /// The steps.
    pub samples: Vec<Sample>,
    /// One report per set, in the order given.
    pub sets: Vec<SetReport>,
}

/// The shielded policy of one scenario, keeping its steps.
struct Recorder {
    policy: Arc<PolicySelector>,
    shield: Arc<Shield>,
    samples: Mutex<Vec<Sample>>,
}

impl WeightSelector for Recorder {
    fn select(&self, world: &World) -> (usize, WeightSet) {
        let obs = self.policy.observation(world);
        let own = self.policy.choose(&obs);
        // Every set is played, not only up to the first clear one as the shield does: the
        // choice is the same, and the fit learns from each set that would have run into a car.
        let (choice, contact_s) = match self.shield.assess(world) {
            None => (own, Vec::new()),
            Some(assessed) => {
                let mut contact_s = vec![None; self.policy.library().len()];
                for &((index, _), t) in &assessed {
                    contact_s[index] = t;
                }
                (choose(assessed).unwrap_or(own), contact_s)
            }
        };
        let sample = Sample { obs, chosen: own.0, shielded: choice.0, contact_s };
        // A poisoned lock means a step panicked, and the scenario's result is lost with it.
        self.samples.lock().unwrap_or_else(|e| e.into_inner()).push(sample);
        choice
    }

    fn name(&self) -> &str {
        self.shield.name()
    }
}

/// Runs `scenarios` campaign scenarios (seed `seed`, mode rl) on each `(setup, opponent)` set
/// with `policy` behind a shield over `horizon_s` (s) and records every step. The result does
/// not depend on `threads`. An error names a bad horizon or a scenario that could not run.
pub fn collect(
    policy: &Arc<PolicySelector>,
    sets: &[(Arc<Setup>, OpponentKind)],
    scenarios: usize,
    seed: u64,
    horizon_s: f64,
    threads: usize,
) -> Result<Collected, RlError> {
    let mut out = Collected::default();
    for (setup, opponent) in sets {
        let spec = CampaignSpec { scenarios, seed, opponent: *opponent, modes: vec![Mode::Rl], threads };
        let jobs: Vec<Scenario> =
            (0..scenarios).map(|i| campaign::scenario(setup, &spec, Mode::Rl, i)).collect();
        let mut report = SetReport {
            track: setup.track_id.clone(),
            opponent: opponent.name().to_owned(),
            scenarios,
            steps: 0,
            interventions: 0,
            foreseen: 0,
            collisions: 0,
            overtakes: 0,
        };
        for (samples, metrics) in record(policy, setup, &jobs, horizon_s, threads)? {
            report.steps += samples.len();
            report.interventions += samples.iter().filter(|s| s.intervened()).count();
            report.foreseen += samples.iter().filter(|s| s.foreseen()).count();
            report.collisions += usize::from(metrics.collision);
            report.overtakes += metrics.overtakes();
            out.samples.extend(samples);
        }
        out.sets.push(report);
    }
    Ok(out)
}

/// Runs each of `scenarios` (mode rl) on `setup` with `policy` behind a shield over
/// `horizon_s` (s): every scenario's recorded steps and the ego's metrics, in order, whatever
/// `threads`. The run is the shielded campaign's to the bit (recording changes no choice).
pub fn record(
    policy: &Arc<PolicySelector>,
    setup: &Arc<Setup>,
    scenarios: &[Scenario],
    horizon_s: f64,
    threads: usize,
) -> Result<Vec<(Vec<Sample>, Metrics)>, RlError> {
    let inner: Arc<dyn WeightSelector> = Arc::clone(policy) as Arc<dyn WeightSelector>;
    let shield = Arc::new(Shield::new(inner, horizon_s).map_err(RlError::InvalidConfig)?);
    let runs = crate::sim::pool::map_in_order(scenarios, threads, |sc| {
        let recorder = Arc::new(Recorder {
            policy: Arc::clone(policy),
            shield: Arc::clone(&shield),
            samples: Mutex::new(Vec::new()),
        });
        let selector: Arc<dyn WeightSelector> = Arc::clone(&recorder) as Arc<dyn WeightSelector>;
        let mut world = World::for_mode(Arc::clone(setup), sc, Some(&selector))?;
        world.run();
        let samples = std::mem::take(&mut *recorder.samples.lock().unwrap_or_else(|e| e.into_inner()));
        Ok::<_, String>((samples, world.metrics))
    })
    .map_err(RlError::InvalidConfig)?;
    runs.into_iter().map(|r| r.map_err(RlError::InvalidConfig)).collect()
}
