//! The certified bounds of controller.md §5 over R, for containment and for tightness.
//!
//! Containment: on random robots nobody has seen, every bound holds at random states of R,
//! with M, C, Ṁ and d/dt M⁻¹ recomputed from the numeric reference (`rbd`), which shares no
//! code with the closed forms the bounds are computed from. Tightness: on the 2-link arm and
//! the SCARA, whose M depends on q2 only, the bounds are within the searches' 1 % tolerance
//! of dense scans of that coordinate.

mod common;

use common::examples::example;
use common::{limited_random_robot, real, Rng};
use dob_design::bounds::certified::{mass_ceiling, mass_floor, RegionBounds};
use dob_design::bounds::Sense;
use dob_design::design::Analysis;
use dob_design::rbd;
use dob_design::region::{Region, RegionSettings, SpeedLimits};
use dob_design::robot::{load_str, Robot, Selection};
use dob_design::structure::Structure;
use nalgebra::{DMatrix, Vector3};

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

fn bounds(robot: &Robot, region: Region, budget: usize) -> RegionBounds {
    // Planned for the paper structure, whose certificate searches nothing: the whole budget goes
    // to the bounds.
    Analysis::new(
        robot,
        region,
        &gravity(),
        Structure::Paper,
        budget,
        4,
        &|_| {},
    )
    .bounds
}

fn norm2(a: &DMatrix<f64>) -> f64 {
    a.clone().singular_values().max()
}

/// The five quantities the bounds bound, at one state.
struct Values {
    m_min: f64,
    m_max: f64,
    c: f64,
    mdot: f64,
    minv_dot: f64,
}

fn values_at(robot: &Robot, q: &[f64], qd: &[f64]) -> Values {
    let m = rbd::mass_matrix(robot, q);
    let eig = m.clone().symmetric_eigenvalues();
    let mdot = rbd::mass_matrix_rate(robot, q, qd);
    let m_inv = m.lu().try_inverse().expect("M is invertible");
    Values {
        m_min: eig.min(),
        m_max: eig.max(),
        c: norm2(&rbd::coriolis_matrix(robot, q, qd)),
        mdot: norm2(&mdot),
        minv_dot: norm2(&(&m_inv * &mdot * &m_inv)),
    }
}

/// A random state of R: positions uniform in the box, speeds at a random corner of the
/// velocity box half of the time (where the rate bounds are attained), uniform otherwise.
fn random_state(rng: &mut Rng, region: &Region) -> (Vec<f64>, Vec<f64>) {
    let q = region
        .q_box()
        .iter()
        .map(|i| rng.uniform(i.lo, i.hi))
        .collect();
    let corner = rng.chance(0.5);
    let qd = region
        .joints()
        .iter()
        .map(|j| {
            let v = j.qd_max();
            match (corner, rng.chance(0.5)) {
                (true, true) => v,
                (true, false) => -v,
                (false, _) => rng.uniform(-v, v),
            }
        })
        .collect();
    (q, qd)
}

/// Every bound holds at 300 random states of each of 16 random robots (1 to 4 bodies, trees,
/// mimic bodies, prismatic and continuous joints), and the certified value is on the safe side
/// of the sampled one ([`holds_at_random_states`] for the allowance).
#[test]
fn certified_bounds_hold_at_random_states_of_random_robots() {
    for seed in 0..16u64 {
        let (robot, region) = limited_random_robot(9100 + seed, 1 + (seed as usize % 4));
        let b = bounds(&robot, region.clone(), 20_000);
        let all = [
            ("Mm", &b.m_eig_min),
            ("MM", &b.m_eig_max),
            ("CM", &b.c_norm_max),
            ("Ṁ", &b.mdot_norm_max),
            ("δ", &b.minv_dot_norm_max),
        ];
        for (what, bound) in all {
            let safe = match bound.sense {
                Sense::Min => bound.certified <= bound.sampled,
                Sense::Max => bound.certified >= bound.sampled,
            };
            assert!(
                safe,
                "seed {seed}: {what} certified {} vs sampled {}",
                bound.certified, bound.sampled
            );
        }
        holds_at_random_states(
            &robot,
            &region,
            &b,
            &mut Rng::new(seed),
            &format!("seed {seed}"),
        );
    }
}

/// Every bound of `b` holds at 300 random states of `region`, allowing the rounding of the
/// numeric reference's value: 64 n ε of the scale of the quantity (the allowance of
/// `bounds_sampled`), and κ(M) times that for d/dt M⁻¹.
fn holds_at_random_states(
    robot: &Robot,
    region: &Region,
    b: &RegionBounds,
    rng: &mut Rng,
    what: &str,
) {
    let tol = 64.0 * robot.dof() as f64 * f64::EPSILON;
    for _ in 0..300 {
        let (q, qd) = random_state(rng, region);
        let v = values_at(robot, &q, &qd);
        let kappa = v.m_max / v.m_min;
        let state = format!("{what} at q = {q:?}, q̇ = {qd:?}");
        assert!(
            v.m_min >= b.m_eig_min.certified - tol * v.m_max,
            "{state}: λmin(M) {}",
            v.m_min
        );
        assert!(
            v.m_max <= b.m_eig_max.certified + tol * v.m_max,
            "{state}: λmax(M) {}",
            v.m_max
        );
        assert!(
            v.c <= b.c_norm_max.certified * (1.0 + tol),
            "{state}: ‖C‖ {}",
            v.c
        );
        assert!(
            v.mdot <= b.mdot_norm_max.certified * (1.0 + tol),
            "{state}: ‖Ṁ‖ {}",
            v.mdot
        );
        assert!(
            v.minv_dot <= b.minv_dot_norm_max.certified * (1.0 + tol * kappa),
            "{state}: ‖d/dt M⁻¹‖ {}",
            v.minv_dot
        );
    }
}

/// The 2-link arm with its elbow free over more than a turn, [−7.5, 2]: M depends on cos q2 alone,
/// so the extremes of λmin(M) and λmax(M) are those of a dense scan of one turn. The searches,
/// over a cut box of one turn, must contain them and, converged, come within their 1 %
/// tolerance of them (a cut shorter than a turn misses cos q2 = −1 or +1).
#[test]
fn a_range_of_more_than_a_turn_gives_the_extremes_of_one() {
    let mut robot = example("planar_2link");
    robot.joints[1].limits.position = Some((-7.5, 2.0));
    let region = Region::new(&robot, &RegionSettings::default()).expect("a region");
    let b = bounds(&robot, region, 100_000);
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for k in 0..=20_000 {
        let q2 = -std::f64::consts::PI + std::f64::consts::TAU * k as f64 / 20_000.0;
        let eig = rbd::mass_matrix(&robot, &[0.0, q2]).symmetric_eigenvalues();
        lo = lo.min(eig.min());
        hi = hi.max(eig.max());
    }
    let (mm, m_max) = (b.m_eig_min, b.m_eig_max);
    assert!(mm.converged && m_max.converged, "{mm:?} {m_max:?}");
    assert!(
        mm.certified <= lo && mm.certified >= 0.98 * lo,
        "Mm {} vs {lo}",
        mm.certified
    );
    assert!(
        m_max.certified >= hi && m_max.certified <= 1.02 * hi,
        "MM {} vs {hi}",
        m_max.certified
    );
}

/// The five values over a scan of q2 (the only coordinate M depends on) with every corner of
/// the velocity box |q̇ᵢ| ≤ `speed`; the other coordinates are zero.
fn scan_q2(robot: &Robot, q2: (f64, f64), speed: f64, steps: usize) -> Values {
    let n = robot.dof();
    let mut worst = Values {
        m_min: f64::INFINITY,
        m_max: 0.0,
        c: 0.0,
        mdot: 0.0,
        minv_dot: 0.0,
    };
    for k in 0..=steps {
        let mut q = vec![0.0; n];
        q[1] = q2.0 + (q2.1 - q2.0) * k as f64 / steps as f64;
        for bits in 0..1usize << n {
            let qd: Vec<f64> = (0..n)
                .map(|i| if bits >> i & 1 == 1 { speed } else { -speed })
                .collect();
            let v = values_at(robot, &q, &qd);
            worst.m_min = worst.m_min.min(v.m_min);
            worst.m_max = worst.m_max.max(v.m_max);
            worst.c = worst.c.max(v.c);
            worst.mdot = worst.mdot.max(v.mdot);
            worst.minv_dot = worst.minv_dot.max(v.minv_dot);
        }
    }
    worst
}

/// Each certified bound is no further from the scanned extreme than the searches' 1 %
/// tolerance, plus the scan's own shortfall: 2 000 steps of q2 put the scan within
/// ½|f''|·(step/2)² ≈ 1e-6 relative of the extreme of these smooth trigonometric forms, so
/// 1.1 % bounds the gap of a search that converged.
fn assert_tight(what: &str, b: &RegionBounds, exact: &Values) {
    let pairs = [
        ("Mm", b.m_eig_min.certified, exact.m_min),
        ("MM", b.m_eig_max.certified, exact.m_max),
        ("CM", b.c_norm_max.certified, exact.c),
        ("Ṁ", b.mdot_norm_max.certified, exact.mdot),
        ("δ", b.minv_dot_norm_max.certified, exact.minv_dot),
    ];
    for (name, certified, scanned) in pairs {
        let gap = (certified - scanned).abs() / scanned;
        assert!(
            gap <= 0.011,
            "{what} {name}: certified {certified} vs scanned {scanned} (gap {gap:.4})"
        );
    }
}

#[test]
fn certified_bounds_of_the_two_link_arm_are_within_tolerance_of_a_scan() {
    let robot = example("planar_2link");
    let settings = RegionSettings {
        qd_max: SpeedLimits::All(0.5),
        ..RegionSettings::default()
    };
    let region = Region::new(&robot, &settings).expect("region");
    let b = bounds(&robot, region, 100_000);
    let pi = std::f64::consts::PI;
    assert_tight("2-link", &b, &scan_q2(&robot, (-pi, pi), 0.5, 2000));
}

#[test]
fn certified_bounds_of_the_scara_are_within_tolerance_of_a_scan() {
    let robot = example("scara");
    let settings = RegionSettings {
        qd_max: SpeedLimits::All(2.0),
        ..RegionSettings::default()
    };
    let region = Region::new(&robot, &settings).expect("region");
    let q2 = region.q_box()[1];
    let b = bounds(&robot, region, 100_000);
    assert_tight("SCARA", &b, &scan_q2(&robot, (q2.lo, q2.hi), 2.0, 2000));
}

/// The configuration-independent bounds of λmin(M) and λmax(M) hold at 300 random
/// configurations of each of 16 random robots (trees, mimic bodies, prismatic joints), with
/// the rounding allowance of [`holds_at_random_states`].
#[test]
fn the_inertia_floor_and_ceiling_hold_at_random_configurations() {
    for seed in 0..16u64 {
        let (robot, region) = limited_random_robot(9500 + seed, 1 + (seed as usize % 4));
        let (floor, ceiling) = (mass_floor(&robot, &region), mass_ceiling(&robot, &region));
        assert!(
            floor >= 0.0 && floor <= ceiling,
            "seed {seed}: {floor} {ceiling}"
        );
        let tol = 64.0 * robot.dof() as f64 * f64::EPSILON;
        let mut rng = Rng::new(seed);
        for _ in 0..300 {
            let (q, _) = random_state(&mut rng, &region);
            let eig = rbd::mass_matrix(&robot, &q).symmetric_eigenvalues();
            let state = format!("seed {seed} at q = {q:?}");
            assert!(
                eig.min() >= floor - tol * eig.max(),
                "{state}: λmin {}",
                eig.min()
            );
            assert!(
                eig.max() <= ceiling * (1.0 + tol),
                "{state}: λmax {}",
                eig.max()
            );
        }
    }
}

/// One body on a revolute joint on the base, its centre of mass off the axis at right angles
/// and its largest principal moment about the axis, with M = I_zz + m d² = 0.05 + 2·0.2² =
/// 0.13 at every angle: its region and M.
fn pendulum() -> (Robot, Region, f64) {
    let text = r#"<robot name="pendulum"><link name="base"/>
        <link name="arm"><inertial><origin xyz="0.2 0 0"/><mass value="2"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.05"/></inertial></link>
        <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>"#;
    let robot = load_str(text, "pendulum.urdf", &Selection::default()).expect("the pendulum");
    let region = Region::new(&robot, &RegionSettings::default()).expect("a region");
    let m = rbd::mass_matrix(&robot, &[0.3])[(0, 0)];
    assert!((m - 0.13).abs() < 1e-15, "{m}");
    (robot, region, m)
}

/// The ceiling is exact for the pendulum: its largest principal moment is about the axis.
#[test]
fn the_inertia_ceiling_is_exact_for_a_pendulum_about_its_largest_moment() {
    let (robot, region, m) = pendulum();
    let ceiling = mass_ceiling(&robot, &region);
    assert!(
        ceiling >= m && ceiling <= m * (1.0 + 1e-14),
        "{ceiling} vs {m}"
    );
}

/// The floor is exact for the pendulum: a body on the base moves about its axis only, so its
/// inertia about the axis is the floor (λmin of its 6×6 spatial inertia would be far below).
#[test]
fn the_inertia_floor_is_exact_for_a_pendulum() {
    let (robot, region, m) = pendulum();
    let floor = mass_floor(&robot, &region);
    assert!(floor <= m && floor >= m * (1.0 - 1e-14), "{floor} vs {m}");
}

/// The PUMA 560's first link is a pure rotor (no mass, 0.35 kg·m² about its axis): the floor
/// is still positive, below the smallest λmin(M) of a scan of R and within 1 % of it.
#[test]
fn the_inertia_floor_of_the_puma_is_positive_and_within_one_percent_of_its_samples() {
    let robot = example("puma560");
    let region = Region::new(&robot, &RegionSettings::default()).expect("a region");
    let floor = mass_floor(&robot, &region);
    let lowest = region
        .sample_positions(2000, 7)
        .iter()
        .map(|q| rbd::mass_matrix(&robot, q).symmetric_eigenvalues().min())
        .fold(f64::INFINITY, f64::min);
    assert!(
        floor > 0.0 && floor <= lowest && floor >= 0.99 * lowest,
        "{floor} vs {lowest}"
    );
}

/// The floor and the ceiling of the 7-DOF example arm, the UR5, the gripper arm (prismatic
/// fingers, one a mimic) and the SCARA (a prismatic joint) are the figures
/// `bounds/energy_ratio.rs` documents, and a scan of R of the numeric reference lies between
/// them, within 2 % of each: the invariants make the relaxation tight (without them the
/// Panda's and the UR5's floors are 1.31e-3 and 6.66e-3, the lever arms' ceilings 14.3 and
/// 13.1, the gripper's 1.19 against 0.456).
#[test]
fn the_inertia_floor_and_ceiling_of_four_arms_are_as_documented_and_tight() {
    for (robot, floor_doc, ceiling_doc) in [
        (example("panda_arm"), 4.378e-3, 4.626),
        (real("ur5_robot"), 1.582e-2, 4.735),
        (example("gripper_mimic"), 3.317e-3, 0.4562),
        (example("scara"), 5.738e-2, 14.99),
    ] {
        let region = Region::new(&robot, &RegionSettings::default()).expect("a region");
        let (floor, ceiling) = (mass_floor(&robot, &region), mass_ceiling(&robot, &region));
        let name = &robot.name;
        assert!(
            (floor - floor_doc).abs() <= 0.001 * floor_doc,
            "{name}: floor {floor} vs {floor_doc}"
        );
        assert!(
            (ceiling - ceiling_doc).abs() <= 0.001 * ceiling_doc,
            "{name}: ceiling {ceiling} vs {ceiling_doc}"
        );
        let (mut lowest, mut highest) = (f64::INFINITY, 0.0_f64);
        for q in region.sample_positions(2000, 7) {
            let eig = rbd::mass_matrix(&robot, &q).symmetric_eigenvalues();
            lowest = lowest.min(eig.min());
            highest = highest.max(eig.max());
        }
        assert!(
            floor <= lowest && floor >= 0.98 * lowest,
            "{name}: floor {floor} vs {lowest}"
        );
        assert!(
            ceiling >= highest && ceiling <= 1.02 * highest,
            "{name}: ceiling {ceiling} vs {highest}"
        );
    }
}

/// The 2-link arm's rod links have no inertia about their own axes, so 𝓘 is singular, and
/// yet the invariants make its floor the exact minimum of λmin(M): M depends on q2 alone, and
/// a dense scan of q2 over the circle comes within 1e-6 of it from above.
#[test]
fn the_inertia_floor_of_the_two_link_arm_is_its_minimum() {
    let robot = example("planar_2link");
    let region = Region::new(&robot, &RegionSettings::default()).expect("a region");
    let floor = mass_floor(&robot, &region);
    let lowest = (0..20_000)
        .map(|k| {
            let q2 = std::f64::consts::TAU * k as f64 / 20_000.0;
            rbd::mass_matrix(&robot, &[0.0, q2])
                .symmetric_eigenvalues()
                .min()
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        floor <= lowest && floor >= lowest * (1.0 - 1e-6),
        "{floor} vs {lowest}"
    );
}
