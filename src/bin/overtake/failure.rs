//! How a subcommand fails: a one-line message and the process exit code.

use crate::args::EXIT_USAGE;

/// Exit code for a failure at run time (e.g. a busy port), as opposed to bad input.
pub const EXIT_RUNTIME: i32 = 1;

/// A subcommand's error: printed as one line, then the process exits with `code`.
#[derive(Debug)]
pub struct Failure {
    /// Process exit code.
    pub code: i32,
    /// One-line description naming the flag, file or value at fault.
    pub message: String,
}

impl Failure {
    /// Bad flags, files or values: exit code 2.
    pub fn usage(message: impl Into<String>) -> Failure {
        Failure { code: EXIT_USAGE, message: message.into() }
    }

    /// A failure while running: exit code 1.
    pub fn runtime(message: impl Into<String>) -> Failure {
        Failure { code: EXIT_RUNTIME, message: message.into() }
    }
}

impl From<String> for Failure {
    fn from(message: String) -> Failure {
        Failure::usage(message)
    }
}

impl From<&str> for Failure {
    fn from(message: &str) -> Failure {
        Failure::usage(message)
    }
}
