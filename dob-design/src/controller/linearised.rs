//! The linearised one-step map of the sampled closed loop (controller.md §7): what the
//! certificate checks to reject gains that are only stable in continuous time.
//!
//! Coefficients are frozen at a state of the region, M = M(q*), C = C(q*, q̇*); there is no
//! saturation and no disturbance, and the reference is held with q̈_d = 0 (q̇_d constant). In the
//! error coordinates e = q − q_d, ė = q̇ − q̇_d (so ë = q̈) the controller of the module
//! [`super`] reads, term by term (rows act on the state s):
//!
//! ```text
//! z2         = Λ e + ė                                          step 1
//! q̈r         = −Λ ė,   q̇r − q̇_d = −Λ e                           step 1
//! τ̂d         = ζ − αL ė,   η̂ = χ − K2 ė   (stage 1: η̂ = 0)       step 2, ζ χ about αL q̇_d, K2 q̇_d
//! u          = τ − C q̇_d − G = M q̈r + C (q̇r − q̇_d) − K1 z2 + τ̂d  step 3
//! â          = M⁻¹ (u − C ė − τ̂d)                                 step 4
//! ζ⁺ = ζ + h (η̂ − (γ/α) W z2 + αL â),   χ⁺ = χ + h K2 â           step 5, W = I or M
//! ```
//!
//! The momentum structure (§6c) is this map with the constant matrices it amounts to at the
//! frozen M ([`Gains::frozen`]): K1 = k1 M, αL = A M, K2 = B M, W = I. With M frozen, a
//! consistent C has Ṁ = C + Cᵀ = 0 (the frozen model keeps only the skew part of C, below), so
//! Cᵀ = −C: its observed momentum p − p_d = M ė, and its predicted rate r = u − C ė − τ̂d = M â,
//! which turn (4m) into (4)–(5) with those matrices term by term.
//!
//! ζ and χ are counted from their equilibrium values αL q̇_d and K2 q̇_d (where τ̂d = η̂ = 0 and
//! â = 0); with q̇_d = 0 they are ζ and χ themselves. The plant (1) with frozen coefficients is
//! M q̈ = τ − C q̇ − G, i.e. M ë = u − C ė, with u held over the period (zero-order hold). Its
//! exact discretisation is
//!
//! ```text
//! x = (e, ė),   ẋ = A x + B u,   A = [0 I; 0 −M⁻¹C],   B = [0; M⁻¹]
//! exp(h [A B; 0 0]) = [Φ Γ; 0 I],   x⁺ = Φ x + Γ u
//! ```
//!
//! so the map of s = (e, ė, ζ, χ) (stage 1: (e, ė, ζ)) over one period is
//! s⁺ = [Φ x + Γ u; ζ⁺; χ⁺], linear in s. The loop is stable at h when its spectral radius is
//! below 1.

use nalgebra::balancing::balance_parlett_reinsch;
use nalgebra::{DMatrix, Schur};

use super::gains::Gains;
use super::observer::Observer;

/// A frozen coefficient of the plant, to name it in a [`LinearisedError`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coefficient {
    Mass,
    Coriolis,
}

/// Why the map or its spectral radius cannot be formed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LinearisedError {
    #[error("{coefficient:?} is {rows}×{cols}, the gains are {expected}×{expected}")]
    Size {
        coefficient: Coefficient,
        rows: usize,
        cols: usize,
        expected: usize,
    },
    #[error("{coefficient:?} has a non-finite entry")]
    NonFinite { coefficient: Coefficient },
    #[error("the mass matrix is not positive definite (its Cholesky factorisation fails)")]
    MassNotPositiveDefinite,
    #[error("the sampling period is {period} s, it must be finite and positive")]
    Period { period: f64 },
    #[error("the matrix is {rows}×{cols}, a spectral radius needs a square matrix")]
    NotSquare { rows: usize, cols: usize },
    #[error("the matrix has a non-finite entry")]
    NonFiniteMatrix,
    #[error("the Schur decomposition did not converge in {iterations} iterations")]
    NoConvergence { iterations: usize },
}

/// The linear map s_k ↦ s_{k+1} of one period h of the closed loop with frozen mass matrix `m`
/// and Coriolis matrix `c` (module documentation), s = (e, ė, ζ, χ) for the two-stage observer
/// and (e, ė, ζ) for stage 1, each block n long.
pub fn one_step_map(
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    gains: &Gains,
    observer: Observer,
    h: f64,
) -> Result<DMatrix<f64>, LinearisedError> {
    let n = gains.dof();
    check(Coefficient::Mass, m, n)?;
    check(Coefficient::Coriolis, c, n)?;
    if !(h.is_finite() && h > 0.0) {
        return Err(LinearisedError::Period { period: h });
    }
    let m_inv = m
        .clone()
        .cholesky()
        .ok_or(LinearisedError::MassNotPositiveDefinite)?
        .inverse();
    let blocks = match observer {
        Observer::TwoStage => 4,
        Observer::StageOne => 3,
    };
    let size = blocks * n;
    // The rows that pick one block of s.
    let pick = |block: usize| {
        let mut rows = DMatrix::zeros(n, size);
        rows.view_mut((0, block * n), (n, n)).fill_with_identity();
        rows
    };
    let (e, ed, zeta) = (pick(0), pick(1), pick(2));
    let lambda = gains.lambda();
    let frozen = gains.frozen(m);
    let (alpha_l, k2) = (&frozen.alpha_l, &frozen.k2);

    let z2 = lambda * &e + &ed;
    let qdd_r = -(lambda * &ed);
    let qd_r_offset = -(lambda * &e);
    let tau_hat = &zeta - alpha_l * &ed;
    let eta_hat = match observer {
        Observer::TwoStage => pick(3) - k2 * &ed,
        Observer::StageOne => DMatrix::zeros(n, size),
    };
    let u = m * qdd_r + c * qd_r_offset - &frozen.k1 * &z2 + &tau_hat;
    let a_hat = &m_inv * (&u - c * &ed - &tau_hat);
    let weighted_z2 = &frozen.weight * z2;
    let coupling = gains.gamma() / gains.alpha();
    let zeta_next = &zeta + (eta_hat - weighted_z2 * coupling + alpha_l * &a_hat) * h;

    let (phi, gamma) = zero_order_hold(&m_inv, c, h);
    let mut x = DMatrix::zeros(2 * n, size);
    x.view_mut((0, 0), (n, size)).copy_from(&e);
    x.view_mut((n, 0), (n, size)).copy_from(&ed);
    let x_next = phi * x + gamma * u;

    let mut map = DMatrix::zeros(size, size);
    map.view_mut((0, 0), (2 * n, size)).copy_from(&x_next);
    map.view_mut((2 * n, 0), (n, size)).copy_from(&zeta_next);
    if observer == Observer::TwoStage {
        let chi_next = pick(3) + (k2 * &a_hat) * h;
        map.view_mut((3 * n, 0), (n, size)).copy_from(&chi_next);
    }
    Ok(map)
}

/// Φ and Γ of the exact zero-order-hold discretisation of M ë = u − C ė over h, from the matrix
/// exponential of the augmented matrix h [A B; 0 0] (module documentation).
fn zero_order_hold(m_inv: &DMatrix<f64>, c: &DMatrix<f64>, h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = m_inv.nrows();
    let mut augmented = DMatrix::zeros(3 * n, 3 * n);
    augmented.view_mut((0, n), (n, n)).fill_with_identity();
    augmented
        .view_mut((n, n), (n, n))
        .copy_from(&(-(m_inv * c)));
    augmented.view_mut((n, 2 * n), (n, n)).copy_from(m_inv);
    let exponential = (augmented * h).exp();
    (
        exponential.view((0, 0), (2 * n, 2 * n)).into_owned(),
        exponential.view((0, 2 * n), (2 * n, n)).into_owned(),
    )
}

/// Iterations allowed to the Schur decomposition per row of the matrix: the QR iteration
/// converges in two to four sweeps per eigenvalue on ordinary matrices, so this only stops a
/// matrix on which it would not converge at all.
const SCHUR_ITERATIONS_PER_ROW: usize = 100;

/// The relative deflation tolerance of the second attempt, for a matrix on which the first,
/// at machine precision, does not converge: clusters of equal eigenvalues (the momentum
/// observer's double poles 1 − h aᵢ/2 on every joint, each a Jordan block) make nalgebra's QR
/// iteration stall at full precision. Deflating at 1e-10 moves each eigenvalue by about that
/// much, far below what decides a spectral radius against 1.
const CLUSTERED_TOLERANCE: f64 = 1e-10;

/// The largest |log₂ max|aᵢⱼ|| of a matrix whose spectral radius is computed at its own scale:
/// row and column norms of an n×n matrix (n below 2⁴⁰) then stay far from overflow and
/// underflow.
const UNIT_SCALE_EXPONENT: f64 = 400.0;

/// How many times the first attempt's iterations the second may take.
const CLUSTERED_SWEEPS: usize = 10;

/// The spectral radius max |λ| over the complex eigenvalues λ of the square matrix `a` (zero for
/// an empty matrix), from nalgebra's real Schur decomposition after Parlett–Reinsch balancing.
///
/// Balancing (a diagonal similarity, so the eigenvalues are unchanged) matters for one-step
/// maps: their rows mix scales from h·Λ to h·K2 (six orders of magnitude for the SCARA), and
/// nalgebra's QR iteration, which has no balancing of its own, then needs 10⁴–10⁵ sweeps
/// instead of a few per eigenvalue. A matrix on which the iteration does not converge at
/// machine precision is tried once more at `CLUSTERED_TOLERANCE`; both attempts are limited
/// by counts, so the result is the same on any machine. Where neither converges (the 80×80 map
/// of a 20-joint tree), the result is `gelfand_bound`, an upper bound of the radius: a check
/// against it can only be stricter.
pub fn spectral_radius(a: &DMatrix<f64>) -> Result<f64, LinearisedError> {
    if !a.is_square() {
        return Err(LinearisedError::NotSquare {
            rows: a.nrows(),
            cols: a.ncols(),
        });
    }
    if a.iter().any(|x| !x.is_finite()) {
        return Err(LinearisedError::NonFiniteMatrix);
    }
    if a.is_empty() {
        return Ok(0.0);
    }
    // ρ(2ᵏA) = 2ᵏρ(A), and a power of two scales every entry exactly: a matrix far from unit
    // scale is brought to it first, since balancing loops forever once a row or column norm
    // overflows (gains near f64::MAX give such maps). Matrices of ordinary scale are left as
    // they are, bit for bit.
    let largest = a.amax();
    if largest == 0.0 {
        return Ok(0.0);
    }
    let exponent = largest.log2().floor();
    if exponent.abs() > UNIT_SCALE_EXPONENT {
        let scale = 2f64.powf(exponent);
        return spectral_radius(&(a / scale)).map(|rho| rho * scale);
    }
    let iterations = SCHUR_ITERATIONS_PER_ROW * a.nrows();
    let mut balanced = a.clone();
    balance_parlett_reinsch(&mut balanced);
    let retry = || {
        Schur::try_new(
            balanced.clone(),
            CLUSTERED_TOLERANCE,
            CLUSTERED_SWEEPS * iterations,
        )
    };
    match Schur::try_new(balanced.clone(), f64::EPSILON, iterations).or_else(retry) {
        Some(schur) => Ok(schur
            .complex_eigenvalues()
            .iter()
            .map(|lambda| lambda.norm())
            .fold(0.0, f64::max)),
        None => gelfand_bound(&balanced).ok_or(LinearisedError::NoConvergence {
            iterations: CLUSTERED_SWEEPS * iterations,
        }),
    }
}

/// Squarings of [`gelfand_bound`]: the bound is ‖A^(2^k)‖^(1/2^k) for k up to this.
const GELFAND_SQUARINGS: i32 = 16;

/// An upper bound of the spectral radius of `a` by Gelfand's formula: ρ(A) ≤ ‖A^k‖^(1/k) for
/// every k and every submultiplicative norm (here Frobenius), and the bound tends to ρ(A) as k
/// grows. A^(2^k) is formed by repeated squaring, rescaled at each step (its scale kept as a
/// logarithm), and the least bound over k ≤ [`GELFAND_SQUARINGS`] is returned; `None` when a
/// power is not finite. In floating point, like the Schur form it stands in for.
fn gelfand_bound(a: &DMatrix<f64>) -> Option<f64> {
    let mut power = a.clone();
    let mut log_scale = 0.0;
    let mut best = f64::INFINITY;
    for k in 0..=GELFAND_SQUARINGS {
        let norm = power.norm();
        if !norm.is_finite() {
            return None;
        }
        if norm == 0.0 {
            return Some(0.0);
        }
        log_scale += norm.ln();
        best = best.min((log_scale / 2f64.powi(k)).exp());
        power /= norm;
        power = &power * &power;
        log_scale *= 2.0;
    }
    Some(best)
}

/// `a` is a finite n×n frozen coefficient.
fn check(coefficient: Coefficient, a: &DMatrix<f64>, n: usize) -> Result<(), LinearisedError> {
    if a.shape() != (n, n) {
        return Err(LinearisedError::Size {
            coefficient,
            rows: a.nrows(),
            cols: a.ncols(),
            expected: n,
        });
    }
    if a.iter().any(|x| !x.is_finite()) {
        return Err(LinearisedError::NonFinite { coefficient });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{gelfand_bound, spectral_radius};
    use nalgebra::DMatrix;

    /// Gelfand's bound is above the Schur radius and, after 2^16 squarings, within 1e-3 of it,
    /// on non-normal matrices (a rotation-and-shear block, an upper-triangular Jordan-like
    /// block, a dense pseudo-random matrix) and on the zero matrix.
    #[test]
    fn the_gelfand_bound_is_above_the_radius_and_close_to_it() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let dense = DMatrix::from_fn(12, 12, |_, _| next());
        let jordan = DMatrix::from_fn(6, 6, |i, j| match j as i64 - i as i64 {
            0 => 0.9,
            1 => 5.0,
            _ => 0.0,
        });
        let rotation = DMatrix::from_row_slice(2, 2, &[0.6, -0.8, 0.8, 0.6]) * 0.97;
        for a in [dense, jordan, rotation] {
            let radius = spectral_radius(&a).unwrap();
            let bound = gelfand_bound(&a).unwrap();
            assert!(bound >= radius * (1.0 - 1e-12), "{bound} < {radius}");
            assert!(bound <= radius * (1.0 + 1e-3), "{bound} far above {radius}");
        }
        assert_eq!(gelfand_bound(&DMatrix::zeros(3, 3)), Some(0.0));
    }
}
