//! Scenario links (`v1.t=…;seed=…`) arrive from a URL hash anyone can edit, so the decoder must
//! reject every malformed or out-of-range link with a `LinkError` and never panic; a link it
//! accepts must survive `decode(encode(s)) == s` bit for bit, or a shared run would not replay.
//! Body: `overtake::fuzz_entry::link_decoder`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = overtake::fuzz_entry::link_decoder(data);
});
