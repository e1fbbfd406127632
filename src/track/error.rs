use std::fmt;

/// Where in an input file a problem sits.
#[derive(Clone, Debug, PartialEq)]
pub enum Location {
    /// The file as a whole.
    File,
    /// A 1-based line of a text file, optionally one named column of it.
    Line {
        /// 1-based line number.
        line: usize,
        /// Column name, when the problem is in one column.
        column: Option<String>,
    },
    /// One row of a JSON track's `points` array (0-based), optionally one named column.
    Point {
        /// 0-based index into `points`.
        index: usize,
        /// Column name, when the problem is in one column.
        column: Option<String>,
    },
}

/// Why a track file was rejected, with the file label and the place in it.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackError {
    /// Name of the file or input the error is about (as given by the caller).
    pub file: String,
    /// Where in the file.
    pub location: Location,
    /// What is wrong, in words that name the offending value.
    pub message: String,
}

impl TrackError {
    /// An error about the whole file.
    pub fn file(file: &str, message: impl Into<String>) -> TrackError {
        TrackError { file: file.to_owned(), location: Location::File, message: message.into() }
    }

    /// An error at a 1-based `line`, optionally in the named `column`.
    pub fn line(file: &str, line: usize, column: Option<&str>, message: impl Into<String>) -> TrackError {
        TrackError {
            file: file.to_owned(),
            location: Location::Line { line, column: column.map(str::to_owned) },
            message: message.into(),
        }
    }

    /// An error at JSON point `index`, optionally in the named `column`.
    pub fn point(file: &str, index: usize, column: Option<&str>, message: impl Into<String>) -> TrackError {
        TrackError {
            file: file.to_owned(),
            location: Location::Point { index, column: column.map(str::to_owned) },
            message: message.into(),
        }
    }
}

impl fmt::Display for TrackError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        match &self.location {
            Location::File => {}
            Location::Line { line, column } => {
                write!(f, ", line {line}")?;
                if let Some(c) = column {
                    write!(f, ", column {c}")?;
                }
            }
            Location::Point { index, column } => {
                write!(f, ", points[{index}]")?;
                if let Some(c) = column {
                    write!(f, ", column {c}")?;
                }
            }
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for TrackError {}
