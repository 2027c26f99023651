//! `dob generate`: the controller crate of a design; given a URDF, the design is made first
//! with the design flags, so one command goes from URDF to certified crate.

use super::design::{certified, designed, failed, load, Designed};
use crate::args::{GenerateArgs, SelectionArgs};
use crate::error::CliError;
use crate::Outcome;
use dob_codegen::{generate, valid_name, write, CrateSpec};
use dob_design::design::record::sha256_hex;
use dob_design::design::DesignRecord;
use std::path::{Path, PathBuf};

pub fn run(args: &GenerateArgs) -> Result<Outcome, CliError> {
    let is_record = args.input.extension().is_some_and(|e| e == "json");
    let (record, urdf) = if is_record {
        let record = read_record(&args.input)?;
        let urdf = PathBuf::from(&record.robot.path);
        (record, urdf)
    } else {
        match designed(&args.input, &args.flags)?.0 {
            Designed::Record(record) => (*record, args.input.clone()),
            Designed::Infeasible(why) => return Ok(Outcome::Failed(why)),
        }
    };
    let selection = SelectionArgs {
        base: record.robot.selection.base.clone(),
        tip: record.robot.selection.tip.clone(),
        locks: record.robot.selection.locks.clone(),
    };
    let (robot, bytes) = load(&urdf, &selection)?;
    if sha256_hex(&bytes) != record.robot.sha256 {
        return Err(CliError::new(format!(
            "{}: the design was made for another file (SHA-256 {}), not {}",
            args.input.display(),
            record.robot.sha256,
            urdf.display()
        )));
    }
    if let Some(name) = &args.name {
        if !valid_name(name) {
            return Err(CliError::new(format!(
                "--name '{name}': a crate name is ASCII letters, digits, '-' and '_', starting with a letter"
            )));
        }
    }
    let mut record = record;
    record.robot.path = urdf.display().to_string();
    let spec = CrateSpec::from_record(record, robot, args.name.clone(), args.member);
    let files = generate(&spec).map_err(|e| CliError::new(e.to_string()))?;
    write(&args.output, &files, args.force).map_err(|e| CliError::new(e.to_string()))?;
    if spec.record.certificate.holds {
        eprintln!(
            "{}; wrote the crate {} to {}",
            certified(&spec.record),
            spec.name,
            args.output.display()
        );
        Ok(Outcome::Success)
    } else {
        Ok(Outcome::Failed(failed(&urdf, &spec.record)))
    }
}

pub fn read_record(path: &Path) -> Result<DesignRecord, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::new(format!("{}: cannot read ({e})", path.display())))?;
    serde_json::from_str(&text)
        .map_err(|e| CliError::new(format!("{}: not a design record ({e})", path.display())))
}
