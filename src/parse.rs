//! Parsing of the option values shared by several subcommands.

use crate::args::{RegionArgs, SelectionArgs};
use crate::error::CliError;
use dob_design::region::{RegionSettings, SpeedLimits};
use dob_design::robot::Selection;
use nalgebra::Vector3;

/// `--gravity X,Y,Z`.
pub fn parse_gravity(text: &str) -> Result<Vector3<f64>, CliError> {
    let bad = || {
        CliError::new(format!(
            "--gravity '{text}': expected three finite numbers X,Y,Z"
        ))
    };
    let parts: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    match parts[..] {
        [x, y, z] if parts.iter().all(|v| v.is_finite()) => Ok(Vector3::new(x, y, z)),
        _ => Err(bad()),
    }
}

/// `--base`, `--tip` and every `--lock JOINT=VALUE`.
pub fn parse_selection(args: &SelectionArgs) -> Result<Selection, CliError> {
    let locks = args
        .locks
        .iter()
        .map(|lock| {
            let bad = || {
                CliError::new(format!(
                    "--lock '{lock}': expected JOINT=VALUE with a finite VALUE in rad or m"
                ))
            };
            let (joint, value) = lock.split_once('=').ok_or_else(bad)?;
            let value: f64 = value.trim().parse().map_err(|_| bad())?;
            if joint.is_empty() || !value.is_finite() {
                return Err(bad());
            }
            Ok((joint.to_string(), value))
        })
        .collect::<Result<_, _>>()?;
    Ok(Selection {
        base: args.base.clone(),
        tip: args.tip.clone(),
        locks,
    })
}

/// `--qd-max V` or `--qd-max V1,V2,…`.
pub fn parse_speeds(text: &str) -> Result<SpeedLimits, CliError> {
    let bad = || {
        CliError::new(format!(
            "--qd-max '{text}': expected one speed or a comma-separated speed per joint"
        ))
    };
    let values: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    Ok(match values[..] {
        [v] => SpeedLimits::All(v),
        _ => SpeedLimits::PerJoint(values),
    })
}

/// The region settings of the command line, over `base` (the defaults, or a record's).
pub fn region_settings(
    args: &RegionArgs,
    base: RegionSettings,
) -> Result<RegionSettings, CliError> {
    Ok(RegionSettings {
        qd_max: match &args.qd_max {
            Some(text) => parse_speeds(text)?,
            None => base.qd_max,
        },
        ref_qd_max: args.ref_qd_max.or(base.ref_qd_max),
        ref_qdd_max: args.ref_qdd_max.or(base.ref_qdd_max),
        position_margin: args.ref_q_margin.unwrap_or(base.position_margin),
    })
}

/// `--rate HZ`: positive and finite.
pub fn check_rate(rate: f64) -> Result<f64, CliError> {
    if rate.is_finite() && rate > 0.0 {
        Ok(rate)
    } else {
        Err(CliError::new(format!(
            "--rate {rate}: expected a positive rate in Hz"
        )))
    }
}

/// `--budget BOXES`: a positive whole number of box evaluations.
pub fn budget(boxes: f64) -> Result<usize, CliError> {
    if boxes.is_finite() && boxes >= 1.0 && boxes.fract() == 0.0 && boxes <= 1e15 {
        Ok(boxes as usize)
    } else {
        Err(CliError::new(format!(
            "--budget {boxes}: expected a positive whole number of boxes"
        )))
    }
}
