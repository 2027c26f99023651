//! Closed-loop simulation: the design's controller and the baselines of controller.md §8 on a
//! numeric plant, under disturbances, model mismatch and sensor noise (architecture.md: the
//! numeric reference dynamics as the plant, the metrics and plots of `dob simulate`).
//!
//! * [`plant`]: the true robot (mass scale, payloads, another URDF) and its RK4 integration;
//! * [`disturbance`]: additive τd with the sign of controller.md (1);
//! * [`noise`]: seeded sensor noise and quantisation;
//! * [`reference`](mod@reference): the trajectories tracked; [`model`]: the controllers' numeric model;
//! * [`controllers`]: the [`SampledController`] seam and the controllers of a comparison,
//!   [`baselines`] (CTC, NDO, exosystem DOB) and [`matching`] (their bandwidth);
//! * [`scenario`]: the scenario file, checked;
//! * [`run`](mod@run): the loop, with zero-order hold; [`metrics`]: the summary numbers;
//! * [`comparison`]: every controller of a scenario from one design, side by side.

pub mod baselines;
pub mod comparison;
pub mod controllers;
pub mod disturbance;
pub mod matching;
pub mod metrics;
pub mod model;
pub mod noise;
pub mod plant;
pub mod reference;
pub mod run;
pub mod scenario;

pub use comparison::{Comparison, Outcome, SimError};
pub use controllers::{build, BoxedController, ControllerKind, SampledController};
pub use matching::{InertiaBounds, Matched};
pub use metrics::{summarize, ControllerSummary};
pub use run::{run, Run, RunError, Sample, Setup};
pub use scenario::{parse, Scenario, ScenarioError};
