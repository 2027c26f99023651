//! Spatial inertia of a rigid body (or of a rigidly joined set of bodies).

use std::ops::{Add, AddAssign};

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::{skew, Force, Motion};

/// A spatial inertia by its ten linear parameters in some frame: mass m, first moment
/// h = m·c (c the centre of mass) and rotational inertia Ī about the frame origin.
///
/// The parameters enter the 6×6 matrix [[Ī, h×], [−h×, m·1]] linearly, so sums (composite
/// bodies) and derivatives of inertias are again of this type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    pub mass: f64,
    pub first_moment: Vector3<f64>,
    pub rotational: Matrix3<f64>,
}

impl SpatialInertia {
    pub fn zero() -> Self {
        SpatialInertia {
            mass: 0.0,
            first_moment: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }

    /// From mass, centre of mass and the rotational inertia about the centre of mass (axes
    /// parallel to the frame): parallel-axis theorem `Ī = I_c − m [c]×²`.
    pub fn from_com(mass: f64, com: &Vector3<f64>, inertia_com: &Matrix3<f64>) -> Self {
        let c = skew(com);
        SpatialInertia {
            mass,
            first_moment: com * mass,
            rotational: inertia_com - c * c * mass,
        }
    }

    /// The momentum `I v` = (Ī ω + h × v; m v − h × ω).
    pub fn momentum(&self, v: &Motion) -> Force {
        Force::new(
            self.rotational * v.angular + self.first_moment.cross(&v.linear),
            v.linear * self.mass - self.first_moment.cross(&v.angular),
        )
    }

    /// The kinetic energy ½ vᵀ I v of a body moving with velocity v.
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot(&self.momentum(v))
    }

    /// The 6×6 matrix [[Ī, h×], [−h×, m·1]].
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        let h = skew(&self.first_moment);
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotational);
        x.fixed_view_mut::<3, 3>(0, 3).copy_from(&h);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-h));
        x.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * self.mass));
        x
    }
}

impl Add for SpatialInertia {
    type Output = SpatialInertia;
    fn add(mut self, other: SpatialInertia) -> SpatialInertia {
        self += other;
        self
    }
}

impl AddAssign for SpatialInertia {
    fn add_assign(&mut self, other: SpatialInertia) {
        self.mass += other.mass;
        self.first_moment += other.first_moment;
        self.rotational += other.rotational;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn momentum_of_a_point_mass() {
        // A point mass m at c: p = m (v + ω × c), angular momentum about the origin c × p.
        let (m, c) = (2.5, Vector3::new(0.3, -0.2, 0.9));
        let inertia = SpatialInertia::from_com(m, &c, &Matrix3::zeros());
        let v = Motion::new(Vector3::new(0.4, 1.1, -0.7), Vector3::new(-1.0, 0.5, 0.2));
        let p = (v.linear + v.angular.cross(&c)) * m;
        let h = inertia.momentum(&v);
        assert!((h.linear - p).norm() < 1e-14);
        assert!((h.angular - c.cross(&p)).norm() < 1e-14);
        assert!((inertia.to_matrix() * v.to_vector() - h.to_vector()).norm() < 1e-14);
    }
}
