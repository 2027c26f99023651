//! `dob generate`: the controller crate of a design; given a URDF, the design is made first
//! with the design flags, so one command goes from URDF to certified crate.
//!
//! A design record given as a file is a claim, not a proof: its gains are validated for the
//! robot and its certificate is re-run (as `dob certify` runs it, with `--budget`) before
//! anything is written. The crate carries the recomputed certificate; a record that claims a
//! certificate its gains do not pass is refused (exit status 1, the failed conditions named,
//! nothing written).

use super::certify::{certificate, file_rate, record_region};
use super::design::{certified, design_input, failed, failed_conditions, DesignInput};
use crate::args::GenerateArgs;
use crate::error::CliError;
use crate::parse::budget;
use crate::Outcome;
use dob_codegen::{generate, valid_name, write, CrateSpec};
use nalgebra::Vector3;

pub fn run(args: &GenerateArgs) -> Result<Outcome, CliError> {
    let DesignInput {
        mut record,
        gains,
        from_file,
        urdf,
        robot,
        ..
    } = match design_input(&args.input, &args.flags)? {
        Ok(input) => input,
        Err(why) => return Ok(Outcome::Failed(why)),
    };
    if from_file {
        let rate = file_rate(&args.input, record.rate_hz)?;
        let checked = certificate(
            &robot,
            &urdf,
            &gains,
            rate,
            &record_region(&record),
            &Vector3::from(record.gravity),
            budget(args.flags.region.budget)?,
        )?;
        if record.certificate.holds && !checked.holds {
            return Ok(Outcome::Failed(format!(
                "{}: the record claims a certificate that its gains do not pass, so nothing was \
                 written: {}",
                args.input.display(),
                failed_conditions(&checked)
            )));
        }
        record.certificate = checked;
    }
    if let Some(name) = &args.name {
        if !valid_name(name) {
            return Err(CliError::new(format!(
                "--name '{name}': a crate name is ASCII letters, digits, '-' and '_', starting with a letter"
            )));
        }
    }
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
        Ok(Outcome::Failed(failed(&urdf, &spec.record.certificate)))
    }
}
