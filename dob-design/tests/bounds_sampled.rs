//! The generic sampled search against known extrema: a linear objective's best vertex, a
//! subset of vertices for many joints, an interior optimum in q and q̇.

mod common;

use std::f64::consts::PI;
use std::num::NonZeroUsize;

use common::examples::example;
use common::{random_robot, Rng, Robot, RobotOptions};
use dob_design::bounds::sampled::{
    sample_extremum, Objective, SamplingSettings, Sense, VelocityCoverage, VelocityShape,
    MAX_VERTICES,
};
use dob_design::region::{Region, RegionSettings};
use dob_design::robot::{Coord, JointKind};

fn settings(samples: usize, refinements: usize, seed: u64) -> SamplingSettings {
    SamplingSettings {
        samples: NonZeroUsize::new(samples).unwrap(),
        refinements,
        seed,
    }
}

/// A random robot with limits on every coordinate but the continuous ones (which range over
/// the full turn), except that a joint driving a mimic body gets limits too (a full turn would
/// not be a period of it); speeds in [0.5, 3).
fn limited_random_robot(seed: u64, bodies: usize) -> (Robot, Region) {
    let mut rng = Rng::new(seed);
    let options = RobotOptions {
        bodies,
        mimic: rng.index(3).min(bodies - 1),
        tree: rng.chance(0.7),
    };
    let mut robot = random_robot(&mut rng, &options);
    for i in 0..robot.dof() {
        let drives_mimic = robot
            .bodies
            .iter()
            .any(|b| matches!(b.coord, Coord::Mimic { master, .. } if master == i));
        let kind = robot.joints[i].kind;
        let limits = &mut robot.joints[i].limits;
        limits.position = match kind {
            JointKind::Prismatic => Some((rng.uniform(-0.5, 0.0), rng.uniform(0.1, 0.5))),
            JointKind::Revolute { continuous: true } if !drives_mimic => None,
            JointKind::Revolute { .. } => Some((rng.uniform(-3.0, 0.0), rng.uniform(0.1, 3.0))),
        };
        limits.velocity = Some(rng.uniform(0.5, 3.0));
    }
    let region = Region::new(&robot, &RegionSettings::default()).unwrap();
    (robot, region)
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
