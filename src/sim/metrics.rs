//! The paper's per-scenario metrics of the ego.

/// What one scenario measured for the ego.
#[derive(Clone, Debug, PartialEq)]
pub struct Metrics {
    /// Whether two cars touched (the scenario then ended).
    pub collision: bool,
    /// When, s.
    pub collision_time_s: Option<f64>,
    /// Duration of each completed overtake, s: from the scenario start (or the opponent's spawn)
    /// until the ego is 15 m ahead.
    pub overtake_times_s: Vec<f64>,
    /// Time to cover the scenario distance (one lap by default), s; `None` if not covered.
    pub lap_time_s: Option<f64>,
    /// Smallest centre distance between the ego and any opponent, m (infinite with none).
    pub min_gap_m: f64,
    /// Steps whose ego plan had no feasible candidate.
    pub fallback_steps: usize,
    /// Steps during which the ego's footprint left the track.
    pub off_track_steps: usize,
    /// Steps taken.
    pub steps: usize,
}

impl Default for Metrics {
    fn default() -> Metrics {
        Metrics {
            collision: false,
            collision_time_s: None,
            overtake_times_s: Vec::new(),
            lap_time_s: None,
            min_gap_m: f64::INFINITY,
            fallback_steps: 0,
            off_track_steps: 0,
            steps: 0,
        }
    }
}

impl Metrics {
    /// Overtakes completed.
    pub fn overtakes(&self) -> usize {
        self.overtake_times_s.len()
    }
}
