//! The gains of the controller (2) and the observer (4)/(4w), (5), validated once so that
//! every later step may rely on them (controller.md §3–§6b).
//!
//! A [`Gains`] exists only if Λ, K1, L and K2 are n×n, finite, symmetric and positive definite
//! and γ, α, ε are finite and positive: exactly the hypotheses of §2 (Λ), §4 (L, K2, α, γ) and
//! §5/§6b (K1, ε) under which the Lyapunov functions of §5 and §6b are defined.

use nalgebra::DMatrix;

/// Which observer coupling term ζ̇ carries (controller.md §4 and §6b).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Structure {
    /// −(γ/α) z2, eq. (4): the paper's observer, certified by (27a–c).
    Paper,
    /// −(γ/α) M(q) z2, eq. (4w): the inertia-weighted observer of §6b, certified by (6w).
    Weighted,
}

/// One of the four gain matrices, to name it in a [`GainsError`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainMatrix {
    Lambda,
    K1,
    L,
    K2,
}

/// One of the three gain scalars, to name it in a [`GainsError`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainScalar {
    Gamma,
    Alpha,
    Epsilon,
}

/// Why a set of [`GainValues`] is not a [`Gains`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GainsError {
    #[error("{matrix:?} is {rows}×{cols}, expected {expected}×{expected} (the size of Λ)")]
    Size {
        matrix: GainMatrix,
        rows: usize,
        cols: usize,
        expected: usize,
    },
    #[error("{matrix:?} has a non-finite entry")]
    NonFinite { matrix: GainMatrix },
    #[error(
        "{matrix:?} is not symmetric: max |A − Aᵀ| is {asymmetry:e} of max |A|, \
         above the tolerance {SYMMETRY_TOLERANCE:e}"
    )]
    Asymmetric { matrix: GainMatrix, asymmetry: f64 },
    #[error("{matrix:?} is not positive definite (its Cholesky factorisation fails)")]
    NotPositiveDefinite { matrix: GainMatrix },
    #[error("{scalar:?} is {value}, it must be finite and positive")]
    Scalar { scalar: GainScalar, value: f64 },
}

/// Largest accepted asymmetry max|A − Aᵀ| / max|A| of a gain matrix. Gains come from an SDP
/// solver or from decimal text; printing to 10 significant digits or forming a matrix as a
/// product R D Rᵀ leaves asymmetries of 1e-16 to 1e-10 of the largest entry. A matrix meant to
/// be asymmetric differs far more, and is refused.
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Unvalidated gains, the input of [`Gains::new`] (fields as in [`Gains`]' getters).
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

/// Validated gains: Λ, K1, L, K2 symmetric positive definite n×n, γ, α, ε finite and positive.
#[derive(Clone, Debug, PartialEq)]
pub struct Gains {
    lambda: DMatrix<f64>,
    k1: DMatrix<f64>,
    l: DMatrix<f64>,
    k2: DMatrix<f64>,
    gamma: f64,
    alpha: f64,
    epsilon: f64,
    structure: Structure,
}

impl Gains {
    /// Validates `values`: γ, α, ε finite and > 0 (checked first, in that order), then Λ, K1,
    /// L, K2 in turn, each n×n with n the size of Λ, finite, symmetric within
    /// [`SYMMETRY_TOLERANCE`] (then replaced by ½(A + Aᵀ), which leaves an exactly symmetric
    /// matrix unchanged bit for bit) and positive definite (Cholesky). The first failure is
    /// returned.
    pub fn new(values: GainValues) -> Result<Gains, GainsError> {
        for (scalar, value) in [
            (GainScalar::Gamma, values.gamma),
            (GainScalar::Alpha, values.alpha),
            (GainScalar::Epsilon, values.epsilon),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(GainsError::Scalar { scalar, value });
            }
        }
        let n = values.lambda.nrows();
        Ok(Gains {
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
