//! What one job gave, in a form that survives JSON exactly (floats round-trip bit for bit with
//! serde_json's `float_roundtrip`), so merged shards give the single run's tables.

use serde::{Deserialize, Serialize};

use crate::sim::Metrics;
use crate::sim::campaign::Outcome;

/// One job's outcome: the ego's metrics and the run's digest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The job's index in the plan's job list.
    pub job: usize,
    /// Digest of the run's state trace (16 hex digits).
    pub digest: String,
    /// Whether two cars touched.
    pub collision: bool,
    /// When, s.
    pub collision_time_s: Option<f64>,
    /// Duration of each completed overtake, s.
    pub overtake_times_s: Vec<f64>,
    /// Time to cover the scenario distance, s.
    pub lap_time_s: Option<f64>,
    /// Smallest centre distance to an opponent, m (`None`: the ego was alone; JSON has no ∞).
    pub min_gap_m: Option<f64>,
    /// Ego steps without a feasible candidate.
    pub fallback_steps: usize,
    /// Ego steps with the footprint off the track.
    pub off_track_steps: usize,
    /// Steps taken.
    pub steps: usize,
}

impl Record {
    /// The record of job `job`'s `outcome`.
    pub fn new(job: usize, outcome: &Outcome) -> Record {
        let m = &outcome.metrics;
        Record {
            job,
            digest: outcome.digest.clone(),
            collision: m.collision,
            collision_time_s: m.collision_time_s,
            overtake_times_s: m.overtake_times_s.clone(),
            lap_time_s: m.lap_time_s,
            min_gap_m: m.min_gap_m.is_finite().then_some(m.min_gap_m),
            fallback_steps: m.fallback_steps,
            off_track_steps: m.off_track_steps,
            steps: m.steps,
        }
    }

    /// The outcome again, equal to the one recorded.
    pub fn outcome(&self) -> Outcome {
        Outcome {
            digest: self.digest.clone(),
            metrics: Metrics {
                collision: self.collision,
                collision_time_s: self.collision_time_s,
                overtake_times_s: self.overtake_times_s.clone(),
                lap_time_s: self.lap_time_s,
                min_gap_m: self.min_gap_m.unwrap_or(f64::INFINITY),
                fallback_steps: self.fallback_steps,
                off_track_steps: self.off_track_steps,
                steps: self.steps,
            },
        }
    }
}
