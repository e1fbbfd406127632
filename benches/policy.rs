//! The RL policy at the racing agent's default sizes (ego 7, opponent 4, track 6 × 32, five
//! actions): batch-1 inference on the plain-Rust path and through candle, and one PPO update
//! (a 4 × 512-step rollout of a synthetic env, then 10 epochs of 64-sample minibatches).
//! Native only; run with `RAYON_NUM_THREADS=1` (candle's pool wakes per op otherwise).

#[cfg(not(target_arch = "wasm32"))]
mod bench {
    use std::hint::black_box;

    use candle_core::{Device, Tensor};
    use criterion::Criterion;
    use overtake::rl::synthetic::{RACING_SPEC, SyntheticEnv};
    use overtake::rl::{Policy, PolicyConfig, PpoConfig, Trainer};
    use overtake::rng::Rng;

    const ACTIONS: usize = 5;

    pub fn inference(c: &mut Criterion) {
        let policy = Policy::new(RACING_SPEC, ACTIONS, PolicyConfig::default(), 1).unwrap();
        let mut rng = Rng::new(2);
        let obs: Vec<f32> = (0..RACING_SPEC.len()).map(|_| rng.uniform(-1.0, 1.0) as f32).collect();
        c.bench_function("policy batch-1 probabilities (plain Rust)", |b| {
            b.iter(|| policy.probabilities(black_box(&obs)))
        });
        c.bench_function("policy batch-1 greedy (plain Rust)", |b| b.iter(|| policy.greedy(black_box(&obs))));
        let x = Tensor::from_slice(&obs, (1, RACING_SPEC.len()), &Device::Cpu).unwrap();
        c.bench_function("policy batch-1 forward (candle)", |b| {
            b.iter(|| policy.forward(black_box(&x)).unwrap())
        });
    }

    pub fn update(c: &mut Criterion) {
        let policy = Policy::new(RACING_SPEC, ACTIONS, PolicyConfig::default(), 1).unwrap();
        let envs = (0..4).map(|_| SyntheticEnv::new(RACING_SPEC, ACTIONS)).collect();
        let config = PpoConfig { n_steps: 512, threads: 1, ..PpoConfig::default() };
        let mut trainer = Trainer::new(envs, policy, config).unwrap();
        let mut group = c.benchmark_group("ppo");
        group.sample_size(10);
        group.bench_function("one PPO update (2048 steps, 10 epochs x 32 minibatches of 64)", |b| {
            b.iter(|| trainer.update().unwrap())
        });
        group.finish();
    }
}

#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_group!(benches, bench::inference, bench::update);
#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_main!(benches);

#[cfg(target_arch = "wasm32")]
fn main() {}
