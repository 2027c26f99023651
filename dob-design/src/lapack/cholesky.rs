//! `?potrf` and `?potrs`: the Cholesky factor of a symmetric positive definite matrix, and
//! solves with it.
//!
//! Written out (LAPACK's unblocked `?potf2` order) rather than through nalgebra's `Cholesky`,
//! which does not say which leading minor fails: `?potrf`'s INFO does.

use std::cmp::Ordering;

use super::*;

/// Checks `?potrf`'s arguments: the triangle, N and LDA, or the negative INFO.
fn check_potrf(uplo: c_char, n: c_int, lda: c_int) -> Result<(Triangle, usize, usize), c_int> {
    let triangle = Triangle::parse(uplo).ok_or(-1)?;
    let n = dimension(n, 2)?;
    Ok((triangle, n, leading(lda, n, 4)?))
}

/// Factors the symmetric matrix whose `triangle` is stored in `a` in place, A = L·Lᵀ, L in
/// the lower triangle or U = Lᵀ in the upper; nothing outside `triangle` is read or written.
/// Returns INFO: 0, or k when the leading minor of order k is not positive definite (then
/// A(k, k) holds the failed pivot, the columns before k are factored, as in LAPACK).
fn potrf<T: Real>(triangle: Triangle, n: usize, mut a: MatMut<T>) -> c_int {
    let at = |i, j| triangle.stored(i, j);
    for j in 0..n {
        let mut pivot = a[at(j, j)];
        for k in 0..j {
            let l = a[at(j, k)];
            pivot -= l * l;
        }
        // Not positive, or NaN (LAPACK's test).
        if pivot.partial_cmp(&T::zero()) != Some(Ordering::Greater) {
            a[at(j, j)] = pivot;
            return j as c_int + 1;
        }
        let pivot = pivot.sqrt();
        a[at(j, j)] = pivot;
        for i in j + 1..n {
            let mut x = a[at(i, j)];
            for k in 0..j {
                x -= a[at(i, k)] * a[at(j, k)];
            }
            a[at(i, j)] = x / pivot;
        }
    }
    0
}

/// Checks `?potrs`'s arguments: the triangle, N, NRHS, LDA and LDB, or the negative INFO.
fn check_potrs(
    uplo: c_char,
    n: c_int,
    nrhs: c_int,
    lda: c_int,
    ldb: c_int,
) -> Result<(Triangle, usize, usize, usize, usize), c_int> {
    let triangle = Triangle::parse(uplo).ok_or(-1)?;
    let n = dimension(n, 2)?;
    let nrhs = dimension(nrhs, 3)?;
    Ok((triangle, n, nrhs, leading(lda, n, 5)?, leading(ldb, n, 7)?))
}

/// Solves L·Lᵀ·X = B for each of the `nrhs` columns of `b` in place, L the factor `?potrf`
/// left in `triangle` of `a`.
fn potrs<T: Real>(triangle: Triangle, n: usize, nrhs: usize, a: Mat<T>, mut b: MatMut<T>) {
    let l = |i, j| a[triangle.stored(i, j)];
    for c in 0..nrhs {
        for i in 0..n {
            let mut x = b[(i, c)];
            for k in 0..i {
                x -= l(i, k) * b[(k, c)];
            }
            b[(i, c)] = x / l(i, i);
        }
        for i in (0..n).rev() {
            let mut x = b[(i, c)];
            for k in i + 1..n {
                x -= l(k, i) * b[(k, c)];
            }
            b[(i, c)] = x / l(i, i);
        }
    }
}

export! {
    /// `?potrf`: the Cholesky factorisation A = UᵀU (UPLO = 'U') or L·Lᵀ (UPLO = 'L') in
    /// place; INFO = k > 0 when the leading minor of order k is not positive definite.
    fn dpotrf_, spotrf_(
        uplo: *const c_char,
        n: *const c_int,
        a: *mut Scalar,
        lda: *const c_int,
        info: *mut c_int,
    ) {
        // SAFETY: LAPACK passes every scalar argument by reference to a valid value.
        let (uplo, n, lda) = unsafe { (value(uplo), value(n), value(lda)) };
        let code = match checked(NAME, check_potrf(uplo, n, lda)) {
            Err(code) => code,
            Ok((triangle, n, lda)) => {
                // SAFETY: A is LDA×N with LDA ≥ max(1, N) checked (LAPACK's contract).
                let a = unsafe {
                    matrix_mut(a, (n, n), lda)
                };
                potrf(triangle, n, a)
            }
        };
        // SAFETY: INFO is an integer the caller owns.
        unsafe { set_info(info, code) };
    }
}

export! {
    /// `?potrs`: solves A·X = B with the factor `?potrf` left in A's UPLO triangle, B (N×NRHS)
    /// overwritten with X.
    fn dpotrs_, spotrs_(
        uplo: *const c_char,
        n: *const c_int,
        nrhs: *const c_int,
        a: *const Scalar,
        lda: *const c_int,
        b: *mut Scalar,
        ldb: *const c_int,
        info: *mut c_int,
    ) {
        // SAFETY: LAPACK passes every scalar argument by reference to a valid value.
        let (uplo, n, nrhs, lda, ldb) =
            unsafe { (value(uplo), value(n), value(nrhs), value(lda), value(ldb)) };
        let code = match checked(NAME, check_potrs(uplo, n, nrhs, lda, ldb)) {
            Err(code) => code,
            Ok((triangle, n, nrhs, lda, ldb)) => {
                // SAFETY: A is LDA×N and B is LDB×NRHS, LDA, LDB ≥ max(1, N) checked
                // (LAPACK's contract); A is only read.
                let (a, b) = unsafe {
                    (
                        matrix(a, (n, n), lda),
                        matrix_mut(b, (n, nrhs), ldb),
                    )
                };
                potrs(triangle, n, nrhs, a, b);
                0
            }
        };
        // SAFETY: INFO is an integer the caller owns.
        unsafe { set_info(info, code) };
    }
}
