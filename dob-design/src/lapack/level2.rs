//! `?gemv` and `?symv`: y := α·A·x + β·y for a general and a symmetric matrix.

use super::*;

/// y := α·M·x + β·y for the `rows`×`cols` matrix M given by `entry`, x and y BLAS vectors
/// (increments `incx`, `incy`), with BLAS's quick return: nothing is done when M is empty or
/// α = 0 and β = 1; for α = 0 neither M nor x is read, for β = 0 y is not.
fn mul_add<T: Real>(
    rows: usize,
    cols: usize,
    entry: impl Fn(usize, usize) -> T,
    alpha: T,
    x: &[T],
    incx: isize,
    beta: T,
    y: &mut [T],
    incy: isize,
) {
    if rows == 0 || cols == 0 || (alpha == T::zero() && beta == T::one()) {
        return;
    }
    for i in 0..rows {
        let yi = &mut y[strided(i, rows, incy)];
        *yi = scaled(beta, *yi);
        if alpha != T::zero() {
            let mut sum = T::zero();
            for j in 0..cols {
                sum += entry(i, j) * x[strided(j, cols, incx)];
            }
            *yi += alpha * sum;
        }
    }
}

/// Checks `?gemv`'s arguments: transposed, M, N, LDA, INCX, INCY, or the negative INFO.
fn check_gemv(
    trans: c_char,
    m: c_int,
    n: c_int,
    lda: c_int,
    incx: c_int,
    incy: c_int,
) -> Result<(bool, usize, usize, usize, isize, isize), c_int> {
    let transposed = parse_trans(trans).ok_or(-1)?;
    let m = dimension(m, 2)?;
    let n = dimension(n, 3)?;
    let lda = leading(lda, m, 6)?;
    Ok((
        transposed,
        m,
        n,
        lda,
        increment(incx, 8)?,
        increment(incy, 11)?,
    ))
}

/// Checks `?symv`'s arguments: the triangle, N, LDA, INCX, INCY, or the negative INFO.
fn check_symv(
    uplo: c_char,
    n: c_int,
    lda: c_int,
    incx: c_int,
    incy: c_int,
) -> Result<(Triangle, usize, usize, isize, isize), c_int> {
    let triangle = Triangle::parse(uplo).ok_or(-1)?;
    let n = dimension(n, 2)?;
    let lda = leading(lda, n, 5)?;
    Ok((triangle, n, lda, increment(incx, 7)?, increment(incy, 10)?))
}

export! {
    /// `?gemv`: y := α·A·x + β·y (TRANS = 'N') or α·Aᵀ·x + β·y ('T' or 'C'), A M×N.
    fn dgemv_, sgemv_(
        trans: *const c_char,
        m: *const c_int,
        n: *const c_int,
        alpha: *const Scalar,
        a: *const Scalar,
        lda: *const c_int,
        x: *const Scalar,
        incx: *const c_int,
        beta: *const Scalar,
        y: *mut Scalar,
        incy: *const c_int,
    ) {
        // SAFETY: BLAS passes every scalar argument by reference to a valid value.
        let (args, alpha, beta) = unsafe {
            let args = check_gemv(
                value(trans),
                value(m),
                value(n),
                value(lda),
                value(incx),
                value(incy),
            );
            (args, value(alpha), value(beta))
        };
        let Ok((transposed, m, n, lda, incx, incy)) = checked(NAME, args) else {
            return;
        };
        let (rows, cols) = if transposed { (n, m) } else { (m, n) };
        // SAFETY: A is LDA×N with LDA ≥ max(1, M) checked, x holds 1 + (cols − 1)·|INCX|
        // elements and y 1 + (rows − 1)·|INCY| (BLAS's contract); only y is written.
        let (a, x, y) = unsafe {
            (
                matrix(a, (m, n), lda),
                array(x, vector_span(cols, incx)),
                array_mut(y, vector_span(rows, incy)),
            )
        };
        let entry = |i, j| a.op(transposed, i, j);
        mul_add(rows, cols, entry, alpha, x, incx, beta, y, incy);
    }
}

export! {
    /// `?symv`: y := α·A·x + β·y for the N×N symmetric A, of which only the UPLO triangle
    /// is read.
    fn dsymv_, ssymv_(
        uplo: *const c_char,
        n: *const c_int,
        alpha: *const Scalar,
        a: *const Scalar,
        lda: *const c_int,
        x: *const Scalar,
        incx: *const c_int,
        beta: *const Scalar,
        y: *mut Scalar,
        incy: *const c_int,
    ) {
        // SAFETY: BLAS passes every scalar argument by reference to a valid value.
        let (args, alpha, beta) = unsafe {
            let args = check_symv(value(uplo), value(n), value(lda), value(incx), value(incy));
            (args, value(alpha), value(beta))
        };
        let Ok((triangle, n, lda, incx, incy)) = checked(NAME, args) else {
            return;
        };
        // SAFETY: A is LDA×N with LDA ≥ max(1, N) checked, x holds 1 + (N − 1)·|INCX|
        // elements and y 1 + (N − 1)·|INCY| (BLAS's contract); only y is written.
        let (a, x, y) = unsafe {
            (
                matrix(a, (n, n), lda),
                array(x, vector_span(n, incx)),
                array_mut(y, vector_span(n, incy)),
            )
        };
        let entry = |i, j| a[triangle.stored(i, j)];
        mul_add(n, n, entry, alpha, x, incx, beta, y, incy);
    }
}
