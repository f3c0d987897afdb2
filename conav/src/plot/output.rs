//! Atomic file output: each file is written to a temporary name in its target directory,
//! synced, and renamed over the target, so a reader sees either the old file, or nothing, or
//! the complete new file — never a truncated one that looks finished.

use super::PlotError;
use std::fs;
use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

/// Writes `bytes` to `path` atomically. On failure the temporary file is removed.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    // Unique per process and call, so concurrent saves of the same stem cannot collide.
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(
        ".{name}.{}.{}.tmp",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let result = (|| {
        let mut file = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        // Best effort: the temporary may not exist (e.g. the directory is missing).
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(|source| PlotError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Checks that `stem` names a file directly inside the target directory.
pub(crate) fn check_stem(stem: &str) -> Result<(), PlotError> {
    let bad = stem.is_empty() || stem == "." || stem == ".." || stem.contains(['/', '\\', '\0']);
    if bad {
        Err(PlotError::InvalidStem {
            stem: stem.to_string(),
        })
    } else {
        Ok(())
    }
}
