//! The RL core's numbers: GAE and the PPO losses against hand-computed values, the batch-1 fast
//! path against the candle graph, and checkpoints (bit-equal round trip, mismatch and corruption
//! errors). Natively and in Node.

use candle_core::{Device, Tensor, Var};
use overtake::rl::checkpoint::Checkpoint;
use overtake::rl::gae::{gae, normalize};
use overtake::rl::loss::{clipped_surrogate, log_prob_entropy, value_loss};
use overtake::rl::{ObsSpec, Policy, PolicyConfig, PpoConfig, RlError};
use overtake::rng::Rng;
use wasm_bindgen_test::wasm_bindgen_test;

const RACING: ObsSpec = ObsSpec { version: 1, ego: 7, opponent: 4, track_channels: 6, track_points: 32 };

fn close(a: &[f32], b: &[f32], tol: f32) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() <= tol, "{a:?} vs {b:?}");
    }
}

fn random_obs(rng: &mut Rng, n: usize) -> Vec<f32> {
    (0..n).map(|_| rng.uniform(-1.0, 1.0) as f32).collect()
}

#[wasm_bindgen_test(unsupported = test)]
fn gae_cuts_at_a_terminal_and_bootstraps_a_truncation() {
    // Steps 0..5, terminal after step 1, truncation after step 3 (final state worth 2.0), the
    // rollout ends mid-episode after step 4 (next state worth 0.7). γ = 0.9, λ = 0.8, γλ = 0.72.
    let rewards = [1.0; 5];
    let values = [0.5, 0.4, 0.3, 0.2, 0.1];
    let next_values = [0.4, 9.0, 0.2, 2.0, 0.7]; // 9.0 after the terminal must be ignored
    let terminated = [false, true, false, false, false];
    let done = [false, true, false, true, false];
    let (adv, ret) = gae(&rewards, &values, &next_values, &terminated, &done, 0.9, 0.8);
    // t4: 1 + 0.9·0.7 − 0.1 = 1.53
    // t3: 1 + 0.9·2.0 − 0.2 = 2.6 (nothing carried across the truncation)
    // t2: 1 + 0.9·0.2 − 0.3 = 0.88, + 0.72·2.6 = 2.752
    // t1: 1 − 0.4 = 0.6 (terminal: no bootstrap)
    // t0: 1 + 0.9·0.4 − 0.5 = 0.86, + 0.72·0.6 = 1.292
    close(&adv, &[1.292, 0.6, 2.752, 2.6, 1.53], 1e-6);
    close(&ret, &[1.792, 1.0, 3.052, 2.8, 1.63], 1e-6);
    let mut a = vec![1.0, 2.0, 3.0];
    normalize(&mut a);
    close(&a, &[-1.2247449, 0.0, 1.2247449], 1e-6);
}

#[wasm_bindgen_test(unsupported = test)]
fn clipped_surrogate_and_value_loss_match_hand_values() {
    let dev = &Device::Cpu;
    // Ratios 2, 1, 0.5 with advantages 1, −1, −2 and ε = 0.2:
    // min(2, 1.2) = 1.2; min(−1, −1) = −1; min(−1, 0.8·−2 = −1.6) = −1.6 → loss = 1.4/3.
    let logp =
        Var::from_tensor(&Tensor::new(&[0.5f32.ln(), 0.3f32.ln(), 0.2f32.ln()], dev).unwrap()).unwrap();
    let old = Tensor::new(&[0.25f32.ln(), 0.3f32.ln(), 0.4f32.ln()], dev).unwrap();
    let adv = Tensor::new(&[1.0f32, -1.0, -2.0], dev).unwrap();
    let loss = clipped_surrogate(logp.as_tensor(), &old, &adv, 0.2).unwrap();
    assert!((loss.to_scalar::<f32>().unwrap() - 1.4 / 3.0).abs() < 1e-6);
    // Only the unclipped middle sample carries a gradient: −r·A/3 = 1/3.
    let grads = loss.backward().unwrap();
    let g: Vec<f32> = grads.get(logp.as_tensor()).unwrap().to_vec1().unwrap();
    close(&g, &[0.0, 1.0 / 3.0, 0.0], 1e-6);

    let value = Tensor::new(&[1.0f32, 3.0], dev).unwrap();
    let old_v = Tensor::new(&[0.0f32, 2.5], dev).unwrap();
    let ret = Tensor::new(&[2.0f32, 2.0], dev).unwrap();
    let plain = value_loss(&value, &old_v, &ret, None).unwrap().to_scalar::<f32>().unwrap();
    assert_eq!(plain, 1.0);
    // Clipped to ±0.5 around the old values: 0.5 and 3.0 → max(1, 2.25) and max(1, 1).
    let clipped = value_loss(&value, &old_v, &ret, Some(0.5)).unwrap().to_scalar::<f32>().unwrap();
    assert!((clipped - 1.625).abs() < 1e-6);

    let logits = Tensor::new(&[[0.0f32, 0.0], [0.0, 2.0f32.ln()]], dev).unwrap();
    let actions = Tensor::new(&[0u32, 1], dev).unwrap();
    let (lp, ent) = log_prob_entropy(&logits, &actions).unwrap();
    close(&lp.to_vec1::<f32>().unwrap(), &[0.5f32.ln(), (2.0f32 / 3.0).ln()], 1e-6);
    let h2 = -(1.0f32 / 3.0 * (1.0f32 / 3.0).ln() + 2.0 / 3.0 * (2.0f32 / 3.0).ln());
    assert!((ent.to_scalar::<f32>().unwrap() - (2.0f32.ln() + h2) / 2.0).abs() < 1e-6);
}

#[wasm_bindgen_test(unsupported = test)]
fn fast_path_matches_the_candle_graph_for_every_block_layout() {
    let mut rng = Rng::new(11);
    let specs = [
        RACING,
        ObsSpec { version: 1, ego: 4, opponent: 0, track_channels: 0, track_points: 0 },
        ObsSpec { version: 1, ego: 0, opponent: 3, track_channels: 2, track_points: 9 },
    ];
    for (i, spec) in specs.into_iter().enumerate() {
        let mut config = PolicyConfig::default();
        if i == 2 {
            config.activation = overtake::rl::Activation::Tanh;
            config.track_out = 0;
        }
        let policy = Policy::new(spec, 5, config, 3).unwrap();
        let obs = random_obs(&mut rng, 4 * spec.len());
        let (logits, values) = policy.forward_rows(&obs).unwrap();
        for (row, o) in obs.chunks(spec.len()).enumerate() {
            close(&policy.logits(o), &logits[row], 1e-5);
            assert!((policy.value(o) - values[row]).abs() < 1e-5);
            let p = policy.probabilities(o);
            assert!((p.iter().sum::<f32>() - 1.0).abs() < 1e-5);
            // Small output gain: near-uniform initial policy.
            assert!(p.iter().all(|&q| (q - 0.2).abs() < 0.05), "{p:?}");
            let best = policy.greedy(o);
            assert!(p.iter().all(|&q| q <= p[best]));
        }
    }
    assert!(
        Policy::new(
            ObsSpec { version: 1, ego: 0, opponent: 0, track_channels: 0, track_points: 0 },
            3,
            PolicyConfig::default(),
            0
        )
        .is_err()
    );
    let tiny_track = ObsSpec { version: 1, ego: 1, opponent: 0, track_channels: 1, track_points: 0 };
    assert!(Policy::new(tiny_track, 3, PolicyConfig::default(), 0).is_ok());
}

fn checkpoint() -> Checkpoint {
    let policy = Policy::new(RACING, 3, PolicyConfig::default(), 5).unwrap();
    Checkpoint {
        policy,
        action_library: r#"[{"name":"NR","raceline":1.0},{"name":"AG"},{"name":"CD"}]"#.to_owned(),
        ppo: Some(PpoConfig::default()),
        env_steps: 123_456,
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn checkpoint_round_trip_gives_bit_equal_logits() {
    let saved = checkpoint();
    let bytes = saved.to_bytes().unwrap();
    let loaded = Checkpoint::from_bytes(&bytes, &RACING, 3).unwrap();
    assert_eq!(loaded.action_library, saved.action_library);
    assert_eq!(loaded.env_steps, 123_456);
    assert_eq!(loaded.ppo, saved.ppo);
    assert_eq!(loaded.policy.config(), saved.policy.config());
    let obs = random_obs(&mut Rng::new(2), 8 * RACING.len());
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let (a, va) = saved.policy.forward_rows(&obs).unwrap();
    let (b, vb) = loaded.policy.forward_rows(&obs).unwrap();
    assert_eq!(bits(&va), bits(&vb));
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(bits(x), bits(y));
    }
    for o in obs.chunks(RACING.len()) {
        assert_eq!(bits(&saved.policy.logits(o)), bits(&loaded.policy.logits(o)));
    }
    // Saving again keeps every parameter (the metadata's key order is a HashMap's, so the bytes
    // themselves may differ).
    let again = Checkpoint::from_bytes(&loaded.to_bytes().unwrap(), &RACING, 3).unwrap();
    assert!(again.policy.named_params().unwrap() == saved.policy.named_params().unwrap());
}

#[wasm_bindgen_test(unsupported = test)]
fn a_mismatching_checkpoint_names_the_field_and_both_values() {
    let bytes = checkpoint().to_bytes().unwrap();
    let short = ObsSpec { track_points: 16, ..RACING };
    let err = Checkpoint::from_bytes(&bytes, &short, 3).unwrap_err();
    assert!(matches!(err, RlError::Mismatch { .. }));
    assert_eq!(
        err.to_string(),
        "checkpoint mismatch: obs_spec.track_points is 32 in the checkpoint, expected 16"
    );
    let newer = ObsSpec { version: 2, ..RACING };
    let err = Checkpoint::from_bytes(&bytes, &newer, 3).unwrap_err().to_string();
    assert_eq!(err, "checkpoint mismatch: obs_spec.version is 1 in the checkpoint, expected 2");
    let err = Checkpoint::from_bytes(&bytes, &RACING, 5).unwrap_err().to_string();
    assert_eq!(err, "checkpoint mismatch: actions is 3 in the checkpoint, expected 5");
}

#[wasm_bindgen_test(unsupported = test)]
fn corrupt_checkpoints_are_errors_not_panics() {
    let bytes = checkpoint().to_bytes().unwrap();
    let check = |b: &[u8]| match Checkpoint::from_bytes(b, &RACING, 3) {
        Err(RlError::Corrupt(_)) | Err(RlError::Mismatch { .. }) | Ok(_) => {}
        Err(e) => panic!("unexpected error kind: {e}"),
    };
    // Every truncation near the header, then coarser ones through the data.
    for n in (0..600).chain((600..bytes.len()).step_by(997)) {
        assert!(Checkpoint::from_bytes(&bytes[..n], &RACING, 3).is_err(), "truncated to {n} bytes");
    }
    // Flipped bytes anywhere in the header (and a few in the data, which stay readable).
    let mut rng = Rng::new(9);
    for _ in 0..400 {
        let mut b = bytes.clone();
        let at = rng.below(700.min(b.len() as u64)) as usize;
        b[at] ^= 1 << rng.below(8);
        check(&b);
    }
    assert!(Checkpoint::from_bytes(b"not a checkpoint at all", &RACING, 3).is_err());
    assert!(Checkpoint::from_bytes(&[], &RACING, 3).is_err());
    let err = Checkpoint::from_bytes(&[255; 16], &RACING, 3).unwrap_err();
    assert!(err.to_string().starts_with("corrupt checkpoint"), "{err}");
}

/// Found by the `checkpoint` fuzz target (fuzz/regressions/checkpoint/nan_weight_gives_nan_probabilities):
/// flipped bits in the data made a weight NaN, the checkpoint loaded, and every action
/// probability was NaN.
#[wasm_bindgen_test(unsupported = test)]
fn checkpoint_with_a_nan_weight_is_rejected_naming_the_tensor() {
    let mut bytes = checkpoint().to_bytes().unwrap();
    let header_len = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
    let header: serde_json::Value = serde_json::from_slice(&bytes[8..8 + header_len]).unwrap();
    let start = header["ego.1.weight"]["data_offsets"][0].as_u64().unwrap() as usize;
    let at = 8 + header_len + start + 4 * 5; // value 5
    for (value, shown) in [(f32::NAN, "NaN"), (f32::INFINITY, "inf")] {
        bytes[at..at + 4].copy_from_slice(&value.to_le_bytes());
        let err = Checkpoint::from_bytes(&bytes, &RACING, 3).unwrap_err().to_string();
        let expected = format!("tensor `ego.1.weight` value 5 is {shown}, weights must be finite");
        assert!(err.starts_with("corrupt checkpoint") && err.contains(&expected), "{err}");
    }
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn checkpoint_files_round_trip() {
    let dir = std::env::temp_dir().join(format!("overtake-ckpt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("policy.safetensors");
    let saved = checkpoint();
    saved.save(&path).unwrap();
    let loaded = Checkpoint::load(&path, &RACING, 3).unwrap();
    let o = random_obs(&mut Rng::new(4), RACING.len());
    assert_eq!(saved.policy.probabilities(&o), loaded.policy.probabilities(&o));
    assert!(matches!(Checkpoint::load(&dir.join("missing"), &RACING, 3), Err(RlError::Io(_))));
    std::fs::remove_dir_all(&dir).unwrap();
}
