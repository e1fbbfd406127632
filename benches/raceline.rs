//! Minimum-curvature raceline of a synthetic ~6 km circuit (a closed radial sum of sines with
//! left and right bends, radii down to ~35 m, 12 m wide), built as CSV text in memory so the
//! bench needs no data files. Native only: criterion does not build for wasm32, where this
//! file is an empty program.

#[cfg(not(target_arch = "wasm32"))]
mod bench {
    use criterion::Criterion;
    use overtake::track::Track;
    use overtake::track::raceline::{RacelineOptions, min_curvature};

    /// Mean radius of the curve, m (gives a ~6.0 km lap).
    const MEAN_RADIUS_M: f64 = 770.0;
    /// Centreline points, about one every 5 m.
    const POINTS: usize = 1200;
    /// (amplitude relative to the mean radius, lobes, phase in rad) of each radial term.
    const TERMS: [(f64, f64, f64); 4] =
        [(0.22, 3.0, 0.0), (0.12, 5.0, 1.0), (0.06, 8.0, 2.0), (0.03, 13.0, 0.5)];

    fn circuit_csv() -> String {
        let mut text = String::from("# x_m,y_m,w_tr_right_m,w_tr_left_m\n");
        for k in 0..POINTS {
            let theta = core::f64::consts::TAU * k as f64 / POINTS as f64;
            let wobble: f64 =
                TERMS.iter().map(|(a, lobes, phase)| a * libm::sin(lobes * theta + phase)).sum();
            let r = MEAN_RADIUS_M * (1.0 + wobble);
            text.push_str(&format!("{},{},6,6\n", r * libm::cos(theta), r * libm::sin(theta)));
        }
        text
    }

    pub fn raceline(c: &mut Criterion) {
        let track = Track::parse("sum_of_sines.csv", &circuit_csv()).unwrap();
        let options = RacelineOptions::default();
        let line = min_curvature(&track, 1.2, &options).unwrap();
        let label = format!(
            "min-curvature raceline, {:.2} km circuit ({} samples, {} linearisations)",
            track.length() / 1000.0,
            line.s_m.len(),
            line.iterations
        );
        let mut group = c.benchmark_group("raceline");
        group.sample_size(10);
        group.bench_function(label, |b| b.iter(|| min_curvature(&track, 1.2, &options).unwrap()));
        group.finish();
    }
}

#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_group!(benches, bench::raceline);
#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_main!(benches);

#[cfg(target_arch = "wasm32")]
fn main() {}
