//! A folder of track files (racetrack-database CSV or the project's JSON) as named circuits,
//! each with a hash of its file so results say which data they came from.

use std::path::PathBuf;

use overtake::sim::Digest;
use overtake::track::{Track, folder, shipped};

use crate::failure::Failure;

/// One loaded track file.
pub struct Circuit {
    /// Track id: the file stem (as in scenario links).
    pub id: String,
    /// The file.
    pub path: PathBuf,
    /// The track.
    pub track: Track,
    /// FNV-1a 64 of the file's bytes, 16 hex digits.
    pub hash: String,
}

/// Every `.csv` and `.json` track in `dir`, sorted by file name. A file that does not load is an
/// error naming it (`flag` names the option that gave the folder).
pub fn load_dir(dir: &str, flag: &str, command: &str) -> Result<Vec<Circuit>, Failure> {
    let paths = folder::track_files(std::path::Path::new(dir))
        .map_err(|e| Failure::usage(format!("{command}: --{flag} {e}")))?;
    if paths.is_empty() {
        return Err(Failure::usage(format!("{command}: --{flag} {dir} holds no .csv or .json track files")));
    }
    paths
        .into_iter()
        .map(|path| {
            let shown = path.display().to_string();
            let bytes =
                std::fs::read(&path).map_err(|e| Failure::usage(format!("{command}: {shown}: {e}")))?;
            let track =
                Track::load(&path).map_err(|e| Failure::usage(format!("{command}: --{flag}: {e}")))?;
            let mut digest = Digest::new();
            digest.write(&bytes);
            Ok(Circuit { id: shipped::id_from_path(&shown), path, track, hash: digest.hex() })
        })
        .collect()
}

/// The circuit whose id, lower-cased without separators, is `key` (`yasmarina` matches both
/// `YasMarina.csv` and `yas_marina.json`).
pub fn find<'a>(circuits: &'a [Circuit], key: &str) -> Option<&'a Circuit> {
    circuits.iter().find(|c| normalised(&c.id) == key)
}

fn normalised(id: &str) -> String {
    id.chars().filter(char::is_ascii_alphanumeric).map(|c| c.to_ascii_lowercase()).collect()
}
