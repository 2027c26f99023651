//! The sampled estimates of Mm, MM, CM, sup‖Ṁ‖ and δ against independent computations:
//! dense scans of the textbook closed forms of the 2-link arm and the SCARA of
//! controller.md §9 (with every velocity vertex enumerated here), the §6b figures for the
//! SCARA's velocity ball, recomputation at the reported points on random robots, and
//! properties of the generic search.

mod common;

use std::f64::consts::PI;
use std::num::NonZeroUsize;

use common::examples::example;
use common::textbook::Scara;
use common::{limited_random_robot, Robot};
use dob_design::bounds::sampled::{
    sample_extremum, sampled_bounds, Estimate, Objective, SampledBounds, SamplingSettings, Sense,
    VelocityCoverage, VelocityShape, MAX_VERTICES,
};
use dob_design::rbd;
use dob_design::region::{Region, RegionSettings, SpeedLimits};
use nalgebra::{DMatrix, Matrix2};

/// Agreement asked of an estimate with a dense scan of a closed form, relative. The extrema of
/// both test robots are smooth in q2 (the only coordinate M depends on) or on the faces of the
/// box, which both the scan and the pattern search reach exactly. The scan (spacing ≤ 3.2e-4)
/// and the refinement (last step 2⁻¹⁶ of the width ≤ 1e-4) are then within half a step of the
/// optimum, and the value within ½|f''|·step² ≤ ½·10|f|·(3.2e-4)² = 5e-7·|f| of it, for the
/// trigonometric forms here whose |f''| is at most ~10|f| at the optimum.
const SCAN_TOL: f64 = 1e-6;

/// Points of the q2 scans (20 000 intervals, both ends and the midpoint included).
const SCAN: usize = 20_000;

fn assert_estimate(what: &str, got: &Estimate, expected: f64) {
    let err = (got.value - expected).abs();
    assert!(
        err <= SCAN_TOL * expected.abs(),
        "{what}: estimate {} vs scan {expected} (error {err:.2e}) at q = {:?}, q̇ = {:?}",
        got.value,
        got.q,
        got.qd
    );
}

/// λmin, λmax of the symmetric [[p, r], [r, s]].
fn eig2(m: &Matrix2<f64>) -> (f64, f64) {
    let mean = 0.5 * (m[(0, 0)] + m[(1, 1)]);
    let radius = (0.5 * (m[(0, 0)] - m[(1, 1)])).hypot(m[(0, 1)]);
    (mean - radius, mean + radius)
}

/// σmax of a 2×2 matrix: σ² = (‖A‖_F² + √(‖A‖_F⁴ − 4 det²)) / 2.
fn sigma_max2(m: &Matrix2<f64>) -> f64 {
    let f2 = m.norm_squared();
    let det = m.determinant();
    (0.5 * (f2 + (f2 * f2 - 4.0 * det * det).max(0.0).sqrt())).sqrt()
}

/// Every vertex of the box |q̇ᵢ| ≤ vᵢ (all 2ⁿ, no symmetry used).
fn all_vertices(speeds: &[f64]) -> Vec<Vec<f64>> {
    (0..1usize << speeds.len())
        .map(|mask| {
            speeds
                .iter()
                .enumerate()
                .map(|(j, v)| if mask >> j & 1 == 1 { -v } else { *v })
                .collect()
        })
        .collect()
}

/// [`SCAN`] + 1 evenly spaced points of [lo, hi], both ends included.
fn scan(lo: f64, hi: f64) -> impl Iterator<Item = f64> {
    (0..=SCAN).map(move |k| lo + (hi - lo) * k as f64 / SCAN as f64)
}

fn settings(samples: usize, refinements: usize, seed: u64) -> SamplingSettings {
    SamplingSettings {
        samples: NonZeroUsize::new(samples).unwrap(),
        refinements,
        seed,
        ..SamplingSettings::default()
    }
}

/// The planar 2-link arm of examples/urdf/README.md (m = 1 kg, l = 1 m, lc = 0.5 m, I = 1/12 kg·m²):
/// M = [[a + 2b c2, d + b c2], [d + b c2, d]], textbook C = h [[q̇2, q̇1 + q̇2], [−q̇1, 0]] with
/// h = −b s2, hence Ṁ = −b s2 q̇2 [[2, 1], [1, 0]].
#[test]
fn two_link_estimates_match_dense_scans_of_the_closed_forms() {
    let (m1, m2, l1, lc1, lc2, i1, i2) = (1.0, 1.0, 1.0, 0.5, 0.5, 1.0 / 12.0, 1.0 / 12.0);
    let a = i1 + i2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2);
    let b = m2 * l1 * lc2;
    let d = i2 + m2 * lc2 * lc2;
    let mass = |q2: f64| {
        let c2 = q2.cos();
        Matrix2::new(a + 2.0 * b * c2, d + b * c2, d + b * c2, d)
    };
    let robot = example("planar_2link");
    let region = Region::new(&robot, &RegionSettings::default()).unwrap();
    // URDF limits: ±π rad and 3 rad/s on both joints.
    let vertices = all_vertices(&[3.0, 3.0]);
    let (mut mm_min, mut mm_max, mut cm, mut mdot, mut delta) =
        (f64::INFINITY, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for q2 in scan(-PI, PI) {
        let m = mass(q2);
        let (lo, hi) = eig2(&m);
        mm_min = mm_min.min(lo);
        mm_max = mm_max.max(hi);
        let h = -b * q2.sin();
        let m_inv = m.try_inverse().unwrap();
        for v in &vertices {
            let c = Matrix2::new(h * v[1], h * (v[0] + v[1]), -h * v[0], 0.0);
            cm = cm.max(sigma_max2(&c));
            let md = Matrix2::new(2.0, 1.0, 1.0, 0.0) * (h * v[1]);
            let (lo, hi) = eig2(&md);
            mdot = mdot.max(lo.abs().max(hi.abs()));
            let (lo, hi) = eig2(&(m_inv * md * m_inv));
            delta = delta.max(lo.abs().max(hi.abs()));
        }
    }
    let got = sampled_bounds(&robot, &region, &SamplingSettings::default());
    assert_estimate("Mm", &got.m_eig_min, mm_min);
    assert_estimate("MM", &got.m_eig_max, mm_max);
    assert_estimate("CM", &got.c_norm_max, cm);
    assert_estimate("sup‖Ṁ‖", &got.mdot_norm_max, mdot);
    assert_estimate("δ", &got.minv_dot_norm_max, delta);
    // Two joints, norms even in q̇: the two vertices (3, 3) and (−3, 3) are all there is.
    assert_eq!(
        got.c_norm_max.velocities,
        VelocityCoverage::AllVertices { count: 2 }
    );
    assert_eq!(got.m_eig_min.velocities, VelocityCoverage::Ignored);
    assert_eq!(
        (got.m_eig_min.sense, got.m_eig_max.sense),
        (Sense::Min, Sense::Max)
    );
}

/// The SCARA's M, Ṁ and C of controller.md §9 from its grouped parameters p1…p5.
struct ScaraForms {
    scara: Scara,
    p: [f64; 5],
}

impl ScaraForms {
    fn paper() -> ScaraForms {
        let scara = Scara::paper();
        ScaraForms {
            scara,
            p: scara.grouped(),
        }
    }

    fn mass(&self, q2: f64) -> DMatrix<f64> {
        self.scara.mass(q2)
    }

    fn mass_rate(&self, q2: f64, qd2: f64) -> DMatrix<f64> {
        let k = -self.p[1] * q2.sin() * qd2;
        let mut m = DMatrix::zeros(4, 4);
        m[(0, 0)] = k;
        m[(0, 1)] = 0.5 * k;
        m[(1, 0)] = 0.5 * k;
        m
    }

    /// The textbook C of the arm part with b = ½p2 (h = −b s2); the quill and wrist add none.
    fn coriolis(&self, q2: f64, qd: &[f64]) -> DMatrix<f64> {
        let h = -0.5 * self.p[1] * q2.sin();
        let mut c = DMatrix::zeros(4, 4);
        c[(0, 0)] = h * qd[1];
        c[(0, 1)] = h * (qd[0] + qd[1]);
        c[(1, 0)] = -h * qd[0];
        c
    }
}

fn sym_norm(m: &DMatrix<f64>) -> f64 {
    m.symmetric_eigenvalues().amax()
}

fn scara_in_the_box() -> (Robot, Region) {
    let robot = example("scara");
    let settings = RegionSettings {
        qd_max: SpeedLimits::All(2.0),
        ..RegionSettings::default()
    };
    let region = Region::new(&robot, &settings).unwrap();
    (robot, region)
}

/// With |q̇ᵢ| ≤ 2 for every joint: the box values (CM about 11.0, larger than the ball's 7.9).
#[test]
fn scara_box_estimates_match_dense_scans_of_the_closed_forms() {
    let forms = ScaraForms::paper();
    let (robot, region) = scara_in_the_box();
    let vertices = all_vertices(&[2.0; 4]);
    let (mut mm_min, mut mm_max, mut cm, mut mdot, mut delta) =
        (f64::INFINITY, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    // URDF limits of joint 2: ±2.5 rad.
    for q2 in scan(-2.5, 2.5) {
        let m = forms.mass(q2);
        let eig = m.clone().symmetric_eigen().eigenvalues;
        mm_min = mm_min.min(eig.min());
        mm_max = mm_max.max(eig.max());
        let m_inv = m.try_inverse().unwrap();
        for v in &vertices {
            cm = cm.max(forms.coriolis(q2, v).singular_values().max());
            let md = forms.mass_rate(q2, v[1]);
            mdot = mdot.max(sym_norm(&md));
            delta = delta.max(sym_norm(&(&m_inv * md * &m_inv)));
        }
    }
    let got = sampled_bounds(&robot, &region, &SamplingSettings::default());
    assert_estimate("Mm", &got.m_eig_min, mm_min);
    assert_estimate("MM", &got.m_eig_max, mm_max);
    assert_estimate("CM", &got.c_norm_max, cm);
    assert_estimate("sup‖Ṁ‖", &got.mdot_norm_max, mdot);
    assert_estimate("δ", &got.minv_dot_norm_max, delta);
    // "About 11.0" for the box: within one unit of the last digit, as for the §6b figures.
    assert!((cm - 11.0).abs() < 0.1, "box CM {cm}");
}

/// A dynamics norm of the SCARA on the sphere ‖q̇‖₂ = 2, searched over the velocity box by
/// projecting q̇ radially onto the sphere (the maximum over the ball of a norm linear in q̇ is
/// on its boundary).
struct OnSphere<'a> {
    robot: &'a Robot,
    norm: fn(&Robot, &[f64], &[f64]) -> f64,
}

impl Objective for OnSphere<'_> {
    fn sense(&self) -> Sense {
        Sense::Max
    }

    fn velocity_shape(&self) -> VelocityShape {
        VelocityShape::Interior
    }

    fn at(&self, q: &[f64]) -> impl Fn(&[f64]) -> f64 {
        move |qd: &[f64]| {
            let scale = 2.0 / qd.iter().map(|v| v * v).sum::<f64>().sqrt();
            let on_sphere: Vec<f64> = qd.iter().map(|v| v * scale).collect();
            (self.norm)(self.robot, q, &on_sphere)
        }
    }
}

fn coriolis_norm(robot: &Robot, q: &[f64], qd: &[f64]) -> f64 {
    rbd::coriolis_matrix(robot, q, qd).singular_values().max()
}

fn mass_rate_norm(robot: &Robot, q: &[f64], qd: &[f64]) -> f64 {
    sym_norm(&rbd::mass_matrix_rate(robot, q, qd))
}

fn inverse_mass_rate_norm(robot: &Robot, q: &[f64], qd: &[f64]) -> f64 {
    let m_inv = rbd::mass_matrix(robot, q).try_inverse().unwrap();
    sym_norm(&(&m_inv * rbd::mass_matrix_rate(robot, q, qd) * &m_inv))
}

/// controller.md §6b: for ‖q̇‖ ≤ 2 rad/s, sampled Mm ≈ 0.057, MM ≈ 15.0, CM ≈ 7.9, δ ≈ 2.7,
/// sup‖Ṁ‖ ≈ 11.5. A figure given to k digits after "≈", rounded or truncated, lies within one
/// unit of its last digit of the value.
#[test]
fn scara_ball_estimates_reproduce_the_figures_of_section_6b() {
    let (robot, region) = scara_in_the_box();
    let sampling = SamplingSettings::default();
    // M does not depend on q̇: the box estimates are the ball's.
    let box_bounds = sampled_bounds(&robot, &region, &sampling);
    let ball = |norm| {
        sample_extremum(
            &region,
            &OnSphere {
                robot: &robot,
                norm,
            },
            &sampling,
        )
    };
    let cm = ball(coriolis_norm);
    assert_eq!(cm.velocities, VelocityCoverage::Box);
    let figures = [
        ("Mm", box_bounds.m_eig_min.value, 0.057, 0.001),
        ("MM", box_bounds.m_eig_max.value, 15.0, 0.1),
        ("CM", cm.value, 7.9, 0.1),
        ("δ", ball(inverse_mass_rate_norm).value, 2.7, 0.1),
        ("sup‖Ṁ‖", ball(mass_rate_norm).value, 11.5, 0.1),
    ];
    for (what, value, figure, unit) in figures {
        assert!(
            (value - figure).abs() < unit,
            "{what}: estimate {value} vs §6b figure {figure}"
        );
    }
    // The ball's CM independently: only q̇1, q̇2 enter C, which is then
    // ½p2 |s2| · ‖[[u2, u1 + u2], [−u1, 0]]‖ for u = (q̇1, q̇2), largest at |s2| = 1 and
    // ‖u‖ = 2: a scan of the direction of u, smooth at the optimum like the q2 scans.
    let p2 = ScaraForms::paper().p[1];
    let exact = scan(0.0, PI)
        .map(|t| {
            let (u1, u2) = (2.0 * t.cos(), 2.0 * t.sin());
            0.5 * p2 * sigma_max2(&Matrix2::new(u2, u1 + u2, -u1, 0.0))
        })
        .fold(0.0, f64::max);
    assert_estimate("ball CM", &cm, exact);
}

/// ‖A‖₂ by the SVD (the library uses eigenvalues).
fn norm2(a: &DMatrix<f64>) -> f64 {
    a.singular_values().max()
}

/// Every estimate is attained where it says: (q, q̇) lies in R and the quantity recomputed
/// there from the numeric reference, by other routes than the library's (C from
/// `rbd::coriolis_matrix` at q̇ itself, norms by the SVD, M⁻¹ by LU rather than Cholesky), is
/// the estimate up to rounding. An estimate of a maximum is therefore at most the maximum over
/// R, and one of a minimum at least the minimum. Rounding: sums of n terms and the n×n
/// eigen/singular value problems carry a few n ulps of the terms summed; the inverses add a
/// factor κ(M). 64 n ε of those scales (below) covers both with room and still catches any
/// error of the size of a wrong point or vertex.
#[test]
fn estimates_are_values_at_their_points_of_r_on_random_robots() {
    let eps = f64::EPSILON;
    for seed in 0..24 {
        let (robot, region) = limited_random_robot(7000 + seed, 1 + (seed as usize % 6));
        let n = robot.dof();
        let got = sampled_bounds(&robot, &region, &settings(32, 1, seed));
        let all = [
            &got.m_eig_min,
            &got.m_eig_max,
            &got.c_norm_max,
            &got.mdot_norm_max,
            &got.minv_dot_norm_max,
        ];
        for e in all {
            assert!(region.contains(&e.q, &e.qd), "seed {seed}: {e:?} outside R");
        }
        let q = &got.m_eig_min.q;
        let eig = rbd::mass_matrix(&robot, q).symmetric_eigenvalues();
        let tol = 64.0 * n as f64 * eps * eig.amax();
        assert!(
            (got.m_eig_min.value - eig.min()).abs() <= tol,
            "seed {seed}"
        );
        let eig = rbd::mass_matrix(&robot, &got.m_eig_max.q).symmetric_eigenvalues();
        assert!(
            (got.m_eig_max.value - eig.max()).abs() <= tol,
            "seed {seed}"
        );

        let (q, qd) = (&got.c_norm_max.q, &got.c_norm_max.qd);
        let columns = (0..n).map(|i| {
            let e: Vec<f64> = (0..n).map(|k| f64::from(u8::from(k == i))).collect();
            qd[i].abs() * rbd::coriolis_matrix(&robot, q, &e).norm()
        });
        let tol = 64.0 * n as f64 * eps * columns.sum::<f64>();
        let c = norm2(&rbd::coriolis_matrix(&robot, q, qd));
        assert!((got.c_norm_max.value - c).abs() <= tol, "seed {seed}: C");

        let (q, qd) = (&got.mdot_norm_max.q, &got.mdot_norm_max.qd);
        let scale: f64 = rbd::mass_matrix_derivatives(&robot, q)
            .iter()
            .zip(qd)
            .map(|(d, v)| v.abs() * d.norm())
            .sum();
        let mdot = norm2(&rbd::mass_matrix_rate(&robot, q, qd));
        assert!(
            (got.mdot_norm_max.value - mdot).abs() <= 64.0 * n as f64 * eps * scale,
            "seed {seed}: Ṁ"
        );

        let (q, qd) = (&got.minv_dot_norm_max.q, &got.minv_dot_norm_max.qd);
        let m = rbd::mass_matrix(&robot, q);
        let eig = m.symmetric_eigenvalues();
        let kappa = eig.max() / eig.min();
        let m_inv = m.try_inverse().unwrap();
        let scale: f64 = rbd::mass_matrix_derivatives(&robot, q)
            .iter()
            .zip(qd)
            .map(|(d, v)| v.abs() * d.norm())
            .sum::<f64>()
            / (eig.min() * eig.min());
        let delta = norm2(&(&m_inv * rbd::mass_matrix_rate(&robot, q, qd) * &m_inv));
        assert!(
            (got.minv_dot_norm_max.value - delta).abs() <= 64.0 * n as f64 * eps * kappa * scale,
            "seed {seed}: δ {} vs {delta}",
            got.minv_dot_norm_max.value
        );
    }
}

/// Refinement starts from the best sample and only accepts improvements: with the same
/// samples, refining never makes an estimate worse.
#[test]
fn refinement_never_worsens_an_estimate() {
    for seed in 0..8 {
        let (robot, region) = limited_random_robot(8000 + seed, 2 + seed as usize % 4);
        let raw = sampled_bounds(&robot, &region, &settings(24, 0, seed));
        let refined = sampled_bounds(&robot, &region, &settings(24, 2, seed));
        let scores = |b: &SampledBounds| {
            [
                -b.m_eig_min.value,
                b.m_eig_max.value,
                b.c_norm_max.value,
                b.mdot_norm_max.value,
                b.minv_dot_norm_max.value,
            ]
        };
        for (r, f) in scores(&raw).iter().zip(scores(&refined)) {
            assert!(f >= *r, "seed {seed}: refined {f} worse than sampled {r}");
        }
    }
}

#[test]
fn the_same_seed_gives_bit_identical_estimates() {
    let robot = example("gripper_mimic");
    let region = Region::new(&robot, &RegionSettings::default()).unwrap();
    let a = sampled_bounds(&robot, &region, &settings(64, 2, 11));
    let b = sampled_bounds(&robot, &region, &settings(64, 2, 11));
    assert_eq!(a, b);
    let other = sampled_bounds(&robot, &region, &settings(64, 2, 12));
    assert_ne!(a.c_norm_max.q, other.c_norm_max.q, "the seed is not used");
}

/// f(q, q̇) = Σ wᵢ q̇ᵢ + g(q): linear in q̇, not even. Its maximum over the velocity box is at
/// q̇ = (sign wᵢ · vᵢ), worth Σ |wᵢ| vᵢ, found at every q when all 2ⁿ vertices are tried.
struct Linear {
    w: Vec<f64>,
    sense: Sense,
}

impl Objective for Linear {
    fn sense(&self) -> Sense {
        self.sense
    }

    fn velocity_shape(&self) -> VelocityShape {
        VelocityShape::Vertices { even: false }
    }

    fn at(&self, q: &[f64]) -> impl Fn(&[f64]) -> f64 {
        let g = -q.iter().map(|x| x * x).sum::<f64>();
        move |qd: &[f64]| g + self.w.iter().zip(qd).map(|(w, v)| w * v).sum::<f64>()
    }
}

#[test]
fn a_linear_objective_reaches_its_vertex_in_both_senses() {
    let (_, region) = limited_random_robot(31, 5);
    let n = region.dof();
    let speeds: Vec<f64> = region.joints().iter().map(|j| j.qd_max()).collect();
    let w: Vec<f64> = (0..n).map(|i| [1.5, -0.7, 0.2, -2.0, 0.9][i % 5]).collect();
    let best: f64 = w.iter().zip(&speeds).map(|(w, v)| w.abs() * v).sum();
    let max = sample_extremum(
        &region,
        &Linear {
            w: w.clone(),
            sense: Sense::Max,
        },
        &SamplingSettings::default(),
    );
    assert_eq!(
        max.velocities,
        VelocityCoverage::AllVertices { count: 1 << n }
    );
    for i in 0..n {
        assert_eq!(max.qd[i], w[i].signum() * speeds[i], "{max:?}");
    }
    // g(q) = −‖q‖² is largest at q = 0, inside every range of `limited_random_robot`: the
    // value is Σ|wᵢ|vᵢ up to the refinement's last step in each coordinate, 2⁻¹⁶ of a width
    // ≤ 2π.
    assert!((max.value - best).abs() <= n as f64 * (2.0 * PI / 65536.0).powi(2));
    let min = sample_extremum(
        &region,
        &Linear {
            w: w.clone(),
            sense: Sense::Min,
        },
        &SamplingSettings::default(),
    );
    for i in 0..n {
        assert_eq!(min.qd[i], -w[i].signum() * speeds[i], "{min:?}");
    }
}

/// With more than [`MAX_VERTICES`] vertices a fixed subset is tried: still vertices of the
/// box, never better than the best vertex.
#[test]
fn many_joints_try_a_subset_of_vertices() {
    let (_, region) = limited_random_robot(41, 10);
    let n = region.dof();
    assert!(n >= 10, "dof {n}");
    let speeds: Vec<f64> = region.joints().iter().map(|j| j.qd_max()).collect();
    let w = vec![1.0; n];
    let objective = Linear {
        w,
        sense: Sense::Max,
    };
    let got = sample_extremum(&region, &objective, &settings(16, 1, 3));
    assert_eq!(
        got.velocities,
        VelocityCoverage::SomeVertices {
            count: MAX_VERTICES
        }
    );
    assert!(got.qd.iter().zip(&speeds).all(|(v, s)| v.abs() == *s));
    assert!(got.value <= speeds.iter().sum::<f64>());
    // A smaller vertex count gives a subset of that size, still of vertices of the box.
    let fewer = SamplingSettings {
        vertices: NonZeroUsize::new(64).unwrap(),
        ..settings(16, 1, 3)
    };
    let got = sample_extremum(&region, &objective, &fewer);
    assert_eq!(got.velocities, VelocityCoverage::SomeVertices { count: 64 });
    assert!(got.qd.iter().zip(&speeds).all(|(v, s)| v.abs() == *s));
    // A box of at most six joints has at most 64 vertices: all of them.
    let (_, region) = limited_random_robot(42, 6);
    let n = region.dof();
    let objective = Linear {
        w: vec![1.0; n],
        sense: Sense::Max,
    };
    let got = sample_extremum(&region, &objective, &fewer);
    assert_eq!(
        got.velocities,
        VelocityCoverage::AllVertices { count: 1 << n }
    );
}

/// An interior optimum in both q and q̇: −‖q − a‖² − ‖q̇ − b‖², largest (0) at (a, b), found to
/// the refinement's last step.
struct Bowl {
    a: Vec<f64>,
    b: Vec<f64>,
}

impl Objective for Bowl {
    fn sense(&self) -> Sense {
        Sense::Max
    }

    fn velocity_shape(&self) -> VelocityShape {
        VelocityShape::Interior
    }

    fn at(&self, q: &[f64]) -> impl Fn(&[f64]) -> f64 {
        let dq: f64 = q.iter().zip(&self.a).map(|(x, a)| (x - a).powi(2)).sum();
        move |qd: &[f64]| {
            -dq - qd
                .iter()
                .zip(&self.b)
                .map(|(x, b)| (x - b).powi(2))
                .sum::<f64>()
        }
    }
}

#[test]
fn an_interior_objective_is_searched_over_velocities_too() {
    let robot = example("scara");
    let region = Region::new(&robot, &RegionSettings::default()).unwrap();
    // Inside the SCARA's box: ±2.6, ±2.5, 0…0.2, ±π; speeds 3, 3, 0.5, 5.
    let bowl = Bowl {
        a: vec![0.4, -1.1, 0.05, 2.0],
        b: vec![-1.0, 2.5, 0.1, -4.0],
    };
    let got = sample_extremum(&region, &bowl, &SamplingSettings::default());
    assert_eq!(got.velocities, VelocityCoverage::Box);
    // Separable: each coordinate ends within half its last step (2⁻¹⁶ of a width ≤ 10).
    let step = 10.0 / 65536.0;
    for (x, a) in got
        .q
        .iter()
        .chain(&got.qd)
        .zip(bowl.a.iter().chain(&bowl.b))
    {
        assert!((x - a).abs() <= step, "{got:?}");
    }
    assert!(got.value <= 0.0 && got.value >= -8.0 * step * step);
}
