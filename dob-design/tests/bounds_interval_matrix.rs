//! Guaranteed eigenvalue and norm bounds of interval matrices (controller.md §5, §6, §6b):
//! containment (every member's eigenvalues and norm inside the bounds), tightness (the bounds
//! not far from the members), exact closed forms, and degenerate inputs.

mod common;

use common::{proptest_config, Rng};
use dob_design::bounds::enclosure::interval_matrix::{
    is_positive_definite, lambda_max_upper, lambda_min_lower, spectral_norm_upper, IntervalMatrix,
    SymmetricIntervalMatrix, SymmetryError,
};
use dob_design::expr::Interval;
use nalgebra::{DMatrix, DVector, SymmetricEigen, SVD};
use proptest::prelude::*;

const EPS: f64 = f64::EPSILON;

/// Eigenvalues of a symmetric float matrix (nalgebra, with an iteration limit: its unlimited
/// solver can loop forever on matrices with zero rows, which the integer examples have).
fn eigenvalues(m: &DMatrix<f64>) -> DVector<f64> {
    let sweeps = 30 * m.nrows().max(1);
    SymmetricEigen::try_new(m.clone(), EPS, sweeps)
        .expect("the symmetric eigensolver converges")
        .eigenvalues
}

/// Largest singular value of a float matrix (nalgebra).
fn sigma_max(m: &DMatrix<f64>) -> f64 {
    SVD::try_new(m.clone(), false, false, EPS, 30 * m.nrows().max(m.ncols()))
        .expect("the SVD converges")
        .singular_values
        .max()
}

/// The error of nalgebra's eigenvalues and singular values: backward-stable solvers are exact
/// for a matrix within p(n)·ε·‖A‖₂ of A; p(n) = 4(n + 1) is a generous choice, and ‖A‖_F ≥ ‖A‖₂.
fn solver_error(m: &DMatrix<f64>) -> f64 {
    4.0 * (m.nrows().max(m.ncols()) + 1) as f64 * EPS * m.norm()
}

/// What the verification of a float eigenvalue may give away: nalgebra's error plus the
/// margin of the accepted candidate, (n + 1)·ε·‖B‖_F·4^k after k failed candidates.
fn verification_slack(m: &DMatrix<f64>, failed_candidates: i32) -> f64 {
    solver_error(m) + 4f64.powi(failed_candidates) * (m.nrows() + 1) as f64 * EPS * m.norm()
}

/// Failed candidates allowed for point matrices with exactly known spectra: at most one, so
/// the bounds are within a few ulps·n·‖A‖ of the exact eigenvalues.
const POINT_FAILURES: i32 = 1;

/// Failed candidates allowed for random matrices: five (the module documents at most four over
/// random matrices of n ≤ 20, the worst being nearly singular and well scaled).
const RANDOM_FAILURES: i32 = 5;

/// What bounding ‖A‖₂ = √λmax(AᵀA) of a point matrix A may give away: the Gram enclosure is
/// 2nε·(|A|ᵀ|A|) wide entrywise (n products and n − 1 sums of one ulp each), of spectral norm
/// ≤ 2nε‖A‖_F², plus the verification slack of λmax; a slack s on σ² is s/(2σ) on σ.
fn norm_slack(a: &DMatrix<f64>, failed_candidates: i32) -> f64 {
    let gram = a.transpose() * a;
    let width = 2.0 * a.nrows() as f64 * EPS * a.norm_squared();
    (verification_slack(&gram, failed_candidates) + width) / (2.0 * sigma_max(a)).max(1e-300)
}

fn symmetric_point(m: &DMatrix<f64>) -> SymmetricIntervalMatrix {
    SymmetricIntervalMatrix::try_from(IntervalMatrix::from_point(m)).expect("symmetric")
}

/// Q = I − (2/n)·11ᵀ, the Householder reflector of the all-ones vector: symmetric, orthogonal,
/// with entries 1 − 2/n and −2/n exact in binary for n a power of two.
fn householder(n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |i, j| f64::from(u8::from(i == j)) - 2.0 / n as f64)
}

/// A = Q·diag(λ)·Q with dyadic λ: for the examples (λ multiples of 2⁻¹⁰ below 2¹⁰, Q entries
/// multiples of 2⁻³) every product and partial sum is a multiple of 2⁻¹⁶ below 2¹⁴, exact in
/// f64, so λ are the exact eigenvalues of the float matrix A.
fn with_eigenvalues(lambda: &[f64]) -> DMatrix<f64> {
    let q = householder(lambda.len());
    &q * DMatrix::from_diagonal(&DVector::from_column_slice(lambda)) * &q
}

// ---------------------------------------------------------------------------------------------
// Point matrices with exact eigenvalues and singular values
// ---------------------------------------------------------------------------------------------

/// Bounds on the correct side of the exact extreme eigenvalues and within the verification
/// slack of them, for spectra from 2⁻¹⁰ to 2¹⁰ with both signs.
#[test]
fn point_matrices_with_exact_spectra() {
    let spectra: [Vec<f64>; 4] = [
        vec![1.0, 2.0, 3.0, 4.0],
        vec![-0.5, 0.25, 8.0, 1024.0],
        // 2⁻¹⁰ … 2¹⁰, sixteen distinct powers of two.
        (0..16).map(|k| 2f64.powi(4 * k / 3 - 10)).collect(),
        (0..16).map(|k| f64::from(k) - 5.5).collect(),
    ];
    for lambda in &spectra {
        let a = with_eigenvalues(lambda);
        let lo = lambda.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = lambda.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let slack = verification_slack(&a, POINT_FAILURES);
        let (lower, upper) = (
            lambda_min_lower(&symmetric_point(&a)),
            lambda_max_upper(&symmetric_point(&a)),
        );
        assert!(
            lower <= lo && lower >= lo - slack,
            "λmin {lo}: bound {lower}, slack {slack}"
        );
        assert!(
            upper >= hi && upper <= hi + slack,
            "λmax {hi}: bound {upper}, slack {slack}"
        );
        let norm = lo.abs().max(hi.abs());
        let norm_bound = spectral_norm_upper(&IntervalMatrix::from_point(&a));
        assert!(
            norm_bound >= norm && norm_bound <= norm + norm_slack(&a, POINT_FAILURES),
            "‖A‖₂ {norm}: bound {norm_bound}"
        );
    }
}

/// Closed forms of 2×2 matrices [[a, b], [b, c]]: λ = (a + c)/2 ± √(((a − c)/2)² + b²),
/// integers for Pythagorean triples. [[8, 4], [4, 2]] is singular (λ = 10, 0), so it must not
/// be declared positive definite; [[−7, 24], [24, 7]] has λ = ±25.
#[test]
fn two_by_two_closed_forms() {
    for (m, lo, hi) in [
        ([[9.0, 4.0], [4.0, 3.0]], 1.0, 11.0),
        ([[8.0, 4.0], [4.0, 2.0]], 0.0, 10.0),
        ([[-7.0, 24.0], [24.0, 7.0]], -25.0, 25.0),
    ] {
        let a = DMatrix::from_fn(2, 2, |i, j| m[i][j]);
        let s = symmetric_point(&a);
        let slack = verification_slack(&a, POINT_FAILURES);
        let (lower, upper) = (lambda_min_lower(&s), lambda_max_upper(&s));
        assert!(lower <= lo && lower >= lo - slack, "{m:?}: λmin {lower}");
        assert!(upper >= hi && upper <= hi + slack, "{m:?}: λmax {upper}");
        assert_eq!(is_positive_definite(&s), lo > 0.0, "{m:?}");
    }
}

/// A = Q·diag(σ)·P with Q the 4×4 Householder reflector and P a permutation has the singular
/// values σ exactly (the entries ±σ/2, ±σ/4... are exact). Column j of A is σ_{j−1}·Q e_{j−1}
/// (indices mod 4), so its columns 2 and 0 are orthogonal with norms σ₁ = 6 and σ₃ = 0.125: the
/// 4×2 matrix of those columns has ‖·‖₂ = 6 too.
#[test]
fn spectral_norm_of_exact_singular_values() {
    let sigma = [0.75, 6.0, 2.5, 0.125];
    let q = householder(4);
    let p = DMatrix::from_fn(4, 4, |i, j| f64::from(u8::from(j == (i + 1) % 4)));
    let a = &q * DMatrix::from_diagonal(&DVector::from_column_slice(&sigma)) * &p;
    let keep = DMatrix::from_fn(4, 2, |i, j| f64::from(u8::from(i == [2, 0][j])));
    let columns = &a * &keep;
    for (m, exact) in [(&a, 6.0), (&columns, 6.0)] {
        let b = spectral_norm_upper(&IntervalMatrix::from_point(m));
        let slack = norm_slack(m, POINT_FAILURES);
        assert!(
            b >= exact && b <= exact + slack,
            "‖A‖₂ = {exact}: bound {b}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Random interval matrices: containment and tightness
// ---------------------------------------------------------------------------------------------

/// How the radii of a random interval matrix are drawn.
#[derive(Clone, Copy, Debug)]
enum Radii {
    /// Some entries exact, others with an absolute radius up to 0.3 (before scaling).
    Mixed,
    /// Every entry with a positive radius (R irreducible).
    Positive,
    /// A relative radius ρ·|c|.
    Relative(f64),
}

/// A random symmetric interval matrix of dimension 1..=7: centres uniform in [−1, 1] plus a
/// random diagonal shift (definite, indefinite or near-singular), congruently scaled by
/// diag(s) with s over three decades, so that the scaled route matters.
fn random_symmetric(rng: &mut Rng, radii: Radii) -> SymmetricIntervalMatrix {
    let n = 1 + rng.index(7);
    let scale: Vec<f64> = (0..n).map(|_| 10f64.powf(rng.uniform(-1.5, 1.5))).collect();
    let shift = rng.uniform(-1.0, 3.0);
    let centre = DMatrix::from_fn(n, n, |_, _| rng.uniform(-1.0, 1.0));
    let radius = DMatrix::from_fn(n, n, |_, _| match radii {
        Radii::Mixed if rng.chance(0.3) => 0.0,
        Radii::Mixed => rng.uniform(0.0, 0.3),
        Radii::Positive => rng.uniform(0.01, 0.3),
        Radii::Relative(_) => 0.0,
    });
    SymmetricIntervalMatrix::from_lower_fn(n, |i, j| {
        let s = scale[i] * scale[j];
        let c = s * (centre[(i, j)] + if i == j { shift + n as f64 / 2.0 } else { 0.0 });
        let r = match radii {
            Radii::Relative(rho) => rho * c.abs(),
            _ => s * radius[(i, j)],
        };
        Interval::new(c - r, c + r)
    })
}

/// A random n×m interval matrix, 1..=5 each way, entries in [−2, 2] ± up to 0.3, some exact.
fn random_general(rng: &mut Rng, positive_radii: bool) -> IntervalMatrix {
    let (n, m) = (1 + rng.index(5), 1 + rng.index(5));
    IntervalMatrix::from_fn(n, m, |_, _| {
        let c = rng.uniform(-2.0, 2.0);
        let r = if positive_radii {
            rng.uniform(0.01, 0.3)
        } else if rng.chance(0.3) {
            0.0
        } else {
            rng.uniform(0.0, 0.3)
        };
        Interval::new(c - r, c + r)
    })
}

/// A point of the interval: an end (vertex members) or a uniform interior point.
fn point_in(rng: &mut Rng, x: Interval, vertex: bool) -> f64 {
    match (vertex, rng.chance(0.5)) {
        (true, true) => x.lo,
        (true, false) => x.hi,
        (false, _) => rng.uniform(x.lo, x.hi).clamp(x.lo, x.hi),
    }
}

/// The midpoint and `count` further members of a symmetric interval matrix, half of them
/// vertices.
fn symmetric_members(
    rng: &mut Rng,
    a: &SymmetricIntervalMatrix,
    count: usize,
) -> Vec<DMatrix<f64>> {
    let n = a.dim();
    let mut members = vec![a.midpoint()];
    for k in 0..count {
        let mut m = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..=i {
                m[(i, j)] = point_in(rng, a.get(i, j), k % 2 == 0);
                m[(j, i)] = m[(i, j)];
            }
        }
        members.push(m);
    }
    members
}

/// The midpoint and `count` further members of a general interval matrix.
fn general_members(rng: &mut Rng, a: &IntervalMatrix, count: usize) -> Vec<DMatrix<f64>> {
    let mut members = vec![a.midpoint()];
    for k in 0..count {
        members.push(DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| {
            point_in(rng, a.get(i, j), k % 2 == 0)
        }));
    }
    members
}

proptest! {
    #![proptest_config(proptest_config(256))]

    /// Every member's eigenvalues lie in [lambda_min_lower, lambda_max_upper], up to
    /// nalgebra's own error on the member.
    #[test]
    fn eigenvalues_of_members_lie_inside(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let a = random_symmetric(&mut rng, Radii::Mixed);
        let (lower, upper) = (lambda_min_lower(&a), lambda_max_upper(&a));
        prop_assert!(lower <= upper, "[{lower}, {upper}]");
        for m in symmetric_members(&mut rng, &a, 24) {
            let e = eigenvalues(&m);
            let tol = solver_error(&m);
            prop_assert!(e.min() >= lower - tol, "member λmin {} < bound {lower}", e.min());
            prop_assert!(e.max() <= upper + tol, "member λmax {} > bound {upper}", e.max());
        }
    }

    /// Every member's σmax is at most spectral_norm_upper, up to nalgebra's error.
    #[test]
    fn norms_of_members_lie_inside(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let a = random_general(&mut rng, false);
        let bound = spectral_norm_upper(&a);
        for m in general_members(&mut rng, &a, 24) {
            prop_assert!(sigma_max(&m) <= bound + solver_error(&m), "member ‖A‖₂ {} > bound {bound}", sigma_max(&m));
        }
    }

    /// Tightness: the midpoint is a member, and the Weyl route alone is within ‖R‖₂ of its
    /// λmin (the ‖R‖₂ bound is within a factor 2 of the true one once R is positive and the
    /// power iteration has converged). So the sampled extreme eigenvalues are within
    /// 2‖R‖₂ (nalgebra's SVD of the radius) plus the verification slack of the bounds.
    #[test]
    fn eigenvalue_bounds_are_within_twice_the_radius(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let a = random_symmetric(&mut rng, Radii::Positive);
        let (lower, upper) = (lambda_min_lower(&a), lambda_max_upper(&a));
        let members = symmetric_members(&mut rng, &a, 24);
        let sampled_min = members.iter().map(|m| eigenvalues(m).min()).fold(f64::INFINITY, f64::min);
        let sampled_max = members.iter().map(|m| eigenvalues(m).max()).fold(f64::NEG_INFINITY, f64::max);
        let allowed = 2.0 * sigma_max(&a.radius()) + verification_slack(&a.midpoint(), RANDOM_FAILURES);
        prop_assert!(sampled_min - lower <= allowed, "λmin gap {} > {allowed}", sampled_min - lower);
        prop_assert!(upper - sampled_max <= allowed, "λmax gap {} > {allowed}", upper - sampled_max);
    }

    /// The same for the spectral norm: ‖A_c‖₂ ≤ sampled max, bound ≤ ‖A_c‖₂ + ‖R‖₂ bound.
    #[test]
    fn norm_bound_is_within_twice_the_radius(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let a = random_general(&mut rng, true);
        let bound = spectral_norm_upper(&a);
        let sampled = general_members(&mut rng, &a, 24).iter().map(sigma_max).fold(0.0, f64::max);
        let allowed = 2.0 * sigma_max(&a.radius()) + norm_slack(&a.midpoint(), RANDOM_FAILURES);
        prop_assert!(bound - sampled <= allowed, "gap {} > {allowed}", bound - sampled);
    }

    /// Scaling: for a symmetric positive definite A_c with a relative radius ρ|A_c|, the scaled
    /// route proves λmin ≥ (μ − nρ)·min_i a_ii with μ = λmin(D A_c D), D = diag(a_ii)^{-1/2}:
    /// |D R D| = ρ|D A_c D| has entries ≤ ρ (Cauchy–Schwarz, |a_ij| ≤ √(a_ii a_jj)), so
    /// ‖DRD‖₂ ≤ nρ, and A_c − rΔ = D⁻¹(DA_cD − rI)D⁻¹ ⪰ (μ − r)·min_i a_ii·I. With ρ = μ/(4n)
    /// this is positive however badly A_c is scaled, while plain Weyl needs
    /// ‖R‖₂ < λmin(A_c), which fails once the diagonal spreads over decades.
    #[test]
    fn relative_radii_are_certified_at_any_scale(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let point = random_symmetric(&mut rng, Radii::Relative(0.0));
        let c = point.midpoint();
        let n = c.nrows();
        prop_assume!(eigenvalues(&c).min() > 0.0);
        let d = DVector::from_iterator(n, (0..n).map(|i| c[(i, i)].powf(-0.5)));
        let mu = eigenvalues(&DMatrix::from_fn(n, n, |i, j| d[i] * c[(i, j)] * d[j])).min();
        let rho = mu / (4.0 * n as f64);
        let a = SymmetricIntervalMatrix::from_lower_fn(n, |i, j| {
            let x = c[(i, j)];
            Interval::new(x - rho * x.abs(), x + rho * x.abs())
        });
        let guaranteed = (mu - n as f64 * rho) * c.diagonal().min();
        // The proof of the guarantee may give away the verification slack; skip the cases
        // where that leaves nothing to check.
        prop_assume!(guaranteed > 2.0 * verification_slack(&c, RANDOM_FAILURES));
        let lower = lambda_min_lower(&a);
        prop_assert!(lower >= guaranteed - verification_slack(&c, RANDOM_FAILURES), "{lower} < {guaranteed}");
        prop_assert!(is_positive_definite(&a));
    }

    /// A box that contains a singular member is never declared positive definite, and its
    /// λmin bound is ≤ 0. The member is an exact integer matrix of rank ≤ 2 < n
    /// (v vᵀ ± w wᵀ: positive semidefinite or indefinite), the radii random, some zero.
    #[test]
    fn a_singular_member_is_never_positive_definite(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let n = 3 + rng.index(5);
        let v: Vec<f64> = (0..n).map(|_| rng.index(7) as f64 - 3.0).collect();
        let w: Vec<f64> = (0..n).map(|_| rng.index(7) as f64 - 3.0).collect();
        let sign = if rng.chance(0.5) { 1.0 } else { -1.0 };
        let radius = if rng.chance(0.5) { 0.0 } else { 10f64.powf(rng.uniform(-12.0, 0.0)) };
        let a = SymmetricIntervalMatrix::from_lower_fn(n, |i, j| {
            let s = v[i] * v[j] + sign * w[i] * w[j];
            let (below, above) = (radius * rng.uniform(0.0, 1.0), radius * rng.uniform(0.0, 1.0));
            Interval::new(s - below, s + above)
        });
        prop_assert!(!is_positive_definite(&a));
        prop_assert!(lambda_min_lower(&a) <= 0.0);
    }
}

// ---------------------------------------------------------------------------------------------
// Interval operations: enclosure, checked with exact dyadic arithmetic
// ---------------------------------------------------------------------------------------------

/// Multiples of 1/8 in [−4, 4] and small integer point matrices: every product and sum in the
/// operations below is exact in f64, so a member's result computed in floating point is the
/// exact real result and must lie inside the computed interval, with no tolerance.
fn dyadic(rng: &mut Rng) -> f64 {
    (rng.index(65) as f64 - 32.0) / 8.0
}

fn dyadic_interval(rng: &mut Rng) -> Interval {
    let (a, b) = (dyadic(rng), dyadic(rng));
    Interval::new(a.min(b), a.max(b))
}

/// A dyadic point of the interval (its ends are multiples of 1/8, so some multiple of 1/8 is
/// inside).
fn dyadic_point_in(rng: &mut Rng, x: Interval) -> f64 {
    let steps = ((x.hi - x.lo) * 8.0) as usize;
    x.lo + rng.index(steps + 1) as f64 / 8.0
}

fn contains_matrix(a: &IntervalMatrix, m: &DMatrix<f64>) -> bool {
    (0..m.nrows()).all(|i| (0..m.ncols()).all(|j| a.get(i, j).contains(m[(i, j)])))
}

fn integer_matrix(rng: &mut Rng, n: usize, m: usize) -> DMatrix<f64> {
    DMatrix::from_fn(n, m, |_, _| rng.index(7) as f64 - 3.0)
}

proptest! {
    #![proptest_config(proptest_config(256))]

    #[test]
    fn operations_enclose_every_member(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let (n, m) = (1 + rng.index(4), 1 + rng.index(4));
        let a = IntervalMatrix::from_fn(n, m, |_, _| dyadic_interval(&mut rng));
        let b = IntervalMatrix::from_fn(n, m, |_, _| dyadic_interval(&mut rng));
        let s = SymmetricIntervalMatrix::from_lower_fn(n, |_, _| dyadic_interval(&mut rng));
        let square = IntervalMatrix::from_fn(n, n, |_, _| dyadic_interval(&mut rng));
        let p = integer_matrix(&mut rng, m, 3);
        let left = integer_matrix(&mut rng, 2, n);
        let k = 1 + rng.index(4);
        let t = integer_matrix(&mut rng, n, k);
        let scalar = dyadic(&mut rng);
        let sum = &a + &b;
        let scaled = &a * scalar;
        let product = &a * &p;
        let left_product = &left * &a;
        let congruence = s.congruence(&t);
        let gram = SymmetricIntervalMatrix::gram(&t);
        let sym = square.symmetric_part().expect("square");
        prop_assert!(contains_matrix(&gram, &(t.transpose() * &t)));
        for _ in 0..16 {
            let x = DMatrix::from_fn(n, m, |i, j| dyadic_point_in(&mut rng, a.get(i, j)));
            let y = DMatrix::from_fn(n, m, |i, j| dyadic_point_in(&mut rng, b.get(i, j)));
            let mut z = DMatrix::zeros(n, n);
            for i in 0..n {
                for j in 0..=i {
                    z[(i, j)] = dyadic_point_in(&mut rng, s.get(i, j));
                    z[(j, i)] = z[(i, j)];
                }
            }
            let u = DMatrix::from_fn(n, n, |i, j| dyadic_point_in(&mut rng, square.get(i, j)));
            prop_assert!(contains_matrix(&sum, &(&x + &y)));
            prop_assert!(contains_matrix(&scaled, &(&x * scalar)));
            prop_assert!(contains_matrix(&product, &(&x * &p)));
            prop_assert!(contains_matrix(&left_product, &(&left * &x)));
            prop_assert!(contains_matrix(&congruence, &(t.transpose() * &z * &t)));
            prop_assert!(contains_matrix(&sym, &((&u + u.transpose()) * 0.5)));
        }
    }

    /// On point operands the congruence is an enclosure of rounding error only. Each operation
    /// widens by one ulp (≤ ε·|value|) on each side: an entry of 𝐀T gains at most
    /// 2nε·(|A||T|)_kj of width from its n products and n − 1 sums, and the product with Tᵀ
    /// carries that and adds as much again, 4nε·(|T|ᵀ|A||T|)_ij to first order. Twice that is
    /// asserted (second-order terms), plus 1e-300 for the subnormal widening of exact zeros.
    #[test]
    fn congruence_of_points_is_tight(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let n = 1 + rng.index(6);
        let a = DMatrix::from_fn(n, n, |_, _| rng.uniform(-3.0, 3.0));
        let a = &a + a.transpose();
        let t = DMatrix::from_fn(n, n, |_, _| rng.uniform(-3.0, 3.0));
        let c = symmetric_point(&a).congruence(&t);
        let magnitude = t.abs().transpose() * a.abs() * t.abs();
        for i in 0..n {
            for j in 0..n {
                let width = c.get(i, j).width();
                prop_assert!(width <= 8.0 * n as f64 * EPS * magnitude[(i, j)] + 1e-300, "({i}, {j}): {width}");
            }
        }
    }

    /// [mid − rad, mid + rad] contains the interval in exact arithmetic (checked with TwoSum,
    /// since mid ± rad in floats could round inward), the midpoint lies inside, and the radius
    /// is the half width up to rounding: the midpoint is off the exact middle by up to an ulp
    /// of itself (≤ ε|mid|) and the radius is rounded up by an ulp of itself.
    #[test]
    fn midpoint_and_radius_cover_each_entry(lo in -1e300..1e300f64, w in prop_oneof![Just(0.0), 0.0..1e-300f64, 0.0..1.0f64, 0.0..1e300f64]) {
        let x = Interval::new(lo, (lo + w).max(lo));
        let a = IntervalMatrix::from_fn(1, 1, |_, _| x);
        let (c, r) = (a.midpoint()[(0, 0)], a.radius()[(0, 0)]);
        prop_assert!(x.contains(c));
        prop_assert!(at_least_difference(r, x.hi, c) && at_least_difference(r, c, x.lo));
        prop_assert!(r <= (x.hi / 2.0 - x.lo / 2.0) * (1.0 + 4.0 * EPS) + 2.0 * EPS * c.abs() + 1e-320);
    }
}

/// Whether r ≥ a − b in exact arithmetic: TwoSum gives a − b = s + e exactly.
fn at_least_difference(r: f64, a: f64, b: f64) -> bool {
    let s = a - b;
    let bb = s - a;
    let e = (a - (s - bb)) + (-b - bb);
    r > s || (r == s && e <= 0.0)
}

// ---------------------------------------------------------------------------------------------
// Unbounded, invalid and degenerate inputs
// ---------------------------------------------------------------------------------------------

fn diagonal_with(entries: [Interval; 3], off: Interval) -> SymmetricIntervalMatrix {
    SymmetricIntervalMatrix::from_lower_fn(3, |i, j| if i == j { entries[i] } else { off })
}

#[test]
fn a_whole_line_entry_gives_infinite_bounds() {
    let whole = Interval::new(f64::NEG_INFINITY, f64::INFINITY);
    let one = Interval::point(1.0);
    let a = SymmetricIntervalMatrix::from_lower_fn(
        3,
        |i, j| if (i, j) == (2, 0) { whole } else { one },
    );
    assert_eq!(lambda_min_lower(&a), f64::NEG_INFINITY);
    assert_eq!(lambda_max_upper(&a), f64::INFINITY);
    assert_eq!(spectral_norm_upper(&a), f64::INFINITY);
    assert!(!is_positive_definite(&a));
}

/// diag([1, ∞), 2, 3): every member has eigenvalues a₁₁ ≥ 1, 2 and 3, so λmin ≥ 1 is true and
/// provable (Gershgorin needs no midpoint), while λmax and the norm are unbounded.
#[test]
fn a_half_line_on_the_diagonal_keeps_a_finite_lower_bound() {
    let zero = Interval::point(0.0);
    let a = diagonal_with(
        [
            Interval::new(1.0, f64::INFINITY),
            Interval::point(2.0),
            Interval::point(3.0),
        ],
        zero,
    );
    let lower = lambda_min_lower(&a);
    assert!((1.0 - 4.0 * EPS..=1.0).contains(&lower), "{lower}");
    assert_eq!(lambda_max_upper(&a), f64::INFINITY);
    assert_eq!(spectral_norm_upper(&a), f64::INFINITY);
    assert!(is_positive_definite(&a));
}

/// Infinite and NaN point entries: no panic, and no finite bound where none is true.
#[test]
fn infinite_and_nan_points() {
    let mut m = DMatrix::from_element(2, 2, 1.0);
    m[(0, 1)] = f64::INFINITY;
    m[(1, 0)] = f64::INFINITY;
    let a = symmetric_point(&m);
    assert_eq!(lambda_min_lower(&a), f64::NEG_INFINITY);
    assert_eq!(lambda_max_upper(&a), f64::INFINITY);
    assert_eq!(spectral_norm_upper(&a), f64::INFINITY);
    m[(0, 1)] = f64::NAN;
    m[(1, 0)] = f64::NAN;
    let a = symmetric_point(&m);
    assert_eq!(a.get(0, 1), Interval::new(f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!(lambda_min_lower(&a), f64::NEG_INFINITY);
    assert!(!is_positive_definite(&a));
}

/// An entry written with lo > hi through the public fields is read as the whole line.
#[test]
fn an_invalid_interval_is_the_whole_line() {
    let bad = Interval { lo: 2.0, hi: 1.0 };
    let a = IntervalMatrix::from_fn(1, 1, |_, _| bad);
    assert_eq!(a.get(0, 0), Interval::new(f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!(spectral_norm_upper(&a), f64::INFINITY);
}

/// 1×1: [x − r, x + r] has exactly the eigenvalues x ± r at its ends.
#[test]
fn one_by_one() {
    for (x, r) in [(2.0, 0.5), (-3.0, 0.25), (1e-3, 0.0), (0.0, 1.0)] {
        let a = SymmetricIntervalMatrix::from_lower_fn(1, |_, _| Interval::new(x - r, x + r));
        let slack = verification_slack(&DMatrix::from_element(1, 1, x.abs() + r), POINT_FAILURES);
        let (lower, upper) = (lambda_min_lower(&a), lambda_max_upper(&a));
        assert!(
            lower <= x - r && lower >= x - r - slack,
            "{x} ± {r}: {lower}"
        );
        assert!(
            upper >= x + r && upper <= x + r + slack,
            "{x} ± {r}: {upper}"
        );
        let norm = spectral_norm_upper(&a);
        let exact = x.abs() + r;
        assert!(
            norm >= exact && norm <= exact + slack,
            "{x} ± {r}: ‖·‖ {norm}"
        );
        assert_eq!(is_positive_definite(&a), x - r > 0.0);
    }
}

/// The zero matrix: λ = 0, bounds on the right side and within subnormal rounding. The norm
/// bound is √ of a Gram enclosure a few subnormals wide, ~1e-162.
#[test]
fn zero_matrix() {
    let z = symmetric_point(&DMatrix::zeros(3, 3));
    let (lower, upper) = (lambda_min_lower(&z), lambda_max_upper(&z));
    assert!((-f64::MIN_POSITIVE..=0.0).contains(&lower), "{lower}");
    assert!((0.0..=f64::MIN_POSITIVE).contains(&upper), "{upper}");
    let norm = spectral_norm_upper(&z);
    assert!((0.0..1e-150).contains(&norm), "{norm}");
    assert!(!is_positive_definite(&z));
}

/// The empty matrix: min and max over no eigenvalues, norm 0, vacuously definite.
#[test]
fn empty_matrix() {
    let e = SymmetricIntervalMatrix::from_lower_fn(0, |_, _| Interval::point(1.0));
    assert_eq!(lambda_min_lower(&e), f64::INFINITY);
    assert_eq!(lambda_max_upper(&e), f64::NEG_INFINITY);
    assert_eq!(spectral_norm_upper(&e), 0.0);
    assert!(is_positive_definite(&e));
}

#[test]
fn symmetry_is_checked() {
    let rect = IntervalMatrix::from_point(&DMatrix::zeros(2, 3));
    assert_eq!(
        SymmetricIntervalMatrix::try_from(rect.clone()),
        Err(SymmetryError::NotSquare { rows: 2, cols: 3 })
    );
    assert_eq!(
        rect.symmetric_part(),
        Err(SymmetryError::NotSquare { rows: 2, cols: 3 })
    );
    let mut m = DMatrix::from_element(3, 3, 1.0);
    m[(2, 1)] = 2.0;
    assert_eq!(
        SymmetricIntervalMatrix::try_from(IntervalMatrix::from_point(&m)),
        Err(SymmetryError::NotSymmetric { row: 2, col: 1 })
    );
}
