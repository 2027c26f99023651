//! Validation of the controller's inputs: every bad [`GainValues`] gives its [`GainsError`],
//! bad effort limits their [`EffortError`], and a mismatched controller its [`SetupError`].

mod common;

use common::examples::example;
use dob_design::controller::Structure;
use dob_design::controller::{
    Controller, EffortError, EffortLimits, GainMatrix, GainScalar, GainValues, Gains, GainsError,
    NumericDynamics, Observer, ObserverGains, SetupError, SYMMETRY_TOLERANCE,
};
use nalgebra::{DMatrix, Vector3};

/// Valid 2×2 gains; K1 and L are full (not diagonal) so symmetry is actually exercised.
fn values() -> GainValues {
    GainValues {
        lambda: DMatrix::from_row_slice(2, 2, &[5.0, 0.0, 0.0, 4.0]),
        k1: DMatrix::from_row_slice(2, 2, &[20.0, 3.0, 3.0, 10.0]),
        l: DMatrix::from_row_slice(2, 2, &[30.0, -2.0, -2.0, 15.0]),
        k2: DMatrix::from_row_slice(2, 2, &[225.0, 0.0, 0.0, 100.0]),
        gamma: 0.1,
        alpha: 2.0,
        epsilon: 1.0,
        structure: Structure::Weighted,
    }
}

#[test]
fn valid_gains_are_kept_as_given() {
    let v = values();
    let gains = ObserverGains::new(v.clone()).expect("valid");
    assert_eq!(gains.dof(), 2);
    assert_eq!(gains.lambda(), &v.lambda);
    assert_eq!(gains.k1(), &v.k1);
    assert_eq!(gains.l(), &v.l);
    assert_eq!(gains.k2(), &v.k2);
    assert_eq!(
        (gains.gamma(), gains.alpha(), gains.epsilon()),
        (v.gamma, v.alpha, v.epsilon)
    );
    assert_eq!(gains.structure(), Structure::Weighted);
}

/// An asymmetry below the tolerance is accepted and removed: the stored matrix is symmetric
/// and is the mean of the entry and its mirror.
#[test]
fn nearly_symmetric_gains_are_symmetrised() {
    let mut v = values();
    let skew = 0.1 * SYMMETRY_TOLERANCE * v.k1.amax();
    v.k1[(0, 1)] += skew;
    let gains = ObserverGains::new(v.clone()).expect("within tolerance");
    let k1 = gains.k1();
    assert_eq!(k1, &k1.transpose());
    assert!((k1[(0, 1)] - (3.0 + skew / 2.0)).abs() <= f64::EPSILON * 3.0);
}

#[test]
fn asymmetric_gains_are_refused() {
    let mut v = values();
    v.l[(1, 0)] = -1.0;
    match ObserverGains::new(v) {
        Err(GainsError::Asymmetric { matrix, asymmetry }) => {
            assert_eq!(matrix, GainMatrix::L);
            // |−2 − (−1)| / max|L| = 1/30.
            assert!((asymmetry - 1.0 / 30.0).abs() < 1e-15);
        }
        other => panic!("expected Asymmetric, got {other:?}"),
    }
}

/// Symmetric but indefinite (eigenvalues 1 ± 2), and positive semidefinite but singular: both
/// fail Cholesky.
#[test]
fn indefinite_and_singular_gains_are_refused() {
    let mut v = values();
    v.k2 = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
    assert_eq!(
        ObserverGains::new(v),
        Err(GainsError::NotPositiveDefinite {
            matrix: GainMatrix::K2
        })
    );
    let mut v = values();
    v.lambda = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
    assert_eq!(
        ObserverGains::new(v),
        Err(GainsError::NotPositiveDefinite {
            matrix: GainMatrix::Lambda
        })
    );
}

#[test]
fn wrong_sizes_are_refused() {
    let mut v = values();
    v.k1 = DMatrix::identity(3, 3);
    assert_eq!(
        ObserverGains::new(v),
        Err(GainsError::Size {
            matrix: GainMatrix::K1,
            rows: 3,
            cols: 3,
            expected: 2
        })
    );
    let mut v = values();
    v.lambda = DMatrix::zeros(2, 3);
    assert_eq!(
        ObserverGains::new(v),
        Err(GainsError::Size {
            matrix: GainMatrix::Lambda,
            rows: 2,
            cols: 3,
            expected: 2
        })
    );
}

#[test]
fn non_finite_matrix_entries_are_refused() {
    for bad in [f64::NAN, f64::INFINITY] {
        let mut v = values();
        v.l[(0, 0)] = bad;
        assert_eq!(
            ObserverGains::new(v),
            Err(GainsError::NonFinite {
                matrix: GainMatrix::L
            })
        );
    }
}

/// α ≤ 0, and NaN or infinite γ, α, ε: each names its scalar.
#[test]
fn non_positive_or_non_finite_scalars_are_refused() {
    let cases: [(GainScalar, f64); 7] = [
        (GainScalar::Alpha, 0.0),
        (GainScalar::Alpha, -1.0),
        (GainScalar::Alpha, f64::NAN),
        (GainScalar::Gamma, f64::NAN),
        (GainScalar::Gamma, -0.5),
        (GainScalar::Epsilon, f64::INFINITY),
        (GainScalar::Epsilon, 0.0),
    ];
    for (scalar, bad) in cases {
        let mut v = values();
        match scalar {
            GainScalar::Gamma => v.gamma = bad,
            GainScalar::Alpha => v.alpha = bad,
            GainScalar::Epsilon => v.epsilon = bad,
            GainScalar::K1 => unreachable!("the momentum structure's k1 is not in these gains"),
        }
        match ObserverGains::new(v) {
            Err(GainsError::Scalar { scalar: s, value }) => {
                assert_eq!(s, scalar);
                assert!(value == bad || (value.is_nan() && bad.is_nan()));
            }
            other => panic!("{scalar:?} = {bad}: expected Scalar, got {other:?}"),
        }
    }
}

#[test]
fn effort_limits_must_be_positive_and_finite() {
    assert!(EffortLimits::new(vec![Some(1.0), None, Some(1e6)]).is_ok());
    for bad in [0.0, -2.0, f64::NAN, f64::INFINITY] {
        match EffortLimits::new(vec![None, Some(bad)]) {
            Err(EffortError::NotPositiveFinite { joint: 1, value }) => {
                assert!(value == bad || (value.is_nan() && bad.is_nan()));
            }
            other => panic!("limit {bad}: expected NotPositiveFinite, got {other:?}"),
        }
    }
}

#[test]
fn controller_setup_checks_sizes_and_period() {
    let dynamics = || NumericDynamics {
        robot: example("scara"),
        gravity: Vector3::new(0.0, 0.0, -9.81),
    };
    let gains = Gains::from_values(values()).expect("valid");
    let new = |gains: Gains, effort: EffortLimits, h: f64| {
        Controller::new(dynamics(), gains, Observer::TwoStage, effort, h).map(|_| ())
    };
    assert_eq!(
        new(gains.clone(), EffortLimits::unlimited(4), 1e-3),
        Err(SetupError::GainsSize { gains: 2, dof: 4 })
    );
    let mut v = values();
    for m in [&mut v.lambda, &mut v.k1, &mut v.l, &mut v.k2] {
        *m = DMatrix::identity(4, 4);
    }
    let gains = Gains::from_values(v).expect("valid");
    assert_eq!(
        new(gains.clone(), EffortLimits::unlimited(3), 1e-3),
        Err(SetupError::EffortSize { limits: 3, dof: 4 })
    );
    assert_eq!(
        new(gains.clone(), EffortLimits::unlimited(4), 0.0),
        Err(SetupError::Period { period: 0.0 })
    );
    assert!(matches!(
        new(gains.clone(), EffortLimits::unlimited(4), f64::NAN),
        Err(SetupError::Period { .. })
    ));
    assert_eq!(new(gains, EffortLimits::unlimited(4), 1e-3), Ok(()));
}
