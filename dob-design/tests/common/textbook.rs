//! Robots with published closed-form dynamics, built programmatically.

use dob_design::robot::{Body, Coord, Inertia, JointKind, Pose, Robot};
use nalgebra::{DMatrix, Matrix3, Vector3};

use super::robot_from_bodies;

/// One body on a z-axis joint chain: origin translation only, inertia given by mass, centre of
/// mass and the tensor about it.
fn body(
    index: usize,
    origin: Vector3<f64>,
    kind: JointKind,
    axis: Vector3<f64>,
    inertia: Inertia,
) -> Body {
    Body {
        link: format!("link{}", index + 1),
        joint: format!("joint{}", index + 1),
        parent: index.checked_sub(1),
        origin: Pose {
            rotation: Matrix3::identity(),
            translation: origin,
        },
        kind,
        axis,
        coord: Coord::Independent(index),
        inertia,
    }
}

const REVOLUTE: JointKind = JointKind::Revolute { continuous: false };

/// The planar two-link arm of M. W. Spong, S. Hutchinson, M. Vidyasagar, *Robot Modeling and
/// Control* (2006), §7.4.2: link lengths l1, (l2), centres of mass at lc1, lc2 along the links,
/// masses m1, m2, z-inertias I1, I2 about the centres of mass.
#[derive(Clone, Copy, Debug)]
pub struct TwoLink {
    pub m1: f64,
    pub m2: f64,
    pub l1: f64,
    pub lc1: f64,
    pub lc2: f64,
    pub i1: f64,
    pub i2: f64,
}

impl TwoLink {
    /// The arm in the x–y plane, both joint axes along z, angles from the x axis (Spong's
    /// convention; gravity along −y). The tensors get x/z products of inertia and other x, y
    /// moments, which must not enter the planar dynamics.
    pub fn robot(&self) -> Robot {
        let link = |m: f64, lc: f64, izz: f64| Inertia {
            mass: m,
            com: Vector3::new(lc, 0.0, 0.0),
            inertia_com: Matrix3::new(
                0.8 * izz,
                0.0,
                0.1 * izz,
                0.0,
                1.1 * izz,
                0.0,
                0.1 * izz,
                0.0,
                izz,
            ),
        };
        robot_from_bodies(
            "two_link",
            vec![
                body(
                    0,
                    Vector3::zeros(),
                    REVOLUTE,
                    Vector3::z(),
                    link(self.m1, self.lc1, self.i1),
                ),
                body(
                    1,
                    Vector3::new(self.l1, 0.0, 0.0),
                    REVOLUTE,
                    Vector3::z(),
                    link(self.m2, self.lc2, self.i2),
                ),
            ],
        )
    }
}

/// The 4-DOF SCARA (R R P R) of controller.md §9: link lengths a1, a2, centres of mass of links
/// 1, 2 at x1, x2 from their joint axes, masses m_i, z-inertias I_i about the centres of mass.
#[derive(Clone, Copy, Debug)]
pub struct Scara {
    pub m: [f64; 4],
    pub a1: f64,
    pub a2: f64,
    pub x1: f64,
    pub x2: f64,
    pub i: [f64; 4],
}

impl Scara {
    /// The parameter values stated in controller.md §9.
    pub fn paper() -> Scara {
        let m = [15.0, 12.0, 3.0, 3.0];
        Scara {
            m,
            a1: 0.5,
            a2: 0.4,
            x1: 0.25,
            x2: 0.2,
            i: [0.02087 * m[0], 0.08 * m[1], 0.05, 0.02 * m[3]],
        }
    }

    /// The grouped parameters p1…p5 of controller.md §9.
    pub fn grouped(&self) -> [f64; 5] {
        let [m1, m2, m3, m4] = self.m;
        let (a1, a2, x1, x2) = (self.a1, self.a2, self.x1, self.x2);
        let p1 = self.i.iter().sum::<f64>()
            + m1 * x1 * x1
            + m2 * (x2 * x2 + a1 * a1)
            + (m3 + m4) * (a1 * a1 + a2 * a2);
        let p2 = 2.0 * a1 * (x2 * m2 + a2 * (m3 + m4));
        let p3 = m2 * x2 * x2 + a2 * a2 * (m3 + m4) + self.i[1] + self.i[2] + self.i[3];
        [p1, p2, p3, m3 + m4, self.i[3]]
    }

    /// M(q2) of controller.md §9 from the grouped parameters (M depends on q2 alone).
    pub fn mass(&self, q2: f64) -> DMatrix<f64> {
        let [p1, p2, p3, p4, p5] = self.grouped();
        let c2 = q2.cos();
        #[rustfmt::skip]
        let m = DMatrix::from_row_slice(4, 4, &[
            p1 + p2 * c2,       p3 + 0.5 * p2 * c2, 0.0, -p5,
            p3 + 0.5 * p2 * c2, p3,                 0.0, -p5,
            0.0,                0.0,                p4,  0.0,
            -p5,                -p5,                0.0, p5,
        ]);
        m
    }

    /// Joints 1, 2 revolute about +z, joint 3 prismatic along +z at the end of link 2, joint 4
    /// revolute about −z (opposite to joints 1–2); links 3 and 4 have their centres of mass on the
    /// joint-3/4 axis (at different heights), so only joint 3 feels gravity along −z.
    pub fn robot(&self) -> Robot {
        let link = |k: usize, com: Vector3<f64>| Inertia {
            mass: self.m[k],
            com,
            inertia_com: Matrix3::from_diagonal(&Vector3::new(1.3, 0.9, 1.0)) * self.i[k],
        };
        robot_from_bodies(
            "scara",
            vec![
                body(
                    0,
                    Vector3::new(0.0, 0.0, 0.4),
                    REVOLUTE,
                    Vector3::z(),
                    link(0, Vector3::new(self.x1, 0.0, 0.05)),
                ),
                body(
                    1,
                    Vector3::new(self.a1, 0.0, 0.0),
                    REVOLUTE,
                    Vector3::z(),
                    link(1, Vector3::new(self.x2, 0.0, -0.03)),
                ),
                body(
                    2,
                    Vector3::new(self.a2, 0.0, 0.0),
                    JointKind::Prismatic,
                    Vector3::z(),
                    link(2, Vector3::new(0.0, 0.0, 0.1)),
                ),
                body(
                    3,
                    Vector3::new(0.0, 0.0, -0.2),
                    REVOLUTE,
                    -Vector3::z(),
                    link(3, Vector3::new(0.0, 0.0, -0.05)),
                ),
            ],
        )
    }
}
