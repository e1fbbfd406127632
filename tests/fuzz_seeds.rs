//! Replays the fuzz seed corpus (`fuzz/seeds/<target>/`) and every minimised crash
//! (`fuzz/regressions/<target>/`) through the fuzz targets' bodies in `overtake::fuzz_entry`, so
//! a crash the fuzzer once found stays fixed without nightly or cargo-fuzz. Every input must
//! return (Ok or Err) without panicking; seeds named `valid_*` must be accepted, and
//! `regenerate_checkpoint_seeds` (ignored) rewrites the checkpoint seeds.
#![cfg(not(target_arch = "wasm32"))] // reads files: native only

use std::fs;
use std::path::{Path, PathBuf};

use overtake::fuzz_entry;
use overtake::rl::checkpoint::Checkpoint;
use overtake::rl::observation::RACE_SPEC;
use overtake::rl::race_env::paper_library;
use overtake::rl::{ObsSpec, Policy, PolicyConfig};

/// A fuzz target's body: Ok, or the loader's error message.
type Body = fn(&[u8]) -> Result<(), String>;

/// Each target, its body, and the fewest seeds (valid ones among them) its directory holds.
const TARGETS: [(&str, Body, usize, usize); 5] = [
    ("link_decoder", fuzz_entry::link_decoder, 8, 4),
    ("track_csv", fuzz_entry::track_csv, 9, 4),
    ("track_json", fuzz_entry::track_json, 8, 3),
    ("vehicle_json", fuzz_entry::vehicle_json, 8, 3),
    ("checkpoint", fuzz_entry::checkpoint, 5, 2),
];

fn fuzz_dir(sub: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz").join(sub)
}

/// The files of `dir`, sorted; none when it does not exist.
fn files(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = fs::read_dir(dir) else { return Vec::new() };
    let mut files: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).filter(|p| p.is_file()).collect();
    files.sort();
    files
}

fn is_valid_seed(path: &Path) -> bool {
    path.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with("valid_"))
}

#[test]
fn every_seed_returns_and_the_valid_ones_are_accepted() {
    for (target, body, min_files, min_valid) in TARGETS {
        let seeds = files(&fuzz_dir("seeds").join(target));
        assert!(seeds.len() >= min_files, "{target}: {} seeds, expected at least {min_files}", seeds.len());
        let mut valid = 0;
        for path in &seeds {
            let result = body(&fs::read(path).unwrap());
            if is_valid_seed(path) {
                result.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                valid += 1;
            }
        }
        assert!(valid >= min_valid, "{target}: {valid} valid_* seeds, expected at least {min_valid}");
        assert!(valid < seeds.len(), "{target}: no near-valid (rejected) seed");
    }
}

#[test]
fn near_valid_seeds_are_rejected_with_a_message() {
    for (target, body, ..) in TARGETS {
        for path in files(&fuzz_dir("seeds").join(target)).iter().filter(|p| !is_valid_seed(p)) {
            let name = path.file_name().unwrap().to_string_lossy();
            if name.starts_with("near_") {
                let error = body(&fs::read(path).unwrap()).expect_err(&path.display().to_string());
                assert!(error.len() > 10, "{}: message {error:?}", path.display());
            }
        }
    }
}

#[test]
fn every_minimised_crash_returns() {
    let mut replayed = 0;
    for (target, body, ..) in TARGETS {
        for path in files(&fuzz_dir("regressions").join(target)) {
            // Ok or Err are both fine: the crash was a panic, and returning at all is the fix.
            let _ = body(&fs::read(&path).unwrap());
            replayed += 1;
        }
    }
    let on_disk: usize = TARGETS.iter().map(|(t, ..)| files(&fuzz_dir("regressions").join(t)).len()).sum();
    assert_eq!(replayed, on_disk);
}

/// The shipped policy (too large for a seed, 233 KB) passes the checkpoint target's checks,
/// including the finite-weights one the fuzzer's NaN checkpoint brought in.
#[test]
fn the_shipped_policy_passes_the_checkpoint_target() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("www/policies/overtake-rl.safetensors");
    fuzz_entry::checkpoint(&fs::read(path).unwrap()).unwrap();
}

/// The seed checkpoints: a tiny network for the racing spec (a few KB; the shipped policy is
/// 233 KB), and near-valid variants the selector must reject.
fn tiny_checkpoint(spec: ObsSpec, actions: usize, library: &str) -> Vec<u8> {
    let config = PolicyConfig {
        ego_hidden: vec![4],
        opponent_hidden: vec![2],
        track_conv_channels: vec![2],
        track_kernel: 3,
        track_stride: 4,
        track_out: 4,
        head_hidden: vec![6],
        ..PolicyConfig::default()
    };
    let policy = Policy::new(spec, actions, config, 3).unwrap();
    let checkpoint = Checkpoint { policy, action_library: library.to_owned(), ppo: None, env_steps: 1000 };
    checkpoint.to_bytes().unwrap()
}

#[test]
#[ignore = "rewrites fuzz/seeds/checkpoint; run with --ignored after a checkpoint format change"]
fn regenerate_checkpoint_seeds() {
    let dir = fuzz_dir("seeds").join("checkpoint");
    fs::create_dir_all(&dir).unwrap();
    let library = serde_json::to_string(&paper_library()).unwrap();
    let valid = tiny_checkpoint(RACE_SPEC, 3, &library);
    let two = serde_json::to_string(&paper_library()[..2]).unwrap();
    let short_track = ObsSpec { track_points: 16, ..RACE_SPEC };
    let files: [(&str, Vec<u8>); 6] = [
        ("valid_tiny_paper_library.safetensors", valid.clone()),
        ("valid_tiny_two_actions.safetensors", tiny_checkpoint(RACE_SPEC, 2, &two)),
        ("near_library_too_short.safetensors", tiny_checkpoint(RACE_SPEC, 3, &two)),
        ("near_other_spec.safetensors", tiny_checkpoint(short_track, 3, &library)),
        ("near_truncated.safetensors", valid[..valid.len() * 2 / 3].to_vec()),
        ("near_header_only.safetensors", valid[..8 + header_len(&valid)].to_vec()),
    ];
    for (name, bytes) in files {
        fs::write(dir.join(name), bytes).unwrap();
    }
}

/// The length of a safetensors header (its first 8 bytes, little-endian).
fn header_len(bytes: &[u8]) -> usize {
    u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize
}
