//! Guaranteed eigenvalue and norm bounds of interval matrices: the linear algebra that turns the
//! interval evaluation of M, C, Ṁ on a box of joint positions into the sound constants of
//! controller.md §5 (Mm ≤ λmin M, λmax M ≤ MM, ‖C‖₂ ≤ CM, ‖M⁻¹ṀM⁻¹‖₂ ≤ δ) and the matrix
//! conditions of §6 and §6b (⪰ μI, ≻ 0), box by box.
//!
//! An [`IntervalMatrix`] 𝐀 stands for the set of real matrices A with every a_ij in 𝐀_ij, its
//! *members*; a [`SymmetricIntervalMatrix`] for its symmetric members. "Guaranteed" means: the
//! bound holds for the exact real eigenvalues (or norm) of every member, despite floating
//! point.
//!
//! # The mathematics
//!
//! *Midpoint and radius.* A_c = [`IntervalMatrix::midpoint`] is a float matrix and
//! R = [`IntervalMatrix::radius`] a non-negative one, rounded up, such that every member A has
//! |A − A_c| ≤ R entrywise. For a non-negative R, ‖E‖₂ ≤ ‖ |E| ‖₂ ≤ ‖R‖₂ whenever |E| ≤ R
//! (the spectral norm is monotone on non-negative matrices: ‖ |E| ‖₂² = ρ(|E|ᵀ|E|) and the
//! Perron root is monotone).
//!
//! *Weyl.* A = A_c + E with ‖E‖₂ ≤ ‖R‖₂, so λ_k(A) ∈ [λ_k(A_c) − ‖R‖₂, λ_k(A_c) + ‖R‖₂] for
//! every k, with ‖R‖₂ bounded above as in `nonneg_norm` (Frobenius, √(‖R‖₁‖R‖∞), Collatz).
//!
//! *Scaled Weyl.* Weyl subtracts the radius of the largest entries from the smallest
//! eigenvalue; for a mass matrix with 3 kg·m² on one joint and 0.01 on another that leaves
//! nothing. Let w > 0, Δ = diag(w), D = Δ^{-1/2} and r ≥ ‖DRD‖₂. For every x, with x = Dy
//! (so |x| = D|y| and ‖y‖² = xᵀΔx):
//!
//! ```text
//! |xᵀ(A − A_c)x| ≤ |x|ᵀ R |x| = |y|ᵀ (DRD) |y| ≤ r ‖y‖² = r · xᵀΔx ,
//! ```
//!
//! so A_c − rΔ ⪯ A ⪯ A_c + rΔ and, by Courant–Fischer, λmin(A) ≥ λmin(A_c − rΔ) and
//! λmax(A) ≤ λmax(A_c + rΔ). With w = |diag A_c| the radius is measured relative to each
//! joint's own inertia. Unscaled Weyl is the case w = 1.
//!
//! *Gershgorin on 𝐀.* λmin(A) ≥ min_i (a_ii − Σ_{j≠i} |a_ij|) ≥ min_i (lo 𝐀_ii − Σ_{j≠i} mag 𝐀_ij),
//! with mag the largest absolute value in an interval. Crude, but it needs no midpoint and so
//! stays finite when an unbounded entry (an upper end +∞ on the diagonal) makes R infinite.
//!
//! *Verification.* The eigenvalues of the float matrix B = A_c − rΔ come from nalgebra and are
//! not rigorous. A candidate s a little below nalgebra's λmin(B) is proven by the interval
//! Cholesky factorisation of B − sI (`cholesky`, after Alefeld & Mayer): if every pivot
//! interval is strictly positive, λmin(B) > s. The candidate steps down if the proof fails.
//!
//! [`lambda_min_lower`] is the best of Gershgorin, Weyl and scaled Weyl, each rigorous;
//! [`lambda_max_upper`] is −λmin of −𝐀 (negation is exact). [`spectral_norm_upper`] uses
//! ‖A‖₂ ≤ ‖A_c‖₂ + ‖R‖₂ with ‖A_c‖₂² = λmax(A_cᵀA_c), bounded by [`lambda_max_upper`] of the
//! interval enclosure of A_cᵀA_c ([`SymmetricIntervalMatrix::gram`]).
//!
//! # Rounding
//!
//! Every step that feeds a bound is outward-rounded interval arithmetic or directed rounding
//! through it (`directed`): radii, ‖R‖₂ and the entries of DRD are rounded up, the shifted
//! matrices B − sI are interval matrices, the final subtractions are rounded down. Only the
//! choice of A_c, of the power-iteration vector and of the candidate s are plain floats: any
//! value there gives a correct bound, a good one a tight bound.
//!
//! # Unbounded and invalid entries
//!
//! An unbounded entry makes R infinite; the Weyl routes then give −∞ (+∞ for upper bounds) and
//! Gershgorin whatever it can prove. A NaN endpoint or lo > hi (possible only by writing the
//! public fields of [`Interval`]) and a NaN point are read as the whole line. No input panics
//! except shape mismatches between operands and indices outside the matrix, bugs of the
//! caller as in nalgebra.
//!
//! # Cost
//!
//! For n×n: midpoint and radius O(n²); each ‖R‖₂ bound O(n²) per power step; per Weyl route
//! one symmetric eigendecomposition O(n³) and one interval Cholesky ≈ n³/6 interval
//! multiply-adds per candidate (one to five in practice); a handful of n² buffers. The
//! congruence TᵀAT and the Gram enclosure cost about 1.5n³ and n³/2 interval multiply-adds.

mod cholesky;
mod directed;
mod eigenvalue;
mod nonneg_norm;
mod spectral_norm;
mod symmetric;

pub use eigenvalue::{eigen_range, is_positive_definite, lambda_max_upper, lambda_min_lower};
pub use spectral_norm::spectral_norm_upper;
pub use symmetric::{SymmetricIntervalMatrix, SymmetryError};

use std::ops::{Add, Mul};

use nalgebra::DMatrix;

use crate::expr::Interval;
use directed::{exact, sub_up, WHOLE_LINE};

/// An n×m matrix of closed intervals, stored row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct IntervalMatrix {
    nrows: usize,
    ncols: usize,
    entries: Vec<Interval>,
}

impl IntervalMatrix {
    /// The matrix with entry (i, j) = `f(i, j)`, called in row-major order. An entry that breaks
    /// [`Interval`]'s invariant (NaN endpoint, lo > hi) is stored as the whole line.
    pub fn from_fn(
        nrows: usize,
        ncols: usize,
        mut f: impl FnMut(usize, usize) -> Interval,
    ) -> IntervalMatrix {
        let entries = (0..nrows * ncols)
            .map(|k| valid(f(k / ncols, k % ncols)))
            .collect();
        IntervalMatrix {
            nrows,
            ncols,
            entries,
        }
    }

    /// The degenerate matrix [m, m]; a NaN entry becomes the whole line.
    pub fn from_point(m: &DMatrix<f64>) -> IntervalMatrix {
        IntervalMatrix::from_fn(m.nrows(), m.ncols(), |i, j| exact(m[(i, j)]))
    }

    pub fn nrows(&self) -> usize {
        self.nrows
    }

    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// Entry (i, j).
    ///
    /// # Panics
    /// If (i, j) is outside the matrix.
    pub fn get(&self, i: usize, j: usize) -> Interval {
        assert!(
            i < self.nrows && j < self.ncols,
            "entry ({i}, {j}) outside a {}×{} interval matrix",
            self.nrows,
            self.ncols
        );
        self.entries[i * self.ncols + j]
    }

    /// A float matrix A_c inside 𝐀 (entrywise the middle of each bounded interval, the finite
    /// end of a half-line, 0 for the whole line), always finite.
    pub fn midpoint(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.nrows, self.ncols, |i, j| centre(self.get(i, j)))
    }

    /// The radius R ≥ 0 about [`IntervalMatrix::midpoint`], rounded up: every entry interval
    /// lies in [A_c − R, A_c + R]; +∞ for unbounded entries.
    pub fn radius(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.nrows, self.ncols, |i, j| half_width(self.get(i, j)))
    }

    /// Whether every entry is a single point.
    fn is_point(&self) -> bool {
        self.entries.iter().all(|x| x.lo == x.hi)
    }

    /// The matrix with `f` applied to every entry.
    fn map(&self, f: impl Fn(Interval) -> Interval) -> IntervalMatrix {
        IntervalMatrix {
            nrows: self.nrows,
            ncols: self.ncols,
            entries: self.entries.iter().map(|&x| f(x)).collect(),
        }
    }

    /// The enclosure of sym(A) = (A + Aᵀ)/2 over all members A (controller.md §6).
    pub fn symmetric_part(&self) -> Result<SymmetricIntervalMatrix, SymmetryError> {
        if self.nrows != self.ncols {
            return Err(SymmetryError::NotSquare {
                rows: self.nrows,
                cols: self.ncols,
            });
        }
        Ok(SymmetricIntervalMatrix::from_lower_fn(
            self.nrows,
            |i, j| (self.get(i, j) + self.get(j, i)) * Interval::point(0.5),
        ))
    }
}

/// The entry itself, or the whole line if it breaks [`Interval`]'s invariant.
fn valid(x: Interval) -> Interval {
    if x.lo <= x.hi {
        x
    } else {
        WHOLE_LINE
    }
}

/// A finite point of the interval (its middle when bounded; see [`IntervalMatrix::midpoint`]).
/// The halves are summed, not the ends, so that wide intervals do not overflow.
fn centre(x: Interval) -> f64 {
    match (x.lo.is_finite(), x.hi.is_finite()) {
        (true, true) if x.lo == x.hi => x.lo,
        (true, true) => (0.5 * x.lo + 0.5 * x.hi).clamp(x.lo, x.hi),
        (true, false) => x.lo,
        (false, true) => x.hi,
        (false, false) => 0.0,
    }
}

/// max(hi − c, c − lo) rounded up, c the [`centre`].
fn half_width(x: Interval) -> f64 {
    let c = centre(x);
    sub_up(x.hi, c).max(sub_up(c, x.lo))
}

/// Σ_k terms_k in interval arithmetic (the point 0 for no terms).
fn interval_sum(terms: impl Iterator<Item = Interval>) -> Interval {
    terms
        .reduce(|a, b| a + b)
        .unwrap_or_else(|| Interval::point(0.0))
}

impl Add for &IntervalMatrix {
    type Output = IntervalMatrix;

    /// Entrywise sum.
    ///
    /// # Panics
    /// If the shapes differ.
    fn add(self, other: &IntervalMatrix) -> IntervalMatrix {
        assert_eq!(
            (self.nrows, self.ncols),
            (other.nrows, other.ncols),
            "sum of interval matrices of different shapes"
        );
        IntervalMatrix {
            nrows: self.nrows,
            ncols: self.ncols,
            entries: self
                .entries
                .iter()
                .zip(&other.entries)
                .map(|(&a, &b)| a + b)
                .collect(),
        }
    }
}

impl Mul<f64> for &IntervalMatrix {
    type Output = IntervalMatrix;

    /// Every entry times the point scalar `s`.
    fn mul(self, s: f64) -> IntervalMatrix {
        let s = exact(s);
        self.map(|x| x * s)
    }
}

impl Mul<&DMatrix<f64>> for &IntervalMatrix {
    type Output = IntervalMatrix;

    /// 𝐀·P for a point matrix P: encloses A·P for every member A.
    ///
    /// # Panics
    /// If the inner dimensions differ.
    fn mul(self, p: &DMatrix<f64>) -> IntervalMatrix {
        assert_eq!(self.ncols, p.nrows(), "product 𝐀·P of mismatched shapes");
        IntervalMatrix::from_fn(self.nrows, p.ncols(), |i, j| {
            interval_sum((0..self.ncols).map(|k| self.get(i, k) * exact(p[(k, j)])))
        })
    }
}

impl Mul<&IntervalMatrix> for &DMatrix<f64> {
    type Output = IntervalMatrix;

    /// P·𝐀 for a point matrix P: encloses P·A for every member A.
    ///
    /// # Panics
    /// If the inner dimensions differ.
    fn mul(self, a: &IntervalMatrix) -> IntervalMatrix {
        assert_eq!(self.ncols(), a.nrows, "product P·𝐀 of mismatched shapes");
        IntervalMatrix::from_fn(self.nrows(), a.ncols, |i, j| {
            interval_sum((0..a.nrows).map(|k| exact(self[(i, k)]) * a.get(k, j)))
        })
    }
}
