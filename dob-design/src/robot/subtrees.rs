//! The independent subtrees of a robot: the parts of the tree that hang from the fixed base
//! (directly, or through fixed joints merged into the base) and share no coordinate.
//!
//! A body moves only with the coordinates on its path to the base, so the kinetic energy
//! T = ½ q̇ᵀM(q)q̇ is a sum over the subtrees of the base, each in its own coordinates and
//! velocities: with the coordinates grouped by subtree, M(q) is block diagonal, and each block
//! is the mass matrix of its subtree alone, a function of that subtree's coordinates only.
//! So are C(q, q̇) and Ṁ (from ∂M/∂q, by the Christoffel symbols of controller.md §1) and
//! d/dt M⁻¹. A `<mimic>` body driven by a coordinate of another subtree couples the two, so
//! the subtrees that share a coordinate are one part: the parts are the connected components
//! of "hangs from the same root body or shares a coordinate".
//!
//! The Allegro hand is four fingers of four joints, Baxter its head and two arms (each with its
//! gripper); a serial arm, or a tree whose branches all hang from one moving body (the PR2's
//! torso), is one part.

use super::model::{Body, Coord, Joint, Robot};

/// One independent part of a robot: a robot of its own with the same base, and where its
/// coordinates are among the whole's.
#[derive(Clone, Debug, PartialEq)]
pub struct Subtree {
    /// The part's bodies and joints, in the whole's order, with their poses, inertias and
    /// limits unchanged; coordinate i of this robot is `coordinates[i]` of the whole.
    pub robot: Robot,
    /// The whole's coordinates of this part, increasing.
    pub coordinates: Vec<usize>,
}

/// The independent subtrees of `robot` (module documentation), in the order of their first
/// bodies; one part, the whole robot's, for a serial chain.
pub fn independent_subtrees(robot: &Robot) -> Vec<Subtree> {
    let parts = part_of_body(robot);
    let count = parts.iter().max().map_or(0, |&p| p + 1);
    (0..count).map(|p| subtree(robot, &parts, p)).collect()
}

/// The part of each body, numbered in the order of the parts' first bodies.
fn part_of_body(robot: &Robot) -> Vec<usize> {
    let n = robot.bodies.len();
    // Union-find over bodies: a body joins its parent, and the body of every coordinate joins
    // the bodies it drives.
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    fn union(parent: &mut [usize], a: usize, b: usize) {
        let (a, b) = (find(parent, a), find(parent, b));
        parent[a.max(b)] = a.min(b);
    }
    let mut parent: Vec<usize> = (0..n).collect();
    for (b, body) in robot.bodies.iter().enumerate() {
        if let Some(p) = body.parent {
            union(&mut parent, b, p);
        }
        let coordinate = match body.coord {
            Coord::Independent(i) => i,
            Coord::Mimic { master, .. } => master,
        };
        union(&mut parent, b, robot.joints[coordinate].body);
    }
    // Every part has a coordinate: each body is joined to the body of its coordinate.
    let mut number = vec![usize::MAX; n];
    let mut next = 0;
    (0..n)
        .map(|b| {
            let root = find(&mut parent, b);
            if number[root] == usize::MAX {
                number[root] = next;
                next += 1;
            }
            number[root]
        })
        .collect()
}

/// Part `p` as a robot of its own.
fn subtree(robot: &Robot, parts: &[usize], p: usize) -> Subtree {
    let bodies: Vec<usize> = (0..robot.bodies.len()).filter(|&b| parts[b] == p).collect();
    let coordinates: Vec<usize> = (0..robot.dof())
        .filter(|&i| parts[robot.joints[i].body] == p)
        .collect();
    let body_index = |b: usize| bodies.binary_search(&b).expect("a body of the part");
    let coordinate_index = |i: usize| {
        coordinates
            .binary_search(&i)
            .expect("a coordinate of the part")
    };
    let new_bodies = bodies
        .iter()
        .map(|&b| {
            let body = &robot.bodies[b];
            Body {
                parent: body.parent.map(body_index),
                coord: match body.coord {
                    Coord::Independent(i) => Coord::Independent(coordinate_index(i)),
                    Coord::Mimic {
                        master,
                        multiplier,
                        offset,
                    } => Coord::Mimic {
                        master: coordinate_index(master),
                        multiplier,
                        offset,
                    },
                },
                ..body.clone()
            }
        })
        .collect();
    let joints = coordinates
        .iter()
        .map(|&i| {
            let joint = &robot.joints[i];
            Joint {
                body: body_index(joint.body),
                ..joint.clone()
            }
        })
        .collect();
    Subtree {
        robot: Robot {
            name: robot.name.clone(),
            base: robot.base.clone(),
            bodies: new_bodies,
            joints,
            warnings: Vec::new(),
        },
        coordinates,
    }
}
