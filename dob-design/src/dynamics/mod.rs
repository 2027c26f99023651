//! Closed-form dynamics: M(q), C(q, q̇), G(q), the reference torque τ_ref = M q̈r + C q̇r + G
//! (controller.md §3), the model acceleration â of eq. (3), and the generalised momentum
//! p = M q̇ and Cᵀ q̇ of the momentum structure (§6c, eq. (7)), derived by tracing the
//! recursive algorithms through the expression graph rather than expanding a Lagrangian, so
//! that expression size stays linear in the tree.
//!
//! Inputs are the [`symbols`]: q, q̇, q̇r, q̈r, the applied torque τ and the disturbance
//! estimate τ̂d; gravity is a constant of the derivation.

mod aba;
mod accel;
mod algebra;
mod constants;
mod crba;
mod kinematics;
mod momentum;
mod rnea;
pub mod symbols;

pub use constants::ROUND_OFF_SNAP;

use crate::expr::{Graph, Id, Ir, Label, Output, Shape, Symbol};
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
    /// The generalised momentum p = M(q) q̇ of the momentum structure (controller.md §6c), by
    /// [`ClosedForm::momentum_method`], the cheaper of [`MomentumMethod`]'s two forms.
    Momentum,
    /// Cᵀ(q, q̇) q̇ = ∂T/∂q, T = ½ q̇ᵀ M(q) q̇: the velocity term of the momentum rate,
    /// controller.md eq. (7); by [`ClosedForm::coriolis_transpose_method`], the cheaper of
    /// [`MomentumMethod`]'s two forms.
    CoriolisTranspose,
}

impl Quantity {
    pub const ALL: [Quantity; 7] = [
        Quantity::Mass,
        Quantity::Coriolis,
        Quantity::Gravity,
        Quantity::TauRef,
        Quantity::Accel,
        Quantity::Momentum,
        Quantity::CoriolisTranspose,
    ];

    /// The output symbol.
    pub fn symbol(self) -> Symbol {
        match self {
            Quantity::Mass => symbols::MASS,
            Quantity::Coriolis => symbols::CORIOLIS,
            Quantity::Gravity => symbols::GRAVITY,
            Quantity::TauRef => symbols::TAU_REF,
            Quantity::Accel => symbols::ACCEL,
            Quantity::Momentum => symbols::MOMENTUM,
            Quantity::CoriolisTranspose => symbols::CORIOLIS_TRANSPOSE,
        }
    }

    /// The name used in reports (`--stats`): the symbol's text, e.g. `tau_ref`.
    pub fn key(self) -> &'static str {
        self.symbol().text()
    }

    /// The label of its block in a lowered form.
    pub fn label(self) -> Label {
        Label::of(self.symbol())
    }
}

/// How the closed form of â (eq. (3)) is derived. [`ClosedForm::derive_snapped`]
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

/// How p = M q̇ and Cᵀ q̇ = ∂T/∂q (controller.md §6c, eq. (7)) are derived (module
/// `momentum`). [`ClosedForm::derive_snapped`] builds both forms of each in the same graph and
/// keeps, for each quantity on its own, the one with the smaller operation count (as for â,
/// [`AccelMethod`]). Measured on the example robots, operations from M against by the passes
/// (p; Cᵀ q̇): from M on the 2-link arm
/// (10 against 16; 7 against 10) and the SCARA (20 against 55; 7 against 41), whose M has a
/// handful of terms; the passes on the 6- and 7-joint arms (243 against 272; 249 against
/// 622, and 428 against 551; 446 against 1753), where the partials of M cost three to four
/// times M; for the prismatic chain and the mimic gripper p from M (196
/// against 202, 248 against 284) and Cᵀ q̇ by the passes (212 against 383, 276 against 461).
/// A third way to Cᵀ q̇, Ṁ q̇ − C q̇ from the time derivative of p and the Newton–Euler C q̇, costs
/// 3.6–13 times the kept form on every example (27 to 1621 operations) and is not built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MomentumMethod {
    /// From the closed-form M: p = M q̇, and Cᵀ q̇ by symbolic partials of ½ q̇ᵀ M q̇.
    Mass,
    /// One velocity pass and one momentum pass over the tree.
    Pass,
}

impl MomentumMethod {
    pub const ALL: [MomentumMethod; 2] = [MomentumMethod::Mass, MomentumMethod::Pass];
}

/// The two forms of one quantity of [`MomentumMethod`], in the order of
/// [`MomentumMethod::ALL`].
type MomentumForms = [Vec<Id>; 2];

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
    /// The cheaper method of p for this robot (ties go to [`MomentumMethod::Mass`]).
    pub momentum_method: MomentumMethod,
    /// The cheaper method of Cᵀ q̇ for this robot (ties go to [`MomentumMethod::Mass`]).
    pub coriolis_transpose_method: MomentumMethod,
    momentum: MomentumForms,
    coriolis_transpose: MomentumForms,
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
        let vars = |g: &mut Graph, symbol: Symbol| -> Vec<Id> {
            (0..n).map(|i| g.var(symbol.at(i))).collect()
        };
        let qd = vars(&mut g, symbols::QD);
        let qdr = vars(&mut g, symbols::QD_R);
        let qddr = vars(&mut g, symbols::QDD_R);
        let tau = vars(&mut g, symbols::TAU);
        let tau_hat = vars(&mut g, symbols::TAU_HAT);
        let zeros = vec![g.zero(); n];
        let gravity = constant_vec(&mut g, gravity);
        let no_gravity = [g.zero(); 3];

        let mass = in_section(&mut g, "M(q) by the composite-rigid-body algorithm", |g| {
            crba::mass_matrix(g, &tree)
        });
        // The Newton–Euler passes share their nodes (the velocities above all), and a node keeps
        // the section of the pass that made it first: the first pass's sections name the pass
        // and the body only; each later pass names its quantity too.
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
        g.push_section("G(q), the pass at rest (controller.md §1)");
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
        g.pop_section();
        let columns: Vec<Vec<Id>> = (0..n)
            .map(|j| {
                let mut unit = zeros.clone();
                unit[j] = g.one();
                g.push_section(format!(
                    "column `{}` of C(q, q̇), the pass at q̇r = e_j (controller.md §1)",
                    robot.joints[j].name
                ));
                let column = reference_torques(
                    &mut g,
                    &tree,
                    &PassInputs {
                        qd: &qd,
                        qdr: &unit,
                        qddr: &zeros,
                        gravity: no_gravity,
                    },
                );
                g.pop_section();
                column
            })
            .collect();
        let coriolis = (0..n)
            .map(|i| (0..n).map(|j| columns[j][i]).collect())
            .collect();
        g.push_section("C q̇ + G, the pass at q̇r = q̇");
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
        g.pop_section();
        g.push_section("â = M⁻¹(τ − τ̂d − C q̇ − G) (controller.md eq. (3))");
        let applied: Vec<Id> = (0..n).map(|i| g.sub(tau[i], tau_hat[i])).collect();
        let accel_ltdl = in_section(&mut g, "LᵀDL of M", |g| {
            let rhs: Vec<Id> = (0..n).map(|i| g.sub(applied[i], bias[i])).collect();
            accel::solve(g, &mass, &rhs)
        });
        let accel_aba = in_section(&mut g, "articulated-body algorithm", |g| {
            aba::accelerations(g, &tree, &qd, &applied, &gravity)
        });
        g.pop_section();
        let momenta = "the momentum p and Cᵀq̇ (controller.md §6c, eq. (7))";
        let by_mass = in_section(&mut g, format!("{momenta} from M"), |g| {
            momentum::by_mass(g, &mass, &qd)
        });
        let by_pass = in_section(&mut g, momenta, |g| momentum::by_pass(g, &tree, &qd));
        let momentum = [by_mass.momentum, by_pass.momentum];
        let coriolis_transpose = [by_mass.coriolis_transpose, by_pass.coriolis_transpose];
        let momentum_method = cheaper(&g, Quantity::Momentum, &momentum);
        let coriolis_transpose_method =
            cheaper(&g, Quantity::CoriolisTranspose, &coriolis_transpose);
        let accel_cost = |x: &[Id]| vector_cost(&g, Quantity::Accel, x);
        let accel_method = match &accel_aba {
            Some(x) if accel_cost(x) < accel_cost(&accel_ltdl) => AccelMethod::ArticulatedBody,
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
            momentum_method,
            coriolis_transpose_method,
            momentum,
            coriolis_transpose,
        }
    }

    /// â by [`ClosedForm::accel_method`], the cheaper form.
    pub fn accel(&self) -> &[Id] {
        match (self.accel_method, &self.accel_aba) {
            (AccelMethod::ArticulatedBody, Some(aba)) => aba,
            _ => &self.accel_ltdl,
        }
    }

    /// M(q)·z2 (the product of the weighted observer (4w), controller.md §6b), with the inputs
    /// [`symbols::Z2`]; added to [`ClosedForm::graph`].
    pub fn mass_times_z2(&mut self) -> Vec<Id> {
        let n = self.dof;
        let z: Vec<Id> = (0..n).map(|j| self.graph.var(symbols::Z2.at(j))).collect();
        let mass = &self.mass;
        in_section(
            &mut self.graph,
            "M(q) z2 of the weighted observer (controller.md eq. (4w))",
            |g| (0..n).map(|i| g.dot(&mass[i], &z)).collect(),
        )
    }

    /// M⁻¹ (both triangles, the same nodes), by the LᵀDL factorisation of M that â uses, with
    /// the columns of the identity as right-hand sides: the closed form behind the bounds of
    /// d/dt M⁻¹ (controller.md §5). Added to [`ClosedForm::graph`].
    pub fn mass_inverse(&mut self) -> Vec<Vec<Id>> {
        let n = self.dof;
        let columns: Vec<Vec<Id>> = (0..n)
            .map(|j| {
                let unit: Vec<Id> = (0..n)
                    .map(|i| {
                        if i == j {
                            self.graph.one()
                        } else {
                            self.graph.zero()
                        }
                    })
                    .collect();
                accel::solve(&mut self.graph, &self.mass, &unit)
            })
            .collect();
        // Symmetric in exact arithmetic; the lower triangle is taken from column j ≤ i.
        (0..n)
            .map(|i| (0..n).map(|j| columns[i.min(j)][i.max(j)]).collect())
            .collect()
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

    /// p by `method`; both forms live in [`ClosedForm::graph`].
    pub fn momentum_by(&self, method: MomentumMethod) -> &[Id] {
        &self.momentum[method as usize]
    }

    /// Cᵀ q̇ by `method`; both forms live in [`ClosedForm::graph`].
    pub fn coriolis_transpose_by(&self, method: MomentumMethod) -> &[Id] {
        &self.coriolis_transpose[method as usize]
    }

    /// The output block of a quantity: M as its lower triangle ([`Shape::Symmetric`]), C as
    /// an n×n matrix, the others as vectors.
    pub fn output(&self, quantity: Quantity) -> Output {
        let n = self.dof;
        let (shape, nodes) = match quantity {
            Quantity::Mass => (
                Shape::Symmetric(n),
                (0..n)
                    .flat_map(|i| (0..=i).map(move |j| (i, j)))
                    .map(|(i, j)| self.mass[i][j])
                    .collect(),
            ),
            Quantity::Coriolis => (
                Shape::Matrix { rows: n, cols: n },
                self.coriolis.iter().flatten().copied().collect(),
            ),
            Quantity::Gravity => (Shape::Vector(n), self.gravity.clone()),
            Quantity::TauRef => (Shape::Vector(n), self.tau_ref.clone()),
            Quantity::Accel => (Shape::Vector(n), self.accel().to_vec()),
            Quantity::Momentum => (
                Shape::Vector(n),
                self.momentum_by(self.momentum_method).to_vec(),
            ),
            Quantity::CoriolisTranspose => (
                Shape::Vector(n),
                self.coriolis_transpose_by(self.coriolis_transpose_method)
                    .to_vec(),
            ),
        };
        Output {
            label: quantity.label(),
            shape,
            nodes,
        }
    }

    /// The lowered form of some quantities, one block each, sharing their common
    /// subexpressions (only the nodes they need).
    pub fn ir(&self, quantities: &[Quantity]) -> Ir {
        let outputs: Vec<Output> = quantities.iter().map(|&q| self.output(q)).collect();
        Ir::lower(&self.graph, &outputs)
    }
}

/// `build`'s result, its new nodes in the graph's section `name` (inside the open ones).
fn in_section<T>(g: &mut Graph, name: impl Into<String>, build: impl FnOnce(&mut Graph) -> T) -> T {
    g.push_section(name);
    let built = build(g);
    g.pop_section();
    built
}

/// The operation count of the vector `nodes` lowered alone as `quantity` (shared
/// subexpressions counted once).
fn vector_cost(g: &Graph, quantity: Quantity, nodes: &[Id]) -> usize {
    let output = Output {
        label: quantity.label(),
        shape: Shape::Vector(nodes.len()),
        nodes: nodes.to_vec(),
    };
    Ir::lower(g, &[output]).op_count().total
}

/// The method of the cheaper of `forms` of `quantity` (the first on a tie).
fn cheaper(g: &Graph, quantity: Quantity, forms: &MomentumForms) -> MomentumMethod {
    let [mass, pass] = forms.each_ref().map(|x| vector_cost(g, quantity, x));
    if pass < mass {
        MomentumMethod::Pass
    } else {
        MomentumMethod::Mass
    }
}
