//! Policy checkpoints (safetensors with JSON metadata) are loaded from files by the CLI and from
//! a fetch or file picker by the page, through `PolicySelector::from_bytes`; truncated, corrupt
//! or inconsistent bytes must be `RlError`s and never panics, and an accepted checkpoint must
//! give finite action probabilities and save again.
//! Body: `overtake::fuzz_entry::checkpoint`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = overtake::fuzz_entry::checkpoint(data);
});
