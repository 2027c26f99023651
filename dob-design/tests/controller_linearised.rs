//! The linearised one-step map of controller.md §7 against the controller itself: a
//! finite-difference Jacobian of one period of the actual `Controller`, driving a plant with
//! the same frozen M, C, G integrated over h by fine RK4, must equal `one_step_map`; and the
//! spectral radius separates gains that are stable at h from gains that are not.

mod common;

use common::examples::example;
use common::Rng;
use dob_design::controller::Structure;
use dob_design::controller::{
    one_step_map, spectral_radius, Coefficient, Controller, Dynamics, EffortLimits, GainValues,
    Gains, LinearisedError, MomentumGains, MomentumValues, Observer, ObserverState, Reference,
};
use dob_design::rbd;
use nalgebra::{DMatrix, DVector, Vector3};

const H: f64 = 1e-3;
const STRUCTURES: [Structure; 2] = [Structure::Paper, Structure::Weighted];
const OBSERVERS: [Observer; 2] = [Observer::TwoStage, Observer::StageOne];

/// A model with constant M, C, G: the frozen-coefficient plant of §7 as a [`Dynamics`].
#[derive(Clone)]
struct Frozen {
    m: DMatrix<f64>,
    c: DMatrix<f64>,
    g: DVector<f64>,
}

impl Frozen {
    /// M, C and G of an example robot at (q*, q̇*), from rbd.
    fn at(name: &str, q: &[f64], qd: &[f64]) -> Frozen {
        let robot = example(name);
        Frozen {
            m: rbd::mass_matrix(&robot, q),
            c: rbd::coriolis_matrix(&robot, q, qd),
            g: rbd::gravity_torques(&robot, q, &Vector3::new(0.0, 0.0, -9.81)),
        }
    }

    fn solve(&self, rhs: DVector<f64>) -> DVector<f64> {
        self.m
            .clone()
            .cholesky()
            .expect("M positive definite")
            .solve(&rhs)
    }

    /// One period of M q̈ = τ − C q̇ − G under the held `tau`: RK4 with 20 substeps. The rates
    /// of M⁻¹C are below 100 s⁻¹ here, so each substep's error (≈ (100·5e-5)⁵/120) is far
    /// below rounding: this is the exact discretisation, computed without a matrix exponential.
    fn plant_period(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        tau: &DVector<f64>,
    ) -> [DVector<f64>; 2] {
        let substeps = 20;
        let dt = H / substeps as f64;
        let acceleration = |v: &DVector<f64>| self.solve(tau - &self.c * v - &self.g);
        let (mut q, mut v) = (q.clone(), qd.clone());
        for _ in 0..substeps {
            let a1 = acceleration(&v);
            let v2 = &v + &a1 * (dt / 2.0);
            let a2 = acceleration(&v2);
            let v3 = &v + &a2 * (dt / 2.0);
            let a3 = acceleration(&v3);
            let v4 = &v + &a3 * dt;
            let a4 = acceleration(&v4);
            q += (&v + &v2 * 2.0 + &v3 * 2.0 + &v4) * (dt / 6.0);
            v += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0);
        }
        [q, v]
    }
}

impl Dynamics for Frozen {
    fn dof(&self) -> usize {
        self.m.nrows()
    }

    fn mass(&self, _q: &[f64]) -> DMatrix<f64> {
        self.m.clone()
    }

    fn reference_torque(
        &self,
        _q: &[f64],
        _qd: &[f64],
        qd_r: &[f64],
        qdd_r: &[f64],
    ) -> DVector<f64> {
        &self.m * DVector::from_column_slice(qdd_r)
            + &self.c * DVector::from_column_slice(qd_r)
            + &self.g
    }

    fn acceleration(&self, _q: &[f64], qd: &[f64], tau: &[f64], tau_hat: &[f64]) -> DVector<f64> {
        let qd = DVector::from_column_slice(qd);
        self.solve(
            DVector::from_column_slice(tau)
                - &self.c * qd
                - &self.g
                - DVector::from_column_slice(tau_hat),
        )
    }

    fn momentum_bias(&self, _q: &[f64], qd: &[f64]) -> DVector<f64> {
        self.c.transpose() * DVector::from_column_slice(qd) - &self.g
    }
}

/// A full symmetric positive definite matrix, scale·(I + A Aᵀ/n), A uniform in [−1, 1].
fn spd(rng: &mut Rng, n: usize, scale: f64) -> DMatrix<f64> {
    let a = DMatrix::from_fn(n, n, |_, _| rng.uniform(-1.0, 1.0));
    (DMatrix::identity(n, n) + &a * a.transpose() / n as f64) * scale
}

/// One period of the actual controller and the frozen plant, in the deviations of §7:
/// s = (e, ė, ζ − αL q̇_d, χ − K2 q̇_d) at t_k ↦ the same at t_k + h, for the reference q_d(t) =
/// `q_d0` + q̇_d t held with q̈_d = 0.
fn controller_period(
    frozen: &Frozen,
    gains: &Gains,
    observer: Observer,
    q_d0: &DVector<f64>,
    qd_d: &DVector<f64>,
    s: &DVector<f64>,
) -> DVector<f64> {
    let n = frozen.dof();
    let block = |k: usize| s.rows(k * n, n).into_owned();
    let equivalent = gains.frozen(&frozen.m);
    let alpha_l_qd = &equivalent.alpha_l * qd_d;
    let k2_qd = &equivalent.k2 * qd_d;
    let mut controller = Controller::new(
        frozen.clone(),
        gains.clone(),
        observer,
        EffortLimits::unlimited(n),
        H,
    )
    .expect("controller");
    controller
        .restore(ObserverState {
            zeta: &alpha_l_qd + block(2),
            chi: (observer == Observer::TwoStage).then(|| &k2_qd + block(3)),
        })
        .expect("state fits");
    let q = q_d0 + block(0);
    let qd = qd_d + block(1);
    let zero = DVector::zeros(n);
    let tau = controller
        .step(
            q.as_slice(),
            qd.as_slice(),
            &Reference {
                q: q_d0.as_slice(),
                qd: qd_d.as_slice(),
                qdd: zero.as_slice(),
            },
        )
        .expect("sizes");
    let [q_next, qd_next] = frozen.plant_period(&q, &qd, &tau);
    let after = controller.observer_state().expect("stepped");
    let mut next = vec![
        q_next - (q_d0 + qd_d * H),
        qd_next - qd_d,
        &after.zeta - alpha_l_qd,
    ];
    if let Some(chi) = &after.chi {
        next.push(chi - k2_qd);
    }
    DVector::from_iterator(s.len(), next.iter().flat_map(|v| v.iter().copied()))
}

/// The one-step map equals the Jacobian of [`controller_period`]. The period is affine in s
/// (frozen coefficients, no saturation), so central differences are exact for any step: δ = 1
/// keeps the rounding of the states involved (at most ≈ 1e4: K2 q̇_d, τ) at ε·1e4/δ ≈ 2e-12,
/// and the map's entries are compared to 1e-11 absolute, or 1e-11 of the entry when larger.
/// Zero deviation must map to zero (the equilibrium of §7's derivation), to the same tolerance.
#[test]
fn one_step_map_is_the_jacobian_of_the_controller_and_plant() {
    let mut rng = Rng::new(31);
    for (name, q_star, qd_star) in [
        ("planar_2link", vec![0.4, -1.1], vec![0.8, -0.5]),
        (
            "scara",
            vec![0.3, 1.2, 0.1, -0.7],
            vec![0.5, -0.9, 0.05, 1.0],
        ),
    ] {
        let frozen = Frozen::at(name, &q_star, &qd_star);
        let n = frozen.dof();
        // The momentum structure's frozen model must keep Ṁ = C + Cᵀ = 0 (controller.md §7:
        // a frozen M has no rate), so its C is the skew part of the robot's.
        let skew = Frozen {
            c: (&frozen.c - frozen.c.transpose()) * 0.5,
            ..frozen.clone()
        };
        let mut cases: Vec<(&Frozen, Gains, Observer)> = Vec::new();
        for structure in STRUCTURES {
            for observer in OBSERVERS {
                let gains = Gains::from_values(GainValues {
                    lambda: spd(&mut rng, n, 5.0),
                    k1: spd(&mut rng, n, 20.0),
                    l: spd(&mut rng, n, 30.0),
                    k2: spd(&mut rng, n, 200.0),
                    gamma: 0.4,
                    alpha: 1.5,
                    epsilon: 1.0,
                    structure,
                })
                .expect("valid gains");
                cases.push((&frozen, gains, observer));
            }
        }
        for observer in OBSERVERS {
            let rates = |rng: &mut Rng, scale: f64| {
                DMatrix::from_diagonal(&DVector::from_vec(
                    rng.values(n, 1.0)
                        .iter()
                        .map(|x| scale * (1.5 + x))
                        .collect(),
                ))
            };
            let gains = Gains::Momentum(
                MomentumGains::new(MomentumValues {
                    lambda: rates(&mut rng, 5.0),
                    k1: 20.0,
                    a: rates(&mut rng, 30.0),
                    b: rates(&mut rng, 200.0),
                    gamma: 0.4,
                    alpha: 1.5,
                    epsilon: 1.0,
                })
                .expect("valid gains"),
            );
            cases.push((&skew, gains, observer));
        }
        for (frozen, gains, observer) in cases {
            let structure = gains.structure();
            {
                let q_d0 = DVector::from_vec(rng.values(n, 1.0));
                let qd_d = DVector::from_vec(rng.values(n, 1.0));
                let map = one_step_map(&frozen.m, &frozen.c, &gains, observer, H).expect("map");
                let size = map.nrows();
                let blocks = if observer == Observer::TwoStage { 4 } else { 3 };
                assert_eq!(map.shape(), (blocks * n, blocks * n));
                let period =
                    |s: &DVector<f64>| controller_period(frozen, &gains, observer, &q_d0, &qd_d, s);
                let what = format!("{name} {structure:?} {observer:?}");
                let at_rest = period(&DVector::zeros(size));
                assert!(
                    at_rest.amax() <= 1e-11,
                    "{what}: equilibrium moves to {at_rest}"
                );
                for j in 0..size {
                    let mut s = DVector::zeros(size);
                    s[j] = 1.0;
                    let column = (period(&s) - period(&-&s)) / 2.0;
                    for i in 0..size {
                        let (fd, exact) = (column[i], map[(i, j)]);
                        assert!(
                            (fd - exact).abs() <= 1e-11 * exact.abs().max(1.0),
                            "{what}: entry ({i}, {j}) is {exact:e}, the controller gives {fd:e}"
                        );
                    }
                }
            }
        }
    }
}

/// Gains with K1 = k·M(q*), so λmax(M⁻¹K1) = k exactly, and the modest observer of
/// D = diag M: Λ = 5 I, α = 1, L = 30 D, K2 = 225 D, γ = 0.1.
fn gains_with_k1_rate(m: &DMatrix<f64>, k: f64, structure: Structure) -> Gains {
    let n = m.nrows();
    let d = DMatrix::from_diagonal(&m.diagonal());
    Gains::from_values(GainValues {
        lambda: DMatrix::identity(n, n) * 5.0,
        k1: m * k,
        l: &d * 30.0,
        k2: &d * 225.0,
        gamma: 0.1,
        alpha: 1.0,
        epsilon: 1.0,
        structure,
    })
    .expect("valid gains")
}

/// The test can fail: h·λmax(M⁻¹K1) = 0.02 is stable at h (radius < 1), h·λmax(M⁻¹K1) = 3 is
/// not (the z2 loop alone then maps z2 ↦ ≈ (1 − 3) z2 per period, radius ≈ 2 > 1).
#[test]
fn spectral_radius_separates_stable_from_unstable_sampling() {
    for (name, q_star, qd_star) in [
        ("planar_2link", vec![0.4, -1.1], vec![0.8, -0.5]),
        (
            "scara",
            vec![0.3, 1.2, 0.1, -0.7],
            vec![0.5, -0.9, 0.05, 1.0],
        ),
    ] {
        let frozen = Frozen::at(name, &q_star, &qd_star);
        for structure in STRUCTURES {
            for observer in OBSERVERS {
                let radius = |k: f64| {
                    let gains = gains_with_k1_rate(&frozen.m, k, structure);
                    let map = one_step_map(&frozen.m, &frozen.c, &gains, observer, H).expect("map");
                    spectral_radius(&map).expect("radius")
                };
                let (stable, unstable) = (radius(0.02 / H), radius(3.0 / H));
                let what = format!("{name} {structure:?} {observer:?}");
                assert!(stable < 1.0, "{what}: h·k = 0.02 gives radius {stable}");
                assert!(unstable > 1.0, "{what}: h·k = 3 gives radius {unstable}");
            }
        }
    }
}

/// Matrices with known eigenvalues: a rotation-scaling block (modulus √(a² + b²)), a
/// triangular matrix (its diagonal), and a similarity transform of a known spectrum.
#[test]
fn spectral_radius_of_known_spectra() {
    let rotation = DMatrix::from_row_slice(2, 2, &[0.6, -0.7, 0.7, 0.6]);
    let radius = spectral_radius(&rotation).expect("radius");
    assert!((radius - 0.85f64.sqrt()).abs() < 1e-14, "{radius}");

    let triangular =
        DMatrix::from_row_slice(3, 3, &[0.5, 4.0, -3.0, 0.0, -0.9, 2.0, 0.0, 0.0, 0.3]);
    let radius = spectral_radius(&triangular).expect("radius");
    assert!((radius - 0.9).abs() < 1e-14, "{radius}");

    // Eigenvalues 1.2, −0.4 and 0.3 ± 0.8i (modulus 0.854) in a non-orthogonal basis P.
    let block = DMatrix::from_row_slice(
        4,
        4,
        &[
            1.2, 0.0, 0.0, 0.0, 0.0, -0.4, 0.0, 0.0, 0.0, 0.0, 0.3, -0.8, 0.0, 0.0, 0.8, 0.3,
        ],
    );
    let p = DMatrix::from_row_slice(
        4,
        4,
        &[
            1.0, 2.0, 0.0, 1.0, 0.0, 1.0, 3.0, 0.0, 1.0, 0.0, 1.0, 2.0, 0.0, 1.0, 0.0, 1.0,
        ],
    );
    let a = &p * block * p.clone().try_inverse().expect("P invertible");
    let radius = spectral_radius(&a).expect("radius");
    // cond(P)·ε·|A| bounds the perturbation of the eigenvalues (Bauer–Fike); ≈ 1e-13 here.
    assert!((radius - 1.2).abs() < 1e-12, "{radius}");

    assert_eq!(spectral_radius(&DMatrix::zeros(0, 0)), Ok(0.0));
}

#[test]
fn bad_inputs_are_errors() {
    assert_eq!(
        spectral_radius(&DMatrix::zeros(2, 3)),
        Err(LinearisedError::NotSquare { rows: 2, cols: 3 })
    );
    let mut nan = DMatrix::identity(2, 2);
    nan[(1, 0)] = f64::NAN;
    assert_eq!(spectral_radius(&nan), Err(LinearisedError::NonFiniteMatrix));

    let m = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 1.0]);
    let gains = gains_with_k1_rate(&m, 20.0, Structure::Weighted);
    let c = DMatrix::zeros(2, 2);
    let map = |m: &DMatrix<f64>, c: &DMatrix<f64>, h: f64| {
        one_step_map(m, c, &gains, Observer::TwoStage, h).map(|_| ())
    };
    assert_eq!(
        map(&DMatrix::identity(3, 3), &c, H),
        Err(LinearisedError::Size {
            coefficient: Coefficient::Mass,
            rows: 3,
            cols: 3,
            expected: 2
        })
    );
    assert_eq!(
        map(&m, &nan, H),
        Err(LinearisedError::NonFinite {
            coefficient: Coefficient::Coriolis
        })
    );
    assert_eq!(
        map(&DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]), &c, H),
        Err(LinearisedError::MassNotPositiveDefinite)
    );
    assert_eq!(map(&m, &c, -H), Err(LinearisedError::Period { period: -H }));
    assert_eq!(map(&m, &c, H), Ok(()));
}

/// A matrix near f64::MAX or near underflow has the radius of its unit-scale twin times the
/// scale (ρ(2ᵏA) = 2ᵏρ(A)), instead of sending nalgebra's balancing into an endless loop: the
/// one-step map of gains such as k1 = 1e300 is such a matrix.
#[test]
fn spectral_radius_of_matrices_far_from_unit_scale() {
    let triangular =
        DMatrix::from_row_slice(3, 3, &[0.5, 4.0, -3.0, 0.0, -0.9, 2.0, 0.0, 0.0, 0.3]);
    for exponent in [-700, 700, 1000] {
        let scale = 2f64.powi(exponent);
        let radius = spectral_radius(&(&triangular * scale)).expect("radius");
        assert!(
            (radius / scale - 0.9).abs() < 1e-14,
            "2^{exponent}: {radius:e}"
        );
    }
    let huge = DMatrix::from_row_slice(2, 2, &[1e300, 1e300, -1e300, 1e300]);
    let radius = spectral_radius(&huge).expect("radius");
    assert!(
        (radius / (1e300 * 2f64.sqrt()) - 1.0).abs() < 1e-14,
        "{radius:e}"
    );
}
