//! `?gesdd` and `?gesvd`: the singular value decomposition A = U·Σ·Vᵀ of a general matrix.
//!
//! LAPACK has two algorithms (divide and conquer, QR iteration); here both names are the same
//! routine, nalgebra's `SVD` (bidiagonalisation and implicit QR iteration), which differ from
//! either in the last bits only.

use std::cmp::Ordering;

use nalgebra::{DMatrix, SVD};

use super::*;

/// The checked arguments of a `?gesdd` or `?gesvd` call.
struct Svd {
    m: usize,
    n: usize,
    lda: usize,
    /// The economy-size U (m×min(m, n)) is asked for, and its leading dimension.
    u: Option<usize>,
    /// The economy-size Vᵀ (min(m, n)×n) is asked for, and its leading dimension.
    vt: Option<usize>,
    query: bool,
}

/// A `job` option: 'S' (the min(m, n) singular vectors) or 'N' (none). 'A' (all m, or n) and
/// 'O' (overwrite A), which Clarabel does not use, are not implemented.
fn job(c: c_char) -> Option<bool> {
    match option(c) {
        b'S' => Some(true),
        b'N' => Some(false),
        _ => None,
    }
}

/// Checks the arguments in LAPACK's order; `Err` is the negative INFO. `shift` is 0 for
/// `?gesdd` (one job argument, M is argument 2) and 1 for `?gesvd` (two, M is argument 3).
fn check(
    want_u: bool,
    want_vt: bool,
    m: c_int,
    n: c_int,
    lda: c_int,
    ldu: c_int,
    ldvt: c_int,
    lwork: c_int,
    shift: c_int,
) -> Result<Svd, c_int> {
    let m = dimension(m, 2 + shift)?;
    let n = dimension(n, 3 + shift)?;
    let lda = leading(lda, m, 5 + shift)?;
    let ldu = leading(ldu, if want_u { m } else { 1 }, 8 + shift)?;
    let ldvt = leading(ldvt, if want_vt { m.min(n) } else { 1 }, 10 + shift)?;
    let query = lwork == -1;
    if !query && lwork < 1 {
        return Err(-(12 + shift));
    }
    Ok(Svd {
        m,
        n,
        lda,
        u: want_u.then_some(ldu),
        vt: want_vt.then_some(ldvt),
        query,
    })
}

/// The singular values of the m×n matrix `a`, descending, into `s`, and the corresponding
/// min(m, n) left singular vectors into U's columns and right ones into Vᵀ's rows, when asked.
/// Returns INFO: 0, or 1 when `a` holds a non-finite entry or the QR iteration does not
/// converge in 6·min(m, n)² sweeps (LAPACK's `?bdsqr` limit).
fn svd<T: Real>(
    m: usize,
    n: usize,
    a: Mat<T>,
    s: &mut [T],
    u: Option<MatMut<T>>,
    vt: Option<MatMut<T>>,
) -> c_int {
    let k = m.min(n);
    if k == 0 {
        return 0;
    }
    let full = DMatrix::from_fn(m, n, |i, j| a[(i, j)]);
    if !full.iter().all(|x| x.is_finite()) {
        return 1;
    }
    let Some(svd) = SVD::try_new_unordered(
        full,
        u.is_some(),
        vt.is_some(),
        T::default_epsilon(),
        6 * k * k,
    ) else {
        return 1;
    };
    let values = &svd.singular_values;
    let mut order: Vec<usize> = (0..k).collect();
    // Finite, as the matrix is: the order is total.
    order.sort_by(|&i, &j| values[j].partial_cmp(&values[i]).unwrap_or(Ordering::Equal));
    for (c, &i) in order.iter().enumerate() {
        s[c] = values[i];
    }
    if let (Some(mut u), Some(left)) = (u, &svd.u) {
        for (c, &i) in order.iter().enumerate() {
            for r in 0..m {
                u[(r, c)] = left[(r, i)];
            }
        }
    }
    if let (Some(mut vt), Some(right)) = (vt, &svd.v_t) {
        for (r, &i) in order.iter().enumerate() {
            for c in 0..n {
                vt[(r, c)] = right[(i, c)];
            }
        }
    }
    0
}

/// Runs a checked `?gesdd`/`?gesvd` call: WORK(1) = 1 (the workspace needed), then, unless it
/// is a query, the decomposition. Returns INFO.
///
/// # Safety
///
/// The arrays are as LAPACK documents for the checked `args`: A is LDA×N, S holds
/// min(M, N), U is LDU×min(M, N) when asked for, VT is LDVT×N when asked for, WORK holds at
/// least one element.
unsafe fn run<T: Real>(
    args: Svd,
    a: *const T,
    s: *mut T,
    u: *mut T,
    vt: *mut T,
    work: *mut T,
) -> c_int {
    // SAFETY: WORK holds at least one element, where even a workspace query returns its
    // answer (LWORK ≥ 1 checked, or −1 for a query).
    unsafe { array_mut(work, 1)[0] = T::one() };
    if args.query {
        return 0;
    }
    let (m, n) = (args.m, args.n);
    let k = m.min(n);
    // SAFETY: the array sizes of this function's contract; A is only read.
    unsafe {
        let a = matrix(a, (m, n), args.lda);
        let s = array_mut(s, k);
        let u = args.u.map(|ld| matrix_mut(u, (m, k), ld));
        let vt = args.vt.map(|ld| matrix_mut(vt, (k, n), ld));
        svd(m, n, a, s, u, vt)
    }
}

export! {
    /// `?gesdd` with JOBZ = 'S' (or 'N'): the singular values of the M×N matrix A,
    /// descending, into S, and U (M×min(M, N)) and Vᵀ (min(M, N)×N). JOBZ 'A' and 'O', which
    /// Clarabel does not use, are rejected with INFO = −1. A is left as it was (LAPACK:
    /// destroyed); IWORK is not used; WORK(1) returns 1, the workspace needed.
    fn dgesdd_, sgesdd_(
        jobz: *const c_char,
        m: *const c_int,
        n: *const c_int,
        a: *mut Scalar,
        lda: *const c_int,
        s: *mut Scalar,
        u: *mut Scalar,
        ldu: *const c_int,
        vt: *mut Scalar,
        ldvt: *const c_int,
        work: *mut Scalar,
        lwork: *const c_int,
        iwork: *mut c_int,
        info: *mut c_int,
    ) {
        let _ = iwork;
        // SAFETY: LAPACK passes every scalar argument by reference to a valid value.
        let args = unsafe {
            job(value(jobz)).ok_or(-1).and_then(|wanted| {
                check(
                    wanted,
                    wanted,
                    value(m),
                    value(n),
                    value(lda),
                    value(ldu),
                    value(ldvt),
                    value(lwork),
                    0,
                )
            })
        };
        let code = match checked(NAME, args) {
            Err(code) => code,
            // SAFETY: the arrays of the checked arguments, LAPACK's contract.
            Ok(args) => unsafe { run(args, a, s, u, vt, work) },
        };
        // SAFETY: INFO is an integer the caller owns.
        unsafe { set_info(info, code) };
    }
}

export! {
    /// `?gesvd` with JOBU, JOBVT each 'S' (or 'N'): as `?gesdd`. 'A' and 'O', which Clarabel
    /// does not use, are rejected with INFO = −1 (JOBU) or −2 (JOBVT).
    fn dgesvd_, sgesvd_(
        jobu: *const c_char,
        jobvt: *const c_char,
        m: *const c_int,
        n: *const c_int,
        a: *mut Scalar,
        lda: *const c_int,
        s: *mut Scalar,
        u: *mut Scalar,
        ldu: *const c_int,
        vt: *mut Scalar,
        ldvt: *const c_int,
        work: *mut Scalar,
        lwork: *const c_int,
        info: *mut c_int,
    ) {
        // SAFETY: LAPACK passes every scalar argument by reference to a valid value.
        let args = unsafe {
            let jobs = job(value(jobu))
                .ok_or(-1)
                .and_then(|u| Ok((u, job(value(jobvt)).ok_or(-2)?)));
            jobs.and_then(|(want_u, want_vt)| {
                check(
                    want_u,
                    want_vt,
                    value(m),
                    value(n),
                    value(lda),
                    value(ldu),
                    value(ldvt),
                    value(lwork),
                    1,
                )
            })
        };
        let code = match checked(NAME, args) {
            Err(code) => code,
            // SAFETY: the arrays of the checked arguments, LAPACK's contract.
            Ok(args) => unsafe { run(args, a, s, u, vt, work) },
        };
        // SAFETY: INFO is an integer the caller owns.
        unsafe { set_info(info, code) };
    }
}
