//! Choosing among trained policies without looking at the evaluation circuits: the RL rows of
//! campaigns on the project's own training tracks, scored by their mean collision rate.
//!
//! The final iterate of a PPO run is one draw from a noisy trajectory (README, training: five
//! seeds of one command collide in 1.5–23.1 % of one evaluation set), so `overtake select`
//! compares the snapshots of `train --save-every` and other runs on these sets instead of on
//! Yas Marina and Monza, which stay unseen.

use crate::sim::campaign::Row;
use crate::sim::scenario::OpponentKind;

/// One validation set: RL campaigns on a shipped training track against one opponent kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ValidationSet {
    /// Shipped track id.
    pub track: &'static str,
    /// How the opponent drives.
    pub opponent: OpponentKind,
}

/// The sets `overtake select` runs: Braking Park against both opponent kinds (its chicanes
/// after long straights are where policies collide most) and Training Park against the
/// raceline follower. The ovals are left out: no policy collides there often enough to rank.
pub const VALIDATION_SETS: [ValidationSet; 3] = [
    ValidationSet { track: "braking_park", opponent: OpponentKind::Raceline },
    ValidationSet { track: "braking_park", opponent: OpponentKind::Reactive },
    ValidationSet { track: "training_park", opponent: OpponentKind::Raceline },
];

/// A policy's result over the validation sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Score {
    /// Mean over the sets of the collision rate, % (0–100).
    pub mean_collision_pct: f64,
    /// Mean over the sets that had an overtake of the mean overtake time, s (`None` if none had).
    pub mean_overtake_time_s: Option<f64>,
}

/// The score of one policy's rows, one per validation set.
pub fn score(rows: &[Row]) -> Score {
    let collisions: Vec<f64> = rows.iter().map(|r| r.collision_rate).collect();
    let times: Vec<f64> = rows.iter().filter_map(|r| r.mean_overtake_time_s).collect();
    Score { mean_collision_pct: mean(&collisions).unwrap_or(0.0), mean_overtake_time_s: mean(&times) }
}

/// The index of the best score: the fewest collisions, then the shortest overtakes (a policy
/// that never overtook ranks after every one that did), then the first given.
pub fn best(scores: &[Score]) -> Option<usize> {
    let time_key = |s: &Score| s.mean_overtake_time_s.unwrap_or(f64::INFINITY);
    (0..scores.len()).min_by(|&a, &b| {
        let (sa, sb) = (&scores[a], &scores[b]);
        sa.mean_collision_pct.total_cmp(&sb.mean_collision_pct).then(time_key(sa).total_cmp(&time_key(sb)))
    })
}

/// A policy's mean overtake time as a multiple of a baseline's on the same sets: the mean, over
/// the sets where both overtook, of the ratio of their mean overtake times (`None` if there is
/// no such set). `rows` and `baseline` hold one row per set, in the same order.
pub fn time_ratio(rows: &[Row], baseline: &[Row]) -> Option<f64> {
    let ratios: Vec<f64> = rows
        .iter()
        .zip(baseline)
        .filter_map(|(r, b)| Some(r.mean_overtake_time_s? / b.mean_overtake_time_s?))
        .collect();
    mean(&ratios)
}

/// The mean of `x`, `None` if it is empty.
fn mean(x: &[f64]) -> Option<f64> {
    (!x.is_empty()).then(|| x.iter().sum::<f64>() / x.len() as f64)
}

/// As [`best`], among the policies whose time ratio (see [`time_ratio`]) is at most
/// `max_ratio`; `None` if none is (a policy without a ratio never is).
pub fn best_within(scores: &[Score], ratios: &[Option<f64>], max_ratio: f64) -> Option<usize> {
    let within: Vec<usize> = (0..scores.len())
        .filter(|&i| ratios.get(i).copied().flatten().is_some_and(|r| r <= max_ratio))
        .collect();
    let picked: Vec<Score> = within.iter().map(|&i| scores[i]).collect();
    best(&picked).map(|k| within[k])
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn row(collision_rate: f64, time: Option<f64>) -> Row {
        Row {
            mode: "rl".to_owned(),
            scenarios: 100,
            collisions: collision_rate as usize,
            collision_rate,
            collision_ci95_pct: [0.0, 100.0],
            mean_overtake_time_s: time,
            overtakes_per_lap: 1.0,
            overtakes: 100,
            fallback_steps: 0,
            off_track_steps: 0,
            mean_lap_time_s: Some(150.0),
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_score_averages_the_sets_and_skips_sets_without_an_overtake_in_the_time() {
        let s = score(&[row(4.0, Some(50.0)), row(3.0, Some(24.0)), row(8.0, None)]);
        assert_eq!(s.mean_collision_pct, 5.0);
        assert_eq!(s.mean_overtake_time_s, Some(37.0));
        assert_eq!(score(&[row(1.0, None)]).mean_overtake_time_s, None);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn the_best_collides_least_then_overtakes_fastest_then_comes_first() {
        let s = |c, t| Score { mean_collision_pct: c, mean_overtake_time_s: t };
        assert_eq!(best(&[s(5.3, Some(40.0)), s(4.7, Some(45.0)), s(11.0, Some(30.0))]), Some(1));
        assert_eq!(best(&[s(4.7, Some(45.0)), s(4.7, Some(41.0))]), Some(1));
        assert_eq!(best(&[s(4.7, None), s(4.7, Some(90.0))]), Some(1));
        assert_eq!(best(&[s(4.7, Some(41.0)), s(4.7, Some(41.0))]), Some(0));
        assert_eq!(best(&[]), None);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_time_ratio_averages_the_sets_where_both_overtook() {
        let nr = [row(0.0, Some(80.0)), row(0.0, Some(50.0)), row(0.0, None)];
        let rl = [row(4.0, Some(40.0)), row(3.0, Some(40.0)), row(8.0, Some(30.0))];
        assert_eq!(time_ratio(&rl, &nr), Some((0.5 + 0.8) / 2.0));
        assert_eq!(time_ratio(&[row(1.0, None)], &[row(0.0, Some(50.0))]), None);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn the_best_within_a_time_bound_collides_least_among_the_fast_enough() {
        let s = |c| Score { mean_collision_pct: c, mean_overtake_time_s: Some(40.0) };
        let scores = [s(1.0), s(3.0), s(4.0), s(2.0)];
        let ratios = [Some(0.9), Some(0.7), Some(0.6), None];
        assert_eq!(best_within(&scores, &ratios, 0.75), Some(1));
        assert_eq!(best_within(&scores, &ratios, 0.6), Some(2));
        assert_eq!(best_within(&scores, &ratios, 1.0), Some(0));
        assert_eq!(best_within(&scores, &ratios, 0.5), None);
    }
}
