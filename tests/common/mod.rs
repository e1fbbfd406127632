//! Shared by the native test files: where the reference data beside the workplace checkout is.
//! It is not part of the project; where it is absent (a fresh clone) callers print SKIP and pass.

use std::path::{Path, PathBuf};

/// `../shared/tracks-reference/<sub>` if it exists; otherwise prints a SKIP line and gives `None`.
pub fn reference(sub: &str) -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/tracks-reference").join(sub);
    if dir.exists() {
        Some(dir)
    } else {
        eprintln!(
            "SKIP: {} not found (reference data exists only beside the workplace checkout)",
            dir.display()
        );
        None
    }
}

/// The racetrack-database circuits (`tracks/*.csv`), sorted by name.
pub fn reference_circuits() -> Option<Vec<PathBuf>> {
    let dir = reference("tracks")?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    files.sort();
    Some(files)
}
