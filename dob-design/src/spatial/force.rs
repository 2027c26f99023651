//! Spatial force vectors (wrenches, momenta).

use std::ops::{Add, AddAssign};

use nalgebra::{Vector3, Vector6};

/// A spatial force vector (n; f) in some frame: n the moment about the frame origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Force {
    pub angular: Vector3<f64>,
    pub linear: Vector3<f64>,
}

impl Force {
    pub fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Self {
        Force { angular, linear }
    }

    pub fn zero() -> Self {
        Force::new(Vector3::zeros(), Vector3::zeros())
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
        Force::new(v.fixed_rows::<3>(0).into(), v.fixed_rows::<3>(3).into())
    }
}

impl Add for Force {
    type Output = Force;
    fn add(self, f: Force) -> Force {
        Force::new(self.angular + f.angular, self.linear + f.linear)
    }
}

impl AddAssign for Force {
    fn add_assign(&mut self, f: Force) {
        self.angular += f.angular;
        self.linear += f.linear;
    }
}
