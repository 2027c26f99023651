//! The SDP layer of the gain synthesis (controller.md §6, §6b) against SDPs with known answers:
//! smallest eigenvalues, the Lovász theta function of the 5-cycle, Ky Fan's maximum principle,
//! diagonal scalings of sampled mass matrices with closed-form or independently computed
//! optima; infeasible and unbounded problems; determinism; malformed input.
//!
//! How close the solver's objective must be to the optimum. For an approximate primal-dual
//! point (x, s, z) of Clarabel's min qᵀx s.t. Ax + s = b, s ∈ K (K self-dual) with residuals
//! r_p = Ax + s − b, r_d = Aᵀz + q, and any exact optimum x*, z*, one has
//!     qᵀx − p* = sᵀz* − r_pᵀz* ≥ −‖r_p‖‖z*‖   and   qᵀx − p* ≤ gap + r_dᵀx* ≤ gap + ‖r_d‖‖x*‖.
//! Clarabel stops with ‖r_p‖ ≤ `violation_bound`, ‖r_d‖ ≤ TOL·max(1, ‖q‖∞ + ‖x‖₂ + ‖z‖₂) and
//! gap ≤ TOL·max(1, |qᵀx|). The objective here is cᵀx = −qᵀx, so
//!     opt − gap − ‖r_d‖‖x*‖ ≤ cᵀx ≤ opt + violation_bound·‖z*‖,
//! which [`assert_optimal`] checks with bounds on ‖x*‖ and on ‖z‖, ‖z*‖ derived per problem.

mod common;

use common::textbook::Scara;
use common::Rng;
use dob_design::gains::form::{GainForm, MatrixVariable};
use dob_design::rbd;
use dob_design::sdp::{
    solver_info, Accuracy, Lmi, LmiPart, ProblemError, Sdp, SdpError, SdpSolution, TOLERANCE,
};
use nalgebra::{DMatrix, SymmetricEigen};

fn min_eigenvalue(m: &DMatrix<f64>) -> f64 {
    SymmetricEigen::new(m.clone()).eigenvalues.min()
}

fn max_eigenvalue(m: &DMatrix<f64>) -> f64 {
    SymmetricEigen::new(m.clone()).eigenvalues.max()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// A random symmetric n×n matrix with entries in [−1, 1).
fn random_symmetric(rng: &mut Rng, n: usize) -> DMatrix<f64> {
    let b = DMatrix::from_fn(n, n, |_, _| rng.uniform(-1.0, 1.0));
    (&b + b.transpose()) * 0.5
}

/// How far below and above the optimum the objective of `sol` may lie (module doc):
/// `x_star_norm` bounds ‖x*‖, `z_norm` bounds both ‖z‖ and ‖z*‖, `c_inf` is ‖c‖∞.
fn window(sol: &SdpSolution, x_star_norm: f64, z_norm: f64, c_inf: f64) -> (f64, f64) {
    assert_eq!(sol.accuracy, Accuracy::Full);
    let gap = TOLERANCE * sol.objective.abs().max(1.0);
    let dual_residual = TOLERANCE * (c_inf + norm(&sol.x) + z_norm).max(1.0);
    (
        gap + dual_residual * x_star_norm,
        sol.violation_bound * z_norm,
    )
}

fn assert_optimal(sol: &SdpSolution, optimum: f64, (below, above): (f64, f64)) {
    assert!(
        sol.objective >= optimum - below && sol.objective <= optimum + above,
        "objective {} vs optimum {optimum} (window −{below:e}, +{above:e})",
        sol.objective
    );
}

/// max t s.t. A − t I ⪰ 0.
fn min_eigenvalue_sdp(a: &DMatrix<f64>) -> Sdp {
    let n = a.nrows();
    let mut sdp = Sdp::new(1);
    sdp.maximise(vec![1.0]).unwrap();
    sdp.add_lmi(Lmi::new(a.clone(), [(0, -DMatrix::identity(n, n))]).unwrap())
        .unwrap();
    sdp
}

#[test]
fn the_largest_shift_below_a_symmetric_matrix_is_its_smallest_eigenvalue() {
    let mut rng = Rng::new(0x5D9);
    for n in 1..=8 {
        for _ in 0..4 {
            let a = random_symmetric(&mut rng, n);
            let lambda = min_eigenvalue(&a);
            let sol = min_eigenvalue_sdp(&a).solve().unwrap();
            // x* = λmin; z* = svec(vvᵀ) for the unit eigenvector v, ‖z*‖ = 1. The iterate's
            // Z ⪰ 0 has tr Z = 1 up to the dual residual (the column of t is svec(I)), and
            // ‖Z‖_F ≤ tr Z: 2 bounds both.
            assert_optimal(&sol, lambda, window(&sol, lambda.abs(), 2.0, 1.0));
        }
    }
}

/// The Lovász theta function of the 5-cycle, θ(C₅) = √5 (Lovász 1979), in its eigenvalue form
/// θ(G) = min λmax(J + Σ_{ij∈E} y_ij (E_ij + E_ji)): variables t (index 0) and one y per edge.
#[test]
fn the_lovasz_theta_of_the_five_cycle_is_the_square_root_of_five() {
    let n = 5;
    let mut sdp = Sdp::new(1 + n);
    sdp.maximise([-1.0, 0.0, 0.0, 0.0, 0.0, 0.0].to_vec())
        .unwrap();
    let mut terms = vec![(0, DMatrix::identity(n, n))];
    for e in 0..n {
        let mut edge = DMatrix::zeros(n, n);
        edge[(e, (e + 1) % n)] = -1.0;
        edge[((e + 1) % n, e)] = -1.0;
        terms.push((1 + e, edge));
    }
    // t I − J − Σ y_e (E_ij + E_ji) ⪰ 0.
    sdp.add_lmi(Lmi::new(-DMatrix::from_element(n, n, 1.0), terms).unwrap())
        .unwrap();
    let sol = sdp.solve().unwrap();
    // An optimum: J + a·Adj(C₅) has eigenvalues 5 + 2a (on the ones vector), 2a cos(2πk/5);
    // the largest is smallest at 5 + 2a = 2a cos(4π/5) = −aφ, a = −5/(2 + φ), φ the golden ratio,
    // where it equals √5. So x* = (√5, a, a, a, a, a); Z has trace 1 (as for λmin): ‖z‖ ≤ 2.
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let a = -5.0 / (2.0 + phi);
    let x_star = [5f64.sqrt(), a, a, a, a, a];
    // (The two eigenvalues agree to the rounding of a few operations on numbers below 5.)
    let top = 5.0 + 2.0 * a;
    assert!((top - 2.0 * a * (4.0 * std::f64::consts::PI / 5.0).cos()).abs() < 1e-14);
    assert!((top - 5f64.sqrt()).abs() < 1e-14);
    assert_optimal(&sol, -(5f64.sqrt()), window(&sol, norm(&x_star), 2.0, 1.0));
}

/// Ky Fan: max ⟨C, X⟩ over 0 ⪯ X ⪯ I with tr X ≤ k is the sum of the positive parts of the k
/// largest eigenvalues of C. Two LMI blocks, a linear constraint and a `Full` matrix variable.
#[test]
fn the_best_projection_of_bounded_trace_sums_the_largest_eigenvalues() {
    let mut rng = Rng::new(42);
    for (n, k) in [(2, 1), (3, 1), (4, 2), (5, 3)] {
        let c = random_symmetric(&mut rng, n);
        let x = MatrixVariable::new(GainForm::Full, n, 0);
        let mut sdp = Sdp::new(x.count());
        let objective: Vec<f64> = x.coefficients().map(|(_, b)| c.dot(&b)).collect();
        sdp.maximise(objective.clone()).unwrap();
        sdp.add_lmi(Lmi::new(DMatrix::zeros(n, n), x.coefficients()).unwrap())
            .unwrap();
        sdp.add_lmi(
            Lmi::new(
                DMatrix::identity(n, n),
                x.coefficients().map(|(i, b)| (i, -b)),
            )
            .unwrap(),
        )
        .unwrap();
        let trace: Vec<f64> = x.coefficients().map(|(_, b)| b.trace()).collect();
        sdp.add_le(trace, k as f64).unwrap();
        let sol = sdp.solve().unwrap();

        let mut eigenvalues: Vec<f64> = SymmetricEigen::new(c.clone())
            .eigenvalues
            .iter()
            .copied()
            .collect();
        eigenvalues.sort_by(|a, b| b.total_cmp(a));
        let optimum: f64 = eigenvalues[..k].iter().map(|l| l.max(0.0)).sum();
        // x* holds the entries of a projector P of rank ≤ k: ‖x*‖ ≤ ‖P‖_F ≤ √k. A dual optimum
        // is Z₂ = (C − wI)₊, Z₁ = (C − wI)₋ with the multiplier w ≤ ‖C‖₂ of the trace, so
        // ‖z*‖ ≤ ‖C − wI‖_F + w ≤ (2 + √n)‖C‖_F; twice that leaves the iterate's z room.
        let c_norm = c.norm();
        let z_norm = 2.0 * (2.0 + (n as f64).sqrt()) * c_norm;
        let c_inf = objective.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let bounds = window(&sol, (k as f64).sqrt(), z_norm, c_inf);
        assert_optimal(&sol, optimum, bounds);

        // Every constraint holds up to the violation bound, checked on X itself.
        let v = sol.violation_bound;
        let value = x.value(&sol.x);
        assert!(min_eigenvalue(&value) >= -v);
        assert!(max_eigenvalue(&value) <= 1.0 + v);
        assert!(value.trace() <= k as f64 + v);
    }
}

/// How the scaling D of [`diagonal_scaling`] is kept finite.
#[derive(Clone, Copy)]
enum Normalisation {
    /// D ⪯ I (a second LMI).
    BelowIdentity,
    /// tr D ≤ n (a linear constraint).
    Trace,
}

/// The diagonal-gain problem of the synthesis in miniature: ρ (index 0) and a diagonal or
/// scalar D (indices 1..), max ρ s.t. D − ρ M_s ⪰ 0 for every sample, D normalised.
fn diagonal_scaling(
    samples: &[DMatrix<f64>],
    form: GainForm,
    normalisation: Normalisation,
) -> (Sdp, MatrixVariable) {
    let n = samples[0].nrows();
    let d = MatrixVariable::new(form, n, 1);
    let mut sdp = Sdp::new(d.end());
    let mut c = vec![0.0; d.end()];
    c[0] = 1.0;
    sdp.maximise(c).unwrap();
    for m in samples {
        let terms = d.coefficients().chain([(0, -m)]);
        sdp.add_lmi(Lmi::new(DMatrix::zeros(n, n), terms).unwrap())
            .unwrap();
    }
    match normalisation {
        Normalisation::BelowIdentity => {
            let minus_d = d.coefficients().map(|(k, b)| (k, -b));
            sdp.add_lmi(Lmi::new(DMatrix::identity(n, n), minus_d).unwrap())
                .unwrap();
        }
        Normalisation::Trace => {
            let trace = [0.0]
                .into_iter()
                .chain(d.coefficients().map(|(_, b)| b.trace()))
                .collect();
            sdp.add_le(trace, n as f64).unwrap();
        }
    }
    (sdp, d)
}

/// Dual bound for [`diagonal_scaling`]: the column of ρ gives Σ_s ⟨M_s, Z_s⟩ = 1, so
/// Σ tr Z_s ≤ 1 / min_s λmin(M_s) (up to the dual residual); the columns of D make the
/// normalisation's multiplier (the block of D ⪯ I, or the trace's scalar) carry at most the
/// same trace. ‖z‖ ≤ Σ ‖Z‖_F ≤ Σ tr Z ≤ 2 / min_s λmin(M_s), for z and z*.
fn diagonal_scaling_dual_bound(samples: &[DMatrix<f64>]) -> f64 {
    let lowest = samples
        .iter()
        .map(min_eigenvalue)
        .fold(f64::INFINITY, f64::min);
    2.0 / lowest
}

/// The largest ρ with D − ρM_s ⪰ 0 for all samples, for a positive diagonal D, by generalised
/// eigenvalues: ρ(D) = min_s 1/λmax(D^{-1/2} M_s D^{-1/2}).
fn best_rho(samples: &[DMatrix<f64>], d: &DMatrix<f64>) -> f64 {
    let d_inv_sqrt = DMatrix::from_diagonal(&d.diagonal().map(|x| 1.0 / x.sqrt()));
    samples
        .iter()
        .map(|m| 1.0 / max_eigenvalue(&(&d_inv_sqrt * m * &d_inv_sqrt)))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn one_diagonal_mass_matrix_is_scaled_by_its_largest_entry() {
    let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![2.0, 0.5, 4.0, 1.0]));
    let samples = [m.clone()];
    let (sdp, d) = diagonal_scaling(&samples, GainForm::Diagonal, Normalisation::BelowIdentity);
    let sol = sdp.solve().unwrap();
    // d_i ≥ ρ m_i and d_i ≤ 1 give ρ ≤ 1/m_i for every i: ρ* = 1/max m_i = 1/4 with d₃ = 1;
    // the other d_i may lie anywhere in [ρ m_i, 1]. x* = (1/4, 1, 1, 1, 1).
    let x_star_norm = (1.0f64 / 16.0 + 4.0).sqrt();
    let z_norm = diagonal_scaling_dual_bound(&samples);
    let (below, above) = window(&sol, x_star_norm, z_norm, 1.0);
    assert_optimal(&sol, 0.25, (below, above));
    // The LMIs' diagonal entries, up to the violation bound v: ρ m_i − v ≤ d_i ≤ 1 + v. With
    // ρ ≥ ρ* − below that pins d₃ ≥ 1 − 4·below − v.
    let v = sol.violation_bound;
    let dv = d.value(&sol.x);
    for i in 0..4 {
        assert!(dv[(i, i)] >= sol.x[0] * m[(i, i)] - v && dv[(i, i)] <= 1.0 + v);
    }
    assert!(dv[(2, 2)] >= 1.0 - 4.0 * below - v);
}

#[test]
fn one_dense_mass_matrix_under_a_scalar_gain_is_scaled_by_its_largest_eigenvalue() {
    let mut rng = Rng::new(7);
    for n in 2..=7 {
        let b = DMatrix::from_fn(n, n, |_, _| rng.uniform(-1.0, 1.0));
        let m = &b * b.transpose() + DMatrix::identity(n, n) * 0.5;
        let m = (&m + m.transpose()) * 0.5;
        let samples = [m.clone()];
        let (sdp, d) = diagonal_scaling(&samples, GainForm::Scalar, Normalisation::BelowIdentity);
        let sol = sdp.solve().unwrap();
        // dI − ρM ⪰ 0 and d ≤ 1: ρ* = 1/λmax(M) at d = 1, x* = (ρ*, 1).
        let lambda_max = max_eigenvalue(&m);
        let rho_star = 1.0 / lambda_max;
        let x_star_norm = (rho_star * rho_star + 1.0).sqrt();
        let z_norm = diagonal_scaling_dual_bound(&samples);
        let (below, above) = window(&sol, x_star_norm, z_norm, 1.0);
        assert_optimal(&sol, rho_star, (below, above));
        // d − ρλmax ≥ −v and d ≤ 1 + v with ρ ≥ ρ* − below: d = 1 to that accuracy.
        let v = sol.violation_bound;
        let dv = d.value(&sol.x)[(0, 0)];
        assert!(
            dv <= 1.0 + v && dv >= 1.0 - below * lambda_max - v,
            "d = {dv}"
        );
    }
}

/// Mass matrices of the SCARA of controller.md §9 from the numeric reference at a grid of
/// joint positions (only q₂ changes M), symmetrised as the LMI layer requires.
fn scara_samples(count: usize) -> Vec<DMatrix<f64>> {
    let robot = Scara::paper().robot();
    (0..count)
        .map(|s| {
            let q2 = -2.5 + 5.0 * s as f64 / (count - 1) as f64;
            let m = rbd::mass_matrix(&robot, &[0.3, q2, 0.05, -0.4]);
            (&m + m.transpose()) * 0.5
        })
        .collect()
}

/// Every LMI of [`diagonal_scaling`] holds at the solution up to the violation bound v,
/// checked on D itself, and ρ is the best for the returned D: ρ(D) − below ≤ ρ (since
/// (ρ(D), D) is feasible, ρ* ≥ ρ(D)) and ρ ≤ ρ(D + vI) (D − ρM ⪰ −vI).
fn assert_scaling_consistent(
    samples: &[DMatrix<f64>],
    sol: &SdpSolution,
    d: &DMatrix<f64>,
    below: f64,
) {
    let (rho, v) = (sol.x[0], sol.violation_bound);
    for m in samples {
        assert!(min_eigenvalue(&(d - m * rho)) >= -v);
    }
    let shifted = d + DMatrix::identity(d.nrows(), d.nrows()) * v;
    assert!(
        rho >= best_rho(samples, d) - below,
        "{rho} < {}",
        best_rho(samples, d)
    );
    assert!(rho <= best_rho(samples, &shifted));
}

#[test]
fn sampled_scara_mass_matrices_below_the_identity_are_scaled_by_the_largest_eigenvalue() {
    let samples = scara_samples(25);
    let (sdp, d) = diagonal_scaling(&samples, GainForm::Diagonal, Normalisation::BelowIdentity);
    let sol = sdp.solve().unwrap();
    let dv = d.value(&sol.x);
    // D ⪯ I forces ρM_s ⪯ D ⪯ I, and D = I attains it: ρ* = 1/max_s λmax(M_s), x* = (ρ*, 1…).
    let identity = DMatrix::identity(4, 4);
    let rho_star = best_rho(&samples, &identity);
    let x_star_norm = (rho_star * rho_star + 4.0).sqrt();
    let (below, above) = window(
        &sol,
        x_star_norm,
        diagonal_scaling_dual_bound(&samples),
        1.0,
    );
    assert_optimal(&sol, rho_star, (below, above));
    assert!(max_eigenvalue(&dv) <= 1.0 + sol.violation_bound);
    assert_scaling_consistent(&samples, &sol, &dv, below);
}

#[test]
fn a_trace_normalised_diagonal_scaling_beats_the_identity_on_the_scara() {
    let samples = scara_samples(25);
    let (sdp, d) = diagonal_scaling(&samples, GainForm::Diagonal, Normalisation::Trace);
    let sol = sdp.solve().unwrap();
    assert_eq!(sol.accuracy, Accuracy::Full);
    let dv = d.value(&sol.x);
    assert!(dv.trace() <= 4.0 + sol.violation_bound);
    // Taking traces of D − ρM_s ⪰ 0 gives ρ* ≤ 4 / max_s tr M_s; D ⪰ 0 with tr D ≤ 4 gives
    // ‖D‖_F ≤ 4.
    let largest_trace = samples.iter().map(|m| m.trace()).fold(0.0, f64::max);
    let x_star_norm = ((4.0 / largest_trace).powi(2) + 16.0).sqrt();
    let (below, _) = window(
        &sol,
        x_star_norm,
        diagonal_scaling_dual_bound(&samples),
        1.0,
    );
    assert_scaling_consistent(&samples, &sol, &dv, below);
    // D = I is feasible, so ρ ≥ ρ(I) − below; and the diagonal scaling helps this arm, whose
    // joints' inertias differ by two orders of magnitude.
    let rho_identity = best_rho(&samples, &DMatrix::identity(4, 4));
    assert!(
        sol.x[0] > 1.5 * rho_identity,
        "{} vs {rho_identity}",
        sol.x[0]
    );
}

/// The SCARA problem with a trace normalisation, solved afresh.
fn scara_solution() -> SdpSolution {
    let (sdp, _) = diagonal_scaling(&scara_samples(25), GainForm::Diagonal, Normalisation::Trace);
    sdp.solve().unwrap()
}

fn bits(sol: &SdpSolution) -> Vec<u64> {
    sol.x.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn solving_the_same_problem_twice_gives_bit_identical_results() {
    let (first, second) = (scara_solution(), scara_solution());
    assert_eq!(bits(&first), bits(&second));
    assert_eq!(first.iterations, second.iterations);
    assert_eq!(first.objective.to_bits(), second.objective.to_bits());
}

#[cfg(feature = "openblas")]
const BITS_LINE: &str = "scara bits:";

/// Run by [`the_bits_do_not_depend_on_the_number_of_blas_threads`] in a child process.
#[cfg(feature = "openblas")]
#[test]
#[ignore = "a helper: run in a child process by the_bits_do_not_depend_on_the_number_of_blas_threads"]
fn print_the_scara_bits() {
    println!("{BITS_LINE}{:?}", bits(&scara_solution()));
}

/// OpenBLAS's threaded kernels change the last bits with the number of threads; a child
/// process told to use one thread must agree with this one (which would use all cores). The
/// default build's LAPACK has no threads.
#[cfg(feature = "openblas")]
#[test]
fn the_bits_do_not_depend_on_the_number_of_blas_threads() {
    let output = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--ignored",
            "--exact",
            "print_the_scara_bits",
            "--nocapture",
        ])
        .env("OPENBLAS_NUM_THREADS", "1")
        .output()
        .unwrap();
    assert!(output.status.success());
    let stdout = String::from_utf8(output.stdout).unwrap();
    let line = stdout
        .lines()
        .find_map(|l| l.strip_prefix(BITS_LINE))
        .expect("the child prints its bits");
    assert_eq!(line, format!("{:?}", bits(&scara_solution())));
}

#[test]
fn contradictory_constraints_are_reported_infeasible() {
    // x ⪰ 1 (a 1×1 LMI) and x ≤ 0.
    let mut sdp = Sdp::new(1);
    sdp.add_lmi(
        Lmi::new(
            DMatrix::from_element(1, 1, -1.0),
            [(0, DMatrix::identity(1, 1))],
        )
        .unwrap(),
    )
    .unwrap();
    sdp.add_le(vec![1.0], 0.0).unwrap();
    assert!(matches!(sdp.solve(), Err(SdpError::Infeasible { .. })));

    // X ⪰ I for a full 2×2 X, and tr X ≤ 1 < tr I.
    let x = MatrixVariable::new(GainForm::Full, 2, 0);
    let mut sdp = Sdp::new(x.count());
    sdp.add_lmi(Lmi::new(-DMatrix::identity(2, 2), x.coefficients()).unwrap())
        .unwrap();
    sdp.add_le(x.coefficients().map(|(_, b)| b.trace()).collect(), 1.0)
        .unwrap();
    let err = sdp.solve().unwrap_err();
    assert_eq!(
        err,
        SdpError::Infeasible {
            accuracy: Accuracy::Full
        }
    );
    assert_eq!(
        err.to_string(),
        "the constraints cannot all hold: the solver found a certificate of infeasibility"
    );
}

#[test]
fn an_objective_that_grows_without_bound_is_reported_unbounded() {
    // max x s.t. x ⪰ 1.
    let mut sdp = Sdp::new(1);
    sdp.maximise(vec![1.0]).unwrap();
    sdp.add_lmi(
        Lmi::new(
            DMatrix::from_element(1, 1, -1.0),
            [(0, DMatrix::identity(1, 1))],
        )
        .unwrap(),
    )
    .unwrap();
    assert!(matches!(sdp.solve(), Err(SdpError::Unbounded { .. })));
}

#[test]
fn malformed_constraints_are_refused_as_values() {
    let mut asymmetric = DMatrix::identity(3, 3);
    asymmetric[(0, 2)] = 1e-17;
    assert_eq!(
        Lmi::new(DMatrix::identity(3, 3), [(4, asymmetric)]),
        Err(ProblemError::NotSymmetric {
            part: LmiPart::Coefficient(4),
            row: 2,
            col: 0
        })
    );
    assert_eq!(
        Lmi::new(DMatrix::identity(3, 3), [(0, DMatrix::identity(2, 2))]),
        Err(ProblemError::WrongSize {
            part: LmiPart::Coefficient(0),
            expected: 3,
            found: 2
        })
    );
    let mut nan = DMatrix::identity(2, 2);
    nan[(1, 1)] = f64::NAN;
    assert_eq!(
        Lmi::new(nan, []),
        Err(ProblemError::NotFiniteMatrix {
            part: LmiPart::Constant,
            row: 1,
            col: 1
        })
    );
    let mut sdp = Sdp::new(2);
    let lmi = Lmi::new(DMatrix::identity(2, 2), [(2, DMatrix::identity(2, 2))]).unwrap();
    let err = sdp.add_lmi(lmi).unwrap_err();
    assert_eq!(err, ProblemError::UnknownVariable { index: 2, count: 2 });
    assert_eq!(
        err.to_string(),
        "variable x2 does not exist in an SDP of 2 variables"
    );
    assert_eq!(
        sdp.add_le(vec![1.0], 0.0),
        Err(ProblemError::WrongLength {
            expected: 2,
            found: 1
        })
    );
}

#[test]
fn the_solver_version_is_the_one_cargo_locked() {
    let lock = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../Cargo.lock"))
        .expect("the workspace lock file");
    let entry = lock
        .split("[[package]]")
        .find(|p| p.contains("name = \"clarabel\"\n"))
        .expect("clarabel in Cargo.lock");
    let info = solver_info();
    assert_eq!(info.name, "clarabel");
    assert!(
        entry.contains(&format!("version = \"{}\"\n", info.version)),
        "Cargo.lock has {entry}, solver_info says {}",
        info.version
    );
}
