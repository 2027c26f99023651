//! dob-design: URDF → Robot → closed-form dynamics → bounds → gains → Design.
//!
//! One module per pipeline step (see `shared/design/architecture.md`), over two utilities that
//! sit below every step that uses them: [`sdp`] (semidefinite programs on Clarabel, for the
//! bounds and the gains) and `sampling` (the deterministic Halton and SplitMix64 point sources
//! of the region, the sampled bounds and the simulator's noise).
//!
//! ```
//! use dob_design::dynamics::{symbols::Q, ClosedForm, Quantity};
//! use dob_design::robot::{load_str, Selection};
//!
//! // A 2 kg point-like bob 0.5 m from a horizontal revolute axis.
//! let urdf = r#"<robot name="pendulum">
//!   <link name="base"/>
//!   <link name="bob">
//!     <inertial><origin xyz="0.5 0 0"/><mass value="2"/>
//!       <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
//!   </link>
//!   <joint name="swing" type="continuous">
//!     <parent link="base"/><child link="bob"/><axis xyz="0 1 0"/>
//!   </joint>
//! </robot>"#;
//! let robot = load_str(urdf, "pendulum.urdf", &Selection::default()).unwrap();
//! let closed = ClosedForm::derive(&robot, &nalgebra::Vector3::new(0.0, 0.0, -9.81));
//! let m = closed.ir(&[Quantity::Mass]).eval_with(|_| 0.3);
//! // M = I_yy + m l², the same at every angle.
//! assert!((m[0] - (0.01 + 2.0 * 0.25)).abs() < 1e-12);
//! // The bob is level at q = 0 and turning about +y lowers it by l sin q, so the potential
//! // energy is −m g l sin q and G = ∂V/∂q = −m g l cos q.
//! let g = closed.ir(&[Quantity::Gravity]).eval_with(|v| if v == Q.at(0) { 0.3 } else { 0.0 });
//! assert!((g[0] + 2.0 * 9.81 * 0.5 * 0.3f64.cos()).abs() < 1e-12);
//! ```

pub mod bounds;
pub mod certificate;
pub mod controller;
pub mod design;
pub mod dynamics;
pub mod expr;
pub mod gains;
#[cfg(not(feature = "openblas"))]
mod lapack;
pub mod rbd;
pub mod region;
pub mod robot;
pub(crate) mod sampling;
pub mod sdp;
pub mod sim;
pub mod spatial;
pub mod structure;

/// The configuration of the property tests of this crate's modules: 256 cases from a fixed
/// seed, so that every run on every machine checks the same cases (a failure found once is
/// found again).
#[cfg(test)]
fn proptest_config() -> proptest::test_runner::Config {
    proptest::test_runner::Config {
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x0D0B_2026),
        ..proptest::test_runner::Config::default()
    }
}
