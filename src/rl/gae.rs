//! Generalised advantage estimation, GAE(λ) (Schulman et al. 2016), over one env's rollout.

/// Advantages and returns (advantage + value) of a rollout of one env.
///
/// - `values[t]`: V(s_t);
/// - `next_values[t]`: V(s_{t+1}) of the observation the step produced — for a truncated step the
///   final observation of that episode (bootstrapped, since the episode did not really end), and
///   for the last step of the rollout the observation it ended on; ignored for terminated steps;
/// - `terminated[t]`: s_{t+1} is terminal, its value is 0;
/// - `done[t]`: the episode ended at step t (terminated or truncated): advantages do not
///   propagate back across it.
pub fn gae(
    rewards: &[f32],
    values: &[f32],
    next_values: &[f32],
    terminated: &[bool],
    done: &[bool],
    gamma: f32,
    lambda: f32,
) -> (Vec<f32>, Vec<f32>) {
    let n = rewards.len();
    let mut adv = vec![0.0f32; n];
    let mut next_adv = 0.0f32;
    for t in (0..n).rev() {
        let bootstrap = if terminated[t] { 0.0 } else { next_values[t] };
        let delta = rewards[t] + gamma * bootstrap - values[t];
        let carried = if done[t] { 0.0 } else { next_adv };
        adv[t] = delta + gamma * lambda * carried;
        next_adv = adv[t];
    }
    let returns = adv.iter().zip(values).map(|(a, v)| a + v).collect();
    (adv, returns)
}

/// Normalises advantages to zero mean and unit standard deviation (per minibatch), as the PPO
/// reference implementations do; a single element becomes 0.
pub fn normalize(adv: &mut [f32]) {
    let n = adv.len() as f32;
    let mean = adv.iter().sum::<f32>() / n;
    let var = adv.iter().map(|a| (a - mean) * (a - mean)).sum::<f32>() / n;
    let std = var.sqrt() + 1e-8;
    adv.iter_mut().for_each(|a| *a = (*a - mean) / std);
}
