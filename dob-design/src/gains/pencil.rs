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
//!
//! A robot's inertias can be far from unit size (10⁻⁵ kg·m² on the Allegro hand's fingers,
//! against rates of hundreds), and the interior-point solver then stops with a numerical
//! error. Such a programme is solved again in equilibrated coordinates: every matrix A
//! becomes SAS with a diagonal S that brings the inertias G_j to a unit diagonal on average
//! (a scalar S for the scalar form, which a diagonal congruence would not keep), and
//! X = S⁻¹X̃S⁻¹. A congruence keeps every constraint's semidefiniteness and ρ, so the optimal
//! ρ is the same. Only then: where the optimal X is not unique, the solver's choice among
//! them depends on the coordinates (equilibrated, the SCARA's γ comes out 38 % smaller), and
//! the programmes it solves as posed keep the designs verified as posed.

use super::form::{GainForm, MatrixVariable};
use crate::sdp::{Lmi, ProblemError, Sdp, SdpError, SdpSolution};
use nalgebra::{DMatrix, DVector};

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

/// Solves the pencil program (module documentation): as posed, and in equilibrated
/// coordinates when the solver stops with a numerical error.
pub fn solve(
    form: GainForm,
    n: usize,
    lower: &[Lower],
    upper: &[DMatrix<f64>],
) -> Result<Pencil, PencilError> {
    match solve_scaled(form, n, lower, upper, &DVector::from_element(n, 1.0)) {
        Err(PencilError::Solver(SdpError::Numerical { .. })) => {
            solve_scaled(form, n, lower, upper, &equilibration(form, n, lower))
        }
        posed => posed,
    }
}

/// The program with every matrix A replaced by SAS, S = diag(`s`), and X = S⁻¹X̃S⁻¹ from its
/// solution X̃.
fn solve_scaled(
    form: GainForm,
    n: usize,
    lower: &[Lower],
    upper: &[DMatrix<f64>],
    s: &DVector<f64>,
) -> Result<Pencil, PencilError> {
    let x = MatrixVariable::new(form, n, 0);
    let rho = x.end();
    let mut sdp = Sdp::new(rho + 1);
    let mut objective = vec![0.0; rho + 1];
    objective[rho] = 1.0;
    sdp.maximise(objective)?;
    let scaled = |a: &DMatrix<f64>| sym(&congruence(s, a));
    for c in lower {
        let terms = x.coefficients().chain([(rho, -scaled(&c.g))]);
        sdp.add_lmi(Lmi::new(scaled(&c.f), terms)?)?;
    }
    for u in upper {
        let terms = x.coefficients().map(|(k, b)| (k, -b));
        sdp.add_lmi(Lmi::new(scaled(u), terms)?)?;
    }
    let solution = sdp.solve()?;
    let unscale = s.map(|v| 1.0 / v);
    Ok(Pencil {
        x: sym(&congruence(&unscale, &x.value(&solution.x))),
        rho: solution.x[rho],
        solution,
    })
}

/// The diagonal of S (module documentation): s_i = 1/√(mean_j (G_j)_ii), or one value for
/// every i from the mean over i too for the scalar form; 1 where a mean is not positive and
/// finite (no lower constraints, or no inertia on a joint).
fn equilibration(form: GainForm, n: usize, lower: &[Lower]) -> DVector<f64> {
    let count = lower.len() as f64;
    let mean = |i: usize| lower.iter().map(|c| c.g[(i, i)]).sum::<f64>() / count;
    let means: Vec<f64> = match form {
        GainForm::Scalar => vec![(0..n).map(mean).sum::<f64>() / n as f64; n],
        GainForm::Diagonal | GainForm::Full => (0..n).map(mean).collect(),
    };
    DVector::from_iterator(
        n,
        means.into_iter().map(|m| {
            if m.is_finite() && m > 0.0 {
                1.0 / m.sqrt()
            } else {
                1.0
            }
        }),
    )
}

/// D A D for the diagonal matrix D = diag(`d`).
fn congruence(d: &DVector<f64>, a: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| d[i] * a[(i, j)] * d[j])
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

    /// Equilibrated coordinates keep the optimum: the spread problem above, solved under the
    /// congruence S = diag(3, 0.2), gives ρ = ω/4 again and, mapped back, the X₂₂ = ω that
    /// the optimum forces (4ρ ≤ X₂₂ ≤ ω).
    #[test]
    fn a_diagonal_congruence_keeps_the_optimum() {
        let a = DMatrix::identity(2, 2);
        let b = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 4.0]));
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
        let upper = [&a * 8.0, &b * 8.0];
        let s = DVector::from_vec(vec![3.0, 0.2]);
        let p = solve_scaled(GainForm::Diagonal, 2, &lower, &upper, &s).expect("solvable");
        assert!((p.rho - 2.0).abs() < 1e-6, "{}", p.rho);
        assert!((p.x[(1, 1)] - 8.0).abs() < 1e-4, "{}", p.x);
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

    /// 48 inertias of 16 joints with diagonals spread over [10⁻⁶, 10⁻²] and correlated
    /// off-diagonals, capped at 250 s⁻¹ (the size of the Allegro hand's programmes): `solve`
    /// returns 0 < ρ ≤ 250 with an X that meets every constraint in the metric of its inertia,
    /// whichever coordinates it had to solve in.
    #[test]
    fn tiny_and_spread_inertias_are_solved_equilibrated() {
        let n = 16;
        let mut state: u64 = 7;
        let mut uniform = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let inertias: Vec<DMatrix<f64>> = (0..48)
            .map(|_| {
                let d: Vec<f64> = (0..n).map(|_| 1e-6 * 1e4_f64.powf(uniform())).collect();
                let mut m = DMatrix::from_diagonal(&DVector::from_vec(d.clone()));
                for i in 0..n {
                    for j in 0..i {
                        let c = 0.3 * (d[i] * d[j]).sqrt() * (uniform() - 0.5);
                        m[(i, j)] = c;
                        m[(j, i)] = c;
                    }
                }
                m
            })
            .collect();
        let lower: Vec<Lower> = inertias
            .iter()
            .map(|m| Lower {
                f: DMatrix::zeros(n, n),
                g: m.clone(),
            })
            .collect();
        let upper: Vec<DMatrix<f64>> = inertias.iter().map(|m| m * 250.0).collect();
        let p = solve(GainForm::Diagonal, n, &lower, &upper).expect("solved equilibrated");
        // ρM ⪯ X ⪯ 250M for one M ≻ 0 bounds ρ by the cap.
        assert!(
            p.rho > 0.0 && p.rho <= 250.0 * (1.0 + 1e-9),
            "ρ = {}",
            p.rho
        );
        // Each constraint in the metric of its inertia, where 1 is the size of M itself.
        let relative_min = |a: &DMatrix<f64>, m: &DMatrix<f64>| {
            let l_inv = m
                .clone()
                .cholesky()
                .expect("M ≻ 0")
                .l()
                .try_inverse()
                .expect("L");
            sym(&(&l_inv * a * l_inv.transpose()))
                .symmetric_eigenvalues()
                .min()
        };
        for m in &inertias {
            let below = relative_min(&(&p.x - m * p.rho), m);
            let above = relative_min(&(m * 250.0 - &p.x), m);
            assert!(
                below > -1e-6 * p.rho && above > -1e-6 * 250.0,
                "{below}, {above}"
            );
        }
    }
}
