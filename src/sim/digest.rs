//! A 64-bit FNV-1a hash of a run's state trace: equal digests mean bit-identical runs.

/// FNV-1a over the little-endian bytes written to it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Digest {
    hash: u64,
}

impl Default for Digest {
    fn default() -> Digest {
        Digest::new()
    }
}

impl Digest {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    /// An empty digest.
    pub fn new() -> Digest {
        Digest { hash: Digest::OFFSET }
    }

    /// Adds `bytes`.
    pub fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.hash = (self.hash ^ u64::from(b)).wrapping_mul(Digest::PRIME);
        }
    }

    /// Adds an integer.
    pub fn write_u64(&mut self, x: u64) {
        self.write(&x.to_le_bytes());
    }

    /// Adds a float by its bits (so −0.0 and 0.0 differ, as bit-identity requires).
    pub fn write_f64(&mut self, x: f64) {
        self.write_u64(x.to_bits());
    }

    /// The hash.
    pub fn value(&self) -> u64 {
        self.hash
    }

    /// The hash as 16 lowercase hex digits.
    pub fn hex(&self) -> String {
        format!("{:016x}", self.hash)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn fnv1a_reference_values() {
        // The FNV-1a 64 test vectors: "" and "a" and "foobar".
        assert_eq!(Digest::new().value(), 0xcbf29ce484222325);
        let mut d = Digest::new();
        d.write(b"a");
        assert_eq!(d.value(), 0xaf63dc4c8601ec8c);
        let mut d = Digest::new();
        d.write(b"foobar");
        assert_eq!(d.hex(), "85944171f73967e8");
    }
}
