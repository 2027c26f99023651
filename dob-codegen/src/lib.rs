//! Code generation: a certified design becomes a standalone `#![no_std]`, allocation-free
//! controller crate (architecture.md). Rust code is built with quote, checked with syn and
//! formatted with prettyplease; Cargo.toml and the README come from tera templates. The
//! output is deterministic: the same design gives byte-identical files.
//!
//! The crate holds `src/lib.rs` (the dynamics functions and the controller), its tests
//! against values baked in from dob-design's numeric reference (`tests/reference.rs`), a
//! benchmark (`benches/step.rs`), the design record (`DESIGN.json`) and its report
//! (`REPORT.md`).

mod code;
mod readme;
mod spec;
mod write;

pub use spec::{valid_name, CrateSpec};
pub use write::{write, WriteError};

use std::collections::BTreeMap;

/// Why no crate came out.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    #[error("the generated Rust does not parse ({0}): a bug of dob")]
    Syntax(#[from] syn::Error),
    #[error("a template failed ({0}): a bug of dob")]
    Template(#[from] tera::Error),
    #[error("cannot encode the design record ({0})")]
    Json(#[from] serde_json::Error),
}

/// The files of the crate, by relative path.
pub fn generate(spec: &CrateSpec) -> Result<BTreeMap<String, String>, GenerateError> {
    let forms = code::Forms::new(spec);
    let mut files = BTreeMap::new();
    files.insert("src/lib.rs".to_string(), code::library(spec, &forms)?);
    files.insert("tests/reference.rs".to_string(), code::test_file(spec)?);
    files.insert("benches/step.rs".to_string(), code::bench_file(spec)?);
    files.insert("Cargo.toml".to_string(), readme::cargo_toml(spec)?);
    files.insert("README.md".to_string(), readme::readme(spec, &forms)?);
    let mut record = serde_json::to_string_pretty(&spec.record)?;
    record.push('\n');
    files.insert("DESIGN.json".to_string(), record);
    files.insert("REPORT.md".to_string(), spec.report.clone());
    Ok(files)
}
