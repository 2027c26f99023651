//! The BLAS and LAPACK routines Clarabel's PSD cones call, in pure Rust: `?syevr`, `?potrf`,
//! `?potrs`, `?gesdd`, `?gesvd`, `?gesv`, `?gemv`, `?symv`, `?gemm`, `?syrk` and `?syr2k`, for
//! f64 (`d`) and f32 (`s`).
//!
//! Why. Clarabel reaches BLAS/LAPACK through the `blas` and `lapack` crates, which call the
//! Fortran symbols (`dsyevr_`, …) of whatever library is linked. A system OpenBLAS means a
//! machine with only cargo cannot build dob, and OpenBLAS picks its kernels by CPU, so the
//! gains' SDPs may end in different last bits on different machines. These routines are
//! sequential scalar code (nalgebra's `SymmetricEigen` and `SVD`, plain loops for the rest), no
//! threads, no run-time choice of kernels: the same call gives the same bits on every x86-64
//! machine with the same C library (the one libm call is `hypot`, in nalgebra's SVD). The
//! `openblas` feature links the system OpenBLAS instead, and leaves this module out.
//!
//! Contract. Each routine follows the LAPACK/BLAS documentation for what Clarabel uses:
//! column-major arrays with leading dimensions, only the `uplo` triangle of a symmetric matrix
//! read (or written), `trans` 'N' or 'T' ('C' is 'T' for reals), β = 0 meaning C (or y) is not
//! read, workspace queries (`lwork = -1`) answered in `work[0]`, INFO as LAPACK defines it
//! (−i when argument i is illegal). Options Clarabel never passes are rejected as illegal
//! arguments rather than approximated; each routine's doc says which. The routines allocate
//! their own workspace, so they need `lwork ≥ 1` only (`work[0]` receives the answer) and a
//! query answers 1. An illegal argument is reported as OpenBLAS's `xerbla` does, a line on
//! stderr, and the outputs are left untouched (the BLAS routines have no INFO).
//!
//! Structure. Each family's file has a safe, generic implementation on slices with explicit
//! dimensions and leading dimensions, and the `extern "C"` symbols ([`export`]) that check the
//! arguments and only then turn the caller's pointers into slices. `unsafe` stays at that
//! boundary: the Fortran convention passes every argument by pointer (no hidden string
//! lengths), and LAPACK's contract sizes each array by the dimensions and leading dimensions.
//!
//! The symbols are `#[no_mangle]`, so rustc links them into every binary that depends on
//! dob-design (the `dob` binary, the tests, the benches) without a reference from Rust code.

// The signatures are LAPACK's.
#![allow(clippy::too_many_arguments)]
#![deny(unsafe_op_in_unsafe_fn)]

mod cholesky;
mod eigen;
mod level2;
mod level3;
mod lu;
mod svd;

use std::ffi::{c_char, c_int};
use std::ops::{Index, IndexMut};

use nalgebra::RealField;

/// The scalars the routines are written for: f64 and f32.
trait Real: RealField + Copy {}

impl<T: RealField + Copy> Real for T {}

/// Writes the function once, with `Scalar` for the scalar, and exports it under the `d` name
/// for f64 and the `s` name for f32. Each copy lives in a module of its own name, where
/// `Scalar` is the type and `NAME` the symbol (for the `xerbla` message).
macro_rules! export {
    ($(#[$doc:meta])* fn $d:ident, $s:ident ($($arg:ident: $ty:ty),* $(,)?) $body:block) => {
        export!(@one f64, $d, [$(#[$doc])*], ($($arg: $ty),*) $body);
        export!(@one f32, $s, [$(#[$doc])*], ($($arg: $ty),*) $body);
    };
    (@one $real:ty, $name:ident, [$(#[$doc:meta])*], ($($arg:ident: $ty:ty),*) $body:block) => {
        mod $name {
            use super::*;
            type Scalar = $real;
            const NAME: &str = stringify!($name);
            $(#[$doc])*
            ///
            /// # Safety
            ///
            /// Every argument points to a valid value or array of the size LAPACK documents
            /// for the given dimensions and leading dimensions, and no output array overlaps
            /// another argument.
            #[no_mangle]
            pub unsafe extern "C" fn $name($($arg: $ty),*) $body
        }
    };
}
use export;

/// Which triangle of a symmetric matrix is stored (LAPACK's `uplo`).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Triangle {
    Upper,
    Lower,
}

impl Triangle {
    /// 'U' or 'L', either case, as LAPACK's `lsame`.
    fn parse(c: c_char) -> Option<Self> {
        match (c as u8).to_ascii_uppercase() {
            b'U' => Some(Self::Upper),
            b'L' => Some(Self::Lower),
            _ => None,
        }
    }

    /// Whether entry (i, j) lies in this triangle (the diagonal in both).
    fn holds(self, i: usize, j: usize) -> bool {
        match self {
            Self::Upper => i <= j,
            Self::Lower => i >= j,
        }
    }

    /// Where entry (i, j) of the symmetric matrix is stored: (i, j) itself when it lies in
    /// this triangle, else its mirror (j, i). For i ≥ j, also where a Cholesky factor keeps
    /// L(i, j): L itself in the lower triangle, U = Lᵀ in the upper.
    fn stored(self, i: usize, j: usize) -> (usize, usize) {
        if self.holds(i, j) {
            (i, j)
        } else {
            (j, i)
        }
    }
}

/// `trans`: 'N' for the matrix itself, 'T' (or 'C', the same for reals) for its transpose.
fn parse_trans(c: c_char) -> Option<bool> {
    match (c as u8).to_ascii_uppercase() {
        b'N' => Some(false),
        b'T' | b'C' => Some(true),
        _ => None,
    }
}

/// The character option `c`, upper case (for the `job` arguments).
fn option(c: c_char) -> u8 {
    (c as u8).to_ascii_uppercase()
}

/// A dimension: `Ok(n)` when n ≥ 0, else the illegal argument at `position`.
fn dimension(n: c_int, position: c_int) -> Result<usize, c_int> {
    usize::try_from(n).map_err(|_| -position)
}

/// A leading dimension: `Ok(ld)` when ld ≥ max(1, rows), else the illegal argument at
/// `position`.
fn leading(ld: c_int, rows: usize, position: c_int) -> Result<usize, c_int> {
    match usize::try_from(ld) {
        Ok(ld) if ld >= rows.max(1) => Ok(ld),
        _ => Err(-position),
    }
}

/// A BLAS vector increment: anything but 0, else the illegal argument at `position`.
fn increment(inc: c_int, position: c_int) -> Result<isize, c_int> {
    if inc == 0 {
        Err(-position)
    } else {
        Ok(inc as isize)
    }
}

/// The checked arguments of routine `name`, or the negative INFO of the first illegal one,
/// reported as OpenBLAS's `xerbla` does (the reference one stops the program instead).
fn checked<A>(name: &str, args: Result<A, c_int>) -> Result<A, c_int> {
    args.inspect_err(|info| {
        eprintln!(
            " ** On entry to {} parameter number {} had an illegal value",
            name.trim_end_matches('_').to_ascii_uppercase(),
            -info
        )
    })
}

/// The number of elements from the first to the last of a `rows`×`cols` column-major matrix
/// with leading dimension `ld`: what a slice over it must hold.
fn span(rows: usize, cols: usize, ld: usize) -> usize {
    if rows == 0 || cols == 0 {
        0
    } else {
        ld * (cols - 1) + rows
    }
}

/// The number of elements from the first to the last of a BLAS vector of `len` elements with
/// increment `inc`.
fn vector_span(len: usize, inc: isize) -> usize {
    if len == 0 {
        0
    } else {
        1 + (len - 1) * inc.unsigned_abs()
    }
}

/// A column-major matrix, read only.
struct Mat<'a, T> {
    data: &'a [T],
    ld: usize,
}

impl<T: Copy> Mat<'_, T> {
    /// Entry (i, j) of the matrix, or of its transpose when `transposed` (BLAS's op(A)).
    fn op(&self, transposed: bool, i: usize, j: usize) -> T {
        if transposed {
            self[(j, i)]
        } else {
            self[(i, j)]
        }
    }
}

impl<T> Index<(usize, usize)> for Mat<'_, T> {
    type Output = T;
    fn index(&self, (i, j): (usize, usize)) -> &T {
        &self.data[i + j * self.ld]
    }
}

/// A column-major matrix, written in place.
struct MatMut<'a, T> {
    data: &'a mut [T],
    ld: usize,
}

impl<T> Index<(usize, usize)> for MatMut<'_, T> {
    type Output = T;
    fn index(&self, (i, j): (usize, usize)) -> &T {
        &self.data[i + j * self.ld]
    }
}

impl<T> IndexMut<(usize, usize)> for MatMut<'_, T> {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut T {
        &mut self.data[i + j * self.ld]
    }
}

/// Element `i` of a BLAS vector of `len` elements with increment `inc`: a negative increment
/// walks the array from its end.
fn strided(i: usize, len: usize, inc: isize) -> usize {
    let step = inc.unsigned_abs();
    if inc > 0 {
        i * step
    } else {
        (len - 1 - i) * step
    }
}

/// β·c, with β = 0 giving 0 whatever c holds (BLAS: C is then not read).
fn scaled<T: Real>(beta: T, c: T) -> T {
    if beta == T::zero() {
        T::zero()
    } else {
        beta * c
    }
}

/// The scalar argument behind `p`.
///
/// # Safety
///
/// `p` points to an initialised `T` (LAPACK passes every scalar by reference).
unsafe fn value<T: Copy>(p: *const T) -> T {
    // SAFETY: the caller's contract above.
    unsafe { *p }
}

/// Writes INFO.
///
/// # Safety
///
/// `info` points to an integer the caller owns.
unsafe fn set_info(info: *mut c_int, code: c_int) {
    // SAFETY: the caller's contract above.
    unsafe { *info = code }
}

/// The stored shape of a matrix whose op(·) is `rows`×`cols`: that, or `cols`×`rows` when
/// `transposed`.
fn stored_shape(transposed: bool, rows: usize, cols: usize) -> (usize, usize) {
    if transposed {
        (cols, rows)
    } else {
        (rows, cols)
    }
}

/// The `rows`×`cols` column-major matrix at `p` with leading dimension `ld`, read only.
///
/// # Safety
///
/// Unless the matrix is empty, `p` points to an LD×COLS array (at least [`span`] initialised
/// elements), not written through any other pointer while the view lives.
unsafe fn matrix<'a, T>(p: *const T, (rows, cols): (usize, usize), ld: usize) -> Mat<'a, T> {
    Mat {
        // SAFETY: the caller's contract above.
        data: unsafe { array(p, span(rows, cols, ld)) },
        ld,
    }
}

/// The `rows`×`cols` column-major matrix at `p` with leading dimension `ld`, written in place.
///
/// # Safety
///
/// Unless the matrix is empty, `p` points to an LD×COLS array (at least [`span`] initialised
/// elements), not accessed through any other pointer while the view lives.
unsafe fn matrix_mut<'a, T>(p: *mut T, (rows, cols): (usize, usize), ld: usize) -> MatMut<'a, T> {
    MatMut {
        // SAFETY: the caller's contract above.
        data: unsafe { array_mut(p, span(rows, cols, ld)) },
        ld,
    }
}

/// The slice of `len` elements at `p`; empty (and `p` not touched) when `len` is 0, so that a
/// caller may pass any pointer for an empty array.
///
/// # Safety
///
/// When `len > 0`, `p` points to `len` initialised elements, not written through any other
/// pointer while the slice lives.
unsafe fn array<'a, T>(p: *const T, len: usize) -> &'a [T] {
    if len == 0 {
        &[]
    } else {
        // SAFETY: the caller's contract above.
        unsafe { std::slice::from_raw_parts(p, len) }
    }
}

/// The mutable slice of `len` elements at `p`; empty when `len` is 0.
///
/// # Safety
///
/// When `len > 0`, `p` points to `len` initialised elements, not accessed through any other
/// pointer while the slice lives.
unsafe fn array_mut<'a, T>(p: *mut T, len: usize) -> &'a mut [T] {
    if len == 0 {
        &mut []
    } else {
        // SAFETY: the caller's contract above.
        unsafe { std::slice::from_raw_parts_mut(p, len) }
    }
}
