//! Command-line arguments (the stable contract of `architecture.md`).

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Args, Parser, Subcommand, ValueEnum};
use dob_design::structure::Structure;
use std::path::PathBuf;

/// `--structure`: one of [`Structure::ALL`]'s names, parsed once into the type.
fn structure_parser() -> impl TypedValueParser<Value = Structure> {
    PossibleValuesParser::new(Structure::ALL.map(Structure::name))
        .try_map(|name| Structure::from_name(&name).ok_or("not a structure"))
}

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
    /// Synthesise certified gains for a robot on its operating region.
    Design(DesignArgs),
    /// Check gains (a design record or a TOML file) on a robot's operating region.
    Certify(CertifyArgs),
    /// Emit the controller crate of a design (designing it first when given a URDF).
    Generate(GenerateArgs),
    /// Simulate a design's controller and the baselines on a scenario (designing it first
    /// when given a URDF).
    Simulate(SimulateArgs),
}

/// Which joints of the URDF make up the robot.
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

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum GainFormArg {
    Scalar,
    Diagonal,
    Full,
}

/// The operating region R and the analysis settings, shared by `design` and `certify`.
#[derive(Args, Clone)]
pub struct RegionArgs {
    /// Velocity limits, rad/s or m/s: one value for every joint or one per joint (default:
    /// the URDF's).
    #[arg(long, value_name = "V|V1,V2,..", allow_hyphen_values = true)]
    pub qd_max: Option<String>,
    /// sup ‖q̇d‖ of the references the certificate covers (default: half the smallest
    /// velocity limit).
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub ref_qd_max: Option<f64>,
    /// sup ‖q̈d‖ of the references (default: 2 s⁻¹ times --ref-qd-max).
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub ref_qdd_max: Option<f64>,
    /// The fraction of each limited joint's range the references keep from its limits.
    #[arg(long, value_name = "FRACTION", allow_hyphen_values = true)]
    pub ref_q_margin: Option<f64>,
    /// The controller rate, Hz.
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    pub rate: Option<f64>,
    /// Box evaluations for the certified bounds and the certificate's search together: a count
    /// of work, never a time, so the same inputs give the same design on any machine.
    #[arg(
        long,
        value_name = "BOXES",
        default_value_t = 20000.0,
        allow_hyphen_values = true
    )]
    pub budget: f64,
    /// Gravitational acceleration in the base frame, m/s².
    #[arg(
        long,
        value_name = "X,Y,Z",
        default_value = "0,0,-9.81",
        allow_hyphen_values = true
    )]
    pub gravity: String,
    #[command(flatten)]
    pub selection: SelectionArgs,
}

/// What a design is asked for, shared by `design`, `generate` and `simulate`.
#[derive(Args, Clone)]
pub struct DesignFlags {
    /// The observer structure and its certificate: momentum (controller.md §6c, the default),
    /// weighted (§6b) or paper (§5).
    #[arg(long, default_value = "momentum", value_parser = structure_parser())]
    pub structure: Structure,
    /// How K1 and L are parametrised (the weighted structure only; the paper's are scalar).
    #[arg(long, value_enum, default_value = "diagonal")]
    pub gain_form: GainFormArg,
    /// The momentum structure's observer rates aᵢ, s⁻¹: one for every joint or one per joint
    /// (default: a quarter of the rate, h·aᵢ = ¼; bᵢ = aᵢ²/4).
    #[arg(long, value_name = "A|A1,A2,..", allow_hyphen_values = true)]
    pub observer_rate: Option<String>,
    /// The momentum structure's velocity-loop rate k1, s⁻¹ (default: a quarter of the rate).
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub velocity_rate: Option<f64>,
    /// The momentum structure's position-loop rate, Λ = L·I, s⁻¹ (default: 0.02 × the rate).
    #[arg(long, value_name = "L", allow_hyphen_values = true)]
    pub position_rate: Option<f64>,
    #[command(flatten)]
    pub region: RegionArgs,
}

#[derive(Args)]
pub struct DesignArgs {
    /// The robot description.
    pub urdf: PathBuf,
    #[command(flatten)]
    pub flags: DesignFlags,
    /// Also write a human report (Markdown) here.
    #[arg(long, value_name = "FILE.md")]
    pub report: Option<PathBuf>,
    /// Print the wall-clock time of each step of the design on standard output.
    #[arg(long)]
    pub stats: bool,
    /// Where the design record (JSON) goes.
    #[arg(short, long, value_name = "DESIGN.json")]
    pub output: PathBuf,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CertifyFormat {
    Text,
    Json,
}

#[derive(Args)]
pub struct CertifyArgs {
    /// The robot description.
    pub urdf: PathBuf,
    /// The gains: a design record (JSON) or a hand-written TOML file (see the README).
    #[arg(long, value_name = "DESIGN.json|GAINS.toml")]
    pub gains: PathBuf,
    #[command(flatten)]
    pub region: RegionArgs,
    /// Output format: a table (text) or the `certificate` object of the design record.
    #[arg(long, value_enum, default_value = "text")]
    pub format: CertifyFormat,
}

#[derive(Args)]
pub struct GenerateArgs {
    /// A design record, or a robot description to design for first (with the design flags).
    pub input: PathBuf,
    #[command(flatten)]
    pub flags: DesignFlags,
    /// The crate's directory.
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    /// The crate's name (default: `dob-` and the robot's name).
    #[arg(long, value_name = "NAME")]
    pub name: Option<String>,
    /// Replace a non-empty DIR.
    #[arg(long)]
    pub force: bool,
    /// The crate joins an enclosing Cargo workspace (no `[workspace]` table of its own).
    #[arg(long)]
    pub member: bool,
}

#[derive(Args)]
pub struct SimulateArgs {
    /// A design record, or a robot description to design for first (with the design flags).
    pub input: PathBuf,
    #[command(flatten)]
    pub flags: DesignFlags,
    /// The scenario (TOML; its keys are documented in the README).
    #[arg(long, value_name = "FILE.toml")]
    pub scenario: PathBuf,
    /// The directory for the trajectories, the summaries and the plots.
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
}
