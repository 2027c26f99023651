//! Symmetric interval matrices: entries (i, j) and (j, i) the same interval, so the members
//! that count are the symmetric ones (M, sym(M⁻¹(C + K1)), αL + ½Ṁ of controller.md §5–§6b).

use std::ops::{Add, Deref, Mul, Neg};

use nalgebra::DMatrix;

use super::directed::exact;
use super::{interval_sum, IntervalMatrix};
use crate::expr::Interval;

/// Why an interval matrix is not a [`SymmetricIntervalMatrix`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SymmetryError {
    #[error("a {rows}×{cols} interval matrix is not square")]
    NotSquare { rows: usize, cols: usize },
    #[error("entry ({row}, {col}) of the interval matrix differs from entry ({col}, {row})")]
    NotSymmetric { row: usize, col: usize },
}

/// A square interval matrix whose entries (i, j) and (j, i) are the same interval. Its members
/// are the symmetric real matrices with entries in the intervals. Read it as an
/// [`IntervalMatrix`] through `Deref`.
#[derive(Clone, Debug, PartialEq)]
pub struct SymmetricIntervalMatrix(IntervalMatrix);

impl SymmetricIntervalMatrix {
    /// The n×n matrix with entries (i, j) and (j, i) = `f(i, j)`, called once for each i ≥ j.
    pub fn from_lower_fn(
        n: usize,
        mut f: impl FnMut(usize, usize) -> Interval,
    ) -> SymmetricIntervalMatrix {
        let mut lower = IntervalMatrix::from_fn(n, n, |i, j| {
            if i >= j {
                f(i, j)
            } else {
                Interval::point(0.0)
            }
        });
        for i in 0..n {
            for j in i + 1..n {
                lower.entries[i * n + j] = lower.entries[j * n + i];
            }
        }
        SymmetricIntervalMatrix(lower)
    }

    /// The enclosure of TᵀT for a point matrix T (n×m gives m×m), e.g. A_cᵀA_c for a spectral
    /// norm.
    pub fn gram(t: &DMatrix<f64>) -> SymmetricIntervalMatrix {
        transpose_times(t, &IntervalMatrix::from_point(t))
    }

    /// The congruence TᵀAT for a point matrix T (n×m gives m×m), in interval arithmetic: it
    /// encloses TᵀAT for every symmetric member A. Computed as Tᵀ(𝐀T): n²m interval
    /// multiply-adds for 𝐀T and nm(m + 1)/2 for the lower triangle of the product.
    ///
    /// # Panics
    /// If T does not have n rows.
    pub fn congruence(&self, t: &DMatrix<f64>) -> SymmetricIntervalMatrix {
        transpose_times(t, &(&self.0 * t))
    }

    /// The dimension n.
    pub fn dim(&self) -> usize {
        self.0.nrows
    }
}

/// TᵀW, known to be symmetric (W = 𝐀T with 𝐀 symmetric, or W = T), from its lower triangle:
/// for every member the exact product is symmetric, so the lower triangle encloses both
/// halves.
fn transpose_times(t: &DMatrix<f64>, w: &IntervalMatrix) -> SymmetricIntervalMatrix {
    assert_eq!(t.nrows(), w.nrows, "product Tᵀ𝐖 of mismatched shapes");
    SymmetricIntervalMatrix::from_lower_fn(t.ncols(), |i, j| {
        interval_sum((0..t.nrows()).map(|k| exact(t[(k, i)]) * w.get(k, j)))
    })
}

impl TryFrom<IntervalMatrix> for SymmetricIntervalMatrix {
    type Error = SymmetryError;

    /// Checks that the matrix is square and that entries (i, j) and (j, i) are equal.
    fn try_from(a: IntervalMatrix) -> Result<SymmetricIntervalMatrix, SymmetryError> {
        if a.nrows != a.ncols {
            return Err(SymmetryError::NotSquare {
                rows: a.nrows,
                cols: a.ncols,
            });
        }
        for i in 0..a.nrows {
            for j in 0..i {
                if a.get(i, j) != a.get(j, i) {
                    return Err(SymmetryError::NotSymmetric { row: i, col: j });
                }
            }
        }
        Ok(SymmetricIntervalMatrix(a))
    }
}

impl Deref for SymmetricIntervalMatrix {
    type Target = IntervalMatrix;

    fn deref(&self) -> &IntervalMatrix {
        &self.0
    }
}

impl From<SymmetricIntervalMatrix> for IntervalMatrix {
    fn from(a: SymmetricIntervalMatrix) -> IntervalMatrix {
        a.0
    }
}

// The entrywise operations below apply the same operation to the equal entries (i, j) and
// (j, i), so they keep them equal.

impl Add for &SymmetricIntervalMatrix {
    type Output = SymmetricIntervalMatrix;

    /// Entrywise sum.
    ///
    /// # Panics
    /// If the dimensions differ.
    fn add(self, other: &SymmetricIntervalMatrix) -> SymmetricIntervalMatrix {
        SymmetricIntervalMatrix(&self.0 + &other.0)
    }
}

impl Mul<f64> for &SymmetricIntervalMatrix {
    type Output = SymmetricIntervalMatrix;

    /// Every entry times the point scalar `s`.
    fn mul(self, s: f64) -> SymmetricIntervalMatrix {
        SymmetricIntervalMatrix(&self.0 * s)
    }
}

impl Neg for &SymmetricIntervalMatrix {
    type Output = SymmetricIntervalMatrix;

    /// −𝐀, exact.
    fn neg(self) -> SymmetricIntervalMatrix {
        SymmetricIntervalMatrix(self.0.map(|x| -x))
    }
}
