//! The gains of the controller, validated once so that every later step may rely on them
//! (controller.md §3–§6c), one shape per [`Structure`]:
//!
//! * [`ObserverGains`], for the law (2) with the observer (4)/(4w), (5) (the paper's and the
//!   weighted structure): Λ, K1, L, K2 n×n, finite, symmetric and positive definite, γ, α, ε
//!   finite and positive: exactly the hypotheses of §2 (Λ), §4 (L, K2, α, γ) and §5/§6b (K1, ε)
//!   under which the Lyapunov functions of §5 and §6b are defined;
//! * [`MomentumGains`], for the law (2m) with the momentum observer (4m) of §6c: Λ diagonal
//!   and positive, the scalar k1 > 0 (K1 = k1 M(q)), the per-joint rates A = diag(aᵢ) > 0 and
//!   B = diag(bᵢ) > 0, γ, α, ε > 0.
//!
//! [`Gains`] is either. What every structure has in common (Λ, γ, α, ε) it answers directly;
//! what the loop looks like at one inertia, the constant matrices of (2), (4), (5) that a
//! momentum design amounts to with M frozen, is [`Gains::frozen`].

use super::structure::{Coupling, GainsShape, Structure};
use nalgebra::{DMatrix, DVector};

/// Validated gains of one structure (module documentation).
#[derive(Clone, Debug, PartialEq)]
pub enum Gains {
    /// The paper's or the weighted structure.
    Observer(ObserverGains),
    /// The momentum structure of §6c.
    Momentum(MomentumGains),
}

/// The constant matrices of the law (2) and the observer (4)/(4w), (5) that a design amounts to
/// at the inertia M: K1, αL, K2 and the weight W of the coupling −(γ/α) W z2. For the momentum
/// structure at a frozen M they are K1 = k1 M, αL = A M, K2 = B M and W = I (controller.md §6c:
/// (4m) is (4)–(5) with L = α⁻¹A M(q), K2 = B M(q)); for the others they do not depend on M,
/// except W = M for the weighted structure. This is what the linearised one-step map of §7, the
/// gain–period products and the baselines' matching need.
#[derive(Clone, Debug, PartialEq)]
pub struct Frozen {
    pub k1: DMatrix<f64>,
    pub alpha_l: DMatrix<f64>,
    pub k2: DMatrix<f64>,
    pub weight: DMatrix<f64>,
}

impl Gains {
    /// Validated gains of the paper's or the weighted structure ([`ObserverGains::new`]).
    pub fn from_values(values: GainValues) -> Result<Gains, GainsError> {
        ObserverGains::new(values).map(Gains::Observer)
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.lambda().nrows()
    }

    /// The structure these gains are for.
    pub fn structure(&self) -> Structure {
        match self {
            Gains::Observer(g) => g.structure(),
            Gains::Momentum(_) => Structure::Momentum,
        }
    }

    /// Λ: the error filter of §2, z2 = q̇ − q̇d + Λ z1.
    pub fn lambda(&self) -> &DMatrix<f64> {
        match self {
            Gains::Observer(g) => g.lambda(),
            Gains::Momentum(g) => g.lambda(),
        }
    }

    /// γ: with α, the weight of the observer's coupling term and of z2 in V.
    pub fn gamma(&self) -> f64 {
        match self {
            Gains::Observer(g) => g.gamma(),
            Gains::Momentum(g) => g.gamma(),
        }
    }

    /// α: the weight of τ̃d and η̃ in V.
    pub fn alpha(&self) -> f64 {
        match self {
            Gains::Observer(g) => g.alpha(),
            Gains::Momentum(g) => g.alpha(),
        }
    }

    /// ε: the weight of z1 in V, analysis only.
    pub fn epsilon(&self) -> f64 {
        match self {
            Gains::Observer(g) => g.epsilon(),
            Gains::Momentum(g) => g.epsilon(),
        }
    }

    /// The gains of (2), (4)/(4w), (5), for the paper's and the weighted structure.
    pub fn observer(&self) -> Option<&ObserverGains> {
        match self {
            Gains::Observer(g) => Some(g),
            Gains::Momentum(_) => None,
        }
    }

    /// The gains of (2m), (4m), for the momentum structure.
    pub fn momentum(&self) -> Option<&MomentumGains> {
        match self {
            Gains::Observer(_) => None,
            Gains::Momentum(g) => Some(g),
        }
    }

    /// The constant matrices of the loop at the inertia `m` ([`Frozen`]).
    pub fn frozen(&self, m: &DMatrix<f64>) -> Frozen {
        match self {
            Gains::Observer(g) => Frozen {
                k1: g.k1().clone(),
                alpha_l: g.l() * g.alpha(),
                k2: g.k2().clone(),
                weight: match g.structure().coupling() {
                    Coupling::Mass => m.clone(),
                    Coupling::Identity => DMatrix::identity(g.dof(), g.dof()),
                },
            },
            Gains::Momentum(g) => Frozen {
                k1: m * g.k1(),
                alpha_l: g.a() * m,
                k2: g.b() * m,
                weight: DMatrix::identity(g.dof(), g.dof()),
            },
        }
    }
}

impl From<ObserverGains> for Gains {
    fn from(g: ObserverGains) -> Gains {
        Gains::Observer(g)
    }
}

impl From<MomentumGains> for Gains {
    fn from(g: MomentumGains) -> Gains {
        Gains::Momentum(g)
    }
}

/// One of the gain matrices, to name it in a [`GainsError`] by its key in records and gains
/// files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainMatrix {
    Lambda,
    K1,
    L,
    K2,
    /// The momentum observer's rates A = diag(aᵢ).
    A,
    /// The momentum observer's stage-2 rates B = diag(bᵢ).
    B,
}

/// One of the gain scalars, to name it in a [`GainsError`] by its key in records and gains
/// files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainScalar {
    Gamma,
    Alpha,
    Epsilon,
    /// The momentum structure's velocity-loop rate k1.
    K1,
}

impl GainMatrix {
    /// The key of the matrix in records and gains files.
    pub fn key(self) -> &'static str {
        match self {
            GainMatrix::Lambda => "Lambda",
            GainMatrix::K1 => "K1",
            GainMatrix::L => "L",
            GainMatrix::K2 => "K2",
            GainMatrix::A => "A",
            GainMatrix::B => "B",
        }
    }
}

impl GainScalar {
    /// The key of the scalar in records and gains files (the momentum structure's `k1` is not
    /// the other structures' matrix `K1`).
    pub fn key(self) -> &'static str {
        match self {
            GainScalar::Gamma => "gamma",
            GainScalar::Alpha => "alpha",
            GainScalar::Epsilon => "epsilon",
            GainScalar::K1 => "k1",
        }
    }
}

impl std::fmt::Display for GainMatrix {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

impl std::fmt::Display for GainScalar {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// Why a set of [`GainValues`] is not a [`Gains`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GainsError {
    #[error("{matrix} is {rows}×{cols}, expected {expected}×{expected} (the size of Λ)")]
    Size {
        matrix: GainMatrix,
        rows: usize,
        cols: usize,
        expected: usize,
    },
    /// Row lists (a record's or a gains file's) that are not n rows of n.
    #[error("rows of lengths {lengths:?} instead of {expected} rows of {expected}")]
    Rows {
        matrix: GainMatrix,
        lengths: Vec<usize>,
        expected: usize,
    },
    #[error("{matrix} has a non-finite entry")]
    NonFinite { matrix: GainMatrix },
    #[error(
        "{matrix} is not symmetric: max |A − Aᵀ| is {asymmetry:e} of max |A|, \
         above the tolerance {SYMMETRY_TOLERANCE:e}"
    )]
    Asymmetric { matrix: GainMatrix, asymmetry: f64 },
    #[error("{matrix} is not positive definite (its Cholesky factorisation fails)")]
    NotPositiveDefinite { matrix: GainMatrix },
    #[error("{scalar} is {value}, it must be finite and positive")]
    Scalar { scalar: GainScalar, value: f64 },
    #[error(
        "{matrix} must be diagonal for the momentum structure (max off-diagonal |entry| {off:e})"
    )]
    NotDiagonal { matrix: GainMatrix, off: f64 },
    #[error("gains of the {structure} structure have no L and K2 (use MomentumGains)")]
    Structure { structure: Structure },
    #[error("the gains' keys are not those of the {structure} structure")]
    Shape { structure: Structure },
}

impl GainsError {
    /// The key of the gain at fault, where one is.
    pub fn key(&self) -> Option<&'static str> {
        match self {
            GainsError::Size { matrix, .. }
            | GainsError::Rows { matrix, .. }
            | GainsError::NonFinite { matrix }
            | GainsError::Asymmetric { matrix, .. }
            | GainsError::NotPositiveDefinite { matrix }
            | GainsError::NotDiagonal { matrix, .. } => Some(matrix.key()),
            GainsError::Scalar { scalar, .. } => Some(scalar.key()),
            GainsError::Structure { .. } | GainsError::Shape { .. } => None,
        }
    }
}

/// Largest accepted asymmetry max|A − Aᵀ| / max|A| of a gain matrix. Gains come from an SDP
/// solver or from decimal text; printing to 10 significant digits or forming a matrix as a
/// product R D Rᵀ leaves asymmetries of 1e-16 to 1e-10 of the largest entry. A matrix meant to
/// be asymmetric differs far more, and is refused.
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Unvalidated gains, the input of [`ObserverGains::new`] (fields as in its getters).
#[derive(Clone, Debug, PartialEq)]
pub struct GainValues {
    pub lambda: DMatrix<f64>,
    pub k1: DMatrix<f64>,
    pub l: DMatrix<f64>,
    pub k2: DMatrix<f64>,
    pub gamma: f64,
    pub alpha: f64,
    pub epsilon: f64,
    pub structure: Structure,
}

/// Validated gains of the paper's or the weighted structure: Λ, K1, L, K2 symmetric positive
/// definite n×n, γ, α, ε finite and positive.
#[derive(Clone, Debug, PartialEq)]
pub struct ObserverGains {
    lambda: DMatrix<f64>,
    k1: DMatrix<f64>,
    l: DMatrix<f64>,
    k2: DMatrix<f64>,
    gamma: f64,
    alpha: f64,
    epsilon: f64,
    structure: Structure,
}

impl ObserverGains {
    /// Validates `values`: the structure's gains have this shape (the paper's and the weighted
    /// structure's); γ, α, ε are finite
    /// and positive (checked first, in that order); then Λ, K1, L, K2 in turn, each n×n with n
    /// the size of Λ, finite, symmetric within [`SYMMETRY_TOLERANCE`] (then replaced by
    /// ½(A + Aᵀ), which leaves an exactly symmetric matrix unchanged bit for bit) and positive
    /// definite (Cholesky). The first failure is returned.
    pub fn new(values: GainValues) -> Result<ObserverGains, GainsError> {
        if values.structure.shape() != GainsShape::Observer {
            return Err(GainsError::Structure {
                structure: values.structure,
            });
        }
        positive_scalars(&[
            (GainScalar::Gamma, values.gamma),
            (GainScalar::Alpha, values.alpha),
            (GainScalar::Epsilon, values.epsilon),
        ])?;
        let n = values.lambda.nrows();
        Ok(ObserverGains {
            lambda: checked(GainMatrix::Lambda, values.lambda, n)?,
            k1: checked(GainMatrix::K1, values.k1, n)?,
            l: checked(GainMatrix::L, values.l, n)?,
            k2: checked(GainMatrix::K2, values.k2, n)?,
            gamma: values.gamma,
            alpha: values.alpha,
            epsilon: values.epsilon,
            structure: values.structure,
        })
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.lambda.nrows()
    }

    /// Λ: the error filter of §2, z2 = q̇ − q̇d + Λ z1, and the reference q̇r = q̇d − Λ z1.
    pub fn lambda(&self) -> &DMatrix<f64> {
        &self.lambda
    }

    /// K1: the feedback −K1 z2 of the control law (2).
    pub fn k1(&self) -> &DMatrix<f64> {
        &self.k1
    }

    /// L: the stage-1 observer gain; α L multiplies q̇ in τ̂d and â in ζ̇ (4).
    pub fn l(&self) -> &DMatrix<f64> {
        &self.l
    }

    /// K2: the stage-2 gain of (5), η̂ = χ − K2 q̇, χ̇ = K2 â (unused by the stage-1 observer).
    pub fn k2(&self) -> &DMatrix<f64> {
        &self.k2
    }

    /// γ: with α, the weight γ/α of the coupling term of (4)/(4w), and the weight of z2 in V (5).
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// α: scales L in (4), and weights τ̃d and η̃ in V (5).
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// ε: the weight of z1 in the Lyapunov function V (5). Analysis only: carried for the
    /// certificate (27a–b, §6, §6b), never used by the controller.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// The observer coupling term: (4) or (4w).
    pub fn structure(&self) -> Structure {
        self.structure
    }
}

/// Unvalidated gains of the momentum structure, the input of [`MomentumGains::new`]: Λ and the
/// rates as full matrices (as a record or a gains file gives them), k1 a number.
#[derive(Clone, Debug, PartialEq)]
pub struct MomentumValues {
    pub lambda: DMatrix<f64>,
    pub k1: f64,
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub gamma: f64,
    pub alpha: f64,
    pub epsilon: f64,
}

/// Validated gains of the momentum structure (controller.md §6c): Λ, A, B diagonal with finite
/// positive diagonals, k1, γ, α, ε finite and positive.
#[derive(Clone, Debug, PartialEq)]
pub struct MomentumGains {
    lambda: DMatrix<f64>,
    k1: f64,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    gamma: f64,
    alpha: f64,
    epsilon: f64,
}

impl MomentumGains {
    /// Validates `values`: k1, γ, α, ε finite and > 0 (in that order), then Λ, A, B, each n×n
    /// with n the size of Λ, finite, exactly diagonal (the per-joint rates of §6c: a matrix with
    /// an off-diagonal entry is refused, not rounded) and with a positive diagonal.
    pub fn new(values: MomentumValues) -> Result<MomentumGains, GainsError> {
        positive_scalars(&[
            (GainScalar::K1, values.k1),
            (GainScalar::Gamma, values.gamma),
            (GainScalar::Alpha, values.alpha),
            (GainScalar::Epsilon, values.epsilon),
        ])?;
        let n = values.lambda.nrows();
        Ok(MomentumGains {
            lambda: diagonal(GainMatrix::Lambda, values.lambda, n)?,
            k1: values.k1,
            a: diagonal(GainMatrix::A, values.a, n)?,
            b: diagonal(GainMatrix::B, values.b, n)?,
            gamma: values.gamma,
            alpha: values.alpha,
            epsilon: values.epsilon,
        })
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.lambda.nrows()
    }

    /// Λ (diagonal): z2 = q̇ − q̇d + Λ z1 (§2).
    pub fn lambda(&self) -> &DMatrix<f64> {
        &self.lambda
    }

    /// k1, s⁻¹: the velocity loop's rate, K1 = k1 M(q) in (2m).
    pub fn k1(&self) -> f64 {
        self.k1
    }

    /// A = diag(aᵢ), s⁻¹: the observer's rates in (4m).
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }

    /// B = diag(bᵢ), s⁻²: the stage-2 rates in (4m).
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }

    /// The diagonal of A.
    pub fn rates(&self) -> DVector<f64> {
        self.a.diagonal()
    }

    /// The diagonal of B.
    pub fn stage_two_rates(&self) -> DVector<f64> {
        self.b.diagonal()
    }

    /// γ: with α, the weight γ/α of the coupling −(γ/α) z2 of (4m), and the weight of z2ᵀM z2 in V.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// α: the weight of ‖τ̃d‖² and of η̃ᵀB⁻¹η̃ in V (§6c).
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// ε: the weight of z1 in V, analysis only.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }
}

/// Every scalar finite and positive; the first that is not, as the error.
fn positive_scalars(scalars: &[(GainScalar, f64)]) -> Result<(), GainsError> {
    for &(scalar, value) in scalars {
        if !(value.is_finite() && value > 0.0) {
            return Err(GainsError::Scalar { scalar, value });
        }
    }
    Ok(())
}

/// `a` as a validated diagonal gain of size n×n with a finite positive diagonal.
fn diagonal(matrix: GainMatrix, a: DMatrix<f64>, n: usize) -> Result<DMatrix<f64>, GainsError> {
    if a.shape() != (n, n) {
        return Err(GainsError::Size {
            matrix,
            rows: a.nrows(),
            cols: a.ncols(),
            expected: n,
        });
    }
    if a.iter().any(|x| !x.is_finite()) {
        return Err(GainsError::NonFinite { matrix });
    }
    let off = (0..n)
        .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
        .map(|(i, j)| a[(i, j)].abs())
        .fold(0.0, f64::max);
    if off > 0.0 {
        return Err(GainsError::NotDiagonal { matrix, off });
    }
    if a.diagonal().iter().any(|&x| x <= 0.0) {
        return Err(GainsError::NotPositiveDefinite { matrix });
    }
    Ok(a)
}

/// `a` as a validated gain matrix of size n×n.
fn checked(matrix: GainMatrix, a: DMatrix<f64>, n: usize) -> Result<DMatrix<f64>, GainsError> {
    if a.shape() != (n, n) {
        return Err(GainsError::Size {
            matrix,
            rows: a.nrows(),
            cols: a.ncols(),
            expected: n,
        });
    }
    if a.iter().any(|x| !x.is_finite()) {
        return Err(GainsError::NonFinite { matrix });
    }
    let largest = a.amax();
    let asymmetry = (&a - a.transpose()).amax();
    if asymmetry > SYMMETRY_TOLERANCE * largest {
        return Err(GainsError::Asymmetric {
            matrix,
            asymmetry: asymmetry / largest,
        });
    }
    // 0.5·a + 0.5·b is exact for a = b, and cannot overflow for finite entries.
    let symmetric = DMatrix::from_fn(n, n, |i, j| 0.5 * a[(i, j)] + 0.5 * a[(j, i)]);
    match symmetric.clone().cholesky() {
        Some(_) => Ok(symmetric),
        None => Err(GainsError::NotPositiveDefinite { matrix }),
    }
}
