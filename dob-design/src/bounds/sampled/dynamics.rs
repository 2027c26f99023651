//! The sampled estimates of the bounds of controller.md §5 and §6b, from the numeric
//! reference dynamics only ([`crate::rbd`], independent of the closed forms):
//!
//! | estimate                | quantity                    | sense | at fixed q              |
//! |-------------------------|-----------------------------|-------|-------------------------|
//! | `m_eig_min` (Mm)        | λmin(M(q))                  | min   | ignores q̇               |
//! | `m_eig_max` (MM)        | λmax(M(q))                  | max   | ignores q̇               |
//! | `c_norm_max` (CM)       | ‖C(q, q̇)‖₂                  | max   | ‖Σᵢ q̇ᵢ Cᵢ(q)‖₂          |
//! | `mdot_norm_max`         | ‖Ṁ(q, q̇)‖₂                  | max   | ‖Σᵢ q̇ᵢ ∂M/∂qᵢ‖₂         |
//! | `minv_dot_norm_max` (δ) | ‖d/dt M⁻¹‖₂ = ‖M⁻¹ Ṁ M⁻¹‖₂   | max   | ‖Σᵢ q̇ᵢ M⁻¹ ∂M/∂qᵢ M⁻¹‖₂ |
//!
//! The three norms are even and convex in q̇, so the velocity-box vertices up to sign suffice.
//! ∂M/∂q from [`rbd::mass_matrix_derivatives`], once per position; Cᵢ = ∂C/∂q̇ᵢ from it by the
//! Christoffel symbols of controller.md §1 ([`rbd::coriolis_matrix`] contracts them with one q̇
//! and would recompute ∂M/∂q for every i; the tests compare with it). Ṁ and d/dt M⁻¹ are
//! symmetric, so their norm is the largest |eigenvalue|; M⁻¹ by Cholesky.

use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::Serialize;

use super::{sample_extremum, Estimate, Objective, SamplingSettings, Sense, VelocityShape};
use crate::rbd;
use crate::region::Region;
use crate::robot::Robot;

/// The five sampled estimates over R, each with the state it was attained at.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SampledBounds {
    /// Estimate of Mm = min λmin(M(q)) (an upper bound of it).
    pub m_eig_min: Estimate,
    /// Estimate of MM = max λmax(M(q)) (a lower bound of it).
    pub m_eig_max: Estimate,
    /// Estimate of CM = max ‖C(q, q̇)‖₂.
    pub c_norm_max: Estimate,
    /// Estimate of sup ‖Ṁ(q, q̇)‖₂ (condition (6w)).
    pub mdot_norm_max: Estimate,
    /// Estimate of δ = max ‖M⁻¹ Ṁ M⁻¹‖₂.
    pub minv_dot_norm_max: Estimate,
}

/// Estimates Mm, MM, CM, sup‖Ṁ‖ and δ of `robot` over `region` (see the module
/// documentation), all five with `settings`.
///
/// # Panics
/// If `region` has another number of coordinates than `robot` (build it with
/// [`Region::new`] from the same robot).
pub fn sampled_bounds(
    robot: &Robot,
    region: &Region,
    settings: &SamplingSettings,
) -> SampledBounds {
    sampled_bounds_with(
        robot,
        region,
        &Sampling {
            mass: *settings,
            rates: *settings,
        },
    )
}

/// How hard each kind of estimate is searched.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sampling {
    /// Mm and MM: one eigenvalue problem of M per position.
    pub mass: SamplingSettings,
    /// CM, sup‖Ṁ‖ and δ: ∂M/∂q and a norm at up to [`SamplingSettings::vertices`] velocities
    /// per position, a few hundred times the work of the former.
    pub rates: SamplingSettings,
}

/// As [`sampled_bounds`], with the estimates of M's eigenvalues and of the rate norms each
/// searched as `sampling` says. The five searches are independent and run in parallel; each is
/// sequential, so the estimates do not depend on the number of threads.
///
/// # Panics
/// As [`sampled_bounds`].
pub fn sampled_bounds_with(robot: &Robot, region: &Region, sampling: &Sampling) -> SampledBounds {
    assert_eq!(
        region.dof(),
        robot.dof(),
        "sampled_bounds: the region has {} coordinates, robot `{}` has {}",
        region.dof(),
        robot.name,
        robot.dof()
    );
    let quantities = [
        Quantity::MassEigenMin,
        Quantity::MassEigenMax,
        Quantity::CoriolisNorm,
        Quantity::MassRateNorm,
        Quantity::InverseMassRateNorm,
    ];
    let estimates: Vec<Estimate> = quantities
        .into_par_iter()
        .map(|quantity| {
            let settings = match quantity {
                Quantity::MassEigenMin | Quantity::MassEigenMax => &sampling.mass,
                _ => &sampling.rates,
            };
            sample_extremum(region, &Dynamics { robot, quantity }, settings)
        })
        .collect();
    let [m_eig_min, m_eig_max, c_norm_max, mdot_norm_max, minv_dot_norm_max]: [Estimate; 5] =
        estimates.try_into().expect("one estimate per quantity");
    SampledBounds {
        m_eig_min,
        m_eig_max,
        c_norm_max,
        mdot_norm_max,
        minv_dot_norm_max,
    }
}

#[derive(Clone, Copy)]
enum Quantity {
    MassEigenMin,
    MassEigenMax,
    CoriolisNorm,
    MassRateNorm,
    InverseMassRateNorm,
}

/// One row of the module table as an [`Objective`].
struct Dynamics<'a> {
    robot: &'a Robot,
    quantity: Quantity,
}

impl Objective for Dynamics<'_> {
    fn sense(&self) -> Sense {
        match self.quantity {
            Quantity::MassEigenMin => Sense::Min,
            _ => Sense::Max,
        }
    }

    fn velocity_shape(&self) -> VelocityShape {
        match self.quantity {
            Quantity::MassEigenMin | Quantity::MassEigenMax => VelocityShape::Independent,
            _ => VelocityShape::Vertices { even: true },
        }
    }

    fn at(&self, q: &[f64]) -> impl Fn(&[f64]) -> f64 {
        let at_q = self.at_q(q);
        move |qd: &[f64]| at_q.value(qd)
    }

    /// The norms are bounded by the Frobenius norm, ‖A‖₂ ≤ ‖A‖_F, which is cheap: vertices
    /// are tried in decreasing Frobenius norm until it drops below the best norm found. A
    /// vertex of the largest norm always has a Frobenius norm at least as large, so it is
    /// never skipped and the result is that of the default.
    fn best_vertex(&self, q: &[f64], vertices: &[Vec<f64>]) -> (f64, usize) {
        let (terms, symmetric) = match self.at_q(q) {
            AtQ::Constant(value) => return (value, 0),
            AtQ::Norm { terms, symmetric } => (terms, symmetric),
        };
        let sums: Vec<DMatrix<f64>> = vertices.iter().map(|v| combination(&terms, v)).collect();
        let mut order: Vec<(f64, usize)> = sums
            .iter()
            .enumerate()
            .map(|(i, a)| (a.norm() * (1.0 + FROBENIUS_SLACK), i))
            .collect();
        order.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut best: Option<(f64, usize)> = None;
        for (bound, i) in order {
            if best.is_some_and(|(value, _)| bound < value) {
                break;
            }
            let value = spectral_norm(&sums[i], symmetric);
            let better = match best {
                None => true,
                Some(b) => value > b.0 || (value == b.0 && i < b.1),
            };
            if better {
                best = Some((value, i));
            }
        }
        best.expect("a vertex set is never empty")
    }
}

/// Relative slack on the Frobenius bound, so that rounding (a few n² ulps on either side)
/// never lets a computed ‖A‖_F fall below the computed ‖A‖₂ of the same matrix.
const FROBENIUS_SLACK: f64 = 1e-10;

impl Dynamics<'_> {
    fn at_q(&self, q: &[f64]) -> AtQ {
        let robot = self.robot;
        match self.quantity {
            Quantity::MassEigenMin => {
                AtQ::Constant(rbd::mass_matrix(robot, q).symmetric_eigenvalues().min())
            }
            Quantity::MassEigenMax => {
                AtQ::Constant(rbd::mass_matrix(robot, q).symmetric_eigenvalues().max())
            }
            Quantity::CoriolisNorm => {
                // Cᵢ = ∂C/∂q̇ᵢ from the Christoffel symbols of controller.md §1:
                // (Cᵢ)_kj = ½ (∂M_kj/∂qᵢ + ∂M_ki/∂q_j − ∂M_ij/∂q_k), one ∂M/∂q for all i.
                let dm = rbd::mass_matrix_derivatives(robot, q);
                let n = q.len();
                let terms = (0..n)
                    .map(|i| DMatrix::from_fn(n, n, |k, j| rbd::christoffel_symbol(&dm, k, i, j)))
                    .collect();
                AtQ::Norm {
                    terms,
                    symmetric: false,
                }
            }
            Quantity::MassRateNorm => AtQ::Norm {
                terms: rbd::mass_matrix_derivatives(robot, q),
                symmetric: true,
            },
            Quantity::InverseMassRateNorm => match rbd::mass_matrix(robot, q).cholesky() {
                // M⁻¹ (∂M/∂qᵢ) M⁻¹, by two solves (the second on the transpose).
                Some(m) => AtQ::Norm {
                    terms: rbd::mass_matrix_derivatives(robot, q)
                        .iter()
                        .map(|d| m.solve(&m.solve(d).transpose()))
                        .collect(),
                    symmetric: true,
                },
                // M is numerically singular at q: M⁻¹, and with it δ, is unbounded there.
                None => AtQ::Constant(f64::INFINITY),
            },
        }
    }
}

/// A quantity at fixed q as a function of q̇.
enum AtQ {
    /// Independent of q̇.
    Constant(f64),
    /// ‖Σᵢ q̇ᵢ Aᵢ‖₂ for the matrices Aᵢ = `terms[i]`.
    Norm {
        terms: Vec<DMatrix<f64>>,
        symmetric: bool,
    },
}

impl AtQ {
    fn value(&self, qd: &[f64]) -> f64 {
        match self {
            AtQ::Constant(value) => *value,
            AtQ::Norm { terms, symmetric } => spectral_norm(&combination(terms, qd), *symmetric),
        }
    }
}

/// Σᵢ q̇ᵢ Aᵢ.
fn combination(terms: &[DMatrix<f64>], qd: &[f64]) -> DMatrix<f64> {
    let mut sum = DMatrix::<f64>::zeros(qd.len(), qd.len());
    for (a, &v) in terms.iter().zip(qd) {
        sum.zip_apply(a, |s, x| *s += v * x);
    }
    sum
}

/// ‖A‖₂: the largest |eigenvalue| of a symmetric A, else √λmax(AᵀA) (the largest singular
/// value; a symmetric eigenproblem is cheaper than the SVD, and the largest eigenvalue of AᵀA
/// is computed to a few ulps of ‖A‖₂²).
fn spectral_norm(a: &DMatrix<f64>, symmetric: bool) -> f64 {
    if symmetric {
        a.symmetric_eigenvalues().amax()
    } else {
        a.tr_mul(a).symmetric_eigenvalues().max().sqrt()
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::bounds::sampled::vertices::vertex_set;
    use crate::bounds::sampled::MAX_VERTICES;
    use crate::robot::{load_file, Selection};

    /// The Frobenius pruning returns what trying every vertex returns (value and first index),
    /// bit for bit: the same matrices reach the same eigen solver.
    #[test]
    fn pruning_keeps_the_best_vertex() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/urdf/panda_arm.urdf");
        let robot = load_file(&path, &Selection::default()).expect("example loads");
        let speeds: Vec<f64> = robot
            .joints
            .iter()
            .map(|j| j.limits.velocity.unwrap())
            .collect();
        let (vertices, _) = vertex_set(&speeds, true, 0, MAX_VERTICES);
        for quantity in [
            Quantity::CoriolisNorm,
            Quantity::MassRateNorm,
            Quantity::InverseMassRateNorm,
        ] {
            let objective = Dynamics {
                robot: &robot,
                quantity,
            };
            for k in 0..8 {
                let q: Vec<f64> = (0..7).map(|i| ((3 * k + i) as f64 * 0.77).sin()).collect();
                let f = objective.at(&q);
                let every = vertices
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (f(v), i))
                    .fold((f64::NEG_INFINITY, 0), |b, c| if c.0 > b.0 { c } else { b });
                assert_eq!(objective.best_vertex(&q, &vertices), every);
            }
        }
    }
}
