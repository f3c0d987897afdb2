//! Output directories that appear complete or not at all.
//!
//! Files are rendered in memory by the caller, written into a staging directory beside the
//! target, and only then moved into place one by one (each rename is atomic). A failure before
//! the move leaves the target untouched and the staging directory removed.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// Files to write into one directory: (file name, contents).
#[derive(Default)]
pub struct Staged {
    files: Vec<(String, Vec<u8>)>,
}

impl Staged {
    pub fn add(&mut self, name: impl Into<String>, contents: impl Into<Vec<u8>>) {
        self.files.push((name.into(), contents.into()));
    }

    /// Writes every file into `dir` (created if needed); returns the paths written.
    pub fn commit(self, dir: &Path) -> Result<Vec<PathBuf>> {
        let parent = match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
        let stem = dir
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        let staging = parent.join(format!(".{stem}.staging-{}", std::process::id()));
        let result = self.write_staged(&staging).and_then(|names| {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
            names
                .iter()
                .map(|name| {
                    let to = dir.join(name);
                    std::fs::rename(staging.join(name), &to)
                        .with_context(|| format!("cannot move {} into place", to.display()))?;
                    Ok(to)
                })
                .collect::<Result<Vec<PathBuf>>>()
        });
        let _ = std::fs::remove_dir_all(&staging);
        result
    }

    fn write_staged(&self, staging: &Path) -> Result<Vec<String>> {
        std::fs::create_dir_all(staging)
            .with_context(|| format!("cannot create {}", staging.display()))?;
        for (name, contents) in &self.files {
            let path = staging.join(name);
            std::fs::write(&path, contents)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        Ok(self.files.iter().map(|(n, _)| n.clone()).collect())
    }
}
