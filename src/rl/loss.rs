//! The PPO losses on candle tensors (so they carry gradients), each a scalar.

use candle_core::{D, Tensor};

use super::error::RlError;

/// The pieces of one minibatch's loss; the scalars are detached statistics.
#[derive(Debug)]
pub struct LossParts {
    /// pg + vf_coef · value − ent_coef · entropy, with its graph.
    pub total: Tensor,
    /// The clipped surrogate loss (to minimise).
    pub policy: f32,
    /// The value loss.
    pub value: f32,
    /// Mean entropy of the action distribution, nats.
    pub entropy: f32,
    /// Approximate KL(old ‖ new), the low-variance estimator E[(r − 1) − ln r].
    pub approx_kl: f32,
    /// Fraction of samples whose ratio left [1 − ε, 1 + ε].
    pub clip_fraction: f32,
}

/// The clipped surrogate loss −E[min(r·A, clip(r, 1 − ε, 1 + ε)·A)] with r = exp(logp − old_logp).
pub fn clipped_surrogate(
    logp: &Tensor,
    old_logp: &Tensor,
    adv: &Tensor,
    clip: f32,
) -> Result<Tensor, RlError> {
    let ratio = (logp - old_logp)?.exp()?;
    let unclipped = (&ratio * adv)?;
    let clipped = (ratio.clamp(1.0 - clip, 1.0 + clip)? * adv)?;
    Ok(unclipped.minimum(&clipped)?.mean_all()?.neg()?)
}

/// The value loss E[(V − R)²], or with `clip = Some(c)` the clipped form
/// E[max((V − R)², (V_old + clip(V − V_old, −c, c) − R)²)].
pub fn value_loss(
    value: &Tensor,
    old_value: &Tensor,
    returns: &Tensor,
    clip: Option<f32>,
) -> Result<Tensor, RlError> {
    let err = (value - returns)?.sqr()?;
    Ok(match clip {
        None => err.mean_all()?,
        Some(c) => {
            let clipped = (old_value + (value - old_value)?.clamp(-c, c)?)?;
            err.maximum(&(clipped - returns)?.sqr()?)?.mean_all()?
        }
    })
}

/// Per-sample log-probability of `actions` (u32 `[batch]`) and the mean entropy of the
/// categorical distributions given by `logits` `[batch, actions]`.
pub fn log_prob_entropy(logits: &Tensor, actions: &Tensor) -> Result<(Tensor, Tensor), RlError> {
    let logp_all = candle_nn::ops::log_softmax(logits, D::Minus1)?;
    let logp = logp_all.gather(&actions.unsqueeze(1)?, 1)?.squeeze(1)?;
    let entropy = (logp_all.exp()? * &logp_all)?.sum(1)?.neg()?.mean_all()?;
    Ok((logp, entropy))
}

/// Inputs of one minibatch, as tensors.
pub struct Batch<'a> {
    /// Policy logits `[b, actions]` and values `[b]` from the current parameters.
    pub logits: &'a Tensor,
    /// Current value estimates `[b]`.
    pub value: &'a Tensor,
    /// Actions taken, u32 `[b]`.
    pub actions: &'a Tensor,
    /// Log-probabilities of the actions when they were taken `[b]`.
    pub old_logp: &'a Tensor,
    /// Value estimates when the actions were taken `[b]`.
    pub old_value: &'a Tensor,
    /// (Normalised) advantages `[b]`.
    pub adv: &'a Tensor,
    /// GAE returns `[b]`.
    pub returns: &'a Tensor,
}

/// The full PPO loss of a minibatch with its statistics.
pub fn ppo_loss(
    b: &Batch,
    clip: f32,
    clip_vf: Option<f32>,
    vf_coef: f32,
    ent_coef: f32,
) -> Result<LossParts, RlError> {
    let (logp, entropy) = log_prob_entropy(b.logits, b.actions)?;
    let pg = clipped_surrogate(&logp, b.old_logp, b.adv, clip)?;
    let vl = value_loss(b.value, b.old_value, b.returns, clip_vf)?;
    let total = ((&pg + (&vl * vf_coef as f64)?)? - (&entropy * ent_coef as f64)?)?;
    let log_ratio = (logp.detach() - b.old_logp)?;
    let ratio = log_ratio.exp()?;
    let approx_kl = ((&ratio - 1.0)? - &log_ratio)?.mean_all()?.to_scalar::<f32>()?;
    let clipped = (ratio - 1.0)?.abs()?.gt(clip as f64)?.to_dtype(candle_core::DType::F32)?;
    Ok(LossParts {
        total,
        policy: pg.to_scalar()?,
        value: vl.to_scalar()?,
        entropy: entropy.to_scalar()?,
        approx_kl,
        clip_fraction: clipped.mean_all()?.to_scalar()?,
    })
}
