//! How a symmetric n×n gain matrix (Λ, K1 or L of controller.md §6 and §6b) is parametrised
//! by the scalar variables of a semidefinite program: architecture.md's `--gain-form`.
//!
//! The conditions of §6 and §6b are affine in the gains, so a gain matrix enters an LMI as
//! X = Σ_k x_k B_k with constant symmetric basis matrices B_k:
//!
//! ```text
//! Scalar    X = x₀ I                                     1 variable
//! Diagonal  X = Σ_i x_i E_ii                             n variables
//! Full      X = Σ_{i≤j} x_ij B_ij,  B_ii = E_ii,         n(n+1)/2 variables,
//!           B_ij = E_ij + E_ji (i < j)                   upper triangle column by column
//! ```
//!
//! so x_ij is the entry X_ij itself. §5's paper-style certificate needs K1 = k1·I (`Scalar`);
//! §6 and §6b allow `Diagonal` and `Full`.

use nalgebra::DMatrix;

/// How a symmetric n×n matrix is parametrised (architecture.md's `--gain-form`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GainForm {
    /// x·I: one variable.
    Scalar,
    /// diag(x₁, …, x_n): n variables.
    Diagonal,
    /// Every symmetric matrix: n(n+1)/2 variables.
    Full,
}

impl GainForm {
    /// The name in records and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            GainForm::Scalar => "scalar",
            GainForm::Diagonal => "diagonal",
            GainForm::Full => "full",
        }
    }

    /// The number of scalar variables of an n×n matrix of this form: 1, n or n(n+1)/2.
    pub fn count(self, n: usize) -> usize {
        match self {
            GainForm::Scalar => 1,
            GainForm::Diagonal => n,
            GainForm::Full => n * (n + 1) / 2,
        }
    }
}

impl std::fmt::Display for GainForm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A symmetric n×n matrix variable of an SDP: the `count()` consecutive scalar variables
/// `offset..offset + count()`, read as X = Σ_k x_{offset+k} `basis(k)` (module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MatrixVariable {
    form: GainForm,
    n: usize,
    offset: usize,
}

impl MatrixVariable {
    /// An n×n matrix of `form` whose first scalar variable has index `offset`.
    pub fn new(form: GainForm, n: usize, offset: usize) -> Self {
        MatrixVariable { form, n, offset }
    }

    pub fn form(&self) -> GainForm {
        self.form
    }

    /// The size n of the matrix.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The index of its first scalar variable.
    pub fn offset(&self) -> usize {
        self.offset
    }

    /// The number of scalar variables it occupies.
    pub fn count(&self) -> usize {
        self.form.count(self.n)
    }

    /// The index just past its last scalar variable: the offset of the next variable.
    pub fn end(&self) -> usize {
        self.offset + self.count()
    }

    /// The symmetric basis matrix B_k of its k-th scalar variable (module doc).
    ///
    /// # Panics
    /// If `k >= self.count()`.
    pub fn basis(&self, k: usize) -> DMatrix<f64> {
        assert!(
            k < self.count(),
            "basis {k} of a matrix variable with {} scalars",
            self.count()
        );
        match self.form {
            GainForm::Scalar => DMatrix::identity(self.n, self.n),
            GainForm::Diagonal => unit(self.n, k, k),
            GainForm::Full => {
                let (i, j) = upper_triangle_entry(k);
                if i == j {
                    unit(self.n, i, i)
                } else {
                    unit(self.n, i, j) + unit(self.n, j, i)
                }
            }
        }
    }

    /// (index of the scalar variable, its basis matrix) for each of its scalars in order: the
    /// terms Σ_k x_k B_k of X in an LMI.
    pub fn coefficients(&self) -> impl Iterator<Item = (usize, DMatrix<f64>)> + '_ {
        (0..self.count()).map(move |k| (self.offset + k, self.basis(k)))
    }

    /// X = Σ_k x_{offset+k} B_k for a vector `x` of all the SDP's variables.
    ///
    /// # Panics
    /// If `x.len() < self.end()`.
    pub fn value(&self, x: &[f64]) -> DMatrix<f64> {
        let scalars = &x[self.offset..self.end()];
        let mut value = DMatrix::zeros(self.n, self.n);
        for (k, &xk) in scalars.iter().enumerate() {
            value += self.basis(k) * xk;
        }
        value
    }
}

/// The (row, column) of the k-th entry of an upper triangle taken column by column:
/// (0,0), (0,1), (1,1), (0,2), … Column j starts at k = j(j+1)/2.
fn upper_triangle_entry(k: usize) -> (usize, usize) {
    let mut j = 0;
    while (j + 1) * (j + 2) / 2 <= k {
        j += 1;
    }
    (k - j * (j + 1) / 2, j)
}

/// E_ij: the n×n matrix with a single one at (i, j).
fn unit(n: usize, i: usize, j: usize) -> DMatrix<f64> {
    let mut e = DMatrix::zeros(n, n);
    e[(i, j)] = 1.0;
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    const FORMS: [GainForm; 3] = [GainForm::Scalar, GainForm::Diagonal, GainForm::Full];

    /// The basis matrices of a variable, each flattened to a column.
    fn stacked_bases(var: &MatrixVariable) -> DMatrix<f64> {
        let bases: Vec<_> = (0..var.count()).map(|k| var.basis(k)).collect();
        DMatrix::from_fn(var.n() * var.n(), var.count(), |r, k| {
            bases[k].as_slice()[r]
        })
    }

    #[test]
    fn the_bases_are_symmetric_independent_and_span_the_form() {
        for n in 1..=5 {
            for form in FORMS {
                let var = MatrixVariable::new(form, n, 0);
                for k in 0..var.count() {
                    let b = var.basis(k);
                    assert_eq!(b, b.transpose(), "{form:?} n={n} basis {k}");
                    match form {
                        GainForm::Scalar => assert_eq!(b, DMatrix::identity(n, n)),
                        GainForm::Diagonal => assert_eq!(b, DMatrix::from_diagonal(&b.diagonal())),
                        GainForm::Full => {}
                    }
                }
                // The space of Scalar (multiples of I), Diagonal and symmetric matrices has
                // dimension 1, n and n(n+1)/2; independent bases of that many span it.
                let dimension = match form {
                    GainForm::Scalar => 1,
                    GainForm::Diagonal => n,
                    GainForm::Full => n * (n + 1) / 2,
                };
                assert_eq!(var.count(), dimension, "{form:?} n={n}");
                assert_eq!(stacked_bases(&var).rank(1e-12), dimension, "{form:?} n={n}");
            }
        }
    }

    #[test]
    fn a_full_variable_holds_the_entries_of_a_symmetric_matrix() {
        // x for X = [[1, 2, 4], [2, 3, 5], [4, 5, 6]] in the column-by-column upper-triangle
        // order (0,0), (0,1), (1,1), (0,2), (1,2), (2,2), after two other variables.
        let var = MatrixVariable::new(GainForm::Full, 3, 2);
        let x = [-7.0, -8.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, -9.0];
        let expected =
            DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 4.0, 2.0, 3.0, 5.0, 4.0, 5.0, 6.0]);
        assert_eq!(var.value(&x), expected);
        assert_eq!(var.end(), 8);
    }

    #[test]
    fn scalar_and_diagonal_values_read_their_own_scalars_only() {
        let x = [9.0, 1.5, -2.0, 0.25, 9.0];
        let scalar = MatrixVariable::new(GainForm::Scalar, 3, 1);
        assert_eq!(scalar.value(&x), DMatrix::identity(3, 3) * 1.5);
        let diagonal = MatrixVariable::new(GainForm::Diagonal, 3, 1);
        assert_eq!(
            diagonal.value(&x),
            DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.5, -2.0, 0.25]))
        );
    }

    #[test]
    fn coefficients_pair_each_global_index_with_its_basis() {
        let var = MatrixVariable::new(GainForm::Full, 4, 3);
        let indices: Vec<usize> = var.coefficients().map(|(k, _)| k).collect();
        assert_eq!(indices, (3..13).collect::<Vec<_>>());
        // The upper-triangle positions are covered once each: the bases sum to the all-ones
        // matrix.
        let sum = var
            .coefficients()
            .fold(DMatrix::zeros(4, 4), |sum, (_, b)| sum + b);
        assert_eq!(sum, DMatrix::from_element(4, 4, 1.0));
    }
}
