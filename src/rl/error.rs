//! The error type of the RL core.

use std::fmt;

/// Everything that can go wrong building, training, saving or loading a policy.
#[derive(Debug)]
pub enum RlError {
    /// A configuration that cannot describe a network or a training run.
    InvalidConfig(String),
    /// A checkpoint that does not fit what the caller expects (observation spec, action count).
    Mismatch {
        /// The mismatching field, e.g. `obs_spec.track_points`.
        field: String,
        /// The value the caller expects.
        expected: String,
        /// The value stored in the checkpoint.
        found: String,
    },
    /// Bytes that are not a readable checkpoint.
    Corrupt(String),
    /// A file could not be read or written.
    Io(std::io::Error),
    /// A tensor operation failed.
    Tensor(candle_core::Error),
}

impl fmt::Display for RlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RlError::InvalidConfig(m) => write!(f, "invalid configuration: {m}"),
            RlError::Mismatch { field, expected, found } => {
                write!(f, "checkpoint mismatch: {field} is {found} in the checkpoint, expected {expected}")
            }
            RlError::Corrupt(m) => write!(f, "corrupt checkpoint: {m}"),
            RlError::Io(e) => write!(f, "i/o error: {e}"),
            RlError::Tensor(e) => write!(f, "tensor error: {e}"),
        }
    }
}

impl std::error::Error for RlError {}

impl From<candle_core::Error> for RlError {
    fn from(e: candle_core::Error) -> Self {
        RlError::Tensor(e)
    }
}

impl From<std::io::Error> for RlError {
    fn from(e: std::io::Error) -> Self {
        RlError::Io(e)
    }
}
