//! The BLAS/LAPACK routines Clarabel's PSD cones call, through their C symbols (dob-design's
//! pure-Rust `lapack` module by default, the system OpenBLAS with the `openblas` feature),
//! against independent facts: decompositions of matrices built from known factors, the
//! eigenvalues of the 1-2-1 matrix, naive triple loops for the products, and LAPACK's
//! documented contract (leading dimensions, only the `uplo` triangle read, β = 0 not reading
//! C, workspace queries, INFO). The tests of options the pure-Rust routines reject (which
//! OpenBLAS implements) run without the `openblas` feature only.

use std::ffi::{c_char, c_int};

// Links dob-design, whose `#[no_mangle]` routines (or OpenBLAS) these symbols resolve to.
use dob_design as _;

extern "C" {
    fn dsyevr_(
        jobz: *const c_char,
        range: *const c_char,
        uplo: *const c_char,
        n: *const c_int,
        a: *mut f64,
        lda: *const c_int,
        vl: *const f64,
        vu: *const f64,
        il: *const c_int,
        iu: *const c_int,
        abstol: *const f64,
        m: *mut c_int,
        w: *mut f64,
        z: *mut f64,
        ldz: *const c_int,
        isuppz: *mut c_int,
        work: *mut f64,
        lwork: *const c_int,
        iwork: *mut c_int,
        liwork: *const c_int,
        info: *mut c_int,
    );
    fn ssyevr_(
        jobz: *const c_char,
        range: *const c_char,
        uplo: *const c_char,
        n: *const c_int,
        a: *mut f32,
        lda: *const c_int,
        vl: *const f32,
        vu: *const f32,
        il: *const c_int,
        iu: *const c_int,
        abstol: *const f32,
        m: *mut c_int,
        w: *mut f32,
        z: *mut f32,
        ldz: *const c_int,
        isuppz: *mut c_int,
        work: *mut f32,
        lwork: *const c_int,
        iwork: *mut c_int,
        liwork: *const c_int,
        info: *mut c_int,
    );
    fn dpotrf_(
        uplo: *const c_char,
        n: *const c_int,
        a: *mut f64,
        lda: *const c_int,
        info: *mut c_int,
    );
    fn spotrf_(
        uplo: *const c_char,
        n: *const c_int,
        a: *mut f32,
        lda: *const c_int,
        info: *mut c_int,
    );
    fn dpotrs_(
        uplo: *const c_char,
        n: *const c_int,
        nrhs: *const c_int,
        a: *const f64,
        lda: *const c_int,
        b: *mut f64,
        ldb: *const c_int,
        info: *mut c_int,
    );
    fn spotrs_(
        uplo: *const c_char,
        n: *const c_int,
        nrhs: *const c_int,
        a: *const f32,
        lda: *const c_int,
        b: *mut f32,
        ldb: *const c_int,
        info: *mut c_int,
    );
    fn dgesdd_(
        jobz: *const c_char,
        m: *const c_int,
        n: *const c_int,
        a: *mut f64,
        lda: *const c_int,
        s: *mut f64,
        u: *mut f64,
        ldu: *const c_int,
        vt: *mut f64,
        ldvt: *const c_int,
        work: *mut f64,
        lwork: *const c_int,
        iwork: *mut c_int,
        info: *mut c_int,
    );
    fn sgesdd_(
        jobz: *const c_char,
        m: *const c_int,
        n: *const c_int,
        a: *mut f32,
        lda: *const c_int,
        s: *mut f32,
        u: *mut f32,
        ldu: *const c_int,
        vt: *mut f32,
        ldvt: *const c_int,
        work: *mut f32,
        lwork: *const c_int,
        iwork: *mut c_int,
        info: *mut c_int,
    );
    fn dgesvd_(
        jobu: *const c_char,
        jobvt: *const c_char,
        m: *const c_int,
        n: *const c_int,
        a: *mut f64,
        lda: *const c_int,
        s: *mut f64,
        u: *mut f64,
        ldu: *const c_int,
        vt: *mut f64,
        ldvt: *const c_int,
        work: *mut f64,
        lwork: *const c_int,
        info: *mut c_int,
    );
    fn sgesvd_(
        jobu: *const c_char,
        jobvt: *const c_char,
        m: *const c_int,
        n: *const c_int,
        a: *mut f32,
        lda: *const c_int,
        s: *mut f32,
        u: *mut f32,
        ldu: *const c_int,
        vt: *mut f32,
        ldvt: *const c_int,
        work: *mut f32,
        lwork: *const c_int,
        info: *mut c_int,
    );
    fn dgesv_(
        n: *const c_int,
        nrhs: *const c_int,
        a: *mut f64,
        lda: *const c_int,
        ipiv: *mut c_int,
        b: *mut f64,
        ldb: *const c_int,
        info: *mut c_int,
    );
    fn sgesv_(
        n: *const c_int,
        nrhs: *const c_int,
        a: *mut f32,
        lda: *const c_int,
        ipiv: *mut c_int,
        b: *mut f32,
        ldb: *const c_int,
        info: *mut c_int,
    );
    fn dgemm_(
        transa: *const c_char,
        transb: *const c_char,
        m: *const c_int,
        n: *const c_int,
        k: *const c_int,
        alpha: *const f64,
        a: *const f64,
        lda: *const c_int,
        b: *const f64,
        ldb: *const c_int,
        beta: *const f64,
        c: *mut f64,
        ldc: *const c_int,
    );
    fn sgemm_(
        transa: *const c_char,
        transb: *const c_char,
        m: *const c_int,
        n: *const c_int,
        k: *const c_int,
        alpha: *const f32,
        a: *const f32,
        lda: *const c_int,
        b: *const f32,
        ldb: *const c_int,
        beta: *const f32,
        c: *mut f32,
        ldc: *const c_int,
    );
    fn dgemv_(
        trans: *const c_char,
        m: *const c_int,
        n: *const c_int,
        alpha: *const f64,
        a: *const f64,
        lda: *const c_int,
        x: *const f64,
        incx: *const c_int,
        beta: *const f64,
        y: *mut f64,
        incy: *const c_int,
    );
    fn sgemv_(
        trans: *const c_char,
        m: *const c_int,
        n: *const c_int,
        alpha: *const f32,
        a: *const f32,
        lda: *const c_int,
        x: *const f32,
        incx: *const c_int,
        beta: *const f32,
        y: *mut f32,
        incy: *const c_int,
    );
    fn dsymv_(
        uplo: *const c_char,
        n: *const c_int,
        alpha: *const f64,
        a: *const f64,
        lda: *const c_int,
        x: *const f64,
        incx: *const c_int,
        beta: *const f64,
        y: *mut f64,
        incy: *const c_int,
    );
    fn ssymv_(
        uplo: *const c_char,
        n: *const c_int,
        alpha: *const f32,
        a: *const f32,
        lda: *const c_int,
        x: *const f32,
        incx: *const c_int,
        beta: *const f32,
        y: *mut f32,
        incy: *const c_int,
    );
    fn dsyrk_(
        uplo: *const c_char,
        trans: *const c_char,
        n: *const c_int,
        k: *const c_int,
        alpha: *const f64,
        a: *const f64,
        lda: *const c_int,
        beta: *const f64,
        c: *mut f64,
        ldc: *const c_int,
    );
    fn ssyrk_(
        uplo: *const c_char,
        trans: *const c_char,
        n: *const c_int,
        k: *const c_int,
        alpha: *const f32,
        a: *const f32,
        lda: *const c_int,
        beta: *const f32,
        c: *mut f32,
        ldc: *const c_int,
    );
    fn dsyr2k_(
        uplo: *const c_char,
        trans: *const c_char,
        n: *const c_int,
        k: *const c_int,
        alpha: *const f64,
        a: *const f64,
        lda: *const c_int,
        b: *const f64,
        ldb: *const c_int,
        beta: *const f64,
        c: *mut f64,
        ldc: *const c_int,
    );
    fn ssyr2k_(
        uplo: *const c_char,
        trans: *const c_char,
        n: *const c_int,
        k: *const c_int,
        alpha: *const f32,
        a: *const f32,
        lda: *const c_int,
        b: *const f32,
        ldb: *const c_int,
        beta: *const f32,
        c: *mut f32,
        ldc: *const c_int,
    );
}

/// A character option.
fn ch(c: u8) -> c_char {
    c as c_char
}

/// A small linear congruential generator: fixed data without a crate.
struct Lcg(u64);

impl Lcg {
    /// Uniform in [−1, 1).
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// A column-major `rows`×`cols` matrix in an array with leading dimension `ld`; the padding
/// rows hold NaN, so that reading them shows.
#[derive(Clone, Debug)]
struct Mat {
    rows: usize,
    cols: usize,
    ld: usize,
    data: Vec<f64>,
}

impl Mat {
    fn from_fn(rows: usize, cols: usize, ld: usize, f: impl Fn(usize, usize) -> f64) -> Self {
        let mut data = vec![f64::NAN; ld * cols.max(1)];
        for j in 0..cols {
            for i in 0..rows {
                data[i + j * ld] = f(i, j);
            }
        }
        Self {
            rows,
            cols,
            ld,
            data,
        }
    }

    fn random(rng: &mut Lcg, rows: usize, cols: usize, ld: usize) -> Self {
        let values: Vec<f64> = (0..rows * cols).map(|_| rng.next()).collect();
        Self::from_fn(rows, cols, ld, |i, j| values[i + j * rows])
    }

    fn at(&self, i: usize, j: usize) -> f64 {
        self.data[i + j * self.ld]
    }

    fn set(&mut self, i: usize, j: usize, x: f64) {
        self.data[i + j * self.ld] = x;
    }

    fn transpose(&self) -> Self {
        Self::from_fn(self.cols, self.rows, self.cols, |i, j| self.at(j, i))
    }

    fn mul(&self, other: &Self) -> Self {
        assert_eq!(self.cols, other.rows);
        Self::from_fn(self.rows, other.cols, self.rows, |i, j| {
            (0..self.cols).map(|l| self.at(i, l) * other.at(l, j)).sum()
        })
    }

    /// The largest |self − other| over the rows×cols entries.
    fn distance(&self, other: &Self) -> f64 {
        assert_eq!((self.rows, self.cols), (other.rows, other.cols));
        let mut d: f64 = 0.0;
        for j in 0..self.cols {
            for i in 0..self.rows {
                d = d.max((self.at(i, j) - other.at(i, j)).abs());
            }
        }
        d
    }

    /// The entries (i, j), i < rows, j < cols, as f32, with the same leading dimension.
    fn to_f32(&self) -> Vec<f32> {
        self.data.iter().map(|&x| x as f32).collect()
    }

    fn ld(&self) -> c_int {
        self.ld as c_int
    }

    fn len(&self) -> usize {
        self.data.len()
    }
}

fn identity(n: usize) -> Mat {
    Mat::from_fn(n, n, n, |i, j| if i == j { 1.0 } else { 0.0 })
}

/// A known orthogonal n×n matrix: a product of plane rotations by fixed angles.
fn rotation(n: usize) -> Mat {
    let mut q = identity(n);
    for p in 0..n {
        for r in p + 1..n {
            let angle = 0.3 + 0.7 * p as f64 + 1.1 * r as f64;
            let (s, c) = angle.sin_cos();
            for i in 0..n {
                let (x, y) = (q.at(i, p), q.at(i, r));
                q.set(i, p, c * x - s * y);
                q.set(i, r, s * x + c * y);
            }
        }
    }
    q
}

/// A symmetric matrix with its `uplo` triangle in an array of leading dimension `ld`, the
/// other triangle and the padding NaN: a routine that reads them returns NaN.
fn one_triangle(a: &Mat, uplo: u8, ld: usize) -> Mat {
    Mat::from_fn(a.rows, a.cols, ld, |i, j| {
        if (uplo == b'U' && i <= j) || (uplo == b'L' && i >= j) {
            a.at(i, j)
        } else {
            f64::NAN
        }
    })
}

// ---- ?syevr ----------------------------------------------------------------------------

struct Eigen {
    m: c_int,
    w: Vec<f64>,
    z: Mat,
    info: c_int,
}

/// `dsyevr_` with RANGE = 'A', the workspace sized by a query first.
fn syevr(jobz: u8, uplo: u8, a: &mut Mat) -> Eigen {
    let n = a.rows;
    let mut z = Mat::from_fn(n, n, n + 1, |_, _| f64::NAN);
    let (mut w, mut isuppz) = (vec![f64::NAN; n], vec![0; 2 * n.max(1)]);
    let (mut work, mut iwork, mut m) = (vec![0.0; 1], vec![0; 1], -1);
    let query = syevr_call(
        jobz,
        uplo,
        a,
        &mut z,
        &mut w,
        &mut isuppz,
        &mut work,
        -1,
        &mut iwork,
        -1,
        &mut m,
    );
    assert_eq!(query, 0, "the workspace query succeeds");
    work.resize(work[0] as usize, 0.0);
    iwork.resize(iwork[0] as usize, 0);
    let (lwork, liwork) = (work.len() as c_int, iwork.len() as c_int);
    let info = syevr_call(
        jobz,
        uplo,
        a,
        &mut z,
        &mut w,
        &mut isuppz,
        &mut work,
        lwork,
        &mut iwork,
        liwork,
        &mut m,
    );
    Eigen { m, w, z, info }
}

#[allow(clippy::too_many_arguments)]
fn syevr_call(
    jobz: u8,
    uplo: u8,
    a: &mut Mat,
    z: &mut Mat,
    w: &mut [f64],
    isuppz: &mut [c_int],
    work: &mut [f64],
    lwork: c_int,
    iwork: &mut [c_int],
    liwork: c_int,
    m: &mut c_int,
) -> c_int {
    syevr_raw(
        b'A',
        jobz,
        uplo,
        a.rows as c_int,
        a,
        z.ld(),
        z,
        w,
        isuppz,
        work,
        lwork,
        iwork,
        liwork,
        m,
    )
}

/// `dsyevr_` with every argument given, for the tests of illegal ones.
#[allow(clippy::too_many_arguments)]
fn syevr_raw(
    range: u8,
    jobz: u8,
    uplo: u8,
    n: c_int,
    a: &mut Mat,
    ldz: c_int,
    z: &mut Mat,
    w: &mut [f64],
    isuppz: &mut [c_int],
    work: &mut [f64],
    lwork: c_int,
    iwork: &mut [c_int],
    liwork: c_int,
    m: &mut c_int,
) -> c_int {
    let mut info = -99;
    // SAFETY: the arrays are at least as large as the dimensions say (Mat's ld·cols, w and
    // isuppz sized by n, work and iwork by lwork and liwork or 1 for a query).
    unsafe {
        dsyevr_(
            &ch(jobz),
            &ch(range),
            &ch(uplo),
            &n,
            a.data.as_mut_ptr(),
            &a.ld(),
            &0.0,
            &0.0,
            &0,
            &0,
            &-1.0,
            m,
            w.as_mut_ptr(),
            z.data.as_mut_ptr(),
            &ldz,
            isuppz.as_mut_ptr(),
            work.as_mut_ptr(),
            &lwork,
            iwork.as_mut_ptr(),
            &liwork,
            &mut info,
        );
    }
    info
}

/// Checks an eigendecomposition of the symmetric `a`: ascending, A·Z = Z·Λ, ZᵀZ = I.
fn assert_eigen(a: &Mat, e: &Eigen, tol: f64) {
    let n = a.rows;
    assert_eq!((e.info, e.m), (0, n as c_int));
    assert!(e.w.windows(2).all(|p| p[0] <= p[1]), "ascending: {:?}", e.w);
    let lambda = Mat::from_fn(n, n, n, |i, j| if i == j { e.w[i] } else { 0.0 });
    assert!(a.mul(&e.z).distance(&e.z.mul(&lambda)) < tol);
    assert!(e.z.transpose().mul(&e.z).distance(&identity(n)) < tol);
}

#[test]
fn syevr_finds_the_eigenvalues_of_a_rotated_diagonal_matrix_in_either_triangle() {
    let values = [3.0, -1.0, 0.5, 7.0, 2.0, -4.5];
    let n = values.len();
    let q = rotation(n);
    let d = Mat::from_fn(n, n, n, |i, j| if i == j { values[i] } else { 0.0 });
    let full = q.mul(&d).mul(&q.transpose());
    let mut ascending = values.to_vec();
    ascending.sort_by(f64::total_cmp);
    for uplo in [b'U', b'L'] {
        let mut a = one_triangle(&full, uplo, n + 3);
        let e = syevr(b'V', uplo, &mut a);
        assert_eigen(&full, &e, 1e-12);
        for (w, v) in e.w.iter().zip(&ascending) {
            assert!((w - v).abs() < 1e-12, "{w} against {v}");
        }
    }
}

#[test]
fn syevr_finds_the_eigenvalues_of_the_one_two_one_matrix_with_and_without_vectors() {
    let n = 12;
    let t = Mat::from_fn(n, n, n, |i, j| match i.abs_diff(j) {
        0 => 2.0,
        1 => -1.0,
        _ => 0.0,
    });
    let exact: Vec<f64> = (1..=n)
        .map(|k| 2.0 - 2.0 * (k as f64 * std::f64::consts::PI / (n + 1) as f64).cos())
        .collect();
    let values = syevr(b'N', b'L', &mut one_triangle(&t, b'L', n));
    assert_eq!((values.info, values.m), (0, n as c_int));
    let both = syevr(b'V', b'U', &mut one_triangle(&t, b'U', n));
    assert_eigen(&t, &both, 1e-12);
    for ((w_n, w_v), e) in values.w.iter().zip(&both.w).zip(&exact) {
        assert!((w_n - e).abs() < 1e-13, "{w_n} against {e}");
        assert!((w_v - e).abs() < 1e-13, "{w_v} against {e}");
    }
}

#[test]
fn syevr_workspace_queries_answer_a_size_the_call_accepts_and_short_workspaces_are_refused() {
    let n = 5;
    let full = rotation(n);
    let sym = full.mul(&full.transpose());
    let mut a = one_triangle(&sym, b'U', n);
    let mut z = Mat::from_fn(n, n, n, |_, _| 0.0);
    let (mut w, mut isuppz, mut m) = (vec![0.0; n], vec![0; 2 * n], 0);
    let (mut work, mut iwork) = (vec![-7.0], vec![-7]);
    let info = syevr_call(
        b'V',
        b'U',
        &mut a,
        &mut z,
        &mut w,
        &mut isuppz,
        &mut work,
        -1,
        &mut iwork,
        -1,
        &mut m,
    );
    assert_eq!(info, 0);
    assert!(
        work[0] >= 1.0 && iwork[0] >= 1,
        "sizes {} and {}",
        work[0],
        iwork[0]
    );
    let (lwork, liwork) = (work[0] as usize, iwork[0] as usize);
    let (mut work, mut iwork) = (vec![0.0; lwork], vec![0; liwork]);
    let info = syevr_call(
        b'V',
        b'U',
        &mut a,
        &mut z,
        &mut w,
        &mut isuppz,
        &mut work,
        lwork as c_int,
        &mut iwork,
        liwork as c_int,
        &mut m,
    );
    assert_eq!(info, 0);
    let info = syevr_call(
        b'V',
        b'U',
        &mut a,
        &mut z,
        &mut w,
        &mut isuppz,
        &mut work,
        0,
        &mut iwork,
        liwork as c_int,
        &mut m,
    );
    assert_eq!(info, -18);
    let info = syevr_call(
        b'V',
        b'U',
        &mut a,
        &mut z,
        &mut w,
        &mut isuppz,
        &mut work,
        lwork as c_int,
        &mut iwork,
        0,
        &mut m,
    );
    assert_eq!(info, -20);
}

#[test]
fn syevr_refuses_illegal_arguments_with_their_position() {
    let n = 4;
    let a = one_triangle(&identity(n), b'U', n);
    let mut z = Mat::from_fn(n, n, n, |_, _| 0.0);
    let (mut w, mut isuppz, mut m) = (vec![0.0; n], vec![0; 2 * n], 0);
    let (mut work, mut iwork) = (vec![0.0; 64 * n], vec![0; 16 * n]);
    let mut call = |range, jobz, uplo, n: c_int, lda: Option<usize>, ldz| {
        let mut a = a.clone();
        if let Some(lda) = lda {
            a.ld = lda;
        }
        syevr_raw(
            range,
            jobz,
            uplo,
            n,
            &mut a,
            ldz,
            &mut z,
            &mut w,
            &mut isuppz,
            &mut work,
            64 * 4,
            &mut iwork,
            16 * 4,
            &mut m,
        )
    };
    assert_eq!(call(b'A', b'X', b'U', 4, None, 4), -1);
    assert_eq!(call(b'X', b'V', b'U', 4, None, 4), -2);
    assert_eq!(call(b'A', b'V', b'X', 4, None, 4), -3);
    assert_eq!(call(b'A', b'V', b'U', -1, None, 4), -4);
    assert_eq!(call(b'A', b'V', b'U', 4, Some(3), 4), -6);
    assert_eq!(call(b'A', b'V', b'U', 4, None, 3), -15);
    assert_eq!(
        call(b'A', b'N', b'U', 4, None, 1),
        0,
        "Z is not referenced for JOBZ = 'N'"
    );
    assert_eq!(call(b'A', b'V', b'U', 0, Some(1), 1), 0, "n = 0 is legal");
}

/// Ranges of eigenvalues (RANGE 'V', 'I'), which Clarabel does not use, are refused, not
/// approximated.
#[cfg(not(feature = "openblas"))]
#[test]
fn syevr_refuses_the_ranges_it_does_not_implement() {
    let n = 3;
    let mut a = one_triangle(&identity(n), b'U', n);
    let mut z = Mat::from_fn(n, n, n, |_, _| 0.0);
    let (mut w, mut isuppz, mut m) = (vec![0.0; n], vec![0; 2 * n], 0);
    let (mut work, mut iwork) = (vec![0.0; 128], vec![0; 64]);
    for range in [b'V', b'I'] {
        let info = syevr_raw(
            range,
            b'V',
            b'U',
            3,
            &mut a,
            3,
            &mut z,
            &mut w,
            &mut isuppz,
            &mut work,
            128,
            &mut iwork,
            64,
            &mut m,
        );
        assert_eq!(info, -2);
    }
}

// ---- ?potrf, ?potrs --------------------------------------------------------------------

/// A known lower-triangular factor with a positive diagonal.
fn known_factor(n: usize) -> Mat {
    Mat::from_fn(n, n, n, |i, j| match i.cmp(&j) {
        std::cmp::Ordering::Less => 0.0,
        std::cmp::Ordering::Equal => 1.0 + 0.5 * i as f64,
        std::cmp::Ordering::Greater => 0.3 * (i as f64) - 0.2 * (j as f64) + 0.1,
    })
}

fn potrf(uplo: u8, a: &mut Mat) -> c_int {
    let mut info = -99;
    // SAFETY: a holds ld·n elements.
    unsafe {
        dpotrf_(
            &ch(uplo),
            &(a.rows as c_int),
            a.data.as_mut_ptr(),
            &a.ld(),
            &mut info,
        )
    };
    info
}

fn potrs(uplo: u8, a: &Mat, b: &mut Mat) -> c_int {
    let mut info = -99;
    let (n, nrhs) = (a.rows as c_int, b.cols as c_int);
    // SAFETY: a holds lda·n elements and b ldb·nrhs.
    unsafe {
        dpotrs_(
            &ch(uplo),
            &n,
            &nrhs,
            a.data.as_ptr(),
            &a.ld(),
            b.data.as_mut_ptr(),
            &b.ld(),
            &mut info,
        )
    };
    info
}

#[test]
fn potrf_recovers_a_known_factor_from_either_triangle_and_potrs_solves_with_it() {
    let n = 6;
    let l = known_factor(n);
    let a = l.mul(&l.transpose());
    let x = Mat::from_fn(n, 3, n, |i, j| 1.0 + i as f64 - 2.0 * j as f64);
    let b = a.mul(&x);
    for uplo in [b'L', b'U'] {
        let mut f = one_triangle(&a, uplo, n + 2);
        assert_eq!(potrf(uplo, &mut f), 0);
        let expected = if uplo == b'L' {
            l.clone()
        } else {
            l.transpose()
        };
        for j in 0..n {
            for i in 0..n {
                if (uplo == b'L') == (i >= j) || i == j {
                    assert!((f.at(i, j) - expected.at(i, j)).abs() < 1e-13);
                } else {
                    assert!(
                        f.at(i, j).is_nan(),
                        "the other triangle is neither read nor written"
                    );
                }
            }
        }
        let mut solved = Mat::from_fn(n, 3, n + 1, |i, j| b.at(i, j));
        assert_eq!(potrs(uplo, &f, &mut solved), 0);
        assert!(solved.distance(&x) < 1e-12);
    }
}

#[test]
fn potrf_reports_the_order_of_the_first_leading_minor_that_is_not_positive_definite() {
    let n = 5;
    let l = known_factor(n);
    let a = l.mul(&l.transpose());
    for k in 1..=n {
        // Lower A(k−1, k−1) by more than L(k−1, k−1)²: the leading minors up to k − 1 are
        // unchanged and positive definite, the one of order k's Schur complement is negative.
        let mut b = a.clone();
        let d = l.at(k - 1, k - 1);
        b.set(k - 1, k - 1, a.at(k - 1, k - 1) - 1.5 * d * d);
        for uplo in [b'L', b'U'] {
            assert_eq!(potrf(uplo, &mut one_triangle(&b, uplo, n)), k as c_int);
        }
    }
}

#[test]
fn potrf_and_potrs_refuse_illegal_arguments_and_accept_an_empty_matrix() {
    let mut a = identity(3);
    let mut b = Mat::from_fn(3, 1, 3, |_, _| 1.0);
    let mut info = 0;
    // SAFETY: the arrays hold what the (legal) dimensions say; illegal ones are not used.
    unsafe {
        dpotrf_(&ch(b'X'), &3, a.data.as_mut_ptr(), &3, &mut info);
        assert_eq!(info, -1);
        dpotrf_(&ch(b'U'), &-1, a.data.as_mut_ptr(), &3, &mut info);
        assert_eq!(info, -2);
        dpotrf_(&ch(b'U'), &3, a.data.as_mut_ptr(), &2, &mut info);
        assert_eq!(info, -4);
        dpotrf_(&ch(b'U'), &0, a.data.as_mut_ptr(), &1, &mut info);
        assert_eq!(info, 0);
        dpotrs_(
            &ch(b'X'),
            &3,
            &1,
            a.data.as_ptr(),
            &3,
            b.data.as_mut_ptr(),
            &3,
            &mut info,
        );
        assert_eq!(info, -1);
        dpotrs_(
            &ch(b'L'),
            &-1,
            &1,
            a.data.as_ptr(),
            &3,
            b.data.as_mut_ptr(),
            &3,
            &mut info,
        );
        assert_eq!(info, -2);
        dpotrs_(
            &ch(b'L'),
            &3,
            &-1,
            a.data.as_ptr(),
            &3,
            b.data.as_mut_ptr(),
            &3,
            &mut info,
        );
        assert_eq!(info, -3);
        dpotrs_(
            &ch(b'L'),
            &3,
            &1,
            a.data.as_ptr(),
            &2,
            b.data.as_mut_ptr(),
            &3,
            &mut info,
        );
        assert_eq!(info, -5);
        dpotrs_(
            &ch(b'L'),
            &3,
            &1,
            a.data.as_ptr(),
            &3,
            b.data.as_mut_ptr(),
            &2,
            &mut info,
        );
        assert_eq!(info, -7);
    }
}

// ---- ?gesdd, ?gesvd --------------------------------------------------------------------

struct Svd {
    s: Vec<f64>,
    u: Mat,
    vt: Mat,
    info: c_int,
}

/// `dgesdd_` (`divide`) or `dgesvd_` with job 'S', the workspace sized by a query first,
/// every leading dimension padded.
fn svd(divide: bool, a: &Mat) -> Svd {
    let (m, n) = (a.rows, a.cols);
    let k = m.min(n);
    let mut a = a.clone();
    let mut s = vec![f64::NAN; k];
    let mut u = Mat::from_fn(m, k, m + 2, |_, _| f64::NAN);
    let mut vt = Mat::from_fn(k, n, k + 1, |_, _| f64::NAN);
    let mut iwork = vec![0; 8 * k];
    let mut work = vec![0.0];
    let mut info = -99;
    let (mi, ni) = (m as c_int, n as c_int);
    // The workspace query, then the call with the size it answered.
    for query in [true, false] {
        let lwork = if query { -1 } else { work.len() as c_int };
        // SAFETY: a, u, vt hold ld·cols elements, s min(m, n), iwork 8·min(m, n), work
        // lwork (or one for the query).
        unsafe {
            if divide {
                dgesdd_(
                    &ch(b'S'),
                    &mi,
                    &ni,
                    a.data.as_mut_ptr(),
                    &a.ld(),
                    s.as_mut_ptr(),
                    u.data.as_mut_ptr(),
                    &u.ld(),
                    vt.data.as_mut_ptr(),
                    &vt.ld(),
                    work.as_mut_ptr(),
                    &lwork,
                    iwork.as_mut_ptr(),
                    &mut info,
                );
            } else {
                dgesvd_(
                    &ch(b'S'),
                    &ch(b'S'),
                    &mi,
                    &ni,
                    a.data.as_mut_ptr(),
                    &a.ld(),
                    s.as_mut_ptr(),
                    u.data.as_mut_ptr(),
                    &u.ld(),
                    vt.data.as_mut_ptr(),
                    &vt.ld(),
                    work.as_mut_ptr(),
                    &lwork,
                    &mut info,
                );
            }
        }
        if query {
            assert_eq!(info, 0, "the workspace query succeeds");
            assert!(work[0] >= 1.0);
            work.resize(work[0] as usize, 0.0);
        }
    }
    Svd { s, u, vt, info }
}

#[test]
fn gesdd_and_gesvd_find_known_singular_values_descending_with_orthonormal_vectors() {
    let given = [2.0, 5.0, 0.5, 3.0];
    for (m, n) in [(6, 4), (4, 7), (4, 4)] {
        let k: usize = m.min(n);
        let u0 = Mat::from_fn(m, k, m, |i, j| rotation(m).at(i, j));
        let v0 = Mat::from_fn(n, k, n, |i, j| rotation(n).at(n - 1 - i, j));
        let sigma = Mat::from_fn(k, k, k, |i, j| if i == j { given[i] } else { 0.0 });
        let a = u0.mul(&sigma).mul(&v0.transpose());
        let a = Mat::from_fn(m, n, m + 3, |i, j| a.at(i, j));
        let mut descending = given[..k].to_vec();
        descending.sort_by(|x, y| y.total_cmp(x));
        for divide in [true, false] {
            let r = svd(divide, &a);
            assert_eq!(r.info, 0);
            for (s, e) in r.s.iter().zip(&descending) {
                assert!(
                    (s - e).abs() < 1e-13,
                    "{s} against {e} ({m}×{n}, divide: {divide})"
                );
            }
            let sigma = Mat::from_fn(k, k, k, |i, j| if i == j { r.s[i] } else { 0.0 });
            assert!(r.u.mul(&sigma).mul(&r.vt).distance(&a) < 1e-13);
            assert!(r.u.transpose().mul(&r.u).distance(&identity(k)) < 1e-13);
            assert!(r.vt.mul(&r.vt.transpose()).distance(&identity(k)) < 1e-13);
        }
    }
}

#[test]
fn gesdd_and_gesvd_refuse_illegal_arguments_with_their_position() {
    let (m, n) = (4, 3);
    let mut a = vec![1.0; 64];
    let (mut s, mut u, mut vt, mut work, mut iwork) = (
        vec![0.0; 8],
        vec![0.0; 64],
        vec![0.0; 64],
        vec![0.0; 1024],
        vec![0; 64],
    );
    let mut gesdd =
        |jobz: u8, m: c_int, n: c_int, lda: c_int, ldu: c_int, ldvt: c_int, lwork: c_int| {
            let mut info = -99;
            // SAFETY: every array is larger than the dimensions ask.
            unsafe {
                dgesdd_(
                    &ch(jobz),
                    &m,
                    &n,
                    a.as_mut_ptr(),
                    &lda,
                    s.as_mut_ptr(),
                    u.as_mut_ptr(),
                    &ldu,
                    vt.as_mut_ptr(),
                    &ldvt,
                    work.as_mut_ptr(),
                    &lwork,
                    iwork.as_mut_ptr(),
                    &mut info,
                )
            };
            info
        };
    assert_eq!(gesdd(b'X', m, n, 4, 4, 3, 1024), -1);
    assert_eq!(gesdd(b'S', -1, n, 4, 4, 3, 1024), -2);
    assert_eq!(gesdd(b'S', m, -1, 4, 4, 3, 1024), -3);
    assert_eq!(gesdd(b'S', m, n, 3, 4, 3, 1024), -5);
    assert_eq!(gesdd(b'S', m, n, 4, 3, 3, 1024), -8);
    assert_eq!(gesdd(b'S', m, n, 4, 4, 2, 1024), -10);
    assert_eq!(gesdd(b'S', m, n, 4, 4, 3, 0), -12);
    assert_eq!(
        gesdd(b'S', 0, n, 1, 1, 1, 1024),
        0,
        "an empty matrix is legal"
    );
    let mut gesvd = |jobu: u8, jobvt: u8, lda: c_int, ldu: c_int, ldvt: c_int| {
        let mut info = -99;
        // SAFETY: every array is larger than the dimensions ask.
        unsafe {
            dgesvd_(
                &ch(jobu),
                &ch(jobvt),
                &m,
                &n,
                a.as_mut_ptr(),
                &lda,
                s.as_mut_ptr(),
                u.as_mut_ptr(),
                &ldu,
                vt.as_mut_ptr(),
                &ldvt,
                work.as_mut_ptr(),
                &1024,
                &mut info,
            )
        };
        info
    };
    assert_eq!(gesvd(b'X', b'S', 4, 4, 3), -1);
    assert_eq!(gesvd(b'S', b'X', 4, 4, 3), -2);
    assert_eq!(gesvd(b'S', b'S', 3, 4, 3), -6);
    assert_eq!(gesvd(b'S', b'S', 4, 3, 3), -9);
    assert_eq!(gesvd(b'S', b'S', 4, 4, 2), -11);
}

// ---- ?gesv ------------------------------------------------------------------------------

fn gesv(a: &mut Mat, b: &mut Mat, ipiv: &mut [c_int]) -> c_int {
    let mut info = -99;
    let (n, nrhs) = (a.rows as c_int, b.cols as c_int);
    // SAFETY: a holds lda·n elements, b ldb·nrhs, ipiv n.
    unsafe {
        dgesv_(
            &n,
            &nrhs,
            a.data.as_mut_ptr(),
            &a.ld(),
            ipiv.as_mut_ptr(),
            b.data.as_mut_ptr(),
            &b.ld(),
            &mut info,
        )
    };
    info
}

#[test]
fn gesv_solves_for_a_known_solution_with_pivoting() {
    let n = 5;
    let mut rng = Lcg(7);
    let mut a = Mat::random(&mut rng, n, n, n + 2);
    // A zero in the corner: no LU without a row interchange.
    a.set(0, 0, 0.0);
    let x = Mat::from_fn(n, 2, n, |i, j| i as f64 - 1.5 * j as f64 + 0.25);
    let b = a.mul(&x);
    let mut b = Mat::from_fn(n, 2, n + 1, |i, j| b.at(i, j));
    let mut ipiv = vec![0; n];
    let mut lu = a.clone();
    assert_eq!(gesv(&mut lu, &mut b, &mut ipiv), 0);
    assert!(b.distance(&x) < 1e-12);
    assert!(ipiv.iter().all(|&p| 1 <= p && p <= n as c_int));
    assert_ne!(ipiv[0], 1, "the zero pivot was swapped away");
    // P·A = L·U from the returned factors and interchanges.
    let l = Mat::from_fn(n, n, n, |i, j| match i.cmp(&j) {
        std::cmp::Ordering::Greater => lu.at(i, j),
        std::cmp::Ordering::Equal => 1.0,
        std::cmp::Ordering::Less => 0.0,
    });
    let u = Mat::from_fn(n, n, n, |i, j| if i <= j { lu.at(i, j) } else { 0.0 });
    let mut pa = Mat::from_fn(n, n, n, |i, j| a.at(i, j));
    for (i, &p) in ipiv.iter().enumerate() {
        for j in 0..n {
            let (x, y) = (pa.at(i, j), pa.at(p as usize - 1, j));
            pa.set(i, j, y);
            pa.set(p as usize - 1, j, x);
        }
    }
    assert!(l.mul(&u).distance(&pa) < 1e-14);
}

#[test]
fn gesv_reports_an_exactly_singular_matrix_and_refuses_illegal_arguments() {
    let n = 4;
    // Column 2 is zero: after two elimination steps U(3, 3) is exactly zero.
    let mut a = Mat::random(&mut Lcg(11), n, n, n);
    for i in 0..n {
        a.set(i, 2, 0.0);
    }
    let mut b = Mat::from_fn(n, 1, n, |_, _| 1.0);
    assert_eq!(gesv(&mut a.clone(), &mut b, &mut [0; 4]), 3);
    let mut info = -99;
    let (mut a, mut b, mut ipiv) = (a.data.clone(), b.data.clone(), [0; 4]);
    let mut call = |n: c_int, nrhs: c_int, lda: c_int, ldb: c_int| {
        // SAFETY: the arrays hold what the legal dimensions ask.
        unsafe {
            dgesv_(
                &n,
                &nrhs,
                a.as_mut_ptr(),
                &lda,
                ipiv.as_mut_ptr(),
                b.as_mut_ptr(),
                &ldb,
                &mut info,
            )
        };
        info
    };
    assert_eq!(call(-1, 1, 4, 4), -1);
    assert_eq!(call(4, -1, 4, 4), -2);
    assert_eq!(call(4, 1, 3, 4), -4);
    assert_eq!(call(4, 1, 4, 3), -7);
    assert_eq!(call(0, 1, 1, 1), 0, "n = 0 is legal");
}

// ---- ?gemm, ?gemv, ?symv, ?syrk, ?syr2k -------------------------------------------------

/// op(X): X, or Xᵀ for 'T' and 'C'.
fn op(x: &Mat, trans: u8) -> Mat {
    if trans == b'N' {
        x.clone()
    } else {
        x.transpose()
    }
}

/// The expected α·S + β·C on the entries `keep` selects, C's other entries unchanged.
fn expected_update(
    c: &Mat,
    s: &Mat,
    alpha: f64,
    beta: f64,
    keep: impl Fn(usize, usize) -> bool,
) -> Mat {
    Mat::from_fn(c.rows, c.cols, c.ld, |i, j| {
        if !keep(i, j) {
            c.at(i, j)
        } else if beta == 0.0 {
            alpha * s.at(i, j)
        } else {
            alpha * s.at(i, j) + beta * c.at(i, j)
        }
    })
}

/// Equal where both are numbers, NaN where `expected` is, padding included.
fn assert_same_layout(got: &Mat, expected: &Mat, tol: f64) {
    assert_eq!(got.len(), expected.len());
    for (g, e) in got.data.iter().zip(&expected.data) {
        if e.is_nan() {
            assert!(g.is_nan(), "an entry that must not be written was: {g}");
        } else {
            assert!((g - e).abs() < tol, "{g} against {e}");
        }
    }
}

#[test]
fn gemm_agrees_with_the_triple_loop_for_both_trans_flags_and_ignores_c_when_beta_is_zero() {
    let (m, n, k) = (3, 4, 5);
    let mut rng = Lcg(1);
    for ta in [b'N', b'T', b'C'] {
        for tb in [b'N', b'T'] {
            let a = if ta == b'N' {
                Mat::random(&mut rng, m, k, m + 2)
            } else {
                Mat::random(&mut rng, k, m, k + 1)
            };
            let b = if tb == b'N' {
                Mat::random(&mut rng, k, n, k + 3)
            } else {
                Mat::random(&mut rng, n, k, n + 1)
            };
            let product = op(&a, ta).mul(&op(&b, tb));
            for (alpha, beta) in [(0.7, -1.3), (1.0, 0.0), (-2.0, 1.0)] {
                let mut c = if beta == 0.0 {
                    Mat::from_fn(m, n, m + 2, |_, _| f64::NAN)
                } else {
                    Mat::random(&mut rng, m, n, m + 2)
                };
                let expected = expected_update(&c, &product, alpha, beta, |_, _| true);
                // SAFETY: a, b, c hold ld·cols elements of the shapes the flags give.
                unsafe {
                    dgemm_(
                        &ch(ta),
                        &ch(tb),
                        &(m as c_int),
                        &(n as c_int),
                        &(k as c_int),
                        &alpha,
                        a.data.as_ptr(),
                        &a.ld(),
                        b.data.as_ptr(),
                        &b.ld(),
                        &beta,
                        c.data.as_mut_ptr(),
                        &c.ld(),
                    )
                };
                assert_same_layout(&c, &expected, 1e-13);
            }
        }
    }
}

#[test]
fn gemv_agrees_with_the_double_loop_for_both_trans_flags_and_strides() {
    let (m, n) = (4, 3);
    let mut rng = Lcg(2);
    let a = Mat::random(&mut rng, m, n, m + 3);
    for trans in [b'N', b'T'] {
        let (rows, cols) = if trans == b'N' { (m, n) } else { (n, m) };
        for (incx, incy) in [(1, 1), (2, -1), (-3, 2)] {
            let x: Vec<f64> = (0..cols).map(|_| rng.next()).collect();
            let xs = strided(&x, incx);
            let product: Vec<f64> = (0..rows)
                .map(|i| (0..cols).map(|j| op(&a, trans).at(i, j) * x[j]).sum())
                .collect();
            for (alpha, beta) in [(1.5, 0.5), (-0.5, 0.0)] {
                let y0: Vec<f64> = (0..rows)
                    .map(|_| if beta == 0.0 { f64::NAN } else { rng.next() })
                    .collect();
                let mut ys = strided(&y0, incy);
                // SAFETY: a holds lda·n elements, xs and ys 1 + (len − 1)·|inc|.
                unsafe {
                    dgemv_(
                        &ch(trans),
                        &(m as c_int),
                        &(n as c_int),
                        &alpha,
                        a.data.as_ptr(),
                        &a.ld(),
                        xs.as_ptr(),
                        &incx,
                        &beta,
                        ys.as_mut_ptr(),
                        &incy,
                    )
                };
                let y = unstrided(&ys, rows, incy);
                for i in 0..rows {
                    let e = alpha * product[i] + if beta == 0.0 { 0.0 } else { beta * y0[i] };
                    assert!((y[i] - e).abs() < 1e-13, "{} against {e}", y[i]);
                }
            }
        }
    }
}

/// The BLAS layout of `v` with increment `inc` (a negative one stores it backwards), the gaps
/// NaN.
fn strided(v: &[f64], inc: c_int) -> Vec<f64> {
    let step = inc.unsigned_abs() as usize;
    let mut out = vec![f64::NAN; 1 + (v.len() - 1) * step];
    for (i, &x) in v.iter().enumerate() {
        let at = if inc > 0 { i } else { v.len() - 1 - i };
        out[at * step] = x;
    }
    out
}

fn unstrided(s: &[f64], len: usize, inc: c_int) -> Vec<f64> {
    let step = inc.unsigned_abs() as usize;
    (0..len)
        .map(|i| s[if inc > 0 { i } else { len - 1 - i } * step])
        .collect()
}

#[test]
fn symv_reads_only_the_uplo_triangle() {
    let n = 5;
    let mut rng = Lcg(3);
    let full = {
        let r = Mat::random(&mut rng, n, n, n);
        Mat::from_fn(n, n, n, |i, j| r.at(i, j) + r.at(j, i))
    };
    let x: Vec<f64> = (0..n).map(|_| rng.next()).collect();
    for uplo in [b'U', b'L'] {
        let a = one_triangle(&full, uplo, n + 2);
        let mut y = vec![f64::NAN; n];
        // SAFETY: a holds lda·n elements, x and y n.
        unsafe {
            dsymv_(
                &ch(uplo),
                &(n as c_int),
                &2.0,
                a.data.as_ptr(),
                &a.ld(),
                x.as_ptr(),
                &1,
                &0.0,
                y.as_mut_ptr(),
                &1,
            )
        };
        for (i, yi) in y.iter().enumerate() {
            let e: f64 = 2.0 * (0..n).map(|j| full.at(i, j) * x[j]).sum::<f64>();
            assert!((yi - e).abs() < 1e-13, "{yi} against {e}");
        }
    }
}

#[test]
fn syrk_and_syr2k_update_only_the_uplo_triangle() {
    let (n, k) = (4, 3);
    let mut rng = Lcg(4);
    for trans in [b'N', b'T'] {
        let shape = |rng: &mut Lcg| {
            if trans == b'N' {
                Mat::random(rng, n, k, n + 1)
            } else {
                Mat::random(rng, k, n, k + 2)
            }
        };
        let (a, b) = (shape(&mut rng), shape(&mut rng));
        // op(A) is n×k: A·Aᵀ for 'N', Aᵀ·A for 'T'.
        let (oa, ob) = (op(&a, trans), op(&b, trans));
        let rank_k = oa.mul(&oa.transpose());
        let rank_2k = {
            let (ab, ba) = (oa.mul(&ob.transpose()), ob.mul(&oa.transpose()));
            Mat::from_fn(n, n, n, |i, j| ab.at(i, j) + ba.at(i, j))
        };
        for uplo in [b'U', b'L'] {
            for (alpha, beta) in [(0.5, 2.0), (1.0, 0.0)] {
                let keep = |i: usize, j: usize| if uplo == b'U' { i <= j } else { i >= j };
                let c0 = {
                    let r = Mat::random(&mut rng, n, n, n + 2);
                    Mat::from_fn(n, n, n + 2, |i, j| {
                        if keep(i, j) && beta != 0.0 {
                            r.at(i, j)
                        } else {
                            f64::NAN
                        }
                    })
                };
                let (mut c1, mut c2) = (c0.clone(), c0.clone());
                let (ni, ki) = (n as c_int, k as c_int);
                // SAFETY: a, b hold ld·cols elements of the shape TRANS gives, c1, c2 ldc·n.
                unsafe {
                    dsyrk_(
                        &ch(uplo),
                        &ch(trans),
                        &ni,
                        &ki,
                        &alpha,
                        a.data.as_ptr(),
                        &a.ld(),
                        &beta,
                        c1.data.as_mut_ptr(),
                        &c1.ld(),
                    );
                    dsyr2k_(
                        &ch(uplo),
                        &ch(trans),
                        &ni,
                        &ki,
                        &alpha,
                        a.data.as_ptr(),
                        &a.ld(),
                        b.data.as_ptr(),
                        &b.ld(),
                        &beta,
                        c2.data.as_mut_ptr(),
                        &c2.ld(),
                    );
                }
                assert_same_layout(
                    &c1,
                    &expected_update(&c0, &rank_k, alpha, beta, keep),
                    1e-13,
                );
                assert_same_layout(
                    &c2,
                    &expected_update(&c0, &rank_2k, alpha, beta, keep),
                    1e-13,
                );
            }
        }
    }
}

#[test]
fn blas_routines_leave_their_output_alone_on_an_illegal_argument() {
    let a = identity(3);
    let mut c = Mat::from_fn(3, 3, 3, |i, j| (i + 3 * j) as f64);
    let before = c.data.clone();
    let mut y = vec![5.0; 3];
    // SAFETY: the arrays hold what the legal dimensions ask; each call has one illegal
    // argument and must return before reading them.
    unsafe {
        dgemm_(
            &ch(b'N'),
            &ch(b'N'),
            &3,
            &3,
            &3,
            &1.0,
            a.data.as_ptr(),
            &3,
            a.data.as_ptr(),
            &3,
            &0.0,
            c.data.as_mut_ptr(),
            &2,
        );
        dgemm_(
            &ch(b'X'),
            &ch(b'N'),
            &3,
            &3,
            &3,
            &1.0,
            a.data.as_ptr(),
            &3,
            a.data.as_ptr(),
            &3,
            &0.0,
            c.data.as_mut_ptr(),
            &3,
        );
        dsyrk_(
            &ch(b'U'),
            &ch(b'N'),
            &-3,
            &3,
            &1.0,
            a.data.as_ptr(),
            &3,
            &0.0,
            c.data.as_mut_ptr(),
            &3,
        );
        dsyr2k_(
            &ch(b'U'),
            &ch(b'N'),
            &3,
            &3,
            &1.0,
            a.data.as_ptr(),
            &3,
            a.data.as_ptr(),
            &2,
            &0.0,
            c.data.as_mut_ptr(),
            &3,
        );
        dgemv_(
            &ch(b'N'),
            &3,
            &3,
            &1.0,
            a.data.as_ptr(),
            &3,
            y.as_ptr(),
            &0,
            &0.0,
            y.as_mut_ptr(),
            &1,
        );
        dsymv_(
            &ch(b'Q'),
            &3,
            &1.0,
            a.data.as_ptr(),
            &3,
            y.as_ptr(),
            &1,
            &0.0,
            y.as_mut_ptr(),
            &1,
        );
    }
    assert_eq!(c.data, before);
    assert_eq!(y, vec![5.0; 3]);
}

// ---- f32 ---------------------------------------------------------------------------------

#[test]
fn the_single_precision_routines_agree_with_the_double_precision_facts() {
    let n = 5;
    let l = known_factor(n);
    let spd = l.mul(&l.transpose());
    let tol = 2e-4;
    // Close to `expected` where it is a number, NaN (not written) where it is NaN.
    let close = |got: &[f32], expected: &Mat, ld: usize| {
        for j in 0..expected.cols {
            for i in 0..expected.rows {
                let (g, e) = (got[i + j * ld] as f64, expected.at(i, j));
                if e.is_nan() {
                    assert!(g.is_nan(), "an entry that must not be written was: {g}");
                } else {
                    assert!((g - e).abs() < tol * (1.0 + e.abs()), "{g} against {e}");
                }
            }
        }
    };
    let ni = n as c_int;
    let mut info = -99;
    // SAFETY: every array holds what its dimensions and leading dimensions ask (work arrays
    // are generously sized above the reported needs).
    unsafe {
        // ?syevr: the 1-2-1 matrix.
        let mut t: Vec<f32> = Mat::from_fn(n, n, n, |i, j| match i.abs_diff(j) {
            0 => 2.0,
            1 => -1.0,
            _ => 0.0,
        })
        .to_f32();
        let (mut w, mut z, mut isuppz, mut m) =
            (vec![0f32; n], vec![0f32; n * n], vec![0; 2 * n], 0);
        let (mut work, mut iwork) = (vec![0f32; 64 * n], vec![0; 16 * n]);
        ssyevr_(
            &ch(b'V'),
            &ch(b'A'),
            &ch(b'U'),
            &ni,
            t.as_mut_ptr(),
            &ni,
            &0.0,
            &0.0,
            &0,
            &0,
            &-1.0,
            &mut m,
            w.as_mut_ptr(),
            z.as_mut_ptr(),
            &ni,
            isuppz.as_mut_ptr(),
            work.as_mut_ptr(),
            &(64 * ni),
            iwork.as_mut_ptr(),
            &(16 * ni),
            &mut info,
        );
        assert_eq!((info, m), (0, ni));
        let exact = Mat::from_fn(n, 1, n, |k, _| {
            2.0 - 2.0 * ((k + 1) as f64 * std::f64::consts::PI / (n + 1) as f64).cos()
        });
        close(&w, &exact, n);

        // ?potrf, ?potrs.
        let mut f = one_triangle(&spd, b'L', n).to_f32();
        spotrf_(&ch(b'L'), &ni, f.as_mut_ptr(), &ni, &mut info);
        assert_eq!(info, 0);
        close(
            &f,
            &Mat::from_fn(n, n, n, |i, j| if i >= j { l.at(i, j) } else { f64::NAN }),
            n,
        );
        let x = Mat::from_fn(n, 1, n, |i, _| i as f64 - 2.0);
        let mut b = spd.mul(&x).to_f32();
        spotrs_(
            &ch(b'L'),
            &ni,
            &1,
            f.as_ptr(),
            &ni,
            b.as_mut_ptr(),
            &ni,
            &mut info,
        );
        assert_eq!(info, 0);
        close(&b, &x, n);

        // ?gesv.
        let mut a = spd.to_f32();
        let mut b = spd.mul(&x).to_f32();
        let mut ipiv = vec![0; n];
        sgesv_(
            &ni,
            &1,
            a.as_mut_ptr(),
            &ni,
            ipiv.as_mut_ptr(),
            b.as_mut_ptr(),
            &ni,
            &mut info,
        );
        assert_eq!(info, 0);
        close(&b, &x, n);

        // ?gesdd, ?gesvd: a rotation times diag(4, 3, 2, 1, 0.5) has those singular values.
        let q = rotation(n);
        let values = [4.0, 3.0, 2.0, 1.0, 0.5];
        let sq = q.mul(&Mat::from_fn(
            n,
            n,
            n,
            |i, j| if i == j { values[i] } else { 0.0 },
        ));
        let expected = Mat::from_fn(n, 1, n, |i, _| values[i]);
        for divide in [true, false] {
            let mut a = sq.to_f32();
            let (mut s, mut u, mut vt) = (vec![0f32; n], vec![0f32; n * n], vec![0f32; n * n]);
            let (mut work, mut iwork) = (vec![0f32; 1024], vec![0; 8 * n]);
            if divide {
                sgesdd_(
                    &ch(b'S'),
                    &ni,
                    &ni,
                    a.as_mut_ptr(),
                    &ni,
                    s.as_mut_ptr(),
                    u.as_mut_ptr(),
                    &ni,
                    vt.as_mut_ptr(),
                    &ni,
                    work.as_mut_ptr(),
                    &1024,
                    iwork.as_mut_ptr(),
                    &mut info,
                );
            } else {
                sgesvd_(
                    &ch(b'S'),
                    &ch(b'S'),
                    &ni,
                    &ni,
                    a.as_mut_ptr(),
                    &ni,
                    s.as_mut_ptr(),
                    u.as_mut_ptr(),
                    &ni,
                    vt.as_mut_ptr(),
                    &ni,
                    work.as_mut_ptr(),
                    &1024,
                    &mut info,
                );
            }
            assert_eq!(info, 0);
            close(&s, &expected, n);
        }

        // ?gemm, ?gemv, ?symv, ?syrk, ?syr2k against the f64 products.
        let mut rng = Lcg(5);
        let (a, b) = (
            Mat::random(&mut rng, n, n, n),
            Mat::random(&mut rng, n, n, n),
        );
        let (af, bf) = (a.to_f32(), b.to_f32());
        let mut c = vec![f32::NAN; n * n];
        sgemm_(
            &ch(b'T'),
            &ch(b'N'),
            &ni,
            &ni,
            &ni,
            &1.0,
            af.as_ptr(),
            &ni,
            bf.as_ptr(),
            &ni,
            &0.0,
            c.as_mut_ptr(),
            &ni,
        );
        close(&c, &a.transpose().mul(&b), n);
        let x = Mat::from_fn(n, 1, n, |i, _| 1.0 - 0.3 * i as f64);
        let xf = x.to_f32();
        let mut y = vec![f32::NAN; n];
        sgemv_(
            &ch(b'N'),
            &ni,
            &ni,
            &1.0,
            af.as_ptr(),
            &ni,
            xf.as_ptr(),
            &1,
            &0.0,
            y.as_mut_ptr(),
            &1,
        );
        close(&y, &a.mul(&x), n);
        let spdf = one_triangle(&spd, b'U', n).to_f32();
        ssymv_(
            &ch(b'U'),
            &ni,
            &1.0,
            spdf.as_ptr(),
            &ni,
            xf.as_ptr(),
            &1,
            &0.0,
            y.as_mut_ptr(),
            &1,
        );
        close(&y, &spd.mul(&x), n);
        let upper =
            |m: Mat| Mat::from_fn(n, n, n, |i, j| if i <= j { m.at(i, j) } else { f64::NAN });
        let mut c = vec![f32::NAN; n * n];
        ssyrk_(
            &ch(b'U'),
            &ch(b'N'),
            &ni,
            &ni,
            &1.0,
            af.as_ptr(),
            &ni,
            &0.0,
            c.as_mut_ptr(),
            &ni,
        );
        close(&c, &upper(a.mul(&a.transpose())), n);
        let mut c = vec![f32::NAN; n * n];
        ssyr2k_(
            &ch(b'U'),
            &ch(b'N'),
            &ni,
            &ni,
            &1.0,
            af.as_ptr(),
            &ni,
            bf.as_ptr(),
            &ni,
            &0.0,
            c.as_mut_ptr(),
            &ni,
        );
        let (ab, ba) = (a.mul(&b.transpose()), b.mul(&a.transpose()));
        close(
            &c,
            &upper(Mat::from_fn(n, n, n, |i, j| ab.at(i, j) + ba.at(i, j))),
            n,
        );
    }
}

// ---- determinism ------------------------------------------------------------------------

#[test]
fn the_same_call_twice_gives_bit_identical_results() {
    let n = 9;
    let mut rng = Lcg(6);
    let r = Mat::random(&mut rng, n, n, n);
    let sym = Mat::from_fn(n, n, n, |i, j| r.at(i, j) + r.at(j, i));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let eigen = || syevr(b'V', b'U', &mut one_triangle(&sym, b'U', n));
    let (first, second) = (eigen(), eigen());
    assert_eq!(bits(&first.w), bits(&second.w));
    assert_eq!(bits(&first.z.data), bits(&second.z.data));
    let (first, second) = (svd(true, &r), svd(true, &r));
    assert_eq!(bits(&first.s), bits(&second.s));
    assert_eq!(bits(&first.u.data), bits(&second.u.data));
    assert_eq!(bits(&first.vt.data), bits(&second.vt.data));
}
