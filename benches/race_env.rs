//! RL environment steps (the ego planned with the chosen set, a reactive or non-reactive
//! opponent, one World step) on the shipped training tracks: one environment on one core, and
//! one per core on all cores (throughput in steps). Native only.

#[cfg(not(target_arch = "wasm32"))]
mod bench {
    use std::sync::Arc;

    use criterion::{Criterion, Throughput};
    use overtake::rl::Env;
    use overtake::rl::race_env::{RaceEnv, RaceEnvConfig};
    use overtake::rl::training::training_setups;
    use overtake::sim::Setup;

    /// Steps per measured batch on each thread.
    const BATCH: usize = 20;

    fn env(setups: &[Arc<Setup>], seed: u64) -> RaceEnv {
        let mut env = RaceEnv::new(setups.to_vec(), RaceEnvConfig::default()).unwrap();
        env.reset(seed);
        env
    }

    /// `BATCH` steps cycling through the actions, resetting at episode ends.
    fn run(env: &mut RaceEnv, seed: &mut u64) -> f32 {
        let mut total = 0.0;
        for k in 0..BATCH {
            let t = env.step(k % env.actions());
            total += t.reward;
            if t.terminated || t.truncated {
                *seed += 1;
                env.reset(*seed);
            }
        }
        total
    }

    pub fn env_steps(c: &mut Criterion) {
        let mut group = c.benchmark_group("race env");
        group.sample_size(20);
        group.throughput(Throughput::Elements(BATCH as u64));
        // The setups (raceline and reference lines) once, shared by every env.
        let setups = training_setups().unwrap();
        let mut one = env(&setups, 1);
        let mut seed = 1;
        group.bench_function("steps, 1 env on 1 core", |b| b.iter(|| run(&mut one, &mut seed)));
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let mut envs: Vec<(RaceEnv, u64)> =
            (0..cores as u64).map(|i| (env(&setups, 100 * i), 100 * i)).collect();
        group.throughput(Throughput::Elements((BATCH * cores) as u64));
        group.bench_function(format!("steps, {cores} envs on {cores} cores"), |b| {
            b.iter(|| {
                std::thread::scope(|scope| {
                    for (env, seed) in envs.iter_mut() {
                        scope.spawn(move || run(env, seed));
                    }
                })
            })
        });
        group.finish();
    }
}

#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_group!(benches, bench::env_steps);
#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_main!(benches);

#[cfg(target_arch = "wasm32")]
fn main() {}
