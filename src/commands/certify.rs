//! `dob certify`: check gains on a robot's operating region, independently of any synthesis.
//!
//! The gains come from a design record (its structure, rate and region are used unless the
//! command line overrides them) or from a hand-written TOML file:
//!
//! ```toml
//! structure = "weighted"      # or "paper"
//! rate_hz = 1000.0
//! gamma = 0.03
//! alpha = 1.0
//! epsilon = 0.003
//! Lambda = 20.0               # a number: that times the identity
//! K1 = [180.0, 34.4, 85.1, 1.31]   # a list: the diagonal
//! L = [[180.3, 0, 0, 0], [0, 34.4, 0, 0], [0, 0, 85.7, 0], [0, 0, 0, 1.31]]  # rows: full
//! K2 = [622.0, 118.0, 306.0, 7.2]
//! ```
//!
//! or, for the momentum structure (controller.md §6c), the record's keys `k1` (a number),
//! `A` and `B` (diagonal) instead of K1, L and K2:
//!
//! ```toml
//! structure = "momentum"
//! rate_hz = 1000.0
//! gamma = 0.14
//! alpha = 1.0
//! epsilon = 0.7
//! Lambda = 20.0
//! k1 = 250.0
//! A = 250.0
//! B = 15625.0
//! ```

use super::design::{failed, load};
use crate::args::{CertifyArgs, CertifyFormat};
use crate::error::CliError;
use crate::output::emit;
use crate::parse::{budget, check_rate, parse_gravity, region_settings};
use crate::progress::Display;
use crate::Outcome;
use dob_design::controller::{
    GainValues, Gains, MomentumGains, MomentumValues, ObserverGains, Structure,
};
use dob_design::design::record::{sha256_hex, CertificateRecord, DesignRecord};
use dob_design::design::Analysis;
use dob_design::region::{Region, RegionSettings, SpeedLimits};
use nalgebra::DMatrix;
use serde::Deserialize;
use std::fmt::Write;
use std::path::Path;

pub fn run(args: &CertifyArgs) -> Result<Outcome, CliError> {
    let (robot, bytes) = load(&args.urdf, &args.region.selection)?;
    let n = robot.dof();
    let file = read_gains(&args.gains, n)?;
    if let Some(sha) = &file.sha256 {
        if *sha != sha256_hex(&bytes) {
            eprintln!(
                "warning: {}: the design was made for another URDF (SHA-256 {sha}); certifying its gains on {}",
                args.gains.display(),
                args.urdf.display()
            );
        }
    }
    let rate = check_rate(args.region.rate.unwrap_or(file.rate_hz))?;
    let settings = region_settings(&args.region, file.region.clone())?;
    let region = Region::new(&robot, &settings)
        .map_err(|e| CliError::new(format!("{}: {e}", args.urdf.display())))?;
    let gravity = parse_gravity(&args.region.gravity)?;
    let budget = budget(args.region.budget)?;
    let display = Display::new();
    let analysis = Analysis::new(
        &robot,
        region,
        &gravity,
        file.gains.structure(),
        budget,
        24,
        &|p| display.show(p),
    );
    display.show(dob_design::design::Progress::Step("certificate"));
    let certificate = analysis.certify(&robot, &file.gains, rate, budget);
    display.finish();
    let record = CertificateRecord::new(&certificate, &analysis.region, settings.position_margin);
    let text = match args.format {
        CertifyFormat::Json => {
            let mut t = serde_json::to_string_pretty(&record)
                .map_err(|e| CliError::new(format!("cannot encode the certificate ({e})")))?;
            t.push('\n');
            t
        }
        CertifyFormat::Text => table(&record),
    };
    emit(None, &text)?;
    if record.holds {
        Ok(Outcome::Success)
    } else {
        Ok(Outcome::Failed(failed(&args.gains, &record)))
    }
}

/// The conditions as a table, then r0 and the coverage in words.
fn table(c: &CertificateRecord) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<44} {:>12}   {:>12} {:>10}  {:<9}  {:>12}  result",
        "condition", "value", "threshold", "margin", "evidence", "sampled"
    );
    for k in &c.conditions {
        let sampled = k.sampled.map_or_else(String::new, |s| format!("{s:.4e}"));
        let _ = writeln!(
            out,
            "{:<44} {:>12} {} {:>12.4e} {:>10.3e}  {:<9}  {:>12}  {}",
            k.statement,
            k.value_text(),
            k.relation,
            k.threshold,
            k.margin,
            k.evidence,
            sampled,
            if k.holds { "PASS" } else { "FAIL" }
        );
    }
    let summary = if c.holds {
        format!(
            "r0 = {:.4e}, decay rate ρ = {:.4e} s⁻¹ (V̇ ≤ −2ρV₀); the certificate HOLDS.",
            c.r0, c.decay_rate
        )
    } else {
        format!(
            "The certificate DOES NOT HOLD, so its r0 = {:.4e} and decay rate ρ = {:.4e} s⁻¹ prove nothing.",
            c.r0, c.decay_rate
        )
    };
    let _ = writeln!(out, "\n{summary}\n{}", c.coverage);
    out
}

/// What a gains file gives.
struct GainsFile {
    gains: Gains,
    rate_hz: f64,
    region: RegionSettings,
    sha256: Option<String>,
}

/// A matrix of the TOML format: a number, a diagonal or rows.
#[derive(Deserialize)]
#[serde(untagged)]
enum MatrixText {
    Scalar(f64),
    Diagonal(Vec<f64>),
    Rows(Vec<Vec<f64>>),
}

/// The hand-written TOML format (module documentation).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
struct GainsToml {
    structure: String,
    rate_hz: f64,
    gamma: f64,
    alpha: f64,
    epsilon: f64,
    Lambda: MatrixText,
    /// The paper's and the weighted structure's.
    K1: Option<MatrixText>,
    L: Option<MatrixText>,
    K2: Option<MatrixText>,
    /// The momentum structure's.
    k1: Option<f64>,
    A: Option<MatrixText>,
    B: Option<MatrixText>,
}

fn structure(file: &Path, name: &str) -> Result<Structure, CliError> {
    Structure::from_name(name).ok_or_else(|| {
        CliError::new(format!(
            "{}: key 'structure': '{name}' is none of 'momentum', 'weighted', 'paper'",
            file.display()
        ))
    })
}

/// The value of a key the structure needs, or the error naming it.
fn required<T>(
    file: &Path,
    key: &str,
    structure: Structure,
    value: Option<T>,
) -> Result<T, CliError> {
    value.ok_or_else(|| {
        CliError::new(format!(
            "{}: key '{key}' is missing (the {structure} structure needs it)",
            file.display()
        ))
    })
}

/// A key the structure does not have, refused.
fn absent<T>(
    file: &Path,
    key: &str,
    structure: Structure,
    value: &Option<T>,
) -> Result<(), CliError> {
    match value {
        None => Ok(()),
        Some(_) => Err(CliError::new(format!(
            "{}: key '{key}' is not a gain of the {structure} structure",
            file.display()
        ))),
    }
}

/// The gains of a TOML file for a robot with `n` joints, in the shape of its structure.
fn toml_gains(path: &Path, t: GainsToml, n: usize) -> Result<Gains, CliError> {
    let invalid = |e: dob_design::controller::GainsError| {
        CliError::new(format!("{}: the gains are invalid: {e}", path.display()))
    };
    let structure = structure(path, &t.structure)?;
    match structure {
        Structure::Momentum => {
            absent(path, "K1", structure, &t.K1)?;
            absent(path, "L", structure, &t.L)?;
            absent(path, "K2", structure, &t.K2)?;
            let a = required(path, "A", structure, t.A)?;
            let b = required(path, "B", structure, t.B)?;
            Ok(Gains::Momentum(
                MomentumGains::new(MomentumValues {
                    lambda: matrix(path, "Lambda", t.Lambda, n)?,
                    k1: required(path, "k1", structure, t.k1)?,
                    a: matrix(path, "A", a, n)?,
                    b: matrix(path, "B", b, n)?,
                    gamma: t.gamma,
                    alpha: t.alpha,
                    epsilon: t.epsilon,
                })
                .map_err(invalid)?,
            ))
        }
        Structure::Paper | Structure::Weighted => {
            absent(path, "k1", structure, &t.k1)?;
            absent(path, "A", structure, &t.A)?;
            absent(path, "B", structure, &t.B)?;
            let k1 = required(path, "K1", structure, t.K1)?;
            let l = required(path, "L", structure, t.L)?;
            let k2 = required(path, "K2", structure, t.K2)?;
            Ok(Gains::Observer(
                ObserverGains::new(GainValues {
                    lambda: matrix(path, "Lambda", t.Lambda, n)?,
                    k1: matrix(path, "K1", k1, n)?,
                    l: matrix(path, "L", l, n)?,
                    k2: matrix(path, "K2", k2, n)?,
                    gamma: t.gamma,
                    alpha: t.alpha,
                    epsilon: t.epsilon,
                    structure,
                })
                .map_err(invalid)?,
            ))
        }
    }
}

fn matrix(file: &Path, key: &str, m: MatrixText, n: usize) -> Result<DMatrix<f64>, CliError> {
    let bad = |what: String| {
        CliError::new(format!(
            "{}: key '{key}': {what} for a {n}-joint robot",
            file.display()
        ))
    };
    match m {
        MatrixText::Scalar(x) => Ok(DMatrix::identity(n, n) * x),
        MatrixText::Diagonal(d) if d.len() == n => {
            Ok(DMatrix::from_diagonal(&nalgebra::DVector::from_vec(d)))
        }
        MatrixText::Diagonal(d) => Err(bad(format!("{} diagonal entries", d.len()))),
        MatrixText::Rows(r) if r.len() == n && r.iter().all(|row| row.len() == n) => {
            Ok(DMatrix::from_fn(n, n, |i, j| r[i][j]))
        }
        MatrixText::Rows(r) => Err(bad(format!(
            "rows of lengths {:?} instead of {n} rows of {n}",
            r.iter().map(Vec::len).collect::<Vec<_>>()
        ))),
    }
}

/// Reads a design record (JSON) or a TOML gains file for a robot with `n` joints.
fn read_gains(path: &Path, n: usize) -> Result<GainsFile, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::new(format!("{}: cannot read ({e})", path.display())))?;
    let invalid = |e: dob_design::controller::GainsError| {
        CliError::new(format!("{}: the gains are invalid: {e}", path.display()))
    };
    if path.extension().is_some_and(|e| e == "toml") {
        let t: GainsToml = toml::from_str(&text).map_err(|e| {
            CliError::new(format!(
                "{}: {}",
                path.display(),
                e.to_string().lines().collect::<Vec<_>>().join(" ")
            ))
        })?;
        let rate_hz = t.rate_hz;
        let gains = toml_gains(path, t, n)?;
        return Ok(GainsFile {
            gains,
            rate_hz,
            region: RegionSettings::default(),
            sha256: None,
        });
    }
    let record: DesignRecord = serde_json::from_str(&text)
        .map_err(|e| CliError::new(format!("{}: not a design record ({e})", path.display())))?;
    if record.robot.joints.len() != n {
        return Err(CliError::new(format!(
            "{}: the design is for {} joints, the robot has {n}",
            path.display(),
            record.robot.joints.len()
        )));
    }
    let gains = record
        .gains
        .gains(n, structure(path, &record.structure)?)
        .map_err(invalid)?;
    Ok(GainsFile {
        gains,
        rate_hz: record.rate_hz,
        region: RegionSettings {
            qd_max: SpeedLimits::PerJoint(record.region.qd_max.clone()),
            ref_qd_max: Some(record.region.ref_qd_max),
            ref_qdd_max: Some(record.region.ref_qdd_max),
            position_margin: record.region.ref_q_margin,
        },
        sha256: Some(record.robot.sha256),
    })
}
