//! `?syevr`: every eigenvalue, and optionally the eigenvectors, of a symmetric matrix.

use std::cmp::Ordering;

use nalgebra::{DMatrix, SymmetricEigen};

use super::*;

/// The checked arguments of a `?syevr` call.
struct Syevr {
    vectors: bool,
    triangle: Triangle,
    n: usize,
    lda: usize,
    ldz: usize,
    query: bool,
}

/// Checks the arguments in LAPACK's order; `Err` is the negative INFO. Only range 'A' is
/// implemented ('V' and 'I' are illegal here, INFO = −2).
fn check(
    jobz: c_char,
    range: c_char,
    uplo: c_char,
    n: c_int,
    lda: c_int,
    ldz: c_int,
    lwork: c_int,
    liwork: c_int,
) -> Result<Syevr, c_int> {
    let vectors = match option(jobz) {
        b'V' => true,
        b'N' => false,
        _ => return Err(-1),
    };
    if option(range) != b'A' {
        return Err(-2);
    }
    let triangle = Triangle::parse(uplo).ok_or(-3)?;
    let n = dimension(n, 4)?;
    let lda = leading(lda, n, 6)?;
    let ldz = leading(ldz, if vectors { n } else { 1 }, 15)?;
    let query = lwork == -1 || liwork == -1;
    if !query && lwork < 1 {
        return Err(-18);
    }
    if !query && liwork < 1 {
        return Err(-20);
    }
    Ok(Syevr {
        vectors,
        triangle,
        n,
        lda,
        ldz,
        query,
    })
}

/// The eigenvalues of the symmetric matrix whose `triangle` is stored in `a`, ascending, into
/// `w`, and with `vectors` the orthonormal eigenvectors into the columns of Z and their
/// supports (first and last nonzero row, from 1) into `isuppz`. Returns INFO: 0, or 1 when the
/// matrix holds a non-finite entry or the QR iteration does not converge in 30·n sweeps
/// (LAPACK's limit).
fn syevr<T: Real>(
    triangle: Triangle,
    n: usize,
    a: Mat<T>,
    w: &mut [T],
    vectors: Option<(MatMut<T>, &mut [c_int])>,
) -> c_int {
    if n == 0 {
        return 0;
    }
    let full = DMatrix::from_fn(n, n, |i, j| a[triangle.stored(i, j)]);
    if !full.iter().all(|x| x.is_finite()) {
        return 1;
    }
    let Some(eigen) = SymmetricEigen::try_new(full, T::default_epsilon(), 30 * n) else {
        return 1;
    };
    let mut order: Vec<usize> = (0..n).collect();
    let values = &eigen.eigenvalues;
    // Finite, as the matrix is: the order is total.
    order.sort_by(|&i, &j| values[i].partial_cmp(&values[j]).unwrap_or(Ordering::Equal));
    for (k, &i) in order.iter().enumerate() {
        w[k] = values[i];
    }
    if let Some((mut z, isuppz)) = vectors {
        for (k, &i) in order.iter().enumerate() {
            let v = eigen.eigenvectors.column(i);
            for r in 0..n {
                z[(r, k)] = v[r];
            }
            let first = v.iter().position(|x| *x != T::zero()).unwrap_or(0);
            let last = v.iter().rposition(|x| *x != T::zero()).unwrap_or(0);
            isuppz[2 * k] = first as c_int + 1;
            isuppz[2 * k + 1] = last as c_int + 1;
        }
    }
    0
}

export! {
    /// `?syevr` with RANGE = 'A': every eigenvalue of the symmetric matrix A (its UPLO
    /// triangle), ascending, into W, M = N, and for JOBZ = 'V' the orthonormal eigenvectors
    /// into Z's columns. RANGE 'V' and 'I' (a window of eigenvalues), which Clarabel does not
    /// use, are rejected with INFO = −2. VL, VU, IL, IU are therefore not read, nor ABSTOL:
    /// nalgebra's QR iteration converges to its own (machine-epsilon) tolerance. A is left as
    /// it was (LAPACK: destroyed). WORK(1) and IWORK(1) return 1, the workspace needed.
    fn dsyevr_, ssyevr_(
        jobz: *const c_char,
        range: *const c_char,
        uplo: *const c_char,
        n: *const c_int,
        a: *mut Scalar,
        lda: *const c_int,
        vl: *const Scalar,
        vu: *const Scalar,
        il: *const c_int,
        iu: *const c_int,
        abstol: *const Scalar,
        m: *mut c_int,
        w: *mut Scalar,
        z: *mut Scalar,
        ldz: *const c_int,
        isuppz: *mut c_int,
        work: *mut Scalar,
        lwork: *const c_int,
        iwork: *mut c_int,
        liwork: *const c_int,
        info: *mut c_int,
    ) {
        let _ = (vl, vu, il, iu, abstol);
        // SAFETY: LAPACK passes every scalar argument by reference to a valid value.
        let args = unsafe {
            check(
                value(jobz),
                value(range),
                value(uplo),
                value(n),
                value(lda),
                value(ldz),
                value(lwork),
                value(liwork),
            )
        };
        let code = match checked(NAME, args) {
            Err(code) => code,
            Ok(args) => {
                // SAFETY: WORK and IWORK hold at least one element, where even a workspace
                // query returns its answer (LWORK, LIWORK ≥ 1 checked, or −1 for a query).
                let (work, iwork) = unsafe { (array_mut(work, 1), array_mut(iwork, 1)) };
                work[0] = 1.0;
                iwork[0] = 1;
                if args.query {
                    0
                } else {
                    let n = args.n;
                    // SAFETY: A is LDA×N with LDA ≥ max(1, N) checked, W holds N elements;
                    // for JOBZ = 'V' Z is LDZ×N with LDZ ≥ max(1, N) checked and ISUPPZ
                    // holds 2·N (LAPACK's contract; neither is referenced for JOBZ = 'N');
                    // M is an integer the caller owns.
                    unsafe {
                        let a = matrix(a, (n, n), args.lda);
                        let w = array_mut(w, n);
                        let vectors = args.vectors.then(|| {
                            let z = matrix_mut(z, (n, n), args.ldz);
                            (z, array_mut(isuppz, 2 * n))
                        });
                        *m = n as c_int;
                        syevr(args.triangle, n, a, w, vectors)
                    }
                }
            }
        };
        // SAFETY: INFO is an integer the caller owns.
        unsafe { set_info(info, code) };
    }
}
