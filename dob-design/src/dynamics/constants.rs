//! The robot's numbers as they enter the closed forms.
//!
//! URDF files carry values that are zero or one up to rounding (`rpy="1.570796327 0 0"` gives
//! cos = −2·10⁻¹⁰ in a rotation matrix; xacro arithmetic leaves 10⁻¹⁷ m offsets). Kept, they
//! would keep dead terms alive in every expression downstream, so they are snapped before they
//! become graph constants, with these documented tolerances:
//!
//! * dimensionless entries (rotation matrices, joint axes) within [`UNIT_SNAP`] of 0 or ±1;
//! * lengths (origins, centres of mass) below [`LENGTH_SNAP`] metres;
//! * entries of a body's rotational inertia below [`INERTIA_SNAP`] times its largest entry.
//!
//! Snapping moves the dynamics by at most about the tolerance relative to their size, so the
//! closed forms still agree with the numeric reference (which uses the unsnapped numbers) to
//! 10⁻⁹ relative. A value like `1.5707963` (π/2 to 7 digits, cos = 2.7·10⁻⁸) is deliberately
//! not snapped: doing so would change the robot by more than that agreement allows.

use nalgebra::{Matrix3, Vector3};

/// Tolerance for dimensionless entries (rotations, axes) near 0 or ±1.
pub const UNIT_SNAP: f64 = 1e-9;
/// Lengths below this many metres are zero.
pub const LENGTH_SNAP: f64 = 1e-12;
/// Inertia entries below this fraction of the body's largest entry are zero.
pub const INERTIA_SNAP: f64 = 1e-12;

/// Snaps a dimensionless value to 0 or ±1 when within [`UNIT_SNAP`].
pub fn unit(x: f64) -> f64 {
    for target in [0.0, 1.0, -1.0] {
        if (x - target).abs() <= UNIT_SNAP {
            return target;
        }
    }
    x
}

pub fn unit_vector(v: &Vector3<f64>) -> Vector3<f64> {
    v.map(unit)
}

pub fn rotation(m: &Matrix3<f64>) -> Matrix3<f64> {
    m.map(unit)
}

pub fn length(x: f64) -> f64 {
    if x.abs() < LENGTH_SNAP {
        0.0
    } else {
        x
    }
}

pub fn position(v: &Vector3<f64>) -> Vector3<f64> {
    v.map(length)
}

/// Snaps the negligible entries of a rotational inertia, keeping it symmetric.
pub fn inertia(m: &Matrix3<f64>) -> Matrix3<f64> {
    let scale = m.amax();
    let sym = (m + m.transpose()) * 0.5;
    sym.map(|x| {
        if x.abs() < INERTIA_SNAP * scale {
            0.0
        } else {
            x
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snaps_rounding_of_right_angles_but_not_seven_digit_ones() {
        assert_eq!(unit(1.570796327_f64.cos()), 0.0);
        assert_eq!(unit(std::f64::consts::FRAC_PI_2.sin()), 1.0);
        assert_eq!(unit(-(1.570796327_f64.sin())), -1.0);
        let seven_digits = 1.5707963_f64.cos();
        assert_eq!(unit(seven_digits), seven_digits);
    }

    #[test]
    fn snaps_lengths_and_relative_inertia_entries() {
        assert_eq!(length(3e-17), 0.0);
        assert_eq!(length(1e-6), 1e-6);
        let m = Matrix3::new(2.0, 1e-15, 0.0, 1e-15, 2.0, 0.3, 0.0, 0.3, 1.0);
        let s = inertia(&m);
        assert_eq!(s[(0, 1)], 0.0);
        assert_eq!(s[(1, 2)], 0.3);
    }
}
