//! A folder of track files: the racetrack-database CSVs or the project's JSON tracks, in a fixed
//! order so that everything run over a folder is reproducible.

use std::path::{Path, PathBuf};

/// The project's list of its tracks (`tracks/index.json`): in a track folder, but not a track.
pub const INDEX_FILE: &str = "index.json";

/// The track files in `dir` (`*.csv`, `*.json`, not [`INDEX_FILE`]), sorted by name; the error
/// names the folder.
pub fn track_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("`{}` cannot be read: {e}", dir.display()))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .filter(|p| p.extension().is_some_and(|x| x == "csv" || x == "json"))
        .filter(|p| p.file_name().is_none_or(|n| n != INDEX_FILE))
        .collect();
    files.sort();
    Ok(files)
}
