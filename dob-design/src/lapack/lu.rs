//! `?gesv`: solves A·X = B by the LU factorisation with partial pivoting, P·A = L·U.
//!
//! Written out (LAPACK's unblocked `?getf2` order) rather than through nalgebra's `LU`, to
//! return LAPACK's pivots and INFO and to keep going past a zero pivot as `?getrf` does.

use super::*;

/// Checks `?gesv`'s arguments: N, NRHS, LDA and LDB, or the negative INFO.
fn check(
    n: c_int,
    nrhs: c_int,
    lda: c_int,
    ldb: c_int,
) -> Result<(usize, usize, usize, usize), c_int> {
    let n = dimension(n, 1)?;
    let nrhs = dimension(nrhs, 2)?;
    Ok((n, nrhs, leading(lda, n, 4)?, leading(ldb, n, 7)?))
}

/// Factors the n×n `a` in place into the unit lower L (below the diagonal) and U, row i
/// swapped with row `ipiv[i]` (from 1) at step i, the pivot the first entry of largest
/// magnitude. Returns INFO: 0, or i when U(i, i) is exactly zero (the first such i; the
/// factorisation is completed all the same).
fn getrf<T: Real>(n: usize, a: &mut MatMut<T>, ipiv: &mut [c_int]) -> c_int {
    let mut info = 0;
    for j in 0..n {
        let mut p = j;
        for i in j + 1..n {
            if a[(i, j)].abs() > a[(p, j)].abs() {
                p = i;
            }
        }
        ipiv[j] = p as c_int + 1;
        if a[(p, j)] != T::zero() {
            if p != j {
                for c in 0..n {
                    a.data.swap(j + c * a.ld, p + c * a.ld);
                }
            }
            let pivot = a[(j, j)];
            for i in j + 1..n {
                a[(i, j)] /= pivot;
            }
        } else if info == 0 {
            info = j as c_int + 1;
        }
        for c in j + 1..n {
            let u = a[(j, c)];
            for i in j + 1..n {
                let l = a[(i, j)];
                a[(i, c)] -= l * u;
            }
        }
    }
    info
}

/// Solves A·X = B for the `nrhs` columns of `b` in place, with the factors and pivots of
/// [`getrf`].
fn getrs<T: Real>(n: usize, nrhs: usize, a: &MatMut<T>, ipiv: &[c_int], b: &mut MatMut<T>) {
    for c in 0..nrhs {
        for (i, &p) in ipiv.iter().enumerate() {
            b.data.swap(i + c * b.ld, p as usize - 1 + c * b.ld);
        }
        for i in 0..n {
            for k in 0..i {
                let l = a[(i, k)];
                let x = b[(k, c)];
                b[(i, c)] -= l * x;
            }
        }
        for i in (0..n).rev() {
            let mut x = b[(i, c)];
            for k in i + 1..n {
                x -= a[(i, k)] * b[(k, c)];
            }
            b[(i, c)] = x / a[(i, i)];
        }
    }
}

export! {
    /// `?gesv`: solves A·X = B for the N×N A and N×NRHS B, A overwritten with its LU factors
    /// (P·A = L·U, L unit lower), IPIV with the row interchanges (from 1), B with X. INFO =
    /// i > 0 when U(i, i) is exactly zero: A is singular, the factors are computed, X is not.
    fn dgesv_, sgesv_(
        n: *const c_int,
        nrhs: *const c_int,
        a: *mut Scalar,
        lda: *const c_int,
        ipiv: *mut c_int,
        b: *mut Scalar,
        ldb: *const c_int,
        info: *mut c_int,
    ) {
        // SAFETY: LAPACK passes every scalar argument by reference to a valid value.
        let (n, nrhs, lda, ldb) = unsafe { (value(n), value(nrhs), value(lda), value(ldb)) };
        let code = match checked(NAME, check(n, nrhs, lda, ldb)) {
            Err(code) => code,
            Ok((n, nrhs, lda, ldb)) => {
                // SAFETY: A is LDA×N, B is LDB×NRHS with LDA, LDB ≥ max(1, N) checked, and
                // IPIV holds N integers (LAPACK's contract).
                let (mut a, ipiv, mut b) = unsafe {
                    (
                        matrix_mut(a, (n, n), lda),
                        array_mut(ipiv, n),
                        matrix_mut(b, (n, nrhs), ldb),
                    )
                };
                let code = getrf(n, &mut a, ipiv);
                if code == 0 {
                    getrs(n, nrhs, &a, ipiv, &mut b);
                }
                code
            }
        };
        // SAFETY: INFO is an integer the caller owns.
        unsafe { set_info(info, code) };
    }
}
