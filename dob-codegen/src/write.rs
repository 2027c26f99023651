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

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("dob-write-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn files(entries: &[(&str, &str)]) -> BTreeMap<String, String> {
        entries
            .iter()
            .map(|(p, t)| (p.to_string(), t.to_string()))
            .collect()
    }

    /// Every file under `dir` with its contents, sorted by path.
    fn contents(dir: &Path) -> Vec<(String, String)> {
        let mut out = Vec::new();
        let mut stack = vec![dir.to_path_buf()];
        while let Some(d) = stack.pop() {
            for e in fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    stack.push(p);
                } else {
                    let rel = p.strip_prefix(dir).unwrap().display().to_string();
                    out.push((rel, fs::read_to_string(&p).unwrap()));
                }
            }
        }
        out.sort();
        out
    }

    #[test]
    fn writes_a_new_directory_and_refuses_an_occupied_one_unless_forced() {
        let root = scratch("occupied");
        let dir = root.join("deep/crate");
        write(&dir, &files(&[("a.txt", "1"), ("src/b.rs", "2")]), false).unwrap();
        assert_eq!(
            contents(&dir),
            [
                ("a.txt".into(), "1".into()),
                ("src/b.rs".into(), "2".into())
            ]
        );
        let before = contents(&dir);
        let refused = write(&dir, &files(&[("c.txt", "3")]), false);
        assert!(matches!(refused, Err(WriteError::NotEmpty(_))));
        assert_eq!(
            contents(&dir),
            before,
            "a refused write changed the directory"
        );
        write(&dir, &files(&[("c.txt", "3")]), true).unwrap();
        assert_eq!(contents(&dir), [("c.txt".into(), "3".into())]);
        assert_eq!(
            fs::read_dir(dir.parent().unwrap()).unwrap().count(),
            1,
            "the temporary directory is gone"
        );
    }

    #[test]
    fn an_empty_directory_is_filled_without_force() {
        let dir = scratch("empty");
        write(&dir, &files(&[("a.txt", "1")]), false).unwrap();
        assert_eq!(contents(&dir), [("a.txt".into(), "1".into())]);
    }

    /// A file that cannot be written (here "a" is both a file and a directory) fails the
    /// whole write: the old directory stays as it was, and no partial directory is left.
    #[test]
    fn a_failed_write_leaves_the_old_directory_and_no_partial_one() {
        let root = scratch("failed");
        let dir = root.join("crate");
        write(&dir, &files(&[("old.txt", "old")]), false).unwrap();
        let result = write(
            &dir,
            &files(&[("a", "file"), ("a/b", "under a file")]),
            true,
        );
        assert!(matches!(result, Err(WriteError::Io { .. })), "{result:?}");
        assert_eq!(contents(&dir), [("old.txt".into(), "old".into())]);
        let names: Vec<String> = fs::read_dir(&root)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["crate"]);
    }
}
