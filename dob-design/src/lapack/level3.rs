//! `?gemm`, `?syrk` and `?syr2k`: C := α·op(A)·op(B) + β·C, and the symmetric rank-k and
//! rank-2k updates of one triangle of C.

use super::*;

/// C := α·S + β·C on the `rows`×`cols` entries of C in `triangle` (all of them for `None`),
/// S(i, j) = `sum(i, j)` over the inner dimension `k`, with BLAS's quick return: nothing is
/// done when C is empty or (α = 0 or k = 0) and β = 1; for α = 0 or k = 0 S is not evaluated
/// (A and B are not read), for β = 0 C is not read.
fn update<T: Real>(
    rows: usize,
    cols: usize,
    triangle: Option<Triangle>,
    k: usize,
    alpha: T,
    beta: T,
    mut c: MatMut<T>,
    sum: impl Fn(usize, usize) -> T,
) {
    let product = alpha != T::zero() && k > 0;
    if rows == 0 || cols == 0 || (!product && beta == T::one()) {
        return;
    }
    for j in 0..cols {
        for i in 0..rows {
            if triangle.map_or(true, |t| t.holds(i, j)) {
                let cij = scaled(beta, c[(i, j)]);
                c[(i, j)] = if product {
                    cij + alpha * sum(i, j)
                } else {
                    cij
                };
            }
        }
    }
}

/// Σ_{l < k} term(l), summed in order.
fn sum<T: Real>(k: usize, term: impl Fn(usize) -> T) -> T {
    (0..k).fold(T::zero(), |s, l| s + term(l))
}

/// The checked arguments of a `?gemm` call: whether op(A), op(B) transpose, the dimensions
/// and the leading dimensions.
struct Gemm {
    ta: bool,
    tb: bool,
    m: usize,
    n: usize,
    k: usize,
    lda: usize,
    ldb: usize,
    ldc: usize,
}

/// Checks `?gemm`'s arguments in BLAS's order; `Err` is the negative INFO.
fn check_gemm(
    transa: c_char,
    transb: c_char,
    m: c_int,
    n: c_int,
    k: c_int,
    lda: c_int,
    ldb: c_int,
    ldc: c_int,
) -> Result<Gemm, c_int> {
    let ta = parse_trans(transa).ok_or(-1)?;
    let tb = parse_trans(transb).ok_or(-2)?;
    let m = dimension(m, 3)?;
    let n = dimension(n, 4)?;
    let k = dimension(k, 5)?;
    let lda = leading(lda, if ta { k } else { m }, 8)?;
    let ldb = leading(ldb, if tb { n } else { k }, 10)?;
    let ldc = leading(ldc, m, 13)?;
    Ok(Gemm {
        ta,
        tb,
        m,
        n,
        k,
        lda,
        ldb,
        ldc,
    })
}

/// Checks the arguments `?syrk` and `?syr2k` share: the triangle, op(A) transposed, N, K and
/// LDA (argument 7), or the negative INFO.
fn check_rank(
    uplo: c_char,
    trans: c_char,
    n: c_int,
    k: c_int,
    lda: c_int,
) -> Result<(Triangle, bool, usize, usize, usize), c_int> {
    let triangle = Triangle::parse(uplo).ok_or(-1)?;
    let transposed = parse_trans(trans).ok_or(-2)?;
    let n = dimension(n, 3)?;
    let k = dimension(k, 4)?;
    let lda = leading(lda, if transposed { k } else { n }, 7)?;
    Ok((triangle, transposed, n, k, lda))
}

export! {
    /// `?gemm`: C := α·op(A)·op(B) + β·C, op(A) M×K, op(B) K×N, op(X) = X (TRANS = 'N') or Xᵀ
    /// ('T' or 'C').
    fn dgemm_, sgemm_(
        transa: *const c_char,
        transb: *const c_char,
        m: *const c_int,
        n: *const c_int,
        k: *const c_int,
        alpha: *const Scalar,
        a: *const Scalar,
        lda: *const c_int,
        b: *const Scalar,
        ldb: *const c_int,
        beta: *const Scalar,
        c: *mut Scalar,
        ldc: *const c_int,
    ) {
        // SAFETY: BLAS passes every scalar argument by reference to a valid value.
        let (args, alpha, beta) = unsafe {
            let args = check_gemm(
                value(transa),
                value(transb),
                value(m),
                value(n),
                value(k),
                value(lda),
                value(ldb),
                value(ldc),
            );
            (args, value(alpha), value(beta))
        };
        let Ok(Gemm {
            ta,
            tb,
            m,
            n,
            k,
            lda,
            ldb,
            ldc,
        }) = checked(NAME, args)
        else {
            return;
        };
        // SAFETY: A is LDA×K (op(A) = A) or LDA×M, B is LDB×N or LDB×K, C is LDC×N, each
        // leading dimension checked against its rows (BLAS's contract); only C is written.
        let (a, b, c) = unsafe {
            (
                matrix(a, stored_shape(ta, m, k), lda),
                matrix(b, stored_shape(tb, k, n), ldb),
                matrix_mut(c, (m, n), ldc),
            )
        };
        update(m, n, None, k, alpha, beta, c, |i, j| {
            sum(k, |l| a.op(ta, i, l) * b.op(tb, l, j))
        });
    }
}

export! {
    /// `?syrk`: C := α·A·Aᵀ + β·C (TRANS = 'N', A N×K) or α·Aᵀ·A + β·C ('T' or 'C', A K×N)
    /// on the UPLO triangle of the N×N C only.
    fn dsyrk_, ssyrk_(
        uplo: *const c_char,
        trans: *const c_char,
        n: *const c_int,
        k: *const c_int,
        alpha: *const Scalar,
        a: *const Scalar,
        lda: *const c_int,
        beta: *const Scalar,
        c: *mut Scalar,
        ldc: *const c_int,
    ) {
        // SAFETY: BLAS passes every scalar argument by reference to a valid value.
        let (args, ldc, alpha, beta) = unsafe {
            let args = check_rank(value(uplo), value(trans), value(n), value(k), value(lda));
            (args, value(ldc), value(alpha), value(beta))
        };
        let args = args.and_then(|(triangle, t, n, k, lda)| {
            Ok((triangle, t, n, k, lda, leading(ldc, n, 10)?))
        });
        let Ok((triangle, t, n, k, lda, ldc)) = checked(NAME, args) else {
            return;
        };
        // SAFETY: A is LDA×K (TRANS = 'N') or LDA×N, C is LDC×N, each leading dimension
        // checked (BLAS's contract); only C is written.
        let (a, c) = unsafe {
            (
                matrix(a, stored_shape(t, n, k), lda),
                matrix_mut(c, (n, n), ldc),
            )
        };
        update(n, n, Some(triangle), k, alpha, beta, c, |i, j| {
            sum(k, |l| a.op(t, i, l) * a.op(t, j, l))
        });
    }
}

export! {
    /// `?syr2k`: C := α·(A·Bᵀ + B·Aᵀ) + β·C (TRANS = 'N', A and B N×K) or α·(Aᵀ·B + Bᵀ·A)
    /// + β·C ('T' or 'C', A and B K×N) on the UPLO triangle of the N×N C only.
    fn dsyr2k_, ssyr2k_(
        uplo: *const c_char,
        trans: *const c_char,
        n: *const c_int,
        k: *const c_int,
        alpha: *const Scalar,
        a: *const Scalar,
        lda: *const c_int,
        b: *const Scalar,
        ldb: *const c_int,
        beta: *const Scalar,
        c: *mut Scalar,
        ldc: *const c_int,
    ) {
        // SAFETY: BLAS passes every scalar argument by reference to a valid value.
        let (args, ldb, ldc, alpha, beta) = unsafe {
            let args = check_rank(value(uplo), value(trans), value(n), value(k), value(lda));
            (args, value(ldb), value(ldc), value(alpha), value(beta))
        };
        let args = args.and_then(|(triangle, t, n, k, lda)| {
            let ldb = leading(ldb, if t { k } else { n }, 9)?;
            Ok((triangle, t, n, k, lda, ldb, leading(ldc, n, 12)?))
        });
        let Ok((triangle, t, n, k, lda, ldb, ldc)) = checked(NAME, args) else {
            return;
        };
        // SAFETY: A is LDA×K (TRANS = 'N') or LDA×N, B is LDB×K or LDB×N, C is LDC×N, each
        // leading dimension checked (BLAS's contract); only C is written.
        let (a, b, c) = unsafe {
            (
                matrix(a, stored_shape(t, n, k), lda),
                matrix(b, stored_shape(t, n, k), ldb),
                matrix_mut(c, (n, n), ldc),
            )
        };
        update(n, n, Some(triangle), k, alpha, beta, c, |i, j| {
            sum(k, |l| a.op(t, i, l) * b.op(t, j, l) + b.op(t, i, l) * a.op(t, j, l))
        });
    }
}
