//! Writing results: to standard output, or to a file that is either written completely or
//! not at all (a temporary file beside it is renamed into place).

use crate::error::CliError;
use std::io::Write;
use std::path::Path;

/// Writes `text` to `path`, or to standard output when `path` is `None`.
pub fn emit(path: Option<&Path>, text: &str) -> Result<(), CliError> {
    match path {
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout
                .write_all(text.as_bytes())
                .and_then(|()| stdout.flush())
                .map_err(|e| CliError::new(format!("standard output: cannot write ({e})")))
        }
        Some(path) => write_atomically(path, text),
    }
}

fn write_atomically(path: &Path, text: &str) -> Result<(), CliError> {
    let fail = |e: std::io::Error| CliError::new(format!("{}: cannot write ({e})", path.display()));
    let file_name = path
        .file_name()
        .ok_or_else(|| CliError::new(format!("{}: not a file name", path.display())))?;
    let mut temp_name = std::ffi::OsString::from(".");
    temp_name.push(file_name);
    temp_name.push(".dob-partial");
    let temp = path.with_file_name(temp_name);
    let written = std::fs::write(&temp, text).and_then(|()| std::fs::rename(&temp, path));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&temp);
        return Err(fail(e));
    }
    Ok(())
}
