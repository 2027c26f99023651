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

use super::design::{failed, load, read_record};
use crate::args::{CertifyArgs, CertifyFormat};
use crate::error::CliError;
use crate::output::emit;
use crate::parse::{budget, check_rate, parse_gravity, region_settings};
use crate::progress::Display;
use crate::Outcome;
use dob_design::controller::{Gains, GainsError};
use dob_design::controller::{GainsShape, Structure};
use dob_design::design::record::{
    sha256_hex, CertificateRecord, DesignRecord, GainsRecord, MomentumGainsRecord,
    ObserverGainsRecord,
};
use dob_design::design::Analysis;
use dob_design::region::{Region, RegionSettings, SpeedLimits};
use dob_design::robot::Robot;
use nalgebra::Vector3;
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
    let rate = match args.region.rate {
        Some(rate) => check_rate(rate)?,
        None => file_rate(&args.gains, file.rate_hz)?,
    };
    let settings = region_settings(&args.region, file.region.clone())?;
    let gravity = parse_gravity(&args.region.gravity)?;
    let budget = budget(args.region.budget)?;
    let record = certificate(
        &robot,
        &args.urdf,
        &file.gains,
        rate,
        &settings,
        &gravity,
        budget,
    )?;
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

/// The certificate of `gains` on the region of `settings` of `robot` (loaded from `urdf`), with
/// a progress display: everything recomputed from the gains alone. This is the one check of
/// gains that `dob certify` prints and that `dob generate` makes before a crate claims it.
pub fn certificate(
    robot: &Robot,
    urdf: &Path,
    gains: &Gains,
    rate: f64,
    settings: &RegionSettings,
    gravity: &Vector3<f64>,
    budget: usize,
) -> Result<CertificateRecord, CliError> {
    let region = Region::new(robot, settings)
        .map_err(|e| CliError::new(format!("{}: {e}", urdf.display())))?;
    let display = Display::new();
    let analysis = Analysis::new(
        robot,
        region,
        gravity,
        gains.structure(),
        budget,
        24,
        &|p| display.show(p),
    );
    display.show(dob_design::design::Progress::Step("certificate"));
    let certificate = analysis.certify(robot, gains, rate, budget);
    display.finish();
    Ok(CertificateRecord::new(
        &certificate,
        &analysis.region,
        settings.position_margin,
    ))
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

/// The structure called `name`; an unknown name is an error that lists [`Structure::ALL`].
fn structure(file: &Path, name: &str) -> Result<Structure, CliError> {
    Structure::from_name(name).ok_or_else(|| {
        let names = Structure::ALL.map(|s| format!("'{s}'")).join(", ");
        CliError::new(format!(
            "{}: key 'structure': '{name}' is none of {names}",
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

/// The gains of a TOML file in the record's shape (each matrix as n×n row lists), and its
/// structure: a record's gains and a file's are then validated by the one
/// [`GainsRecord::gains`].
fn toml_gains(path: &Path, t: GainsToml, n: usize) -> Result<(GainsRecord, Structure), CliError> {
    let structure = structure(path, &t.structure)?;
    let as_rows = |key: &str, m: MatrixText| rows(path, key, m, n);
    let record = match structure.shape() {
        GainsShape::Momentum => {
            absent(path, "K1", structure, &t.K1)?;
            absent(path, "L", structure, &t.L)?;
            absent(path, "K2", structure, &t.K2)?;
            GainsRecord::Momentum(MomentumGainsRecord {
                Lambda: as_rows("Lambda", t.Lambda)?,
                k1: required(path, "k1", structure, t.k1)?,
                A: as_rows("A", required(path, "A", structure, t.A)?)?,
                B: as_rows("B", required(path, "B", structure, t.B)?)?,
                gamma: t.gamma,
                alpha: t.alpha,
                epsilon: t.epsilon,
            })
        }
        GainsShape::Observer => {
            absent(path, "k1", structure, &t.k1)?;
            absent(path, "A", structure, &t.A)?;
            absent(path, "B", structure, &t.B)?;
            GainsRecord::Observer(ObserverGainsRecord {
                Lambda: as_rows("Lambda", t.Lambda)?,
                K1: as_rows("K1", required(path, "K1", structure, t.K1)?)?,
                L: as_rows("L", required(path, "L", structure, t.L)?)?,
                K2: as_rows("K2", required(path, "K2", structure, t.K2)?)?,
                gamma: t.gamma,
                alpha: t.alpha,
                epsilon: t.epsilon,
            })
        }
    };
    Ok((record, structure))
}

/// A matrix of the TOML format as n×n row lists (a number: that times the identity; a list of
/// n numbers: the diagonal; rows as they are, checked by [`GainsRecord::gains`]).
fn rows(file: &Path, key: &str, m: MatrixText, n: usize) -> Result<Vec<Vec<f64>>, CliError> {
    let diagonal = |d: &[f64]| {
        (0..n)
            .map(|i| (0..n).map(|j| if i == j { d[i] } else { 0.0 }).collect())
            .collect()
    };
    match m {
        MatrixText::Scalar(x) => Ok(diagonal(&vec![x; n])),
        MatrixText::Diagonal(d) if d.len() == n => Ok(diagonal(&d)),
        MatrixText::Diagonal(d) => Err(CliError::new(format!(
            "{}: key '{key}': {} diagonal entries for a {n}-joint robot",
            file.display(),
            d.len()
        ))),
        MatrixText::Rows(r) => Ok(r),
    }
}

/// The validated gains of `record` (a record's `gains` or a file's, `prefix` the keys' path
/// in it) for a robot with `n` joints, or the sentence naming the file and the key at fault.
pub fn validated(
    file: &Path,
    prefix: &str,
    record: &GainsRecord,
    structure: Structure,
    n: usize,
) -> Result<Gains, CliError> {
    record.gains(n, structure).map_err(|e| {
        let file = file.display();
        match (&e, e.key()) {
            (GainsError::Rows { .. }, Some(key)) => CliError::new(format!(
                "{file}: key '{prefix}{key}': {e} for a {n}-joint robot"
            )),
            (_, Some(key)) => CliError::new(format!(
                "{file}: the gains are invalid: {e} (key '{prefix}{key}')"
            )),
            (_, None) => CliError::new(format!("{file}: the gains are invalid: {e}")),
        }
    })
}

/// A TOML error as one sentence: the file, the line and key at fault, and what is wrong.
fn toml_error(file: &Path, text: &str, e: &toml::de::Error) -> CliError {
    let message = e.message().lines().collect::<Vec<_>>().join(" ");
    let Some(span) = e.span() else {
        return CliError::new(format!("{}: {message}", file.display()));
    };
    let start = span.start.min(text.len());
    let end = span.end.clamp(start, text.len());
    if text.as_bytes()[start..end].contains(&b'\n') {
        // A span over several lines (a missing key: the whole table) names no line.
        return CliError::new(format!("{}: {message}", file.display()));
    }
    let line = text.as_bytes()[..start]
        .iter()
        .filter(|&&b| b == b'\n')
        .count();
    let key = text
        .lines()
        .nth(line)
        .and_then(|l| l.split_once('='))
        .map(|(k, _)| k.trim())
        .filter(|k| !k.is_empty());
    match key {
        Some(k) => CliError::new(format!(
            "{}: line {}, key '{k}': {message}",
            file.display(),
            line + 1
        )),
        None => CliError::new(format!("{}: line {}: {message}", file.display(), line + 1)),
    }
}

/// The rate of a gains file or a design record (its key `rate_hz`): positive and finite, Hz.
pub fn file_rate(file: &Path, rate: f64) -> Result<f64, CliError> {
    if rate.is_finite() && rate > 0.0 {
        Ok(rate)
    } else {
        Err(CliError::new(format!(
            "{}: key 'rate_hz': {rate} is not a positive rate in Hz",
            file.display()
        )))
    }
}

/// The region settings a design record was made with.
pub fn record_region(record: &DesignRecord) -> RegionSettings {
    RegionSettings {
        qd_max: SpeedLimits::PerJoint(record.region.qd_max.clone()),
        ref_qd_max: Some(record.region.ref_qd_max),
        ref_qdd_max: Some(record.region.ref_qdd_max),
        position_margin: record.region.ref_q_margin,
    }
}

/// The validated gains of a design record for a robot with `n` joints (made for as many).
pub fn record_gains(path: &Path, record: &DesignRecord, n: usize) -> Result<Gains, CliError> {
    if record.robot.joints.len() != n {
        return Err(CliError::new(format!(
            "{}: key 'robot.joints': the design is for {} joints, the robot has {n}",
            path.display(),
            record.robot.joints.len()
        )));
    }
    validated(path, "gains.", &record.gains, record.structure, n)
}

/// Reads a design record (JSON) or a TOML gains file for a robot with `n` joints.
fn read_gains(path: &Path, n: usize) -> Result<GainsFile, CliError> {
    if path.extension().is_some_and(|e| e == "toml") {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::new(format!("{}: cannot read ({e})", path.display())))?;
        let t: GainsToml = toml::from_str(&text).map_err(|e| toml_error(path, &text, &e))?;
        let rate_hz = t.rate_hz;
        let (record, structure) = toml_gains(path, t, n)?;
        return Ok(GainsFile {
            gains: validated(path, "", &record, structure, n)?,
            rate_hz,
            region: RegionSettings::default(),
            sha256: None,
        });
    }
    let record = read_record(path)?;
    Ok(GainsFile {
        gains: record_gains(path, &record, n)?,
        rate_hz: record.rate_hz,
        region: record_region(&record),
        sha256: Some(record.robot.sha256),
    })
}
