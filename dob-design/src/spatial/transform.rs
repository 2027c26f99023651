//! Rigid transforms acting on spatial vectors and inertias (Plücker transforms).

use nalgebra::{Matrix3, Matrix6, Unit, Vector3};

use super::{skew, Force, Motion, SpatialInertia};

/// The pose of a frame b in a frame a: `x_a = rotation · x_b + translation` (Pinocchio's `aMb`).
///
/// As a Plücker transform it maps motion vectors from b to a with the 6×6 matrix
/// X = [[R, 0], [p×R, R]] and force vectors with X* = X⁻ᵀ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub rotation: Matrix3<f64>,
    pub translation: Vector3<f64>,
}

impl Transform {
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Transform {
            rotation,
            translation,
        }
    }

    pub fn identity() -> Self {
        Transform::new(Matrix3::identity(), Vector3::zeros())
    }

    /// A rotation by `angle` (right hand) about the unit `axis` through the origin.
    pub fn rotation_about(axis: &Unit<Vector3<f64>>, angle: f64) -> Self {
        let r = nalgebra::Rotation3::from_axis_angle(axis, angle);
        Transform::new(r.into_inner(), Vector3::zeros())
    }

    /// A pure translation.
    pub fn translation(offset: Vector3<f64>) -> Self {
        Transform::new(Matrix3::identity(), offset)
    }

    /// `self ∘ other`: the pose of frame c in a, given `self` = b in a and `other` = c in b.
    pub fn compose(&self, other: &Transform) -> Transform {
        Transform::new(
            self.rotation * other.rotation,
            self.rotation * other.translation + self.translation,
        )
    }

    /// A point given in b, expressed in a.
    pub fn point(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * x + self.translation
    }

    /// A motion vector given in b, expressed in a: ω_a = R ω, v_a = R v + p × R ω.
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rotation * m.angular;
        Motion::new(w, self.rotation * m.linear + self.translation.cross(&w))
    }

    /// A motion vector given in a, expressed in b: ω_b = Rᵀ ω, v_b = Rᵀ (v − p × ω).
    pub fn inv_act_motion(&self, m: &Motion) -> Motion {
        let rt = self.rotation.transpose();
        Motion::new(
            rt * m.angular,
            rt * (m.linear - self.translation.cross(&m.angular)),
        )
    }

    /// A force vector given in b, expressed in a: f_a = R f, n_a = R n + p × R f.
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rotation * f.linear;
        Force::new(
            self.rotation * f.angular + self.translation.cross(&lin),
            lin,
        )
    }

    /// A spatial inertia given in b, expressed in a (X* I X⁻¹ in parameter form): the mass is
    /// unchanged, `h_a = R h + m p`, `Ī_a = R Ī Rᵀ − ([R h]×[p]× + [p]×[R h]×) − m [p]×²`.
    pub fn act_inertia(&self, inertia: &SpatialInertia) -> SpatialInertia {
        let rh = self.rotation * inertia.first_moment;
        let p = skew(&self.translation);
        let h = skew(&rh);
        SpatialInertia {
            mass: inertia.mass,
            first_moment: rh + self.translation * inertia.mass,
            rotational: self.rotation * inertia.rotational * self.rotation.transpose()
                - (h * p + p * h)
                - p * p * inertia.mass,
        }
    }

    /// The 6×6 matrix X⁻¹ = [[Rᵀ, 0], [−Rᵀ p×, Rᵀ]] mapping motion vectors from a to b.
    pub fn inverse_motion_matrix(&self) -> Matrix6<f64> {
        let rt = self.rotation.transpose();
        let mut x = Matrix6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&rt);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&rt);
        x.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(-rt * skew(&self.translation)));
        x
    }

    /// A general symmetric 6×6 inertia (e.g. an articulated-body inertia) given in b,
    /// expressed in a: X* I X⁻¹ = (X⁻¹)ᵀ I X⁻¹.
    pub fn act_inertia_matrix(&self, inertia: &Matrix6<f64>) -> Matrix6<f64> {
        let xi = self.inverse_motion_matrix();
        xi.transpose() * inertia * xi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Transform {
        let axis = Unit::new_normalize(Vector3::new(0.2, -0.7, 0.4));
        Transform::translation(Vector3::new(0.5, -0.3, 1.2))
            .compose(&Transform::rotation_about(&axis, 0.9))
    }

    fn sample_inertia() -> SpatialInertia {
        let i_c = Matrix3::new(0.3, 0.02, -0.01, 0.02, 0.25, 0.03, -0.01, 0.03, 0.2);
        SpatialInertia::from_com(1.7, &Vector3::new(0.1, 0.4, -0.2), &i_c)
    }

    #[test]
    fn motion_action_is_the_velocity_of_the_moving_point() {
        // v_a must be the velocity of the body point at a's origin, computed from the body's
        // velocity at b's origin by the rigid-body rule v(x) = v(o) + ω × (x − o).
        let x = sample();
        let m = Motion::new(Vector3::new(0.3, 1.0, -0.6), Vector3::new(0.8, -0.1, 0.5));
        let w_a = x.rotation * m.angular;
        let v_a = x.rotation * m.linear + w_a.cross(&(Vector3::zeros() - x.translation));
        let got = x.act_motion(&m);
        assert!((got.angular - w_a).norm() < 1e-14 && (got.linear - v_a).norm() < 1e-14);
        let back = x.inv_act_motion(&got);
        assert!((back.to_vector() - m.to_vector()).norm() < 1e-14);
    }

    #[test]
    fn force_action_preserves_power() {
        let x = sample();
        let m = Motion::new(Vector3::new(0.3, 1.0, -0.6), Vector3::new(0.8, -0.1, 0.5));
        let f = Force::new(Vector3::new(-1.0, 0.2, 0.7), Vector3::new(0.4, 1.3, -0.9));
        assert!((x.act_motion(&m).dot(&x.act_force(&f)) - m.dot(&f)).abs() < 1e-13);
    }

    #[test]
    fn inertia_action_matches_the_congruence() {
        // Parameter form, matrix form and momentum transport must agree: I_a (X v) = X* (I_b v).
        let (x, i_b) = (sample(), sample_inertia());
        let i_a = x.act_inertia(&i_b);
        let congruence = x.act_inertia_matrix(&i_b.to_matrix());
        assert!((i_a.to_matrix() - congruence).norm() < 1e-13);
        let v = Motion::new(Vector3::new(0.3, 1.0, -0.6), Vector3::new(0.8, -0.1, 0.5));
        let lhs = i_a.momentum(&x.act_motion(&v));
        let rhs = x.act_force(&i_b.momentum(&v));
        assert!((lhs.to_vector() - rhs.to_vector()).norm() < 1e-13);
    }
}
