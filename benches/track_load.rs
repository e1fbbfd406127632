//! Parsing speed of the two track formats on the shipped oval (CSV made from it in memory), and
//! of a track of far-apart points (the edge check's spatial hash once filled millions of cells).
//! Native only: criterion does not build for wasm32, where this file is an empty program.

#[cfg(not(target_arch = "wasm32"))]
mod bench {
    use criterion::Criterion;
    use overtake::track::Track;

    const OVAL: &str = include_str!("../tracks/oval.json");

    pub fn track_load(c: &mut Criterion) {
        let track = Track::parse("oval.json", OVAL).unwrap();
        let mut csv = String::from("# x_m,y_m,w_tr_right_m,w_tr_left_m\n");
        for (i, p) in track.centerline().points().iter().enumerate() {
            csv.push_str(&format!("{},{},{},{}\n", p.x, p.y, track.w_right()[i], track.w_left()[i]));
        }
        c.bench_function("parse oval json (312 points)", |b| {
            b.iter(|| Track::parse("oval.json", OVAL).unwrap())
        });
        c.bench_function("parse oval csv (312 points)", |b| {
            b.iter(|| Track::parse("oval.csv", &csv).unwrap())
        });
        let diamond =
            "# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,-15000,5,5\n15000,0,5,5\n0,15000,5,5\n-15000,0,5,5\n";
        let mut group = c.benchmark_group("far apart");
        group.sample_size(10);
        group.bench_function("parse diamond csv (21 km sides)", |b| {
            b.iter(|| Track::parse("diamond.csv", diamond).unwrap())
        });
        group.finish();
    }
}

#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_group!(benches, bench::track_load);
#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_main!(benches);

#[cfg(target_arch = "wasm32")]
fn main() {}
