//! `dob`: the command line (see `shared/design/architecture.md`, "Command-line contract").
//!
//! Machine-readable output goes to standard output (or `-o FILE`), diagnostics to standard
//! error. Every failure is one sentence naming the file, element and value at fault, with exit
//! status 2 (clap's usage errors also exit with 2). A certificate that does not hold or an
//! infeasible design is not an error: exit status 1, naming the failing condition.

mod args;
mod commands;
mod error;
mod output;
mod parse;
mod plots;
mod progress;
mod states;

use clap::Parser;
use std::process::ExitCode;

/// How a command that ran to the end came out: exit status 0, or 1 with the reason (a
/// certificate that does not hold, an infeasible design).
pub enum Outcome {
    Success,
    Failed(String),
}

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    let result = match cli.command {
        args::Command::Model(model) => commands::model::run(&model).map(|()| Outcome::Success),
        args::Command::Design(design) => commands::design::run(&design),
        args::Command::Certify(certify) => commands::certify::run(&certify),
        args::Command::Generate(generate) => commands::generate::run(&generate),
        args::Command::Simulate(simulate) => commands::simulate::run(&simulate),
    };
    match result {
        Ok(Outcome::Success) => ExitCode::SUCCESS,
        Ok(Outcome::Failed(why)) => {
            eprintln!("{why}");
            ExitCode::from(1)
        }
        Err(err) => {
            eprintln!("{err}");
            ExitCode::from(2)
        }
    }
}
