//! Batch-1 inference in plain Rust: candle's per-op overhead dominates a single observation, and
//! plain loops need no thread pool, so rollout threads can share one copy of the weights.

use super::policy::{Activation, Plan};
use super::spec::ObsSpec;

/// A dense layer with its weight stored transposed (`[inp, out]`), so the batch-1 product is a
/// sum of scaled weight rows: contiguous and vectorisable, and zero inputs (about half of them
/// after a ReLU, all of a conv's padding) are skipped outright.
#[derive(Clone, Debug)]
struct Dense {
    wt: Vec<f32>,
    b: Vec<f32>,
}

/// A conv layer as a dense layer over its `inp × kernel` input window.
#[derive(Clone, Debug)]
struct Conv {
    dense: Dense,
    inp: usize,
    kernel: usize,
}

impl Dense {
    /// From a row-major `[out, inp]` weight.
    fn new(w: &[f32], b: &[f32], inp: usize) -> Dense {
        let out = b.len();
        let mut wt = vec![0.0f32; w.len()];
        for o in 0..out {
            for i in 0..inp {
                wt[i * out + o] = w[o * inp + i];
            }
        }
        Dense { wt, b: b.to_vec() }
    }

    /// y = b + Σᵢ xᵢ·Wᵀᵢ into `y` (resized to the output width).
    fn apply_into(&self, x: &[f32], y: &mut Vec<f32>) {
        let out = self.b.len();
        y.clear();
        y.extend_from_slice(&self.b);
        for (row, &xi) in self.wt.chunks_exact(out).zip(x) {
            if xi != 0.0 {
                y.iter_mut().zip(row).for_each(|(yo, w)| *yo += xi * w);
            }
        }
    }

    fn apply(&self, x: &[f32], act: Option<Activation>) -> Vec<f32> {
        let mut y = Vec::with_capacity(self.b.len());
        self.apply_into(x, &mut y);
        activate(&mut y, act);
        y
    }
}

fn activate(y: &mut [f32], act: Option<Activation>) {
    match act {
        Some(Activation::Relu) => y.iter_mut().for_each(|v| *v = v.max(0.0)),
        // libm, not std: std's tanh and exp call the platform's maths library natively but a
        // Rust port in wasm, and a choice near a tie must be the same on the page and natively.
        Some(Activation::Tanh) => y.iter_mut().for_each(|v| *v = libm::tanhf(*v)),
        None => {}
    }
}

/// Plain copies of every layer, in the plan's blocks.
#[derive(Clone, Debug)]
pub(crate) struct FastNet {
    spec: ObsSpec,
    act: Activation,
    stride: usize,
    ego: Vec<Dense>,
    opponent: Vec<Dense>,
    conv: Vec<Conv>,
    track_fc: Option<Dense>,
    pi: Vec<Dense>,
    vf: Vec<Dense>,
}

impl FastNet {
    /// From the weights and biases in plan order.
    pub fn new(
        spec: &ObsSpec,
        plan: &Plan,
        act: Activation,
        stride: usize,
        params: &[(Vec<f32>, Vec<f32>)],
    ) -> FastNet {
        let mut layers = plan.layers().zip(params).map(|(s, (w, b))| (s.inp * s.kernel.max(1), w, b));
        let mut dense = |n: usize| -> Vec<Dense> {
            (0..n).filter_map(|_| layers.next()).map(|(inp, w, b)| Dense::new(w, b, inp)).collect()
        };
        let ego = dense(plan.ego.len());
        let opponent = dense(plan.opponent.len());
        let conv = dense(plan.conv.len())
            .into_iter()
            .zip(&plan.conv)
            .map(|(d, s)| Conv { dense: d, inp: s.inp, kernel: s.kernel })
            .collect();
        let track_fc = dense(usize::from(plan.track_fc.is_some())).pop();
        let pi = dense(plan.pi.len());
        let vf = dense(plan.vf.len());
        FastNet { spec: *spec, act, stride, ego, opponent, conv, track_fc, pi, vf }
    }

    /// The concatenated encoder features of one observation.
    fn features(&self, obs: &[f32]) -> Vec<f32> {
        let s = &self.spec;
        assert_eq!(obs.len(), s.len(), "observation length");
        let mut features = Vec::new();
        for (offset, width, block) in [(0, s.ego, &self.ego), (s.ego, s.opponent, &self.opponent)] {
            let mut x = obs[offset..offset + width].to_vec();
            for l in block {
                x = l.apply(&x, Some(self.act));
            }
            features.extend_from_slice(&x);
        }
        if s.track_len() > 0 {
            let (mut x, mut len) = (obs[s.track_offset()..].to_vec(), s.track_points);
            for c in &self.conv {
                let pad = c.kernel / 2;
                let out_len = (len + 2 * pad - c.kernel) / self.stride + 1;
                let out_ch = c.dense.b.len();
                let mut col = vec![0.0f32; c.inp * c.kernel];
                let mut out = Vec::with_capacity(out_ch);
                let mut y = vec![0.0f32; out_ch * out_len];
                for p in 0..out_len {
                    // The zero-padded input window of output position p (input index
                    // p·stride + j − pad), then one dense product over it.
                    for i in 0..c.inp {
                        for j in 0..c.kernel {
                            let q = (p * self.stride + j).wrapping_sub(pad);
                            col[i * c.kernel + j] = if q < len { x[i * len + q] } else { 0.0 };
                        }
                    }
                    c.dense.apply_into(&col, &mut out);
                    for (o, v) in out.iter().enumerate() {
                        y[o * out_len + p] = *v;
                    }
                }
                activate(&mut y, Some(self.act));
                (x, len) = (y, out_len);
            }
            if let Some(fc) = &self.track_fc {
                x = fc.apply(&x, Some(self.act));
            }
            features.extend_from_slice(&x);
        }
        features
    }

    fn head(&self, layers: &[Dense], mut x: Vec<f32>) -> Vec<f32> {
        for (i, l) in layers.iter().enumerate() {
            x = l.apply(&x, (i + 1 < layers.len()).then_some(self.act));
        }
        x
    }

    /// The policy logits of one observation.
    pub fn logits(&self, obs: &[f32]) -> Vec<f32> {
        self.head(&self.pi, self.features(obs))
    }

    /// The softmax of the logits.
    pub fn probabilities(&self, obs: &[f32]) -> Vec<f32> {
        softmax(&self.logits(obs))
    }

    /// The value estimate of one observation.
    pub fn value(&self, obs: &[f32]) -> f32 {
        self.head(&self.vf, self.features(obs))[0]
    }

    /// The logits and the value of one observation, from one pass of the encoders.
    pub fn logits_and_value(&self, obs: &[f32]) -> (Vec<f32>, f32) {
        let features = self.features(obs);
        (self.head(&self.pi, features.clone()), self.head(&self.vf, features)[0])
    }
}

/// A numerically safe softmax (max subtracted first).
pub(crate) fn softmax(logits: &[f32]) -> Vec<f32> {
    let max = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let e: Vec<f32> = logits.iter().map(|l| libm::expf(l - max)).collect();
    let sum: f32 = e.iter().sum();
    e.into_iter().map(|v| v / sum).collect()
}
