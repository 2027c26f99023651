//! Command-line arguments (the stable contract of `architecture.md`).

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "dob",
    version,
    about = "URDF in, certified disturbance-observer tracking controller out"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Load a robot: summary, closed-form dynamics, evaluation at given states, statistics.
    Model(ModelArgs),
}

/// Which joints of the URDF make up the robot (issue 2 §2).
#[derive(Args, Clone)]
pub struct SelectionArgs {
    /// Keep only the chain starting at this link (default: the root link).
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// Keep only the chain ending at this link; everything beyond is lumped into it.
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// Freeze a joint at a position (rad or m); repeatable.
    #[arg(long = "lock", value_name = "JOINT=VALUE")]
    pub locks: Vec<String>,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Json,
    Text,
    Latex,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DynamicsPath {
    /// Closed-form expressions derived by dob (the default).
    Symbolic,
    /// The numeric spatial-algebra reference (RNEA, CRBA, Christoffel C).
    Numeric,
}

#[derive(Args)]
pub struct ModelArgs {
    /// The robot description.
    pub urdf: PathBuf,
    /// Evaluate M, C, G (and τ where a state has "qdd") at the states of this JSON file.
    #[arg(long, value_name = "STATES.json")]
    pub eval: Option<PathBuf>,
    /// Output format: without --eval/--stats, `text`/`latex` print the closed forms and
    /// `json` the robot summary; the default is a human summary.
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Print the derivation time and the operation counts of each closed form.
    #[arg(long, conflicts_with = "eval")]
    pub stats: bool,
    /// Implementation used by --eval.
    #[arg(long, value_enum, default_value = "symbolic")]
    pub path: DynamicsPath,
    /// Gravitational acceleration in the base frame, m/s².
    #[arg(
        long,
        value_name = "X,Y,Z",
        default_value = "0,0,-9.81",
        allow_hyphen_values = true
    )]
    pub gravity: String,
    /// Treat rotations and joint axes within this tolerance of right angles and coordinate
    /// axes as exact in the closed forms (default: round-off only; e.g. 1e-7 for a URDF
    /// written with π/2 ≈ 1.5707963, which then changes the robot by about that much).
    #[arg(long, value_name = "TOL", default_value_t = dob_design::dynamics::ROUND_OFF_SNAP)]
    pub snap: f64,
    #[command(flatten)]
    pub selection: SelectionArgs,
    /// Write the output to this file instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}
