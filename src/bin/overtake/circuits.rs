//! A folder of track files (racetrack-database CSV or the project's JSON) as named circuits,
//! each with a hash of its file so results say which data they came from.

use std::path::PathBuf;

use overtake::sim::Digest;
use overtake::track::{Track, shipped};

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

/// The project's list of its tracks, not a track.
const INDEX_FILE: &str = "index.json";

/// Every `.csv` and `.json` track in `dir`, sorted by file name. A file that does not load is an
/// error naming it (`flag` names the option that gave the folder).
pub fn load_dir(dir: &str, flag: &str, command: &str) -> Result<Vec<Circuit>, Failure> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| Failure::usage(format!("{command}: --{flag} {dir}: {e}")))?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .filter(|p| matches!(p.extension().and_then(|x| x.to_str()), Some("csv" | "json")))
        .filter(|p| p.file_name().and_then(|n| n.to_str()) != Some(INDEX_FILE))
        .collect();
    paths.sort();
    if paths.is_empty() {
        return Err(Failure::usage(format!("{command}: --{flag} {dir} holds no .csv or .json track files")));
    }
    paths
        .into_iter()
        .map(|path| {
            let shown = path.display().to_string();
            let bytes =
                std::fs::read(&path).map_err(|e| Failure::usage(format!("{command}: {shown}: {e}")))?;
            let track = Track::load(&path).map_err(|e| Failure::usage(format!("{command}: {e}")))?;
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
