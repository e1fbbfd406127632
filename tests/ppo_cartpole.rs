//! PPO on CartPole-v1, short enough for CI: the return rises well above a random policy's ~22,
//! and training is deterministic for a seed and independent of the rollout thread count.
//! Natively and in Node (the full 100k-step run is `examples/cartpole.rs`).

use overtake::rl::cartpole::CartPole;
use overtake::rl::ppo::{cartpole_config, cartpole_policy_config};
use overtake::rl::{Policy, PpoConfig, Trainer, UpdateLog};
use wasm_bindgen_test::wasm_bindgen_test;

fn run(config: PpoConfig, envs: usize) -> (Vec<UpdateLog>, Vec<Vec<f32>>) {
    let policy = Policy::new(CartPole::SPEC, 2, cartpole_policy_config(), config.seed).unwrap();
    let mut trainer = Trainer::new((0..envs).map(|_| CartPole::new()).collect(), policy, config).unwrap();
    let mut logs = Vec::new();
    trainer
        .train(|log| {
            let mut log = log.clone();
            log.wall_s = 0.0; // the only field allowed to differ
            logs.push(log);
        })
        .unwrap();
    let params = trainer.policy().named_params().unwrap().into_iter().map(|(_, _, v)| v).collect();
    (logs, params)
}

#[wasm_bindgen_test(unsupported = test)]
fn ppo_lifts_cartpole_returns_far_above_random() {
    // 40 updates of 8 × 32 steps.
    let config = PpoConfig { total_steps: 10_240, ..cartpole_config(1) };
    let (logs, _) = run(config, 8);
    let first = logs[0].mean_return.unwrap();
    let last = logs.last().unwrap().recent_return.unwrap();
    #[cfg(target_arch = "wasm32")]
    wasm_bindgen_test::console_log!("cartpole: first-update return {first}, last-20-episode return {last}");
    #[cfg(not(target_arch = "wasm32"))]
    println!("cartpole: first-update return {first}, last-20-episode return {last}");
    // A random policy averages about 22; the initial policy is near-uniform.
    assert!(first < 40.0, "{first}");
    assert!(last > 100.0, "mean return of the last 20 episodes {last}");
    assert!(logs.iter().all(|l| l.approx_kl.is_finite() && l.value_loss.is_finite()));
}

#[wasm_bindgen_test(unsupported = test)]
fn training_is_deterministic_and_independent_of_the_thread_count() {
    let config = PpoConfig {
        total_steps: 4 * 64 * 3,
        n_steps: 64,
        minibatch_size: 64,
        epochs: 2,
        ..cartpole_config(7)
    };
    let (logs_a, params_a) = run(PpoConfig { threads: 1, ..config.clone() }, 4);
    let (logs_b, params_b) = run(PpoConfig { threads: 1, ..config.clone() }, 4);
    let (logs_c, params_c) = run(PpoConfig { threads: 3, ..config.clone() }, 4);
    assert_eq!(logs_a.len(), 3);
    assert_eq!(logs_a, logs_b);
    assert_eq!(params_a, params_b);
    assert_eq!(logs_a, logs_c);
    assert_eq!(params_a, params_c);
    // A different seed gives a different run.
    let (logs_d, _) = run(PpoConfig { seed: 8, threads: 1, ..config }, 4);
    assert_ne!(logs_a, logs_d);
}
