//! Fitting a copy of the policy to what the shield foresaw: where holding some set ran into a
//! car, a KL divergence towards the teacher's probabilities with those sets taken out (so its
//! greedy choice there is the shield's); everywhere else towards the teacher's own
//! probabilities, so the student changes where the shield saw a contact coming and nowhere else.

use candle_core::{D, Device, Tensor};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use serde::Serialize;

use super::Sample;
use crate::rl::fast::softmax;
use crate::rl::policy::argmax;
use crate::rl::ppo::{clip_grad_norm, shuffle};
use crate::rl::{Policy, RlError};
use crate::rng::Rng;

/// The fit's hyper-parameters.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DistillConfig {
    /// Passes over the samples.
    pub epochs: usize,
    /// Adam learning rate, constant.
    pub learning_rate: f64,
    /// Samples per gradient step.
    pub minibatch: usize,
    /// Weight of a step where some set ran into a car ([`Sample::foreseen`]) in the loss,
    /// against 1 for every other step: such steps are a few in a hundred, and without it the
    /// anchor drowns them.
    pub foresight_weight: f32,
    /// Weight of the logit anchor: at every step without a foreseen contact, the mean squared
    /// distance between the student's logits and the teacher's, each taken relative to its own
    /// mean (the softmax ignores a common shift), in nats², weighted 1 per step and normalised
    /// by the minibatch's total step weight as the KL term is. The KL anchor alone hardly holds the
    /// teacher's near ties (a small gap costs a small KL), so a fit tips them; this term charges
    /// a gap's change alike at a tie and far from one. 0 leaves it out.
    pub logit_anchor: f32,
    /// Weight of the critic's squared distance to the teacher's values (keeps the value head
    /// usable for a later PPO fine-tune).
    pub value_coef: f32,
    /// Global gradient-norm clip.
    pub max_grad_norm: f32,
    /// Seed of the minibatch order.
    pub seed: u64,
}

impl Default for DistillConfig {
    fn default() -> Self {
        DistillConfig {
            epochs: 8,
            learning_rate: 1e-4,
            minibatch: 256,
            foresight_weight: 20.0,
            logit_anchor: 0.0,
            value_coef: 0.1,
            max_grad_norm: 0.5,
            seed: 1,
        }
    }
}

/// One pass over the samples.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EpochLog {
    /// Pass number, from 1.
    pub epoch: usize,
    /// Mean minibatch loss: the weighted KL divergence from the targets to the student's
    /// distribution (nats; 0 when it matches them) plus the logit anchor and the value term.
    pub loss: f32,
    /// Share of intervened steps where the student's greedy choice is the shield's (0–1;
    /// `None` without interventions).
    pub shield_agreement: Option<f64>,
    /// Share of the steps with a foreseen contact and a set that ran clear where the student's
    /// greedy choice is one that ran clear (0–1; `None` without such steps).
    pub safe_share: Option<f64>,
    /// Share of the steps without a foreseen contact where the student's greedy choice is the
    /// teacher's (0–1).
    pub teacher_agreement: Option<f64>,
}

/// What the student is fitted to at one step: the teacher's probabilities with every set that
/// ran into a car taken out and the rest rescaled, or the shield's set alone when nothing ran
/// clear (or the teacher gave the clear sets no mass); the teacher's own without a foreseen
/// contact.
fn target(sample: &Sample, teacher_probs: &[f32]) -> Vec<f32> {
    if !sample.foreseen() {
        return teacher_probs.to_vec();
    }
    let clear: Vec<f32> = teacher_probs
        .iter()
        .zip(&sample.contact_s)
        .map(|(&p, c)| if c.is_none() { p } else { 0.0 })
        .collect();
    let mass: f32 = clear.iter().sum();
    if mass > 1e-6 {
        clear.iter().map(|p| p / mass).collect()
    } else {
        (0..teacher_probs.len()).map(|a| if a == sample.shielded { 1.0 } else { 0.0 }).collect()
    }
}

/// The summed logit anchor of a minibatch (see [`DistillConfig::logit_anchor`]): over its steps
/// without a foreseen contact (`unforeseen` 1, else 0), the mean over actions of the squared
/// difference of the student's and the teacher's mean-centred logits.
fn logit_anchor(
    logits: &Tensor,
    idx: &[usize],
    unforeseen: &[f32],
    teacher_logits: &[f32],
    actions: usize,
) -> candle_core::Result<Tensor> {
    let dev = logits.device();
    let k = idx.len();
    let t: Vec<f32> =
        idx.iter().flat_map(|&i| &teacher_logits[i * actions..(i + 1) * actions]).copied().collect();
    let m: Vec<f32> = idx.iter().map(|&i| unforeseen[i]).collect();
    let centred = |z: &Tensor| z.broadcast_sub(&z.mean_keepdim(1)?);
    let teacher = Tensor::from_vec(t, (k, actions), dev)?;
    let gap = (centred(logits)? - centred(&teacher)?)?.sqr()?.mean(1)?;
    (gap * Tensor::from_vec(m, k, dev)?)?.sum_all()
}

/// The greedy agreements of `policy` (see [`EpochLog`]): with the shield on intervened steps,
/// with a clear set on foreseen steps that had one, with `teacher_choice` on the others.
fn agreement(policy: &Policy, samples: &[Sample], teacher_choice: &[usize]) -> [Option<f64>; 3] {
    let mut counts = [(0usize, 0usize); 3];
    for (s, &t) in samples.iter().zip(teacher_choice) {
        let g = policy.greedy(&s.obs);
        let mut count = |k: usize, hit: bool| {
            counts[k].0 += usize::from(hit);
            counts[k].1 += 1;
        };
        if s.intervened() {
            count(0, g == s.shielded);
        }
        if s.foreseen() {
            if s.contact_s.iter().any(Option::is_none) {
                count(1, s.contact_s.get(g).is_some_and(Option::is_none));
            }
        } else {
            count(2, g == t);
        }
    }
    counts.map(|(k, n)| (n > 0).then(|| k as f64 / n as f64))
}

/// Trains `student` (start it as a copy of `teacher`) on `samples` for `config.epochs` passes,
/// calling `on_epoch` after each. Every sample's observation must fit the teacher's spec and its
/// actions its action count; an error names the first that does not.
pub fn fit(
    teacher: &Policy,
    student: &mut Policy,
    samples: &[Sample],
    config: &DistillConfig,
    mut on_epoch: impl FnMut(&EpochLog),
) -> Result<(), RlError> {
    let (obs_len, actions) = (teacher.spec().len(), teacher.actions());
    if student.spec() != teacher.spec() || student.actions() != actions {
        return Err(RlError::InvalidConfig("the student's spec or action count is not the teacher's".into()));
    }
    if !(config.logit_anchor.is_finite() && config.logit_anchor >= 0.0) {
        return Err(RlError::InvalidConfig(format!(
            "distill needs a logit anchor weight ≥ 0 (logit anchor {})",
            config.logit_anchor
        )));
    }
    if config.epochs == 0 || config.minibatch == 0 {
        return Err(RlError::InvalidConfig(format!(
            "distill needs epochs and minibatch ≥ 1 (epochs {}, minibatch {})",
            config.epochs, config.minibatch
        )));
    }
    let bad = |s: &Sample| {
        s.obs.len() != obs_len
            || s.chosen >= actions
            || s.shielded >= actions
            || !(s.contact_s.is_empty() || s.contact_s.len() == actions)
    };
    if let Some((i, s)) = samples.iter().enumerate().find(|(_, s)| bad(s)) {
        return Err(RlError::InvalidConfig(format!(
            "sample {i} has {} features, actions {} / {} and {} contact times; the policy reads {obs_len} \
             and has {actions} actions",
            s.obs.len(),
            s.chosen,
            s.shielded,
            s.contact_s.len()
        )));
    }
    let mut targets = Vec::with_capacity(samples.len() * actions);
    let mut values = Vec::with_capacity(samples.len());
    let mut teacher_choice = Vec::with_capacity(samples.len());
    let mut teacher_logits = Vec::with_capacity(samples.len() * actions);
    for s in samples {
        let (logits, value) = teacher.logits_and_value(&s.obs);
        teacher_logits.extend_from_slice(&logits);
        teacher_choice.push(argmax(&logits));
        values.push(value);
        targets.extend(target(s, &softmax(&logits)));
    }
    // The targets' own entropy, so the loss is a KL divergence: 0 at the teacher itself.
    let entropies: Vec<f32> =
        targets.chunks(actions).map(|t| t.iter().filter(|&&p| p > 0.0).map(|&p| -p * p.ln()).sum()).collect();
    let weights: Vec<f32> =
        samples.iter().map(|s| if s.foreseen() { config.foresight_weight } else { 1.0 }).collect();
    let unforeseen: Vec<f32> = samples.iter().map(|s| if s.foreseen() { 0.0 } else { 1.0 }).collect();
    let params = ParamsAdamW { lr: config.learning_rate, weight_decay: 0.0, ..ParamsAdamW::default() };
    let mut optimizer = AdamW::new(student.vars(), params)?;
    let mut rng = Rng::new(config.seed);
    let mut order: Vec<usize> = (0..samples.len()).collect();
    let dev = &Device::Cpu;
    for epoch in 1..=config.epochs {
        shuffle(&mut order, &mut rng);
        let (mut sum, mut batches) = (0.0f64, 0usize);
        for idx in order.chunks(config.minibatch) {
            let k = idx.len();
            let mut o = Vec::with_capacity(k * obs_len);
            let mut t = Vec::with_capacity(k * actions);
            for &i in idx {
                o.extend_from_slice(&samples[i].obs);
                t.extend_from_slice(&targets[i * actions..(i + 1) * actions]);
            }
            let w: Vec<f32> = idx.iter().map(|&i| weights[i]).collect();
            let h: Vec<f32> = idx.iter().map(|&i| entropies[i]).collect();
            let v: Vec<f32> = idx.iter().map(|&i| values[i]).collect();
            let (logits, value) = student.forward(&Tensor::from_vec(o, (k, obs_len), dev)?)?;
            let logp = candle_nn::ops::log_softmax(&logits, D::Minus1)?;
            let ce = (Tensor::from_vec(t, (k, actions), dev)? * logp)?.sum(1)?.neg()?;
            let kl = (ce - Tensor::from_vec(h, k, dev)?)?;
            let w_sum = f64::from(w.iter().sum::<f32>());
            let policy_loss = ((kl * Tensor::from_vec(w, k, dev)?)?.sum_all()? / w_sum)?;
            let value_loss = (value - Tensor::from_vec(v, k, dev)?)?.sqr()?.mean_all()?;
            let mut total = (policy_loss + (value_loss * f64::from(config.value_coef))?)?;
            if config.logit_anchor > 0.0 {
                let anchor = logit_anchor(&logits, idx, &unforeseen, &teacher_logits, actions)?;
                total = (total + (anchor * (f64::from(config.logit_anchor) / w_sum))?)?;
            }
            sum += f64::from(total.to_scalar::<f32>()?);
            batches += 1;
            let mut grads = total.backward()?;
            clip_grad_norm(&mut grads, &student.vars(), config.max_grad_norm)?;
            optimizer.step(&grads)?;
        }
        student.refresh()?;
        let [shield_agreement, safe_share, teacher_agreement] = agreement(student, samples, &teacher_choice);
        on_epoch(&EpochLog {
            epoch,
            loss: (sum / batches.max(1) as f64) as f32,
            shield_agreement,
            safe_share,
            teacher_agreement,
        });
    }
    Ok(())
}
