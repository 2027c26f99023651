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

use dob_design::design::record::GainsRecord;
use dob_design::structure::Structure;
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
    #[error("the record's gains are not in the shape of its {0} structure")]
    Shape(dob_design::structure::Structure),
}

/// The files of the crate, by relative path.
pub fn generate(spec: &CrateSpec) -> Result<BTreeMap<String, String>, GenerateError> {
    let structure = spec.record.structure;
    let forms = code::Forms::new(spec, structure);
    let mut files = BTreeMap::new();
    let library = match (structure, &spec.record.gains) {
        (Structure::Momentum, GainsRecord::Momentum(g)) => {
            let n = spec.robot.dof();
            let diagonal = |m: &[Vec<f64>]| diagonal(m, n).ok_or(GenerateError::Shape(structure));
            let diagonals = code::Diagonals {
                lambda: diagonal(&g.Lambda)?,
                a: diagonal(&g.A)?,
                b: diagonal(&g.B)?,
            };
            code::momentum_library(spec, g, &diagonals, &forms)?
        }
        (Structure::Paper | Structure::Weighted, GainsRecord::Observer(g)) => {
            code::library(spec, structure, g, &forms)?
        }
        (_, _) => return Err(GenerateError::Shape(structure)),
    };
    files.insert("src/lib.rs".to_string(), library);
    files.insert(
        "tests/reference.rs".to_string(),
        code::test_file(spec, structure)?,
    );
    files.insert(
        "benches/step.rs".to_string(),
        code::bench_file(spec, structure)?,
    );
    files.insert("Cargo.toml".to_string(), readme::cargo_toml(spec)?);
    files.insert("README.md".to_string(), readme::readme(spec, &forms)?);
    let mut record = serde_json::to_string_pretty(&spec.record)?;
    record.push('\n');
    files.insert("DESIGN.json".to_string(), record);
    files.insert("REPORT.md".to_string(), spec.report.clone());
    Ok(files)
}

/// The diagonal of the n×n matrix `m`, or `None` when `m` is not n×n and diagonal (the
/// momentum structure's Λ, A and B are, controller.md §6c).
fn diagonal(m: &[Vec<f64>], n: usize) -> Option<Vec<f64>> {
    let square = m.len() == n && m.iter().all(|row| row.len() == n);
    let off_zero = m
        .iter()
        .enumerate()
        .all(|(i, row)| row.iter().enumerate().all(|(j, &x)| i == j || x == 0.0));
    (square && off_zero).then(|| (0..n).map(|i| m[i][i]).collect())
}
