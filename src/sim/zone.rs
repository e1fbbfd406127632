//! The interaction zone around an opponent (the paper's Fig. 3): while the ego is inside it, the
//! RL reward switches on its gap and collision terms and drops raceline tracking, and the page
//! shades it.

/// How far behind an opponent the zone starts, m (ego's arc length relative to the opponent's).
pub const ZONE_BEHIND_M: f64 = 50.0;
/// How far ahead of an opponent it ends, m: past the 15 m overtake completion, so the ego is
/// still in the zone while it pulls clear.
pub const ZONE_AHEAD_M: f64 = 20.0;

/// Whether an ego at `ego_minus_opponent_m` (s_ego − s_opp, m, wrapped into half a lap) is
/// inside the zone of that opponent. The zone spans the full track width.
pub fn in_zone(ego_minus_opponent_m: f64) -> bool {
    (-ZONE_BEHIND_M..=ZONE_AHEAD_M).contains(&ego_minus_opponent_m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn the_zone_runs_from_50_m_behind_to_20_m_ahead() {
        assert!(in_zone(-50.0) && in_zone(0.0) && in_zone(20.0));
        assert!(!in_zone(-50.01) && !in_zone(20.01));
    }
}
