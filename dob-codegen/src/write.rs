//! Writing the crate: into a temporary directory beside the target, then renamed into place,
//! so that a failure leaves nothing half-written; a non-empty target is replaced only when
//! asked (`--force`).

use std::collections::BTreeMap;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

/// Why the crate could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error("{0}: the directory is not empty (pass --force to replace it)")]
    NotEmpty(PathBuf),
    #[error("{path}: cannot write ({source})")]
    Io { path: PathBuf, source: io::Error },
}

fn io(path: &Path) -> impl Fn(io::Error) -> WriteError + '_ {
    move |source| WriteError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `files` (relative path → contents) as the directory `dir`.
pub fn write(dir: &Path, files: &BTreeMap<String, String>, force: bool) -> Result<(), WriteError> {
    let occupied = fs::read_dir(dir).is_ok_and(|mut d| d.next().is_some());
    if occupied && !force {
        return Err(WriteError::NotEmpty(dir.to_path_buf()));
    }
    let parent = dir
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    fs::create_dir_all(parent).map_err(io(parent))?;
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "crate".to_string());
    let temp = parent.join(format!(".{name}.dob-partial"));
    if temp.exists() {
        fs::remove_dir_all(&temp).map_err(io(&temp))?;
    }
    let result = (|| {
        for (path, text) in files {
            let target = temp.join(path);
            if let Some(p) = target.parent() {
                fs::create_dir_all(p).map_err(io(p))?;
            }
            fs::write(&target, text).map_err(io(&target))?;
        }
        if dir.exists() {
            fs::remove_dir_all(dir).map_err(io(dir))?;
        }
        fs::rename(&temp, dir).map_err(io(dir))
    })();
    if result.is_err() {
        let _ = fs::remove_dir_all(&temp);
    }
    result
}
