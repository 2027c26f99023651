//! The momentum structure's certificate (controller.md §6c, §7) against independent facts:
//! the exact spectral radius of the observer's one-step map against the eigenvalues of the
//! 2×2 matrix, each condition on both sides of its threshold, and the decay rate against the
//! quadratic form (6m) itself at random states with the numeric reference's M(q).

mod common;

use common::examples::example;
use common::Rng;
use dob_design::certificate::{observer_map_radius, Certificate, ConditionName, MAP_MARGIN};
use dob_design::controller::{Gains, MomentumGains, MomentumValues};
use dob_design::design::{design, Analysis, DesignSettings};
use dob_design::rbd;
use dob_design::region::{Region, RegionSettings};
use dob_design::robot::Robot;
use dob_design::structure::Structure;
use nalgebra::{DMatrix, DVector, Matrix2, Vector3};

const RATE_HZ: f64 = 1000.0;

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

fn analysis(robot: &Robot) -> Analysis {
    let region = Region::new(robot, &RegionSettings::default()).expect("region");
    Analysis::new(
        robot,
        region,
        &gravity(),
        Structure::Momentum,
        20_000,
        24,
        &|_| {},
    )
}

/// Momentum gains with the same rate `a` on every joint and b = a²/4 unless given.
fn gains(n: usize, lambda: f64, k1: f64, a: f64, b: f64, epsilon: f64) -> Gains {
    Gains::Momentum(
        MomentumGains::new(MomentumValues {
            lambda: DMatrix::from_diagonal_element(n, n, lambda),
            k1,
            a: DMatrix::from_diagonal_element(n, n, a),
            b: DMatrix::from_diagonal_element(n, n, b),
            gamma: 0.5,
            alpha: 1.0,
            epsilon,
        })
        .expect("valid gains"),
    )
}

fn condition(c: &Certificate, name: ConditionName) -> bool {
    c.conditions
        .iter()
        .find(|k| k.name == name)
        .unwrap_or_else(|| panic!("the certificate checks {name}"))
        .holds
}

#[test]
fn the_observer_map_radius_is_the_largest_eigenvalue_modulus() {
    let mut rng = Rng::new(7);
    let h = 1.0 / RATE_HZ;
    for _ in 0..2000 {
        // h·a over (0, 5) and b from far below to far above a²/4: real and complex pairs,
        // stable and unstable.
        let a = rng.uniform(0.0, 5.0) / h;
        let b = a * a / 4.0 * rng.uniform(0.0, 3.0).powi(3);
        let map = Matrix2::new(1.0 - h * a, h, -h * b, 1.0);
        let exact = map
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        let bound = observer_map_radius(h, a, b);
        assert!(
            bound >= exact * (1.0 - 1e-12) && bound <= exact * (1.0 + 1e-9) + 1e-12,
            "h a = {}, h² b = {}: bound {bound} against the eigenvalues' {exact}",
            h * a,
            h * h * b
        );
    }
    // b = a²/4: the double root 1 − h a/2, stable exactly for h a < 4. At a double root the
    // discriminant's rounding (an ulp of 1) enters through its square root: √(2⁻⁵²) ≈ 1.5e-8.
    let double = observer_map_radius(h, 0.25 / h, 0.25 / h * 0.25 / h / 4.0);
    assert!((0.875..0.875 + 1e-7).contains(&double), "{double}");
    assert!(observer_map_radius(h, 4.0 / h, 4.0 / h * 4.0 / h / 4.0) >= 1.0 - 1e-12);
}

#[test]
fn the_exact_maps_refuse_rates_at_the_limits_of_section_7() {
    let robot = example("scara");
    let a = analysis(&robot);
    let n = robot.dof();
    let h = 1.0 / RATE_HZ;
    let certify = |g: &Gains| a.certify(&robot, g, RATE_HZ, 20_000);
    // h·a = 3.9 with b = a²/4: radius |1 − 1.95| = 0.95, stable; at h·a = 4 it is 1.
    let fast = 3.9 / h;
    assert!(condition(
        &certify(&gains(n, 20.0, 250.0, fast, fast * fast / 4.0, 1e-3)),
        ConditionName::ObserverMap
    ));
    let limit = 4.0 / h;
    let c = certify(&gains(n, 20.0, 250.0, limit, limit * limit / 4.0, 1e-3));
    assert!(!condition(&c, ConditionName::ObserverMap) && !c.holds);
    // The tracking loop: 1 − h k1 within 1 − MAP_MARGIN of the unit circle at h k1 = 2.
    assert!(!condition(
        &certify(&gains(n, 20.0, 2.0 / h, 250.0, 15625.0, 1e-3)),
        ConditionName::TrackingMap
    ));
    assert!(condition(
        &certify(&gains(
            n,
            20.0,
            (2.0 - 2.0 * MAP_MARGIN) / h * 0.999,
            250.0,
            15625.0,
            1e-3
        )),
        ConditionName::TrackingMap
    ));
}

/// (6m) holds exactly when Λm > ε/(4γ k1 Mm): gains with ε 1 % below that limit pass, 1 %
/// above fail, with the certified Mm of the analysis (which the scan of rbd confirms is
/// within 1 % of the true minimum, so the limit is the true one's to that precision).
#[test]
fn the_block_condition_flips_at_its_threshold() {
    let robot = example("scara");
    let a = analysis(&robot);
    let m_min = a.bounds.m_eig_min.certified;
    let mut rng = Rng::new(3);
    let scanned = (0..2000)
        .map(|_| {
            let q: Vec<f64> = a
                .region
                .joints()
                .iter()
                .map(|j| {
                    let range = j.q_interval();
                    rng.uniform(range.lo, range.hi)
                })
                .collect();
            rbd::mass_matrix(&robot, &q).symmetric_eigenvalues().min()
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        m_min <= scanned && m_min >= 0.99 * scanned,
        "Mm {m_min} against {scanned}"
    );
    let n = robot.dof();
    let (lambda, k1) = (20.0, 250.0);
    let limit = 4.0 * 0.5 * k1 * m_min * lambda;
    let certify = |epsilon: f64| {
        a.certify(
            &robot,
            &gains(n, lambda, k1, 250.0, 15625.0, epsilon),
            RATE_HZ,
            20_000,
        )
    };
    assert!(condition(
        &certify(0.99 * limit),
        ConditionName::MomentumBlock
    ));
    assert!(!condition(
        &certify(1.01 * limit),
        ConditionName::MomentumBlock
    ));
}

/// V̇ ≤ −2ρV₀ at random states: −V̇ from the quadratic form (6m) with M(q) from rbd, V₀ from
/// its definition, for the default design of each robot at its URDF limits.
#[test]
fn the_decay_rate_bounds_the_derivative_of_v_at_random_states() {
    let mut rng = Rng::new(11);
    for name in ["planar_2link", "scara", "panda_arm"] {
        let robot = example(name);
        let settings = DesignSettings {
            structure: Structure::Momentum,
            ..DesignSettings::default()
        };
        let d = design(&robot, &settings, &|_| {}).expect("a design");
        assert!(d.certificate.holds, "{name}: the default design holds");
        let rho = d.certificate.decay_rate;
        assert!(rho > 0.0);
        let Gains::Momentum(g) = &d.gains else {
            panic!("{name}: momentum gains");
        };
        let n = robot.dof();
        let mut tightest = f64::INFINITY;
        for _ in 0..500 {
            let q: Vec<f64> = d
                .analysis
                .region
                .joints()
                .iter()
                .map(|j| {
                    let range = j.q_interval();
                    rng.uniform(range.lo, range.hi)
                })
                .collect();
            let m = rbd::mass_matrix(&robot, &q);
            let (z1, z2, e) = (
                DVector::from_vec(rng.values(n, 1.0)),
                DVector::from_vec(rng.values(n, 1.0)),
                DVector::from_vec(rng.values(n, 1.0)),
            );
            let v0 = 0.5 * g.epsilon() * z1.norm_squared()
                + 0.5 * g.gamma() * z2.dot(&(&m * &z2))
                + 0.5 * g.alpha() * e.norm_squared();
            let minus_vdot = g.epsilon() * z1.dot(&(g.lambda() * &z1)) - g.epsilon() * z1.dot(&z2)
                + g.gamma() * g.k1() * z2.dot(&(&m * &z2))
                + g.alpha() * e.dot(&(g.a() * &e));
            let ratio = minus_vdot / (2.0 * v0);
            assert!(
                ratio >= rho * (1.0 - 1e-12),
                "{name}: −V̇/(2V₀) = {ratio} below ρ = {rho} at q = {q:?}"
            );
            tightest = tightest.min(ratio);
        }
        // Not vacuous: ρ is within a factor 3 of what random states reach.
        assert!(tightest <= 3.0 * rho, "{name}: ρ {rho} against {tightest}");
    }
}
