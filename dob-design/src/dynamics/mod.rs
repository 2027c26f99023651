//! Closed-form dynamics (issue 3): M(q), C(q, q̇), G(q), the reference torque
//! τ_ref = M q̈r + C q̇r + G (controller.md §3) and the model acceleration â of eq. (3), derived
//! by tracing the recursive algorithms through the expression graph rather than expanding a
//! Lagrangian, so that expression size stays linear in the tree.
//!
//! Inputs are [`Var`]s: q, q̇ (`Qd`), q̇r (`Qdr`), q̈r (`Qddr`), the applied torque τ (`Tau`) and
//! the disturbance estimate τ̂d (`TauHat`); gravity is a constant of the derivation.

mod aba;
mod accel;
mod algebra;
mod constants;
mod crba;
mod kinematics;
mod rnea;

pub use constants::ROUND_OFF_SNAP;

use crate::expr::{Graph, Id, Tape, Var};
use crate::robot::Robot;
use kinematics::{constant_vec, TreeModel};
use nalgebra::Vector3;
use rnea::{reference_torques, PassInputs};

/// One of the derived quantities.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// M(q), symmetric: only the lower triangle is an output.
    Mass,
    /// C(q, q̇), Christoffel-consistent (controller.md §1).
    Coriolis,
    /// G(q).
    Gravity,
    /// τ_ref = M(q) q̈r + C(q, q̇) q̇r + G(q).
    TauRef,
    /// â = M⁻¹ (τ − C q̇ − G − τ̂d), eq. (3).
    Accel,
}

impl Quantity {
    pub const ALL: [Quantity; 5] = [
        Quantity::Mass,
        Quantity::Coriolis,
        Quantity::Gravity,
        Quantity::TauRef,
        Quantity::Accel,
    ];

    /// The name used in reports (`--stats`).
    pub fn key(self) -> &'static str {
        match self {
            Quantity::Mass => "M",
            Quantity::Coriolis => "C",
            Quantity::Gravity => "G",
            Quantity::TauRef => "tau_ref",
            Quantity::Accel => "accel",
        }
    }
}

/// How the closed form of â (eq. (3)) is derived (issue 3 §2). [`ClosedForm::derive_snapped`]
/// builds every method that applies to the robot in the same graph and keeps the one with the
/// smaller operation count ([`crate::expr::OpCount::total`] of the â outputs alone, shared
/// subexpressions counted once); see [`ClosedForm::accel_method`]. Measured: LᵀDL is cheaper
/// for the 6- and 7-joint example arms by 10–25 % (CRBA and the Newton–Euler bias fold the
/// URDFs' sparse geometry well) and for branched trees (no fill-in), the two are within a few
/// operations on 2–4-joint robots (the SCARA under vertical gravity goes to ABA), and ABA wins
/// on long chains of general geometry (from about 12 bodies), as its O(n) against O(n³)
/// predicts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AccelMethod {
    /// M⁻¹ (τ − τ̂d − (C q̇ + G)) by a symbolic LᵀDL factorisation of the closed-form M
    /// (module `accel`). Applies to every robot.
    Ltdl,
    /// The articulated-body algorithm traced through the graph with applied forces τ − τ̂d
    /// (module `aba`). Not for robots with mimic bodies, whose constraint ABA cannot express.
    ArticulatedBody,
}

/// The closed forms of one robot, sharing one graph.
pub struct ClosedForm {
    pub graph: Graph,
    pub dof: usize,
    /// M (both triangles, the same nodes).
    pub mass: Vec<Vec<Id>>,
    pub coriolis: Vec<Vec<Id>>,
    pub gravity: Vec<Id>,
    pub tau_ref: Vec<Id>,
    /// The cheaper method of â for this robot (ties go to [`AccelMethod::Ltdl`]); robots with
    /// mimic bodies always get `Ltdl`.
    pub accel_method: AccelMethod,
    /// â by LᵀDL.
    accel_ltdl: Vec<Id>,
    /// â by ABA, unless the robot has mimic bodies.
    accel_aba: Option<Vec<Id>>,
}

impl ClosedForm {
    /// Derives every quantity for `robot` under the gravitational acceleration `gravity`
    /// (base frame), snapping round-off only (see [`ROUND_OFF_SNAP`]).
    pub fn derive(robot: &Robot, gravity: &Vector3<f64>) -> ClosedForm {
        ClosedForm::derive_snapped(robot, gravity, ROUND_OFF_SNAP)
    }

    /// As [`ClosedForm::derive`], treating rotations and axes within `unit_snap` of signed
    /// permutations and coordinate axes as exactly those (module `constants`).
    pub fn derive_snapped(robot: &Robot, gravity: &Vector3<f64>, unit_snap: f64) -> ClosedForm {
        let mut g = Graph::new();
        let tree = TreeModel::new(&mut g, robot, unit_snap);
        let n = robot.dof();
        let vars = |g: &mut Graph, var: fn(usize) -> Var| -> Vec<Id> {
            (0..n).map(|i| g.var(var(i))).collect()
        };
        let qd = vars(&mut g, Var::Qd);
        let qdr = vars(&mut g, Var::Qdr);
        let qddr = vars(&mut g, Var::Qddr);
        let tau = vars(&mut g, Var::Tau);
        let tau_hat = vars(&mut g, Var::TauHat);
        let zeros = vec![g.zero(); n];
        let gravity = constant_vec(&mut g, gravity);
        let no_gravity = [g.zero(); 3];

        let mass = crba::mass_matrix(&mut g, &tree);
        let tau_ref = reference_torques(
            &mut g,
            &tree,
            &PassInputs {
                qd: &qd,
                qdr: &qdr,
                qddr: &qddr,
                gravity,
            },
        );
        let gravity_torques = reference_torques(
            &mut g,
            &tree,
            &PassInputs {
                qd: &zeros,
                qdr: &zeros,
                qddr: &zeros,
                gravity,
            },
        );
        let columns: Vec<Vec<Id>> = (0..n)
            .map(|j| {
                let mut unit = zeros.clone();
                unit[j] = g.one();
                reference_torques(
                    &mut g,
                    &tree,
                    &PassInputs {
                        qd: &qd,
                        qdr: &unit,
                        qddr: &zeros,
                        gravity: no_gravity,
                    },
                )
            })
            .collect();
        let coriolis = (0..n)
            .map(|i| (0..n).map(|j| columns[j][i]).collect())
            .collect();
        let bias = reference_torques(
            &mut g,
            &tree,
            &PassInputs {
                qd: &qd,
                qdr: &qd,
                qddr: &zeros,
                gravity,
            },
        );
        let applied: Vec<Id> = (0..n).map(|i| g.sub(tau[i], tau_hat[i])).collect();
        let rhs: Vec<Id> = (0..n).map(|i| g.sub(applied[i], bias[i])).collect();
        let accel_ltdl = accel::solve(&mut g, &mass, &rhs);
        let accel_aba = aba::accelerations(&mut g, &tree, &qd, &applied, &gravity);
        let cost = |x: &[Id]| {
            Tape::new(&g, &numbered(Quantity::Accel.key(), x))
                .op_count()
                .total
        };
        let accel_method = match &accel_aba {
            Some(x) if cost(x) < cost(&accel_ltdl) => AccelMethod::ArticulatedBody,
            _ => AccelMethod::Ltdl,
        };
        ClosedForm {
            graph: g,
            dof: n,
            mass,
            coriolis,
            gravity: gravity_torques,
            tau_ref,
            accel_method,
            accel_ltdl,
            accel_aba,
        }
    }

    /// â by [`ClosedForm::accel_method`], the cheaper form.
    pub fn accel(&self) -> &[Id] {
        match (self.accel_method, &self.accel_aba) {
            (AccelMethod::ArticulatedBody, Some(aba)) => aba,
            _ => &self.accel_ltdl,
        }
    }

    /// â by `method`, or `None` when the method does not apply to the robot
    /// ([`AccelMethod::ArticulatedBody`] with mimic bodies). Both forms live in
    /// [`ClosedForm::graph`], so they can be lowered and compared side by side.
    pub fn accel_by(&self, method: AccelMethod) -> Option<&[Id]> {
        match method {
            AccelMethod::Ltdl => Some(&self.accel_ltdl),
            AccelMethod::ArticulatedBody => self.accel_aba.as_deref(),
        }
    }

    /// The named outputs of a quantity (1-based names: `M[1][1]`, `C[1][2]`, `G[1]`, …).
    pub fn outputs(&self, quantity: Quantity) -> Vec<(String, Id)> {
        let vector = |v: &[Id]| numbered(quantity.key(), v);
        match quantity {
            Quantity::Mass => (0..self.dof)
                .flat_map(|i| (0..=i).map(move |j| (i, j)))
                .map(|(i, j)| (format!("M[{}][{}]", i + 1, j + 1), self.mass[i][j]))
                .collect(),
            Quantity::Coriolis => (0..self.dof)
                .flat_map(|i| (0..self.dof).map(move |j| (i, j)))
                .map(|(i, j)| (format!("C[{}][{}]", i + 1, j + 1), self.coriolis[i][j]))
                .collect(),
            Quantity::Gravity => vector(&self.gravity),
            Quantity::TauRef => vector(&self.tau_ref),
            Quantity::Accel => vector(self.accel()),
        }
    }

    /// The lowered form of one quantity (only the nodes it needs).
    pub fn tape(&self, quantity: Quantity) -> Tape {
        Tape::new(&self.graph, &self.outputs(quantity))
    }

    /// One tape for several quantities, sharing their common subexpressions.
    pub fn combined_tape(&self, quantities: &[Quantity]) -> Tape {
        let outputs: Vec<(String, Id)> = quantities.iter().flat_map(|&q| self.outputs(q)).collect();
        Tape::new(&self.graph, &outputs)
    }
}

/// `key[1]`, `key[2]`, … for the entries of a vector quantity.
fn numbered(key: &str, v: &[Id]) -> Vec<(String, Id)> {
    v.iter()
        .enumerate()
        .map(|(i, &id)| (format!("{key}[{}]", i + 1), id))
        .collect()
}
