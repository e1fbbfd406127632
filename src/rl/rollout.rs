//! Experience collection: each env steps with its own RNG stream, so what it sees does not depend
//! on which thread runs it; segments come back in env order.

use super::env::Env;
use super::fast::FastNet;
use crate::rng::Rng;

/// An env with its current observation, sampling stream and running episode totals.
pub(crate) struct Worker<E> {
    pub env: E,
    pub obs: Vec<f32>,
    pub rng: Rng,
    ep_return: f64,
    ep_len: usize,
}

/// The outcome of one finished episode.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Episode {
    pub ret: f32,
    pub len: usize,
    pub success: bool,
    pub collision: bool,
}

/// One env's share of a rollout.
#[derive(Default)]
pub(crate) struct Segment {
    /// Observations the actions were taken in, `n_steps × spec.len()`.
    pub obs: Vec<f32>,
    pub actions: Vec<u32>,
    pub rewards: Vec<f32>,
    pub terminated: Vec<bool>,
    pub done: Vec<bool>,
    /// (step, final observation) of every truncated step: its value is bootstrapped.
    pub final_obs: Vec<(usize, Vec<f32>)>,
    /// The observation after the last step (value bootstrapped when the rollout cuts an episode).
    pub last_obs: Vec<f32>,
    pub episodes: Vec<Episode>,
    /// Steps whose action a training shield replaced.
    pub shielded: usize,
}

impl<E: Env> Worker<E> {
    pub fn new(mut env: E, mut rng: Rng) -> Worker<E> {
        let obs = env.reset(rng.next_u64());
        Worker { env, obs, rng, ep_return: 0.0, ep_len: 0 }
    }

    /// Runs `n_steps` steps, sampling actions from `net`, resetting finished episodes.
    fn run(&mut self, net: &FastNet, n_steps: usize) -> Segment {
        let mut seg = Segment::default();
        for t in 0..n_steps {
            let action = sample(&net.probabilities(&self.obs), &mut self.rng);
            let tr = self.env.step(action);
            seg.obs.extend_from_slice(&self.obs);
            seg.actions.push(action as u32);
            seg.rewards.push(tr.reward);
            seg.terminated.push(tr.terminated);
            seg.done.push(tr.done());
            seg.shielded += usize::from(tr.info.shielded);
            self.ep_return += tr.reward as f64;
            self.ep_len += 1;
            if tr.done() {
                if !tr.terminated {
                    seg.final_obs.push((t, tr.obs));
                }
                seg.episodes.push(Episode {
                    ret: self.ep_return as f32,
                    len: self.ep_len,
                    success: tr.info.success,
                    collision: tr.info.collision,
                });
                (self.ep_return, self.ep_len) = (0.0, 0);
                self.obs = self.env.reset(self.rng.next_u64());
            } else {
                self.obs = tr.obs;
            }
        }
        seg.last_obs = self.obs.clone();
        seg
    }
}

/// An index drawn from the categorical distribution `probs` (which sums to about 1).
pub(crate) fn sample(probs: &[f32], rng: &mut Rng) -> usize {
    let u = rng.next_f64();
    let mut cum = 0.0f64;
    for (i, &p) in probs.iter().enumerate() {
        cum += p as f64;
        if u < cum {
            return i;
        }
    }
    // Rounding left the sum just below u: the last action with non-zero probability.
    probs.iter().rposition(|&p| p > 0.0).unwrap_or(0)
}

/// One segment per worker, in worker order, using up to `threads` threads (natively).
pub(crate) fn collect<E: Env>(
    workers: &mut [Worker<E>],
    net: &FastNet,
    n_steps: usize,
    threads: usize,
) -> Vec<Segment> {
    #[cfg(not(target_arch = "wasm32"))]
    if threads > 1 && workers.len() > 1 {
        let per = workers.len().div_ceil(threads);
        return std::thread::scope(|s| {
            let handles: Vec<_> = workers
                .chunks_mut(per)
                .map(|chunk| {
                    s.spawn(move || chunk.iter_mut().map(|w| w.run(net, n_steps)).collect::<Vec<_>>())
                })
                .collect();
            // A panicking env is a bug in that env: re-raise it on the caller's thread.
            handles
                .into_iter()
                .flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
                .collect()
        });
    }
    let _ = threads;
    workers.iter_mut().map(|w| w.run(net, n_steps)).collect()
}
