//! One planning cycle with one slower opponent 30 m ahead on the shipped Yas Marina layout:
//! the 15×40 grid and the doubled (relative) 1200-candidate grid, 30 points each. Native only.

#[cfg(not(target_arch = "wasm32"))]
mod bench {
    use criterion::Criterion;
    use overtake::planner::{self, Detail, PlannerConfig, ReferenceLine, WeightSet, fixture};
    use overtake::track::Track;
    use overtake::vehicle::Vehicle;

    pub fn planner_cycle(c: &mut Criterion) {
        let track = Track::parse("yas_marina.json", include_str!("../tracks/yas_marina.json")).unwrap();
        let vehicle = Vehicle::ego_preset();
        let reference = ReferenceLine::for_track(&track, &vehicle).unwrap();
        for relative in [false, true] {
            // The grid alone (the 600 and 1200 candidates), without the pace groups.
            let config = PlannerConfig { relative, pace: false, ..PlannerConfig::default() };
            let (ego, prediction) = fixture::one_opponent_ahead(&reference, &vehicle, &config);
            let name = format!("planner cycle, {} candidates x 30 points, 1 opponent", config.candidates());
            let request = planner::PlanRequest {
                reference: &reference,
                vehicle: &vehicle,
                config: &config,
                start: &ego,
                opponents: std::slice::from_ref(&prediction),
                weights: &WeightSet::NR,
                continuation: None,
            };
            // Each cycle writes into the last one's buffers, as the simulator's cars plan.
            let mut spent = planner::Candidates::default();
            c.bench_function(&name, |b| {
                b.iter(|| {
                    let plan = planner::plan_reusing(&request, Detail::Full, std::mem::take(&mut spent));
                    let chosen = plan.chosen;
                    spent = plan.candidates;
                    chosen
                })
            });
            // The same with buffers allocated afresh every cycle.
            c.bench_function(&format!("{name}, fresh buffers"), |b| {
                b.iter(|| {
                    planner::plan(
                        &reference,
                        &vehicle,
                        &config,
                        &ego,
                        std::slice::from_ref(&prediction),
                        &WeightSet::NR,
                    )
                    .chosen
                })
            });
            // The same cycle working out only what the choice needs (no previous plan here, so
            // the bound starts infinite and tightens group by group).
            c.bench_function(&format!("{name}, choice only"), |b| {
                b.iter(|| {
                    let plan = planner::plan_reusing(&request, Detail::Choice, std::mem::take(&mut spent));
                    let chosen = plan.chosen;
                    spent = plan.candidates;
                    chosen
                })
            });
        }
        // Baseline measured in the same run: evaluating the reference line at 1200 stations,
        // the part of a cycle no candidate count can avoid.
        c.bench_function("baseline: 1200 reference-line queries", |b| {
            b.iter(|| (0..1200).map(|k| reference.line().at(500.0 + 0.2 * k as f64).kappa).sum::<f64>())
        });
    }
}

#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_group!(benches, bench::planner_cycle);
#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_main!(benches);

#[cfg(target_arch = "wasm32")]
fn main() {}
