//! The bounds of a tree by its independent subtrees (`bounds::subtrees`): M is block diagonal
//! over the subtrees that hang from the base, each block the subtree's own mass matrix wherever
//! its root is mounted (checked against the numeric reference, `rbd`, which shares no code with
//! the split); the bounds of the whole are the extremes of its blocks' bounds; its sampled
//! estimates are attained where they say; and the certified bounds hold at random states of
//! random trees of several subtrees.

mod common;

use common::{limited_random_robot, random_robot, real, Rng, RobotOptions};
use dob_design::bounds::certified::RegionBounds;
use dob_design::bounds::subtrees::SubtreeBlocks;
use dob_design::design::{Analysis, Sampled};
use dob_design::rbd;
use dob_design::region::{Region, RegionSettings};
use dob_design::robot::{independent_subtrees, Body, Coord, Pose, Robot};
use dob_design::structure::Structure;
use nalgebra::{DMatrix, Vector3};

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

/// The bounds of the paper structure (whose certificate searches nothing) with `budget` boxes.
fn bounds(robot: &Robot, region: &Region, budget: usize) -> RegionBounds {
    Analysis::new(
        robot,
        region.clone(),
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

/// `values[coordinates[k]]` for every k.
fn pick(values: &[f64], coordinates: &[usize]) -> Vec<f64> {
    coordinates.iter().map(|&i| values[i]).collect()
}

/// Random limited robots (trees 70 % of the time, up to two mimic bodies) of `bodies` bodies
/// whose tree has at least two independent subtrees, from consecutive seeds.
fn split_robots(first_seed: u64, bodies: usize, count: usize) -> Vec<(u64, Robot, Region)> {
    (first_seed..)
        .map(|seed| {
            let (robot, region) = limited_random_robot(seed, bodies);
            (seed, robot, region)
        })
        .filter(|(_, robot, _)| independent_subtrees(robot).len() >= 2)
        .take(count)
        .collect()
}

/// The subtrees partition the coordinates, and at random states M(q) of the whole is zero
/// between subtrees and equal, on each subtree's coordinates, to the subtree's own M.
#[test]
fn the_mass_matrix_is_block_diagonal_over_the_subtrees() {
    let mut split = 0;
    for seed in 0..96u64 {
        let mut rng = Rng::new(7700 + seed);
        let options = RobotOptions {
            bodies: 2 + rng.index(7),
            mimic: rng.index(3),
            tree: true,
        };
        let robot = random_robot(&mut rng, &options);
        let parts = independent_subtrees(&robot);
        split += usize::from(parts.len() > 1);
        let n = robot.dof();
        let mut part_of = vec![None; n];
        for (p, part) in parts.iter().enumerate() {
            assert!(
                part.coordinates.windows(2).all(|w| w[0] < w[1]),
                "seed {seed}"
            );
            assert_eq!(part.robot.dof(), part.coordinates.len(), "seed {seed}");
            for &i in &part.coordinates {
                assert_eq!(part_of[i], None, "seed {seed}: coordinate {i} twice");
                part_of[i] = Some(p);
            }
        }
        assert!(
            part_of.iter().all(Option::is_some),
            "seed {seed}: a coordinate in no part"
        );
        for _ in 0..4 {
            let q = rng.values(n, 3.0);
            let m = rbd::mass_matrix(&robot, &q);
            let scale = m.amax();
            for i in 0..n {
                for j in 0..n {
                    if part_of[i] != part_of[j] {
                        assert_eq!(m[(i, j)], 0.0, "seed {seed}: M[{i}][{j}] couples two parts");
                    }
                }
            }
            for part in &parts {
                let block = rbd::mass_matrix(&part.robot, &pick(&q, &part.coordinates));
                let c = &part.coordinates;
                let whole = DMatrix::from_fn(c.len(), c.len(), |a, b| m[(c[a], c[b])]);
                assert!(
                    (&whole - &block).amax() <= 1e-12 * scale,
                    "seed {seed}: the block of {c:?} differs"
                );
            }
        }
    }
    assert!(split >= 24, "only {split} random robots had several parts");
}

/// The chain `chain` twice, the second copy's root mounted at `mount`.
fn two_copies(chain: &Robot, mount: Pose) -> Robot {
    let (bodies, dof) = (chain.bodies.len(), chain.dof());
    let shifted = chain.bodies.iter().map(|b| Body {
        link: format!("{}_copy", b.link),
        joint: format!("{}_copy", b.joint),
        parent: b.parent.map(|p| p + bodies),
        origin: if b.parent.is_none() {
            mount.clone()
        } else {
            b.origin.clone()
        },
        coord: match b.coord {
            Coord::Independent(i) => Coord::Independent(i + dof),
            Coord::Mimic {
                master,
                multiplier,
                offset,
            } => Coord::Mimic {
                master: master + dof,
                multiplier,
                offset,
            },
        },
        ..b.clone()
    });
    let mut robot = chain.clone();
    robot.bodies.extend(shifted.collect::<Vec<_>>());
    let copies = chain.joints.iter().map(|j| dob_design::robot::Joint {
        name: format!("{}_copy", j.name),
        body: j.body + bodies,
        ..j.clone()
    });
    robot.joints.extend(copies.collect::<Vec<_>>());
    robot
}

/// Two copies of a chain mounted at different poses of the base: the same block of M (checked
/// numerically), one class of [`SubtreeBlocks`], and the bounds of the chain alone.
#[test]
fn copies_of_a_chain_mounted_apart_are_one_block_with_the_chains_bounds() {
    let mut checked = 0;
    for seed in 0..6u64 {
        let (mut chain, _) = limited_random_robot(8800 + seed, 3);
        // A chain: each body on the one before it.
        for (b, body) in chain.bodies.iter_mut().enumerate() {
            body.parent = b.checked_sub(1);
        }
        let Ok(region) = Region::new(&chain, &RegionSettings::default()) else {
            continue;
        };
        let mut rng = Rng::new(seed);
        let mount = Pose {
            rotation: rng.rotation(),
            translation: rng.vector3(1.0),
        };
        let robot = two_copies(&chain, mount);
        let whole = Region::new(&robot, &RegionSettings::default()).expect("a region");
        let n = chain.dof();
        for _ in 0..4 {
            let q = rng.values(n, 3.0);
            let (a, b) = (
                rbd::mass_matrix(&chain, &q),
                rbd::mass_matrix(&robot, &[q.clone(), q.clone()].concat()),
            );
            let copy = b.view((n, n), (n, n)).clone_owned();
            assert!(
                (&copy - &a).amax() <= 1e-12 * a.amax(),
                "seed {seed}: the copy's block differs"
            );
        }
        let blocks = SubtreeBlocks::new(&robot, &whole, &gravity()).expect("two parts");
        assert_eq!(blocks.distinct.len(), 1, "seed {seed}");
        let classes: Vec<usize> = blocks.members.iter().map(|(_, c)| *c).collect();
        assert_eq!(classes, [0, 0], "seed {seed}");
        let (alone, both) = (
            bounds(&chain, &region, 2_000),
            bounds(&robot, &whole, 2_000),
        );
        for (x, y) in [
            (alone.m_eig_min, both.m_eig_min),
            (alone.m_eig_max, both.m_eig_max),
            (alone.c_norm_max, both.c_norm_max),
            (alone.mdot_norm_max, both.mdot_norm_max),
            (alone.minv_dot_norm_max, both.minv_dot_norm_max),
        ] {
            assert_eq!(
                (x.certified, x.sampled),
                (y.certified, y.sampled),
                "seed {seed}"
            );
        }
        checked += 1;
    }
    assert!(checked >= 4, "only {checked} chains had a region");
}

/// With one box per search (the root's), each bound of a tree is the extreme over its
/// subtrees of the bound of the subtree designed alone on its part of R: the least lower bound
/// of λmin(M), the largest upper bound of λmax(M) and of each norm, and the best sampled
/// values likewise.
#[test]
fn the_bounds_of_a_tree_are_the_extremes_of_its_subtrees_bounds() {
    let mut cases = split_robots(9400, 5, 10);
    let hand = real("allegro_left_hand");
    let hand_region = Region::new(&hand, &RegionSettings::default()).expect("a region");
    cases.push((0, hand, hand_region));
    for (seed, robot, region) in cases {
        let whole = bounds(&robot, &region, 5);
        let parts: Vec<RegionBounds> = independent_subtrees(&robot)
            .iter()
            .map(|p| bounds(&p.robot, &region.restrict(&p.coordinates), 5))
            .collect();
        let least = |f: fn(&RegionBounds) -> f64| parts.iter().map(f).fold(f64::INFINITY, f64::min);
        let most = |f: fn(&RegionBounds) -> f64| parts.iter().map(f).fold(0.0, f64::max);
        let expected = [
            (whole.m_eig_min.certified, least(|b| b.m_eig_min.certified)),
            (whole.m_eig_min.sampled, least(|b| b.m_eig_min.sampled)),
            (whole.m_eig_max.certified, most(|b| b.m_eig_max.certified)),
            (whole.m_eig_max.sampled, most(|b| b.m_eig_max.sampled)),
            (whole.c_norm_max.certified, most(|b| b.c_norm_max.certified)),
            (whole.c_norm_max.sampled, most(|b| b.c_norm_max.sampled)),
            (
                whole.mdot_norm_max.certified,
                most(|b| b.mdot_norm_max.certified),
            ),
            (
                whole.minv_dot_norm_max.certified,
                most(|b| b.minv_dot_norm_max.certified),
            ),
        ];
        for (k, (got, want)) in expected.into_iter().enumerate() {
            assert_eq!(got, want, "seed {seed}: value {k}");
        }
    }
}

/// Each joined estimate of a tree is attained at the state it reports: λ(M), ‖C‖₂, ‖Ṁ‖₂ and
/// ‖d/dt M⁻¹‖₂ of the whole robot there, from the numeric reference, are its value.
#[test]
fn the_joined_estimates_are_attained_at_their_states() {
    for (seed, robot, region) in split_robots(9600, 6, 6) {
        let sampled = Sampled::new(&robot, region, &gravity(), Structure::Paper, 4, &|_| {});
        let e = &sampled.estimates;
        let close = |what: &str, got: f64, want: f64| {
            assert!(
                (got - want).abs() <= 1e-9 * want.abs(),
                "seed {seed}: {what} {got} at its state, estimate {want}"
            );
        };
        let eig = |q: &[f64]| rbd::mass_matrix(&robot, q).symmetric_eigenvalues();
        close("λmin(M)", eig(&e.m_eig_min.q).min(), e.m_eig_min.value);
        close("λmax(M)", eig(&e.m_eig_max.q).max(), e.m_eig_max.value);
        let c = &e.c_norm_max;
        close(
            "‖C‖",
            norm2(&rbd::coriolis_matrix(&robot, &c.q, &c.qd)),
            c.value,
        );
        let d = &e.mdot_norm_max;
        close(
            "‖Ṁ‖",
            norm2(&rbd::mass_matrix_rate(&robot, &d.q, &d.qd)),
            d.value,
        );
        let v = &e.minv_dot_norm_max;
        let m_inv = rbd::mass_matrix(&robot, &v.q)
            .lu()
            .try_inverse()
            .expect("M is invertible");
        let rate = rbd::mass_matrix_rate(&robot, &v.q, &v.qd);
        let kappa = eig(&v.q).max() / eig(&v.q).min();
        let got = norm2(&(&m_inv * rate * &m_inv));
        assert!(
            (got - v.value).abs() <= 1e-9 * kappa * v.value,
            "seed {seed}: ‖d/dt M⁻¹‖ {got} at its state, estimate {}",
            v.value
        );
    }
}

/// Every certified bound of a tree of several subtrees holds at random states of R (positions
/// uniform in the box, speeds at a corner of the velocity box half of the time), with the
/// numeric reference's rounding allowed for, as in `bounds_certified`.
#[test]
fn certified_bounds_of_trees_hold_at_random_states() {
    for (seed, robot, region) in split_robots(9800, 6, 8) {
        let b = bounds(&robot, &region, 20_000);
        let mut rng = Rng::new(seed);
        let tol = 64.0 * robot.dof() as f64 * f64::EPSILON;
        for _ in 0..200 {
            let q: Vec<f64> = region
                .q_box()
                .iter()
                .map(|i| rng.uniform(i.lo, i.hi))
                .collect();
            let corner = rng.chance(0.5);
            let qd: Vec<f64> = region
                .joints()
                .iter()
                .map(|j| match (corner, rng.chance(0.5)) {
                    (true, true) => j.qd_max(),
                    (true, false) => -j.qd_max(),
                    (false, _) => rng.uniform(-j.qd_max(), j.qd_max()),
                })
                .collect();
            let m = rbd::mass_matrix(&robot, &q);
            let eig = m.clone().symmetric_eigenvalues();
            let (low, high) = (eig.min(), eig.max());
            let rate = rbd::mass_matrix_rate(&robot, &q, &qd);
            let m_inv = m.lu().try_inverse().expect("M is invertible");
            let state = format!("seed {seed} at q = {q:?}, q̇ = {qd:?}");
            assert!(
                low >= b.m_eig_min.certified - tol * high,
                "{state}: λmin {low}"
            );
            assert!(
                high <= b.m_eig_max.certified + tol * high,
                "{state}: λmax {high}"
            );
            let c = norm2(&rbd::coriolis_matrix(&robot, &q, &qd));
            assert!(
                c <= b.c_norm_max.certified * (1.0 + tol),
                "{state}: ‖C‖ {c}"
            );
            let mdot = norm2(&rate);
            assert!(
                mdot <= b.mdot_norm_max.certified * (1.0 + tol),
                "{state}: ‖Ṁ‖ {mdot}"
            );
            let minv_dot = norm2(&(&m_inv * &rate * &m_inv));
            assert!(
                minv_dot <= b.minv_dot_norm_max.certified * (1.0 + tol * high / low),
                "{state}: ‖d/dt M⁻¹‖ {minv_dot}"
            );
        }
    }
}

/// The real trees split as they are built: the Allegro hand into its four fingers (three of
/// them copies, one class, and the thumb), Baxter into its head and two arms with their
/// grippers (copies of each other); a serial arm, and the PR2, whose branches all hang from
/// its torso, are one part.
#[test]
fn the_real_trees_split_into_their_fingers_and_arms() {
    let sizes = |robot: &Robot| -> Vec<usize> {
        independent_subtrees(robot)
            .iter()
            .map(|p| p.coordinates.len())
            .collect()
    };
    let classes = |robot: &Robot| -> Vec<usize> {
        let region = Region::new(robot, &RegionSettings::default()).expect("a region");
        SubtreeBlocks::new(robot, &region, &gravity())
            .expect("several parts")
            .members
            .iter()
            .map(|(_, c)| *c)
            .collect()
    };
    let hand = real("allegro_left_hand");
    assert_eq!(sizes(&hand), [4, 4, 4, 4]);
    assert_eq!(classes(&hand), [0, 0, 0, 1]);
    let baxter = real("baxter");
    assert_eq!(sizes(&baxter), [1, 8, 8]);
    assert_eq!(classes(&baxter), [0, 1, 1]);
    for chain in ["panda", "pr2", "ur5_robot"] {
        let robot = real(chain);
        assert_eq!(sizes(&robot), [robot.dof()], "{chain}");
        let region = Region::new(&robot, &RegionSettings::default()).expect("a region");
        assert!(
            SubtreeBlocks::new(&robot, &region, &gravity()).is_none(),
            "{chain}"
        );
    }
}

/// A block whose estimate misses its minimum by far (here doctored) is searched after the
/// others, only to the threshold of theirs; its box centres then meet a value beyond it, so it
/// is searched again to the tolerance, and the bound of the whole stays below its λmin.
#[test]
fn a_block_whose_estimate_misses_its_extremum_is_searched_again() {
    use dob_design::bounds::certified::{
        certified_bounds, mass_ceiling, mass_floor, Block, BoundSettings,
    };
    use dob_design::bounds::sampled::{sampled_bounds, SamplingSettings};
    let hand = real("allegro_left_hand");
    let region = Region::new(&hand, &RegionSettings::default()).expect("a region");
    let blocks = SubtreeBlocks::new(&hand, &region, &gravity()).expect("four fingers");
    let mut estimates: Vec<_> = blocks
        .distinct
        .iter()
        .map(|b| sampled_bounds(&b.subtree.robot, &b.region, &SamplingSettings::default()))
        .collect();
    // The index finger (class 0) has the smaller λmin; say it had a large one.
    let index_min = estimates[0].m_eig_min.value;
    assert!(index_min < estimates[1].m_eig_min.value);
    estimates[0].m_eig_min.value = 1.0;
    let parts: Vec<Block> = blocks
        .distinct
        .iter()
        .zip(&estimates)
        .map(|(b, sampled)| Block {
            forms: &b.forms,
            region: &b.region,
            sampled,
            floor: mass_floor(&b.subtree.robot, &b.region),
            ceiling: mass_ceiling(&b.subtree.robot, &b.region),
        })
        .collect();
    let settings = BoundSettings {
        budget: 2_000,
        ..BoundSettings::default()
    };
    let b = certified_bounds(&parts, &settings, &|_, _| {}).m_eig_min;
    assert!(
        b.sampled < 1.1 * index_min,
        "sampled {} vs {index_min}",
        b.sampled
    );
    assert!(
        b.certified <= index_min && b.certified <= b.sampled,
        "{b:?}"
    );
    assert!(b.certified >= 0.95 * index_min, "{b:?}");
}

/// Equal blocks share M whatever their mounting, but G only when gravity is the same in their
/// root frames: Baxter's arms differ by a yaw about the vertical and share it; the Allegro
/// hand's three equal fingers are tilted against each other and do not.
#[test]
fn equal_blocks_share_gravity_only_when_mounted_alike() {
    let alike = |robot: &Robot| {
        let region = Region::new(robot, &RegionSettings::default()).expect("a region");
        let blocks = SubtreeBlocks::new(robot, &region, &gravity()).expect("several parts");
        let classes: Vec<usize> = blocks.members.iter().map(|(_, c)| *c).collect();
        (classes, blocks.gravity_alike)
    };
    assert_eq!(alike(&real("baxter")), (vec![0, 1, 1], true));
    assert_eq!(alike(&real("allegro_left_hand")), (vec![0, 0, 0, 1], false));
}
