//! `dob generate`: the controller crate of a design; given a URDF, the design is made first
//! with the design flags, so one command goes from URDF to certified crate.

use super::design::{certified, design_input, failed, DesignInput};
use crate::args::GenerateArgs;
use crate::error::CliError;
use crate::Outcome;
use dob_codegen::{generate, valid_name, write, CrateSpec};

pub fn run(args: &GenerateArgs) -> Result<Outcome, CliError> {
    let DesignInput {
        mut record,
        urdf,
        robot,
        ..
    } = match design_input(&args.input, &args.flags)? {
        Ok(input) => input,
        Err(why) => return Ok(Outcome::Failed(why)),
    };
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
