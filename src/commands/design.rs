//! `dob design`: synthesise certified gains and write the design record (and a report).

use super::certify::record_gains;
use crate::args::{DesignArgs, DesignFlags, GainFormArg, SelectionArgs};
use crate::error::CliError;
use crate::output::emit;
use crate::parse::{budget, check_rate, parse_gravity, parse_selection, region_settings};
use crate::progress::{Display, StepTimes};
use crate::Outcome;
use dob_design::controller::Gains;
use dob_design::design::record::{sha256_hex, CertificateRecord, DesignRecord, SelectionRecord};
use dob_design::design::{design, json, report, DesignError, DesignSettings};
use dob_design::gains::form::GainForm;
use dob_design::gains::momentum::{ObserverRates, Rates};
use dob_design::gains::SynthesisSettings;
use dob_design::robot::{self, Robot};
use std::path::{Path, PathBuf};

pub fn run(args: &DesignArgs) -> Result<Outcome, CliError> {
    let (designed, times) = designed(&args.urdf, &args.flags)?;
    if args.stats {
        print!("{}", times.table());
    }
    let record = match designed {
        Designed::Record(record) => *record,
        Designed::Infeasible(why) => return Ok(Outcome::Failed(why)),
    };
    let mut text = serde_json::to_string_pretty(&record)
        .map_err(|e| CliError::new(format!("cannot encode the design record ({e})")))?;
    text.push('\n');
    emit(Some(&args.output), &text)?;
    if let Some(path) = &args.report {
        emit(Some(path), &report(&record))?;
    }
    if record.certificate.holds {
        eprintln!("{}; wrote {}", certified(&record), args.output.display());
        Ok(Outcome::Success)
    } else {
        Ok(Outcome::Failed(failed(&args.urdf, &record.certificate)))
    }
}

/// The one line a design whose certificate holds ends with (standard error).
pub fn certified(record: &DesignRecord) -> String {
    format!(
        "{}: the {} certificate holds at {} Hz (decay rate {:.3e} s⁻¹, r0 = {:.3e})",
        record.robot.name,
        record.structure,
        record.rate_hz,
        record.certificate.decay_rate,
        record.certificate.r0
    )
}

/// A design that ran: its record, or why no gains exist.
pub enum Designed {
    Record(Box<DesignRecord>),
    Infeasible(String),
}

/// Runs the design of the flags for the URDF at `urdf` (with a progress display), and times
/// its steps.
pub fn designed(urdf: &Path, flags: &DesignFlags) -> Result<(Designed, StepTimes), CliError> {
    let (robot, bytes) = load(urdf, &flags.region.selection)?;
    let settings = settings(flags)?;
    let display = Display::new();
    let outcome = design(&robot, &settings, &|p| display.show(p));
    let times = display.finish();
    let designed = match outcome {
        Ok(d) => d,
        Err(DesignError::Region(e)) => {
            return Err(CliError::new(format!("{}: {e}", urdf.display())))
        }
        Err(DesignError::Infeasible(i)) => {
            let why = format!(
                "{}: no gains of the {} structure: {i}",
                urdf.display(),
                settings.structure
            );
            return Ok((Designed::Infeasible(why), times));
        }
        Err(DesignError::Synthesis(e)) => {
            return Err(CliError::new(format!("{}: {e}", urdf.display())))
        }
    };
    let mut record = DesignRecord::new(&robot, sha256_hex(&bytes), &settings, &designed);
    for e in record.effort.iter().filter(|e| e.exceeds) {
        eprintln!(
            "warning: joint '{}': the reference envelope needs up to {:.4e} but its effort limit is {:.4e} ({:.0}% over; sampled estimate)",
            e.joint,
            e.needed,
            e.limit.unwrap_or(f64::INFINITY),
            (e.needed / e.limit.unwrap_or(f64::INFINITY) - 1.0) * 100.0
        );
    }
    record.robot.path = urdf.display().to_string();
    record.robot.selection = selection_record(&flags.region.selection);
    Ok((Designed::Record(Box::new(record)), times))
}

/// The design `dob generate` and `dob simulate` act on, with the robot it was made for.
pub struct DesignInput {
    pub record: DesignRecord,
    /// The record's gains, validated for the robot.
    pub gains: Gains,
    /// Whether the record was read from a file (not designed by this run): its certificate is
    /// then a claim to check.
    pub from_file: bool,
    /// The URDF the record names (or was given).
    pub urdf: PathBuf,
    pub robot: Robot,
    /// The record's `--base/--tip/--lock`.
    pub selection: SelectionArgs,
}

/// The input of `dob generate` and `dob simulate`: a design record (`.json`), whose URDF is
/// loaded and checked against its SHA-256, or a URDF, designed first with `flags`. `Ok(Err)`
/// is the sentence of a design without gains (exit status 1).
pub fn design_input(
    input: &Path,
    flags: &DesignFlags,
) -> Result<Result<DesignInput, String>, CliError> {
    let is_record = input.extension().is_some_and(|e| e == "json");
    let (record, urdf) = if is_record {
        let record = read_record(input)?;
        let urdf = PathBuf::from(&record.robot.path);
        (record, urdf)
    } else {
        match designed(input, flags)?.0 {
            Designed::Record(record) => (*record, input.to_path_buf()),
            Designed::Infeasible(why) => return Ok(Err(why)),
        }
    };
    let selection = SelectionArgs {
        base: record.robot.selection.base.clone(),
        tip: record.robot.selection.tip.clone(),
        locks: record.robot.selection.locks.clone(),
    };
    let (robot, bytes) = if is_record {
        load_recorded(input, &urdf, &selection)?
    } else {
        load(&urdf, &selection)?
    };
    if sha256_hex(&bytes) != record.robot.sha256 {
        return Err(CliError::new(format!(
            "{}: the design was made for another file (SHA-256 {}), not {}",
            input.display(),
            record.robot.sha256,
            urdf.display()
        )));
    }
    let gains = record_gains(input, &record, robot.dof())?;
    Ok(Ok(DesignInput {
        record,
        gains,
        from_file: is_record,
        urdf,
        robot,
        selection,
    }))
}

/// A design record read back: every key of the record, with its type, or the sentence naming
/// the key at fault.
pub fn read_record(path: &Path) -> Result<DesignRecord, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::new(format!("{}: cannot read ({e})", path.display())))?;
    json::from_str(&text)
        .and_then(|record: DesignRecord| record.check().map(|()| record))
        .map_err(|e| CliError::new(format!("{}: not a design record ({e})", path.display())))
}

/// The `--base/--tip/--lock` of the command line, as the record keeps them.
fn selection_record(s: &SelectionArgs) -> SelectionRecord {
    SelectionRecord {
        base: s.base.clone(),
        tip: s.tip.clone(),
        locks: s.locks.clone(),
    }
}

/// The sentence for a certificate that does not hold, about `path` (the URDF of a design, or
/// the gains file certified).
pub fn failed(path: &Path, certificate: &CertificateRecord) -> String {
    format!(
        "{}: the certificate does not hold: {}",
        path.display(),
        failed_conditions(certificate)
    )
}

/// The conditions of `certificate` that fail, in words.
pub fn failed_conditions(certificate: &CertificateRecord) -> String {
    let names: Vec<String> = certificate
        .conditions
        .iter()
        .filter(|c| !c.holds)
        .map(|c| c.failure())
        .collect();
    names.join("; ")
}

/// Loads the robot of the design record at `record_path` from `urdf` with the record's
/// selection. A selection that does not fit the file is the record's fault, so the sentence
/// names the record and its key; a fault of the file itself names the file, as [`load`] does.
fn load_recorded(
    record_path: &Path,
    urdf: &Path,
    selection: &crate::args::SelectionArgs,
) -> Result<(Robot, Vec<u8>), CliError> {
    let in_record = |what: &dyn std::fmt::Display| {
        CliError::new(format!(
            "{}: key 'robot.selection' does not fit {}: {what}",
            record_path.display(),
            urdf.display()
        ))
    };
    let parsed = parse_selection(selection).map_err(|e| in_record(&e))?;
    let robot = robot::load_file(urdf, &parsed).map_err(|e| {
        if e.kind.is_selection() {
            in_record(&e.kind)
        } else {
            CliError::from(e)
        }
    })?;
    loaded(urdf, robot)
}

/// Loads the robot and the bytes of its file (for the record's SHA-256).
pub fn load(
    path: &Path,
    selection: &crate::args::SelectionArgs,
) -> Result<(Robot, Vec<u8>), CliError> {
    let selection = parse_selection(selection)?;
    loaded(path, robot::load_file(path, &selection)?)
}

/// The loaded robot, with its warnings printed, and the bytes of its file.
fn loaded(path: &Path, robot: Robot) -> Result<(Robot, Vec<u8>), CliError> {
    for warning in &robot.warnings {
        eprintln!("warning: {warning}");
    }
    let bytes = std::fs::read(path)
        .map_err(|e| CliError::new(format!("{}: cannot read ({e})", path.display())))?;
    Ok((robot, bytes))
}

fn settings(args: &DesignFlags) -> Result<DesignSettings, CliError> {
    let defaults = DesignSettings::default();
    let gain_form = match args.gain_form {
        GainFormArg::Scalar => GainForm::Scalar,
        GainFormArg::Diagonal => GainForm::Diagonal,
        GainFormArg::Full => GainForm::Full,
    };
    Ok(DesignSettings {
        structure: args.structure,
        synthesis: SynthesisSettings {
            gain_form,
            rate_hz: check_rate(args.region.rate.unwrap_or(defaults.synthesis.rate_hz))?,
            ..defaults.synthesis
        },
        region: region_settings(&args.region, defaults.region.clone())?,
        gravity: parse_gravity(&args.region.gravity)?,
        budget: budget(args.region.budget)?,
        rates: momentum_rates(args)?,
        ..defaults
    })
}

/// `--observer-rate`, `--velocity-rate`, `--position-rate`: positive and finite, s⁻¹.
fn momentum_rates(args: &DesignFlags) -> Result<Rates, CliError> {
    let positive = |flag: &str, value: f64| {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(CliError::new(format!(
                "--{flag} {value}: expected a positive rate in s⁻¹"
            )))
        }
    };
    let observer = match &args.observer_rate {
        None => None,
        Some(text) => {
            let values = text
                .split(',')
                .map(|v| {
                    v.trim().parse::<f64>().map_err(|_| {
                        CliError::new(format!(
                            "--observer-rate {text}: expected a number or a comma-separated list"
                        ))
                    })
                })
                .collect::<Result<Vec<f64>, CliError>>()?;
            for &v in &values {
                positive("observer-rate", v)?;
            }
            Some(match values.as_slice() {
                [one] => ObserverRates::All(*one),
                _ => ObserverRates::PerJoint(values),
            })
        }
    };
    Ok(Rates {
        observer,
        velocity: args
            .velocity_rate
            .map(|v| positive("velocity-rate", v))
            .transpose()?,
        position: args
            .position_rate
            .map(|v| positive("position-rate", v))
            .transpose()?,
    })
}
