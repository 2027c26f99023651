//! The command line's error: one sentence for the user, always exit status 2.

use std::fmt;

/// A failure reported to the user as one sentence (file, element and value at fault).
#[derive(Debug)]
pub struct CliError(String);

impl CliError {
    pub fn new(message: impl Into<String>) -> Self {
        CliError(message.into())
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<dob_design::robot::LoadError> for CliError {
    fn from(err: dob_design::robot::LoadError) -> Self {
        CliError(err.to_string())
    }
}
