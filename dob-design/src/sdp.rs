//! Linear matrix inequality problems, solved by Clarabel's PSD cones: the semidefinite programs of
//! the gain synthesis (controller.md §6 and §6b: for fixed ε, γ, α the conditions are affine in Λ,
//! K1, L) and of the configuration-independent inertia bounds
//! ([`crate::bounds::inertia::energy_ratio`]). A utility below both, so that neither imports the
//! other.
//!
//! An [`Sdp`] over x ∈ ℝᵐ is
//!
//! ```text
//! maximise   cᵀx
//! subject to F0⁽ʲ⁾ + Σ_k x_k F_k⁽ʲ⁾ ⪰ 0     for every LMI j (symmetric F)
//!            aᵢᵀx ≤ bᵢ                      for every linear constraint i
//! ```
//!
//! Clarabel solves min ½xᵀPx + qᵀx subject to Ax + s = b, s ∈ K. The problem is handed over
//! with P = 0, q = −c and one cone per constraint, in the order they were added:
//! * an n×n LMI is a `PSDTriangleConeT(n)` with s = svec(F0 + Σ x_k F_k), that is
//!   b = svec(F0) and column k of A = −svec(F_k). Clarabel's svec (its `mat_to_svec`) takes
//!   the upper triangle column by column, (0,0), (0,1), (1,1), (0,2), …, off-diagonal entries
//!   times √2, so that svec(X)ᵀsvec(Y) = ⟨X, Y⟩ and ‖svec(X)‖₂ = ‖X‖_F;
//! * the linear constraints are one `NonnegativeConeT` with s = b − Ax.
//!
//! Accuracy. Clarabel stops when the duality gap and the primal and dual residuals, relative
//! to the size of the data and of the iterate, are below [`TOLERANCE`]: the primal residual
//! r = Ax + s − b satisfies ‖r‖₂ ≤ tol·max(1, ‖b‖∞ + ‖x‖₂ + ‖s‖₂) with s in the cone. As
//! λmin(mat(b − Ax)) ≥ λmin(mat(s)) − ‖mat(r)‖₂ ≥ −‖r‖₂, every LMI of the returned x holds up
//! to −[`SdpSolution::violation_bound`]·I and every linear constraint up to
//! +`violation_bound`. A solution may therefore violate an LMI slightly: callers that need
//! the LMI to hold (the certificate) must verify it themselves, rigorously.
//!
//! Determinism. Clarabel runs single-threaded here (its direct LDL solver, no threaded KKT
//! backend); chordal decomposition is switched off because its clique merging iterates hash
//! maps, and dob's LMIs are small dense blocks that it would not split anyway. There is no
//! time limit. The BLAS/LAPACK routines of its PSD cones are by default dob-design's own
//! (the `lapack` module: sequential scalar code, no threads, no kernels chosen by CPU), so the
//! same problem gives the same bits on every x86-64 machine with the same C library (libm's
//! `hypot`, `exp`, `log`, `pow` are the only functions not in Rust). With the `openblas`
//! feature they are the system OpenBLAS's, run on one thread (`single_threaded_blas`):
//! bit-identical on a machine, but OpenBLAS picks its kernels by CPU, so another CPU may
//! differ in the last bits.

use std::collections::BTreeMap;
#[cfg(feature = "openblas")]
use std::ffi::c_int;
use std::fmt;
#[cfg(feature = "openblas")]
use std::sync::Once;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::DMatrix;
// Links the system OpenBLAS/LAPACK that Clarabel's PSD cone calls (eigen- and singular value
// decompositions of the cone's blocks).
#[cfg(feature = "openblas")]
use openblas_src as _;

#[cfg(feature = "openblas")]
extern "C" {
    /// OpenBLAS's own setting of its thread pool (cblas.h).
    fn openblas_set_num_threads(num_threads: c_int);
}

/// Runs OpenBLAS on one thread from the first solve on. Its threaded kernels split sums by
/// the number of threads, so results would change with the machine's core count (and with
/// `OPENBLAS_NUM_THREADS`); dob's blocks are far too small to gain from threads anyway, and
/// parallel work in dob runs whole solves side by side.
#[cfg(feature = "openblas")]
fn single_threaded_blas() {
    static ONCE: Once = Once::new();
    // SAFETY: a plain setter of OpenBLAS's global thread count, called once, before dob makes
    // its first BLAS call through Clarabel.
    ONCE.call_once(|| unsafe { openblas_set_num_threads(1) });
}

/// dob-design's own BLAS/LAPACK routines have no threads to set.
#[cfg(not(feature = "openblas"))]
fn single_threaded_blas() {}

/// The relative feasibility and duality-gap tolerance the solver stops at (Clarabel's
/// default, set explicitly so that this constant is what is used).
pub const TOLERANCE: f64 = 1e-8;

/// The version of the clarabel crate dob is built with (Cargo.lock; a test keeps them equal).
const CLARABEL_VERSION: &str = "0.11.1";

/// Which solver solved the SDPs, for the design record.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct SolverInfo {
    pub name: &'static str,
    pub version: &'static str,
}

/// The solver behind [`Sdp::solve`].
pub fn solver_info() -> SolverInfo {
    SolverInfo {
        name: "clarabel",
        version: CLARABEL_VERSION,
    }
}

/// The matrix of an [`Lmi`] at fault in a [`ProblemError`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LmiPart {
    /// F0.
    Constant,
    /// F_k, the coefficient of x_k.
    Coefficient(usize),
}

impl fmt::Display for LmiPart {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            LmiPart::Constant => write!(f, "the constant matrix"),
            LmiPart::Coefficient(k) => write!(f, "the coefficient of x{k}"),
        }
    }
}

/// A malformed problem: a programming error of the caller, reported as a value when the
/// constraint or objective is built, never by the solver.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProblemError {
    #[error("an LMI must be at least 1×1")]
    Empty,
    #[error("{part} of an LMI is {rows}×{cols}, not square")]
    NotSquare {
        part: LmiPart,
        rows: usize,
        cols: usize,
    },
    #[error("{part} of an LMI is {found}×{found}, the LMI is {expected}×{expected}")]
    WrongSize {
        part: LmiPart,
        expected: usize,
        found: usize,
    },
    #[error("{part} of an LMI is not symmetric at ({row}, {col})")]
    NotSymmetric {
        part: LmiPart,
        row: usize,
        col: usize,
    },
    #[error("{part} of an LMI has a non-finite entry at ({row}, {col})")]
    NotFiniteMatrix {
        part: LmiPart,
        row: usize,
        col: usize,
    },
    #[error("variable x{index} does not exist in an SDP of {count} variables")]
    UnknownVariable { index: usize, count: usize },
    #[error("a coefficient vector has {found} entries, the SDP has {expected} variables")]
    WrongLength { expected: usize, found: usize },
    #[error("a coefficient vector or bound has a non-finite entry")]
    NotFinite,
}

/// A linear matrix inequality F0 + Σ_k x_k F_k ⪰ 0 with symmetric n×n matrices.
///
/// Symmetry is exact: F must equal its transpose bit for bit. Callers symmetrise explicitly,
/// sym(A) = (A + Aᵀ)/2 as controller.md §6 writes it, which is exactly symmetric in floating
/// point; an asymmetric F is a programming error and is refused.
#[derive(Clone, Debug, PartialEq)]
pub struct Lmi {
    constant: DMatrix<f64>,
    /// F_k by k; terms given twice for one k are summed.
    coefficients: BTreeMap<usize, DMatrix<f64>>,
}

impl Lmi {
    /// F0 + Σ x_k F_k ⪰ 0 from F0 and the sparse list of (k, F_k).
    pub fn new(
        constant: DMatrix<f64>,
        terms: impl IntoIterator<Item = (usize, DMatrix<f64>)>,
    ) -> Result<Self, ProblemError> {
        let n = constant.nrows();
        if n == 0 {
            return Err(ProblemError::Empty);
        }
        check_matrix(&constant, n, LmiPart::Constant)?;
        let mut coefficients: BTreeMap<usize, DMatrix<f64>> = BTreeMap::new();
        for (k, f) in terms {
            check_matrix(&f, n, LmiPart::Coefficient(k))?;
            match coefficients.get_mut(&k) {
                Some(sum) => *sum += f,
                None => {
                    coefficients.insert(k, f);
                }
            }
        }
        Ok(Lmi {
            constant,
            coefficients,
        })
    }

    /// The size n of its matrices.
    pub fn size(&self) -> usize {
        self.constant.nrows()
    }
}

/// Square, of size n, finite and exactly symmetric.
fn check_matrix(f: &DMatrix<f64>, n: usize, part: LmiPart) -> Result<(), ProblemError> {
    if !f.is_square() {
        return Err(ProblemError::NotSquare {
            part,
            rows: f.nrows(),
            cols: f.ncols(),
        });
    }
    if f.nrows() != n {
        return Err(ProblemError::WrongSize {
            part,
            expected: n,
            found: f.nrows(),
        });
    }
    for col in 0..n {
        for row in 0..n {
            if !f[(row, col)].is_finite() {
                return Err(ProblemError::NotFiniteMatrix { part, row, col });
            }
            if f[(row, col)] != f[(col, row)] {
                return Err(ProblemError::NotSymmetric { part, row, col });
            }
        }
    }
    Ok(())
}

/// Clarabel's svec of a symmetric matrix (module doc): the upper triangle column by column,
/// off-diagonal entries times √2.
fn svec(f: &DMatrix<f64>) -> impl Iterator<Item = f64> + '_ {
    let n = f.nrows();
    (0..n).flat_map(move |col| {
        (0..=col).map(move |row| {
            if row == col {
                f[(row, col)]
            } else {
                f[(row, col)] * std::f64::consts::SQRT_2
            }
        })
    })
}

/// An LMI problem in the form "maximise cᵀx" (module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct Sdp {
    n_vars: usize,
    objective: Vec<f64>,
    lmis: Vec<Lmi>,
    /// (a, b) of aᵀx ≤ b.
    linear: Vec<(Vec<f64>, f64)>,
}

impl Sdp {
    /// A problem over `n_vars` variables with no constraints and objective 0.
    pub fn new(n_vars: usize) -> Self {
        Sdp {
            n_vars,
            objective: vec![0.0; n_vars],
            lmis: Vec::new(),
            linear: Vec::new(),
        }
    }

    /// Maximise cᵀx (replacing the previous objective).
    pub fn maximise(&mut self, c: Vec<f64>) -> Result<(), ProblemError> {
        self.check_vector(&c)?;
        self.objective = c;
        Ok(())
    }

    /// Adds the constraint F0 + Σ x_k F_k ⪰ 0.
    pub fn add_lmi(&mut self, lmi: Lmi) -> Result<(), ProblemError> {
        if let Some(&index) = lmi.coefficients.keys().find(|&&k| k >= self.n_vars) {
            return Err(ProblemError::UnknownVariable {
                index,
                count: self.n_vars,
            });
        }
        self.lmis.push(lmi);
        Ok(())
    }

    /// Adds the constraint aᵀx ≤ b.
    pub fn add_le(&mut self, a: Vec<f64>, b: f64) -> Result<(), ProblemError> {
        self.check_vector(&a)?;
        if !b.is_finite() {
            return Err(ProblemError::NotFinite);
        }
        self.linear.push((a, b));
        Ok(())
    }

    fn check_vector(&self, v: &[f64]) -> Result<(), ProblemError> {
        if v.len() != self.n_vars {
            return Err(ProblemError::WrongLength {
                expected: self.n_vars,
                found: v.len(),
            });
        }
        if !v.iter().all(|x| x.is_finite()) {
            return Err(ProblemError::NotFinite);
        }
        Ok(())
    }

    /// Solves the problem to [`TOLERANCE`] (module doc: the solution may violate the
    /// constraints by up to [`SdpSolution::violation_bound`]).
    pub fn solve(&self) -> Result<SdpSolution, SdpError> {
        single_threaded_blas();
        let data = self.clarabel_data();
        let settings = settings();
        let (full_tolerance, reduced_tolerance) = (settings.tol_feas, settings.reduced_tol_feas);
        let q: Vec<f64> = self.objective.iter().map(|c| -c).collect();
        let p = CscMatrix::zeros((self.n_vars, self.n_vars));
        let mut solver = DefaultSolver::new(&p, &q, &data.a, &data.b, &data.cones, settings)
            .expect("the dimensions of A, b and the cones agree by construction");
        solver.solve();
        let solution = &solver.solution;
        let accuracy = accuracy(solution.status)?;
        let tolerance = match accuracy {
            Accuracy::Full => full_tolerance,
            Accuracy::Reduced => reduced_tolerance,
        };
        let b_inf = data.b.iter().fold(0.0_f64, |m, b| m.max(b.abs()));
        let scale = b_inf + norm(&solution.x) + norm(&solution.s);
        let x = solution.x.clone();
        Ok(SdpSolution {
            objective: self.objective.iter().zip(&x).map(|(c, x)| c * x).sum(),
            x,
            iterations: solution.iterations,
            accuracy,
            violation_bound: tolerance * scale.max(1.0),
        })
    }

    /// A, b and the cones of Clarabel's form (module doc), constraints in the order added.
    fn clarabel_data(&self) -> ClarabelData {
        let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        let mut b = Vec::new();
        let mut cones = Vec::with_capacity(self.lmis.len() + 1);
        for lmi in &self.lmis {
            let first_row = b.len();
            b.extend(svec(&lmi.constant));
            for (&k, f) in &lmi.coefficients {
                for (i, v) in svec(f).enumerate().filter(|&(_, v)| v != 0.0) {
                    rows.push(first_row + i);
                    cols.push(k);
                    vals.push(-v);
                }
            }
            cones.push(SupportedConeT::PSDTriangleConeT(lmi.size()));
        }
        if !self.linear.is_empty() {
            for (a, bound) in &self.linear {
                let row = b.len();
                b.push(*bound);
                for (k, &v) in a.iter().enumerate().filter(|&(_, &v)| v != 0.0) {
                    rows.push(row);
                    cols.push(k);
                    vals.push(v);
                }
            }
            cones.push(SupportedConeT::NonnegativeConeT(self.linear.len()));
        }
        let a = CscMatrix::new_from_triplets(b.len(), self.n_vars, rows, cols, vals);
        ClarabelData { a, b, cones }
    }
}

/// The outcome Clarabel's final status stands for.
fn accuracy(status: SolverStatus) -> Result<Accuracy, SdpError> {
    use Accuracy::{Full, Reduced};
    match status {
        SolverStatus::Solved => Ok(Full),
        SolverStatus::AlmostSolved => Ok(Reduced),
        SolverStatus::PrimalInfeasible => Err(SdpError::Infeasible { accuracy: Full }),
        SolverStatus::AlmostPrimalInfeasible => Err(SdpError::Infeasible { accuracy: Reduced }),
        SolverStatus::DualInfeasible => Err(SdpError::Unbounded { accuracy: Full }),
        SolverStatus::AlmostDualInfeasible => Err(SdpError::Unbounded { accuracy: Reduced }),
        status => Err(SdpError::Numerical { status }),
    }
}

/// Clarabel's default settings with [`TOLERANCE`], no output, one thread and no chordal
/// decomposition (module doc: determinism).
fn settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        max_threads: 1,
        chordal_decomposition_enable: false,
        tol_feas: TOLERANCE,
        tol_gap_abs: TOLERANCE,
        tol_gap_rel: TOLERANCE,
        ..DefaultSettings::default()
    }
}

struct ClarabelData {
    a: CscMatrix<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// How closely a returned point or certificate meets the stopping rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Accuracy {
    /// Clarabel's full tolerances ([`TOLERANCE`]).
    Full,
    /// Clarabel's reduced tolerances (its "almost" statuses: feasibility 1e-4, gap 5e-5).
    Reduced,
}

/// A solution of an [`Sdp`].
#[derive(Clone, Debug, PartialEq)]
pub struct SdpSolution {
    /// The variables.
    pub x: Vec<f64>,
    /// cᵀx.
    pub objective: f64,
    /// Interior-point iterations taken.
    pub iterations: u32,
    pub accuracy: Accuracy,
    /// Every LMI of the problem holds at x up to −violation_bound·I, every aᵀx ≤ b up to
    /// +violation_bound (module doc: from the solver's stopping rule, not verified).
    pub violation_bound: f64,
}

/// Why an [`Sdp`] has no solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SdpError {
    #[error("the constraints cannot all hold: the solver found a certificate of infeasibility")]
    Infeasible { accuracy: Accuracy },
    #[error("the objective is unbounded: the solver found a direction of unbounded improvement")]
    Unbounded { accuracy: Accuracy },
    #[error("the solver stopped without a solution or a certificate (status {status:?})")]
    Numerical { status: SolverStatus },
}
