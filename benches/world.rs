//! One World step (0.35 s) with two planning cars: the ego (NR) 30 m behind a reactive
//! opponent on the shipped Yas Marina layout, as simulations run it (the default `response`
//! prediction, and `current-plan` beside it) and with the ego's whole fan worked out as the page
//! runs it; mode rl with the shipped policy, bare and behind the 4 s lookahead shield; plus a
//! single planning cycle in the same run as the baseline. Native only.

#[cfg(not(target_arch = "wasm32"))]
mod bench {
    use std::sync::Arc;

    use criterion::{BatchSize, Criterion};
    use overtake::planner::{self, PlannerConfig, WeightSet, fixture};
    use overtake::rl::PolicySelector;
    use overtake::sim::bench_fixture::behind_reactive;
    use overtake::sim::shield::DEFAULT_HORIZON_S;
    use overtake::sim::{Mode, PredictionKind, Setup, Shield, WeightSelector};
    use overtake::track::shipped;

    pub fn world_step(c: &mut Criterion) {
        let track = shipped::shipped("yas_marina").unwrap().unwrap();
        let setup = Arc::new(Setup::new("yas_marina", track, PlannerConfig::default()).unwrap());
        // Worlds already 10 steps in, so both cars have previous plans (the steady state).
        let warm = behind_reactive(Arc::clone(&setup), Mode::Nr, None).unwrap();
        c.bench_function("world step, 2 planning cars (ego NR + reactive opponent)", |b| {
            b.iter_batched(|| warm.clone(), |mut w| w.step(), BatchSize::SmallInput)
        });
        // The same step without the answer: one opponent plan and one ego plan fewer.
        let current = Arc::new((*setup).clone().with_prediction(PredictionKind::CurrentPlan));
        let warm_current = behind_reactive(current, Mode::Nr, None).unwrap();
        c.bench_function("world step, 2 planning cars, current-plan prediction", |b| {
            b.iter_batched(|| warm_current.clone(), |mut w| w.step(), BatchSize::SmallInput)
        });
        // As the page runs it: the ego's whole fan worked out for drawing.
        let mut shown = warm.clone();
        shown.show_candidates(true);
        c.bench_function("world step, ego candidates shown", |b| {
            b.iter_batched(|| shown.clone(), |mut w| w.step(), BatchSize::SmallInput)
        });
        // A stretch of the lap (steps 10-50: straight, braking zone, corners) rather than one
        // state: how much a plan can skip depends on where the cars are.
        c.bench_function("world, 40 steps from step 10, 2 planning cars", |b| {
            b.iter_batched(
                || warm.clone(),
                |mut w| {
                    for _ in 0..40 {
                        w.step();
                    }
                    w
                },
                BatchSize::SmallInput,
            )
        });
        // Mode rl: the shipped policy picks the set each step; behind the shield every step
        // near the car also plays the race 4 s ahead (11-12 steps) for each set it checks.
        let policy: Arc<dyn WeightSelector> = Arc::new(
            PolicySelector::from_bytes(include_bytes!("../www/policies/overtake-rl.safetensors"), "E")
                .unwrap(),
        );
        let shield: Arc<dyn WeightSelector> =
            Arc::new(Shield::new(Arc::clone(&policy), DEFAULT_HORIZON_S).unwrap());
        for (name, selector) in
            [("world step, mode rl", policy), ("world step, mode rl behind the 4 s shield", shield)]
        {
            let warm_rl = behind_reactive(Arc::clone(&setup), Mode::Rl, Some(&selector)).unwrap();
            c.bench_function(name, |b| {
                b.iter_batched(|| warm_rl.clone(), |mut w| w.step(), BatchSize::SmallInput)
            });
        }
        let (ego, prediction) =
            fixture::one_opponent_ahead(&setup.ego_reference, &setup.ego_vehicle, &setup.config);
        let name = format!("baseline: one planning cycle, {} candidates", setup.config.candidates());
        c.bench_function(&name, |b| {
            b.iter(|| {
                planner::plan(
                    &setup.ego_reference,
                    &setup.ego_vehicle,
                    &setup.config,
                    &ego,
                    std::slice::from_ref(&prediction),
                    &WeightSet::NR,
                )
                .chosen
            })
        });
    }
}

#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_group!(benches, bench::world_step);
#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_main!(benches);

#[cfg(target_arch = "wasm32")]
fn main() {}
