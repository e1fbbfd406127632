//! Speed profile on a 5 km line at 2 m spacing and Frenet projection, on a synthetic circuit
//! (the reference data is not part of the project). Native only.

#[cfg(not(target_arch = "wasm32"))]
mod bench {
    use std::hint::black_box;

    use criterion::Criterion;
    use overtake::geometry::Frenet;
    use overtake::track::Track;
    use overtake::track::speed_profile;
    use overtake::vehicle::Vehicle;

    /// A closed 5 km curve with varied curvature: radius 795 m modulated by three harmonics.
    pub fn circuit() -> Track {
        let mut csv = String::from("# x_m,y_m,w_tr_right_m,w_tr_left_m\n");
        let n = 1000;
        for k in 0..n {
            let t = core::f64::consts::TAU * k as f64 / n as f64;
            let r = 795.0
                * (1.0 + 0.18 * (3.0 * t).sin() + 0.08 * (5.0 * t + 1.0).cos() + 0.04 * (9.0 * t).sin());
            csv.push_str(&format!("{:.4},{:.4},6,6\n", r * t.cos(), r * t.sin()));
        }
        Track::parse("bench.csv", &csv).unwrap()
    }

    pub fn speed_profile(c: &mut Criterion) {
        let track = circuit();
        let vehicle = Vehicle::ego_preset();
        let samples = speed_profile::samples_along(track.line(), &track, 2.0);
        println!("speed profile bench: {:.0} m, {} samples", track.length(), samples.len());
        c.bench_function("speed profile, 5 km at 2 m", |b| {
            b.iter(|| speed_profile::compute(black_box(&samples), &vehicle))
        });
    }

    pub fn frenet(c: &mut Criterion) {
        let track = circuit();
        let line = track.line();
        let points: Vec<_> = (0..1000)
            .map(|k| {
                let s = k as f64 * line.length() / 1000.0;
                (s, line.to_cartesian(Frenet { s, n: 3.0 }))
            })
            .collect();
        c.bench_function("Frenet projection with hint (1000 points)", |b| {
            b.iter(|| points.iter().map(|(s, p)| line.project(*p, Some(s - 3.0)).n).sum::<f64>())
        });
        c.bench_function("Frenet to Cartesian (1000 points)", |b| {
            b.iter(|| points.iter().map(|(s, _)| line.to_cartesian(Frenet { s: *s, n: 1.5 }).x).sum::<f64>())
        });
    }
}

#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_group!(benches, bench::speed_profile, bench::frenet);
#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_main!(benches);

#[cfg(target_arch = "wasm32")]
fn main() {}
