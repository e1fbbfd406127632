//! Policy checkpoints as safetensors: the weights (f32, little-endian, named like
//! `ego.0.weight`) plus string metadata — format tag, observation spec (with its version), action
//! count, the caller's action library (opaque JSON), the network config, the PPO hyper-parameters
//! and the training env steps. Bytes in and out, so the browser can load one from a fetch.

use std::collections::HashMap;
use std::path::Path;

use safetensors::tensor::{Dtype, SafeTensors, TensorView};
use serde::de::DeserializeOwned;

use super::error::RlError;
use super::policy::{Plan, Policy, PolicyConfig};
use super::ppo::PpoConfig;
use super::spec::ObsSpec;

/// The `format` metadata value of this layout.
pub const FORMAT: &str = "overtake-policy/1";

/// A trained policy with what is needed to use it and to know where it came from.
#[derive(Debug)]
pub struct Checkpoint {
    /// The policy (its spec, action count and config are stored too).
    pub policy: Policy,
    /// The action library as JSON (e.g. the named cost-weight sets), opaque to this module.
    pub action_library: String,
    /// The hyper-parameters it was trained with, if known.
    pub ppo: Option<PpoConfig>,
    /// Environment steps it was trained for.
    pub env_steps: u64,
}

fn corrupt(m: impl Into<String>) -> RlError {
    RlError::Corrupt(m.into())
}

fn json<T: DeserializeOwned>(meta: &HashMap<String, String>, key: &str) -> Result<T, RlError> {
    let text = meta.get(key).ok_or_else(|| corrupt(format!("metadata `{key}` missing")))?;
    serde_json::from_str(text).map_err(|e| corrupt(format!("metadata `{key}`: {e}")))
}

impl Checkpoint {
    /// The checkpoint as safetensors bytes; equal checkpoints give equal bytes (the header's keys
    /// are sorted).
    pub fn to_bytes(&self) -> Result<Vec<u8>, RlError> {
        Checkpoint::bytes_of(&self.policy, &self.action_library, self.ppo.as_ref(), self.env_steps)
    }

    /// The bytes [`Checkpoint::to_bytes`] gives for these parts, without owning the policy (so a
    /// training run can save its policy mid-run and go on).
    pub fn bytes_of(
        p: &Policy,
        action_library: &str,
        ppo: Option<&PpoConfig>,
        env_steps: u64,
    ) -> Result<Vec<u8>, RlError> {
        let mut meta = HashMap::new();
        meta.insert("format".to_owned(), FORMAT.to_owned());
        meta.insert("obs_spec".to_owned(), to_json(&p.spec())?);
        meta.insert("actions".to_owned(), p.actions().to_string());
        meta.insert("action_library".to_owned(), action_library.to_owned());
        meta.insert("policy_config".to_owned(), to_json(p.config())?);
        if let Some(ppo) = ppo {
            meta.insert("ppo_config".to_owned(), to_json(ppo)?);
        }
        meta.insert("env_steps".to_owned(), env_steps.to_string());
        let params = p.named_params()?;
        let bytes: Vec<Vec<u8>> =
            params.iter().map(|(_, _, v)| v.iter().flat_map(|x| x.to_le_bytes()).collect()).collect();
        let mut views = Vec::new();
        for ((name, shape, _), data) in params.iter().zip(&bytes) {
            let view =
                TensorView::new(Dtype::F32, shape.clone(), data).map_err(|e| corrupt(e.to_string()))?;
            views.push((name.clone(), view));
        }
        let bytes = safetensors::serialize(views, Some(meta)).map_err(|e| corrupt(e.to_string()))?;
        super::sorted_header::with_sorted_header(bytes).map_err(corrupt)
    }

    /// Reads a checkpoint and checks that it fits `spec` and `actions`; a mismatch names the
    /// field and both values, unreadable bytes give [`RlError::Corrupt`].
    pub fn from_bytes(bytes: &[u8], spec: &ObsSpec, actions: usize) -> Result<Checkpoint, RlError> {
        let c = Checkpoint::from_bytes_unchecked(bytes)?;
        c.check(spec, actions)?;
        Ok(c)
    }

    /// Whether the checkpoint's policy reads observations of `spec` and has `actions` actions;
    /// the error names the first field that differs.
    pub fn check(&self, spec: &ObsSpec, actions: usize) -> Result<(), RlError> {
        let s = self.policy.spec();
        let fields = [
            ("obs_spec.version", spec.version as usize, s.version as usize),
            ("obs_spec.ego", spec.ego, s.ego),
            ("obs_spec.opponent", spec.opponent, s.opponent),
            ("obs_spec.track_channels", spec.track_channels, s.track_channels),
            ("obs_spec.track_points", spec.track_points, s.track_points),
            ("actions", actions, self.policy.actions()),
        ];
        for (field, expected, found) in fields {
            if expected != found {
                return Err(RlError::Mismatch {
                    field: field.to_owned(),
                    expected: expected.to_string(),
                    found: found.to_string(),
                });
            }
        }
        Ok(())
    }

    /// Reads a checkpoint whatever its spec and action count (e.g. to inspect it).
    pub fn from_bytes_unchecked(bytes: &[u8]) -> Result<Checkpoint, RlError> {
        let (_, header) = SafeTensors::read_metadata(bytes).map_err(|e| corrupt(e.to_string()))?;
        let tensors = SafeTensors::deserialize(bytes).map_err(|e| corrupt(e.to_string()))?;
        let meta = header.metadata().clone().ok_or_else(|| corrupt("no metadata"))?;
        match meta.get("format") {
            Some(f) if f == FORMAT => {}
            other => return Err(corrupt(format!("format is {other:?}, expected {FORMAT:?}"))),
        }
        let spec: ObsSpec = json(&meta, "obs_spec")?;
        let actions: usize = json(&meta, "actions")?;
        let config: PolicyConfig = json(&meta, "policy_config")?;
        let ppo: Option<PpoConfig> =
            meta.contains_key("ppo_config").then(|| json(&meta, "ppo_config")).transpose()?;
        let env_steps: u64 = json(&meta, "env_steps")?;
        let action_library = meta.get("action_library").cloned().unwrap_or_default();
        let plan = Plan::new(&spec, actions, &config).map_err(|e| corrupt(e.to_string()))?;
        let read = |name: String, shape: Vec<usize>| -> Result<Vec<f32>, RlError> {
            let t = tensors.tensor(&name).map_err(|_| corrupt(format!("tensor `{name}` missing")))?;
            if t.dtype() != Dtype::F32 || t.shape() != shape.as_slice() {
                return Err(corrupt(format!(
                    "tensor `{name}` is {:?} {:?}, expected F32 {shape:?}",
                    t.dtype(),
                    t.shape()
                )));
            }
            let values: Vec<f32> =
                t.data().chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
            // Training never writes a non-finite weight; one here is a damaged file, and it would
            // turn every probability into NaN.
            if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(corrupt(format!("tensor `{name}` value {i} is {v}, weights must be finite")));
            }
            Ok(values)
        };
        let mut params = Vec::new();
        for l in plan.layers() {
            let w = read(format!("{}.weight", l.name), l.weight_shape())?;
            let b = read(format!("{}.bias", l.name), vec![l.out])?;
            params.push((w, b));
        }
        if tensors.len() != 2 * params.len() {
            return Err(corrupt(format!("{} tensors, expected {}", tensors.len(), 2 * params.len())));
        }
        let policy = Policy::from_params(spec, actions, config, plan, params)?;
        Ok(Checkpoint { policy, action_library, ppo, env_steps })
    }

    /// Writes the checkpoint to a file (native; there is no filesystem in the browser).
    pub fn save(&self, path: &Path) -> Result<(), RlError> {
        Ok(std::fs::write(path, self.to_bytes()?)?)
    }

    /// Reads and checks a checkpoint file, as [`Checkpoint::from_bytes`].
    pub fn load(path: &Path, spec: &ObsSpec, actions: usize) -> Result<Checkpoint, RlError> {
        Checkpoint::from_bytes(&std::fs::read(path)?, spec, actions)
    }
}

fn to_json<T: serde::Serialize + ?Sized>(v: &T) -> Result<String, RlError> {
    serde_json::to_string(v).map_err(|e| corrupt(e.to_string()))
}
