//! The certificate on both sides of its thresholds (controller.md §5, §6b, §7).
//!
//! Each threshold is located independently of the certificate's own bounds: from dense scans
//! of the numeric reference dynamics (`rbd`), which give values the true extremum over R is
//! at least as bad as. Gains a little on the wrong side of such a value violate the condition
//! at a state of R, so the certificate must refuse them (soundness); gains a little on the
//! right side satisfy it, and a certificate with tight bounds must accept them (tightness).

mod common;

use common::examples::example;
use common::Rng;
use dob_design::certificate::{Certificate, ConditionName};
use dob_design::controller::{GainValues, Gains};
use dob_design::design::{design, Analysis, Design, DesignSettings};
use dob_design::rbd;
use dob_design::region::{Region, RegionSettings, SpeedLimits};
use dob_design::robot::Robot;
use dob_design::structure::Structure;
use nalgebra::{DMatrix, Vector3};

/// The certificate's search budget, in boxes: far more than the small robots here need.
const BUDGET: usize = 300_000;

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

fn analysis(robot: &Robot, speed: f64) -> Analysis {
    let settings = RegionSettings {
        qd_max: SpeedLimits::All(speed),
        ..RegionSettings::default()
    };
    let region = Region::new(robot, &settings).expect("region");
    Analysis::new(
        robot,
        region,
        &gravity(),
        Structure::Weighted,
        BUDGET,
        24,
        &|_| {},
    )
}

fn holds(certificate: &Certificate, name: ConditionName) -> bool {
    certificate
        .conditions
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("{name} is checked"))
        .holds
}

fn values(g: &Gains) -> GainValues {
    GainValues {
        lambda: g.lambda().clone(),
        k1: g.observer().expect("observer gains").k1().clone(),
        l: g.observer().expect("observer gains").l().clone(),
        k2: g.observer().expect("observer gains").k2().clone(),
        gamma: g.gamma(),
        alpha: g.alpha(),
        epsilon: g.epsilon(),
        structure: g.structure(),
    }
}

/// Every corner of the velocity box |q̇ᵢ| ≤ speed.
fn corners(n: usize, speed: f64) -> Vec<Vec<f64>> {
    (0..1usize << n)
        .map(|bits| {
            (0..n)
                .map(|i| if bits >> i & 1 == 1 { speed } else { -speed })
                .collect()
        })
        .collect()
}

/// Uniformly random positions inside each joint's range.
fn positions(region: &Region, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|_| {
            region
                .q_box()
                .iter()
                .map(|i| rng.uniform(i.lo, i.hi))
                .collect()
        })
        .collect()
}

/// The SCARA's weighted design at ‖q̇ᵢ‖ ≤ 2 rad/s (controller.md §6b).
fn scara_design(robot: &Robot) -> Design {
    design(
        robot,
        &DesignSettings {
            region: RegionSettings {
                qd_max: SpeedLimits::All(2.0),
                ..RegionSettings::default()
            },
            budget: BUDGET,
            structure: Structure::Weighted,
            ..DesignSettings::default()
        },
        &|_| {},
    )
    .expect("the SCARA has a weighted design")
}

/// (6w)'s observer LMI αL + ½Ṁ ≻ 0 on the SCARA: with T = (αL)^{-1/2}, scaling L by s holds
/// exactly when s > s* = sup over R of λmax(−½ TṀT). Dense scans give s_lo ≤ s*: at 0.98 s_lo
/// some state of R violates the LMI, and at 1.1 s_lo the certificate's ν must be within 10 %
/// of the truth to accept.
#[test]
fn the_observer_lmi_is_refused_below_its_threshold_and_accepted_just_above() {
    let robot = example("scara");
    let analysis = analysis(&robot, 2.0);
    let gains = scara_design(&robot).gains;
    let al = gains.observer().expect("observer gains").l() * gains.alpha();
    let e = al.clone().symmetric_eigen();
    let t = &e.eigenvectors
        * DMatrix::from_diagonal(&e.eigenvalues.map(|x| 1.0 / x.sqrt()))
        * e.eigenvectors.transpose();
    let n = robot.dof();
    let s_lo = positions(&analysis.region, 4000, 7)
        .iter()
        .flat_map(|q| corners(n, 2.0).into_iter().map(move |qd| (q.clone(), qd)))
        .map(|(q, qd)| {
            let w = &t * rbd::mass_matrix_rate(&robot, &q, &qd) * &t * -0.5;
            ((&w + w.transpose()) * 0.5).symmetric_eigenvalues().max()
        })
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(s_lo > 0.0, "Ṁ is indefinite somewhere in R");

    let scaled = |s: f64| {
        let mut v = values(&gains);
        v.l *= s;
        v.k2 *= s * s;
        Gains::from_values(v).expect("scaled gains stay valid")
    };
    let below = analysis.certify(&robot, &scaled(0.98 * s_lo), 1000.0, BUDGET);
    let above = analysis.certify(&robot, &scaled(1.1 * s_lo), 1000.0, BUDGET);
    assert!(
        !holds(&below, ConditionName::ObserverLmi),
        "accepted L scaled by {} although a sampled state violates the LMI",
        0.98 * s_lo
    );
    assert!(!below.holds);
    assert!(
        holds(&above, ConditionName::ObserverLmi),
        "refused L scaled by {}, 10 % above the sampled threshold {s_lo}",
        1.1 * s_lo
    );
}

/// The planar 2-link arm's M, C and Ṁ depend on q2 only: a scan of q2 with every velocity
/// corner gives Mm, MM, CM and δ up to the scan's resolution.
struct Scanned {
    m_min: f64,
    m_max: f64,
    c_max: f64,
    delta: f64,
}

fn scan_two_link(robot: &Robot, speed: f64) -> Scanned {
    let mut s = Scanned {
        m_min: f64::INFINITY,
        m_max: 0.0,
        c_max: 0.0,
        delta: 0.0,
    };
    let steps = 4000;
    for k in 0..=steps {
        let q = [
            0.0,
            -std::f64::consts::PI + 2.0 * std::f64::consts::PI * k as f64 / steps as f64,
        ];
        let m = rbd::mass_matrix(robot, &q);
        let eig = m.clone().symmetric_eigenvalues();
        s.m_min = s.m_min.min(eig.min());
        s.m_max = s.m_max.max(eig.max());
        let m_inv = m.try_inverse().expect("M is invertible");
        for qd in corners(2, speed) {
            s.c_max = s.c_max.max(rbd::coriolis_matrix(robot, &q, &qd).norm_two());
            let rate = &m_inv * rbd::mass_matrix_rate(robot, &q, &qd) * &m_inv;
            s.delta = s.delta.max(rate.norm_two());
        }
    }
    s
}

trait NormTwo {
    fn norm_two(&self) -> f64;
}

impl NormTwo for DMatrix<f64> {
    fn norm_two(&self) -> f64 {
        self.clone().singular_values().max()
    }
}

/// Scalar paper gains: Λ = λI, K1 = k1·I, L = l·I, K2 = ¼l²I, γ = α = 1, ε = 1.
fn paper_gains(lambda: f64, k1: f64, l: f64) -> Gains {
    let i = DMatrix::<f64>::identity(2, 2);
    Gains::from_values(GainValues {
        lambda: &i * lambda,
        k1: &i * k1,
        l: &i * l,
        k2: &i * (0.25 * l * l),
        gamma: 1.0,
        alpha: 1.0,
        epsilon: 1.0,
        structure: Structure::Paper,
    })
    .expect("valid gains")
}

/// (27a–c) on the 2-link arm at ‖q̇ᵢ‖ ≤ 0.5: (27a) is exact (Λm > ½); (27b) needs
/// k1 > MM(ε/(2γ) + CM/Mm) and (27c) αLm > MM²δ/2, located by [`scan_two_link`].
#[test]
fn the_paper_conditions_are_refused_below_their_thresholds_and_accepted_just_above() {
    let robot = example("planar_2link");
    let speed = 0.5;
    let analysis = analysis(&robot, speed);
    let s = scan_two_link(&robot, speed);
    let k1_star = s.m_max * (0.5 + s.c_max / s.m_min);
    let l_star = s.m_max * s.m_max * s.delta / 2.0;
    let (k1_ok, l_ok) = (1.05 * k1_star, 1.05 * l_star);
    let check = |lambda: f64, k1: f64, l: f64| {
        analysis.certify(&robot, &paper_gains(lambda, k1, l), 1e6, BUDGET)
    };

    let c = check(0.49, k1_ok, l_ok);
    assert!(!holds(&c, ConditionName::PositionGain));
    assert!(!c.holds);
    assert!(holds(
        &check(0.51, k1_ok, l_ok),
        ConditionName::PositionGain
    ));

    let c = check(1.0, 0.99 * k1_star, l_ok);
    assert!(
        !holds(&c, ConditionName::VelocityGain),
        "accepted k1 = {} below the scanned threshold {k1_star}",
        0.99 * k1_star
    );
    assert!(!c.holds);
    let c = check(1.0, k1_ok, l_ok);
    assert!(
        holds(&c, ConditionName::VelocityGain),
        "refused k1 = {k1_ok}, 5 % above the scanned threshold"
    );
    assert!(holds(&c, ConditionName::ObserverGain));

    let c = check(1.0, k1_ok, 0.99 * l_star);
    assert!(
        !holds(&c, ConditionName::ObserverGain),
        "accepted αLm = {} below the scanned threshold {l_star}",
        0.99 * l_star
    );
    assert!(!c.holds);
}

/// The paper's certificate needs K1 = k1·I (§5): a diagonal K1 that passes (27b) in its
/// smallest entry is still refused.
#[test]
fn the_paper_certificate_refuses_a_non_scalar_velocity_gain() {
    let robot = example("planar_2link");
    let speed = 0.5;
    let analysis = analysis(&robot, speed);
    let s = scan_two_link(&robot, speed);
    let k1 = 2.0 * s.m_max * (0.5 + s.c_max / s.m_min);
    let l = 2.0 * s.m_max * s.m_max * s.delta / 2.0;
    let mut v = values(&paper_gains(1.0, k1, l));
    v.k1[(1, 1)] *= 1.5;
    let c = analysis.certify(&robot, &Gains::from_values(v).expect("valid"), 1e6, BUDGET);
    assert!(!holds(&c, ConditionName::ScalarVelocityGain));
    assert!(!c.holds);
}

/// §7: gains certified at 1 kHz run four times too fast for a 100 Hz loop (h·ω ≈ 2.5): both
/// sampled-data checks must refuse them there, and accept them at 1 kHz.
#[test]
fn gains_too_fast_for_the_rate_are_refused() {
    let robot = example("scara");
    let designed = scara_design(&robot);
    assert!(designed.certificate.holds);
    let slow = designed
        .analysis
        .certify(&robot, &designed.gains, 100.0, BUDGET);
    assert!(!holds(&slow, ConditionName::GainPeriod));
    assert!(!holds(&slow, ConditionName::SampledDataStability));
    assert!(!slow.holds);
}
