//! The semidefinite program behind the weighted synthesis: a gain matrix X whose generalised
//! eigenvalues against the inertia M(q) are as large as possible and bounded above,
//!
//! ```text
//! maximise ρ  subject to  X + F_j − ρ G_j ⪰ 0   (the lower constraints)
//!                         U_k − X ⪰ 0           (the upper constraints),
//! ```
//!
//! X in a [`GainForm`]. For the velocity gain (controller.md §6b) F_j = 0, G_j = M(q_j) and
//! U_k = ω M(q_k): the velocity loop's rates M⁻¹K1 lie in [ρ, ω] at the sampled states. For
//! the observer, F_j = ½Ṁ(q_j, q̇_j) and G_j = M(q_j): αL + ½Ṁ ⪰ ρM, the decay of the (6w)
//! term in the inertia metric, with the observer's rates below ω.

use super::form::{GainForm, MatrixVariable};
use super::sdp::{Lmi, ProblemError, Sdp, SdpError, SdpSolution};
use nalgebra::DMatrix;

/// One lower constraint X + F − ρG ⪰ 0.
pub struct Lower {
    pub f: DMatrix<f64>,
    pub g: DMatrix<f64>,
}

/// The optimum of the pencil program.
pub struct Pencil {
    pub x: DMatrix<f64>,
    pub rho: f64,
    pub solution: SdpSolution,
}

/// Why the program could not be solved.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PencilError {
    #[error("{0}")]
    Problem(#[from] ProblemError),
    #[error("{0}")]
    Solver(#[from] SdpError),
}

/// sym(A) = (A + Aᵀ)/2, exactly symmetric in floating point.
pub fn sym(a: &DMatrix<f64>) -> DMatrix<f64> {
    (a + a.transpose()) * 0.5
}

/// Solves the pencil program (module documentation).
pub fn solve(
    form: GainForm,
    n: usize,
    lower: &[Lower],
    upper: &[DMatrix<f64>],
) -> Result<Pencil, PencilError> {
    let x = MatrixVariable::new(form, n, 0);
    let rho = x.end();
    let mut sdp = Sdp::new(rho + 1);
    let mut objective = vec![0.0; rho + 1];
    objective[rho] = 1.0;
    sdp.maximise(objective)?;
    for c in lower {
        let terms = x.coefficients().chain([(rho, -sym(&c.g))]);
        sdp.add_lmi(Lmi::new(sym(&c.f), terms)?)?;
    }
    for u in upper {
        let terms = x.coefficients().map(|(k, b)| (k, -b));
        sdp.add_lmi(Lmi::new(sym(u), terms)?)?;
    }
    let solution = sdp.solve()?;
    Ok(Pencil {
        x: sym(&x.value(&solution.x)),
        rho: solution.x[rho],
        solution,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With one diagonal M and X diagonal, ρM ⪯ X ⪯ ωM is met with X = ωM and ρ = ω: the
    /// optimum is the upper bound itself.
    #[test]
    fn a_single_diagonal_inertia_gives_the_upper_bound() {
        let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![2.0, 0.5]));
        let p = solve(
            GainForm::Diagonal,
            2,
            &[Lower {
                f: DMatrix::zeros(2, 2),
                g: m.clone(),
            }],
            &[&m * 10.0],
        )
        .expect("solvable");
        assert!((p.rho - 10.0).abs() < 1e-6, "{}", p.rho);
        assert!((&p.x - &m * 10.0).norm() < 1e-5, "{}", p.x);
    }

    /// Two inertias whose ratio differs per joint: diag(1, 1) and diag(1, 4). A diagonal X
    /// with X ⪯ ω·M_k for both is at most ω·diag(1, 1); ρ·M_k ⪯ X then gives ρ ≤ ω/4 from the
    /// second joint of the second inertia. A scalar X does no better here.
    #[test]
    fn the_spread_of_the_inertias_limits_the_rate() {
        let a = DMatrix::identity(2, 2);
        let b = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 4.0]));
        let lower = [
            Lower {
                f: DMatrix::zeros(2, 2),
                g: a.clone(),
            },
            Lower {
                f: DMatrix::zeros(2, 2),
                g: b.clone(),
            },
        ];
        let p = solve(GainForm::Diagonal, 2, &lower, &[&a * 8.0, &b * 8.0]).expect("solvable");
        assert!((p.rho - 2.0).abs() < 1e-6, "{}", p.rho);
    }

    /// An indefinite F lowers ρ by its negative eigenvalue over the inertia: X = ωI,
    /// F = diag(−3, 3), G = I gives ρ = ω − 3.
    #[test]
    fn a_negative_perturbation_costs_its_eigenvalue() {
        let i = DMatrix::identity(2, 2);
        let f = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-3.0, 3.0]));
        let p = solve(
            GainForm::Scalar,
            2,
            &[Lower { f, g: i.clone() }],
            &[&i * 5.0],
        )
        .expect("solvable");
        assert!((p.rho - 2.0).abs() < 1e-6, "{}", p.rho);
    }
}
