//! How firm a count of rare events is: the Wilson score interval of a share, for the collision
//! rates of campaigns whose contacts number a handful in hundreds of scenarios.

/// The two-sided 95 % normal quantile.
const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score 95 % interval of `hits` in `trials`, in % (0–100): the true rates these
/// trials cannot tell apart at that level. Unlike the normal interval it stays inside 0–100 and
/// is not empty at 0 hits (0 in 260 still allows up to 1.46 %). `[0, 100]` without trials.
pub fn wilson_ci95_pct(hits: usize, trials: usize) -> [f64; 2] {
    if trials == 0 {
        return [0.0, 100.0];
    }
    let n = trials as f64;
    let p = hits.min(trials) as f64 / n;
    let z2 = Z95 * Z95;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = Z95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denominator;
    // At 0 or all hits the bound is exactly 0 or 100; rounding would leave it a hair inside.
    let low = if hits == 0 { 0.0 } else { 100.0 * (centre - half).max(0.0) };
    let high = if hits >= trials { 100.0 } else { 100.0 * (centre + half).min(1.0) };
    [low, high]
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn the_interval_matches_hand_computed_values() {
        // p̂ = 1/260: centre (p̂ + z²/2n)/(1 + z²/n), half-width z·√(p̂q̂/n + z²/4n²)/(1 + z²/n).
        assert!(close(wilson_ci95_pct(1, 260), [0.067_926_354_413_975, 2.146_077_027_315_339]));
        assert!(close(wilson_ci95_pct(0, 260), [0.0, 1.455_972_400_192_332]));
        assert!(close(wilson_ci95_pct(45, 2600), [1.296_023_625_319_021, 2.307_938_455_505_818]));
        assert!(close(wilson_ci95_pct(3, 100), [1.025_452_402_403_892, 8.451_936_429_052_76]));
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn the_interval_stays_within_the_percent_range() {
        let all = wilson_ci95_pct(260, 260);
        assert!((all[0] - 98.544_027_599_807_66).abs() < 1e-9 && all[1] == 100.0, "{all:?}");
        assert_eq!(wilson_ci95_pct(0, 0), [0.0, 100.0]);
        assert_eq!(wilson_ci95_pct(5, 3), wilson_ci95_pct(3, 3));
    }
}
