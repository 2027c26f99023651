//! Shared test support: a deterministic random-robot generator (random trees of revolute,
//! continuous and prismatic joints, optionally with mimic bodies), a proptest strategy over it,
//! the textbook robots of [`textbook`] and comparison helpers.
// Each test binary includes this module and uses only part of it.
#![allow(dead_code)]

pub mod examples;
pub mod textbook;

use std::f64::consts::PI;

use dob_design::region::{Region, RegionSettings};
pub use dob_design::robot::Robot;
use dob_design::robot::{Body, Coord, Inertia, Joint, JointKind, Limits, Pose};
use nalgebra::{DMatrix, Matrix3, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// SplitMix64: a tiny deterministic generator, so every robot is reproducible from its seed.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }

    /// Uniform in 0..n.
    pub fn index(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }

    pub fn vector3(&mut self, half_width: f64) -> Vector3<f64> {
        Vector3::from_fn(|_, _| self.uniform(-half_width, half_width))
    }

    /// A uniformly distributed unit vector (rejection from the unit ball).
    pub fn unit_vector(&mut self) -> Vector3<f64> {
        loop {
            let v = self.vector3(1.0);
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
    }

    /// A rotation from random roll, pitch and yaw in [−π, π).
    pub fn rotation(&mut self) -> Matrix3<f64> {
        rpy(
            self.uniform(-PI, PI),
            self.uniform(-PI, PI),
            self.uniform(-PI, PI),
        )
    }

    pub fn values(&mut self, n: usize, half_width: f64) -> Vec<f64> {
        (0..n)
            .map(|_| self.uniform(-half_width, half_width))
            .collect()
    }
}

/// URDF's rpy convention: R = Rz(yaw) Ry(pitch) Rx(roll).
pub fn rpy(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    *nalgebra::Rotation3::from_euler_angles(roll, pitch, yaw).matrix()
}

/// What kind of random robot to make.
#[derive(Clone, Copy, Debug)]
pub struct RobotOptions {
    pub bodies: usize,
    /// Number of bodies turned into `<mimic>` followers of a random independent joint.
    pub mimic: usize,
    /// A branching tree (parents drawn at random) rather than a serial chain.
    pub tree: bool,
}

/// A random robot: random parents (a tree in depth-first order), joint kinds revolute /
/// continuous / prismatic, unit axes, origins (xyz and rpy), masses, centres of mass and full
/// inertia tensors that are positive definite and satisfy the triangle inequality.
pub fn random_robot(rng: &mut Rng, options: &RobotOptions) -> Robot {
    let n = options.bodies;
    let raw_parent: Vec<Option<usize>> = (0..n)
        .map(|i| match i {
            0 => None,
            _ if !options.tree => Some(i - 1),
            _ if rng.chance(0.15) => None,
            _ => Some(rng.index(i)),
        })
        .collect();
    let order = depth_first(&raw_parent);
    let mut new_index = vec![0; n];
    for (new, &old) in order.iter().enumerate() {
        new_index[old] = new;
    }
    let mut mimic = vec![false; n];
    while mimic.iter().filter(|&&m| m).count() < options.mimic.min(n - 1) {
        mimic[1 + rng.index(n - 1)] = true;
    }
    let dof = n - options.mimic.min(n - 1);
    let mut next = 0;
    let bodies = order
        .iter()
        .enumerate()
        .map(|(i, &old)| {
            let kind = match rng.index(3) {
                0 => JointKind::Revolute { continuous: false },
                1 => JointKind::Revolute { continuous: true },
                _ => JointKind::Prismatic,
            };
            let coord = if mimic[i] {
                let sign = if rng.chance(0.5) { 1.0 } else { -1.0 };
                Coord::Mimic {
                    master: rng.index(dof),
                    multiplier: sign * rng.uniform(0.5, 2.0),
                    offset: rng.uniform(-0.5, 0.5),
                }
            } else {
                next += 1;
                Coord::Independent(next - 1)
            };
            Body {
                link: format!("link{i}"),
                joint: format!("joint{i}"),
                parent: raw_parent[old].map(|p| new_index[p]),
                origin: Pose {
                    rotation: rng.rotation(),
                    translation: rng.vector3(0.4),
                },
                kind,
                axis: rng.unit_vector(),
                coord,
                inertia: random_inertia(rng),
            }
        })
        .collect();
    robot_from_bodies("random", bodies)
}

/// Body order of a parent list: depth-first from the roots, children in index order.
fn depth_first(parent: &[Option<usize>]) -> Vec<usize> {
    fn visit(i: usize, parent: &[Option<usize>], order: &mut Vec<usize>) {
        order.push(i);
        for c in (0..parent.len()).filter(|&c| parent[c] == Some(i)) {
            visit(c, parent, order);
        }
    }
    let mut order = Vec::with_capacity(parent.len());
    for root in (0..parent.len()).filter(|&i| parent[i].is_none()) {
        visit(root, parent, &mut order);
    }
    order
}

/// Mass in [0.5, 3] kg, centre of mass within 0.2 m, principal moments (b+c, a+c, a+b) from
/// positive second moments a, b, c (so the triangle inequality holds) in random principal axes.
fn random_inertia(rng: &mut Rng) -> Inertia {
    let mass = rng.uniform(0.5, 3.0);
    let [a, b, c] = [(); 3].map(|_| mass * rng.uniform(0.002, 0.03));
    let r = rng.rotation();
    Inertia {
        mass,
        com: rng.vector3(0.2),
        inertia_com: r * Matrix3::from_diagonal(&Vector3::new(b + c, a + c, a + b)) * r.transpose(),
    }
}

/// A `Robot` from bodies in depth-first order; the joint list follows the independent coords.
pub fn robot_from_bodies(name: &str, bodies: Vec<Body>) -> Robot {
    let mut joints: Vec<(usize, Joint)> = bodies
        .iter()
        .enumerate()
        .filter_map(|(b, body)| match body.coord {
            Coord::Independent(i) => Some((
                i,
                Joint {
                    name: body.joint.clone(),
                    kind: body.kind,
                    body: b,
                    limits: Limits {
                        position: None,
                        velocity: None,
                        effort: None,
                    },
                },
            )),
            Coord::Mimic { .. } => None,
        })
        .collect();
    joints.sort_by_key(|(i, _)| *i);
    Robot {
        name: name.to_string(),
        base: "base".to_string(),
        bodies,
        joints: joints.into_iter().map(|(_, j)| j).collect(),
        warnings: Vec::new(),
    }
}

/// A joint state: positions, velocities and accelerations.
#[derive(Clone, Debug)]
pub struct State {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
}

/// Angles in [−π, π), prismatic positions in [−0.5, 0.5) m, q̇ in [−2, 2), q̈ in [−5, 5).
pub fn random_state(rng: &mut Rng, robot: &Robot) -> State {
    let q = robot
        .joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Prismatic => rng.uniform(-0.5, 0.5),
            JointKind::Revolute { .. } => rng.uniform(-PI, PI),
        })
        .collect();
    State {
        q,
        qd: rng.values(robot.dof(), 2.0),
        qdd: rng.values(robot.dof(), 5.0),
    }
}

/// A random robot of 1..=max_bodies bodies (tree or chain, up to `max_mimic` mimic bodies) with
/// a random state, drawn from one seed.
pub fn robot_and_state(
    max_bodies: usize,
    max_mimic: usize,
) -> impl Strategy<Value = (Robot, State)> {
    any::<u64>().prop_map(move |seed| {
        let mut rng = Rng::new(seed);
        let bodies = 1 + rng.index(max_bodies);
        let options = RobotOptions {
            bodies,
            mimic: rng.index(max_mimic + 1).min(bodies - 1),
            tree: rng.chance(0.7),
        };
        let robot = random_robot(&mut rng, &options);
        let state = random_state(&mut rng, &robot);
        (robot, state)
    })
}

/// The cases of a fuzz test: 300, or `PROPTEST_CASES` from the environment for a longer run.
pub fn fuzz_cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300)
}

/// A reproducible proptest configuration: fixed seed, no regression files.
pub fn proptest_config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x0D0B_2026),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Largest absolute entry of a − b (vectors, or matrices through `as_slice()`).
pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "compared arrays differ in length");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The agreement asked of a closed form with the numeric reference, in the
/// measure of [`relative`].
pub const TOL: f64 = 1e-10;

/// About five ulps of a unit-sized sum.
pub const ROUNDOFF: f64 = 1e-15;

/// Worst relative difference entry by entry, each entry measured against itself, except that
/// no entry is asked to be closer than [`ROUNDOFF`] times (1 + the largest reference entry):
/// an entry that is zero in exact arithmetic comes out of either path as round-off of the
/// larger terms it is summed from (a few ulps of them), and 1 covers matrices that are zero.
pub fn relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let floor = ROUNDOFF * (1.0 + scale) / TOL;
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(floor))
        .fold(0.0, f64::max)
}

/// Largest absolute entry.
pub fn max_abs(a: &[f64]) -> f64 {
    a.iter().map(|x| x.abs()).fold(0.0, f64::max)
}

/// The explicit map S (bodies × coordinates) of q_body = S q + c, written from the `Coord` data
/// (independently of `Robot::body_velocities`).
pub fn explicit_selection(robot: &Robot) -> DMatrix<f64> {
    let mut s = DMatrix::zeros(robot.bodies.len(), robot.dof());
    for (b, body) in robot.bodies.iter().enumerate() {
        match body.coord {
            Coord::Independent(i) => s[(b, i)] = 1.0,
            Coord::Mimic {
                master, multiplier, ..
            } => s[(b, master)] = multiplier,
        }
    }
    s
}

/// A random robot with limits on every coordinate but the continuous ones (which range over
/// the full turn), except that a joint driving a mimic body gets limits too (a full turn would
/// not be a period of it); speeds in [0.5, 3).
pub fn limited_random_robot(seed: u64, bodies: usize) -> (Robot, Region) {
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

/// Loads a real robot's own URDF from `tests/data/real/` (whole, no selection).
pub fn real(name: &str) -> Robot {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../tests/data/real/{name}.urdf"));
    dob_design::robot::load_file(&path, &dob_design::robot::Selection::default())
        .expect("the real robot loads")
}

/// The real robot `name` with every joint at `speed` rad/s: the robot, its region, and the
/// weighted synthesis of the default settings (1 kHz).
pub fn real_weighted(
    name: &str,
    speed: f64,
) -> (
    Robot,
    Region,
    Result<
        (
            dob_design::controller::Gains,
            dob_design::gains::weighted::WeightedInfo,
        ),
        dob_design::gains::weighted::WeightedError,
    >,
) {
    use dob_design::bounds::sampled::{sampled_bounds, SamplingSettings};
    let robot = real(name);
    let region = Region::new(
        &robot,
        &RegionSettings {
            qd_max: dob_design::region::SpeedLimits::All(speed),
            ..RegionSettings::default()
        },
    )
    .expect("a region");
    let sampled = sampled_bounds(&robot, &region, &SamplingSettings::default());
    let synthesis = dob_design::gains::weighted::synthesize(
        &robot,
        &region,
        &sampled,
        &dob_design::gains::SynthesisSettings::default(),
    );
    (robot, region, synthesis)
}
