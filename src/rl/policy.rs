//! The actor-critic network: separate ego and opponent MLPs and a 1D CNN over the track samples,
//! concatenated, then a policy head (one logit per action) and a value head. Training uses the
//! candle graph ([`Policy::forward`]); acting uses a plain-Rust copy of the weights
//! ([`Policy::probabilities`]), which is several times faster at batch 1 and thread-free.

use candle_core::{DType, Device, Tensor, Var};
use serde::{Deserialize, Serialize};

use super::error::RlError;
use super::fast::FastNet;
use super::init::orthogonal;
use super::spec::ObsSpec;
use crate::rng::Rng;

/// Hidden-layer non-linearity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Activation {
    /// max(0, x): cheap, the default (tanh dominates small-network cost, esp. on wasm).
    Relu,
    /// tanh(x), as in the Stable-Baselines3 defaults.
    Tanh,
}

/// Network sizes. The defaults are the racing agent's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolicyConfig {
    /// Hidden widths of the ego MLP (default 64-64). Empty: the raw features pass through.
    pub ego_hidden: Vec<usize>,
    /// Hidden widths of the opponent MLP (default 32-32).
    pub opponent_hidden: Vec<usize>,
    /// Output channels of each track conv layer (default 16, 16).
    pub track_conv_channels: Vec<usize>,
    /// Conv kernel size in track samples (default 5); padding is `kernel / 2`.
    pub track_kernel: usize,
    /// Conv stride in track samples (default 2).
    pub track_stride: usize,
    /// Width of the linear layer after flattening the conv output (default 64; 0: none).
    pub track_out: usize,
    /// Hidden widths of the policy head and, separately, the value head (default 128).
    pub head_hidden: Vec<usize>,
    /// Hidden non-linearity (default ReLU).
    pub activation: Activation,
}

impl Default for PolicyConfig {
    fn default() -> Self {
        PolicyConfig {
            ego_hidden: vec![64, 64],
            opponent_hidden: vec![32, 32],
            track_conv_channels: vec![16, 16],
            track_kernel: 5,
            track_stride: 2,
            track_out: 64,
            head_hidden: vec![128],
            activation: Activation::Relu,
        }
    }
}

/// One layer of the plan: weight `[out, inp]` (dense) or `[out, inp, kernel]` (conv), bias `[out]`.
#[derive(Clone, Debug)]
pub(crate) struct LayerShape {
    pub name: String,
    pub out: usize,
    pub inp: usize,
    /// 0 for a dense layer.
    pub kernel: usize,
    pub gain: f64,
}

impl LayerShape {
    fn dense(name: String, out: usize, inp: usize, gain: f64) -> Self {
        LayerShape { name, out, inp, kernel: 0, gain }
    }

    pub fn weight_shape(&self) -> Vec<usize> {
        if self.kernel == 0 { vec![self.out, self.inp] } else { vec![self.out, self.inp, self.kernel] }
    }
}

/// Every layer's shape for a spec, action count and config, grouped by block.
#[derive(Clone, Debug)]
pub(crate) struct Plan {
    pub ego: Vec<LayerShape>,
    pub opponent: Vec<LayerShape>,
    pub conv: Vec<LayerShape>,
    pub track_fc: Option<LayerShape>,
    pub pi: Vec<LayerShape>,
    pub vf: Vec<LayerShape>,
}

impl Plan {
    pub fn new(spec: &ObsSpec, actions: usize, config: &PolicyConfig) -> Result<Plan, RlError> {
        let bad = |m: String| Err(RlError::InvalidConfig(m));
        if spec.is_empty() {
            return bad("the observation spec has no features".into());
        }
        if actions == 0 {
            return bad("a policy needs at least one action".into());
        }
        let hidden = 2f64.sqrt();
        let mlp = |prefix: &str, inp: usize, widths: &[usize]| -> (Vec<LayerShape>, usize) {
            let mut layers = Vec::new();
            let mut width = inp;
            if inp > 0 {
                for (i, &w) in widths.iter().enumerate() {
                    layers.push(LayerShape::dense(format!("{prefix}.{i}"), w, width, hidden));
                    width = w;
                }
            }
            (layers, width)
        };
        let (ego, ego_w) = mlp("ego", spec.ego, &config.ego_hidden);
        let (opponent, opp_w) = mlp("opponent", spec.opponent, &config.opponent_hidden);
        let (mut conv, mut track_fc, mut track_w) = (Vec::new(), None, 0);
        if spec.track_len() > 0 {
            if config.track_kernel == 0 || config.track_stride == 0 {
                return bad("track_kernel and track_stride must be positive".into());
            }
            let pad = config.track_kernel / 2;
            let (mut channels, mut len) = (spec.track_channels, spec.track_points);
            for (i, &c) in config.track_conv_channels.iter().enumerate() {
                if len + 2 * pad < config.track_kernel || c == 0 {
                    return bad(format!("track conv layer {i} has no output ({len} points, {c} channels)"));
                }
                len = (len + 2 * pad - config.track_kernel) / config.track_stride + 1;
                conv.push(LayerShape {
                    name: format!("track.conv{i}"),
                    out: c,
                    inp: channels,
                    kernel: config.track_kernel,
                    gain: hidden,
                });
                channels = c;
            }
            track_w = channels * len;
            if config.track_out > 0 {
                track_fc = Some(LayerShape::dense("track.fc".into(), config.track_out, track_w, hidden));
                track_w = config.track_out;
            }
        }
        let features = ego_w + opp_w + track_w;
        let head = |prefix: &str, out: usize, gain: f64| {
            let mut layers = Vec::new();
            let mut width = features;
            for (i, &w) in config.head_hidden.iter().enumerate() {
                layers.push(LayerShape::dense(format!("{prefix}.{i}"), w, width, hidden));
                width = w;
            }
            layers.push(LayerShape::dense(format!("{prefix}.out"), out, width, gain));
            layers
        };
        // Small policy gain: near-uniform initial action probabilities (Andrychowicz et al. 2021).
        let pi = head("pi", actions, 0.01);
        let vf = head("vf", 1, 1.0);
        Ok(Plan { ego, opponent, conv, track_fc, pi, vf })
    }

    /// All layers in parameter order (the order of [`Policy::vars`] and of checkpoints).
    pub fn layers(&self) -> impl Iterator<Item = &LayerShape> {
        self.ego
            .iter()
            .chain(&self.opponent)
            .chain(&self.conv)
            .chain(self.track_fc.iter())
            .chain(&self.pi)
            .chain(&self.vf)
    }
}

/// One parameter: (name, shape, row-major values).
pub type NamedParam = (String, Vec<usize>, Vec<f32>);

/// A layer's parameters as candle variables.
#[derive(Clone, Debug)]
struct Layer {
    w: Var,
    b: Var,
}

/// The actor-critic policy for one observation spec and action count.
#[derive(Debug)]
pub struct Policy {
    spec: ObsSpec,
    actions: usize,
    config: PolicyConfig,
    plan: Plan,
    /// Parameters in plan order.
    layers: Vec<Layer>,
    /// Plain-Rust copy of the weights for batch-1 inference; refreshed after every update.
    fast: FastNet,
}

impl Policy {
    /// A freshly initialised policy: orthogonal weights from the project's RNG seeded with
    /// `seed` (gain √2 hidden, 0.01 policy output, 1 value output), zero biases.
    pub fn new(spec: ObsSpec, actions: usize, config: PolicyConfig, seed: u64) -> Result<Policy, RlError> {
        let plan = Plan::new(&spec, actions, &config)?;
        let mut rng = Rng::new(seed);
        let params = plan
            .layers()
            .map(|l| {
                let w = orthogonal(&mut rng, l.out, l.inp * l.kernel.max(1), l.gain);
                (w, vec![0.0; l.out])
            })
            .collect();
        Policy::from_params(spec, actions, config, plan, params)
    }

    /// A policy from weights and biases in plan order (lengths already checked by the caller).
    pub(crate) fn from_params(
        spec: ObsSpec,
        actions: usize,
        config: PolicyConfig,
        plan: Plan,
        params: Vec<(Vec<f32>, Vec<f32>)>,
    ) -> Result<Policy, RlError> {
        let mut layers = Vec::new();
        for (shape, (w, b)) in plan.layers().zip(&params) {
            let w = Var::from_tensor(&Tensor::from_vec(w.clone(), shape.weight_shape(), &Device::Cpu)?)?;
            let b = Var::from_tensor(&Tensor::from_vec(b.clone(), shape.out, &Device::Cpu)?)?;
            layers.push(Layer { w, b });
        }
        let fast = FastNet::new(&spec, &plan, config.activation, config.track_stride, &params);
        Ok(Policy { spec, actions, config, plan, layers, fast })
    }

    /// The observation layout this policy reads.
    pub fn spec(&self) -> ObsSpec {
        self.spec
    }

    /// The number of actions (logits).
    pub fn actions(&self) -> usize {
        self.actions
    }

    /// The network sizes.
    pub fn config(&self) -> &PolicyConfig {
        &self.config
    }

    /// The trainable variables in parameter order (for the optimiser).
    pub fn vars(&self) -> Vec<Var> {
        self.layers.iter().flat_map(|l| [l.w.clone(), l.b.clone()]).collect()
    }

    /// Every parameter as (name, shape, values) in parameter order, e.g. `ego.0.weight`.
    pub fn named_params(&self) -> Result<Vec<NamedParam>, RlError> {
        let mut out = Vec::new();
        for (shape, l) in self.plan.layers().zip(&self.layers) {
            out.push((format!("{}.weight", shape.name), shape.weight_shape(), l.w.flatten_all()?.to_vec1()?));
            out.push((format!("{}.bias", shape.name), vec![shape.out], l.b.to_vec1()?));
        }
        Ok(out)
    }

    /// Copies the candle weights into the batch-1 fast path; call after changing the variables.
    pub fn refresh(&mut self) -> Result<(), RlError> {
        let mut params = Vec::new();
        for l in &self.layers {
            params.push((l.w.flatten_all()?.to_vec1()?, l.b.to_vec1()?));
        }
        self.fast =
            FastNet::new(&self.spec, &self.plan, self.config.activation, self.config.track_stride, &params);
        Ok(())
    }

    /// Batched forward pass on `obs` `[batch, spec.len()]` (f32): logits `[batch, actions]` and
    /// values `[batch]`, with the autograd graph attached.
    pub fn forward(&self, obs: &Tensor) -> Result<(Tensor, Tensor), RlError> {
        let (batch, len) = obs.dims2()?;
        if len != self.spec.len() {
            return Err(RlError::InvalidConfig(format!(
                "observation batch has {len} features, the spec {}",
                self.spec.len()
            )));
        }
        let act = |x: Tensor| -> candle_core::Result<Tensor> {
            match self.config.activation {
                Activation::Relu => x.relu(),
                Activation::Tanh => x.tanh(),
            }
        };
        let dense = |x: &Tensor, l: &Layer| x.matmul(&l.w.t()?)?.broadcast_add(l.b.as_tensor());
        let mut idx = 0;
        let mut next = || {
            idx += 1;
            &self.layers[idx - 1]
        };
        let mut features = Vec::new();
        let s = &self.spec;
        for (offset, width, block) in [(0, s.ego, &self.plan.ego), (s.ego, s.opponent, &self.plan.opponent)] {
            if width == 0 {
                continue;
            }
            let mut x = obs.narrow(1, offset, width)?;
            for _ in block {
                x = act(dense(&x, next())?)?;
            }
            features.push(x);
        }
        if s.track_len() > 0 {
            let mut x = obs.narrow(1, s.track_offset(), s.track_len())?.contiguous()?.reshape((
                batch,
                s.track_channels,
                s.track_points,
            ))?;
            let pad = self.config.track_kernel / 2;
            for shape in &self.plan.conv {
                let l = next();
                x = x.conv1d(l.w.as_tensor(), pad, self.config.track_stride, 1, 1)?;
                x = act(x.broadcast_add(&l.b.as_tensor().reshape((1, shape.out, 1))?)?)?;
            }
            x = x.flatten_from(1)?;
            if self.plan.track_fc.is_some() {
                x = act(dense(&x, next())?)?;
            }
            features.push(x);
        }
        let features = Tensor::cat(&features, 1)?;
        let mut head = |n: usize| -> Result<Tensor, RlError> {
            let mut x = features.clone();
            for i in 0..n {
                x = dense(&x, next())?;
                if i + 1 < n {
                    x = act(x)?;
                }
            }
            Ok(x)
        };
        let logits = head(self.plan.pi.len())?;
        let value = head(self.plan.vf.len())?.squeeze(1)?;
        Ok((logits, value))
    }

    /// Batched forward on plain rows (`obs.len()` a multiple of `spec.len()`), no gradients kept.
    pub fn forward_rows(&self, obs: &[f32]) -> Result<(Vec<Vec<f32>>, Vec<f32>), RlError> {
        let rows = obs.len() / self.spec.len();
        let x = Tensor::from_slice(obs, (rows, self.spec.len()), &Device::Cpu)?;
        let (logits, value) = self.forward(&x)?;
        Ok((logits.detach().to_dtype(DType::F32)?.to_vec2()?, value.detach().to_vec1()?))
    }

    /// Action probabilities for one observation (softmax of the logits), computed on the
    /// plain-Rust fast path. Panics if `obs.len() != spec.len()`.
    pub fn probabilities(&self, obs: &[f32]) -> Vec<f32> {
        self.fast.probabilities(obs)
    }

    /// Logits for one observation, on the fast path. Panics if `obs.len() != spec.len()`.
    pub fn logits(&self, obs: &[f32]) -> Vec<f32> {
        self.fast.logits(obs)
    }

    /// The most probable action (the first on ties). Panics if `obs.len() != spec.len()`.
    pub fn greedy(&self, obs: &[f32]) -> usize {
        argmax(&self.fast.logits(obs))
    }

    /// Logits and the critic's value of one observation, on the fast path with one pass of the
    /// encoders. Panics if `obs.len() != spec.len()`.
    pub fn logits_and_value(&self, obs: &[f32]) -> (Vec<f32>, f32) {
        self.fast.logits_and_value(obs)
    }

    /// The critic's value of one observation, on the fast path.
    pub fn value(&self, obs: &[f32]) -> f32 {
        self.fast.value(obs)
    }

    pub(crate) fn fast(&self) -> &FastNet {
        &self.fast
    }
}

/// Index of the largest element (the first on ties; NaN never wins).
pub(crate) fn argmax(xs: &[f32]) -> usize {
    let mut best = 0;
    for (i, &x) in xs.iter().enumerate() {
        if x > xs[best] {
            best = i;
        }
    }
    best
}
