//! Batch-1 inference in plain Rust: candle's per-op overhead dominates a single observation, and
//! plain loops need no thread pool, so rollout threads can share one copy of the weights.

use super::policy::{Activation, LayerShape, Plan};
use super::spec::ObsSpec;

#[derive(Clone, Debug)]
struct Dense {
    w: Vec<f32>,
    b: Vec<f32>,
    inp: usize,
}

#[derive(Clone, Debug)]
struct Conv {
    w: Vec<f32>,
    b: Vec<f32>,
    inp: usize,
    kernel: usize,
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

/// Dot product with eight accumulators, so the compiler can vectorise it.
fn dot(a: &[f32], b: &[f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    let (ac, bc) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f32 = ac.remainder().iter().zip(bc.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in ac.zip(bc) {
        for i in 0..8 {
            acc[i] += x[i] * y[i];
        }
    }
    acc.iter().sum::<f32>() + tail
}

impl Dense {
    fn apply(&self, x: &[f32], act: Option<Activation>) -> Vec<f32> {
        let mut y: Vec<f32> = self
            .b
            .iter()
            .enumerate()
            .map(|(o, b)| b + dot(&self.w[o * self.inp..(o + 1) * self.inp], x))
            .collect();
        activate(&mut y, act);
        y
    }
}

fn activate(y: &mut [f32], act: Option<Activation>) {
    match act {
        Some(Activation::Relu) => y.iter_mut().for_each(|v| *v = v.max(0.0)),
        Some(Activation::Tanh) => y.iter_mut().for_each(|v| *v = v.tanh()),
        None => {}
    }
}

impl FastNet {
    pub fn new(
        spec: &ObsSpec,
        plan: &Plan,
        act: Activation,
        stride: usize,
        params: &[(Vec<f32>, Vec<f32>)],
    ) -> FastNet {
        let mut it = plan.layers().zip(params);
        let mut dense = |n: usize| -> Vec<Dense> {
            (0..n)
                .filter_map(|_| it.next())
                .map(|(s, (w, b)): (&LayerShape, _)| Dense { w: w.clone(), b: b.clone(), inp: s.inp })
                .collect()
        };
        let ego = dense(plan.ego.len());
        let opponent = dense(plan.opponent.len());
        let conv = (0..plan.conv.len())
            .filter_map(|_| it.next())
            .map(|(s, (w, b))| Conv { w: w.clone(), b: b.clone(), inp: s.inp, kernel: s.kernel })
            .collect();
        let mut dense = |n: usize| -> Vec<Dense> {
            (0..n)
                .filter_map(|_| it.next())
                .map(|(s, (w, b))| Dense { w: w.clone(), b: b.clone(), inp: s.inp })
                .collect()
        };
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
                let out_ch = c.b.len();
                let mut y = vec![0.0f32; out_ch * out_len];
                for o in 0..out_ch {
                    for p in 0..out_len {
                        let mut acc = c.b[o];
                        for i in 0..c.inp {
                            let w = &c.w[(o * c.inp + i) * c.kernel..][..c.kernel];
                            let row = &x[i * len..][..len];
                            for (j, wj) in w.iter().enumerate() {
                                // Input index p·stride + j − pad; zero padding outside.
                                let q = (p * self.stride + j).wrapping_sub(pad);
                                if q < len {
                                    acc += wj * row[q];
                                }
                            }
                        }
                        y[o * out_len + p] = acc;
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
}

/// A numerically safe softmax (max subtracted first).
pub(crate) fn softmax(logits: &[f32]) -> Vec<f32> {
    let max = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let e: Vec<f32> = logits.iter().map(|l| (l - max).exp()).collect();
    let sum: f32 = e.iter().sum();
    e.into_iter().map(|v| v / sum).collect()
}
