//! A safetensors file with its JSON header's keys in sorted order.
//!
//! `safetensors::serialize` takes the metadata as a `HashMap`, whose iteration order is seeded
//! afresh for every map, so the same checkpoint came out as different bytes from run to run (and
//! a retrained policy had another file hash though every weight was equal). Sorting the header
//! makes equal checkpoints equal bytes. The sorted header has the same members, so the same
//! length and data offsets: only the order of bytes within the header changes.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// The header: string metadata and one entry per tensor (dtype, shape, data offsets), each map
/// a `BTreeMap` so serialising it sorts the keys whatever serde_json's own map type is.
#[derive(Serialize, Deserialize)]
struct Header {
    #[serde(rename = "__metadata__", default, skip_serializing_if = "Option::is_none")]
    metadata: Option<BTreeMap<String, String>>,
    #[serde(flatten)]
    tensors: BTreeMap<String, serde_json::Value>,
}

/// `bytes` (a safetensors file) with its header rewritten in sorted key order; an error names
/// what is malformed (a file `safetensors::serialize` wrote never is).
pub fn with_sorted_header(mut bytes: Vec<u8>) -> Result<Vec<u8>, String> {
    let length: [u8; 8] = bytes
        .get(..8)
        .and_then(|b| b.try_into().ok())
        .ok_or_else(|| format!("{} bytes, too short for a safetensors header length", bytes.len()))?;
    let length = usize::try_from(u64::from_le_bytes(length)).map_err(|e| format!("header length: {e}"))?;
    let header = bytes
        .get(8..8usize.saturating_add(length))
        .ok_or_else(|| format!("header length {length} runs past the end ({} bytes)", bytes.len()))?;
    // safetensors pads the header with spaces to keep the data 8-byte aligned.
    let json_len = header.iter().rposition(|&b| b != b' ').map_or(0, |i| i + 1);
    let parsed: Header = serde_json::from_slice(&header[..json_len]).map_err(|e| format!("header: {e}"))?;
    let sorted = serde_json::to_vec(&parsed).map_err(|e| format!("header: {e}"))?;
    if sorted.len() != json_len {
        return Err(format!("sorted header is {} bytes, the original {json_len}", sorted.len()));
    }
    bytes[8..8 + json_len].copy_from_slice(&sorted);
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn file(keys: usize) -> Vec<u8> {
        let data: Vec<u8> = (0..8u8).collect();
        let view = safetensors::tensor::TensorView::new(safetensors::Dtype::F32, vec![2], &data).unwrap();
        let meta: HashMap<String, String> =
            (0..keys).map(|i| (format!("key{i:02}"), format!("value {i}"))).collect();
        safetensors::serialize([("w".to_owned(), view)], Some(meta)).unwrap()
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn files_whose_maps_iterate_differently_become_one_byte_string() {
        // Each HashMap gets its own hash keys: among 20 files of 12 keys some orders differ.
        let raw: Vec<Vec<u8>> = (0..20).map(|_| file(12)).collect();
        let sorted: Vec<Vec<u8>> = raw.iter().map(|b| with_sorted_header(b.clone()).unwrap()).collect();
        assert!(sorted.iter().all(|b| b == &sorted[0]));
        assert_eq!(sorted[0].len(), raw[0].len());
        // Still a safetensors file with the same tensor and metadata.
        let (_, meta) = safetensors::SafeTensors::read_metadata(&sorted[0]).unwrap();
        assert_eq!(meta.metadata().as_ref().unwrap()["key07"], "value 7");
        let tensors = safetensors::SafeTensors::deserialize(&sorted[0]).unwrap();
        assert_eq!(tensors.tensor("w").unwrap().data(), &(0..8u8).collect::<Vec<_>>()[..]);
        let text = String::from_utf8_lossy(&sorted[0]);
        let first = text.find("key00").unwrap();
        assert!((1..12).all(|i| text.find(&format!("key{i:02}")).unwrap() > first));
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_truncated_file_is_an_error_naming_the_length() {
        let bytes = file(3);
        assert!(with_sorted_header(bytes[..5].to_vec()).unwrap_err().contains("5 bytes"));
        assert!(
            with_sorted_header(bytes[..40].to_vec()).unwrap_err().contains("runs past the end (40 bytes)")
        );
    }
}
