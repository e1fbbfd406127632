//! Trains PPO on CartPole-v1 and reports when the mean return of the last 20 episodes first
//! reaches 475, then evaluates the greedy policy. Run with
//! `RAYON_NUM_THREADS=1 cargo run --release --example cartpole [seed]`; writes one JSON line per
//! update to stdout.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    use overtake::rl::cartpole::CartPole;
    use overtake::rl::{Env, Policy, Trainer};
    use std::time::Instant;

    let seed: u64 = std::env::args().nth(1).map_or(Ok(1), |s| s.parse())?;
    let config = overtake::rl::ppo::cartpole_config(seed);
    let policy = Policy::new(CartPole::SPEC, 2, overtake::rl::ppo::cartpole_policy_config(), seed)?;
    let envs: Vec<CartPole> = (0..8).map(|_| CartPole::new()).collect();
    let mut trainer = Trainer::new(envs, policy, config)?;
    let start = Instant::now();
    let mut reached: Option<(u64, f64)> = None;
    trainer.train(|log| {
        println!("{}", log.to_json_line());
        if reached.is_none() && log.recent_return.is_some_and(|r| r >= 475.0) {
            reached = Some((log.env_steps, start.elapsed().as_secs_f64()));
        }
    })?;
    let wall = start.elapsed().as_secs_f64();
    let policy = trainer.into_policy();
    let mut returns = Vec::new();
    for episode in 0..20 {
        let mut env = CartPole::new();
        let mut obs = env.reset(1_000_000 + episode);
        let mut ret = 0.0;
        loop {
            let tr = env.step(policy.greedy(&obs));
            ret += tr.reward;
            if tr.done() {
                break;
            }
            obs = tr.obs;
        }
        returns.push(ret);
    }
    let greedy = returns.iter().sum::<f32>() / returns.len() as f32;
    match reached {
        Some((steps, s)) => {
            eprintln!("seed {seed}: mean return (last 20 episodes) >= 475 after {steps} env steps, {s:.1} s")
        }
        None => eprintln!("seed {seed}: mean return never reached 475"),
    }
    eprintln!("total {:.1} s; greedy policy over 20 episodes: mean return {greedy:.1}", wall);
    Ok(())
}

/// Nothing to run in wasm: the example needs a terminal (it still compiles for clippy).
#[cfg(target_arch = "wasm32")]
fn main() {}
