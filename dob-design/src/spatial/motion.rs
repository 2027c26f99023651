//! Spatial motion vectors (velocities, accelerations, joint axes) and the two cross products.

use std::ops::{Add, AddAssign, Mul};

use nalgebra::{Matrix6, Vector3, Vector6};

use super::{skew, Force};

/// A spatial motion vector (ω; v) in some frame (see the module conventions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    pub angular: Vector3<f64>,
    pub linear: Vector3<f64>,
}

impl Motion {
    pub fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Self {
        Motion { angular, linear }
    }

    pub fn zero() -> Self {
        Motion::new(Vector3::zeros(), Vector3::zeros())
    }

    /// The motion cross product `self × m` = (ω × ω_m; ω × v_m + v × ω_m): the rate of change of
    /// a motion vector m fixed in a body moving with velocity `self`.
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion::new(
            self.angular.cross(&m.angular),
            self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
        )
    }

    /// The force cross product `self ×* f` = (ω × n + v × f; ω × f), the dual of
    /// [`Motion::cross`]: `self ×* = −(self ×)ᵀ`.
    pub fn cross_force(&self, f: &Force) -> Force {
        Force::new(
            self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
            self.angular.cross(&f.linear),
        )
    }

    /// The scalar product with a force: the power `ω·n + v·f`.
    pub fn dot(&self, f: &Force) -> f64 {
        self.angular.dot(&f.angular) + self.linear.dot(&f.linear)
    }

    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.angular.x,
            self.angular.y,
            self.angular.z,
            self.linear.x,
            self.linear.y,
            self.linear.z,
        )
    }

    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Motion::new(v.fixed_rows::<3>(0).into(), v.fixed_rows::<3>(3).into())
    }

    /// The 6×6 matrix of `self ×`: [[ω×, 0], [v×, ω×]].
    pub fn cross_matrix(&self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        let w = skew(&self.angular);
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        x.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&skew(&self.linear));
        x
    }

    /// The 6×6 matrix of `self ×*`: [[ω×, v×], [0, ω×]] = −(cross_matrix)ᵀ.
    pub fn cross_force_matrix(&self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        let w = skew(&self.angular);
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        x.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&skew(&self.linear));
        x
    }
}

impl Add for Motion {
    type Output = Motion;
    fn add(self, m: Motion) -> Motion {
        Motion::new(self.angular + m.angular, self.linear + m.linear)
    }
}

impl AddAssign for Motion {
    fn add_assign(&mut self, m: Motion) {
        self.angular += m.angular;
        self.linear += m.linear;
    }
}

impl Mul<f64> for Motion {
    type Output = Motion;
    fn mul(self, s: f64) -> Motion {
        Motion::new(self.angular * s, self.linear * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> (Motion, Motion, Force) {
        (
            Motion::new(Vector3::new(0.3, -1.2, 0.7), Vector3::new(2.0, 0.1, -0.4)),
            Motion::new(Vector3::new(-0.5, 0.8, 1.1), Vector3::new(0.6, -0.9, 0.2)),
            Force::new(Vector3::new(1.5, 0.4, -2.2), Vector3::new(-0.3, 0.9, 1.7)),
        )
    }

    #[test]
    fn cross_products_match_their_matrices() {
        let (v, m, f) = sample();
        assert!((v.cross(&m).to_vector() - v.cross_matrix() * m.to_vector()).norm() < 1e-14);
        assert!(
            (v.cross_force(&f).to_vector() - v.cross_force_matrix() * f.to_vector()).norm() < 1e-14
        );
        assert!((v.cross_force_matrix() + v.cross_matrix().transpose()).norm() == 0.0);
    }

    #[test]
    fn cross_products_are_dual() {
        // (v × m)·f = −m·(v ×* f): the defining duality of ×*.
        let (v, m, f) = sample();
        assert!((v.cross(&m).dot(&f) + m.dot(&v.cross_force(&f))).abs() < 1e-14);
        assert_eq!(v.cross(&v), Motion::zero());
    }
}
