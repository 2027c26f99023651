//! `dob`: the command line (see `shared/design/architecture.md`, "Command-line contract").
//!
//! Machine-readable output goes to standard output (or `-o FILE`), diagnostics to standard
//! error. Every failure is one sentence naming the file, element and value at fault, with exit
//! status 2 (clap's usage errors also exit with 2).

mod args;
mod commands;
mod error;
mod output;
mod states;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    let result = match cli.command {
        args::Command::Model(model) => commands::model::run(&model),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("{err}");
            ExitCode::from(2)
        }
    }
}
